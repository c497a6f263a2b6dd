"""``motionlib validate``: prove that each exercise set is sound before students see it.

For every ``solutions/NN_topic.ipynb``:

1. the solutions notebook itself, graded by the real grader (sandboxed kernel, hidden checks on
   randomized inputs), gets full marks on every check;
2. the released exercise notebook, untouched, gets zero on every check, each case failing with
   "not implemented yet";
3. every hidden check can fail: for each one, some mutant (a deliberately wrong answer declared
   with ``mutants=``) loses points on it, for each of a few students' inputs;
4. the reference answers are deterministic: the same seed gives the same expected values;
5. the reference gets full marks for every student id: graded here, in process, against itself
   through the same comparisons and properties, with the hidden inputs of :data:`SEEDS`
   student ids (a property that a correct answer fails for 1 id in 100 is caught);
6. constants and echoes earn no hidden point: three automatic mutants per exercise (the first
   public case's expected value, always; the first argument, unchanged; zeros shaped like the
   expected value) earn 0 on every hidden check, for each pseudo-student;
7. the library does not answer the exercise: an exercise declared with ``library=`` (the body
   of an answer that calls motionlib's own implementation) is graded with that answer by the
   real grader, in the real sandbox, and must earn 0 points.
8. the teaching checks of :mod:`motionlib.grading.teaching`: kinds, lessons and diagnosed
   mistakes of course sets, every mistake caught by a public check, the diagnosis share, no hint
   that gives the answer away, variants with full marks.

Mutants are the instructor's code and run here, in the grader's process, through the same
comparison as students' results.
"""

from __future__ import annotations

import inspect
import json
import textwrap
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import seedworker, values
from .calling import call, encoded_answers
from .grader import (
    GraderError,
    Planned,
    Result,
    _reference,
    grade_all,
    judge,
    plan,
    student_seed,
)
from .kernel import Limits
from .notebook import ExerciseSet, NotebookError, load_sets
from .release import exercise_notebook
from .seedworker import Lost
from .spec import Check, Exercise, case_seed
from .student import points_text
from .submissions import Submission
from .teaching import check_teaching

#: Pseudo-students whose hidden inputs each mutant is tried on.
STUDENTS = ("validate-1", "validate-2", "validate-3")
#: Student ids whose hidden inputs the reference is graded on, at least (point 5).
SEEDS = 500
#: Ids that once found a flaky check, always among those tried.
KNOWN_IDS = ("Jane Doe",)
#: The seed check runs this many ids in process first, to time them ...
LEAD = 10
#: ... and shares the rest out among worker processes only when one process would need more
#: seconds than this for them: a worker takes about a second to start and load its set.
WORKERS_AFTER = 5.0


@dataclass
class SetReport:
    """What validation found for one exercise set."""

    name: str
    problems: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.problems


@dataclass
class Report:
    sets: list[SetReport]
    error: str = ""

    @property
    def ok(self) -> bool:
        return not self.error and bool(self.sets) and all(s.ok for s in self.sets)

    def text(self) -> str:
        if self.error:
            return f"validation failed: {self.error}"
        if not self.sets:
            return "validation failed: no exercise sets found"
        lines = []
        for report in self.sets:
            lines.append(f"{report.name}: {'sound' if report.ok else 'NOT SOUND'}")
            lines += [f"  ok: {note}" for note in report.notes]
            lines += [f"  PROBLEM: {problem}" for problem in report.problems]
        return "\n".join(lines)


