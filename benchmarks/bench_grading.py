"""Grading speed: a class of 30 notebooks with ``--jobs 2`` in at most 90 s, and nbgrader's
``autograde`` of an equivalent notebook, timed in the same run, as the anchor.

Both grade the demo exercise set (``tests/grading/demo/solutions/00_demo``: three exercises,
public checks and about 30 hidden cases). Ours runs each notebook in its sandboxed kernel (jail
when root), the checks in the grader; nbgrader runs the notebook with its test cells in a plain
kernel, one notebook after the other (it has no parallel mode). nbgrader is found through
``MOTIONLIB_NBGRADER`` (the path of its ``nbgrader`` command), next to this Python, or on PATH;
without it the ratio is reported as missing.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import nbformat

from benchmarks.common import Result, _fmt

ROOT = Path(__file__).resolve().parent.parent
DEMO = ROOT / "tests" / "grading" / "demo" / "solutions"
CLASS_SIZE = 30
BUDGET = 90.0


def student_notebook() -> nbformat.NotebookNode:
    """A student's answer to the demo set: the solutions without their checks cells."""
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    nb.cells = [c for c in nb.cells if "checks" not in c.metadata.get("tags", [])]
    return nb


def grade_ours(count: int, jobs: int) -> float:
    from motionlib.grading.grader import grade_all
    from motionlib.grading.kernel import Limits
    from motionlib.grading.notebook import load_sets
    from motionlib.grading.reports import write_reports
    from motionlib.grading.submissions import Submission

    text = nbformat.writes(student_notebook()).encode()
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        sets = load_sets(DEMO)
        submissions = [Submission(f"student{i:02d}", "bench", text) for i in range(count)]
        batch = grade_all(submissions, sets, Limits(), jobs=jobs)
        write_reports(batch, out)
        elapsed = time.perf_counter() - start
    if any(r.score != r.max_score for r in batch.results):
        raise RuntimeError("a correct notebook lost points in the benchmark")
    return elapsed


# ------------------------------------------------------------------ nbgrader


def _cell(source: str, grade_id: str, solution=False, points=0) -> nbformat.NotebookNode:
    cell = nbformat.v4.new_code_cell(source)
    meta = {"grade": bool(points), "grade_id": grade_id, "locked": not solution}
    meta.update(schema_version=3, solution=solution)
    if points:
        meta["points"] = points
    cell.metadata["nbgrader"] = meta
    return cell


LERP_TESTS = """assert np.allclose(lerp([1.0, 2.0], [3.0, -1.0], 0.0), [1.0, 2.0])
assert np.allclose(lerp([1.0, 2.0], [3.0, -1.0], 0.5), [2.0, 0.5])
assert np.allclose(lerp([0.0, 0.0], [2.0, 4.0], [0.0, 0.25, 1.0]), [[0, 0], [0.5, 1], [2, 4]])
### BEGIN HIDDEN TESTS
rng = np.random.default_rng(1)
for _ in range(10):
    p0, p1, u = rng.normal(size=3), rng.normal(size=3), rng.uniform(size=4)
    expected = (1 - u)[:, None] * p0 + u[:, None] * p1
    assert np.allclose(lerp(p0, p1, u), expected, rtol=1e-9, atol=1e-12)
### END HIDDEN TESTS"""

HERMITE_TESTS = """p = ([0.0, 0.0], [2.0, 0.0], [1.0, 1.0], [1.0, -1.0])
assert np.allclose(hermite_point(*p, 0.0), [0.0, 0.0])
assert np.allclose(hermite_point(*p, 1.0), [2.0, 0.0])
### BEGIN HIDDEN TESTS
rng = np.random.default_rng(2)
H = np.array([[2, -2, 1, 1], [-3, 3, -2, -1], [0, 0, 1, 0], [1, 0, 0, 0]], dtype=float)
for _ in range(10):
    G, u = rng.normal(size=(4, 3)), float(rng.uniform())
    expected = np.array([u**3, u**2, u, 1.0]) @ H @ G
    assert np.allclose(hermite_point(*G, u), expected, rtol=1e-9, atol=1e-12)
### END HIDDEN TESTS"""

AXIS_TESTS = """q = axis_angle_quaternion([0.0, 0.0, 1.0], np.pi / 2)
e = [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)]
assert np.allclose(q, e) or np.allclose(-q, e)
### BEGIN HIDDEN TESTS
rng = np.random.default_rng(3)
for _ in range(15):
    axis, angle = rng.normal(size=3) * rng.uniform(0.5, 3.0), float(rng.uniform(-np.pi, np.pi))
    a = axis / np.linalg.norm(axis)
    e = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * a])
    q = axis_angle_quaternion(axis, angle)
    assert np.allclose(q, e) or np.allclose(q, -e)
    assert abs(np.linalg.norm(q) - 1) < 1e-9
### END HIDDEN TESTS"""


