"""The reports of a graded batch, written to the output folder.

===============================  ===============================================================
``grades.csv``                   one row per student, one column per exercise, a total; imports
                                 into an LMS gradebook
``students/<id>/feedback.md``    the student's feedback: each check's name, points and, for a
                                 lost point, the message and hint (no hidden inputs, no
                                 reference code)
``students/<id>/results.json``   the same in Gradescope's ``results.json`` format
``grading.json``                 every check of every submission with its seed and outcome, the
                                 batch seed, the limits and the sandbox used
``mistakes.md``                  what the class got wrong: per exercise, how many students made
                                 each diagnosed mistake (:mod:`motionlib.grading.classreport`)
===============================  ===============================================================
"""

from __future__ import annotations

import csv
import io
import json
import re
from dataclasses import asdict
from pathlib import Path
from typing import Any

import motionlib

from .classreport import mistakes_markdown
from .grader import Batch, CheckOutcome, Result
from .redact import student_summary
from .roster import roster_rows
from .student import points_text


def _clean(text: str, limit: int = 400) -> str:
    """Text that came from a student's kernel, made safe for Markdown and one line long."""
    text = "".join(c if c.isprintable() else " " for c in str(text))
    text = " ".join(text.split())[:limit]
    return re.sub(r"([\\`*_{}\[\]<>|#])", r"\\\1", text)


def _round(x: float) -> float:
    return round(x + 0.0, 4)


def _scored(results: list[Result]) -> list[Result]:
    return [r for r in results if r.status == "graded"]


def feedback(result: Result) -> str:
    """The Markdown feedback of one student."""
    lines = [f"# Feedback: {_clean(result.id)}", ""]
    if result.status != "graded":
        lines += [f"**Not graded** ({result.status}): {_clean(result.message, 1000)}", ""]
        lines += ["Score: 0", ""]
        return "\n".join(lines)
    lines += [
        f"Exercise set: **{result.exercise_set}** ({_clean(result.title)})",
        "",
        f"**Score: {points_text(result.score)} / {points_text(result.max_score)}**",
        "",
    ]
    if result.message:
        lines += [f"Note: {_clean(result.message)}", ""]
    for exercise in result.exercises:
        lines += [
            f"## {exercise.name}: {points_text(exercise.score)} / {points_text(exercise.points)}",
            "",
            *([f"Note: {_clean(exercise.note)}", ""] if exercise.note else []),
            "| check | kind | points | result |",
            "|---|---|---|---|",
        ]
        for check in exercise.checks:
            kind = "hidden" if check.hidden else "public"
            verdict = "passed" if check.status == "passed" else _clean(student_summary(check))
            points = f"{points_text(check.score)} / {points_text(check.points)}"
            lines.append(f"| {_clean(check.name)} | {kind} | {points} | {verdict} |")
        notes = []
        for c in exercise.checks:
            if c.status == "passed":
                continue
            if c.inputs:
                notes.append(f"- Inputs ({_clean(c.name)}): {_clean(c.inputs)}")
            notes += [f"- **Diagnosis** ({_clean(c.name)}): {_clean(d)}" for d in c.diagnoses]
            if c.hint:
                notes.append(f"- Hint ({_clean(c.name)}): {_clean(c.hint)}")
        if notes:
            lines += ["", *notes]
        lines.append("")
    troubled = [c for c in result.cells if c.status != "ok"]
    if troubled:
        lines += ["## Notebook cells that did not run cleanly", ""]
        lines += [f"- cell {c.index + 1}: {c.status}: {_clean(c.message)}" for c in troubled]
        lines.append("")
    return "\n".join(lines)


def _test(result: Result, exercise: str, check: CheckOutcome) -> dict[str, Any]:
    output = "passed" if check.status == "passed" else student_summary(check)
    if check.status != "passed":
        if check.inputs:
            output += f"\nInputs: {check.inputs}"
        output += "".join(f"\nDiagnosis: {d}" for d in check.diagnoses)
        if check.hint:
            output += f"\nHint: {check.hint}"
    return {
        "name": f"{exercise}: {check.name}",
        "score": _round(check.score),
        "max_score": _round(check.points),
        "status": check.status,
        "output": output,
        "visibility": "after_published" if check.hidden else "visible",
    }


def gradescope(result: Result) -> dict[str, Any]:
    """Gradescope's ``results.json`` for one submission."""
    if result.status != "graded":
        return {
            "score": 0.0,
            "output": f"Not graded ({result.status}): {result.message}",
            "visibility": "visible",
            "tests": [],
        }
    tests = [_test(result, e.name, c) for e in result.exercises for c in e.checks]
    output = f"{result.exercise_set}: {points_text(result.score)} / {points_text(result.max_score)}"
    if result.message:
        output += f"\n{result.message}"
    return {
        "score": _round(result.score),
        "output": output,
        "visibility": "visible",
        "tests": tests,
    }


#: First characters that make a spreadsheet read a cell as a formula (or hide its start).
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def spreadsheet_safe(text: str) -> str:
    """``text`` as a CSV cell that a spreadsheet shows as text, never runs as a formula.

    A cell beginning with ``=``, ``+``, ``-``, ``@``, a tab or a carriage return gets a leading
    apostrophe, as OWASP's "CSV injection" advice says; other text is unchanged.
    """
    return f"'{text}" if text.startswith(FORMULA_STARTS) else text


