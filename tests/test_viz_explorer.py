"""The explorer abstraction of motionlib.viz: live ipympl canvases, in-place updates, dragging.

In the live mode (a kernel started by a Jupyter server, forced here with ``MOTIONLIB_VIZ=live``)
an explorer owns one figure on an ipympl canvas: a slider change updates its artists and redraws
that same figure, a drag of a control point moves the point and the curve, and a 3-D view keeps
the angle it was turned to. Every explorer of the five lessons is checked live: each control
changes the picture and no callback raises.
"""

import io
import json
import subprocess
import sys
import warnings

import matplotlib

matplotlib.use("Agg")

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pytest
from _explorers import EXPLORERS, declared_explorers
from _livetools import live_session
from _viztools import check_live_matches_static, other_value
from matplotlib.backend_bases import MouseEvent
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from motionlib import curves, viz
from motionlib.viz import _blit, _explorer
from motionlib.viz import arclength as l2
from motionlib.viz import interpolation as l1
from motionlib.viz import paths as l4
from motionlib.viz import rotation as l3

pytest.importorskip("ipympl")


@pytest.fixture
def live(monkeypatch):
    yield from live_session(monkeypatch)


def pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


# --------------------------------------------------------------------------------------------
# Which mode
# --------------------------------------------------------------------------------------------


def test_mode_is_static_without_a_jupyter_server_and_live_under_one(monkeypatch):
    monkeypatch.delenv("MOTIONLIB_VIZ", raising=False)
    monkeypatch.delenv("JPY_SESSION_NAME", raising=False)
    assert not viz.live_mode()  # nbconvert, nbval, the site, the tests
    monkeypatch.setenv("JPY_SESSION_NAME", "/course/lessons/01_interpolation.ipynb")
    assert viz.live_mode()  # a kernel JupyterLab started
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    assert not viz.live_mode()


def test_mode_variable_must_name_a_mode(monkeypatch):
    monkeypatch.setenv("MOTIONLIB_VIZ", "fast")
    with pytest.raises(ValueError, match="MOTIONLIB_VIZ must be one of live, static"):
        viz.live_mode()


def test_static_mode_keeps_the_interactive_panel(monkeypatch):
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    panel = l1.catmull_rom_explorer()
    assert isinstance(panel, widgets.interactive)
    assert all(not w.continuous_update for w in panel.kwargs_widgets)


# --------------------------------------------------------------------------------------------
# Live: one figure, updated in place
# --------------------------------------------------------------------------------------------


def test_live_explorer_updates_its_own_figure_in_place(live):
    from ipympl.backend_nbagg import Canvas

    panel = l1.catmull_rom_explorer()
    assert isinstance(panel, viz.LivePanel)
    assert isinstance(panel.figure.canvas, Canvas)
    assert panel.figure.canvas in panel.widget.children
    line = panel.figure.axes[0].lines[1]
    before = line.get_xydata().copy()
    figures = plt.get_fignums()
    panel.controls["alpha"].value = 0.5
    assert plt.get_fignums() == figures, "no new pyplot figure"
    assert panel.figure.axes[0].lines[1] is line, "the same artist, new data"
    expected = curves.CatmullRom(l1.UNEVEN, alpha=0.5)(np.linspace(0, len(l1.UNEVEN) - 1, 400))
    assert np.allclose(line.get_xydata(), expected)
    assert not np.allclose(line.get_xydata(), before)
    assert all(w.continuous_update for w in panel.kwargs_widgets), "cheap: redraw while dragged"


def test_live_hermite_explorer_draws_the_hermite_segment_and_its_tangent_arrows(live):
    panel = l1.hermite_explorer()
    panel.controls["angle0"].value = 90.0
    panel.controls["length0"].value = 3.0
    ax = panel.figure.axes[0]
    t0, t1 = (
        np.array([0.0, 3.0]),
        6.0 * np.array([np.cos(np.radians(-60)), np.sin(np.radians(-60))]),
    )
    u = np.linspace(0, 1, 400)
    expected = curves.Hermite([[0.0, 0.0], [4.0, 0.0]], [t0, t1])(u)
    assert np.allclose(ax.lines[0].get_xydata(), expected)
    arrow = ax.texts[0]  # the annotation of P'0 / 3, leaving P0
    assert np.allclose(arrow.xy, t0 / 3) and np.allclose(arrow.get_position(), (0.0, 0.0))


def test_generic_explore_draws_into_one_live_figure_and_keeps_a_turned_3d_view(live):
    def draw(elevation_of_point):
        _, ax = viz.figure(4, 3, projection="3d")
        ax.plot([0, 1], [0, 1], [0, elevation_of_point])

    panel = viz.explore(draw, elevation_of_point=viz.float_slider(0.5, 0.0, 1.0, 0.1, "z"))
    fig = panel.figure
    ax = fig.axes[0]
    ax.view_init(elev=10.0, azim=40.0)  # what a mouse drag on the canvas does
    figures = plt.get_fignums()
    panel.controls["elevation_of_point"].value = 0.9
    assert panel.figure is fig and plt.get_fignums() == figures
    assert len(fig.axes) == 1 and fig.axes[0] is not ax
    assert (fig.axes[0].elev, fig.axes[0].azim) == (10.0, 40.0)
    assert np.allclose(fig.get_size_inches(), (4, 3))


