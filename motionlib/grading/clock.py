"""Time charged to a student's kernel: wall-clock time minus the time it waited for a CPU.

A busy machine (other graders, ``--jobs 4`` on two cores, a shared server) slows a kernel down
without the student's code doing more work. The grader therefore charges a kernel

    charged = wall - starved,

where ``starved`` is how long the kernel's main thread (the one that runs the student's code)
sat on a run queue, ready but not running. Linux counts that time for every task in the second
field of ``/proc/<pid>/schedstat`` (``run_delay``, nanoseconds; see the kernel's
``Documentation/scheduler/sched-stats.rst``). Sleeping or blocked code is charged in full, so a
``time.sleep`` still times out as before; only waiting for a CPU is free. A wall-clock backstop
(:data:`WALL_FACTOR` times the limit) still stops a kernel that a pathological machine would
otherwise keep alive for ever. Where ``schedstat`` cannot be read, ``starved`` stays 0 and the
charged time is the wall-clock time.
"""

from __future__ import annotations

import time

#: A limit of ``t`` charged seconds also stops the kernel after ``WALL_FACTOR * t + WALL_EXTRA``
#: seconds of wall-clock time, however busy the machine.
WALL_FACTOR = 6.0
WALL_EXTRA = 30.0


def backstop(seconds: float) -> float:
    """The wall-clock limit that goes with a limit of ``seconds`` charged seconds."""
    return WALL_FACTOR * seconds + WALL_EXTRA


def run_delay(pid: int | None) -> float:
    """Seconds the task ``pid`` has waited on a run queue since it started (0 if unknown)."""
    if pid is None:
        return 0.0
    try:
        with open(f"/proc/{pid}/schedstat", "rb") as file:
            fields = file.read(200).split()
        return int(fields[1]) / 1e9
    except (OSError, IndexError, ValueError):
        return 0.0


class Stopwatch:
    """Charged seconds of one task since :meth:`restart` (see the module docstring)."""

    def __init__(self, pid: int | None) -> None:
        self.pid = pid
        self.restart()

    def restart(self) -> None:
        self.wall_start = time.monotonic()
        self.starved_start = run_delay(self.pid)

    def wall(self) -> float:
        return time.monotonic() - self.wall_start

    def starved(self) -> float:
        return max(0.0, run_delay(self.pid) - self.starved_start)

    def charged(self) -> float:
        return max(0.0, self.wall() - self.starved())

    def over(self, limit: float) -> bool:
        """True once ``limit`` charged seconds, or its wall-clock backstop, have passed."""
        return self.charged() >= limit or self.wall() >= backstop(limit)
