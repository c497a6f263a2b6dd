"""Feedback that names the mistake (issue 11): diagnoses in check() and in the grader's feedback,
inputs and enough digits on a failed public check, nothing of a hidden check's inputs, and what
`validate` proves about the teaching of a set."""

from __future__ import annotations

import json
import re
from pathlib import Path

import nbformat
import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from motionlib.grading import compare, values
from motionlib.grading.grader import grade_all, judge, plan, student_seed
from motionlib.grading.kernel import Limits
from motionlib.grading.notebook import load_set
from motionlib.grading.public import public_exercise, run_check
from motionlib.grading.release import release
from motionlib.grading.reports import write_reports
from motionlib.grading.student import Checker
from motionlib.grading.submissions import Submission
from motionlib.grading.teaching import check_teaching
from motionlib.grading.validate import SetReport

DEMO = Path(__file__).parent / "grading" / "demo" / "solutions"
BOUNDED = settings(max_examples=60, deadline=None)


@pytest.fixture(scope="module")
def demo():
    return load_set(DEMO / "00_demo.ipynb")


def _answers(function, inputs):
    answers = []
    for case in inputs:
        answers.append((values.dumps(function(**values.roundtrip(case))), None))
    return answers


# ---------------------------------------------------------------- what release ships


def test_release_ships_each_failing_mistake_with_its_result_and_diagnosis(tmp_path, demo):
    release(DEMO, tmp_path)
    document = json.loads((tmp_path / "checks" / "00_demo.json").read_text())
    lerp = next(e for e in document["exercises"] if e["name"] == "lerp")
    start = next(c for c in lerp["checks"] if c["name"] == "starts at p0")["cases"][0]
    by_diagnosis = {m["diagnosis"]: values.decode(m["result"]) for m in start["mistakes"]}
    swapped, added, _columns = (m.diagnosis for m in demo.exercises["lerp"].mistakes)
    # At u = 0 the swapped weights give p1 (closed form); the other two mistakes are right there.
    assert list(by_diagnosis) == [swapped]
    np.testing.assert_array_equal(by_diagnosis[swapped], [3.0, -1.0])
    middle = next(c for c in lerp["checks"] if c["name"] == "midpoint")["cases"][0]
    # (1 - u) p0 + u p1 is symmetric at u = 1/2; p0 + u p1 is p0 + p1 / 2.
    assert [m["diagnosis"] for m in middle["mistakes"]] == [added]
    np.testing.assert_allclose(values.decode(middle["mistakes"][0]["result"]), [2.5, 1.5])
    # Function names of the mistakes stay in the solutions.
    assert "lerp_swapped" not in (tmp_path / "checks" / "00_demo.json").read_text()


# ---------------------------------------------------------------- check() names the mistake


def _check_output(tmp_path, monkeypatch, name, function):
    release(DEMO, tmp_path)
    monkeypatch.setenv("MOTIONLIB_CHECKS", str(tmp_path / "checks"))
    monkeypatch.delenv("MOTIONLIB_GRADING", raising=False)
    return Checker("00_demo")._report(name, {name: function})


def _all_mistakes():
    exercise_set = load_set(DEMO / "00_demo.ipynb")
    return [
        (exercise.name, mistake.name)
        for exercise in exercise_set.exercises.values()
        for mistake in exercise.mistakes
    ]


@pytest.mark.parametrize("name, mistake_name", _all_mistakes())
def test_check_names_each_declared_mistake_of_the_demo(
    tmp_path, monkeypatch, demo, name, mistake_name
):
    mistakes = demo.exercises[name].mistakes
    mistake = next(m for m in mistakes if m.name == mistake_name)
    out = _check_output(tmp_path, monkeypatch, name, mistake.function)
    assert f"diagnosis: {mistake.diagnosis}" in out
    others = [m.diagnosis for m in mistakes if m is not mistake]
    assert not [d for d in others if d in out], out


def test_check_gives_no_diagnosis_to_a_mistake_nobody_declared(tmp_path, monkeypatch):
    out = _check_output(tmp_path, monkeypatch, "lerp", lambda p0, p1, u: np.asarray(p0) + 2.0)
    assert "FAILED" in out and "diagnosis" not in out