def check_mutants(exercise_set: ExerciseSet, report: SetReport) -> None:
    """Every hidden check loses points on some mutant, for every pseudo-student."""
    plans = {student: plan(exercise_set, student_seed(0, student)) for student in STUDENTS}
    hidden_count = uncaught = 0
    for exercise in exercise_set.exercises.values():
        if exercise.hidden and not exercise.mutants:
            report.problems.append(
                f"{exercise.name} has hidden checks but no mutants to prove they can fail"
            )
            continue
        for check in exercise.hidden:
            hidden_count += 1
            caught_by = []
            for mutant in exercise.mutants:
                caught = True
                for planned_all in plans.values():
                    planned = next(
                        p for p in planned_all if p.exercise is exercise and p.check is check
                    )
                    outcome = judge(planned, encoded_answers(mutant, planned.inputs))
                    caught = caught and outcome.score < outcome.points
                if caught:
                    caught_by.append(getattr(mutant, "__name__", "a mutant"))
            if not caught_by:
                uncaught += 1
                report.problems.append(
                    f"hidden check {check.name!r} of {exercise.name} fails none of its mutants: "
                    "it cannot be shown to catch a wrong answer"
                )
        for mutant in exercise.mutants:
            name = getattr(mutant, "__name__", "a mutant")
            lost = False
            for planned_all in plans.values():
                for planned in planned_all:
                    if planned.exercise is exercise and planned.hidden:
                        outcome = judge(planned, encoded_answers(mutant, planned.inputs))
                        lost = lost or outcome.score < outcome.points
            if not lost:
                report.notes.append(f"mutant {name} of {exercise.name} passes every hidden check")
    if hidden_count and not uncaught:
        report.notes.append(f"each of the {hidden_count} hidden checks fails a mutant")


def check_determinism(exercise_set: ExerciseSet, report: SetReport) -> None:
    first, second = plan(exercise_set, 12345), plan(exercise_set, 12345)
    for a, b in zip(first, second, strict=True):
        if values.dumps(a.expected) != values.dumps(b.expected):
            report.problems.append(
                f"the reference of {a.exercise.name} is not deterministic on check {a.check.name!r}"
            )
    if not report.problems:
        report.notes.append("the reference answers are deterministic")


# ------------------------------------------------------------------ 5. every student id


def _raises(reference: Callable[..., Any], check: Check, seed: int) -> str | None:
    """Why ``reference`` fails on some case of the compare-based ``check`` drawn with ``seed``.

    The reference compared with itself always agrees, so for a check without a property only
    an exception of the reference can lose a point: the inputs are drawn exactly as
    :meth:`~motionlib.grading.spec.Check.cases` draws them (same generator, same ``rng``
    sequence), without the codec's round trip, which dominates the cost and changes no value.
    """
    rng = np.random.default_rng(seed)
    for _ in range(check.count):
        _, error = call(reference, check.generator(rng))
        if error is not None:
            return f"the reference raises on one of its cases: {error}"
    return None


def _hidden_property_plan(exercise_set: ExerciseSet, seed: int, fixed: bool) -> list[Planned]:
    """The hidden property checks of one student (``fixed``: also those on fixed inputs)."""
    planned = []
    for exercise in exercise_set.exercises.values():
        reference = exercise_set.references[exercise.name]
        for check in exercise.hidden:
            if check.property is None or not (check.is_generated or fixed):
                continue  # fixed inputs are the same for every student: tried once
            check_seed = case_seed(seed, exercise.name, check.name)
            inputs = check.cases(check_seed)
            expected = [_reference(reference, exercise, check, i) for i in inputs]
            used = check_seed if check.is_generated else None
            planned.append(Planned(exercise, check, True, used, inputs, expected))
    return planned


def seed_ids(count: int = SEEDS) -> list[str]:
    """The ``count`` student ids the reference is graded under: the known ones, then more."""
    return [*KNOWN_IDS, *(f"student-{i:04d}" for i in range(max(count - len(KNOWN_IDS), 0)))]


