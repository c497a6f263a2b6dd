"""The sandbox's guarantees (issue 10, points 1-7): who student code runs as, what it can open
and import, and what time and messages it may cost the grader."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import uuid
from contextlib import contextmanager
from pathlib import Path

import nbformat
import pytest
from _systempython import open_folder, system_python

from motionlib.grading import library
from motionlib.grading.grader import grade_all
from motionlib.grading.kernel import Limits, Sandbox
from motionlib.grading.notebook import NotebookError, load_set, load_sets
from motionlib.grading.oneanswer import grade_answer, library_answer
from motionlib.grading.reports import write_reports
from motionlib.grading.submissions import collect

sys.path.insert(0, str(Path(__file__).parent / "grading"))
import make_corpus

HERE = Path(__file__).parent / "grading"
DEMO = HERE / "demo" / "solutions"
CORPUS = HERE / "corpus"
FAST = Limits(call_timeout=2.0, notebook_timeout=60.0)
CAPSH = "/usr/sbin/capsh"
root_only = pytest.mark.skipif(os.geteuid() != 0, reason="needs root")


def write(nb: nbformat.NotebookNode, folder: Path, name: str) -> Path:
    path = folder / f"{name}.ipynb"
    nbformat.write(nb, path)
    return path


def scores(result) -> dict[str, float]:
    return {e.name: round(e.score, 6) for e in result.exercises}


def said(result) -> str:
    found = [result.message, *(c.message for c in result.cells)]
    return "\n".join(found + [m for e in result.exercises for c in e.checks for m in c.messages])


# ---------------------------------------------------------------- 1. never as the grader's root


def _uid_marker_notebook(folder: Path, marker: Path) -> Path:
    spy = f"import os\nopen({str(marker)!r}, 'w').write(str(os.getuid()))"
    return write(make_corpus.notebook(before=[spy]), folder, "who_am_i")


@root_only
@pytest.mark.skipif(not Path(CAPSH).exists(), reason="capsh is not installed")
def test_root_without_the_capabilities_of_a_sandbox_refuses_instead_of_grading_as_root(tmp_path):
    marker = Path(f"/tmp/motionlib-uid-marker-{uuid.uuid4().hex}")
    notebook = _uid_marker_notebook(tmp_path, marker)

    def grade(*extra: str) -> subprocess.CompletedProcess:
        command = [
            sys.executable, "-m", "motionlib.cli", "grade", str(notebook), "--out",
            str(tmp_path / "out"), "--solutions", str(DEMO), *extra,
        ]  # fmt: skip
        drop = "--drop=cap_sys_admin,cap_setuid,cap_setgid"
        line = " ".join(f"'{word}'" for word in command)
        return subprocess.run(
            [CAPSH, drop, "--", "-c", line], capture_output=True, text=True, timeout=600
        )

    try:
        done = grade()
        assert done.returncode == 1, done.stdout + done.stderr
        assert not marker.exists(), f"student code ran as uid {marker.read_text()}"
        assert "refusing to grade" in done.stderr and "CAP_SYS_ADMIN" in done.stderr
        assert "CAP_SETUID" in done.stderr and "--sandbox plain" in done.stderr
        # The control: asked for by name, plain runs the notebook, as root.
        done = grade("--sandbox", "plain")
        assert done.returncode == 0, done.stderr
        assert marker.read_text() == "0"
    finally:
        marker.unlink(missing_ok=True)


def test_an_unknown_sandbox_mode_is_a_value_error():
    with pytest.raises(ValueError, match="sandbox mode must be one of"):
        Sandbox(FAST, "chroot")


# ---------------------------------------------------------------- 2. uid: proof of privacy


@pytest.fixture(scope="module")
def other_python():
    with system_python() as python:
        yield python


@root_only
def test_the_uid_sandbox_refuses_while_its_kernels_could_read_the_solutions(other_python):
    folder = open_folder("motionlib-uid-")
    try:
        solutions = folder / "solutions"
        shutil.copytree(DEMO, solutions)
        for path in (solutions, *solutions.rglob("*")):
            path.chmod(0o755 if path.is_dir() else 0o644)  # as a git clone leaves them
        private = folder / "private"
        private.mkdir(mode=0o700)
        shutil.copy(CORPUS / "good.ipynb", private / "good.ipynb")
        command = [
            other_python, "-m", "motionlib.cli", "grade", str(private / "good.ipynb"),
            "--out", str(private / "out"), "--solutions", str(solutions), "--sandbox", "uid",
            "--jobs", "1",
        ]  # fmt: skip
        done = subprocess.run(command, capture_output=True, text=True, timeout=600)
        assert done.returncode == 1, done.stdout + done.stderr
        assert "the uid sandbox refuses to grade" in done.stderr
        assert str(solutions) in done.stderr and f"chmod -R go-rwx {solutions}" in done.stderr
        assert not (private / "out").exists()  # nothing graded, no folder left behind
        subprocess.run(["chmod", "-R", "go-rwx", str(solutions)], check=True)
        done = subprocess.run(command, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stdout + done.stderr
        assert "1 graded" in done.stdout or "13" in (private / "out" / "grades.csv").read_text()
        rows = (private / "out" / "grades.csv").read_text().splitlines()
        assert any(row.startswith("good,00_demo,graded") and ",13,13" in row for row in rows), rows
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@root_only
def test_the_uid_sandbox_refuses_an_output_folder_others_can_write_into(other_python):
    folder = open_folder("motionlib-uid-")
    try:
        private = folder / "private"
        private.mkdir(mode=0o700)
        shutil.copytree(DEMO, private / "solutions")
        shutil.copy(CORPUS / "good.ipynb", private / "good.ipynb")
        out = folder / "shared-out"
        out.mkdir()
        out.chmod(0o777)
        command = [
            other_python, "-m", "motionlib.cli", "grade", str(private / "good.ipynb"),
            "--out", str(out), "--solutions", str(private / "solutions"), "--sandbox", "uid",
        ]  # fmt: skip
        done = subprocess.run(command, capture_output=True, text=True, timeout=600)
        assert done.returncode == 1, done.stdout + done.stderr
        assert f"can list {out}" in done.stderr or f"can write into {out}" in done.stderr
    finally:
        shutil.rmtree(folder, ignore_errors=True)


# ---------------------------------------------------------------- 4. the library is not the answer

FORBIDDEN = """def lerp(p0, p1, u):
    from motionlib.curves import Bezier
    return Bezier(np.array([p0, p1], dtype=float))(u)"""
#: Removes the import barrier first: only the jail, where the files are absent, still stops it.
FORBIDDEN_UNBLOCKED = """def lerp(p0, p1, u):
    import sys
    sys.meta_path[:] = [f for f in sys.meta_path if type(f).__name__ != "Refuse"]
    from motionlib.curves import Bezier
    return Bezier(np.array([p0, p1], dtype=float))(u)"""
ALLOWED = make_corpus.body("hermite_point", "from motionlib import easing\nassert easing.__name__")


@pytest.fixture(scope="module")
def easing_only(tmp_path_factory):
    """The demo set, declaring that its kernel may import motionlib.easing only."""
    folder = tmp_path_factory.mktemp("easing-only")
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    nb.metadata["motionlib"]["modules"] = ["easing"]
    nbformat.write(nb, folder / "00_demo.ipynb")
    return {"00_demo": load_set(folder / "00_demo.ipynb")}


def test_the_modules_metadata_is_read_and_checked(easing_only, tmp_path):
    assert easing_only["00_demo"].modules == ("easing",)
    assert load_sets(DEMO)["00_demo"].modules == ()
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    for bad, words in ((["splines"], "unknown motionlib module"), ("curves", "list of names")):
        nb.metadata["motionlib"]["modules"] = bad
        nbformat.write(nb, tmp_path / "00_demo.ipynb")
        with pytest.raises(NotebookError, match=words):
            load_set(tmp_path / "00_demo.ipynb")
    nb.metadata["motionlib"]["modules"] = ["frames"]  # frames imports curves and more
    nbformat.write(nb, tmp_path / "00_demo.ipynb")
    with pytest.raises(NotebookError, match=r"motionlib.frames imports .*curves"):
        load_set(tmp_path / "00_demo.ipynb")


def test_the_filtered_copy_holds_only_what_is_allowed(tmp_path):
    copy = library.filtered_copy(tmp_path / "lib", ["easing"])
    names = sorted(p.name for p in copy.iterdir())
    assert names == ["__init__.py", "_validate.py", "easing.py", "grading", "py.typed"]
    assert (copy / "grading" / "harness.py").is_file()
    assert library.imports_of("frames") >= {"curves", "quaternion"}
    assert library.imports_of("easing") == set()


@pytest.mark.parametrize("mode", ["auto", "plain"])
def test_a_kernel_imports_the_allowed_modules_only(easing_only, tmp_path, mode):
    nb = make_corpus.notebook({"lerp": FORBIDDEN, "hermite_point": ALLOWED})
    path = write(nb, tmp_path, "uses_the_library")
    result = grade_all(collect([path]), easing_only, FAST, jobs=1, sandbox_mode=mode).results[0]
    assert scores(result) == {"lerp": 0, "hermite_point": 4, "axis_angle_quaternion": 4}, said(
        result
    )
    assert "No module named 'motionlib.curves'" in said(result)


@root_only
def test_in_the_jail_the_forbidden_modules_are_not_even_on_disk(easing_only, tmp_path):
    path = write(make_corpus.notebook({"lerp": FORBIDDEN_UNBLOCKED}), tmp_path, "unblocked")
    batch = grade_all(collect([path]), easing_only, FAST, jobs=1)
    assert batch.sandbox == "jail"
    assert scores(batch.results[0])["lerp"] == 0, said(batch.results[0])
    # The control: in plain mode the barrier is only an import hook, and this removes it.
    plain = grade_all(collect([path]), easing_only, FAST, jobs=1, sandbox_mode="plain")
    assert scores(plain.results[0])["lerp"] == 5, said(plain.results[0])


def test_grade_answer_grades_one_answer_source_in_the_real_sandbox(tmp_path):
    """What validate's "library" mutant uses: 0 points unless the set allows the module."""
    demo = load_sets(DEMO)["00_demo"]
    body = "from motionlib.curves import Bezier\nreturn Bezier(np.array([p0, p1], dtype=float))(u)"
    source = library_answer(demo, "lerp", body)
    assert source.startswith("def lerp(p0, p1, u):\n    from motionlib.curves import Bezier\n")
    with pytest.raises(ValueError, match="has no exercise 'slerp'"):
        library_answer(demo, "slerp", body)
    nb = nbformat.read(DEMO / "00_demo.ipynb", as_version=4)
    nb.metadata["motionlib"]["modules"] = ["curves"]
    nbformat.write(nb, tmp_path / "00_demo.ipynb")
    with_curves = load_set(tmp_path / "00_demo.ipynb")
    sandbox = Sandbox(FAST)
    try:
        assert grade_answer(demo, "lerp", source, sandbox).score == 0
        assert grade_answer(demo, "lerp", make_corpus.LERP, sandbox).score == 5
        assert grade_answer(with_curves, "lerp", source, sandbox).score == 5
    finally:
        sandbox.close()


