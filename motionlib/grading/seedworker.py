"""The seed check of ``motionlib validate`` (point 5) shared out among worker processes.

The reference is graded against itself under 500 student ids; each id is independent of the
others, so the ids are cut into contiguous runs, one per worker. A worker is
``python -m motionlib.grading.seedworker``: it reads its job as JSON on stdin (the solutions
notebook's path and the :func:`fingerprint` of the set being validated, its run of ids, and
whether the run is the first), loads the set from the notebook, checks that it is the same
set, runs :func:`motionlib.grading.validate.seed_losses` and writes the losses as JSON on
stdout. The runs' losses, put back in id order, are what one
process finds.

A fresh interpreter rather than :mod:`multiprocessing`: a spawned child imports the caller's
``__main__`` again (an instructor's script that calls ``validate`` without a main guard would
start validating once more in every child), and a forked one inherits the threads of the
kernels graded just before.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .notebook import ExerciseSet

#: Lost points of the seed check: {(exercise, check): [(student id, why), ...]}, in id order;
#: exercise "" is a failure to plan one id's checks, its message in place of the check.
Lost = dict[tuple[str, str], list[tuple[str, str]]]


class WorkerError(RuntimeError):
    """A worker of the seed check failed: the sentence says which ids and why."""


def runs(ids: Sequence[str], jobs: int) -> list[list[str]]:
    """``ids`` cut into at most ``jobs`` contiguous runs whose lengths differ by one at most."""
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs must be a positive integer; got {jobs!r}.")
    count = min(jobs, len(ids))
    size, extra = divmod(len(ids), count) if count else (0, 0)
    out, start = [], 0
    for k in range(count):
        end = start + size + (1 if k < extra else 0)
        out.append(list(ids[start:end]))
        start = end
    return out


def fingerprint(exercise_set: ExerciseSet) -> str:
    """SHA-256 of what a set was loaded from: its notebook's metadata and cells (kind,
    source, tags, exercise) and the modules its kernels may import."""
    notebook = exercise_set.notebook
    content = {
        "metadata": notebook.metadata,
        "cells": [[c.kind, c.source, list(c.tags), c.exercise] for c in notebook.cells],
        "modules": list(exercise_set.modules),
    }
    text = json.dumps(content, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()


def _run(job: dict, env: dict[str, str]) -> tuple[int, str, str]:
    process = subprocess.Popen(
        [sys.executable, "-m", "motionlib.grading.seedworker"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        text=True,
    )
    out, err = process.communicate(json.dumps(job))
    return process.returncode, out, err


def losses_in_workers(
    exercise_set: ExerciseSet, ids: Sequence[str], jobs: int, first: bool = True
) -> Lost:
    """The seed check of ``exercise_set`` under ``ids``, in ``jobs`` worker processes at once,
    each loading the set from its notebook again; raises :class:`WorkerError` when a worker
    fails, or finds in the notebook another set than ``exercise_set``. ``first``: ``ids``
    starts with the check's first id (see :func:`~motionlib.grading.validate.seed_losses`)."""
    path = Path(exercise_set.path).resolve()
    digest = fingerprint(exercise_set)
    # the caller's import path, in its order: the workers import the same motionlib and the
    # same libraries as the process that loaded the set
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    parts = runs(ids, jobs)
    jobs_ = [
        {"path": str(path), "digest": digest, "ids": part, "first": first and k == 0}
        for k, part in enumerate(parts)
    ]
    with ThreadPoolExecutor(len(jobs_)) as pool:
        done = list(pool.map(lambda job: _run(job, env), jobs_))
    lost: Lost = {}
    for part, (code, out, err) in zip(parts, done, strict=True):
        where = f"{len(part)} student ids ({part[0]!r} to {part[-1]!r})"
        if code != 0:
            tail = " | ".join(err.strip().splitlines()[-3:]) or "no message"
            raise WorkerError(
                f"the seed check of {where} failed in a worker process (exit status {code}): {tail}"
            )
        try:
            found = json.loads(out)["lost"]
        except (ValueError, KeyError, TypeError):
            raise WorkerError(
                f"the seed check of {where}: its worker process wrote no result ({out[:200]!r})"
            ) from None
        for exercise, check, entries in found:
            lost.setdefault((exercise, check), []).extend(tuple(e) for e in entries)
    return lost


def main() -> int:
    """Run one job (see the module docstring): its losses on stdout, exit status 0."""
    from .notebook import load_set
    from .validate import seed_losses

    job = json.load(sys.stdin)
    path = Path(job["path"])
    result = sys.stdout
    sys.stdout = sys.stderr  # what the notebook's cells print must not mix with the result
    try:
        exercise_set = load_set(path)
        if fingerprint(exercise_set) != job["digest"]:
            print(
                f"{path} is not the set being validated: it changed after validate loaded it; "
                "run validate again.",
                file=sys.stderr,
            )
            return 2
        lost = seed_losses(exercise_set, job["ids"], job["first"])
    finally:
        sys.stdout = result
    json.dump({"lost": [[e, c, where] for (e, c), where in lost.items()]}, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