def seed_losses(exercise_set: ExerciseSet, ids: Sequence[str], first: bool = True) -> Lost:
    """Where the reference loses hidden points under each of ``ids`` (see :func:`check_seeds`).

    ``first``: ``ids`` starts with the first id of the check, whose property checks on fixed
    inputs (the same for every student) are tried too.
    """
    lost: Lost = {}
    compared = [
        (exercise, check)
        for exercise in exercise_set.exercises.values()
        for check in exercise.hidden
        if check.property is None and check.is_generated
    ]
    for number, ident in enumerate(ids):
        seed = student_seed(0, ident)
        for exercise, check in compared:
            reference = exercise_set.references[exercise.name]
            error = _raises(reference, check, case_seed(seed, exercise.name, check.name))
            if error is not None:
                lost.setdefault((exercise.name, check.name), []).append((ident, error))
        try:
            planned_all = _hidden_property_plan(exercise_set, seed, fixed=first and number == 0)
        except GraderError as exc:
            lost.setdefault(("", str(exc)), []).append((ident, str(exc)))
            continue
        for planned in planned_all:
            # expected values have been through the codec once (values.roundtrip): another
            # round trip gives a fresh copy, equal to what loads(dumps(...)) would give
            outcome = judge(planned, [(e, None) for e in planned.expected], values.roundtrip)
            if outcome.score < outcome.points:
                key = (planned.exercise.name, planned.check.name)
                lost.setdefault(key, []).append((ident, outcome.summary))
    return lost


def check_seeds(
    exercise_set: ExerciseSet, report: SetReport, count: int = SEEDS, jobs: int = 1
) -> None:
    """The reference earns every hidden point under ``count`` student ids (batch seed 0).

    Each id's hidden inputs are drawn as the grader draws them, the reference's own results are
    the answers, and :func:`~motionlib.grading.grader.judge` compares them with themselves or
    runs the property: a case the reference fails, or raises on, is a defect of the check.

    ``jobs`` > 1 shares the ids after the first :data:`LEAD` out among that many worker
    processes (:mod:`motionlib.grading.seedworker`) when the first ones say that one process
    would take more than :data:`WORKERS_AFTER` seconds for the rest; each worker loads the set
    again from its notebook, ``exercise_set.path``, which must still hold the same set (else
    the report says so). The report is the same however the ids were shared out.
    """
    ids = seed_ids(count)
    started = time.perf_counter()
    lost = seed_losses(exercise_set, ids[:LEAD])
    rest = ids[LEAD:]
    per_id = (time.perf_counter() - started) / max(len(ids[:LEAD]), 1)
    if jobs > 1 and len(rest) > 1 and per_id * len(rest) > WORKERS_AFTER:
        try:
            more = seedworker.losses_in_workers(exercise_set, rest, jobs, first=False)
        except seedworker.WorkerError as exc:
            report.problems.append(str(exc))
            return
    else:
        more = seed_losses(exercise_set, rest, first=False)
    for key, where in more.items():
        lost.setdefault(key, []).extend(where)
    for (exercise, check), where in lost.items():
        examples = ", ".join(repr(ident) for ident, _ in where[:3])
        if not exercise:
            report.problems.append(
                f"for {len(where)} of {len(ids)} student ids (e.g. {examples}) {check}"
            )
            continue
        report.problems.append(
            f"the reference loses points on hidden check {check!r} of {exercise} for "
            f"{len(where)} of {len(ids)} student ids (e.g. {examples}): {where[0][1]}"
        )
    if not lost:
        report.notes.append(
            f"the reference gets full marks on the hidden checks for each of {len(ids)} "
            "student seeds tried"
        )


# ------------------------------------------------------------------ 6. constants and echoes


def _zeros(value: Any) -> Any:
    """Zeros shaped like ``value``: arrays, numbers and booleans, inside lists and dicts.

    A string becomes ``""`` (an empty answer, never the expected string itself).
    """
    if isinstance(value, str):
        return ""
    if isinstance(value, np.ndarray):
        return np.zeros_like(value)
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float, complex)):
        return type(value)(0)
    if isinstance(value, (list, tuple)):
        return type(value)(_zeros(v) for v in value)
    if isinstance(value, dict):
        return {k: _zeros(v) for k, v in value.items()}
    return value


Answers = list[tuple["str | None", "str | None"]]


def _encoded(result: Any) -> tuple[str | None, str | None]:
    try:
        return values.dumps(result), None
    except Exception as exc:
        return None, f"cannot be encoded ({exc})"


