#!/usr/bin/env python3
"""The course's two commands; each works on a fresh clone with nothing installed but Python 3.10+.

    python3 course.py lab           open the course in JupyterLab (installs it into .venv first)
    python3 course.py test [ARGS]   install what the tests need into .venv and run every test;
                                    ARGS go to pytest, e.g. -m "not browser" to skip the browser tests
    python3 course.py site [ARGS]   build the static site of the lessons into site/ (ARGS: --solutions
                                    to add the worked solutions, --out DIR for another folder)
    python3 course.py bench [ARGS]  the benchmarks against their peers (ARGS go to benchmarks/run.py);
                                    nbgrader, the grader's anchor, gets a venv of its own, .venv-nbgrader,
                                    so that its JupyterLab extensions never enter the course's .venv

Both create the virtual environment ``.venv`` next to this file on first use and reuse it later.
``test`` also installs Chromium with apt when the browser tests need it and it is missing (as
root; otherwise it says what to install).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
NBGRADER_VENV = ROOT / ".venv-nbgrader"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
PYTHON = BIN / ("python.exe" if os.name == "nt" else "python")
CHROMIUM = "/usr/bin/chromium"


def run(*command: str | os.PathLike, **kwargs) -> None:
    print("+", " ".join(str(c) for c in command), flush=True)
    subprocess.run([str(c) for c in command], check=True, **kwargs)


#: What each install brings, for the first-use message: (what, size, time with a warm cache).
INSTALLS = {
    None: (
        "JupyterLab, numpy, matplotlib, ipywidgets and motionlib",
        "about 600 MB",
        "1-3 minutes",
    ),
    "test": (
        "the course with the test tools (pytest, nbval, hypothesis, scipy, geomdl, splines, "
        "playwright, ruff)",
        "about 800 MB",
        "1-3 minutes",
    ),
    "site": ("the course with MathJax for the static site", "about 600 MB", "1-3 minutes"),
}


def ensure_venv(extra: str | None) -> None:
    if sys.version_info < (3, 10):  # noqa: UP036 (this script runs before any venv exists)
        raise SystemExit(f"Python 3.10 or newer is needed; this is {sys.version.split()[0]}.")
    what, size, duration = INSTALLS[extra]
    first = not PYTHON.exists()
    if first:
        print(
            f"First use: creating the virtual environment {VENV} and installing {what} into it "
            f"({size}; {duration} with a fast connection, longer on a slow one). Later starts "
            "only check that it is up to date.",
            flush=True,
        )
        venv.EnvBuilder(with_pip=True).create(VENV)
    else:
        print(f"checking that {VENV} has {what} (a few seconds)", flush=True)
    target = f"{ROOT}[{extra}]" if extra else str(ROOT)
    started = time.monotonic()
    run(PYTHON, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-e", target)
    if first:
        print(f"installed in {time.monotonic() - started:.0f} s", flush=True)


def browser_tests_selected(args: list[str]) -> bool:
    joined = " ".join(args)
    return "not browser" not in joined


def ensure_chromium() -> None:
    if Path(CHROMIUM).exists() or shutil.which("chromium"):
        return
    if hasattr(os, "geteuid") and os.geteuid() == 0 and shutil.which("apt-get"):
        env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
        run("apt-get", "update", "-qq", env=env)
        run("apt-get", "install", "-y", "-qq", "chromium", env=env)
        return
    print(
        "Chromium is not installed, so the browser tests will fail. Install it "
        "(Debian/Ubuntu: sudo apt-get install chromium) or skip them with: "
        'python3 course.py test -m "not browser"',
        flush=True,
    )


def lab() -> int:
    ensure_venv(None)
    command = [
        BIN / "jupyter",
        "lab",
        f"--ServerApp.root_dir={ROOT}",
        "--ServerApp.default_url=/lab/tree/lessons",
    ]
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        command.append("--allow-root")
    run(*command)
    return 0


def parallel(args: list[str]) -> list[str]:
    """pytest-xdist options: one worker per core (at most 4), whole files to a worker (a
    notebook's cells share one kernel, a browser file one JupyterLab) but the cases of a test
    marked ``spread`` shared out, longest work first (see conftest.py); none if ARGS choose."""
    chosen = any(
        a in ("-n", "--numprocesses", "no:xdist") or a.startswith(("-n", "--numprocesses="))
        for a in args
    )
    cores = os.cpu_count() or 1
    if chosen or cores < 2:
        return []
    # --no-loadscope-reorder: keep conftest's longest-first order (xdist would start the
    # files with the most tests first, and validate's long single cases last)
    return ["-n", str(min(cores, 4)), "--dist", "loadgroup", "--no-loadscope-reorder"]


def test(args: list[str]) -> int:
    ensure_venv("test")
    if browser_tests_selected(args):
        ensure_chromium()
    args = [*parallel(args), *args]
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    print("+ pytest", " ".join(args), flush=True)
    return subprocess.run([str(PYTHON), "-m", "pytest", *args], cwd=ROOT, env=env).returncode


def bench(args: list[str]) -> int:
    ensure_venv("test")
    env = dict(os.environ)
    if "--quick" not in args:
        nbgrader = NBGRADER_VENV / BIN.name / "nbgrader"
        if not nbgrader.exists():
            venv.EnvBuilder(with_pip=True).create(NBGRADER_VENV)
            run(NBGRADER_VENV / BIN.name / "python", "-m", "pip", "install", "--quiet", "nbgrader")
        env["MOTIONLIB_NBGRADER"] = str(nbgrader)
    return subprocess.run([str(PYTHON), "benchmarks/run.py", *args], cwd=ROOT, env=env).returncode


def site(args: list[str]) -> int:
    ensure_venv("site")
    if "--out" not in args and not any(a.startswith("--out=") for a in args):
        args = [*args, "--out", str(ROOT / "site")]
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    command = [str(PYTHON), "-m", "motionlib.site", "--root", str(ROOT), *args]
    return subprocess.run(command, cwd=ROOT, env=env).returncode


COMMANDS = {"lab": lambda args: lab(), "test": test, "site": site, "bench": bench}


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in COMMANDS:
        print(__doc__)
        return 2
    return COMMANDS[argv[0]](argv[1:])


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
