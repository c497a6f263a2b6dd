"""`motionlib validate` accepts a sound exercise set and names what is wrong with a broken one."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import nbformat
import numpy as np
import pytest

from motionlib.grading import seedworker, values
from motionlib.grading import validate as validate_module
from motionlib.grading.grader import judge, plan, student_seed
from motionlib.grading.kernel import Limits
from motionlib.grading.notebook import load_sets
from motionlib.grading.validate import (
    STUDENTS,
    SetReport,
    check_automatic_mutants,
    check_seeds,
    seed_ids,
    validate,
)

DEMO = Path(__file__).parent / "grading" / "demo" / "solutions"
FAST = Limits(call_timeout=5.0, notebook_timeout=60.0)

SOLUTION = '''def smoothstep(t):
    """The ease-in/ease-out curve 3 t^2 - 2 t^3."""
    ### BEGIN SOLUTION
    t = np.asarray(t, dtype=float)
    return 3 * t**2 - 2 * t**3
    ### END SOLUTION'''


def variant(folder: Path, name: str, answer: str = SOLUTION, mutants: str = "[too_steep]") -> None:
    """A copy of the demo set 01_more named ``name``, with its answer and mutants replaced."""
    nb = nbformat.read(DEMO / "01_more.ipynb", as_version=4)
    nb.metadata["motionlib"]["exercise_set"] = name
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        if "setup" in tags:
            cell.source = cell.source.replace("01_more", name)
        if "answer" in tags:
            cell.source = answer
        if "checks" in tags:
            cell.source = cell.source.replace("mutants=[too_steep]", f"mutants={mutants}")
    nbformat.write(nb, folder / f"{name}.ipynb")


def with_checks(folder: Path, name: str, checks: str) -> None:
    """A copy of the demo set 01_more named ``name`` whose checks cell is ``checks``."""
    variant(folder, name)
    path = folder / f"{name}.ipynb"
    nb = nbformat.read(path, as_version=4)
    cell = next(c for c in nb.cells if "checks" in c.metadata.get("tags", []))
    cell.source = checks
    nbformat.write(nb, path)


CHECKS = """from motionlib.grading.spec import case, exercise, generated


def random_times(rng):
    return dict(t=rng.uniform(size=8))


def too_steep(t):
    t = np.asarray(t, dtype=float)
    return 3 * t**2 - t**3


{extra}

exercise(
    "smoothstep",
    public=[case("starts at 0", dict(t=0.0)), case("half way", dict(t=0.5))],
    hidden=[generated("random times", random_times, count=5, points=2), {hidden}],
    mutants=[too_steep],{library}
)
"""

# A property a correct answer fails for about one student id in a hundred (like set 04's
# "banks without flipping" did): it holds except where a drawn time is within 2.5e-4 of 1.
FLAKY = CHECKS.format(
    extra="""def never_near_one(inputs, result):
    if np.max(inputs["t"]) > 1 - 2.5e-4:
        return "a time too close to 1"
    return None
""",
    hidden='generated("bounded", random_times, count=5, property=never_near_one)',
    library="",
)
# A property that zeros and the echoed times satisfy: it earns them a hidden point.
LOOSE = CHECKS.format(
    extra="""def in_unit_interval(inputs, result):
    result = np.asarray(result, dtype=float)
    return None if np.all((0 <= result) & (result <= 1)) else "a value outside [0, 1]"
