"""Headless runs: each lesson by plain ``jupyter nbconvert --execute``, and the static site.

Issue 12 asks that a lesson run headless with nbconvert and nbclient's defaults (no timeout
given, nothing of ours configured) in at most 60 s, and that ``course.py site`` build the whole
site, precomputed explorer pictures included, in at most 5 minutes. Each is timed once (a run is
long enough that the best of several would only cost time); the lessons run from a temporary
copy, so the committed notebooks are never rewritten. ``--quick`` times Lesson 1 only and skips
the site.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.common import Result

ROOT = Path(__file__).resolve().parent.parent
LESSON_BUDGET = 60.0
SITE_BUDGET = 300.0


def _environment() -> dict[str, str]:
    # What a user's shell has: no MPLBACKEND, no MOTIONLIB_VIZ of ours.
    return {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "MOTIONLIB_VIZ")}


def time_lesson(lesson: Path, folder: Path) -> float:
    """Seconds for ``jupyter nbconvert --to notebook --execute`` of a copy of ``lesson``."""
    copy = folder / lesson.name
    shutil.copy(lesson, copy)
    command = [sys.executable, "-m", "jupyter", "nbconvert", "--to", "notebook", "--execute"]
    command += ["--output", copy.name, str(copy)]
    start = time.perf_counter()
    done = subprocess.run(command, cwd=folder, env=_environment(), capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"nbconvert failed on {lesson.name}:\n{done.stderr[-2000:]}")
    return elapsed


def time_site(folder: Path) -> tuple[float, float]:
    """Seconds to build the site with ``--solutions``, and its size in MB."""
    out = folder / "site"
    command = [sys.executable, "-m", "motionlib.site", "--out", str(out), "--solutions"]
    start = time.perf_counter()
    done = subprocess.run(command, cwd=ROOT, env=_environment(), capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"the site did not build:\n{done.stderr[-2000:]}")
    size = sum(p.stat().st_size for p in out.rglob("*") if p.is_file()) / 1e6
    return elapsed, size


def run(quick: bool = False) -> list[Result]:
    lessons = sorted((ROOT / "lessons").glob("[0-9][0-9]_*.ipynb"))
    if quick:
        lessons = lessons[:1]
    results = []
    with tempfile.TemporaryDirectory(prefix="motionlib-headless-") as base:
        folder = Path(base)
        (folder / "lessons").mkdir()
        for lesson in lessons:
            seconds = time_lesson(lesson, folder / "lessons")
            results.append(
                Result(
                    f"nbconvert --execute {lesson.stem}",
                    seconds,
                    LESSON_BUDGET,
                    "seconds",
                    "nbclient's defaults",
                )
            )
        if not quick:
            seconds, size = time_site(folder)
            results.append(
                Result(
                    "course.py site (lessons and solutions)",
                    seconds,
                    SITE_BUDGET,
                    "seconds",
                    f"{size:.0f} MB, at most 80 MB",
                )
            )
    return results