def automatic_answers(
    exercise_set: ExerciseSet, exercise: Exercise
) -> dict[str, Callable[[Planned], Answers]]:
    """The automatic mutants of ``exercise``, each as its answers to a planned check.

    ``"the first public expected value, always"`` returns the expected value of the first
    public case (of the first hidden one when there is no public check) whatever it is given;
    ``"the first argument (name) unchanged"`` echoes the reference's first parameter;
    ``"zeros of the expected shape"`` returns zeros shaped like each case's expected value.
    """
    reference = exercise_set.references[exercise.name]
    first_check = (exercise.public or exercise.hidden)[0]
    constant = _reference(reference, exercise, first_check, first_check.cases()[0])
    parameters = list(inspect.signature(reference).parameters)
    mutants: dict[str, Callable[[Planned], Answers]] = {
        "the first public expected value, always": lambda p: [_encoded(constant)] * len(p.inputs),
        "zeros of the expected shape": lambda p: [_encoded(_zeros(e)) for e in p.expected],
    }
    if parameters:
        first = parameters[0]
        mutants[f"the first argument ({first}) unchanged"] = lambda p: [
            _encoded(inputs.get(first)) for inputs in p.inputs
        ]
    return mutants


def check_automatic_mutants(exercise_set: ExerciseSet, report: SetReport) -> None:
    """Every hidden check gives 0 points to each automatic mutant, for every pseudo-student."""
    plans = {student: plan(exercise_set, student_seed(0, student)) for student in STUDENTS}
    tried = caught = 0
    for exercise in exercise_set.exercises.values():
        if not exercise.hidden:
            continue
        mutants = automatic_answers(exercise_set, exercise)
        for check in exercise.hidden:
            for label, answers in mutants.items():
                tried += 1
                earned = []
                for student, planned_all in plans.items():
                    planned = next(
                        p for p in planned_all if p.exercise is exercise and p.check is check
                    )
                    outcome = judge(planned, answers(planned))
                    if outcome.score > 0:
                        earned.append((student, outcome))
                if not earned:
                    caught += 1
                    continue
                student, outcome = earned[0]
                report.problems.append(
                    f"hidden check {check.name!r} of {exercise.name} gives "
                    f"{points_text(outcome.score)}/{points_text(outcome.points)} points to an "
                    f"answer that returns {label} ({outcome.passed} of {outcome.cases} cases "
                    f"pass for {student}): constants and echoes must earn no hidden point"
                )
    if tried:
        report.notes.append(
            f"automatic mutants caught: {caught} of {tried} (a constant, the first argument "
            "and zeros, on each hidden check)"
        )


# ------------------------------------------------------------------ 7. the library's answers


def library_notebook(exercise_set: ExerciseSet, exercise: Exercise, body: str) -> bytes:
    """The released notebook with a last cell defining ``exercise`` as ``body`` (library call)."""
    reference = exercise_set.references[exercise.name]
    signature = inspect.signature(reference)
    plain = signature.replace(
        parameters=[p.replace(annotation=p.empty) for p in signature.parameters.values()],
        return_annotation=signature.empty,
    )
    source = f"def {exercise.name}{plain}:\n" + textwrap.indent(textwrap.dedent(body), "    ")
    notebook = json.loads(exercise_notebook(exercise_set))
    notebook["cells"].append(
        {"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": [],
         "source": source}
    )  # fmt: skip
    return json.dumps(notebook).encode()


def library_submissions(exercise_set: ExerciseSet) -> list[Submission]:
    """One submission per exercise declared with ``library=``: its answer calls motionlib."""
    found = []
    for exercise in exercise_set.exercises.values():
        body = getattr(exercise, "library", None)
        if body:
            data = library_notebook(exercise_set, exercise, body)
            label = f"{exercise_set.name}/library/{exercise.name}"
            found.append(Submission(label, f"library answer of {exercise.name}", data))
    return found


