"""The grader's parts: submissions, set identification, seeds, judging, the sandbox, reports, CLI."""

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
import numpy as np
import pytest

from motionlib.grading import grader, reports, values
from motionlib.grading.grader import Planned, _Answers, grade_all, judge, plan, student_seed
from motionlib.grading.kernel import Kernel, Limits, OutputBudget, Sandbox
from motionlib.grading.notebook import load_sets, parse_notebook
from motionlib.grading.spec import generated
from motionlib.grading.submissions import collect, identify

HERE = Path(__file__).parent / "grading"
DEMO = HERE / "demo" / "solutions"
CORPUS = HERE / "corpus"
FAST = Limits(call_timeout=2.0, notebook_timeout=30.0)


@pytest.fixture(scope="module")
def sets():
    return load_sets(DEMO)


# ---------------------------------------------------------------- submissions


def test_collect_reads_notebooks_folders_and_zips(tmp_path):
    (tmp_path / "class" / "alice").mkdir(parents=True)
    (tmp_path / "class" / "bob").mkdir()
    (tmp_path / "class" / ".ipynb_checkpoints").mkdir()
    for who in ("alice", "bob"):
        (tmp_path / "class" / who / "hw.ipynb").write_text("{}")
    (tmp_path / "class" / ".ipynb_checkpoints" / "hw-checkpoint.ipynb").write_text("{}")
    with zipfile.ZipFile(tmp_path / "more.zip", "w") as archive:
        archive.writestr("carol.ipynb", "{}")
        archive.writestr("__MACOSX/carol.ipynb", "junk")
        archive.writestr("notes.txt", "not a notebook")
    (tmp_path / "dave.ipynb").write_text("{}")
    found = collect([tmp_path / "class", tmp_path / "more.zip", tmp_path / "dave.ipynb"])
    # a zip's notebooks keep its name; its other files get a row saying they are not graded
    assert [s.id for s in found] == [
        "class/alice/hw", "class/bob/hw", "more/carol", "more/notes.txt", "dave"
    ]  # fmt: skip
    notebooks = [s for s in found if s.kind != "not a notebook"]
    assert [s.id for s in notebooks] == ["class/alice/hw", "class/bob/hw", "more/carol", "dave"]
    assert all(s.data == b"{}" and s.error is None for s in notebooks)
    assert found[2].source.endswith("more.zip:carol.ipynb")
    assert found[3].kind == "not a notebook" and found[3].data is None


def test_collect_reports_bad_inputs_without_stopping(tmp_path):
    (tmp_path / "broken.zip").write_bytes(b"PK not really")
    found = collect([tmp_path / "broken.zip"])
    assert found[0].data is None and "not a readable zip file" in found[0].error
    with pytest.raises(ValueError, match="does not exist"):
        collect([tmp_path / "nobody.ipynb"])


def _nb(metadata=None, cells=()):
    nb = nbformat.v4.new_notebook(cells=list(cells))
    if metadata:
        nb.metadata["motionlib"] = metadata
    return parse_notebook(nbformat.writes(nb))


def test_identify_by_metadata_then_answer_cells_then_function_names(sets):
    assert identify(_nb({"exercise_set": "01_more"}), sets) == ("01_more", "notebook metadata")
    tagged = nbformat.v4.new_code_cell("x = 1")
    tagged.metadata = {"tags": ["answer"], "motionlib": {"exercise": "smoothstep"}}
    assert identify(_nb({"exercise_set": "99_gone"}, [tagged]), sets) == (
        "01_more",
        "answer cell metadata",
    )
    code = nbformat.v4.new_code_cell("def lerp(a):\n    pass\n\ndef hermite_point():\n    pass")
    assert identify(_nb(None, [code]), sets) == ("00_demo", "function names")
    assert identify(_nb(None, [nbformat.v4.new_code_cell("def nothing(): pass")]), sets) == (
        None,
        "",
    )
    broken = nbformat.v4.new_code_cell("def lerp(:")
    assert identify(_nb(None, [broken]), sets) == (None, "")


# ---------------------------------------------------------------- seeds and plans


def test_hidden_inputs_depend_on_the_student_and_the_batch_seed_only(sets):
    demo = sets["00_demo"]
    assert student_seed(7, "alice") == student_seed(7, "alice")
    assert len({student_seed(7, "alice"), student_seed(7, "bob"), student_seed(8, "alice")}) == 3
    a, again, b = plan(demo, 11), plan(demo, 11), plan(demo, 12)
    hidden = [i for i, p in enumerate(a) if p.hidden]
    assert hidden and all(not p.hidden or p.seed is not None for p in a)
    for i in hidden:
        assert a[i].seed == again[i].seed != b[i].seed
        assert (
            values.dumps(a[i].inputs) == values.dumps(again[i].inputs) != values.dumps(b[i].inputs)
        )
    public = [p for p in a if not p.hidden]
    assert [values.dumps(p.inputs) for p in public] == [
        values.dumps(p.inputs) for p in b if not p.hidden
    ]  # public checks are the same for everyone