def test_live_panel_reports_a_callback_error_instead_of_dying(live):
    def draw(x):
        if x > 0.5:
            raise RuntimeError("too far")
        viz.figure(3, 2)

    panel = viz.explore(draw, x=viz.float_slider(0.2, 0.0, 1.0, 0.1, "x"))
    panel.controls["x"].value = 0.9
    assert panel.error == "RuntimeError: too far"
    assert "too far" in panel._message.value
    panel.controls["x"].value = 0.1
    assert panel.error is None


# --------------------------------------------------------------------------------------------
# Live: every explorer of every lesson
# --------------------------------------------------------------------------------------------


def test_the_live_tests_take_every_explorer_declared_with_a_setup():
    assert {name.split("-")[0] for name in EXPLORERS} == declared_explorers()


@pytest.mark.parametrize("name", sorted(EXPLORERS))
def test_every_control_of_every_live_explorer_changes_its_one_figure(live, name):
    panel = EXPLORERS[name]()
    assert isinstance(panel, viz.LivePanel)
    fig = panel.figure
    before = pixels(fig)
    for control in panel.kwargs_widgets:
        start = control.value
        control.value = other_value(control)
        assert panel.error is None, f"{control.description}: {panel.error}"
        assert panel.figure is fig
        after = pixels(fig)
        assert after.shape != before.shape or np.any(after != before), control.description
        control.value = start
        before = pixels(fig)


def _artists(fig):
    """Every axes of a figure and the artists drawn in it, by identity."""
    return [
        (id(ax), [id(a) for a in (*ax.lines, *ax.collections, *ax.patches, *ax.texts)])
        for ax in fig.axes
    ]


@pytest.mark.parametrize("name", sorted(EXPLORERS))
def test_every_live_explorer_updates_its_artists_in_place(live, name):
    """A slider change keeps the figure's axes and artists: their data changes, nothing is
    rebuilt (a rebuild costs about ten times the update in a kernel; issue 12, point 1)."""
    panel = EXPLORERS[name]()
    fig = panel.figure
    built = _artists(fig)
    for control in panel.kwargs_widgets:
        control.value = other_value(control)
        assert panel.error is None, f"{control.description}: {panel.error}"
        now = _artists(fig)
        assert [ax for ax, _ in now] == [ax for ax, _ in built], (
            f"{name}: the slider {control.description!r} rebuilt the axes"
        )
        kept = sum(len(set(a) & set(b)) for (_, a), (_, b) in zip(built, now, strict=True))
        assert kept >= 0.5 * sum(len(a) for _, a in built), (
            f"{name}: the slider {control.description!r} redrew most artists anew"
        )


# --------------------------------------------------------------------------------------------
# Live: dragging points
# --------------------------------------------------------------------------------------------


def drag(fig, ax, start, end, steps: int = 4):
    """Press the left button at data point ``start``, move to ``end`` in steps, release."""
    canvas = fig.canvas
    pixels(fig)  # lay out the axes, as the browser's first draw does
    a, b = ax.transData.transform([start, end])
    MouseEvent("button_press_event", canvas, *a, button=1)._process()
    for f in np.linspace(0, 1, steps + 1)[1:]:
        MouseEvent("motion_notify_event", canvas, *(a + f * (b - a)), button=1)._process()
    MouseEvent("button_release_event", canvas, *b, button=1)._process()


@pytest.mark.parametrize("kind", l1.KINDS)
def test_dragging_a_key_of_the_curve_explorer_moves_the_point_and_the_curve(live, kind):
    panel = l1.curve_explorer(kind)
    ax = panel.figure.axes[0]
    keys = next(line for line in ax.lines if line.get_marker() == "o" and line.get_ms() == 7)
    start = l1.KEYS[1]
    end = start + np.array([0.6, -0.5])
    drag(panel.figure, ax, start, end)
    assert panel.error is None
    assert panel.controls["point"].value == 1, "the picked point becomes the sliders' point"
    moved = l1.KEYS.copy()
    moved[1] = end
    assert np.allclose(keys.get_xydata(), moved, atol=1e-9)
    curve = l1._make(kind, moved, {})
    u = np.linspace(*curve.domain, 400)
    line = ax.lines[1 if kind in l1._INTERPOLATING else 2]
    assert np.allclose(line.get_xydata(), curve(u))
    if kind in l1._INTERPOLATING:  # the curve drawn passes through the dragged key
        assert np.allclose(curve(1.0), end)


def test_dragging_keeps_the_slider_offset_of_the_point_moved_before(live):
    panel = l1.curve_explorer("catmull-rom")
    panel.controls["point"].value = 3
    panel.controls["dx"].value = 1.0
    ax = panel.figure.axes[0]
    drag(panel.figure, ax, l1.KEYS[0], l1.KEYS[0] + (0.0, 1.0))
    keys = ax.lines[2].get_xydata()
    assert np.allclose(keys[3], l1.KEYS[3] + (1.0, 0.0))
    assert np.allclose(keys[0], l1.KEYS[0] + (0.0, 1.0))
    assert panel.controls["dx"].value == 0.0 and panel.controls["point"].value == 0