def gradebook(results: list[Result]) -> str:
    """``grades.csv``: one row per student, a column per exercise (of every set graded).

    Every cell passes through :func:`spreadsheet_safe` (ids and sets come from file names).
    """
    columns: list[str] = []
    for result in results:
        for exercise in result.exercises:
            if exercise.name not in columns:
                columns.append(exercise.name)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\r\n")  # RFC 4180; a CR in a cell is quoted
    writer.writerow(["student", "exercise_set", "status", *columns, "total", "max_total"])
    for result in results:
        scores = {e.name: points_text(e.score) for e in result.exercises}
        row = [
            result.id,
            result.exercise_set or "",
            result.status,
            *(scores.get(c, "") for c in columns),
            points_text(result.score),
            points_text(result.max_score),
        ]
        writer.writerow([spreadsheet_safe(cell) for cell in row])
    return buffer.getvalue()


def machine_report(batch: Batch) -> dict[str, Any]:
    """``grading.json``: everything about the batch, for scripts and for re-running."""
    return {
        "motionlib": motionlib.__version__,
        "seed": batch.seed,
        "sandbox": batch.sandbox,
        "sandbox_note": batch.sandbox_note,
        "limits": asdict(batch.limits),
        "seconds": round(batch.seconds, 3),
        "summary": summary_numbers(batch.results),
        "submissions": [
            {
                "id": r.id,
                "source": r.source,
                "status": r.status,
                "message": r.message,
                "exercise_set": r.exercise_set,
                "identified_by": r.identified_by,
                "seed": r.seed,
                "score": _round(r.score),
                "max_score": _round(r.max_score),
                "restarts": r.restarts,
                "seconds": round(r.seconds, 3),
                "cells": [asdict(c) for c in r.cells],
                "exercises": [
                    {
                        "name": e.name,
                        "score": _round(e.score),
                        "max_score": _round(e.points),
                        "checks": [
                            {**asdict(c), "score": _round(c.score), "status": c.status}
                            for c in e.checks
                        ],
                    }
                    for e in r.exercises
                ],
            }
            for r in batch.results
        ],
    }


#: Rows of files that are not submissions to grade (see :class:`~.submissions.Submission`).
NOT_GRADED = ("not a notebook", "unsafe path", "duplicate")


def summary_numbers(results: list[Result]) -> dict[str, Any]:
    graded = _scored(results)
    mean = sum(r.score for r in graded) / len(graded) if graded else 0.0
    mean_max = sum(r.max_score for r in graded) / len(graded) if graded else 0.0
    skipped = sum(r.status in NOT_GRADED for r in results)
    return {
        "submissions": len(results),
        "graded": len(graded),
        "failed_to_run": len(results) - len(graded) - skipped,
        "not_graded": skipped,
        "grader_errors": sum(r.status == "error" for r in results),
        "mean_score": round(mean, 4),
        "mean_max_score": round(mean_max, 4),
    }


def summary_line(results: list[Result]) -> str:
    """The line printed at the end of a batch."""
    numbers = summary_numbers(results)
    text = (
        f"graded {numbers['graded']}, failed to run {numbers['failed_to_run']}, "
        f"mean score {points_text(numbers['mean_score'])}"
    )
    if numbers["mean_max_score"]:
        percent = 100 * numbers["mean_score"] / numbers["mean_max_score"]
        text += f" / {points_text(numbers['mean_max_score'])} ({percent:.0f}%)"
    if numbers["not_graded"]:
        count = numbers["not_graded"]
        text += (
            f"; {count} file{'s' if count != 1 else ''} not graded (not notebooks, duplicates "
            "or unsafe zip paths: see grades.csv)"
        )
    if numbers["grader_errors"]:
        text += f"; {numbers['grader_errors']} could not be graded because of a grader error"
    return text


def write_reports(batch: Batch, out: str | Path, roster: list[str] | None = None) -> list[Path]:
    """Write every report of ``batch`` into ``out``; returns the files written.

    With a ``roster`` (student ids), ``grades.csv`` has one row per roster student
    (:func:`motionlib.grading.roster.roster_rows`), ``missing`` for those who handed in nothing.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    slugs: dict[str, str] = {}
    for result in batch.results:
        slug = re.sub(r"[^A-Za-z0-9._-]+", "_", result.id.replace("/", "__")).strip("._") or "x"
        while slug in slugs.values():
            slug += "_"
        slugs[result.id] = slug
        folder = out / "students" / slug
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "feedback.md").write_text(feedback(result), encoding="utf-8")
        (folder / "results.json").write_text(
            json.dumps(gradescope(result), indent=1) + "\n", encoding="utf-8"
        )
        written += [folder / "feedback.md", folder / "results.json"]
    rows = batch.results if roster is None else roster_rows(batch.results, roster)
    (out / "grades.csv").write_text(gradebook(rows), encoding="utf-8")
    (out / "mistakes.md").write_text(mistakes_markdown(batch.results), encoding="utf-8")
    machine = machine_report(batch)
    if roster is not None:
        machine["roster"] = {
            "students": len(roster),
            "missing": [r.id for r in rows if r.status == "missing"],
            "not_on_roster": [r.id for r in rows[len(roster) :]],
        }
    (out / "grading.json").write_text(
        json.dumps(machine, indent=1, default=str) + "\n", encoding="utf-8"
    )
    return [*written, out / "grades.csv", out / "mistakes.md", out / "grading.json"]