# ---------------------------------------------------------------- judging


def _planned(check, expected, inputs=None):
    exercise = type("E", (), {"name": "f"})()
    return Planned(exercise, check, True, 1, inputs or [{}] * len(expected), expected)


def test_property_checks_see_only_results_shaped_like_the_reference():
    seen = []

    def unit(inputs, result):
        seen.append(result)
        return None if abs(np.linalg.norm(result) - 1) < 1e-9 else "not a unit vector"

    check = generated("unit", lambda rng: {}, count=4, property=unit)
    planned = _planned(check, [np.array([1.0, 0.0])] * 4)
    answers = [
        (values.dumps(np.array([0.0, 1.0])), None),
        (values.dumps(np.array([1j, 0.0])), None),
        (values.dumps(np.array([2.0, 0.0])), None),
        (None, "raised ValueError: bad"),
    ]
    outcome = judge(planned, answers)
    assert outcome.passed == 1 and outcome.score == pytest.approx(0.25)
    assert outcome.messages == [
        "expected floats, got dtype complex128",
        "not a unit vector",
        "raised ValueError: bad",
    ]
    assert len(seen) == 2  # the complex result never reached the property


def test_a_property_that_breaks_on_odd_data_fails_the_case_only():
    check = generated("p", lambda rng: {}, count=1, property=lambda inputs, result: 1 / 0)
    outcome = judge(_planned(check, [1.0]), [(values.dumps(2.0), None)])
    assert outcome.passed == 0 and "could not be checked (ZeroDivisionError" in outcome.messages[0]


def test_undecodable_results_fail_with_a_message():
    check = generated("g", lambda rng: {}, count=2)
    outcome = judge(_planned(check, [1.0, 1.0]), [('{"$npy": "!!"}', None), ("[" * 5000, None)])
    assert outcome.passed == 0
    assert all(m.startswith("returned data the grader cannot read") for m in outcome.messages)


def test_answers_accept_only_this_batch_and_each_case_once():
    answers = _Answers("n0nce", 3, 2.0)
    assert not answers.on_result({"nonce": "other", "case": 0, "value": "1"})
    assert not answers.on_result({"nonce": "n0nce", "case": 7, "value": "1"})
    assert not answers.on_result({"nonce": "n0nce", "case": True, "value": "1"})
    assert not answers.on_result("junk")
    assert answers.on_result({"nonce": "n0nce", "case": 0, "value": "1"})
    assert not answers.on_result({"nonce": "n0nce", "case": 0, "value": "2"})  # no second answer
    assert answers.results[0] == ("1", None)
    assert not answers.on_timeout()  # case 1 timed out: the first strike
    assert answers.on_result({"nonce": "n0nce", "case": 1, "value": "5"})  # too late: ignored value
    assert answers.results[1][1].startswith("took longer than 2 s")
    assert answers.on_result({"nonce": "n0nce", "case": -1, "error": "no function named f"})
    assert answers.results[2] == (None, "no function named f")


# ---------------------------------------------------------------- the sandbox, seen from inside


@pytest.fixture(scope="module")
def jailed():
    sandbox = Sandbox(FAST)
    kernel = Kernel(sandbox, OutputBudget(1 << 20))
    kernel.start()
    yield sandbox, kernel
    kernel.close()
    sandbox.close()


def run(kernel, code):
    reply = kernel.execute(code, 10)
    assert reply.status == "ok", (reply.ename, reply.evalue)
    return reply.stdout


def test_the_kernel_runs_as_an_unprivileged_user_in_an_empty_folder(jailed):
    sandbox, kernel = jailed
    assert sandbox.mode == "jail", sandbox.reason
    out = run(
        kernel, "import os; print(os.getuid(), os.getgid(), os.getcwd(), sorted(os.listdir('.')))"
    )
    uid, gid, cwd, listing = out.split(" ", 3)
    assert 61000 <= int(uid) < 64000 and uid == gid and cwd == "/home/student"
    assert all(name.startswith(".") for name in eval(listing))  # only the kernel's own dot-folders