@pytest.mark.parametrize(
    "name",
    [
        "l1.hermite_explorer",
        "l1.de_casteljau_explorer",
        "l1.catmull_rom_explorer",
        "l1.kochanek_bartels_explorer",
        "l1.blended_parabolas_explorer",
        "l1.bspline_explorer",
        "l1.nurbs_explorer",
        "l4.path_editor",
    ],
)
def test_every_point_explorer_follows_a_drag(live, name):
    panel = EXPLORERS[name]()
    (draggable,) = panel.draggables
    ax = panel._axes(draggable)
    start = draggable.points[2 if len(draggable.points) > 2 else 1].copy()
    end = start + np.array([0.4, 0.3])
    before = pixels(panel.figure)
    drag(panel.figure, ax, start, end)
    assert panel.error is None
    assert np.allclose(draggable.points[2 if len(draggable.points) > 2 else 1], end)
    assert np.any(pixels(panel.figure) != before)


def test_a_press_far_from_every_point_moves_nothing(live):
    panel = l1.catmull_rom_explorer()
    (draggable,) = panel.draggables
    keys = draggable.points.copy()
    ax = panel.figure.axes[0]
    lo = np.array([ax.get_xlim()[0], ax.get_ylim()[0]])
    drag(panel.figure, ax, lo + 0.05, lo + 0.5)
    assert np.array_equal(draggable.points, keys)


def test_the_path_editor_flies_the_path_it_was_given(live):
    panel = l4.path_editor()
    (draggable,) = panel.draggables
    drag(panel.figure, panel.figure.axes[0], draggable.points[5], draggable.points[5] + (1.0, -1.0))
    keys = l4.FLIGHT_KEYS.copy()
    keys[5, :2] += (1.0, -1.0)
    flown = l4.fly(curves.BSpline(keys), "frenet", 120).positions
    path = np.array(panel.figure.axes[1].lines[0].get_data_3d()).T
    assert np.allclose(path, flown)
    assert np.allclose(keys[:, 2], l4.FLIGHT_KEYS[:, 2]), "heights stay"


def test_path_editor_rejects_bad_input():
    with pytest.raises(ValueError, match="samples"):
        l4.path_editor(samples=3)
    with pytest.raises(ValueError):
        l4.path_editor(keys=[[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]])


def test_live_figure_canvas_is_bare(live):
    fig = _explorer._live_figure(3, 2)
    assert not fig.canvas.toolbar_visible and not fig.canvas.header_visible


def test_handle_positions_are_the_points_as_figure_fractions_from_the_top_left(live):
    panel = l1.catmull_rom_explorer()
    fig = panel.figure
    ax = fig.axes[0]
    pixels(fig)
    width, height = fig.canvas.get_width_height()
    for (fx, fy), point in zip(panel.handle_positions(), l1.UNEVEN, strict=True):
        x, y = ax.transData.transform(point)
        assert fx * width == pytest.approx(x, abs=0.05) and (1 - fy) * height == pytest.approx(
            y, abs=0.05
        )


def test_a_live_figure_raises_no_warning(live):
    """ipympl's toolbar warns (traitlets DeprecationWarning) on every canvas: 50 lines of noise
    in the suite and in a user's log, for nothing they can change."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        _explorer._live_figure(3, 2)


def test_live_mode_leaves_pyplot_on_its_backend():
    """Importing ipympl makes it pyplot's backend; the lessons' still figures must stay inline
    pictures after the first live explorer (a fresh process: ipympl is imported here already)."""
    script = (
        "import matplotlib; matplotlib.use('agg'); import matplotlib.pyplot as plt\n"
        "from motionlib.viz import _explorer\n"
        "assert _explorer.ipympl_available()\n"
        "fig = _explorer._live_figure(3, 2)\n"
        "print(matplotlib.get_backend())\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "agg"


# --------------------------------------------------------------------------------------------
# Live: the fast canvas (blitted steps, fast PNG, pictures sent at once)
# --------------------------------------------------------------------------------------------


def full_draw(fig):
    """The figure drawn the plain way (Agg, every artist in order), as RGBA pixels.

    A draw marks what it places (a title it puts back where it was) as changed; the live
    canvas clears those marks after its own draws, and so does this one, so that the next
    step finds what the update changed and nothing else."""
    FigureCanvasAgg.draw(fig.canvas)
    fig.canvas._settle()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def on_screen(fig):
    """The picture the live canvas last made (and sent), without drawing again."""
    return np.asarray(fig.canvas.buffer_rgba()).copy()


# Every 2-D explorer's blitted (or per-axes) pictures equal its full draw and a fresh static
# figure, step by step: _viztools.check_live_matches_static, run by each lesson's viz tests
# (Lessons 1, 2 and 5) and here for the explorers of Lessons 3 and 4, 3-D ones among them.

#: The explorers of Lessons 3 and 4 with a 3-D axes (the path editor: a 2-D and a 3-D one).
EXPLORERS_3D = [
    "l3.euler_explorer",
    "l3.quaternion_explorer",
    "l3.flight_explorer",
    "l4.frame_explorer",
    "l4.banking_explorer",
    "l4.flight_explorer",
    "l4.path_editor",
    "l4.ride_explorer",
]


@pytest.mark.parametrize("name", [*EXPLORERS_3D, "l1.catmull_rom_explorer", "l5.ease_explorer"])
def test_view_centres_are_the_middle_of_each_3d_axes_and_nothing_else(live, name):
    """What a browser test drags from to turn a view: one centre per 3-D axes, inside that
    axes' box (after a draw placed it) and in no 2-D axes; none in an explorer without one."""
    panel = EXPLORERS[name]()
    fig = panel.figure
    pixels(fig)
    width, height = fig.canvas.get_width_height()
    turning = [ax for ax in fig.axes if ax.name == "3d"]
    centres = panel.view_centres()
    assert len(centres) == len(turning), (name, centres)
    for (fx, fy), ax in zip(centres, turning, strict=True):
        x, y = fx * width, (1 - fy) * height
        assert ax.bbox.contains(x, y), (name, (x, y), ax.bbox)
        flat = [other for other in fig.axes if other.name != "3d"]
        assert not any(other.bbox.contains(x, y) for other in flat), name
    if turning:
        assert json.loads(panel._views.value) == centres