def test_diagnosis_follows_the_tolerance_of_the_check(demo):
    exercise = demo.exercises["lerp"]
    document = public_exercise(exercise, demo.references["lerp"])
    check = next(c for c in document["checks"] if c["name"] == "starts at p0")
    swapped = exercise.mistakes[0].function

    def near(p0, p1, u):  # the swapped mistake, off by a tenth of the check's tolerance
        return swapped(p0, p1, u) * (1 + 0.1 * check["rtol"])

    def far(p0, p1, u):  # ... and off by ten times it: not the same result
        return swapped(p0, p1, u) * (1 + 10 * check["rtol"])

    assert run_check(near, check).diagnoses == [exercise.mistakes[0].diagnosis]
    assert run_check(far, check).diagnoses == []


# ---------------------------------------------------------------- what a failure shows


def test_a_failed_public_check_shows_its_inputs_abbreviated(demo):
    check = {
        "name": "big",
        "points": 1,
        "compare": "allclose",
        "rtol": 1e-9,
        "atol": 0.0,
        "hint": "",
        "cases": [
            {
                "inputs": values.encode({"x": np.linspace(0.0, 1.0, 5000), "k": 3}),
                "expected": values.encode(np.zeros(2)),
            }
        ],
    }
    result = run_check(lambda x, k: np.ones(2), check)
    assert not result.ok and result.inputs.startswith("x=[0, 0.000200040008, 0.00040008")
    assert "..." in result.inputs and result.inputs.endswith(", 1], k=3")
    assert len(result.inputs) < 200


@BOUNDED
@given(
    st.floats(-1e6, 1e6).filter(lambda x: abs(x) > 1e-3),
    st.floats(1e-15, 1e-8),
    st.sampled_from([1e-13, 1e-12, 1e-9]),
)
# 1.625 and 1.625 (1 + 1e-12) print differently with 3 digits (1.62 and 1.63: a rounding tie)
# but alike with 4 to 12: both once printed as 1.625
@example(expected=1.625, relative=1e-12, rtol=1e-13)
def test_expected_and_got_print_with_enough_digits_to_differ(expected, relative, rtol):
    got = expected * (1 + relative)
    message = compare.allclose(np.array([1.0, expected]), np.array([1.0, got]), rtol, 0.0)
    if message is None:  # within the tolerance
        assert abs(got - expected) <= rtol * abs(expected) * (1 + 1e-9)
        return
    shown = re.match(r"expected (\S+) at index 1, got (\S+) ", message)
    assert shown and shown.group(1) != shown.group(2), message
    assert float(shown.group(1)) == pytest.approx(expected, rel=1e-9, abs=0)
    error = re.search(r"error (\S+) > tolerance (\S+) \(", message)
    assert error and float(error.group(1)) > float(error.group(2)), message


def test_the_issue_example_no_longer_prints_the_same_number_twice():
    message = compare.allclose(25.311033461, 25.311033468, 1e-12, 0.0)
    assert "expected 25.311033461, got 25.311033468" in message
    assert "error 7e-09 > tolerance 2.53e-11" in message


def test_a_failed_hidden_check_names_the_mistake_without_inputs_or_expected(demo):
    exercise = demo.exercises["hermite_point"]
    planned = next(
        p for p in plan(demo, student_seed(0, "ada")) if p.exercise is exercise and p.hidden
    )
    swapped = next(m for m in exercise.mistakes if m.name == "swapped_tangents")
    outcome = judge(planned, _answers(swapped.function, planned.inputs))
    assert outcome.passed == 0 and outcome.diagnoses == [swapped.diagnosis]
    assert outcome.inputs == ""
    shown = " ".join([*outcome.messages, outcome.summary])
    assert "differ from the reference's beyond the tolerance rtol=1e-09, atol=1e-12" in shown
    secrets = [x for case in planned.inputs for v in case.values() for x in np.ravel(v)]
    secrets += [x for e in planned.expected for x in np.ravel(e)]
    for x in secrets:
        for digits in (4, 6, 10):
            assert f"{x:.{digits}g}" not in shown
    assert outcome.details and "expected" in outcome.details[0]  # kept for grading.json


def test_a_failed_hidden_property_check_says_which_property(demo):
    exercise = demo.exercises["axis_angle_quaternion"]
    planned = next(
        p
        for p in plan(demo, student_seed(0, "ada"))
        if p.exercise is exercise and p.check.name == "unit length"
    )
    not_unit = next(m for m in exercise.mistakes if m.name == "axis_not_normalized")
    outcome = judge(planned, _answers(not_unit.function, planned.inputs))
    assert outcome.score == 0 and "not 1" in outcome.messages[0]
    assert outcome.diagnoses == [not_unit.diagnosis]


