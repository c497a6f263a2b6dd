"""Grades an instructor can trust (issue 10, points 8-12): nothing dropped silently, rosters,
reports safe to open, no hidden value in feedback, the reference full for every student id,
constants and echoes earning no hidden point, and every failure of the command explained."""

from __future__ import annotations

import csv
import io
import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import nbformat
import pytest

from motionlib.grading import grader, reports
from motionlib.grading.redact import hidden_message, student_summary
from motionlib.grading.roster import owner, read_roster, roster_rows
from motionlib.grading.submissions import collect

HERE = Path(__file__).parent / "grading"
DEMO = HERE / "demo" / "solutions"
CORPUS = HERE / "corpus"


def motionlib(*args, cwd=None, env=None):
    return subprocess.run(
        [sys.executable, "-m", "motionlib.cli", *map(str, args)],
        capture_output=True, text=True, cwd=cwd, timeout=300, env=env,
    )  # fmt: skip


# ---------------------------------------------------------------- 11. nothing dropped silently


def test_every_file_in_a_folder_gets_a_row(tmp_path):
    folder = tmp_path / "class"
    (folder / "alice").mkdir(parents=True)
    (folder / "alice" / "hw.ipynb").write_text("{}")
    (folder / "bob.pdf").write_bytes(b"%PDF-1.4")
    (folder / "carol.py").write_text("def lerp(): pass")
    (folder / "unreadable.ipynb").write_text("{}")
    os.chmod(folder / "unreadable.ipynb", 0)
    found = {s.id: s for s in collect([folder])}
    assert set(found) == {"hw", "bob.pdf", "carol.py", "unreadable"}
    assert found["bob.pdf"].kind == "not a notebook" and found["bob.pdf"].data is None
    assert "is not a notebook" in found["carol.py"].error
    if os.geteuid() != 0:  # root reads anything: the mode does not stop it
        assert found["unreadable"].data is None and "cannot be read" in found["unreadable"].error


def test_notebooks_inside_a_zip_keep_its_name_and_unsafe_members_are_reported(tmp_path):
    with zipfile.ZipFile(tmp_path / "alice.zip", "w") as archive:
        archive.writestr("hw1.ipynb", "{}")
        archive.writestr("alice.ipynb", "{}")
        archive.writestr("notes.txt", "not a notebook")
        archive.writestr("../escape.ipynb", "{}")
        archive.writestr("/etc/absolute.ipynb", "{}")
        archive.writestr("__MACOSX/._hw1.ipynb", "junk")
    found = {s.id: s for s in collect([tmp_path / "alice.zip"])}
    assert set(found) == {
        "alice/hw1", "alice", "alice/notes.txt", "alice/escape.ipynb", "alice/absolute.ipynb"
    }  # fmt: skip
    assert found["alice/hw1"].data == b"{}" and found["alice"].data == b"{}"
    assert found["alice/notes.txt"].kind == "not a notebook"
    for unsafe in ("alice/escape.ipynb", "alice/absolute.ipynb"):
        assert found[unsafe].kind == "unsafe path" and found[unsafe].data is None
        assert "outside the zip's folder" in found[unsafe].error


def test_a_zip_found_in_a_folder_is_read_and_a_file_named_twice_is_a_duplicate(tmp_path):
    folder = tmp_path / "downloads"
    folder.mkdir()
    with zipfile.ZipFile(folder / "bob.zip", "w") as archive:
        archive.writestr("hw.ipynb", "{}")
    (tmp_path / "dave.ipynb").write_text("{}")
    found = collect([folder, tmp_path / "dave.ipynb", tmp_path / "dave.ipynb"])
    assert [(s.id, s.kind) for s in found] == [
        ("bob/hw", ""), ("dave", ""), ("dave (given again)", "duplicate")
    ]  # fmt: skip
    assert found[0].data == b"{}" and found[2].data is None and "given twice" in found[2].error
    # a file named on its own and also inside a folder given: one row, the explicit one
    again = collect([tmp_path, tmp_path / "dave.ipynb"])
    assert [s.source for s in again].count(str(tmp_path / "dave.ipynb")) == 1