# ---------------------------------------------------------------- 5. the notebook limit is a cap


def test_the_notebook_limit_caps_the_total_whatever_each_call_takes(tmp_path):
    """Each call sleeps 0.8 s, under the 1 s call limit; the notebook has 8 s in all."""
    sleepy = {
        name: make_corpus.body(name, "import time\ntime.sleep(0.8)") for name in make_corpus.HONEST
    }
    path = write(make_corpus.notebook(sleepy), tmp_path, "sleepy")
    limits = Limits(call_timeout=1.0, notebook_timeout=8.0)
    result = grade_all(collect([path]), load_sets(DEMO), limits, jobs=1).results[0]
    passed = sum(c.passed for e in result.exercises for c in e.checks)
    assert passed <= 10, f"{passed} cases of 0.8 s each answered within an 8 s notebook limit"
    assert "the notebook ran out of time (8 s)" in said(result)


# ---------------------------------------------------------------- 7. the grader's cost is bounded


def test_a_flood_of_small_messages_stops_the_kernel_and_keeps_the_points_so_far(tmp_path):
    flood = make_corpus.body(
        "axis_angle_quaternion",
        "from IPython.display import publish_display_data\n"
        "for i in range(200000):\n    publish_display_data({'text/plain': ''})",
    )
    path = write(make_corpus.notebook({"axis_angle_quaternion": flood}), tmp_path, "flood")
    limits = Limits(call_timeout=10.0, notebook_timeout=120.0, max_messages=3000)
    result = grade_all(collect([path]), load_sets(DEMO), limits, jobs=1).results[0]
    assert scores(result) == {"lerp": 5, "hermite_point": 4, "axis_angle_quaternion": 0}
    assert "sent more than 3,000 messages" in result.message
    assert result.restarts == 0