def test_the_kernel_sees_none_of_the_grader_world(jailed):
    _, kernel = jailed
    repo = Path(__file__).resolve().parent.parent
    code = (
        "import os, json\n"
        f"paths = [{str(repo / 'solutions')!r}, {str(repo / 'tests')!r}, {str(DEMO)!r}, '/tmp/motionlib-grade-x',"
        " '/work/shared', '/root/.bash_history', '/ipc/kernel.json']\n"
        "print(json.dumps({p: os.path.exists(p) for p in paths}))\n"
        f"print(json.dumps(sorted(os.listdir({str(repo)!r}))))\n"
        "print(json.dumps(sorted(os.listdir('/proc'))))"
    )
    exists, listing, processes = run(kernel, code).splitlines()
    assert not any(json.loads(exists).values()), exists
    assert json.loads(listing) == [".venv", "motionlib"] or set(json.loads(listing)) <= {
        ".venv",
        "motionlib",
    }
    pids = [p for p in json.loads(processes) if p.isdigit()]
    assert len(pids) <= 4, pids  # the jail's init, the kernel and what it started


def test_the_kernel_environment_is_scrubbed_and_has_no_network(jailed):
    _, kernel = jailed
    os.environ["MOTIONLIB_TEST_SECRET"] = "never-seen"
    try:
        out = run(
            kernel,
            "import os, socket, json\n"
            "s = socket.socket(); s.settimeout(2)\n"
            "try:\n    s.connect(('1.1.1.1', 80)); net = 'open'\nexcept OSError as e:\n    net = type(e).__name__\n"
            "print(json.dumps({'env': sorted(os.environ), 'net': net}))",
        )
    finally:
        del os.environ["MOTIONLIB_TEST_SECRET"]
    seen = json.loads(out)
    assert "MOTIONLIB_TEST_SECRET" not in seen["env"] and "PWD" not in seen["env"]
    assert "MOTIONLIB_GRADING" in seen["env"] and seen["net"] != "open"


def test_the_kernel_cannot_write_outside_its_folders(jailed):
    _, kernel = jailed
    out = run(
        kernel,
        "import os\nresults = []\n"
        "for p in ['/usr/x', '/etc/x', '/x', '/work/main/motionlib/x', '/proc/1/root/x']:\n"
        "    try:\n        open(p, 'w').close(); results.append('wrote ' + p)\n"
        "    except OSError as e:\n        results.append(type(e).__name__)\n"
        "open('mine.txt', 'w').write('ok'); open('/tmp/t', 'w').write('ok')\nprint(results)",
    )
    assert "wrote" not in out, out


def test_limits_refuse_memory_processes_and_big_files(jailed):
    _, kernel = jailed
    out = run(
        kernel,
        "import os, time\n"
        "try:\n    bytearray(8 * 2**30); print('allocated')\nexcept MemoryError:\n    print('memory refused')\n"
        "pids, refused = [], 0\n"
        "for _ in range(300):\n"
        "    try:\n        pid = os.fork()\n    except OSError:\n        refused += 1; continue\n"
        "    if pid == 0:\n        time.sleep(5); os._exit(0)\n    pids.append(pid)\n"
        "print('forks', len(pids), refused)\n"
        "try:\n    open('big', 'wb').write(b'x' * (32 << 20)); print('wrote big')\nexcept OSError as e:\n    print('file refused')",
    )
    lines = out.splitlines()
    assert lines[0] == "memory refused"
    _, started, refused = lines[1].split()
    assert int(started) < FAST.processes and int(refused) > 200
    assert lines[2] == "file refused"


# ---------------------------------------------------------------- grading runs: restarts, time


def _notebook(tmp_path, name, sources, exercise_set="00_demo"):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(s) for s in sources])
    nb.metadata["motionlib"] = {"exercise_set": exercise_set}
    path = tmp_path / f"{name}.ipynb"
    nbformat.write(nb, path)
    return path


LERP = "import numpy as np\ndef lerp(p0, p1, u):\n    u = np.asarray(u, float)[..., None]\n    return (1 - u) * np.asarray(p0) + u * np.asarray(p1)"


def test_restarts_are_bounded(tmp_path, sets):
    path = _notebook(tmp_path, "killer", [LERP] + ["import os; os._exit(1)"] * 6)
    limits = Limits(call_timeout=2.0, notebook_timeout=30.0, max_restarts=2)
    result = grade_all(collect([path]), sets, limits, jobs=1).results[0]
    assert result.status == "graded" and result.restarts == 2
    statuses = [c.status for c in result.cells]
    assert statuses == ["ok", "skipped", "skipped", "killed", "skipped", "skipped", "skipped"]
    assert "it stopped the kernel (the kernel exited (status 1))" in result.cells[1].message
    assert "gave up after 2 kernel restarts" in result.message
    assert result.exercises[0].score == 0  # never got a kernel that survived its cells


def test_the_notebook_time_limit_ends_grading_cleanly(tmp_path, sets):
    path = _notebook(tmp_path, "slow", [LERP] + ["import time; time.sleep(1.5)"] * 6)
    limits = Limits(call_timeout=2.0, notebook_timeout=6.0)
    result = grade_all(collect([path]), sets, limits, jobs=1).results[0]
    assert result.status == "graded" and "ran out of time (6 s)" in result.message
    statuses = [c.status for c in result.cells]
    assert statuses[0] == "ok" and statuses[-1] == "skipped"  # 9 s of cells do not fit in 6 s
    assert result.score == 0 and "ran out of time" in result.exercises[0].checks[0].messages[0]


