"""``check("name")``: the student's public checks, run in their own kernel while they work.

An exercise notebook's setup cell makes the checker::

    from motionlib.grading import checker
    check = checker("01_interpolation")

and ``check("hermite_point")`` then runs that exercise's public checks against the notebook's
``hermite_point`` and prints a short table (``check()`` runs every exercise of the set). In an
exercise notebook the checks come from ``checks/01_interpolation.json`` next to the notebook
(written by ``motionlib release``); in the solutions notebook, where the ``checks`` cells have
run in the same kernel, from those declarations, with the reference as the function under test.
``check`` never raises and never shows a hidden check: hidden checks exist only in the grader.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

from . import redefined, spec
from .calling import NotDefined, describe_exception, find_function
from .public import CheckResult, load_public, public_exercise, run_exercise

#: Set in the kernels the grader starts: there ``check`` does nothing (the grader checks).
GRADING_ENV = "MOTIONLIB_GRADING"
#: Optional folder holding ``NN_topic.json`` when it is not ``checks/`` next to the notebook.
CHECKS_ENV = "MOTIONLIB_CHECKS"


def points_text(points: float) -> str:
    """``3`` for whole points, ``1.5`` or ``0.67`` otherwise."""
    rounded = round(points, 2)
    return str(int(rounded)) if rounded == int(rounded) else f"{rounded:g}"


def format_results(name: str, results: list[CheckResult], hidden_points: float) -> str:
    """The table ``check`` prints for one exercise."""
    earned = sum(r.earned for r in results)
    total = sum(r.points for r in results)
    score = f"{points_text(earned)}/{points_text(total)} points"
    if results and all(r.message == "not implemented yet" for r in results):
        return f"{name}: not implemented yet ({score})"
    passed = sum(r.ok for r in results)
    lines = [f"{name}: {passed} of {len(results)} public checks passed, {score}"]
    width = max(len(r.name) for r in results)
    for r in results:
        status = "ok" if r.ok else "FAILED"
        lines.append(
            f"  {status:<6}  {r.name:<{width}}  {points_text(r.earned)}/{points_text(r.points)}"
            + (f"  ({r.passed} of {r.total} cases)" if r.total > 1 and not r.ok else "")
        )
        if not r.ok:
            if r.inputs:
                lines.append(f"          inputs: {r.inputs}")
            lines.append(f"          {r.message}")
            lines += [f"          diagnosis: {d}" for d in r.diagnoses]
            if r.hint:
                lines.append(f"          hint: {r.hint}")
    if hidden_points:
        lines.append(
            f"  (hidden checks worth {points_text(hidden_points)} more points run when graded)"
        )
    return "\n".join(lines)


class Checker:
    """The ``check`` function of one exercise set (see the module docstring)."""

    def __init__(self, exercise_set: str) -> None:
        self.exercise_set = exercise_set

    def __repr__(self) -> str:
        return f"checker({self.exercise_set!r})"

    def __call__(self, name: str | None = None) -> None:
        """Run the public checks of exercise ``name`` (all exercises if ``None``); print a table."""
        if os.environ.get(GRADING_ENV):
            return
        namespace = sys._getframe(1).f_globals
        try:
            print(self._report(name, namespace))
        except KeyboardInterrupt:
            print(f"check({name!r}) was interrupted.")
        except Exception as exc:  # check never raises: say what happened instead
            print(f"check({name!r}) could not run: {describe_exception(exc)}")

    def _report(self, name: str | None, namespace: dict[str, Any]) -> str:
        if name is not None and not isinstance(name, str):
            return f"check() takes the name of an exercise as a string; got {name!r}."
        exercises = self._exercises(name, namespace)
        if isinstance(exercises, str):
            return exercises
        blocks = []
        earned = total = 0.0
        for exercise in exercises:
            try:
                function = find_function(namespace, exercise["name"])
            except NotDefined as exc:
                blocks.append(f"{exercise['name']}: {exc}")
                total += sum(c["points"] for c in exercise["checks"])
                continue
            results = run_exercise(function, exercise)
            earned += sum(r.earned for r in results)
            total += sum(r.points for r in results)
            blocks.append(format_results(exercise["name"], results, exercise["hidden_points"]))
            note = redefined.kernel_note(namespace, exercise["name"])
            if note:
                blocks.append(f"  {note}")
        if name is None and len(blocks) > 1:
            blocks.append(f"total: {points_text(earned)}/{points_text(total)} public points")
        return "\n".join(blocks)

    def _exercises(self, name: str | None, namespace: dict[str, Any]) -> list[dict] | str:
        if (name is not None and name in spec.REGISTRY) or (name is None and spec.REGISTRY):
            # The solutions notebook: its checks cells have declared the exercises here.
            chosen = [spec.REGISTRY[name]] if name else list(spec.REGISTRY.values())
            documents = []
            for exercise in chosen:
                try:
                    reference = find_function(namespace, exercise.name)
                except NotDefined as exc:
                    return f"{exercise.name}: {exc}"
                documents.append(public_exercise(exercise, reference))
            return documents
        path = self._checks_path()
        if not path.is_file():
            return (
                f"The checks of {self.exercise_set} are missing: expected {path}. Keep the "
                "checks folder that came with the exercises next to this notebook."
            )
        try:
            document = load_public(path)
        except (OSError, ValueError) as exc:
            return f"The checks file {path} cannot be read ({type(exc).__name__})."
        exercises = document["exercises"]
        if name is None:
            return exercises
        for exercise in exercises:
            if exercise["name"] == name:
                return [exercise]
        known = ", ".join(e["name"] for e in exercises)
        return f"{self.exercise_set} has no exercise {name!r}; its exercises are: {known}."

    def _checks_path(self) -> Path:
        folder = os.environ.get(CHECKS_ENV)
        base = Path(folder) if folder else Path.cwd() / "checks"
        return base / f"{self.exercise_set}.json"


def checker(exercise_set: str) -> Checker:
    """The ``check`` function for the exercise set ``exercise_set`` ("01_interpolation")."""
    if not isinstance(exercise_set, str) or not exercise_set:
        raise ValueError(
            f"exercise_set must be a set name like '01_interpolation'; got {exercise_set!r}."
        )
    return Checker(exercise_set)