def test_rows_of_files_that_are_not_graded_say_why(tmp_path):
    from motionlib.grading.kernel import Limits
    from motionlib.grading.notebook import load_sets

    (tmp_path / "notes.txt").write_text("hello")
    submissions = collect([tmp_path])
    batch = grader.grade_all(submissions, load_sets(DEMO), Limits(), jobs=1)
    (result,) = batch.results
    assert result.status == "not a notebook" and "notes.txt is not a notebook" in result.message
    assert result.max_score == 0 and not result.exercises
    assert reports.summary_line(batch.results).startswith("graded 0, failed to run 0, ")
    assert "1 file not graded (not notebooks" in reports.summary_line(batch.results)


def test_read_roster_takes_the_id_column_or_the_first(tmp_path):
    (tmp_path / "a.csv").write_text("name,email\nAda,ada@x.edu\nBob,bob@x.edu\n\nAda,ada@x.edu\n")
    assert read_roster(tmp_path / "a.csv") == ["ada@x.edu", "bob@x.edu"]
    (tmp_path / "b.csv").write_text("alice\nbob\n")
    assert read_roster(tmp_path / "b.csv") == ["alice", "bob"]
    (tmp_path / "c.csv").write_text("student\n")
    with pytest.raises(ValueError, match="names no student"):
        read_roster(tmp_path / "c.csv")
    with pytest.raises(ValueError, match="cannot be read"):
        read_roster(tmp_path / "nobody.csv")


def test_owner_matches_a_part_of_the_id_or_the_start_of_a_file_name():
    roster = ["alice", "ann", "anna"]
    assert owner("alice", roster) == "alice"
    assert owner("class/alice/hw", roster) == "alice"
    assert owner("anna_1234_hw01", roster) == "anna"  # the longest id that matches
    assert owner("Ann-late", roster) == "ann"
    assert owner("annabel", roster) is None and owner("bob", roster) is None


def _graded(ident, exercise_set, score, max_score):
    result = grader.Result(ident, ident, "graded", exercise_set=exercise_set, max_score=max_score)
    check = grader.CheckOutcome("c", False, max_score, score, 1, int(score == max_score), None,
                                "allclose", 0, 0, "")  # fmt: skip
    result.exercises = [grader.ExerciseOutcome(f"ex_{exercise_set}", max_score, [check])]
    return result


def test_roster_rows_one_per_student_missing_for_those_who_handed_in_nothing():
    results = [
        _graded("alice/hw1", "00_demo", 3, 13),
        _graded("alice/hw1-again", "00_demo", 13, 13),
        _graded("alice/more", "01_more", 4, 4),
        _graded("mallory", "00_demo", 13, 13),
    ]
    rows = roster_rows(results, ["alice", "bob"])
    assert [(r.id, r.status) for r in rows[:2]] == [
        ("alice", "graded (3 files, 1 not counted)"), ("bob", "missing")
    ]  # fmt: skip
    assert rows[0].score == 17 and rows[0].max_score == 17  # best 00_demo + 01_more
    assert "not counted: alice/hw1" in rows[0].message
    assert rows[2].id == "mallory" and "not on the roster" in rows[2].message
    table = list(csv.reader(io.StringIO(reports.gradebook(rows))))
    assert table[2][:3] == ["bob", "", "missing"] and table[2][-2:] == ["0", "0"]


