"""``mistakes.md``: what the class got wrong, per exercise, so that the instructor knows what to
teach again.

For each exercise of each graded set: how many students made each declared mistake (some failed
check of theirs agreed with it, :mod:`motionlib.grading.diagnose`), how many lost points without
a diagnosis, how many did not attempt it (every failure "not implemented yet" or no function),
and how many got full marks. A student who made two mistakes counts for both.
"""

from __future__ import annotations

import re
from typing import Any

_NOT_ATTEMPTED = ("not implemented yet", "no function named ")


def _clean(text: str) -> str:
    text = " ".join("".join(c if c.isprintable() else " " for c in str(text)).split())
    return re.sub(r"([\\`*_{}\[\]<>|#])", r"\\\1", text)


def _attempted(exercise: Any) -> bool:
    messages = [m for c in exercise.checks if c.status != "passed" for m in c.messages]
    return not messages or not all(m.startswith(_NOT_ATTEMPTED) for m in messages)


def tally(results: list[Any]) -> dict[tuple[str, str], dict[str, Any]]:
    """Per ``(set, exercise)``: students, full marks, not attempted, each diagnosis' count and
    the count of students who lost points without any diagnosis."""
    table: dict[tuple[str, str], dict[str, Any]] = {}
    for result in results:
        if result.status != "graded":
            continue
        for exercise in result.exercises:
            row = table.setdefault(
                (result.exercise_set, exercise.name),
                {"students": 0, "full": 0, "not attempted": 0, "undiagnosed": 0, "mistakes": {}},
            )
            for diagnosis in getattr(exercise, "mistakes", ()):
                row["mistakes"].setdefault(diagnosis, 0)
            row["students"] += 1
            if exercise.score >= exercise.points - 1e-9:
                row["full"] += 1
                continue
            if not _attempted(exercise):
                row["not attempted"] += 1
                continue
            made = {d for c in exercise.checks for d in c.diagnoses}
            for diagnosis in made:
                row["mistakes"][diagnosis] = row["mistakes"].get(diagnosis, 0) + 1
            if not made:
                row["undiagnosed"] += 1
    return table


def mistakes_markdown(results: list[Any]) -> str:
    """The text of ``mistakes.md`` for the graded ``results``."""
    graded = [r for r in results if r.status == "graded"]
    lines = [
        "# What the class got wrong",
        "",
        f"{len(graded)} graded submissions. Per exercise: how many students made each declared "
        "mistake (a failed check agreed with it), how many lost points without a diagnosis, and "
        "how many did not attempt it. A student who made two mistakes counts for both.",
        "",
    ]
    for (exercise_set, name), row in tally(results).items():
        lines += [
            f"## {_clean(exercise_set)}: {_clean(name)}",
            "",
            f"{row['students']} students: {row['full']} full marks, "
            f"{row['not attempted']} not attempted.",
            "",
            "| students | mistake |",
            "|---|---|",
        ]
        ranked = sorted(row["mistakes"].items(), key=lambda item: -item[1])
        lines += [f"| {count} | {_clean(diagnosis)} |" for diagnosis, count in ranked]
        lines += [f"| {row['undiagnosed']} | failed without a diagnosis |", ""]
    if len(lines) == 4:
        lines += ["No exercise was graded.", ""]
    return "\n".join(lines)
