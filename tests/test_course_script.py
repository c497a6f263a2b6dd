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
        (2, [], ["-n", "2", "--dist", "loadgroup", "--no-loadscope-reorder"]),
        (16, ["-m", "not browser"], ["-n", "4", "--dist", "loadgroup", "--no-loadscope-reorder"]),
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


class _Item:
    """What :func:`conftest.xdist_group_of` and :func:`conftest.run_order` read of a test."""

    def __init__(self, path, nodeid, markers=(), parametrized=False):
        self.path, self.nodeid, self._markers = Path(path), nodeid, set(markers)
        if parametrized:
            self.callspec = object()

    def get_closest_marker(self, name):
        return name if name in self._markers else None


def test_a_worker_gets_whole_files_but_spread_cases_alone():
    """A slow parametrized test whose cases share a module fixture (the graded corpus) stays
    on one worker; only ``spread`` cases are shared out (each worker would grade it anew)."""
    from conftest import xdist_group_of

    corpus = _Item("tests/test_grading_corpus.py", "c.py::t[good]", {"slow"}, parametrized=True)
    spread = _Item("tests/test_grading_validate.py", "v.py::t[01]", {"slow", "spread"}, True)
    unparametrized = _Item("tests/test_x.py", "x.py::t", {"spread"})
    assert xdist_group_of(corpus) == str(Path("tests/test_grading_corpus.py"))
    assert xdist_group_of(spread) == "v.py::t[01]"
    assert xdist_group_of(unparametrized) == str(Path("tests/test_x.py"))


def test_the_longest_work_starts_first():
    from conftest import run_order

    root = Path(__file__).resolve().parents[1]
    site = _Item(root / "tests/browser/test_site.py", "s")
    a_set = _Item(root / "tests/test_grading_validate.py", "v[01]", {"slow", "spread"}, True)
    validate = _Item(root / "tests/test_grading_validate.py", "v", {"slow"})
    corpus = _Item(root / "tests/test_grading_corpus.py", "c", {"slow"})
    browser = _Item(root / "tests/browser/test_exercise.py", "e")
    quick = _Item(root / "tests/test_easing.py", "q")
    tests = [quick, browser, validate, corpus, a_set, site]
    assert sorted(tests, key=run_order) == [site, a_set, validate, browser, corpus, quick]