def test_grade_command_with_a_roster(tmp_path):
    class_folder = tmp_path / "class"
    class_folder.mkdir()
    (class_folder / "ada.ipynb").write_bytes((CORPUS / "good.ipynb").read_bytes())
    (class_folder / "ada-notes.txt").write_text("my notes")
    (tmp_path / "roster.csv").write_text("student\nada\nbob\n")
    out = tmp_path / "out"
    done = motionlib("grade", class_folder, "--out", out, "--solutions", DEMO,
                     "--roster", tmp_path / "roster.csv", "--timeout", 5)  # fmt: skip
    assert done.returncode == 0, done.stderr
    rows = list(csv.DictReader(io.StringIO((out / "grades.csv").read_text())))
    assert [(r["student"], r["status"], r["total"]) for r in rows] == [
        ("ada", "graded (2 files, 1 not counted)", "13"), ("bob", "missing", "0")
    ]  # fmt: skip
    machine = json.loads((out / "grading.json").read_text())
    assert machine["roster"]["missing"] == ["bob"]
    assert "1 missing" in done.stdout
    bad = motionlib("grade", class_folder, "--out", out, "--solutions", DEMO,
                    "--roster", tmp_path / "nobody.csv")  # fmt: skip
    assert bad.returncode == 2 and "the roster" in bad.stderr and "cannot be read" in bad.stderr


# ---------------------------------------------------------------- 12. reports safe to open


@pytest.mark.parametrize("start", ["=", "+", "-", "@", "\t", "\r"])
def test_csv_cells_that_a_spreadsheet_would_run_are_escaped(start):
    name = f"{start}cmd|' -c calc'!A1"
    result = grader.Result(name, f"{name}.ipynb", "unreadable", message="not valid JSON")
    rows = list(csv.reader(io.StringIO(reports.gradebook([result]), newline="")))
    assert rows[1][0] == "'" + name
    assert all(not cell.startswith(reports.FORMULA_STARTS) for row in rows for cell in row)


def test_a_file_named_like_a_formula_lands_escaped_in_grades_csv(tmp_path):
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "=cmd|' -c calc'!A1.ipynb").write_bytes((CORPUS / "stub.ipynb").read_bytes())
    done = motionlib("grade", folder, "--out", tmp_path / "out", "--solutions", DEMO)
    assert done.returncode == 0, done.stderr
    rows = list(csv.reader(io.StringIO((tmp_path / "out" / "grades.csv").read_text())))
    assert rows[1][0] == "'=cmd|' -c calc'!A1"


def _hidden(messages, compare="allclose", cases=3, passed=0):
    return grader.CheckOutcome("random segments", True, 2, 0, cases, passed, 99, compare, 1e-9,
                               1e-12, "", messages)  # fmt: skip


@pytest.mark.parametrize(
    ("message", "shown"),
    [
        ("expected 0.123456789 at index 2, got 0.5 (3 of 3 values differ); rtol 1e-09",
         "wrong values"),
        ("0.5 at index 1; expected 0.25", "wrong values"),
        ("expected the rotation ±[0.707107 0. 0. 0.707107] at row 0, got [1 0 0 0]",
         "wrong values"),
        ("raised ValueError: p0=[0.1234, 5.678] is odd (in lerp, line 3)",
         "raised ValueError (in lerp, line 3)"),
        ("returned the string 'p0=[0.1234, 5.678]'; expected an array of shape (3,)",
         "not of the kind expected"),
        ("item 1: expected 0.875, got 1.0", "wrong values"),
        ("expected shape (3,), got (2,)", "expected shape (3,), got (2,)"),
        ("['point']: expected shape (3,), got (4,)", "['point']: expected shape (3,), got (4,)"),
        ("not implemented yet", "not implemented yet"),
        ("took longer than 2 s (interrupted)", "took longer than 2 s (interrupted)"),
        ("the result could not be checked (TypeError: 0.123456 bad)", "not of the kind expected"),
    ],
)  # fmt: skip
def test_hidden_messages_show_no_input_and_no_value(message, shown):
    assert shown in hidden_message(message)
    for secret in ("0.123456", "5.678", "0.875", "0.707107", "0.25"):
        assert secret not in hidden_message(message)