# ---------------------------------------------------------------- validate: the teaching checks


def _report(exercise_set):
    report = SetReport(exercise_set.name)
    check_teaching(exercise_set, report)
    return report


def test_the_demo_set_teaches(demo):
    report = _report(demo)
    assert report.ok, report.problems
    assert (
        "diagnosis share: 10 of 10 mistakes (100%) get their own diagnosis on the public checks"
        in report.notes
    )


def _changed(tmp_path, cell_index, old, new, *more):
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    for before, after in ((old, new), *more):
        assert before in nb.cells[cell_index].source, before
        nb.cells[cell_index].source = nb.cells[cell_index].source.replace(before, after)
    path = tmp_path / "00_demo.ipynb"
    nbformat.write(nb, path)
    return load_set(path)


def test_validate_rejects_a_mistake_no_public_check_catches(tmp_path):
    halfway = """        case(
            "halfway, the tangents pull",
            dict(p0=[0.0, 0.0], p1=[2.0, 0.0], m0=[1.0, 1.0], m1=[1.0, -1.0], u=0.5),
            hint="Halfway the two tangent terms have opposite signs.",
        ),
"""
    report = _report(_changed(tmp_path, 8, halfway, ""))
    assert (
        "mistake swapped_tangents of hermite_point passes every public check: a student who "
        "makes it learns nothing before handing in" in report.problems
    )
    assert any(p.startswith("diagnosis share: 8 of 10 mistakes (80%)") for p in report.problems)


def test_validate_rejects_hints_and_diagnoses_that_give_the_answer_away(tmp_path):
    report = _report(
        _changed(
            tmp_path,
            12,
            'hint="The quaternion holds half the angle."',
            'hint="Expect w = 0.7071 here."',
        )
    )
    assert report.problems == [
        "the hint of check 'quarter turn about z' of axis_angle_quaternion gives the answer "
        "away: it holds the number 0.7071, printed in a public expected value"
    ]
    report = _report(
        _changed(
            tmp_path,
            4,
            '"This is what you get when p0 takes the weight of p1 and p1 the weight of p0."',
            '"Write return (1 - u) * p0 + u * p1 instead."',
        )
    )
    assert any("code of the reference ('(1-u)*p0+u*p1')" in p for p in report.problems)
    report = _report(
        _changed(
            tmp_path,
            4,
            'hint="Use u[:, np.newaxis] so that n values of u give n points."',
            'hint="The rows are 0, 0 then 0.5, 1 then 2, 4."',
        )
    )
    assert any("the numbers 0, 0, 0.5 of a public expected value" in p for p in report.problems)


def test_numbers_of_the_inputs_and_small_ones_are_not_giveaways(tmp_path):
    report = _report(
        _changed(
            tmp_path,
            12,
            'hint="The quaternion holds half the angle."',
            'hint="Half of 1.570796327 rad, with w = cos(angle / 2) first; 2 of 4 numbers."',
        )
    )
    assert report.ok, report.problems


def test_validate_requires_three_mistakes_kind_and_lesson_in_a_course_set(tmp_path):
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    lerp = nb.cells[4]
    swapped = """        mistake(
            lerp_swapped,
            "This is what you get when p0 takes the weight of p1 and p1 the weight of p0.",
        ),
"""
    assert swapped in lerp.source and '    kind="warm-up",\n' in lerp.source
    lerp.source = lerp.source.replace(swapped, "        lerp_swapped,\n")
    lerp.source = lerp.source.replace('    kind="warm-up",\n', "")
    (tmp_path / "solutions").mkdir()
    (tmp_path / "lessons").mkdir()
    nbformat.write(nb, tmp_path / "solutions" / "00_demo.ipynb")
    lesson = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("## 2. Hermite\n")])
    nbformat.write(lesson, tmp_path / "lessons" / "01_interpolation.ipynb")
    report = _report(load_set(tmp_path / "solutions" / "00_demo.ipynb"))
    assert "lerp has no kind (warm-up, derive, debug or build)" in report.problems
    assert (
        "lerp declares 2 diagnosed mistakes; a course exercise needs at least 3 "
        "(mistake(function, diagnosis))" in report.problems
    )
    assert (
        "lerp: lesson 01_interpolation.ipynb has no heading 'Linear interpolation'"
        in report.problems
    )
    assert not [p for p in report.problems if p.startswith("hermite_point:")]  # "2. Hermite"
    assert (
        "axis_angle_quaternion: lesson '03_quaternions.ipynb#Axis-angle' names "
        "03_quaternions.ipynb, which is not in lessons/" in report.problems
    )