def test_a_broken_reference_is_a_grader_error_not_a_student_zero(tmp_path):
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    nb.cells[3].source = nb.cells[3].source.replace("return (1 - u) * p0 + u * p1", "return 1 / 0")
    (tmp_path / "sol").mkdir()
    nbformat.write(nb, tmp_path / "sol" / "00_demo.ipynb")
    result = grade_all(collect([CORPUS / "good.ipynb"]), load_sets(tmp_path / "sol"), FAST).results[
        0
    ]
    assert result.status == "error" and "reference answer of lerp fails" in result.message


# ---------------------------------------------------------------- reports


def test_feedback_escapes_what_came_from_the_student():
    result = grader.Result("eve|`x`", "eve.ipynb", "graded", exercise_set="00_demo", max_score=1)
    check = grader.CheckOutcome(
        "c", True, 1, 0, 1, 0, 5, "allclose", 0, 0, "", ["returned the string '| <script> ` #'"]
    )
    result.exercises = [grader.ExerciseOutcome("lerp", 1, [check])]
    text = reports.feedback(result)
    assert "\\|" in text and "<script>" not in text and "\\`" in text
    assert text.count("|") == text.count("\\|") + 15  # only the table's own pipes are bare


def test_gradebook_has_a_column_per_exercise_of_every_set():
    a = grader.Result("a", "a", "graded", exercise_set="00_demo", max_score=5)
    a.exercises = [grader.ExerciseOutcome("lerp", 5, [])]
    b = grader.Result("b", "b", "graded", exercise_set="01_more", max_score=4)
    b.exercises = [grader.ExerciseOutcome("smoothstep", 4, [])]
    c = grader.Result("c", "c", "unreadable", message="not valid JSON")
    rows = list(csv.reader(io.StringIO(reports.gradebook([a, b, c]))))
    assert rows[0] == [
        "student",
        "exercise_set",
        "status",
        "lerp",
        "smoothstep",
        "total",
        "max_total",
    ]
    assert rows[1] == ["a", "00_demo", "graded", "0", "", "0", "5"]
    assert rows[3] == ["c", "", "unreadable", "", "", "0", "0"]
    assert (
        reports.gradescope(c)["score"] == 0 and "not valid JSON" in reports.gradescope(c)["output"]
    )


# ---------------------------------------------------------------- the command


def motionlib(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "motionlib.cli", *map(str, args)],
        capture_output=True, text=True, cwd=cwd, timeout=300,
    )  # fmt: skip


def test_grade_command_writes_every_report_and_exits_zero(tmp_path):
    batch = [CORPUS / "good.ipynb", CORPUS / "stub.ipynb", CORPUS / "invalid_json.txt"]
    done = motionlib(
        "grade", *batch, "--out", tmp_path, "--solutions", DEMO, "--timeout", 2, "--seed", 3
    )
    assert done.returncode == 0, done.stderr
    assert "graded 2, failed to run 1, mean score 6.5 / 13 (50%)" in done.stdout
    progress = [line for line in done.stderr.splitlines() if line.startswith("[")]
    assert len(progress) == 3 and any("good: 13/13" in line for line in progress)
    for who in ("good", "stub", "invalid_json"):
        assert (tmp_path / "students" / who / "feedback.md").is_file()
        assert set(json.loads((tmp_path / "students" / who / "results.json").read_text())) >= {
            "score", "tests", "output", "visibility"
        }  # fmt: skip
    assert json.loads((tmp_path / "grading.json").read_text())["seed"] == 3
    assert (tmp_path / "grades.csv").read_text().count("\n") == 4


def test_grade_command_exit_status_when_it_cannot_work(tmp_path):
    missing = motionlib("grade", tmp_path / "nobody.ipynb", "--out", tmp_path, "--solutions", DEMO)
    assert missing.returncode == 2 and "does not exist" in missing.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    none = motionlib("grade", CORPUS / "good.ipynb", "--out", tmp_path, "--solutions", empty)
    assert none.returncode == 1 and "no NN_*.ipynb exercise sets" in none.stderr
    usage = motionlib("grade", "--out", tmp_path)
    assert usage.returncode == 2


def test_submissions_with_the_same_file_name_keep_their_folder(tmp_path):
    for folder in ("alice", "bob"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "hw1.ipynb").write_text("{}")
    found = collect([tmp_path / "alice" / "hw1.ipynb", tmp_path / "bob" / "hw1.ipynb"])
    assert [s.id for s in found] == ["alice/hw1", "bob/hw1"]
