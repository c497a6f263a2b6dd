"""``motionlib validate``: prove that each exercise set is sound before students see it.

For every ``solutions/NN_topic.ipynb``:

1. the solutions notebook itself, graded by the real grader (sandboxed kernel, hidden checks on
   randomized inputs), gets full marks on every check;
2. the released exercise notebook, untouched, gets zero on every check, each case failing with
   "not implemented yet";
3. every hidden check can fail: for each one, some mutant (a deliberately wrong answer declared
   with ``mutants=``) loses points on it, for each of a few students' inputs;
4. the reference answers are deterministic: the same seed gives the same expected values;
5. the teaching checks of :mod:`motionlib.grading.teaching`: kinds, lessons and diagnosed
   mistakes of course sets, every mistake caught by a public check, the diagnosis share, no hint
   that gives the answer away, variants with full marks.

Mutants are the instructor's code and run here, in the grader's process, through the same
comparison as students' results.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import values
from .calling import call
from .grader import Result, grade_all, judge, plan, student_seed
from .kernel import Limits
from .notebook import ExerciseSet, NotebookError, load_sets
from .release import exercise_notebook
from .student import points_text
from .submissions import Submission
from .teaching import check_teaching

#: Pseudo-students whose hidden inputs each mutant is tried on.
STUDENTS = ("validate-1", "validate-2", "validate-3")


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


def _mutant_answers(
    mutant: Callable[..., Any], inputs: list[dict[str, Any]]
) -> list[tuple[str | None, str | None]]:
    answers = []
    for case in inputs:
        result, error = call(mutant, values.roundtrip(case))
        if error is not None:
            answers.append((None, error))
            continue
        try:
            answers.append((values.dumps(result), None))
        except Exception as exc:
            answers.append((None, f"the mutant's result cannot be encoded ({exc})"))
    return answers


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
                    outcome = judge(planned, _mutant_answers(mutant, planned.inputs))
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
                        outcome = judge(planned, _mutant_answers(mutant, planned.inputs))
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


def _grade(results: list[Result], label: str) -> Result:
    return next(r for r in results if r.id == label)


def validate(
    solutions: str | Path = "solutions",
    limits: Limits | None = None,
    jobs: int = 2,
    sandbox_mode: str = "auto",
) -> Report:
    """Validate every exercise set in ``solutions`` (see the module docstring)."""
    try:
        sets = load_sets(solutions)
    except NotebookError as exc:
        return Report([], str(exc))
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
        check_teaching(exercise_set, report)
        reports.append(report)
    return Report(reports)