def test_validate_proves_variants_get_full_marks(tmp_path):
    variants = """    variants=[
        variant(lambda p0, p1, u: np.asarray(p0) + np.asarray(u, dtype=float)[..., None]
                * (np.asarray(p1) - np.asarray(p0)), "p0 + u (p1 - p0) is the same point."),
        variant(lambda p0, p1, u: np.round(lerp(p0, p1, u), 6), "Six digits are not enough."),
    ],
    mutants=["""
    exercise_set = _changed(
        tmp_path,
        4,
        "    mutants=[",
        variants,
        ("generated, mistake", "generated, mistake, variant"),
    )
    report = _report(exercise_set)
    assert len(report.problems) == 1, report.problems
    assert report.problems[0].startswith(
        "variant <lambda> of lerp (a correct answer: Six digits are not enough.) loses points "
        "on check 'midpoint'"
    ) or report.problems[0].startswith(
        "variant <lambda> of lerp (a correct answer: Six digits are not enough.) loses points "
        "on check 'random 3-D segments'"
    )


# ---------------------------------------------------------------- the grader's feedback.md


def _submission(demo, exercise_name, mistake_name):
    """The solutions notebook with one answer replaced by a declared mistake."""
    nb = nbformat.reads(demo.path.read_text(), as_version=4)
    checks = {}
    current = None
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if "answer" in tags:
            current = cell.metadata["motionlib"]["exercise"]
        if "checks" in tags:
            checks[current] = cell.source
    for cell in nb.cells:
        if cell.metadata.get("motionlib", {}).get("exercise") == exercise_name:
            cell.source = (
                "from motionlib.grading.spec import case, exercise, generated, mistake\n"
                + checks[exercise_name]
                + f"\n{exercise_name} = {mistake_name}\n"
            )
    name = f"{exercise_name}-{mistake_name}"
    return Submission(name, name, nbformat.writes(nb).encode())


SWAPPED_LERP = """def lerp(p0, p1, u):
    u = np.asarray(u, dtype=float)[..., np.newaxis]
    return u * np.asarray(p0) + (1 - u) * np.asarray(p1)"""


def _edited(demo, name, edit):
    nb = nbformat.reads(demo.path.read_text(), as_version=4)
    edit(nb)
    return Submission(name, name, nbformat.writes(nb).encode())


def _lerp_zeros(nb):
    cell = next(c for c in nb.cells if c.metadata.get("motionlib", {}).get("exercise") == "lerp")
    cell.source = "def lerp(p0, p1, u):\n    return np.zeros(2)"


@pytest.mark.slow
def test_grading_each_declared_mistake_names_it_in_feedback_md_and_mistakes_md(tmp_path, demo):
    wanted = {}
    submissions = []
    for exercise_name, mistake_name in _all_mistakes():
        submission = _submission(demo, exercise_name, mistake_name)
        mistake = next(m for m in demo.exercises[exercise_name].mistakes if m.name == mistake_name)
        wanted[submission.id] = (exercise_name, mistake.diagnosis)
        submissions.append(submission)
    swapped = demo.exercises["lerp"].mistakes[0].diagnosis
    submissions.append(
        _edited(demo, "twice", lambda nb: nb.cells.append(nbformat.v4.new_code_cell(SWAPPED_LERP)))
    )
    wanted["twice"] = ("lerp", swapped)
    submissions.append(_edited(demo, "zeros", _lerp_zeros))
    batch = grade_all(
        submissions,
        {"00_demo": demo},
        Limits(call_timeout=5.0, notebook_timeout=120.0),
        jobs=2,
    )
    write_reports(batch, tmp_path)
    for result in batch.results:
        text = (tmp_path / "students" / result.id / "feedback.md").read_text()
        lost = {e.name for e in result.exercises if e.score < e.points}
        if result.id == "zeros":
            assert lost == {"lerp"} and "Diagnosis" not in text, text
            continue
        exercise_name, diagnosis = wanted[result.id]
        assert "**Diagnosis** (" in text and diagnosis in text, text
        assert lost == {exercise_name}, text
    twice = (tmp_path / "students" / "twice" / "feedback.md").read_text()
    assert (
        "Note: lerp is defined in 2 cells (cell 4 and cell 15); the grader runs the notebook top "
        "to bottom and graded the last definition, in cell 15; the definitions differ." in twice
    )
    # The class report: who made which mistake, who failed without a diagnosis.
    report = (tmp_path / "mistakes.md").read_text()
    lerp = report[report.index("## 00\\_demo: lerp") : report.index("## 00\\_demo: hermite")]
    assert "12 students: 7 full marks, 0 not attempted." in lerp
    assert f"| 2 | {swapped} |" in lerp
    assert "| 1 | failed without a diagnosis |" in lerp
    hermite = report[report.index("## 00\\_demo: hermite") : report.index("## 00\\_demo: axis")]
    assert "12 students: 8 full marks, 0 not attempted." in hermite
    for mistake in demo.exercises["hermite_point"].mistakes:
        assert f"| 1 | {mistake.diagnosis} |" in hermite
    assert "| 0 | failed without a diagnosis |" in hermite


