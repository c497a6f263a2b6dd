"""``motionlib grade --roster FILE``: one gradebook row per student of the class list.

A roster is a CSV file of student ids, one a row: the column named ``student``, ``id``,
``sid``, ``login``, ``username`` or ``email`` when the first row is such a header, else the
first column. A submission belongs to the roster student whose id is one of the parts of its
id (``alice``, ``class/alice/hw``, ``alice/hw`` from ``alice.zip``) or begins its file name
before a ``_``, ``-`` or ``.`` (``alice_12345_hw.ipynb``, as learning systems name downloads);
ids are compared without regard to case, and the longest matching id wins.

Each roster student gets one row: ``missing`` when nothing of theirs was found; else, for each
exercise set they handed in, the best-scoring of their notebooks of that set (the others are
named in the row's status), all their sets in one row. Submissions that belong to no roster
student keep their own rows after the roster's, with "not on the roster" in their message.
"""

from __future__ import annotations

import csv
import io
import re
from dataclasses import replace
from pathlib import Path

from .grader import Result

HEADERS = ("student", "id", "sid", "student_id", "login", "username", "email")


def read_roster(path: str | Path) -> list[str]:
    """The student ids of the roster CSV ``path``, in order, without repeats or blanks.

    Raises ``ValueError`` when the file cannot be read or names no student.
    """
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"the roster {path} cannot be read ({exc}); expected a CSV file.") from exc
    rows = [row for row in csv.reader(io.StringIO(text)) if any(cell.strip() for cell in row)]
    column = 0
    if rows:
        header = [cell.strip().lower() for cell in rows[0]]
        named = [i for i, cell in enumerate(header) if cell in HEADERS]
        if named:
            column, rows = named[0], rows[1:]
    students: list[str] = []
    for row in rows:
        student = row[column].strip() if column < len(row) else ""
        if student and student not in students:
            students.append(student)
    if not students:
        raise ValueError(f"the roster {path} names no student; expected one student id a row.")
    return students


def owner(result_id: str, roster: list[str]) -> str | None:
    """The roster student a submission with id ``result_id`` belongs to (see the module doc)."""
    parts = [p.lower() for p in result_id.split("/")]
    matches = []
    for student in roster:
        key = student.lower()
        if key in parts or any(re.match(re.escape(key) + r"[_.\-]", p) for p in parts):
            matches.append(student)
    return max(matches, key=len) if matches else None


def _merge(student: str, mine: list[Result]) -> Result:
    """One row for ``student`` from their submissions: the best of each set, all sets."""
    graded = [r for r in mine if r.status == "graded"]
    if not graded:  # nothing gradable: the first row says why, named after the student
        first = mine[0]
        others = f" (and {len(mine) - 1} more files)" if len(mine) > 1 else ""
        return replace(first, id=student, message=f"{first.id}: {first.message}{others}")
    best: dict[str, Result] = {}
    for result in graded:
        name = result.exercise_set or ""
        if name not in best or result.score > best[name].score:
            best[name] = result
    kept = list(best.values())
    notes = [f"{r.exercise_set}: {r.id}" for r in kept]
    dropped = [r.id for r in mine if all(r is not k for k in kept)]
    if dropped:
        notes.append("not counted: " + ", ".join(dropped))
    row = replace(
        kept[0],
        id=student,
        exercise_set=", ".join(r.exercise_set or "" for r in kept),
        exercises=[e for r in kept for e in r.exercises],
        max_score=sum(r.max_score for r in kept),
        message="; ".join(notes),
    )
    if dropped:
        row.status = f"graded ({len(mine)} files, {len(dropped)} not counted)"
    return row


def roster_rows(results: list[Result], roster: list[str]) -> list[Result]:
    """The gradebook's rows: one per roster student, then submissions of no roster student."""
    by_student: dict[str, list[Result]] = {student: [] for student in roster}
    strays = []
    for result in results:
        student = owner(result.id, roster)
        if student is None:
            strays.append(replace(result, message=f"not on the roster. {result.message}".strip()))
        else:
            by_student[student].append(result)
    rows = []
    for student, mine in by_student.items():
        if mine:
            rows.append(_merge(student, mine))
        else:
            rows.append(Result(student, "", "missing", "handed in nothing"))
    return rows + strays
