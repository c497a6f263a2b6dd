"""Public checks as plain data, and running them against a function.

``release`` writes the public checks of a set to ``checks/NN_topic.json`` with
:func:`public_set`; ``check`` in an exercise notebook reads them back with :func:`load_public`
and runs them with :func:`run_exercise`. The file holds, for each exercise, its points, the
total of its hidden points (a number, nothing else of the hidden checks) and each public check:
name, points, comparison, tolerances, hint and its cases (inputs and expected value, encoded by
:mod:`motionlib.grading.values`, and the results and diagnoses of the declared mistakes that
fail the case, so that ``check()`` can name the mistake: :mod:`motionlib.grading.diagnose`).
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import diagnose, values
from .calling import call
from .compare import COMPARISONS, compare
from .spec import Exercise

FORMAT = 1


def public_exercise(exercise: Exercise, reference: Callable[..., Any]) -> dict[str, Any]:
    """The public checks of ``exercise`` with expected values from ``reference`` (encoded)."""
    checks = []
    for check in exercise.public:
        cases = []
        for inputs in check.cases():
            result, error = call(reference, values.roundtrip(inputs))
            if error:
                raise ValueError(
                    f"the reference {exercise.name} fails on public check {check.name!r}: {error}."
                )
            expected = values.roundtrip(result)
            case = {"inputs": values.encode(inputs), "expected": values.encode(expected)}
            mistakes = diagnose.shipped_mistakes(exercise, check, inputs, expected)
            if mistakes:
                case["mistakes"] = mistakes
            cases.append(case)
        checks.append(
            {
                "name": check.name,
                "points": check.points,
                "compare": check.compare,
                "rtol": check.rtol,
                "atol": check.atol,
                "hint": check.hint,
                "cases": cases,
            }
        )
    return {
        "name": exercise.name,
        "points": exercise.points,
        "hidden_points": exercise.hidden_points,
        "checks": checks,
    }


def public_set(
    name: str, title: str, exercises: list[Exercise], references: dict[str, Callable[..., Any]]
) -> dict[str, Any]:
    """The whole ``checks/NN_topic.json`` document of one exercise set."""
    return {
        "format": FORMAT,
        "exercise_set": name,
        "title": title,
        "exercises": [public_exercise(e, references[e.name]) for e in exercises],
    }


def dumps_public(document: dict[str, Any]) -> str:
    """Deterministic JSON text of a public checks document (one line per case)."""
    compact: list[str] = []

    def placeholder(case: dict[str, Any]) -> str:
        compact.append(json.dumps(case, sort_keys=True, separators=(",", ":"), allow_nan=False))
        return f"@@case{len(compact) - 1}@@"

    layout = {
        **document,
        "exercises": [
            {
                **exercise,
                "checks": [
                    {**check, "cases": [placeholder(case) for case in check["cases"]]}
                    for check in exercise["checks"]
                ],
            }
            for exercise in document["exercises"]
        ],
    }
    text = json.dumps(layout, indent=1, sort_keys=True, allow_nan=False)
    for i, case in enumerate(compact):
        text = text.replace(f'"@@case{i}@@"', case, 1)
    return text + "\n"


def load_public(path: str | Path) -> dict[str, Any]:
    """Read a public checks file; raises ``ValueError`` if it is not one."""
    text = Path(path).read_text(encoding="utf-8")
    document = json.loads(text)
    if not isinstance(document, dict) or document.get("format") != FORMAT:
        raise ValueError(f"{Path(path).name} is not a motionlib public checks file.")
    return document


@dataclass
class CheckResult:
    """The outcome of one check on one function: points earned and why any were lost."""

    name: str
    points: float
    earned: float
    passed: int
    total: int
    message: str | None = None  # the first failure, if any
    hint: str = ""
    inputs: str = ""  # the inputs of the first failed case, abbreviated
    diagnoses: list[str] = field(default_factory=list)  # mistakes the failures agree with

    @property
    def ok(self) -> bool:
        return self.passed == self.total


def run_check(function: Callable[..., Any], check: dict[str, Any]) -> CheckResult:
    """Run one public check (as :func:`public_exercise` wrote it) against ``function``."""
    passed, message, shown = 0, None, ""
    diagnoses: list[str] = []
    name = check["compare"] if check["compare"] in COMPARISONS else "allclose"
    cases = check["cases"]
    for case in cases:
        inputs = values.decode(case["inputs"])
        expected = values.decode(case["expected"])
        result, error = call(function, inputs)
        got = None
        if error is None:
            try:
                got = values.roundtrip(result)
            except (values.EncodingError, ValueError, TypeError):
                got = values.Unsupported(type(result).__name__)
            error = compare(name, expected, got, check["rtol"], check["atol"])
        if error is None:
            passed += 1
            continue
        if message is None:
            message, shown = error, diagnose.inputs_text(values.decode(case["inputs"]))
        if got is not None:
            found = diagnose.matching_shipped(case, check, got)
            diagnoses += [d for d in found if d not in diagnoses]
    total = len(cases)
    earned = check["points"] * passed / total if total else 0.0
    return CheckResult(
        check["name"], check["points"], earned, passed, total, message, check["hint"], shown,
        diagnoses,
    )  # fmt: skip


def run_exercise(function: Callable[..., Any], exercise: dict[str, Any]) -> list[CheckResult]:
    """Run every public check of one exercise against ``function``."""
    return [run_check(function, check) for check in exercise["checks"]]