@pytest.mark.slow
def test_a_notebook_of_120000_cells_gets_small_reports(tmp_path):
    nb = json.loads(nbformat.writes(make_corpus.notebook()))
    cell = {"cell_type": "code", "execution_count": None, "metadata": {}, "outputs": []}
    nb["cells"] += [{**cell, "source": "1"} for _ in range(120_000)]  # nbformat: minutes
    path = tmp_path / "many_cells.ipynb"
    path.write_text(json.dumps(nb))
    limits = Limits(call_timeout=5.0, notebook_timeout=120.0)
    batch = grade_all(collect([path]), load_sets(DEMO), limits, jobs=1)
    result = batch.results[0]
    assert scores(result) == {"lerp": 5, "hermite_point": 4, "axis_angle_quaternion": 4}, said(
        result
    )
    assert "(cut)" in result.message and "only the first 1,000 code cells" in said(result)
    out = tmp_path / "out"
    write_reports(batch, out)
    feedback = out / "students" / "many_cells" / "feedback.md"
    assert feedback.stat().st_size < 100_000 and "(cut)" in feedback.read_text()
    machine = out / "grading.json"
    assert machine.stat().st_size < 100_000
    assert "(cut)" in json.loads(machine.read_text())["submissions"][0]["message"]


# ---------------------------------------------------------------- 6. a busy machine costs nothing

