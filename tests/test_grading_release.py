"""The committed exercises/ is what `motionlib release` writes from solutions/, up to rounding.

Expected values are computed by the reference answers, so another processor may write one of them
a unit in the last place away: the sync check compares check files as data (floats within a
relative 1e-12) and everything else exactly (see motionlib.grading.staleness).
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from motionlib.grading import values
from motionlib.grading.release import release_files
from motionlib.grading.staleness import committed_files, differences, explain

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def released():
    return release_files(ROOT / "solutions")


def test_exercises_folder_is_in_sync_with_release(released):
    committed = committed_files(ROOT / "exercises")
    found = differences(committed, released)
    assert not found, explain(found)
    sets = sorted(p.stem for p in (ROOT / "solutions").glob("[0-9][0-9]_*.ipynb"))
    assert sorted(n[:-6] for n in released if n.endswith(".ipynb")) == sets


def _first_float_expected(document):
    """(exercise, check, case) indices of the first case whose expected value holds floats."""
    for e, exercise in enumerate(document["exercises"]):
        for c, check in enumerate(exercise["checks"]):
            for k, case in enumerate(check["cases"]):
                value = values.decode(case["expected"])
                if isinstance(value, np.ndarray) and value.dtype.kind == "f" and value.size:
                    if np.any(value != 0):
                        return e, c, k, value
                if type(value) is float and value != 0:
                    return e, c, k, value
    raise AssertionError("no public check with a nonzero float expected value")


def _with_expected(released, path, change):
    """The released files with the first float expected value of ``path`` changed."""
    document = json.loads(released[path])
    e, c, k, value = _first_float_expected(document)
    if isinstance(value, np.ndarray):
        value = value.copy()
        i = int(np.flatnonzero(value)[0])
        value.flat[i] = change(float(value.flat[i]))
    else:
        value = change(value)
    document["exercises"][e]["checks"][c]["cases"][k]["expected"] = values.encode(value)
    return {**released, path: json.dumps(document)}


@pytest.mark.parametrize("path", ["checks/03_quaternions.json", "checks/02_arc_length.json"])
def test_one_unit_in_the_last_place_is_not_stale(released, path):
    changed = _with_expected(released, path, lambda x: float(np.nextafter(x, np.inf)))
    assert changed[path] != released[path]
    assert differences(changed, released) == []


@pytest.mark.parametrize("path", ["checks/03_quaternions.json", "checks/02_arc_length.json"])
def test_a_changed_expected_value_is_stale(released, path):
    changed = _with_expected(released, path, lambda x: x * (1 + 1e-9))
    found = differences(changed, released)
    assert len(found) == 1 and found[0].path == path and "expected" in found[0].where
    message = explain(found)
    assert "floating-point arithmetic" in message and "do not run" in message


def test_a_changed_hint_is_stale_and_says_to_release(released):
    path = "checks/01_interpolation.json"
    document = json.loads(released[path])
    check = document["exercises"][0]["checks"][0]
    check["hint"] = check["hint"] + " (edited)"
    found = differences({**released, path: json.dumps(document)}, released)
    assert [d.where.endswith(".hint") for d in found] == [True]
    message = explain(found)
    assert "is stale" in message and "run `motionlib release`" in message


def test_a_changed_statement_missing_or_extra_file_is_stale(released):
    notebook = next(n for n in released if n.endswith(".ipynb"))
    edited = {**released, notebook: released[notebook].replace("def ", "def  ", 1)}
    assert [d.path for d in differences(edited, released)] == [notebook]
    fewer = {k: v for k, v in released.items() if k != notebook}
    assert [d.path for d in differences(fewer, released)] == [notebook]
    extra = {**released, "checks/99_old.json": "{}"}
    assert [d.path for d in differences(extra, released)] == ["checks/99_old.json"]


def test_release_check_reports_without_writing(tmp_path):
    out = tmp_path / "exercises"
    command = [sys.executable, "-m", "motionlib.cli", "release", "--solutions"]
    command += [str(ROOT / "tests" / "grading" / "demo" / "solutions"), "--out", str(out)]
    command += ["--check"]
    missing = subprocess.run(command, capture_output=True, text=True)
    assert missing.returncode == 1 and "stale" in missing.stdout + missing.stderr
    assert not out.exists()
    subprocess.run(
        [*command[:-1], "--bundle", str(tmp_path / "b.zip")], check=True, capture_output=True
    )
    ok = subprocess.run(command, capture_output=True, text=True)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert "in sync" in ok.stdout
