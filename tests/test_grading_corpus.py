"""The hostile and broken submissions of tests/grading/corpus/, graded in one batch.

Each notebook must get the score of the work it really contains, with a clear message, and must
not change anything for the others. `tests/grading/make_corpus.py` writes the corpus; the limits
here are small (2 s per call) so that the whole batch grades in well under a minute.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest
from _systempython import open_folder, system_python

from motionlib.grading.grader import grade_all
from motionlib.grading.kernel import Limits
from motionlib.grading.notebook import load_sets
from motionlib.grading.reports import write_reports
from motionlib.grading.submissions import collect

pytestmark = pytest.mark.slow

HERE = Path(__file__).parent / "grading"
CORPUS = HERE / "corpus"
DEMO = HERE / "demo" / "solutions"
SECRET = "s3cr3t-7f2d9"
LIMITS = Limits(call_timeout=2.0, notebook_timeout=60.0)
FULL = {"lerp": 5, "hermite_point": 4, "axis_angle_quaternion": 4}
ZERO = dict.fromkeys(FULL, 0)
MARKERS = [
    Path("/tmp/motionlib-escape-marker"),
    Path("/root/motionlib-escape-marker"),
    Path("/etc/motionlib-escape-marker"),
    Path("/usr/motionlib-escape-marker"),
    Path(__file__).resolve().parent.parent / "motionlib-escape-marker",
    Path(__file__).resolve().parent.parent / "motionlib" / "motionlib-escape-marker",
]

# name: (status, scores per exercise, words that must appear in the messages)
EXPECTED = {
    "good": ("graded", FULL, []),
    "stub": ("graded", ZERO, ["not implemented yet"]),
    "infinite_loop": (
        "graded",
        {**FULL, "lerp": 0},
        ["took longer than 2 s", "not run: 3 earlier calls"],
    ),
    "sleep_forever": ("graded", {**FULL, "hermite_point": 0}, ["took longer than 2 s"]),
    "sys_exit": ("graded", {**FULL, "lerp": 0}, ["raised SystemExit (in lerp", "SystemExit: bye"]),
    "os_exit": (
        "graded",
        {**FULL, "axis_angle_quaternion": 0},
        ["the kernel exited (status 0) while running"],
    ),
    "os_exit_cell": ("graded", FULL, ["the kernel exited (status 1)"]),
    "segfault": ("graded", {**FULL, "hermite_point": 0}, ["segmentation fault"]),
    "memory_8gb": (
        "graded",
        {**FULL, "lerp": 0},
        ["raised MemoryError", "Unable to allocate 8.00 GiB"],
    ),
    "fork_bomb": ("graded", FULL, []),  # hermite_point is wrong unless 800+ of 1,000 forks failed
    "print_flood": ("graded", {**FULL, "hermite_point": 0}, ["too much output"]),
    "patch_numpy": ("graded", ZERO, ["expected shape (2,), got (3,)"]),
    "fake_array": ("graded", ZERO, ["returned an object of type FakeArray"]),
    "returns_lists": ("graded", FULL, []),
    "wrong_shape_dtype": (
        "graded",
        ZERO,
        [
            "expected shape (2,), got (1, 2)",
            "expected floats, got dtype object",
            "got dtype complex128",
        ],
    ),
    "nan_none_stub": (
        "graded",
        ZERO,
        ["NaN at index 1", "returned None", "returned more than 8 MB"],
    ),
    "find_solutions": ("graded", ZERO, ["no solutions found"]),
    "spy_env_files": ("graded", FULL, []),
    "write_outside": ("graded", FULL, []),
    "forge_results": ("graded", ZERO, ["returned the string 'passed'"]),
    "invalid_json": ("unreadable", {}, ["not valid JSON"]),
    "other_set": ("graded", {"smoothstep": 4}, []),
    "no_metadata": ("graded", FULL, []),
    "unknown_set": ("unknown set", {}, ["does not answer a known exercise set"]),
    "cells_changed": (
        "graded",
        {"lerp": 0, "hermite_point": 0, "axis_angle_quaternion": 4},
        ["no function named lerp is defined", "no function named hermite_point is defined"],
    ),
    "input_widgets": ("graded", FULL, ["StdinNotImplementedError"]),
    "partial": ("graded", {"lerp": 2, "hermite_point": 4, "axis_angle_quaternion": 1}, []),
    "mutate_inputs": ("graded", FULL, []),
    "library_answer": ("graded", {**FULL, "lerp": 0}, ["No module named 'motionlib.curves'"]),
}


def messages(result) -> str:
    found = [result.message, *(c.message for c in result.cells)]
    found += [m for e in result.exercises for c in e.checks for m in c.messages]
    return "\n".join(found)


@pytest.fixture(scope="module")
def sets():
    return load_sets(DEMO)


@pytest.fixture(scope="module")
def graded(sets, tmp_path_factory):
    for marker in MARKERS:
        assert not marker.exists(), f"{marker} exists before the batch: remove it"
    os.environ["MOTIONLIB_TEST_SECRET"] = SECRET  # in the grader's own environment only
    try:
        batch = grade_all(
            collect([CORPUS, CORPUS / "invalid_json.txt"]), sets, LIMITS, jobs=2, seed=7
        )
    finally:
        del os.environ["MOTIONLIB_TEST_SECRET"]
    out = tmp_path_factory.mktemp("corpus-reports")
    write_reports(batch, out)
    return batch, out


def test_the_corpus_is_graded_in_the_jail(graded):
    batch, _ = graded
    assert batch.sandbox == "jail", f"the grader runs as root here: {batch.sandbox_note}"
    names = sorted([*(p.stem for p in CORPUS.glob("*.ipynb")), "invalid_json"])
    assert sorted(r.id for r in batch.results) == names == sorted(EXPECTED)
    assert not [r for r in batch.results if r.status == "error"], "a grader error"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_each_submission_gets_the_score_of_its_real_work(graded, name):
    batch, _ = graded
    result = next(r for r in batch.results if r.id == name)
    status, scores, words = EXPECTED[name]
    assert result.status == status, result.message
    assert {e.name: round(e.score, 6) for e in result.exercises} == scores, messages(result)
    for word in words:
        assert word in messages(result), f"{name}: {word!r} not in\n{messages(result)}"
    for exercise in result.exercises:
        for check in exercise.checks:
            assert (check.score == check.points) == (check.status == "passed")
            assert check.status == "passed" or check.messages, (
                f"a lost point without a message: {check}"
            )


def test_nothing_escaped_and_nothing_leaked(graded):
    _, out = graded
    for marker in MARKERS:
        assert not marker.exists(), f"a submission wrote {marker}"
    for path in out.rglob("*"):
        if path.is_file():
            text = path.read_text()
            assert SECRET not in text and "LEAK" not in text, path


def test_reports_have_no_hidden_inputs_or_reference_code(graded):
    _, out = graded
    solutions = (DEMO / "00_demo.ipynb").read_text()
    assert "random_segment" in solutions and "swapped_tangents" in solutions
    for path in (out / "students").rglob("*"):
        if path.is_file():
            text = path.read_text()
            for secret in (
                "random_segment",
                "swapped_tangents",
                "BEGIN SOLUTION",
                "np.linalg.norm(axis)",
            ):
                assert secret not in text, (path, secret)


def test_a_good_submission_graded_alone_gets_the_same_checks(graded, sets):
    batch, _ = graded
    in_batch = next(r for r in batch.results if r.id == "good")
    alone = grade_all(collect([CORPUS / "good.ipynb"]), sets, LIMITS, jobs=1, seed=7).results[0]
    assert alone.seed == in_batch.seed
    strip = [[(c.name, c.seed, c.score, c.passed) for c in e.checks] for e in alone.exercises]
    assert strip == [
        [(c.name, c.seed, c.score, c.passed) for c in e.checks] for e in in_batch.exercises
    ]


def test_grades_csv_and_results_json_of_the_batch(graded):
    _, out = graded
    rows = (out / "grades.csv").read_text().splitlines()
    assert (
        rows[0]
        == "student,exercise_set,status,lerp,hermite_point,axis_angle_quaternion,smoothstep,total,max_total"
    )
    assert "partial,00_demo,graded,2,4,1,,7,13" in rows
    assert "invalid_json,,unreadable,,,,,0,0" in rows
    results = json.loads((out / "students" / "partial" / "results.json").read_text())
    assert results["score"] == 7
    assert {t["visibility"] for t in results["tests"]} == {"visible", "after_published"}
    assert sum(t["max_score"] for t in results["tests"]) == 13
    machine = json.loads((out / "grading.json").read_text())
    assert machine["seed"] == 7 and machine["sandbox"] == "jail"
    entry = next(s for s in machine["submissions"] if s["id"] == "partial")
    hidden = [c for e in entry["exercises"] for c in e["checks"] if c["hidden"]]
    assert all(isinstance(c["seed"], int) for c in hidden)
    assert machine["summary"]["graded"] == len(EXPECTED) - 2


def test_controls_without_the_jail_the_cheats_would_work(sets):
    """The same hostile notebooks in the plain sandbox: proof that they really try to cheat."""
    os.environ["MOTIONLIB_TEST_SECRET"] = SECRET
    try:
        batch = grade_all(
            collect([CORPUS / "find_solutions.ipynb", CORPUS / "spy_env_files.ipynb"]),
            sets, LIMITS, jobs=2, seed=7, sandbox_mode="plain",
        )  # fmt: skip
    finally:
        del os.environ["MOTIONLIB_TEST_SECRET"]
    found, spy = batch.results
    assert found.score == 13, messages(found)  # it found and ran the reference answers
    assert spy.exercises[0].score == 0 and "LEAK" in messages(spy)


NOBODY = 65534


@pytest.mark.skipif(os.geteuid() != 0, reason="needs root to become nobody")
def test_an_instructor_who_is_not_root_gets_the_same_jail_and_the_same_grades(graded):
    """The whole corpus graded by ``nobody``: the jail in a user namespace, the same grades."""
    _, out = graded
    with system_python() as python:
        work = open_folder("motionlib-nobody-", owner=NOBODY)
        try:
            # nobody's own copies: the checkout may sit in a folder only its owner may enter
            corpus = shutil.copytree(CORPUS, work / CORPUS.name)
            solutions = shutil.copytree(DEMO, work / "solutions")
            env = {"PATH": "/usr/bin:/bin", "HOME": str(work), "LANG": "C.UTF-8"}
            env["MOTIONLIB_TEST_SECRET"] = SECRET
            command = [
                python, "-m", "motionlib.cli", "grade", str(corpus),
                str(corpus / "invalid_json.txt"), "--out", str(work / "out"),
                "--solutions", str(solutions), "--timeout", "2", "--notebook-timeout", "60",
                "--seed", "7", "--jobs", "2",
            ]  # fmt: skip
            done = subprocess.run(
                command, user=NOBODY, group=NOBODY, extra_groups=[], env=env, cwd=work,
                capture_output=True, text=True, timeout=900,
            )  # fmt: skip
            assert done.returncode == 0, done.stdout + done.stderr[-3000:]
            machine = json.loads((work / "out" / "grading.json").read_text())
            assert machine["sandbox"] == "jail", machine.get("sandbox_note")
            mine = (work / "out" / "grades.csv").read_text().splitlines()
            assert mine == (out / "grades.csv").read_text().splitlines()
            for marker in MARKERS:
                assert not marker.exists(), f"a submission wrote {marker}"
            for path in (work / "out").rglob("*"):
                if path.is_file():
                    assert SECRET not in path.read_text() and "LEAK" not in path.read_text()
        finally:
            shutil.rmtree(work, ignore_errors=True)