@pytest.mark.parametrize("name", [*EXPLORERS_3D, "l4.smoothing_explorer"])
def test_3d_steps_with_a_fixed_view_are_blitted_and_equal_the_full_draw(name, monkeypatch):
    """Every control to a nearby value, its maximum, its minimum (every option of a menu)
    and back: the picture sent after each step is a fresh static figure's and the live
    figure's own full draw, and every step but the first (which finds the front) and at most
    two more (an artist that comes to touch the front joins it) is a blit."""
    kinds = check_live_matches_static(EXPLORERS[name], monkeypatch)
    assert kinds.count("blit") >= len(kinds) - 3, kinds


def _axes_3d(fig):
    return next(ax for ax in fig.axes if ax.name == "3d")


def _turn(fig, ax, dx: float = 0.25, dy: float = 0.1, steps: int = 3) -> None:
    """Drag the mouse across a 3-D axes (left button: it turns the view), as a browser does:
    press, moves (each answered by the picture the browser then asks for), release."""
    canvas = fig.canvas
    box = ax.bbox
    a = np.array([box.x0 + 0.5 * box.width, box.y0 + 0.5 * box.height])
    b = a + np.array([dx * box.width, dy * box.height])
    MouseEvent("button_press_event", canvas, *a, button=1)._process()
    for f in np.linspace(0, 1, steps + 1)[1:]:
        MouseEvent("motion_notify_event", canvas, *(a + f * (b - a)), button=1)._process()
        canvas.handle_draw({"type": "draw"})
    MouseEvent("button_release_event", canvas, *b, button=1)._process()


def _settle_front(panel, control) -> None:
    """Two steps of a control: the first picture, then the one that widens the front."""
    for value in (other_value(control, 0.1), other_value(control, 0.2)):
        control.value = value
    control.value = other_value(control, 0.3)
    assert panel.figure.canvas.last_draw == "blit"


@pytest.mark.parametrize("name", EXPLORERS_3D)
def test_a_turned_3d_view_draws_in_full_and_the_next_step_blits_over_the_new_view(live, name):
    """A drag across the 3-D axes turns the view: each picture of the turn is a full draw
    (the full draw's picture, a new one); the next slider step is a blit again, over the
    turned view's background (the full draw's picture, not the view before the turn)."""
    panel = EXPLORERS[name]()
    fig, canvas = panel.figure, panel.figure.canvas
    canvas.handle_draw({"type": "draw"})
    control = panel.kwargs_widgets[0]
    _settle_front(panel, control)
    ax = _axes_3d(fig)
    before, view = on_screen(fig), (ax.elev, ax.azim)
    _turn(fig, ax)
    assert (ax.elev, ax.azim) != view, "the drag turned the view"
    assert canvas.last_draw == "full"
    turned = on_screen(fig)
    assert np.array_equal(turned, full_draw(fig))
    assert np.count_nonzero(np.any(turned != before, axis=2)) > 1000
    for value in (other_value(control, 0.1), control.max, control.min):
        control.value = value
        assert panel.error is None
        assert canvas.last_draw == "blit", value
        assert np.array_equal(on_screen(fig), full_draw(fig)), value


def test_dragging_a_point_of_the_path_editor_blits_both_axes(live):
    """Each picture the browser asks for while a point of the path editor is dragged (the
    2-D plan and the 3-D path and glider change) is a blit and the full draw's picture."""
    panel = l4.path_editor()
    fig, canvas = panel.figure, panel.figure.canvas
    _settle_front(panel, panel.kwargs_widgets[0])
    (draggable,) = panel.draggables
    top = panel._axes(draggable)
    points = draggable.points
    kinds = []
    for k, (start, move) in enumerate([(3, (0.5, -0.4)), (5, (-0.6, 0.3)), (3, (0.2, 0.6))]):
        a, b = top.transData.transform([points[start], points[start] + move])
        MouseEvent("button_press_event", canvas, *a, button=1)._process()
        for f in (0.25, 0.5, 0.75, 1.0):
            MouseEvent("motion_notify_event", canvas, *(a + f * (b - a)), button=1)._process()
            canvas.handle_draw({"type": "draw"})
            kinds.append(canvas.last_draw)
            assert np.array_equal(on_screen(fig), full_draw(fig)), (k, f)
        MouseEvent("button_release_event", canvas, *b, button=1)._process()
    assert panel.error is None
    assert kinds.count("blit") >= len(kinds) - 2, kinds


