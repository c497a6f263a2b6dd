"""Each lesson in a real JupyterLab: runs clean, every slider of every explorer redraws its
picture, Lesson 1's points and Lesson 4's path follow the mouse, every 3-D view turns when
dragged, animations step.

Explorers are live (ipympl canvases, :mod:`motionlib.viz._explorer`): a picture is the
explorer's canvas as painted in the page. One JupyterLab session serves all five lessons.
"""

from __future__ import annotations

from pathlib import Path

import labdriver as lab_ui
import pytest

ROOT = Path(__file__).resolve().parents[2]
LESSONS = sorted(p.name for p in (ROOT / "lessons").glob("*.ipynb"))

#: The lessons with explorers whose points follow the mouse, and how many such explorers.
DRAGGING = {"01_interpolation.ipynb": 7, "04_path_following.ipynb": 1}

#: The lessons with 3-D views, and how many of their explorers show one at least.
TURNING = {"03_quaternions.ipynb": 3, "04_path_following.ipynb": 5}

#: Seconds without a new picture (the kernel idle) after which a panel counts as settled: the
#: picture of a step comes within a few ms of the kernel's idle status.
QUIET = 0.2


@pytest.fixture
def live_page(page):
    lab_ui.install_picture_clock(page)
    return page


def check_drag_moves_points(page, name):
    """Every explorer with draggable points (Lesson 1's curves, Lesson 4's path editor): point
    1 follows a drag, the picture too."""
    dragged = 0
    for i, panel in enumerate(lab_ui.explorers(page)):
        points = lab_ui.handles(panel)
        if not points:
            continue
        lab_ui.settle(page, panel, QUIET)
        before = lab_ui.picture(panel)
        box = lab_ui.main_canvas(panel).bounding_box()
        by = (24.0, -18.0)
        lab_ui.drag_on_canvas(page, panel, tuple(points[1]), by)
        lab_ui.settle(page, panel, QUIET)
        moved = lab_ui.handles(panel)[1]
        expected = (points[1][0] + by[0] / box["width"], points[1][1] + by[1] / box["height"])
        assert abs(moved[0] - expected[0]) < 0.02 and abs(moved[1] - expected[1]) < 0.02, (
            f"{name} explorer {i}: point 1 went to {moved}, the mouse to {expected}"
        )
        assert lab_ui.picture(panel) != before, f"{name} explorer {i}: the curve did not follow"
        dragged += 1
    assert dragged >= DRAGGING[name], f"{name}: only {dragged} explorers have draggable points"


def check_3d_views_turn(page, name):
    """Every 3-D view of every explorer turns when dragged from its centre; no slider moves."""
    turning = 0
    for i, panel in enumerate(lab_ui.explorers(page)):
        centres = lab_ui.views(panel)
        turning += bool(centres)
        for k, centre in enumerate(centres):
            lab_ui.settle(page, panel, QUIET)
            readouts = panel.locator(".widget-readout").all_inner_texts()
            before = lab_ui.picture(panel)
            lab_ui.drag_on_canvas(page, panel, tuple(centre), (60.0, 10.0))
            lab_ui.settle(page, panel, QUIET)
            where = f"{name} explorer {i} view {k}"
            assert lab_ui.picture(panel) != before, f"{where}: the 3-D view did not turn"
            after = panel.locator(".widget-readout").all_inner_texts()
            assert after == readouts, f"{where}: a slider moved"
    assert turning >= TURNING[name], f"{name}: only {turning} explorers with a 3-D view"


@pytest.mark.spread  # a worker that takes a lesson starts its own JupyterLab
@pytest.mark.parametrize("name", LESSONS)
def test_lesson_runs_and_every_explorer_responds(live_page, lab, name):
    page = live_page
    shots = page.shots
    try:
        lab_ui.open_notebook(page, lab.url(f"lessons/{name}"))
        lab_ui.run_all(page, timeout=180)
        errors = lab_ui.error_outputs(page)
        assert not errors, f"{name}: error output after Run All:\n" + "\n---\n".join(errors)
        assert page.locator(".motionlib-explorer canvas").count() > 0, f"{name}: no live canvas"

        records = lab_ui.sweep_sliders(page, QUIET, pause=0)  # nothing is timed here
        assert records, f"{name}: no slider"
        for r in records:
            where = f"{name} explorer {r['explorer']} slider {r['label']!r}"
            assert r["readouts"][0] != r["readouts"][1], f"{where}: the key did not move it"
            assert r["changed"], f"{where}: the picture did not change"
        if name in DRAGGING:
            check_drag_moves_points(page, name)
        if name in TURNING:
            check_3d_views_turn(page, name)
        lab_ui.screenshot(page, shots, f"{Path(name).stem}-after-sliders")

        assert page.locator(lab_ui.ANIMATION_FRAME).count() > 0, f"{name}: no animation"
        frame = lab_ui.animation_frame(page)
        lab_ui.step_animation(page)
        page.wait_for_timeout(300)
        assert lab_ui.animation_frame(page) != frame, f"{name}: Next frame did not change the frame"
        assert not page.errors, f"{name}: errors in the page: {page.errors}"
    except Exception as exc:
        shot = lab_ui.screenshot(page, shots, f"{Path(name).stem}-failure")
        raise AssertionError(
            f"{exc}\nscreenshot of the failure: {shot}\nserver log:\n{lab.log_tail(15)}"
        ) from exc