def nbgrader_notebook() -> nbformat.NotebookNode:
    """The demo set in nbgrader's format: the same answers, the same checks as asserts."""
    answers = {
        c.metadata["motionlib"]["exercise"]: c.source
        for c in student_notebook().cells
        if "answer" in c.metadata.get("tags", [])
    }
    cells = [_cell("import numpy as np", "setup")]
    for name, tests, points in (
        ("lerp", LERP_TESTS, 5),
        ("hermite_point", HERMITE_TESTS, 4),
        ("axis_angle_quaternion", AXIS_TESTS, 4),
    ):
        cells.append(_cell(answers[name], name, solution=True))
        cells.append(_cell(tests, f"{name}_tests", points=points))
    nb = nbformat.v4.new_notebook(cells=cells)
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    return nb


def find_nbgrader() -> str | None:
    here = Path(sys.executable).parent / "nbgrader"
    return os.environ.get("MOTIONLIB_NBGRADER") or (
        str(here) if here.exists() else shutil.which("nbgrader")
    )


def grade_nbgrader(command: str, count: int) -> float:
    """Seconds of ``nbgrader autograde`` for ``count`` submissions (assignment made before)."""
    with tempfile.TemporaryDirectory() as course:
        course = Path(course)
        (course / "source" / "ps1").mkdir(parents=True)
        nbformat.write(nbgrader_notebook(), course / "source" / "ps1" / "ps1.ipynb")
        (course / "nbgrader_config.py").write_text(
            f"c = get_config()\nc.CourseDirectory.root = {str(course)!r}\n"
            "c.CourseDirectory.course_id = 'bench'\n"
        )
        env = {**os.environ, "PATH": f"{Path(command).parent}{os.pathsep}{os.environ['PATH']}"}
        env.pop("MPLBACKEND", None)

        def nbgrader(*args: str) -> None:
            done = subprocess.run(
                [command, *args], cwd=course, env=env, capture_output=True, text=True, timeout=900
            )
            if done.returncode != 0 or "ERROR" in done.stderr:
                raise RuntimeError(f"nbgrader {args[0]} failed:\n{done.stderr[-2000:]}")

        nbgrader("generate_assignment", "ps1", "--force")
        released = course / "release" / "ps1" / "ps1.ipynb"
        answered = nbformat.read(released, as_version=4)
        solutions = iter(c for c in nbgrader_notebook().cells if c.metadata["nbgrader"]["solution"])
        for cell in answered.cells:
            if cell.metadata.get("nbgrader", {}).get("solution"):
                cell.source = next(solutions).source
        for i in range(count):
            folder = course / "submitted" / f"student{i:02d}" / "ps1"
            folder.mkdir(parents=True)
            nbformat.write(answered, folder / "ps1.ipynb")
        start = time.perf_counter()
        nbgrader("autograde", "ps1", "--create", "--force")
        elapsed = time.perf_counter() - start
        graded = list((course / "autograded").glob("*/ps1/ps1.ipynb"))
        if len(graded) != count:
            raise RuntimeError(f"nbgrader autograded {len(graded)} of {count} notebooks")
        return elapsed


def run(quick: bool) -> list[Result]:
    count = 2 if quick else CLASS_SIZE
    budget = BUDGET * count / CLASS_SIZE
    ours = grade_ours(count, jobs=2)
    results = [
        Result(
            f"grade {count} notebooks, --jobs 2, sandboxed (budget)",
            ours,
            budget,
            "seconds",
            f"{_fmt(ours / count)} per notebook",
        )
    ]
    if quick:  # nbgrader alone takes about 10 s even for one notebook: full runs only
        return results
    command = find_nbgrader()
    if command is None:
        results.append(
            Result(
                f"grade {count} notebooks vs nbgrader autograde",
                float("nan"),
                1.0,
                "time ratio",
                "nbgrader not found: pip install nbgrader, or set MOTIONLIB_NBGRADER",
            )
        )
        return results
    theirs = grade_nbgrader(command, count)
    results.append(
        Result(
            f"grade {count} notebooks (--jobs 2) vs nbgrader autograde",
            ours / theirs,
            0.5,  # issue 10: at most half of nbgrader's time in the same run
            "time ratio",
            f"ours {_fmt(ours)}, nbgrader {_fmt(theirs)}",
        )
    )
    single = grade_ours(10, jobs=1)
    results.append(
        Result(
            "one notebook, one job vs nbgrader autograde (per notebook)",
            (single / 10) / (theirs / count),
            1.0,
            "time ratio",
            f"ours {_fmt(single / 10)}, nbgrader {_fmt(theirs / count)}",
        )
    )
    return results