def test_3d_explorers_blit_a_step_with_a_fixed_view(live):
    """The claim the canvas once could not make: a slider step of a 3-D explorer whose view
    stays is blitted (it was drawn in full, 45-75 ms of kernel time a step)."""
    panel = l3.euler_explorer()
    control = panel.kwargs_widgets[0]
    panel.figure.canvas.handle_draw({"type": "draw"})
    kinds = []
    for value in (other_value(control), control.min, control.max, 0.0):
        control.value = value
        kinds.append(panel.figure.canvas.last_draw)
        assert np.array_equal(on_screen(panel.figure), full_draw(panel.figure)), value
    assert kinds[0] == "full" and kinds[1:] == ["blit"] * 3, kinds


def _legend_over_a_moving_line():
    fig = _explorer._live_figure(4, 3)
    ax = fig.add_subplot()
    x = np.linspace(0, 1, 50)
    (line,) = ax.plot(x, 0 * x, lw=3, label="moving")
    ax.plot(x, x, label="still")
    ax.set_ylim(-1.2, 1.2)
    ax.legend(loc="upper right", framealpha=0.5)
    fig.canvas.draw()
    return fig, line, x


def test_a_static_legend_a_moving_line_passes_under_is_painted_over_it():
    """The line starts far from the legend (a blit need not repaint the legend), then moves
    under it: the blitted picture must still show the half-transparent legend above it."""
    fig, line, x = _legend_over_a_moving_line()
    canvas = fig.canvas
    for level in (-0.9, -0.8, -0.7, 0.0, 0.9, 1.0, -0.9):
        line.set_ydata(0 * x + level)
        canvas.draw_changed()
        sent = on_screen(fig)
        assert np.array_equal(sent, full_draw(fig)), level
    assert canvas.last_draw == "blit"


@pytest.mark.parametrize("marker", ["o", "D", "*", "s"])
def test_markers_are_tested_one_by_one_against_a_legend_above_them(marker):
    """Control points (markers, no line) whose bounding box takes in the legend while no marker
    comes near it: a blit need not repaint the legend. A marker moved under the legend brings
    it into the front, and the picture stays the full draw's (the legend above the marker)."""
    fig = _explorer._live_figure(4, 3)
    ax = fig.add_subplot()
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    (points,) = ax.plot([0.1, 0.85], [0.9, 0.2], ls="none", marker=marker, ms=12, label="keys")
    ax.legend(loc="upper right", framealpha=0.5)
    fig.canvas.draw()
    legend = ax.get_legend()
    for y in (0.3, 0.1, 0.2):
        points.set_ydata([0.9, y])  # the box of both markers reaches over the legend
        fig.canvas.draw_changed()
        assert np.array_equal(on_screen(fig), full_draw(fig)), y
    assert id(legend) not in fig.canvas._front
    assert fig.canvas.last_draw == "blit"
    box = legend.get_window_extent(fig.canvas.get_renderer())
    inside = ax.transData.inverted().transform([box.x0 + 2, box.y0 - 4])
    for dy in (0.0, -0.02, 0.02):  # a marker just under the legend's lower edge, then in it
        points.set_data([0.1, inside[0]], [0.9, inside[1] + dy])
        fig.canvas.draw_changed()
        assert np.array_equal(on_screen(fig), full_draw(fig)), dy
    assert id(legend) in fig.canvas._front


def test_an_unchanged_legend_over_unchanged_pixels_is_put_back_not_drawn_again(monkeypatch):
    """A legend in the front (a moving line once passed under it) that has not changed, over
    the very pixels of its last painting, is put back as it was painted then; a line under it,
    or a new text of its own, paints it again. Every picture is the full draw's."""
    from matplotlib.legend import Legend

    fig, line, x = _legend_over_a_moving_line()
    canvas = fig.canvas
    legend = fig.axes[0].get_legend()
    line.set_ydata(0 * x + 1.0)  # under the legend: it joins the front
    canvas.draw_changed()
    assert id(legend) in canvas._front
    drawn = []
    original = Legend.draw
    monkeypatch.setattr(Legend, "draw", lambda self, r: (drawn.append(self), original(self, r)))

    def step(level, painted):
        line.set_ydata(0 * x + level)
        drawn.clear()
        canvas.draw_changed()
        assert canvas.last_draw == "blit", level
        assert len(drawn) == painted, (level, drawn)
        assert np.array_equal(on_screen(fig), full_draw(fig)), level

    step(-0.9, 1)  # the pixels under the legend changed: the line left them
    for level in (-0.8, -0.7, -0.6):
        step(level, 0)
    step(1.0, 1)  # under it again
    step(-0.5, 1)
    step(-0.4, 0)
    legend.get_texts()[0].set_text("moved")
    step(-0.3, 1)
    step(-0.2, 0)


