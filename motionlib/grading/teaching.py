"""What ``motionlib validate`` proves about the teaching of a set (issue 11), beyond soundness.

For every exercise of a set:

1. a course set (one whose exercises declare a ``kind``) gives each exercise a ``kind``, a
   ``lesson`` that exists (when the lessons folder sits next to the solutions folder) and at
   least :data:`MIN_MISTAKES` diagnosed mistakes;
2. every diagnosed mistake fails at least one public check, so that a student making it learns
   so before handing in;
3. the *diagnosis share*: how many mistakes, answered as the student's function on the public
   checks exactly as ``check()`` runs them, get their own diagnosis (alone) on some failed check;
   a course set needs at least :data:`GOAL` of them;
4. no hint or diagnosis gives the answer away: none contains a number printed in a public
   expected value (three or more significant digits, or a run of three numbers of one expected
   array) that is not also in the public inputs, nor a line of the reference's code (a problem
   in a course set, a note in a set that declares no kinds);
5. every declared variant (another correct answer) gets full marks on every public and hidden
   check, for each pseudo-student's inputs.

Mistakes and variants are the instructor's code and run here, in the grader's process.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from . import values
from .calling import encoded_answers
from .grader import judge, plan, student_seed
from .notebook import BEGIN, END, ExerciseSet
from .public import public_exercise, run_exercise
from .spec import Exercise

#: Diagnosed mistakes each exercise of a course set declares, at least.
MIN_MISTAKES = 3
#: Share of mistakes that must get their own diagnosis on the public checks (course sets).
GOAL = 0.95
#: Pseudo-students whose hidden inputs each variant is tried on.
STUDENTS = ("validate-1", "validate-2", "validate-3")
#: Shortest reference code fragment (without spaces) that a hint may not contain.
MIN_CODE = 12

_NUMBER = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?:[eE][-+]?\d+)?(?![\w])")


def check_teaching(exercise_set: ExerciseSet, report: Any) -> None:
    """Run the checks of the module docstring; append to ``report.problems``/``report.notes``."""
    exercises = list(exercise_set.exercises.values())
    course = any(e.kind for e in exercises)
    own = total = 0
    plans = (
        [plan(exercise_set, student_seed(0, student)) for student in STUDENTS]
        if any(e.variants for e in exercises)
        else []
    )
    for exercise in exercises:
        reference = exercise_set.references[exercise.name]
        if course:
            _check_declarations(exercise_set, exercise, report)
        document = public_exercise(exercise, reference)
        for mistake in exercise.mistakes:
            total += 1
            results = run_exercise(mistake.function, document)
            failed = [r for r in results if not r.ok]
            if not failed:
                report.problems.append(
                    f"mistake {mistake.name} of {exercise.name} passes every public check: a "
                    "student who makes it learns nothing before handing in"
                )
                continue
            if any(r.diagnoses == [mistake.diagnosis] for r in failed):
                own += 1
            else:
                shown = sorted({d for r in failed for d in r.diagnoses} - {mistake.diagnosis})
                why = f"it reads {shown[0]!r}" if shown else "no diagnosis is shown"
                report.notes.append(
                    f"mistake {mistake.name} of {exercise.name} gets no diagnosis of its own on "
                    f"the public checks ({why})"
                )
        found = giveaways(exercise_set, exercise, document)
        if course:
            report.problems += found
        else:  # an old-style set (no kinds): reported, not yet enforced
            report.notes += [f"{p} (a problem once the set declares kinds)" for p in found]
        report.problems += _check_variants(exercise, plans)
    if total:
        share = own / total
        line = (
            f"diagnosis share: {own} of {total} mistakes ({100 * share:.0f}%) get their own "
            "diagnosis on the public checks"
        )
        if course and share < GOAL:
            report.problems.append(f"{line}; the goal is at least {100 * GOAL:.0f}%")
        else:
            report.notes.append(line)


def _check_declarations(exercise_set: ExerciseSet, exercise: Exercise, report: Any) -> None:
    name = exercise.name
    if not exercise.kind:
        report.problems.append(f"{name} has no kind (warm-up, derive, debug or build)")
    if not exercise.lesson:
        report.problems.append(f"{name} names no lesson section (lesson='NN_topic.ipynb#Heading')")
    else:
        problem = _lesson_problem(exercise_set.path, exercise.lesson)
        if problem:
            report.problems.append(f"{name}: {problem}")
    if len(exercise.mistakes) < MIN_MISTAKES:
        report.problems.append(
            f"{name} declares {len(exercise.mistakes)} diagnosed mistakes; a course exercise "
            f"needs at least {MIN_MISTAKES} (mistake(function, diagnosis))"
        )


def _heading_key(text: str) -> str:
    """A heading or an anchor ("7.-Hermite-curves", JupyterLab's form) without its numbering,
    case, hyphens and underscores: "## 7. Hermite curves" and that anchor give the same key."""
    text = re.sub(r"[-_]", " ", text.strip().lstrip("#").strip().lower())
    text = re.sub(r"^\d+(\.\d+)*\.?\s+", "", text)
    return " ".join(text.split())


def _lesson_problem(solutions: Path, lesson: str) -> str | None:
    """Why ``lesson`` ("NN_topic.ipynb#Heading") does not resolve, or ``None``."""
    folder = solutions.parent.parent / "lessons"
    if not folder.is_dir():
        return None  # a set outside the course layout (tests): nothing to resolve against
    file, _, anchor = lesson.partition("#")
    path = folder / file
    if not path.is_file():
        return f"lesson {lesson!r} names {file}, which is not in {folder.name}/"
    try:
        cells = json.loads(path.read_text(encoding="utf-8")).get("cells", [])
    except (OSError, ValueError):
        return f"lesson {file} cannot be read"
    wanted = _heading_key(anchor)
    for cell in cells:
        if cell.get("cell_type") != "markdown":
            continue
        source = cell.get("source", "")
        source = "".join(source) if isinstance(source, list) else str(source)
        for line in source.splitlines():
            if line.startswith("#") and _heading_key(line) == wanted:
                return None
    return f"lesson {file} has no heading {anchor!r}"


def _numbers(value: Any) -> list[list[float]]:
    """The finite numbers of a plain value, one list per array or scalar."""
    if isinstance(value, dict):
        return [run for item in value.values() for run in _numbers(item)]
    if isinstance(value, (list, tuple)):
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return [run for item in value for run in _numbers(item)]
        return [[float(x) for x in array.ravel() if np.isfinite(x)]]
    if isinstance(value, np.ndarray) and value.dtype.kind in "iuf":
        return [[float(x) for x in value.ravel() if np.isfinite(x)]]
    if isinstance(value, (int, float)) and not isinstance(value, bool) and np.isfinite(value):
        return [[float(value)]]
    return []


def _matches(token: str, number: float) -> bool:
    decimals = len(token.split(".")[1]) if "." in token and "e" not in token.lower() else 0
    value = float(token)
    return abs(round(abs(number), decimals) - value) <= 1e-12 * max(1.0, value)


def _significant(token: str) -> int:
    mantissa = token.lower().split("e")[0].replace(".", "").lstrip("0")
    return len(mantissa)


def _reference_code(exercise_set: ExerciseSet, name: str) -> list[str]:
    """Fragments of the reference's solution region (without spaces) that no hint may hold."""
    cell = next((c for c in exercise_set.notebook.cells if c.exercise == name), None)
    if cell is None:
        return []
    inside, fragments = False, []
    for line in cell.source.splitlines():
        marker = line.strip()
        if marker in (BEGIN, END):
            inside = marker == BEGIN
            continue
        if not inside or marker.startswith("#"):
            continue
        code = re.sub(r"^return\s+", "", marker)
        parts = re.split(r"(?<![=!<>])=(?!=)", code)
        for part in {code, parts[-1]}:
            squeezed = "".join(part.split())
            if len(squeezed) >= MIN_CODE:
                fragments.append(squeezed)
    return fragments


def giveaways(exercise_set: ExerciseSet, exercise: Exercise, document: dict) -> list[str]:
    """Problems: hints or diagnoses that print a public expected number or reference code."""
    expected_runs, input_numbers = [], []
    for check in document["checks"]:
        for case in check["cases"]:
            expected_runs += _numbers(values.decode(case["expected"]))
            input_numbers += [x for run in _numbers(values.decode(case["inputs"])) for x in run]
    texts = [(f"the hint of check {c.name!r}", c.hint) for c in exercise.checks if c.hint]
    texts += [(f"the diagnosis of mistake {m.name}", m.diagnosis) for m in exercise.mistakes]
    code = _reference_code(exercise_set, exercise.name)
    problems = []
    for label, text in texts:
        tokens = _NUMBER.findall(text)
        found = None
        for token in tokens:
            if _significant(token) < 3 or any(_matches(token, x) for x in input_numbers):
                continue
            if any(_matches(token, x) for run in expected_runs for x in run):
                found = f"the number {token}, printed in a public expected value"
                break
        if found is None:
            found = _run_of_expected(tokens, expected_runs)
        squeezed = "".join(text.split())
        if found is None:
            fragment = next((f for f in code if f in squeezed), None)
            if fragment:
                found = f"code of the reference ({fragment!r})"
        if found:
            problems.append(f"{label} of {exercise.name} gives the answer away: it holds {found}")
    return problems


def _run_of_expected(tokens: list[str], runs: list[list[float]]) -> str | None:
    """Three numbers of the text in a row that are three values in a row of one expected array."""
    for start in range(len(tokens) - 2):
        window = tokens[start : start + 3]
        for run in runs:
            for offset in range(len(run) - 2):
                if all(
                    _matches(t, x) for t, x in zip(window, run[offset : offset + 3], strict=True)
                ):
                    return f"the numbers {', '.join(window)} of a public expected value"
    return None


def _check_variants(exercise: Exercise, plans: list[list[Any]]) -> list[str]:
    """Problems: a variant (a correct answer) that loses points on some check."""
    problems = []
    for variant in exercise.variants:
        lost = []
        for planned_all in plans:
            for planned in planned_all:
                if planned.exercise is not exercise:
                    continue
                outcome = judge(planned, encoded_answers(variant.function, planned.inputs))
                if outcome.score < outcome.points and planned.check.name not in lost:
                    lost.append(planned.check.name)
                    detail = (outcome.details or outcome.messages or ["failed"])[0]
                    problems.append(
                        f"variant {variant.name} of {exercise.name} (a correct answer: "
                        f"{variant.reason}) loses points on check {planned.check.name!r}: {detail}"
                    )
    return problems
