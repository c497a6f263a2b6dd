"""Test configuration shared by the whole suite."""

import os
import signal
import subprocess
import sys

import matplotlib
import pytest
from hypothesis import settings

# Notebook kernels started by nbval inherit this process's environment: with MPLBACKEND=Agg
# they would produce no images, so it must not be set for them. The tests themselves draw
# off-screen.
os.environ.pop("MPLBACKEND", None)
matplotlib.use("Agg")

import matplotlib.pyplot as plt

settings.register_profile("course", deadline=None, max_examples=100, derandomize=False)
# CI (CI=true) draws the same examples on every run, so that a submission's CI result does not
# depend on the luck of the draw; developers' runs keep exploring new examples.
settings.register_profile("ci", parent=settings.get_profile("course"), derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") == "true" else "course")


def pytest_ignore_collect(collection_path, config):
    """Notebooks under tests/ are test data (the grader's hostile corpus, demo sets), not tests."""
    parts = collection_path.parts
    if collection_path.suffix == ".ipynb" and "tests" in parts:
        return True
    return None


def xdist_group_of(item) -> str:
    """The unit of work pytest-xdist's ``--dist loadgroup`` hands to one worker for ``item``.

    A whole file (a notebook's cells share one kernel, a browser file one JupyterLab, a module
    fixture such as the graded corpus is computed once), except a case of a parametrized test
    marked ``spread`` (validate's five course sets, the five lessons in JupyterLab), which is a
    unit of its own: each case is long, and a worker that takes one pays its fixtures once more.
    """
    if item.get_closest_marker("spread") and hasattr(item, "callspec"):
        return item.nodeid
    return str(item.path)


#: The files that hold the longest units of work (the site build with its five lessons, each
#: lesson in JupyterLab, validate of each course set at 500 seeds), started first, longest first,
#: so that a parallel run does not end with one worker on a long unit while the others wait.
LONGEST_FIRST = (
    "tests/browser/test_site.py",
    "tests/browser/test_lab.py",
    "tests/test_grading_validate.py",
)


def run_order(item) -> tuple[int, int, int]:
    """Where ``item`` goes in the run: the files of :data:`LONGEST_FIRST` first, in that order
    and their ``spread`` cases first; then the other files with slow or browser tests; then the
    rest (a stable sort keeps each file's own order)."""
    path = item.path.as_posix()
    for rank, name in enumerate(LONGEST_FIRST):
        if path.endswith(name):
            return (0, rank, 0 if item.get_closest_marker("spread") else 1)
    if item.get_closest_marker("slow") or "browser" in item.path.parts:
        return (1, 0, 0)
    return (2, 0, 0)


def pytest_collection_modifyitems(config, items):
    """Longest work first (:func:`run_order`; ``course.py test`` passes xdist's
    ``--no-loadscope-reorder``, which would otherwise start the files with the most tests
    first and leave validate's single long cases to the end); with ``--dist loadgroup`` work is
    shared out as :func:`xdist_group_of` says."""
    items.sort(key=run_order)
    if getattr(config.option, "loadgroup", False):  # pytest-xdist --dist loadgroup, in workers too
        for item in items:
            if not item.get_closest_marker("xdist_group"):
                item.add_marker(pytest.mark.xdist_group(xdist_group_of(item)))


@pytest.fixture(autouse=True)
def _close_figures():
    """No test leaves matplotlib figures open for the next one."""
    yield
    plt.close("all")


def pytest_addoption(parser):
    parser.addoption(
        "--busy",
        type=int,
        default=0,
        metavar="N",
        help="run N busy processes (one core each) beside the tests for the whole session, "
        "to prove that nothing depends on an idle machine (.ci/run uses --busy 2)",
    )


_BUSY: list[subprocess.Popen] = []


def pytest_configure(config):
    count = config.getoption("--busy")
    if count < 0:
        raise pytest.UsageError(f"--busy takes a number of processes >= 0, not {count}.")
    worker = getattr(config, "workerinput", None)
    if worker is not None:  # a pytest-xdist worker: the controller runs the busy processes
        config.busy_pids = list(worker["busy_pids"])
        config.busy_parent = worker["busy_parent"]
        return
    config.busy_parent = os.getpid()
    for _ in range(count):
        # Own session, so that the kill below takes exactly these processes and nothing else.
        _BUSY.append(
            subprocess.Popen(
                [sys.executable, "-c", "while True: pass"],
                start_new_session=True,
                stdin=subprocess.DEVNULL,
            )
        )
    # Tests read the pids here: ``from conftest import ...`` can find tests/browser/conftest.py.
    config.busy_pids = [p.pid for p in _BUSY]
    if count:
        pids = ", ".join(str(p.pid) for p in _BUSY)
        print(f"--busy: {count} busy processes beside the tests (pids {pids})", flush=True)


@pytest.hookimpl(optionalhook=True)
def pytest_configure_node(node):
    """pytest-xdist: each worker learns the controller's busy processes."""
    node.workerinput["busy_pids"] = node.config.busy_pids
    node.workerinput["busy_parent"] = node.config.busy_parent


def pytest_unconfigure(config):
    while _BUSY:
        process = _BUSY.pop()
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait()