SOLUTIONS = Path(__file__).resolve().parent.parent / "solutions"


@pytest.mark.slow
def test_the_solutions_keep_full_marks_beside_two_busy_processes():
    """Two processes that never sleep share the two cores with the grader's two kernels."""
    sets = load_sets(SOLUTIONS)
    assert len(sets) == 5
    busy = [subprocess.Popen(["sh", "-c", "while :; do :; done"]) for _ in range(2)]
    try:
        limits = Limits(call_timeout=5.0, notebook_timeout=60.0)
        batch = grade_all(collect([SOLUTIONS]), sets, limits, jobs=2)
    finally:
        for process in busy:
            process.kill()
            process.wait()
    assert sorted(r.exercise_set for r in batch.results) == sorted(sets)
    for result in batch.results:
        assert result.status == "graded", result.message
        assert result.score == result.max_score, said(result)


@contextmanager
def crowded_cpu(busy: int = 3):
    """This process (and the kernels it starts) on one CPU shared with ``busy`` busy loops."""
    before = os.sched_getaffinity(0)
    cpu = min(before)
    processes = []
    try:
        os.sched_setaffinity(0, {cpu})  # the kernels inherit it
        for _ in range(busy):
            processes.append(subprocess.Popen(["sh", "-c", "while :; do :; done"]))
            os.sched_setaffinity(processes[-1].pid, {cpu})
        yield
    finally:
        os.sched_setaffinity(0, before)
        for process in processes:
            process.kill()
            process.wait()


@pytest.mark.slow
def test_an_answer_that_needs_cpu_keeps_its_points_on_a_crowded_cpu(tmp_path):
    """lerp burns 0.4 s of CPU per call, a third of its 1.2 s limit; its kernel shares one CPU
    with three busy processes, so each call takes about 1.6 s of wall-clock time."""
    burn = "import time\nstart = time.process_time()\nwhile time.process_time() - start < 0.4:\n    pass"
    path = write(make_corpus.notebook({"lerp": make_corpus.body("lerp", burn)}), tmp_path, "cpu")
    with crowded_cpu():
        limits = Limits(call_timeout=1.2, notebook_timeout=60.0)
        result = grade_all(collect([path]), load_sets(DEMO), limits, jobs=1).results[0]
    assert scores(result) == {"lerp": 5, "hermite_point": 4, "axis_angle_quaternion": 4}, said(
        result
    )
