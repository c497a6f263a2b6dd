"""Explorer latency in a real browser: from a key press on a slider to the updated picture.

A JupyterLab over a temporary copy of the lessons (``tests/browser/labserver.py``) and headless
Chromium (Playwright, ``/usr/bin/chromium``): each lesson is opened and run, then every slider of
every explorer gets one arrow-key press, and the page's own clock (``performance.now()``) times
the press to the next painting of that explorer's picture (an ipympl canvas's ``drawImage``, or
a new inline ``<img>``). The driver focuses the slider and tells the page what to wait for
(``labdriver.press_and_time``), presses the key 0.15 s later, as a person's key press follows
their click, and asks the page nothing until the picture comes: a student's browser runs no
Playwright queries in the middle of a step. JupyterLab keeps its own windowing of the
notebook, as a student's browser does (the browser tests render every cell instead, to read
them all). The median and the 90th percentile over all sliders of all lessons are reported
against 120 ms and 250 ms, and the median of each lesson beside them.

``MOTIONLIB_VIZ=static python3 course.py bench browser`` measures the inline-PNG explorers (the
way every explorer drew before the live canvases) for comparison. ``--quick`` measures Lesson 1
only. Without Chromium the benchmark reports that and measures nothing.

``python -m benchmarks.bench_browser`` measures, with no browser, what one slider step costs in
the kernel with ipympl's plain canvas and with motionlib's (:func:`kernel_step_costs`).
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from benchmarks.common import Result

ROOT = Path(__file__).resolve().parent.parent
BROWSER_TESTS = ROOT / "tests" / "browser"

MEDIAN_TARGET = 0.120
P90_TARGET = 0.250


def percentile(values: list[float], q: float) -> float:
    """The ``q`` quantile (0..1) of ``values``, linear between order statistics."""
    ordered = sorted(values)
    position = q * (len(ordered) - 1)
    low = int(position)
    high = min(low + 1, len(ordered) - 1)
    return ordered[low] + (position - low) * (ordered[high] - ordered[low])


#: What the other processes of the machine (not this benchmark's server, kernel, browser and
#: driver) used of its cores while the sliders were swept, as a fraction (set by ``measure``).
OTHERS_LOAD: dict[str, float] = {}


def measure(lessons: list[str], mode: str) -> dict[str, list[dict]]:
    """Every slider's record (see ``labdriver.sweep_sliders``) for each lesson.

    Also sets :data:`OTHERS_LOAD` for each lesson: a shared machine's other work slows every
    step here (``benchmarks/diag_latency.py`` shows the kernel waiting for a core).
    """
    from benchmarks.diag_latency import cpu_between, process_times

    if str(BROWSER_TESTS) not in sys.path:
        sys.path.insert(0, str(BROWSER_TESTS))
    import labdriver
    import labserver

    results: dict[str, list[dict]] = {}
    with tempfile.TemporaryDirectory(prefix="motionlib-bench-") as base:
        env = {"MOTIONLIB_VIZ": mode} if mode else None
        # JupyterLab's own windowing, as a student gets it (the tests render every cell)
        with labserver.lab_and_browser(Path(base), env, windowing=None) as (server, browser):
            for name in lessons:
                context, page = labdriver.new_page(browser)
                labdriver.open_notebook(page, server.url(f"lessons/{name}"))
                labdriver.run_all(page, timeout=240)
                before, began = process_times(), time.monotonic()
                results[name] = labdriver.sweep_sliders(page)
                used = cpu_between(before, process_times()).get("other sessions", 0.0)
                cores = os.cpu_count() or 1
                OTHERS_LOAD[name] = used / 1e3 / ((time.monotonic() - began) * cores)
                context.close()
    return results


def reference_picture_ms(repeats: int = 15) -> float:
    """The median CPU time (ms) of one fixed picture: a 2-D figure with a curve, ticks and a
    legend, drawn by Agg and encoded as PNG, the kind of work a slider step does.

    It gauges the machine itself at the time of the run: on this shared virtual machine the
    same work takes up to a third longer in one run than in another ten minutes later, with
    nothing else running, and every latency here moves with it.
    """
    import io

    import numpy as np
    from matplotlib.figure import Figure

    t = np.linspace(0.0, 1.0, 400)
    times = []
    for _ in range(repeats + 1):
        started = time.process_time()
        fig = Figure(figsize=(6.0, 4.0), dpi=72)
        ax = fig.add_subplot()
        ax.plot(t, np.sin(7 * t), label="curve")
        ax.plot(t, t * t, "--", label="control")
        ax.legend(loc="upper right")
        ax.set_title("reference picture")
        fig.savefig(io.BytesIO(), format="png")
        times.append(time.process_time() - started)
    return statistics.median(times[1:]) * 1e3  # the first one also loads fonts


def run(quick: bool = False) -> list[Result]:
    chromium = Path(os.environ.get("MOTIONLIB_CHROMIUM", "/usr/bin/chromium"))
    if not chromium.exists():
        print(f"  (no Chromium at {chromium}: apt-get install chromium; nothing measured)")
        return []
    mode = os.environ.get("MOTIONLIB_VIZ", "")
    lessons = sorted(p.name for p in (ROOT / "lessons").glob("*.ipynb"))
    if quick:
        lessons = lessons[:1]
    gauge_before = reference_picture_ms()
    records = measure(lessons, mode)
    gauge_after = reference_picture_ms()
    label = "inline PNG (MOTIONLIB_VIZ=static)" if mode == "static" else "live canvas"
    every = [r["ms"] / 1e3 for rs in records.values() for r in rs]
    unchanged = sum(not r["changed"] for rs in records.values() for r in rs)
    detail = f"{len(every)} sliders, {label}"
    if unchanged:
        detail += f", {unchanged} pictures unchanged"
    if OTHERS_LOAD:
        load = statistics.mean(OTHERS_LOAD.values())
        detail += f"; other processes used {load:.0%} of the {os.cpu_count()} cores meanwhile"
    detail += (
        f"; machine gauge: a reference picture took {gauge_before:.0f} ms of CPU before, "
        f"{gauge_after:.0f} ms after"
    )
    results = [
        Result("key press to picture, every slider: median", statistics.median(every),
               MEDIAN_TARGET, "seconds", detail),
        Result("key press to picture, every slider: p90", percentile(every, 0.9),
               P90_TARGET, "seconds", detail),
    ]  # fmt: skip
    for name, rs in records.items():
        times = [r["ms"] / 1e3 for r in rs]
        slowest = max(rs, key=lambda r: r["ms"])
        results.append(
            Result(
                f"  {Path(name).stem}: median",
                statistics.median(times),
                MEDIAN_TARGET,
                "seconds",
                f"{len(rs)} sliders; slowest {slowest['label']!r} {slowest['ms']:.0f} ms"
                + (f"; others {OTHERS_LOAD[name]:.0%}" if name in OTHERS_LOAD else ""),
            )
        )
    return results


# --------------------------------------------------------------------------------------------
# In the kernel: what one slider step costs there (no browser)
# --------------------------------------------------------------------------------------------

#: Every live explorer of the lessons, as ``module.function(args)``.
EXPLORERS = [
    ("interpolation", "curve_explorer", ("bezier",)),
    ("interpolation", "curve_explorer", ("polyline",)),
    ("interpolation", "hermite_explorer", ()),
    ("interpolation", "de_casteljau_explorer", ()),
    ("interpolation", "catmull_rom_explorer", ()),
    ("interpolation", "kochanek_bartels_explorer", ()),
    ("interpolation", "blended_parabolas_explorer", ()),
    ("interpolation", "bspline_explorer", ()),
    ("interpolation", "nurbs_explorer", ()),
    ("arclength", "table_explorer", ()),
    ("arclength", "tolerance_explorer", ()),
    ("arclength", "inverse_explorer", ()),
    ("rotation", "euler_explorer", ()),
    ("rotation", "quaternion_explorer", ()),
    ("rotation", "flight_explorer", ()),
    ("paths", "frame_explorer", ()),
    ("paths", "banking_explorer", ()),
    ("paths", "flight_explorer", ()),
    ("paths", "smoothing_explorer", ()),
    ("paths", "path_editor", ()),
    ("easing", "cubic_explorer", ()),
    ("easing", "sinusoidal_pieces_explorer", ()),
    ("easing", "constant_acceleration_explorer", ()),
    ("easing", "ease_explorer", ()),
    ("easing", "velocity_explorer", ()),
    ("easing", "position_time_explorer", ()),
]


def kernel_step_costs(repeats: int = 5) -> dict[str, tuple[float, float]]:
    """Seconds one slider step costs in the kernel, best of ``repeats``, for every slider:
    ``(before, now)``.

    A step is: set the slider one step on (``refresh`` runs ``update`` and draws), then what
    the browser's request for a picture makes the kernel do, until the PNG is ready to send.
    *before*: ipympl's plain ``Canvas`` (``draw_idle``, then a full draw and a PNG at zlib's
    default level); *now*: :class:`motionlib.viz._live_canvas.LiveCanvas`. Each explorer is built
    once with each canvas and their steps alternate, so that a busy machine slows both alike.
    The browser is taken as present (no data-URL copy of each picture is encoded).
    """
    import importlib
    import time
    from unittest import mock

    import matplotlib.pyplot as plt

    os.environ["MOTIONLIB_VIZ"] = "live"
    from ipympl.backend_nbagg import Canvas

    from motionlib.viz import _live_canvas

    def build(module: str, name: str, args: tuple, plain: bool):
        with mock.patch.object(
            _live_canvas, "LiveCanvas", Canvas if plain else _live_canvas.LiveCanvas
        ):
            panel = getattr(importlib.import_module(f"motionlib.viz.{module}"), name)(*args)
        panel.figure.canvas.syncing_data_url = False
        return panel

    def step(panel, index: int, value, plain: bool) -> float:
        began = time.perf_counter()
        panel.kwargs_widgets[index].value = value
        if plain:
            panel.figure.canvas.handle_draw({})
        return time.perf_counter() - began

    costs: dict[str, tuple[float, float]] = {}
    with mock.patch("IPython.display.display", lambda *a, **k: None):
        for module, name, args in EXPLORERS:
            panels = {
                True: build(module, name, args, True),
                False: build(module, name, args, False),
            }
            for index, control in enumerate(panels[True].kwargs_widgets):
                if not hasattr(control, "step"):
                    continue
                start = control.value
                up = start + control.step
                other = up if up <= control.max else start - control.step
                best = {True: float("inf"), False: float("inf")}
                for k in range(repeats + 1):
                    value = other if k % 2 == 0 else start
                    for plain in (True, False):
                        elapsed = step(panels[plain], index, value, plain)
                        if k:  # the first step may widen a front (one full draw)
                            best[plain] = min(best[plain], elapsed)
                costs[f"{name}{args}: {control.description}"] = (best[True], best[False])
            plt.close("all")
    return costs


if __name__ == "__main__":
    every = kernel_step_costs()
    print("  before      now   slider")
    for label, (before, now) in every.items():
        print(f"{before * 1e3:6.1f} ms {now * 1e3:6.1f} ms  {label}")
    for i, title in ((0, "before"), (1, "now")):
        values = [pair[i] for pair in every.values()]
        print(f"{title}: {len(values)} sliders, median {statistics.median(values) * 1e3:.1f} ms, "
              f"p90 {percentile(values, 0.9) * 1e3:.1f} ms")  # fmt: skip
