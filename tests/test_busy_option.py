"""`pytest --busy N` really loads the machine while the tests run, and cleans up after itself."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BUSY_LOOP = b"while True: pass"


def _busy_children(parent: int) -> list[int]:
    """Running processes started by ``parent`` whose command line is the busy loop."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes()
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        state, ppid = fields[0], int(fields[1])
        if ppid == parent and BUSY_LOOP in cmdline and state != "Z":
            found.append(int(entry.name))
    return sorted(found)


def test_busy_processes_match_the_option(request):
    wanted = request.config.getoption("--busy")
    started = request.config.busy_pids
    assert len(started) == wanted
    # all running, as children of pytest (of the controller when pytest-xdist runs workers)
    assert _busy_children(request.config.busy_parent) == sorted(started)


def test_busy_two_runs_two_loops_and_stops_them():
    this = f"{Path(__file__).relative_to(ROOT)}::test_busy_processes_match_the_option"
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--busy", "2", this],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "--busy: 2 busy processes" in run.stdout
    assert "1 passed" in run.stdout
    pids = [int(p) for p in run.stdout.split("(pids ")[1].split(")")[0].split(", ")]
    assert all(not Path(f"/proc/{pid}").exists() or _zombie(pid) for pid in pids)


def _zombie(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] == "Z"
    except OSError:
        return True