""",
    hidden='generated("stays in [0, 1]", random_times, count=5, property=in_unit_interval)',
    library="",
)


@pytest.fixture
def workers_always(monkeypatch):
    """The seed check shares its ids out among workers however quick one process would be."""
    monkeypatch.setattr(validate_module, "WORKERS_AFTER", 0.0)


def test_the_demo_sets_are_sound(workers_always):
    report = validate(DEMO, FAST)  # the seed check in two worker processes (jobs=2)
    assert report.ok, report.text()
    text = report.text()
    assert "00_demo: sound" in text and "01_more: sound" in text
    assert "the solutions get full marks (13/13, sandbox jail)" in text
    assert 'the untouched exercises get 0, every case "not implemented yet"' in text
    assert "each of the 4 hidden checks fails a mutant" in text
    # the reference under 500 student seeds, and the automatic mutants, per set
    assert text.count("the reference gets full marks on the hidden checks for each of 500") == 2
    assert "automatic mutants caught: 12 of 12" in text  # 00_demo: 4 hidden checks x 3
    assert "automatic mutants caught: 3 of 3" in text  # 01_more


def test_a_property_that_fails_the_reference_for_a_few_students_is_caught(tmp_path):
    with_checks(tmp_path, "06_flaky", FLAKY)
    (exercise_set,) = load_sets(tmp_path).values()
    # the three pseudo-students of the mutant check do not meet it ...
    for student in STUDENTS:
        planned = plan(exercise_set, student_seed(0, student))
        assert all(judge(p, [(values.dumps(e), None) for e in p.expected]).score == p.check.points
                   for p in planned)  # fmt: skip
    # ... 500 student ids do, and each failing id is counted
    report = SetReport("06_flaky")
    check_seeds(exercise_set, report)
    (problem,) = report.problems
    assert "the reference loses points on hidden check 'bounded' of smoothstep" in problem
    assert "of 500 student ids" in problem and "a time too close to 1" in problem
    failing = int(problem.split(" for ")[1].split(" of ")[0])
    assert 1 <= failing <= 25  # about 1 in 100 (0.5 %..5 %), not every id
    assert seed_ids()[0] == "Jane Doe" and len(set(seed_ids())) == 500


def test_the_seed_check_in_workers_reports_what_one_process_reports(tmp_path, workers_always):
    jobs = 3  # three runs of the ids to put back in order (490 ids: 164, 163 and 163)
    with_checks(tmp_path, "06_flaky", FLAKY)
    variant(tmp_path, "02_sound")
    for exercise_set in load_sets(tmp_path).values():
        alone, shared = SetReport(exercise_set.name), SetReport(exercise_set.name)
        check_seeds(exercise_set, alone)
        check_seeds(exercise_set, shared, jobs=jobs)
        # the same sentences: how many ids of 500 lose points, the first three, the reason
        assert (shared.problems, shared.notes) == (alone.problems, alone.notes)
        if exercise_set.name == "06_flaky":
            assert len(alone.problems) == 1 and "of 500 student ids (e.g. " in alone.problems[0]
        else:
            assert alone.notes and not alone.problems


def test_the_ids_are_cut_into_contiguous_runs_of_nearly_equal_length():
    ids = seed_ids(11)
    parts = seedworker.runs(ids, 3)
    assert [len(p) for p in parts] == [4, 4, 3] and [i for p in parts for i in p] == ids
    assert seedworker.runs(ids[:2], 5) == [[ids[0]], [ids[1]]]
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="jobs must be a positive integer"):
            seedworker.runs(ids, bad)


def test_a_quick_seed_check_stays_in_one_process(tmp_path, monkeypatch):
    variant(tmp_path, "02_sound")
    (exercise_set,) = load_sets(tmp_path).values()

    def no_workers(*args, **kwargs):
        raise AssertionError("a seed check of well under a second started workers")

    monkeypatch.setattr(seedworker, "losses_in_workers", no_workers)
    report = SetReport("02_sound")
    check_seeds(exercise_set, report, jobs=2)
    assert report.notes and not report.problems


def test_a_worker_that_fails_is_a_problem_of_the_report_with_its_reason(
    tmp_path, monkeypatch, workers_always
):
    variant(tmp_path, "02_sound")
    (exercise_set,) = load_sets(tmp_path).values()
    # the notebook changed after it was loaded: the workers refuse, and say so
    path = tmp_path / "02_sound.ipynb"
    path.write_text(path.read_text().replace("ease-in/ease-out", "ease in, ease out"))
    report = SetReport("02_sound")
    check_seeds(exercise_set, report, count=20, jobs=2)
    (problem,) = report.problems
    # (the first ten ids run in process, the other ten in two workers)
    assert "the seed check of 5 student ids ('student-0009' to 'student-0013')" in problem
    assert "failed in a worker process (exit status 2)" in problem
    assert "is not the set being validated: it changed after validate loaded it" in problem
    assert not report.notes
    # a worker that ends well but writes no result
    monkeypatch.setattr(seedworker, "_run", lambda job, env: (0, "not json", ""))
    report = SetReport("02_sound")
    check_seeds(exercise_set, report, count=14, jobs=2)
    assert report.problems == [
        "the seed check of 2 student ids ('student-0009' to 'student-0010'): its worker process "
        "wrote no result ('not json')"
    ]


def test_constants_and_echoes_earning_a_hidden_point_are_reported(tmp_path):
    with_checks(tmp_path, "07_loose", LOOSE)
    (exercise_set,) = load_sets(tmp_path).values()
    report = SetReport("07_loose")
    check_automatic_mutants(exercise_set, report)
    text = "\n".join(report.problems)
    assert (
        "hidden check 'stays in [0, 1]' of smoothstep gives 1/1 points to an answer that "
        "returns zeros of the expected shape" in text
    )
    assert "returns the first argument (t) unchanged" in text
    assert "the first public expected value" not in text  # a scalar where 8 values are due
    assert len(report.problems) == 2
    assert "automatic mutants caught: 4 of 6" in report.notes[-1]


def test_the_demo_property_once_let_a_constant_quaternion_earn_its_point(tmp_path):
    """The demo's "unit length" property accepted any unit quaternion (the issue's example);
    it now also asks for the vector part along the axis. The old property is caught."""
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    cell = next(c for c in nb.cells if "def is_unit" in c.source)
    start = cell.source.index("def is_unit")
    end = cell.source.index("def full_angle")
    cell.source = (
        cell.source[:start]
        + (
            "def is_unit(inputs, result):\n"
            "    norm = float(np.linalg.norm(np.asarray(result, dtype=float)))\n"
            "    return None if abs(norm - 1) < 1e-9 else 'not unit'\n\n\n"
        )
        + cell.source[end:]
    )
    nbformat.write(nb, tmp_path / "00_demo.ipynb")
    exercise_set = load_sets(tmp_path)["00_demo"]
    report = SetReport("00_demo")
    check_automatic_mutants(exercise_set, report)
    assert report.problems == [
        "hidden check 'unit length' of axis_angle_quaternion gives 1/1 points to an answer that "
        "returns the first public expected value, always (5 of 5 cases pass for validate-1): "
        "constants and echoes must earn no hidden point"
    ]


@pytest.fixture(scope="module")
def broken(tmp_path_factory):
    folder = tmp_path_factory.mktemp("broken")
    # a mutant that is the right answer: no hidden check can catch it
    variant(
        folder, "02_useless", mutants="[lambda t: 3 * np.asarray(t) ** 2 - 2 * np.asarray(t) ** 3]"
    )
    # hidden checks and no mutant at all
    variant(folder, "03_unproved", mutants="[]")
    # a reference with noise: not deterministic, and the solutions lose hidden points
    noisy = SOLUTION.replace("return 3 * t**2", "return np.random.uniform(0, 1e-3) + 3 * t**2")
    variant(folder, "04_noisy", answer=noisy)
    # code outside the solution region answers the first public check even when untouched
    leaky = SOLUTION.replace(
        "    ### BEGIN SOLUTION",
        "    if np.all(np.asarray(t) == 0):\n        return 0.0\n    ### BEGIN SOLUTION",
    )
    variant(folder, "05_leaky", answer=leaky)
    with_checks(folder, "06_flaky", FLAKY)
    with_checks(folder, "07_loose", LOOSE)
    return folder, validate(folder, FAST)


def test_validate_names_each_unsound_set(broken):
    _, report = broken
    assert not report.ok
    verdicts = {s.name: s.ok for s in report.sets}
    assert verdicts == {
        "02_useless": False,
        "03_unproved": False,
        "04_noisy": False,
        "05_leaky": False,
        "06_flaky": False,
        "07_loose": False,
    }
    text = report.text()
    assert "06_flaky: NOT SOUND" in text and "of 500 student ids" in text
    assert (
        "07_loose: NOT SOUND" in text and "constants and echoes must earn no hidden point" in text
    )


def test_a_hidden_check_that_no_mutant_fails_is_reported(broken):
    _, report = broken
    useless = next(s for s in report.sets if s.name == "02_useless")
    assert any(
        "hidden check 'random times' of smoothstep fails none of its mutants" in p
        for p in useless.problems
    )
    assert any("passes every hidden check" in n for n in useless.notes)
    unproved = next(s for s in report.sets if s.name == "03_unproved")
    assert unproved.problems == [
        "smoothstep has hidden checks but no mutants to prove they can fail"
    ]


def test_a_noisy_reference_and_a_leaky_stub_are_reported(broken):
    _, report = broken
    noisy = next(s for s in report.sets if s.name == "04_noisy")
    assert any("is not deterministic" in p for p in noisy.problems)
    assert any("the solutions lose points on smoothstep" in p for p in noisy.problems)
    leaky = next(s for s in report.sets if s.name == "05_leaky")
    assert leaky.problems and all(
        "untouched exercises do not fail cleanly" in p for p in leaky.problems
    )
    assert "starts at 0" in leaky.problems[0]


def test_validate_command_exit_status(broken):
    folder, _ = broken
    command = [sys.executable, "-m", "motionlib.cli", "validate", "--solutions"]
    # one unsound set is enough for the exit status (the fixture's report covers all six):
    # --set validates it alone
    chosen = [*command, str(folder), "--set", "02_useless"]
    bad = subprocess.run(chosen, capture_output=True, text=True, timeout=300)
    assert bad.returncode == 1 and "02_useless: NOT SOUND" in bad.stdout, bad.stdout + bad.stderr
    assert "03_unproved" not in bad.stdout, "--set validated the other sets too"
    good = subprocess.run([*command, str(DEMO)], capture_output=True, text=True, timeout=300)
    assert good.returncode == 0 and "00_demo: sound" in good.stdout, good.stdout + good.stderr


COURSE_SOLUTIONS = Path(__file__).resolve().parent.parent / "solutions"
COURSE_SETS = sorted(p.stem for p in COURSE_SOLUTIONS.glob("[0-9][0-9]_*.ipynb"))


@pytest.mark.slow
@pytest.mark.spread
@pytest.mark.parametrize("name", COURSE_SETS)
def test_the_course_exercise_sets_are_sound(name):
    """One set per test, so that a parallel run spreads the five over its workers (whose
    cores are busy: the seed check stays in the test's process; the workers' reports are
    tested above)."""
    report = validate(COURSE_SOLUTIONS, only=[name], seed_jobs=1)
    assert [s.name for s in report.sets] == [name]
    assert report.ok, report.text()


def test_the_course_has_its_five_exercise_sets():
    assert len(COURSE_SETS) == 5, COURSE_SETS


def test_validate_only_some_sets_names_an_unknown_one(tmp_path):
    report = validate(DEMO, FAST, only=["00_demo", "07_missing"])
    assert not report.ok and "no exercise set 07_missing" in report.text()
    assert "00_demo" in report.text()


LIBRARY = """
    library="from motionlib.curves.bezier import bernstein\\nb = bernstein(3, t)\\nreturn b[..., 2] + b[..., 3]","""
ANSWERING = """
    library="t = np.asarray(t, dtype=float)\\nreturn 3 * t**2 - 2 * t**3","""


@pytest.fixture(scope="module")
def library_sets(tmp_path_factory):
    folder = tmp_path_factory.mktemp("library")
    hidden = 'generated("more times", random_times, count=3)'
    # smoothstep is 3 t^2 - 2 t^3 = B_2,3(t) + B_3,3(t): motionlib.curves answers it
    with_checks(folder, "08_library", CHECKS.format(extra="", hidden=hidden, library=LIBRARY))
    # a "library" answer that does not need the library at all: it must be caught earning
    with_checks(folder, "09_answering", CHECKS.format(extra="", hidden=hidden, library=ANSWERING))
    return validate(folder, FAST)


def test_a_library_answer_is_graded_in_the_sandbox_and_earns_nothing(library_sets):
    """Needs the sandbox's `modules` (INTERFACES.md part 2): the set declares none, so the
    graded kernel cannot import motionlib.curves and the library answer earns 0."""
    report = next(s for s in library_sets.sets if s.name == "08_library")
    assert report.ok, library_sets.text()
    assert "library answers earn 0 points: smoothstep" in report.notes


def test_a_library_answer_that_earns_points_is_reported(library_sets):
    report = next(s for s in library_sets.sets if s.name == "09_answering")
    assert report.problems == [
        "an answer of smoothstep that calls motionlib's own implementation earns 5/5 points: "
        "the graded kernel must not reach the library's answer (declare fewer modules)"
    ]


def test_zeros_of_the_expected_shape_never_echo_the_expected_value():
    from motionlib.grading.validate import _zeros

    assert _zeros("C1") == "" and _zeros({"kind": "G1", "gap": 0.5}) == {"kind": "", "gap": 0.0}
    assert _zeros([True, 3, (2.5, np.ones(2))])[:2] == [False, 0]
    assert np.array_equal(_zeros([True, 3, (2.5, np.ones(2))])[2][1], np.zeros(2))
    assert _zeros(np.arange(3)).dtype == np.arange(3).dtype and not _zeros(np.arange(3)).any()