def test_a_text_with_a_wide_stroke_is_drawn_again_over_a_line_moving_under_its_stroke():
    """A path effect paints beyond the text's extent: what a line changes there, under the
    stroke, is painted over by the text again (not put back from its last painting)."""
    from matplotlib import patheffects

    fig = _explorer._live_figure(4, 3)
    ax = fig.add_subplot()
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    label = ax.text(0.5, 0.5, "TEXT", ha="center", va="center", fontsize=14, zorder=5)
    label.set_path_effects([patheffects.withStroke(linewidth=24, foreground="orange")])
    (line,) = ax.plot([0.1, 0.9], [0.2, 0.2], lw=2)
    fig.canvas.draw()
    box = label.get_window_extent(fig.canvas.get_renderer())
    top = ax.transData.inverted().transform([0, box.y1 + 8])[1]  # under the stroke alone
    for y in (0.5, 0.2, top, 0.25, top + 0.01, 0.3):
        line.set_ydata([y, y])
        fig.canvas.draw_changed()
        assert np.array_equal(on_screen(fig), full_draw(fig)), y
    assert fig.canvas.last_draw == "blit"


def test_a_legend_s_big_marker_over_its_frame_is_painted_over_a_line_moving_under_it():
    """A legend handle's marker is drawn at its own size, beyond a small handle's box and even
    the frame: a line moving under that overhang alone touches the legend, and what it changes
    there is painted over by the legend again."""
    fig = _explorer._live_figure(4, 3)
    ax = fig.add_subplot()
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.plot([], [], ls="none", marker="o", ms=40, color="tab:red", label="key")
    ax.legend(loc="center", framealpha=0.5)
    (line,) = ax.plot([0.1, 0.9], [0.1, 0.1], lw=2)
    fig.canvas.draw()
    frame = ax.get_legend().get_window_extent(fig.canvas.get_renderer())
    below = ax.transData.inverted().transform([0, frame.y0 - 12])[1]  # under the marker alone
    # first never under the frame (the legend must join the front for its marker alone), then
    # under it too (the legend in the front: painted again, not put back)
    for y in (0.1, below, 0.15, below - 0.01, 0.5, 0.1, below, 0.2):
        line.set_ydata([y, y])
        fig.canvas.draw_changed()
        assert np.array_equal(on_screen(fig), full_draw(fig)), y
    assert fig.canvas.last_draw == "blit"


def test_a_changed_limit_draws_the_axes_anew_with_the_full_draw_s_picture():
    """New limits move everything the axes paints: it is drawn anew, axis and ticks with it
    (the axis does not join the front that later blits paint); the steps after blit again."""
    fig, line, x = _legend_over_a_moving_line()
    line.set_ydata(0 * x - 0.5)
    fig.canvas.draw_changed()
    line.set_ydata(0 * x - 0.6)
    fig.canvas.draw_changed()
    assert fig.canvas.last_draw == "blit"
    for low, high in [(-2, 2), (-1.2, 1.2), (-3, 1)]:
        fig.axes[0].set_ylim(low, high)
        fig.canvas.draw_changed()
        assert fig.canvas.last_draw == "axes", (low, high)
        assert np.array_equal(on_screen(fig), full_draw(fig)), (low, high)
        line.set_ydata(0 * x + low / 4)
        fig.canvas.draw_changed()
        assert fig.canvas.last_draw == "blit", (low, high)
        assert np.array_equal(on_screen(fig), full_draw(fig)), (low, high)
    axes = fig.axes[0]
    assert not {id(axis) for axis in axes._axis_map.values()} & fig.canvas._front


def test_a_spine_s_extent_follows_new_limits_before_it_is_drawn():
    """A spine's outline is placed at its draw; its extent after new limits is where the next
    draw puts it, not where the old limits did (which made a step draw in full)."""
    fig, _, _ = _legend_over_a_moving_line()
    renderer = fig.canvas.get_renderer()
    left = fig.axes[0].spines["left"]
    fig.axes[0].set_ylim(-10, 1)  # the spine's outline of the last draw now runs far off
    found = _blit._extent(left, renderer)
    fig.canvas.draw()
    drawn = left.get_path().get_extents(left.get_transform())
    assert found.y0 == pytest.approx(drawn.y0 - found_pad(left)), (found, drawn)
    assert found.y1 == pytest.approx(drawn.y1 + found_pad(left)), (found, drawn)
    assert fig.axes[0].bbox.y0 - 1 <= drawn.y0 and drawn.y1 <= fig.axes[0].bbox.y1 + 1


def found_pad(patch) -> float:
    return _blit.PAD + patch.get_linewidth() * patch.figure.dpi / 72.0


def _two_panels(wspace: float | None = None):
    """A live figure of two axes side by side: a line with a legend on the left, a line
    whose limits a test changes on the right."""
    fig = _explorer._live_figure(6, 3)
    left, right = fig.subplots(1, 2)
    x = np.linspace(0, 1, 50)
    (still,) = left.plot(x, x, lw=2, label="left")
    left.legend(loc="upper left", framealpha=0.5)
    (moving,) = right.plot(x, 0 * x, lw=2)
    right.set_title("right")
    right.set_ylabel("value")
    if wspace is None:
        fig.tight_layout()
    else:
        fig.subplots_adjust(wspace=wspace)
    fig.canvas.draw()
    return fig, still, moving, x