def check_library(exercise_set: ExerciseSet, results: list[Result], report: SetReport) -> None:
    """Each library answer earns 0 points on its exercise in the real grader's sandbox."""
    prefix = f"{exercise_set.name}/library/"
    clean = []
    for result in (r for r in results if r.id.startswith(prefix)):
        name = result.id[len(prefix) :]
        if result.status != "graded":
            report.problems.append(
                f"the library answer of {name} was not graded: {result.status} {result.message}"
            )
            continue
        earned = next((e for e in result.exercises if e.name == name), None)
        if earned is None or earned.score > 0:
            score = points_text(earned.score) if earned else "?"
            report.problems.append(
                f"an answer of {name} that calls motionlib's own implementation earns "
                f"{score}/{points_text(exercise_set.exercises[name].points)} points: the graded "
                "kernel must not reach the library's answer (declare fewer modules)"
            )
        else:
            clean.append(name)
    if clean:
        report.notes.append(f"library answers earn 0 points: {', '.join(clean)}")


def _grade(results: list[Result], label: str) -> Result:
    return next(r for r in results if r.id == label)


def validate(
    solutions: str | Path = "solutions",
    limits: Limits | None = None,
    jobs: int = 2,
    sandbox_mode: str = "auto",
    seeds: int = SEEDS,
    only: Sequence[str] | None = None,
    seed_jobs: int | None = None,
) -> Report:
    """Validate every exercise set in ``solutions`` (see the module docstring).

    ``jobs``: kernels at a time for the grading, and processes for the seed check
    (:func:`check_seeds`) unless ``seed_jobs`` says otherwise (1: in this process alone, for a
    caller whose cores are busy already). ``only``: the names of the sets to validate (e.g.
    ``["04_path_following"]``); a name that is not a set of ``solutions`` is a problem of the
    report, not a silent skip.
    """
    try:
        sets = load_sets(solutions)
    except NotebookError as exc:
        return Report([], str(exc))
    if only is not None:
        unknown = sorted(set(only) - set(sets))
        if unknown:
            return Report([], f"no exercise set {', '.join(unknown)} in {solutions}; "
                              f"the sets are {', '.join(sets) or 'none'}")  # fmt: skip
        sets = {name: s for name, s in sets.items() if name in only}
    limits = limits or Limits()
    submissions = []
    for name, exercise_set in sets.items():
        submissions.append(
            Submission(f"{name}/solutions", str(exercise_set.path), exercise_set.path.read_bytes())
        )
        submissions.append(
            Submission(
                f"{name}/exercises", f"released {name}", exercise_notebook(exercise_set).encode()
            )
        )
    for exercise_set in sets.values():
        submissions += library_submissions(exercise_set)
    batch = grade_all(submissions, sets, limits, jobs=jobs, seed=0, sandbox_mode=sandbox_mode)
    reports = []
    for name, exercise_set in sets.items():
        report = SetReport(name)
        solved = _grade(batch.results, f"{name}/solutions")
        released = _grade(batch.results, f"{name}/exercises")
        for label, result in (("solutions", solved), ("exercises", released)):
            if result.status != "graded" or result.exercise_set != name:
                report.problems.append(
                    f"the {label} notebook was not graded as {name}: {result.status} {result.message}"
                )
        if solved.status == "graded":
            lost = [
                f"{e.name}: {c.name} ({c.summary})"
                for e in solved.exercises
                for c in e.checks
                if c.status != "passed"
            ]
            if lost:
                report.problems += [f"the solutions lose points on {item}" for item in lost]
            else:
                report.notes.append(
                    f"the solutions get full marks ({points_text(solved.score)}/"
                    f"{points_text(solved.max_score)}, sandbox {batch.sandbox})"
                )
        if released.status == "graded":
            wrong = [
                f"{e.name}: {c.name} ({c.score:g} points; {c.messages[:1]})"
                for e in released.exercises
                for c in e.checks
                if c.score > 0 or any(m != "not implemented yet" for m in c.messages)
            ]
            if wrong:
                report.problems += [
                    f"the untouched exercises do not fail cleanly on {w}" for w in wrong
                ]
            else:
                report.notes.append(
                    'the untouched exercises get 0, every case "not implemented yet"'
                )
        check_determinism(exercise_set, report)
        check_mutants(exercise_set, report)
        check_seeds(exercise_set, report, seeds, jobs if seed_jobs is None else seed_jobs)
        check_automatic_mutants(exercise_set, report)
        check_library(exercise_set, batch.results, report)
        check_teaching(exercise_set, report)
        reports.append(report)
    return Report(reports)