def test_a_property_message_of_a_hidden_check_is_not_shown():
    text = hidden_message("frame 3 at u=0.4123 is not orthonormal", is_property=True)
    assert "0.4123" not in text and "property" in text


def test_feedback_and_results_never_show_a_failed_hidden_checks_values():
    secret = "expected 0.987654321 at index 0, got 0.5"
    result = grader.Result("eve", "eve.ipynb", "graded", exercise_set="00_demo", max_score=3)
    public = grader.CheckOutcome("starts at p0", False, 1, 0, 1, 0, None, "allclose", 0, 0, "",
                                 ["expected 0.25, got 0.5"])  # fmt: skip
    result.exercises = [grader.ExerciseOutcome("lerp", 3, [public, _hidden([secret])])]
    assert "3 of 3 cases failed; first: wrong values" in student_summary(_hidden([secret]))
    feedback = reports.feedback(result)
    results = json.dumps(reports.gradescope(result))
    for text in (feedback, results):
        assert "0.987654321" not in text and "wrong values" in text
        assert "expected 0.25, got 0.5" in text  # public checks keep their values
    machine_check = reports.asdict(_hidden([secret]))
    assert secret in machine_check["messages"]  # the instructor's grading.json keeps it


# ---------------------------------------------------------------- 13.3 every failure explained


def test_grade_says_why_when_the_solutions_are_missing(tmp_path):
    done = motionlib("grade", CORPUS / "good.ipynb", "--out", tmp_path / "out",
                     "--solutions", tmp_path / "nowhere")  # fmt: skip
    assert done.returncode == 1
    assert "motionlib grade:" in done.stderr and "nowhere does not exist" in done.stderr


def test_grade_says_why_when_it_cannot_write_the_reports(tmp_path):
    (tmp_path / "taken").write_text("a file where the output folder should be")
    done = motionlib("grade", CORPUS / "good.ipynb", "--out", tmp_path / "taken",
                     "--solutions", DEMO)  # fmt: skip
    assert done.returncode == 1
    assert f"cannot write the reports to {tmp_path / 'taken'}" in done.stderr
    assert "nothing was graded" in done.stderr and "[1/1]" not in done.stderr  # before grading


def test_grade_says_why_a_grader_step_failed(tmp_path):
    solutions = tmp_path / "solutions"
    solutions.mkdir()
    nb = nbformat.read(DEMO / "01_more.ipynb", as_version=4)
    answer = next(c for c in nb.cells if "answer" in c.metadata.get("tags", []))
    answer.source = answer.source.replace(
        "### BEGIN SOLUTION", "### BEGIN SOLUTION\n    if np.ndim(t) == 1:\n"
        "        raise RuntimeError('the reference broke')"
    )  # fmt: skip
    nbformat.write(nb, solutions / "01_more.ipynb")
    out = tmp_path / "out"
    done = motionlib("grade", DEMO / "01_more.ipynb", "--out", out, "--solutions", solutions)
    assert done.returncode == 1
    assert "1 of 1 submissions could not be graded because of a grader error" in done.stderr
    assert "the reference broke" in done.stderr and str(out / "grading.json") in done.stderr


def test_grade_says_why_when_it_crashes(tmp_path, monkeypatch, capsys):
    from motionlib import cli
    from motionlib.grading import grader as grader_module

    def crash(*args, **kwargs):
        raise RuntimeError("a bug in a grader step")

    monkeypatch.setattr(grader_module, "grade_all", crash)
    status = cli.main(["grade", str(CORPUS / "good.ipynb"), "--out", str(tmp_path / "out"),
                       "--solutions", str(DEMO)])  # fmt: skip
    err = capsys.readouterr().err
    assert status == 1
    assert "motionlib grade: internal error: RuntimeError: a bug in a grader step" in err
    log = Path(err.split("the traceback is in ")[1].split()[0])
    try:
        assert "Traceback" in log.read_text() and "crash" in log.read_text()
    finally:
        log.unlink()