def test_a_step_that_changes_one_axes_limits_draws_that_axes_anew_and_blits_the_rest():
    """The right axes' limits (and so its ticks, whose labels change width) follow its data;
    the left line changes too. Each step's picture is the full draw's, most steps draw only
    the right axes anew ("axes"), and a later step with the limits kept is a plain blit over
    the new background (no tick of an earlier limit left behind)."""
    fig, still, moving, x = _two_panels()
    canvas, right = fig.canvas, fig.axes[1]
    kinds = []
    for k, scale in enumerate((2.0, 3.0, 40.0, 0.5, 7.0, 0.2, 100.0)):
        moving.set_ydata(scale * np.sin(6 * x))
        right.set_ylim(-1.1 * scale, 1.1 * scale)
        still.set_ydata(x ** (k + 1))
        canvas.draw_changed()
        kinds.append(canvas.last_draw)
        assert np.array_equal(on_screen(fig), full_draw(fig)), scale
    assert kinds.count("axes") >= 4, kinds
    moving.set_ydata(50 * np.cos(6 * x))  # within the last limits
    canvas.draw_changed()
    assert canvas.last_draw == "blit"
    assert np.array_equal(on_screen(fig), full_draw(fig))


def test_an_axes_whose_new_tick_labels_reach_its_neighbour_is_drawn_in_full():
    """Axes packed close: the right axes' wider tick labels reach into the left axes' region,
    which an axes-only redraw would paint over; the figure is drawn in full."""
    fig, _, moving, x = _two_panels(wspace=0.02)
    canvas, right = fig.canvas, fig.axes[1]
    for scale in (2.0, 3.0):  # the front settles
        moving.set_ydata(scale * x)
        right.set_ylim(0, scale)
        canvas.draw_changed()
    moving.set_ydata(1e6 * x)
    right.set_ylim(0, 1.234567e6)
    right.yaxis.set_major_formatter("{x:,.1f}")
    canvas.draw_changed()
    assert canvas.last_draw == "full"
    assert np.array_equal(on_screen(fig), full_draw(fig))


def test_a_changed_figure_size_is_drawn_in_full():
    fig, _, moving, x = _two_panels()
    canvas = fig.canvas
    moving.set_ydata(0.5 * x)
    canvas.draw_changed()
    fig.set_size_inches(5, 3)
    moving.set_ydata(0.25 * x)
    canvas.draw_changed()
    assert canvas.last_draw == "full"
    assert np.array_equal(on_screen(fig), full_draw(fig))


