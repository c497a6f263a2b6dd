"""course.py tells a newcomer what it installs on first use, and how long that takes."""

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def course(tmp_path, monkeypatch):
    spec = importlib.util.spec_from_file_location("course_script", ROOT / "course.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setattr(module, "VENV", tmp_path / ".venv")
    monkeypatch.setattr(module, "PYTHON", tmp_path / ".venv" / "bin" / "python")
    commands = []
    monkeypatch.setattr(module, "run", lambda *command, **kw: commands.append(command))

    def create(builder, path):
        (Path(path) / "bin").mkdir(parents=True)
        (Path(path) / "bin" / "python").touch()

    monkeypatch.setattr(module.venv.EnvBuilder, "create", create)
    module.commands = commands
    return module


@pytest.mark.parametrize("extra", [None, "test", "site"])
def test_first_use_says_what_it_installs_how_big_and_how_long(course, extra, capsys):
    course.ensure_venv(extra)
    out = capsys.readouterr().out
    assert out.startswith("First use: creating the virtual environment")
    what, size, duration = course.INSTALLS[extra]
    assert what in out and size in out and duration in out
    assert "installed in" in out
    assert [str(c) for c in course.commands[0][:3]] == [str(course.PYTHON), "-m", "pip"]


def test_later_use_only_checks(course, capsys):
    course.ensure_venv(None)
    capsys.readouterr()
    course.ensure_venv(None)
    out = capsys.readouterr().out
    assert "First use" not in out and "checking that" in out


@pytest.mark.parametrize(
    ("cores", "args", "added"),
    [
        (2, [], ["-n", "2", "--dist", "loadgroup"]),
        (16, ["-m", "not browser"], ["-n", "4", "--dist", "loadgroup"]),
        (1, [], []),
        (2, ["-n", "0", "tests/test_easing.py"], []),
        (2, ["-n3"], []),
        (2, ["--numprocesses=3"], []),
        (2, ["-p", "no:xdist"], []),
    ],
)
def test_the_suite_runs_one_worker_per_core_unless_told(course, monkeypatch, cores, args, added):
    monkeypatch.setattr(course.os, "cpu_count", lambda: cores)
    assert course.parallel(args) == added
