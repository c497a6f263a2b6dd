"""Kernel time of one slider step of a live explorer: update, draw (blit or full) and PNG.

    .venv/bin/python benchmarks/diag_kernel_steps.py              # the 3-D explorers (L3, L4)
    .venv/bin/python benchmarks/diag_kernel_steps.py --lesson 5   # Lesson 5's explorers
    .venv/bin/python benchmarks/diag_kernel_steps.py --turns 6    # also a turn of each 3-D view

Run on demand (the suite does not run it). Each explorer is built under ``MOTIONLIB_VIZ=live``
(a ``LiveCanvas`` whose pictures go nowhere: ``send_binary`` is a no-op, the PNG is still
encoded), its first picture is drawn as the browser would ask for it, then every control takes
``--steps`` steps of one slider step each (a menu: each option, then back), as arrow keys do.
Each step is timed from setting the control's value to the PNG made (``control.value = v``
calls ``update``, ``draw_changed`` and ``get_diff_image``), in wall time and in the process's
CPU time (the wall time grows with a busy machine, the CPU time much less). The table gives
the median over every step but each explorer's first two (its first pictures, which find the
front), and how the canvas made the pictures (``last_draw``: blit, axes, full). ``--turns N``
also drags across each 3-D axes in N moves, each answered by the picture the browser asks for
(a turned view is drawn in full), and gives their median.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


#: The explorers with a 3-D axes of Lessons 3 and 4, and the smoothing explorer beside them.
THREE_D = (
    "l3.euler_explorer",
    "l3.quaternion_explorer",
    "l3.flight_explorer",
    "l4.frame_explorer",
    "l4.banking_explorer",
    "l4.flight_explorer",
    "l4.smoothing_explorer",
    "l4.path_editor",
    "l4.ride_explorer",
)


def _explorers(lesson: int | None) -> dict:
    """The explorers of one lesson (Lessons 3 and 4: those of :data:`THREE_D`; None: all of
    :data:`THREE_D`), taken from the tests' list of every explorer (``tests/_explorers.py``)."""
    tests = str(ROOT / "tests")
    if tests not in sys.path:
        sys.path.insert(0, tests)
    from _explorers import EXPLORERS

    if lesson == 5:
        return {k: v for k, v in EXPLORERS.items() if k.startswith("l5.")}
    return {k: EXPLORERS[k] for k in THREE_D if lesson is None or k.startswith(f"l{lesson}.")}


def _values(control, steps: int) -> list:
    """One slider step at a time away from the value, ``steps`` times (turning back at an
    end); a menu's other options, then its own."""
    import ipywidgets as widgets

    if isinstance(control, widgets.Dropdown):
        options = list(control.options)
        i = options.index(control.value)
        return options[i + 1 :] + options[:i] + [control.value]
    value, sign, found = control.value, 1, []
    for _ in range(steps):
        if not control.min <= value + sign * control.step <= control.max:
            sign = -sign
        value = value + sign * control.step
        found.append(value)
    return found


def _timed(action) -> tuple[float, float]:
    wall, cpu = time.perf_counter(), time.process_time()
    action()
    return 1e3 * (time.perf_counter() - wall), 1e3 * (time.process_time() - cpu)


def _turn(fig, ax, moves: int) -> list[tuple[float, float]]:
    """Drag across a 3-D axes in ``moves`` moves, each answered by a picture (timed)."""
    import numpy as np
    from matplotlib.backend_bases import MouseEvent

    canvas, box = fig.canvas, ax.bbox
    a = np.array([box.x0 + 0.5 * box.width, box.y0 + 0.5 * box.height])
    b = a + np.array([0.3 * box.width, 0.1 * box.height])
    MouseEvent("button_press_event", canvas, *a, button=1)._process()
    times = []
    for f in np.linspace(0, 1, moves + 1)[1:]:
        MouseEvent("motion_notify_event", canvas, *(a + f * (b - a)), button=1)._process()
        times.append(_timed(lambda: canvas.handle_draw({"type": "draw"})))
    MouseEvent("button_release_event", canvas, *b, button=1)._process()
    return times


def run(lesson: int | None, steps: int, turns: int) -> list[dict]:
    os.environ["MOTIONLIB_VIZ"] = "live"
    import matplotlib

    matplotlib.use("agg")
    import IPython.display

    IPython.display.display = lambda *args, **kwargs: None  # no front end here
    rows = []
    for name, make in _explorers(lesson).items():
        panel = make()
        fig, canvas = panel.figure, panel.figure.canvas
        canvas.send_binary = lambda data: None
        canvas.handle_draw({"type": "draw"})  # the first picture, as the browser asks for it
        walls, cpus, kinds = [], [], []
        for control in panel.kwargs_widgets:
            for value in _values(control, steps):
                wall, cpu = _timed(lambda c=control, v=value: setattr(c, "value", v))
                walls.append(wall)
                cpus.append(cpu)
                kinds.append(canvas.last_draw)
        row = {
            "name": name,
            "steps": len(walls),
            "wall": statistics.median(walls[2:]),
            "cpu": statistics.median(cpus[2:]),
            "kinds": Counter(kinds[2:]),
        }
        spaces = [ax for ax in fig.axes if ax.name == "3d"]
        if turns and spaces:
            turned = _turn(fig, spaces[0], turns)
            row["turn_wall"] = statistics.median(t for t, _ in turned)
            row["turn_cpu"] = statistics.median(c for _, c in turned)
        rows.append(row)
        print(_line(row), flush=True)
    return rows


def _line(row: dict) -> str:
    kinds = ", ".join(f"{k} {n}" for k, n in sorted(row["kinds"].items()))
    turn = ""
    if "turn_cpu" in row:
        turn = f"   turn {row['turn_wall']:6.1f} ms wall {row['turn_cpu']:6.1f} ms CPU"
    return (
        f"{row['name']:<36} {row['steps']:>3} steps  {row['wall']:6.1f} ms wall "
        f"{row['cpu']:6.1f} ms CPU  ({kinds}){turn}"
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--lesson", type=int, choices=(3, 4, 5), default=None)
    parser.add_argument("--steps", type=int, default=6, help="slider steps per control")
    parser.add_argument("--turns", type=int, default=0, help="moves of a drag across 3-D axes")
    args = parser.parse_args(argv)
    print(f"kernel step (update + draw + PNG), median over steps, {os.cpu_count()} cores")
    rows = run(args.lesson, args.steps, args.turns)
    print(
        f"\nall: {statistics.median(r['wall'] for r in rows):.1f} ms wall, "
        f"{statistics.median(r['cpu'] for r in rows):.1f} ms CPU (median of the medians)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