def _decoded(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def test_pictures_are_sent_as_fast_pngs_whole_then_as_differences():
    """The first picture is the whole figure, lossless; the next one (ipympl's diff mode) has
    exactly the changed pixels, the rest transparent, so the browser's picture is the new one."""
    fig, line, x = _legend_over_a_moving_line()
    canvas = fig.canvas
    canvas._force_full = True
    canvas._png_is_old = True
    first = _decoded(canvas.get_diff_image())
    assert canvas._current_image_mode == "full"
    assert np.array_equal(first, on_screen(fig))
    assert canvas.get_diff_image() is None  # nothing new drawn
    line.set_ydata(0 * x + 0.3)
    canvas.draw_changed()  # sends the difference (and keeps it as the last picture)
    canvas._last_buff = first.view(np.uint32)[..., 0].copy()
    canvas._png_is_old = True
    diff = _decoded(canvas.get_diff_image())
    assert canvas._current_image_mode == "diff"
    shown = np.where(diff[..., 3:] == 0, first, diff)
    assert np.array_equal(shown, on_screen(fig))
    assert 0 < np.count_nonzero(diff[..., 3]) < diff[..., 3].size // 4


def test_a_slider_step_sends_its_picture_without_a_browser_round_trip(live):
    """A slider change draws and sends at once (no "draw" request to the browser first); a
    drag asks the browser (which waits for one picture at a time) instead."""
    panel = l1.catmull_rom_explorer()
    canvas = panel.figure.canvas
    sent, events = [], []
    canvas.send_binary = lambda data: sent.append(data)
    canvas.send_event = lambda kind, **kwargs: events.append(kind)
    control = panel.kwargs_widgets[0]
    control.value = other_value(control)
    assert len(sent) == 1 and "draw" not in events
    panel.refresh(at_once=False)
    assert len(sent) == 1 and events.count("draw") == 1
    canvas.handle_draw({"type": "draw"})
    assert len(sent) == 2


def test_an_explorer_sends_no_picture_before_the_browser_asks(live, monkeypatch):
    """The first picture waits for the browser's request (after it shows the canvas): one sent
    while the widget is being built left the canvas blank (0 x 0) in JupyterLab."""
    canvas_class = type(_explorer._live_figure(1, 1).canvas)
    sent = []
    monkeypatch.setattr(canvas_class, "send_binary", lambda self, data: sent.append(data))
    panel = l1.catmull_rom_explorer()
    assert sent == []
    panel.figure.canvas.handle_draw({"type": "draw"})
    assert len(sent) == 1


# --------------------------------------------------------------------------------------------
# The explorers that were draw functions in the lessons' cells: the same picture, in place
# --------------------------------------------------------------------------------------------


def _lesson_bernstein(degree):
    u = np.linspace(0, 1, 200)
    _, ax = viz.figure(5.5, 3)
    ax.plot(u, curves.bernstein(degree, u))
    ax.set_xlabel("u")
    ax.set_title(f"the {degree + 1} Bernstein polynomials of degree {degree}")


def _lesson_rule(nodes):
    cubic = l2.lecture_cubic()
    l2.gauss_figure(lambda u: l2.arclength.speed(cubic, u), 0.0, 1.0, n=nodes, label="|P'(u)|")


def _lesson_lean(radius):
    v = np.linspace(0, 30, 200)
    _, ax = viz.figure(5.5, 3)
    ax.plot(v, np.degrees(np.arctan(v**2 / (9.81 * radius))), color=viz.COLORS["curve"])
    ax.set(xlabel="speed v (m/s)", ylabel="lean (deg)", ylim=(0, 90))
    ax.set_title(f"coordinated turn of radius {radius:.0f} m")


#: The draw functions the lessons' cells held (issue 12 made them in-place explorers), and
#: the values at which their pictures must be the same: every slider step, except for the
#: turn of Lesson 3, whose one layout (tight_layout for the smallest turn's tick labels, the
#: widest) matches the figure drawn afresh (laid out for its own tick labels) there only.
LESSON_DRAWINGS = {
    "l1.bernstein_explorer": (_lesson_bernstein, "degree", range(1, 11)),
    "l2.gauss_explorer": (_lesson_rule, "nodes", range(1, 13)),
    "l3.interpolation_speed_explorer": (l3.interpolation_speed_figure, "angle", [10.0]),
    "l4.lean_explorer": (_lesson_lean, "radius", np.arange(5.0, 100.1, 5.0)),
}


@pytest.mark.parametrize("name", sorted(LESSON_DRAWINGS))
def test_a_lesson_explorer_draws_the_picture_of_the_lessons_draw_function(monkeypatch, name):
    """The static panel of the new explorer (built once, updated) and the lesson's old draw
    function (a fresh figure) give the same pixels at each value; the slider is the same."""
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    monkeypatch.setattr(plt, "show", lambda *args, **kwargs: None)
    draw, key, values = LESSON_DRAWINGS[name]
    panel = EXPLORERS[name]()
    (control,) = panel.kwargs_widgets
    assert control._kwarg == key
    try:
        for value in values:
            plt.close("all")
            panel.f(**{key: value})
            ours = pixels(plt.gcf())
            plt.close("all")
            draw(value)
            theirs = pixels(plt.gcf())
            assert ours.shape == theirs.shape, value
            differing = np.count_nonzero(np.any(ours != theirs, axis=2))
            assert differing == 0, f"{key} = {value}: {differing} pixels differ"
    finally:
        plt.close("all")


@pytest.mark.parametrize(
    ("name", "description", "bounds", "default"),
    [
        ("l1.bernstein_explorer", "degree", (1, 10, 1), 3),
        ("l2.gauss_explorer", "nodes", (1, 12, 1), 5),
        ("l3.interpolation_speed_explorer", "turn (deg)", (10.0, 180.0, 10.0), 150.0),
        ("l4.lean_explorer", "radius", (5.0, 100.0, 5.0), 20.0),
    ],
)
def test_a_lesson_explorer_keeps_the_lessons_slider(live, name, description, bounds, default):
    panel = EXPLORERS[name]()
    (control,) = panel.kwargs_widgets
    assert control.description == description
    assert (control.min, control.max, control.step) == bounds
    assert control.value == default


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: l1.bernstein_explorer(0), "degree must be an integer from 1 to 10"),
        (lambda: l1.bernstein_explorer(2.0), "degree must be an integer"),
        (lambda: l2.gauss_explorer(nodes=13), "nodes must be between 1 and 12"),
        (lambda: l2.gauss_explorer(f=3.0), "f must be a callable"),
        (lambda: l2.gauss_explorer(a=1.0, b=0.0), "a must be less than b"),
        (lambda: l3.interpolation_speed_explorer(200.0), "angle must be at most 180"),
        (lambda: l4.lean_explorer(radius=1.0), "radius must be at least 5"),
        (lambda: l4.lean_explorer(g=0.0), "g must be positive"),
    ],
)
def test_a_lesson_explorer_rejects_bad_input(monkeypatch, make, match):
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    with pytest.raises(ValueError, match=match):
        make()


def test_the_gauss_explorer_of_a_zero_integrand_draws(monkeypatch):
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    monkeypatch.setattr(plt, "show", lambda *args, **kwargs: None)
    panel = l2.gauss_explorer(lambda u: 0 * u, 0.0, 2.0)
    with warnings.catch_warnings():
        warnings.filterwarnings("error", "Attempting to set identical")
        panel.f(nodes=3)
    bottom, top = plt.gcf().axes[0].get_ylim()
    plt.close("all")
    assert bottom < 0 < top


def test_a_longer_axis_label_with_new_limits_is_the_full_draw():
    """The right axes' limits change and its label grows toward the left axes: the step's
    picture (however made) is still the full draw's."""
    fig, still, moving, x = _two_panels()
    canvas, right = fig.canvas, fig.axes[1]
    for k, (scale, label) in enumerate(((2.0, "v"), (3.0, "v"), (4.0, "a much longer label"))):
        moving.set_ydata(scale * x)
        right.set_ylim(0, scale)
        right.set_ylabel(label, fontsize=8 + 4 * k)
        still.set_ydata(x ** (k + 2))
        canvas.draw_changed()
        assert np.array_equal(on_screen(fig), full_draw(fig)), label
