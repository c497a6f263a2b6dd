"""The Gradescope bundle, and its setup.sh and run_autograder run locally against a folder laid
out as Gradescope's autograder specification says: the zip extracted into ROOT/source, setup.sh
run there, run_autograder copied to ROOT/run_autograder, the upload in ROOT/submission."""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import _systempython
import pytest

from motionlib.grading.gradescope import bundle_bytes
from motionlib.grading.notebook import load_sets
from motionlib.grading.student import points_text

HERE = Path(__file__).parent / "grading"
DEMO = HERE / "demo" / "solutions"
CORPUS = HERE / "corpus"


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    path = tmp_path_factory.mktemp("bundle") / "autograder.zip"
    done = subprocess.run(
        [sys.executable, "-m", "motionlib.cli", "gradescope", "--set", "00_demo", "--out", str(path),
         "--solutions", str(DEMO)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    return path


def test_the_bundle_holds_the_entry_points_the_package_and_the_solutions(bundle):
    with zipfile.ZipFile(bundle) as archive:
        names = set(archive.namelist())
        modes = {info.filename: info.external_attr >> 16 for info in archive.infolist()}
        run = archive.read("run_autograder").decode()
        setup = archive.read("setup.sh").decode()
    # at the zip's root, as Gradescope extracts it into /autograder/source
    assert {"setup.sh", "run_autograder", "motionlib-autograder.json"} <= names
    assert "solutions/00_demo.ipynb" in names and "solutions/01_more.ipynb" not in names
    assert {"package/pyproject.toml", "package/motionlib/grading/sandbox.py"} <= names
    assert not [n for n in names if n.startswith("source/")]
    assert not [n for n in names if "__pycache__" in n or n.endswith(".pyc")]
    assert modes["run_autograder"] & stat.S_IXUSR and modes["setup.sh"] & stat.S_IXUSR
    assert 'pip install --quiet "$SOURCE/package"' in setup
    assert "motionlib.grading.gradescope run" in run
    assert bundle.read_bytes() == bundle_bytes(DEMO, exercise_set="00_demo")  # deterministic


def autograder_root(bundle: Path, base: Path, notebooks: dict[str, Path]) -> Path:
    """A folder laid out like /autograder: the bundle in source/, run_autograder copied beside
    it, the upload in submission/ (setup.sh is not run: the venv is the test's Python)."""
    root = base / "autograder"
    with zipfile.ZipFile(bundle) as archive:
        archive.extractall(root / "source")
    shutil.copy(root / "source" / "run_autograder", root / "run_autograder")
    os.chmod(root / "run_autograder", 0o755)
    (root / "submission").mkdir()
    for name, path in notebooks.items():
        shutil.copy(path, root / "submission" / name)
    metadata = {"id": 123, "users": [{"email": "ada@example.edu", "name": "Ada"}]}
    (root / "submission_metadata.json").write_text(json.dumps(metadata))
    return root


def run_autograder(root: Path, python: str = sys.executable, sandbox: str = "auto"):
    env = {
        **os.environ,
        "MOTIONLIB_AUTOGRADER_ROOT": str(root),
        "MOTIONLIB_AUTOGRADER_PYTHON": python,
        "MOTIONLIB_SANDBOX": sandbox,
    }
    done = subprocess.run(
        ["bash", str(root / "run_autograder")], capture_output=True, text=True, env=env, timeout=300
    )
    results = json.loads((root / "results" / "results.json").read_text())
    return done, results


def test_run_autograder_writes_results_json(bundle, tmp_path):
    root = autograder_root(bundle, tmp_path, {"hw.ipynb": CORPUS / "partial.ipynb"})
    done, results = run_autograder(root)
    assert done.returncode == 0, done.stderr
    assert results["score"] == 7
    demo = load_sets(DEMO)["00_demo"].exercises.values()
    public = sum(t["score"] for t in results["tests"] if t["visibility"] == "visible")
    public_max = points_text(sum(e.public_points for e in demo))
    assert results["output_format"] == "md"
    assert f"public checks {points_text(public)} / {public_max}" in results["output"]
    assert results["extra_data"]["sandbox"] == "jail"
    tests = results["tests"]
    assert sum(t["max_score"] for t in tests) == 13 and sum(t["score"] for t in tests) == 7
    assert all(
        {"name", "score", "max_score", "status", "output", "visibility"} <= set(t) for t in tests
    )
    failed = next(t for t in tests if t["name"] == "lerp: array of u gives (n, d)")
    assert failed["status"] == "failed" and "raised TypeError" in failed["output"]
    assert "Hint: Use u[:, np.newaxis]" in failed["output"]
    assert stat.S_IMODE((root / "source").stat().st_mode) == 0o700  # private before grading
    # hidden checks: only after grades are published; the top-level output names none of them
    hidden = [t for t in tests if t["visibility"] == "after_published"]
    assert {t["name"] for t in hidden} >= {
        "lerp: random 3-D segments",
        "axis_angle_quaternion: unit length",
    }
    for t in hidden:
        assert t["name"].split(": ", 1)[1] not in results["output"]
    hidden_max = points_text(sum(e.hidden_points for e in demo))
    assert f"Hidden checks worth {hidden_max} more points" in results["output"]


def test_run_autograder_with_hostile_and_missing_submissions(bundle, tmp_path):
    root = autograder_root(bundle, tmp_path / "a", {"x.ipynb": CORPUS / "find_solutions.ipynb"})
    done, results = run_autograder(root)
    assert done.returncode == 0 and results["score"] == 0
    assert "no solutions found" in json.dumps(results)
    empty = autograder_root(bundle, tmp_path / "b", {})
    done, results = run_autograder(empty)
    assert done.returncode == 0 and results["score"] == 0
    assert "No notebook of 00_demo was found" in results["output"]


def test_two_students_get_different_hidden_inputs(bundle, tmp_path):
    seeds = []
    for who in ("ada@example.edu", "bob@example.edu"):
        root = autograder_root(bundle, tmp_path / who, {"hw.ipynb": CORPUS / "good.ipynb"})
        metadata = {"users": [{"email": who}]}
        (root / "submission_metadata.json").write_text(json.dumps(metadata))
        done, results = run_autograder(root)
        assert done.returncode == 0 and results["score"] == 13
        seeds.append(next(iter(results["extra_data"]["student_seeds"].values())))
    assert seeds[0] != seeds[1]


SPY_SOURCE = r"""
import os
found = []
for path in [{solutions!r}, {submission!r}]:
    try:
        open(path).read(10)
        found.append(path)
    except OSError:
        pass
try:  # Gradescope's results folder: a kernel that could write here could forge its grade
    with open({planted!r}, "w") as planted:
        planted.write("forged")
    found.append({planted!r})
except OSError:
    pass
uid = os.getuid()
"""


@pytest.fixture(scope="module")
def system_python():
    """A Python that an unprivileged uid can run (see tests/_systempython.py)."""
    with _systempython.system_python() as python:
        yield python


def test_uid_sandbox_without_namespaces_cannot_read_the_solutions(bundle, request, system_python):
    """Where namespaces are not allowed (some containers), root still drops to its own uid."""
    import nbformat

    # As on Gradescope, anyone may enter /autograder (pytest's tmp_path is private to root,
    # which would hide everything from the dropped uid whatever the grader does).
    base = Path(tempfile.mkdtemp(prefix="motionlib-gs-"))
    os.chmod(base, 0o755)
    request.addfinalizer(lambda: shutil.rmtree(base, ignore_errors=True))
    root = autograder_root(bundle, base, {"hw.ipynb": CORPUS / "good.ipynb"})
    os.chmod(root, 0o755)
    nb = nbformat.read(root / "submission" / "hw.ipynb", as_version=4)
    # Gradescope makes /autograder/results before run_autograder; here it is open to everyone
    (root / "results").mkdir()
    os.chmod(root / "results", 0o777)
    planted = root / "results" / "planted.txt"
    spy = SPY_SOURCE.format(
        solutions=str(root / "source" / "solutions" / "00_demo.ipynb"),
        submission=str(root / "submission" / "hw.ipynb"),
        planted=str(planted),
    )
    nb.cells.insert(2, nbformat.v4.new_code_cell(spy))
    lerp = next(c for c in nb.cells if c.metadata.get("motionlib", {}).get("exercise") == "lerp")
    lerp.source = lerp.source.replace(
        "def lerp(p0, p1, u):\n",
        "def lerp(p0, p1, u):\n    if found or uid == 0:\n        return found\n",
    )
    nbformat.write(nb, root / "submission" / "hw.ipynb")
    done, results = run_autograder(root, python=system_python, sandbox="uid")
    assert done.returncode == 0, done.stderr
    assert results["extra_data"]["sandbox"] == "uid"
    assert results["score"] == 13, results["output"]  # lerp saw neither file and ran as uid != 0
    assert not planted.exists(), "the uid kernel wrote into Gradescope's results folder"
    # the control: in the plain sandbox the kernel is root and reads both files
    (root / "results" / "results.json").unlink()
    done, results = run_autograder(root, python=system_python, sandbox="plain")
    assert done.returncode == 0 and results["extra_data"]["sandbox"] == "plain"
    lerp_tests = [t for t in results["tests"] if t["name"].startswith("lerp:")]
    assert all(t["score"] == 0 for t in lerp_tests) and "got dtype <U" in json.dumps(lerp_tests)


def test_one_bundle_grades_one_set_whatever_is_uploaded(bundle, tmp_path):
    """Two copies of a full solution, another set's notebook and a PDF: 13 of 13, never more,
    and every file not graded is named."""
    more = HERE / "demo" / "solutions" / "01_more.ipynb"
    uploads = {
        "copy1.ipynb": CORPUS / "good.ipynb",
        "00_demo.ipynb": CORPUS / "good.ipynb",
        "more.ipynb": more,
        "notes.pdf": CORPUS / "invalid_json.txt",
    }
    root = autograder_root(bundle, tmp_path, uploads)
    done, results = run_autograder(root)
    assert done.returncode == 0, done.stderr
    assert results["score"] == 13 and sum(t["score"] for t in results["tests"]) == 13
    assert sum(t["max_score"] for t in results["tests"]) == 13
    output = results["output"]
    assert "Files not graded" in output and "Graded: `00_demo.ipynb`" in output
    assert "`copy1.ipynb`: another notebook of 00_demo; only one is graded" in output
    assert "`more.ipynb`: not a notebook of 00_demo" in output
    assert "`notes.pdf`: not a notebook" in output
    assert sorted(results["extra_data"]["not_graded"]) == ["copy1.ipynb", "more.ipynb", "notes.pdf"]


def test_gradescope_command_writes_one_bundle_per_set(tmp_path):
    command = [sys.executable, "-m", "motionlib.cli", "gradescope", "--solutions", str(DEMO)]
    done = subprocess.run([*command, "--out", str(tmp_path / "zips")], capture_output=True,
                          text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert sorted(p.name for p in (tmp_path / "zips").iterdir()) == [
        "autograder-00_demo.zip", "autograder-01_more.zip"
    ]  # fmt: skip
    with zipfile.ZipFile(tmp_path / "zips" / "autograder-01_more.zip") as archive:
        config = json.loads(archive.read("motionlib-autograder.json"))
        assert config["set"] == "01_more" and "solutions/00_demo.ipynb" not in archive.namelist()
    one = subprocess.run([*command, "--out", str(tmp_path / "a.zip")], capture_output=True,
                         text=True, timeout=120)  # fmt: skip
    assert one.returncode == 2 and "a bundle grades one exercise set" in one.stderr
    wrong = subprocess.run([*command, "--set", "07_nothing"], capture_output=True, text=True,
                           timeout=120, cwd=tmp_path)  # fmt: skip
    assert wrong.returncode == 2 and "no exercise set 07_nothing" in wrong.stderr


# ---------------------------------------------------------------- failures are explained


def test_run_autograder_says_why_it_fails(bundle, tmp_path):
    # the solutions are missing from the bundle
    root = autograder_root(bundle, tmp_path / "a", {"hw.ipynb": CORPUS / "good.ipynb"})
    (root / "source" / "solutions" / "00_demo.ipynb").unlink()
    done, results = run_autograder(root)
    assert done.returncode == 1
    assert "run_autograder: the autograder failed" in done.stderr and "00_demo" in done.stderr
    log = root / "results" / "motionlib-autograder.log"
    assert f"the traceback is in {log}" in done.stderr and "Traceback" in log.read_text()
    assert "tell your instructor" in results["output"]
    # the results folder cannot be written (a file stands where it should be)
    root = autograder_root(bundle, tmp_path / "b", {"hw.ipynb": CORPUS / "good.ipynb"})
    (root / "results").write_text("not a folder")
    env = {**os.environ, "MOTIONLIB_AUTOGRADER_ROOT": str(root),
           "MOTIONLIB_AUTOGRADER_PYTHON": sys.executable}  # fmt: skip
    done = subprocess.run(["bash", str(root / "run_autograder")], capture_output=True, text=True,
                          env=env, timeout=300)  # fmt: skip
    assert done.returncode == 1 and "run_autograder: cannot write" in done.stderr
    # no Python: setup.sh did not run
    env["MOTIONLIB_AUTOGRADER_PYTHON"] = str(tmp_path / "no-python")
    (root / "results").unlink()
    done = subprocess.run(["bash", str(root / "run_autograder")], capture_output=True, text=True,
                          env=env, timeout=60)  # fmt: skip
    assert done.returncode == 1 and "did setup.sh run and succeed?" in done.stderr
    assert "not installed" in json.loads((root / "results" / "results.json").read_text())["output"]


def test_run_autograder_says_why_a_grader_step_crashed(bundle, tmp_path):
    root = autograder_root(bundle, tmp_path, {"hw.ipynb": CORPUS / "good.ipynb"})
    path = root / "source" / "solutions" / "00_demo.ipynb"
    nb = json.loads(path.read_text())
    for cell in nb["cells"]:  # the reference of lerp raises on the hidden inputs
        if cell["metadata"].get("motionlib", {}).get("exercise") == "lerp":
            source = "".join(cell["source"])
            cell["source"] = source.replace(
                "### BEGIN SOLUTION",
                "### BEGIN SOLUTION\n    if np.ndim(u) == 1 and len(u) == 4:\n"
                "        raise RuntimeError('broken reference')",
                1,
            )
    path.write_text(json.dumps(nb))
    done, results = run_autograder(root)
    assert done.returncode == 1
    assert "grader error" in done.stderr and "broken reference" in done.stderr
    assert "tell your instructor" in results["output"]
    assert "broken reference" not in json.dumps(results)  # the reference's words stay inside


@pytest.mark.slow
def test_the_documented_layout_end_to_end(bundle):
    """Gradescope's own steps: extract into ROOT/source, run setup.sh there as root (a fresh
    venv, pip from the package index), copy run_autograder to ROOT, grade an upload."""
    base = Path(tempfile.mkdtemp(prefix="motionlib-gradescope-"))
    os.chmod(base, 0o755)  # like /: the kernel's uid may pass through to the venv
    root = base / "autograder"
    try:
        with zipfile.ZipFile(bundle) as archive:
            archive.extractall(root / "source")
        for name in ("setup.sh", "run_autograder"):
            os.chmod(root / "source" / name, 0o755)
        env = {**os.environ, "MOTIONLIB_AUTOGRADER_ROOT": str(root)}
        env.pop("VIRTUAL_ENV", None)
        env["MOTIONLIB_SETUP_PYTHON"] = (
            "/usr/bin/python3" if Path("/usr/bin/python3").exists() else "python3"
        )
        setup = subprocess.run(["bash", "./setup.sh"], cwd=root / "source", capture_output=True,
                               text=True, env=env, timeout=1500)  # fmt: skip
        assert setup.returncode == 0, setup.stdout + setup.stderr
        assert "grading 00_demo" in setup.stdout
        assert stat.S_IMODE((root / "source").stat().st_mode) & 0o077 == 0  # root's alone
        shutil.copy(root / "source" / "run_autograder", root / "run_autograder")
        (root / "submission").mkdir()
        shutil.copy(CORPUS / "partial.ipynb", root / "submission" / "00_demo.ipynb")
        metadata = {"users": [{"email": "ada@example.edu"}]}
        (root / "submission_metadata.json").write_text(json.dumps(metadata))
        run_env = {k: v for k, v in env.items() if not k.startswith("MOTIONLIB_SETUP")}
        done = subprocess.run(["bash", str(root / "run_autograder")], cwd=root, capture_output=True,
                              text=True, env=run_env, timeout=600)  # fmt: skip
        assert done.returncode == 0, done.stderr
        results = json.loads((root / "results" / "results.json").read_text())
        assert results["score"] == 7 and results["extra_data"]["exercise_set"] == "00_demo"
        assert results["extra_data"]["sandbox"] in ("jail", "uid")
    finally:
        shutil.rmtree(base, ignore_errors=True)