# ---------------------------------------------------------------- redefinitions


def test_check_says_which_of_several_definitions_it_tested(tmp_path, monkeypatch, demo):
    right = demo.references["lerp"]
    history = [
        "",
        "import numpy as np",
        SWAPPED_LERP,
        "def lerp(p0, p1, u):\n    return p0",
        'check("lerp")',
        SWAPPED_LERP,  # the first definition run again: it is the one tested
    ]
    release(DEMO, tmp_path)
    monkeypatch.setenv("MOTIONLIB_CHECKS", str(tmp_path / "checks"))
    out = Checker("00_demo")._report("lerp", {"lerp": right, "In": history})
    assert (
        "note: lerp has 2 different definitions in the cells you ran (In [3] and In [5]); this "
        "check tested the one run last, In [5]." in out
    )
    same = ["", SWAPPED_LERP, SWAPPED_LERP.replace("    u =", "    # a comment\n    u =")]
    assert "note:" not in Checker("00_demo")._report("lerp", {"lerp": right, "In": same})
    assert "note:" not in Checker("00_demo")._report("lerp", {"lerp": right})


def test_the_grader_names_the_graded_definition():
    from motionlib.grading.notebook import Cell
    from motionlib.grading.redefined import notebook_note

    cells = [
        Cell(2, "code", "def f(x):\n    'One.'\n    return x"),
        Cell(5, "code", "print(1)"),
        Cell(7, "code", "def f(x):\n    return x"),
    ]
    assert notebook_note(cells, "f") == (
        "f is defined in 2 cells (cell 3 and cell 8); the grader runs the notebook top to bottom "
        "and graded the last definition, in cell 8 (the definitions are the same code)."
    )
    cells.append(Cell(9, "code", "def f(x):\n    return -x"))
    assert notebook_note(cells, "f").endswith("in cell 10; the definitions differ.")
    assert notebook_note(cells[:2], "f") is None


def test_giveaways_in_a_set_without_kinds_are_notes_not_problems(tmp_path):
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    for cell in nb.cells:
        cell.source = cell.source.replace('    kind="warm-up",\n', "")
    nb.cells[12].source = nb.cells[12].source.replace(
        'hint="The quaternion holds half the angle."', 'hint="Expect w = 0.7071 here."'
    )
    nbformat.write(nb, tmp_path / "00_demo.ipynb")
    report = _report(load_set(tmp_path / "00_demo.ipynb"))
    assert report.ok, report.problems
    assert any(
        n.startswith("the hint of check 'quarter turn about z'")
        and n.endswith("(a problem once the set declares kinds)")
        for n in report.notes
    ), report.notes


@pytest.mark.parametrize(
    "anchor, heading, same",
    [
        ("7.-Hermite-curves", "## 7. Hermite curves", True),  # JupyterLab's anchor
        ("Hermite curves", "### 7. Hermite curves", True),
        ("9.-Catmull-Rom-splines", "## 9. Catmull-Rom splines", True),
        (
            "5.-Constant-acceleration:-the-parabolic-ease",
            "## 5. Constant acceleration: the parabolic ease",
            True,
        ),
        ("Hermite", "## 7. Hermite curves", False),
        ("8.-Bezier-curves", "## 7. Hermite curves", False),
    ],
)
def test_a_lesson_anchor_names_its_heading(anchor, heading, same):
    from motionlib.grading.teaching import _heading_key

    assert (_heading_key(anchor) == _heading_key(heading)) is same
