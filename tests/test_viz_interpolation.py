"""Lesson 1's pictures: every figure, explorer and animation of motionlib.viz.interpolation.

Figures are checked for what they draw (axes, lines), explorers for their sliders and for a
redraw that changes the picture whenever any slider moves, the animation for its frame count,
and every function for the ValueError it gives on bad input. The two pieces of mathematics
that live here (the global polynomial and the blended parabolas) are checked against scipy and
against closed forms.
"""

import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from _viztools import (
    check_every_control_changes_the_picture,
    check_first_slider_redraws,
    check_live_matches_static,
    check_panel,
    walk_values,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BarycentricInterpolator

from motionlib import curves
from motionlib.viz import interpolation as pictures


def line_counts(fig):
    return [len(ax.lines) for ax in fig.axes]


# --------------------------------------------------------------------------------------------
# Static figures
# --------------------------------------------------------------------------------------------


def test_keyframes_figure_has_one_axes_per_track_with_curve_inbetweens_and_keys():
    fig = pictures.keyframes_figure()
    assert line_counts(fig) == [3, 3, 3]
    tracks = {"a": [0.0, 1.0, 0.5], "b": [2.0, 2.0]}
    fig = pictures.keyframes_figure(tracks, key_spacing=4)
    assert line_counts(fig) == [3, 3]
    inbetweens = fig.axes[0].lines[1]
    assert np.array_equal(inbetweens.get_xdata(), np.arange(9))  # frames 0..8 for 3 keys
    keys = fig.axes[0].lines[2]
    assert np.array_equal(keys.get_xdata(), [0, 4, 8])
    assert np.allclose(keys.get_ydata(), tracks["a"])
    # the in-betweens at key frames are the keys themselves
    assert np.allclose(inbetweens.get_ydata()[[0, 4, 8]], tracks["a"])


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(tracks={}), "tracks must be a non-empty dict"),
        (dict(tracks=[1, 2]), "tracks must be a non-empty dict"),
        (dict(tracks={"x": [1.0]}), "at least 2 points"),
        (dict(tracks={"x": [[1.0, 2.0], [3.0, 4.0]]}), "dimension"),
        (dict(key_spacing=1), "key_spacing must be at least 2"),
        (dict(key_spacing=2.5), "key_spacing must be an integer"),
    ],
)
def test_keyframes_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.keyframes_figure(**kwargs)


def test_interpolation_approximation_figure_draws_both_families():
    fig = pictures.interpolation_approximation_figure()
    assert line_counts(fig) == [3, 3]
    left, right = (ax.lines[2].get_xydata() for ax in fig.axes)
    keys = pictures.KEYS
    # Catmull-Rom starts and ends on the keys; the B-spline starts at (P0 + 4 P1 + P2) / 6.
    assert np.allclose(left[[0, -1]], keys[[0, -1]])
    assert np.allclose(right[0], (keys[0] + 4 * keys[1] + keys[2]) / 6)


@pytest.mark.parametrize(
    "points", [[[0, 0], [1, 1], [2, 0]], [[0, 0, 0], [1, 1, 1], [2, 0, 1], [3, 1, 0]]]
)
def test_interpolation_approximation_figure_rejects_bad_points(points):
    with pytest.raises(ValueError, match="points"):
        pictures.interpolation_approximation_figure(points)


def test_continuity_joins_have_the_continuity_they_are_named_after():
    joins = pictures.continuity_joins()
    assert list(joins) == ["C0", "G1", "C1", "C2"]
    for first, second in joins.values():
        assert np.allclose(first(1.0), second(0.0))  # all are at least C0
    d1 = {k: (a.derivative(1.0), b.derivative(0.0)) for k, (a, b) in joins.items()}
    d2 = {k: (a.derivative(1.0, 2), b.derivative(0.0, 2)) for k, (a, b) in joins.items()}

    def cross(a, b):
        return a[0] * b[1] - a[1] * b[0]

    assert abs(cross(*d1["C0"])) > 0.5  # a corner: the tangents turn
    t_in, t_out = d1["G1"]
    assert abs(cross(t_in, t_out)) < 1e-12 and t_in @ t_out > 0  # same direction...
    assert not np.allclose(t_in, t_out)  # ...but not the same length
    assert np.allclose(*d1["C1"]) and not np.allclose(*d2["C1"])
    assert np.allclose(*d1["C2"]) and np.allclose(*d2["C2"])
    # C2 from the spline condition T0 + 4 T1 + T2 = 3 (P2 - P0), checked by finite differences
    first, second = joins["C2"]
    h = 1e-4
    left = (first(1.0) - 2 * first(1.0 - h) + first(1.0 - 2 * h)) / h**2
    right = (second(2 * h) - 2 * second(h) + second(0.0)) / h**2
    assert np.allclose(left, right, atol=1e-2)


def test_continuity_figure_has_the_documented_lines():
    fig = pictures.continuity_figure()
    assert line_counts(fig) == [3, 3, 3, 3, 5, 5, 5, 5]
    assert [ax.get_title() for ax in fig.axes[:4]] == ["C0", "G1", "C1", "C2"]


@pytest.mark.parametrize("count", [2, 4, 7])
def test_polynomial_curve_matches_scipy_barycentric(count):
    rng = np.random.default_rng(count)
    keys = rng.normal(size=(count, 2))
    poly = pictures.PolynomialCurve(keys)
    assert poly.domain == (0.0, count - 1.0)
    oracle = BarycentricInterpolator(np.arange(count, dtype=float), keys)
    u = (np.arange(36) + 0.5) * (count - 1) / 36  # between the nodes, where scipy divides
    assert np.allclose(poly(u), oracle(u), atol=1e-9)
    assert np.allclose(poly.derivative(u), oracle.derivative(u), atol=1e-8)
    assert np.allclose(poly(np.arange(count, dtype=float)), keys, atol=1e-10)
    assert poly(0.5).shape == (2,)
    assert curves.is_curve(poly)


def test_polynomial_curve_is_global_where_catmull_rom_is_local():
    keys = pictures.ZIGZAG
    moved = keys.copy()
    moved[3, 1] += 1.0
    u = np.linspace(0, 7, 141)
    far = u > 5.5  # more than two segments away from key 3
    poly_change = np.abs(pictures.PolynomialCurve(moved)(u) - pictures.PolynomialCurve(keys)(u))
    cr_change = np.abs(curves.CatmullRom(moved)(u) - curves.CatmullRom(keys)(u))
    assert np.all(cr_change[far] == 0)
    assert np.any(poly_change[far] > 1e-3)


def test_polynomial_curve_rejects_bad_input():
    with pytest.raises(ValueError, match="at least 2 points"):
        pictures.PolynomialCurve([[0.0, 1.0]])
    poly = pictures.PolynomialCurve([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    with pytest.raises(ValueError, match="domain"):
        poly(2.5)
    with pytest.raises(ValueError, match="order"):
        poly.derivative(1.0, order=-1)


def test_local_control_figure_marks_only_the_changed_part_of_local_curves():
    fig = pictures.local_control_figure(key=3, offset=(0.0, 1.2))
    assert line_counts(fig) == [4, 4, 4]
    changed = [ax.lines[2].get_xydata() for ax in fig.axes]
    drawn = [np.isfinite(c[:, 0]).mean() for c in changed]
    # Catmull-Rom changes on (1, 5) of (0, 7); the polynomial everywhere but at the keys.
    assert drawn[0] == pytest.approx(4 / 7, abs=0.01)
    assert drawn[2] > 0.98
    keys = fig.axes[0].lines[3].get_xydata()
    assert np.allclose(keys[3], pictures.ZIGZAG[3] + (0.0, 1.2))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(key=8), "key must be in 0..7"),
        (dict(key=1.0), "key must be an integer"),
        (dict(offset=(1.0,)), "offset"),
        (dict(points=[[0, 0], [1, 1], [2, 0], [3, 1]]), "at least 5 points"),
    ],
)
def test_local_control_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.local_control_figure(**kwargs)


@pytest.mark.parametrize(
    ("matrix", "sums_to_one"),
    [(curves.HERMITE, False), (curves.BEZIER, True), (curves.BSPLINE, True)],
)
def test_blending_functions_are_the_columns_of_the_power_row_times_m(matrix, sums_to_one):
    fig = pictures.blending_functions_figure(matrix, show_sum=True)
    ax = fig.axes[0]
    assert len(ax.lines) == 6  # four functions, the sum, the zero line
    u = ax.lines[0].get_xdata()
    blend = np.stack([line.get_ydata() for line in ax.lines[:4]], axis=1)
    # an independent evaluation: Horner on each column of M
    expected = np.stack([np.polyval(matrix[:, k], u) for k in range(4)], axis=1)
    assert np.allclose(blend, expected)
    assert np.allclose(ax.lines[4].get_ydata(), 1.0) == sums_to_one
    assert len(pictures.blending_functions_figure(matrix).axes[0].lines) == 5


def test_blending_functions_figure_rejects_bad_input():
    with pytest.raises(ValueError, match="4x4"):
        pictures.blending_functions_figure(np.eye(3))
    with pytest.raises(ValueError, match="4x4"):
        pictures.blending_functions_figure(np.full((4, 4), np.nan))
    with pytest.raises(ValueError, match="labels must name the 4"):
        pictures.blending_functions_figure(curves.HERMITE, ["a", "b"])


@pytest.mark.parametrize(
    ("knots", "degree"),
    [(curves.clamped_knots(7, 3), 3), (np.arange(10.0), 2), ([0, 0, 1, 2, 2], 1)],
)
def test_basis_functions_figure_draws_each_function_the_sum_and_the_knots(knots, degree):
    fig = pictures.basis_functions_figure(knots, degree)
    count = len(knots) - degree - 1
    ax = fig.axes[0]
    assert len(ax.lines) == count + 2
    assert np.allclose(ax.lines[count].get_ydata(), 1.0)  # partition of unity
    u = ax.lines[0].get_xdata()
    assert u[0] == knots[degree] and u[-1] == knots[len(knots) - degree - 1]


def test_basis_functions_figure_draws_into_a_given_axes():
    fig, ax = plt.subplots()
    assert pictures.basis_functions_figure([0, 1, 2, 3, 4], 1, ax=ax) is fig
    assert len(ax.lines) == 3 + 2


@pytest.mark.parametrize(
    ("knots", "degree", "match"),
    [
        ([0.0, 1.0], 1, "at least degree \\+ 2"),
        ([0.0, 1.0, 2.0], -1, "degree must be a non-negative integer"),
        ([0.0, 1.0, 2.0], 1.5, "degree must be a non-negative integer"),
        ([0.0, 0.0, 0.0, 1.0], 2, "empty domain"),
        ([[0.0, 1.0, 2.0]], 0, "1-D"),
    ],
)
def test_basis_functions_figure_rejects_bad_knots(knots, degree, match):
    with pytest.raises(ValueError, match=match):
        pictures.basis_functions_figure(knots, degree)


@settings(max_examples=15, deadline=None)
@given(
    st.integers(2, 6),
    st.floats(0.0, 1.0),
    st.integers(0, 2**31 - 1),
)
def test_de_casteljau_figure_ends_on_the_bezier_point(count, u, seed):
    points = np.random.default_rng(seed).normal(size=(count, 2))
    fig = pictures.de_casteljau_figure(points, u)
    ax = fig.axes[0]
    assert len(ax.lines) == count + 1
    final = ax.lines[-1].get_xydata()[0]
    assert np.allclose(final, curves.Bezier(points)(u))
    plt.close(fig)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(u=1.5), "u must be at most 1"),
        (dict(u=np.nan), "u must be finite"),
        (dict(control_points=[[0.0, 0.0]]), "at least 2 points"),
        (dict(control_points=[[0.0, 0.0, 1.0], [1.0, 1.0, 1.0]]), "dimension"),
        (dict(around=[[0.0, 0.0, 0.0]]), "around"),
    ],
)
def test_de_casteljau_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.de_casteljau_figure(**kwargs)


def test_coordinates_figure_draws_the_path_and_each_coordinate():
    keys = np.array([[0, 0, 0], [1, 2, 1], [3, 3, 0], [4, 0, 2]], dtype=float)
    path = curves.CatmullRom(keys)
    fig = pictures.coordinates_figure(path, keys)
    assert len(fig.axes) == 4
    assert line_counts(fig) == [2, 2, 2, 2]
    for k, ax in enumerate(fig.axes[1:]):
        u, value = ax.lines[0].get_xdata(), ax.lines[0].get_ydata()
        assert np.allclose(value, curves.CatmullRom(keys[:, k])(u)[:, 0])
    assert line_counts(pictures.coordinates_figure(path)) == [1, 1, 1, 1]


def test_coordinates_figure_rejects_planar_curves_and_bad_keys():
    with pytest.raises(ValueError, match="3-D points"):
        pictures.coordinates_figure(curves.CatmullRom(pictures.KEYS))
    path = curves.CatmullRom([[0, 0, 0], [1, 1, 1]])
    with pytest.raises(ValueError, match="keys"):
        pictures.coordinates_figure(path, [[0.0, 0.0], [1.0, 1.0]])


# --------------------------------------------------------------------------------------------
# Blended parabolas
# --------------------------------------------------------------------------------------------


@settings(max_examples=50, deadline=None)
@given(st.integers(4, 8), st.integers(0, 2**31 - 1), st.floats(0.0, 1.0))
def test_parabolas_pass_through_their_keys_and_blend_into_the_curve(count, seed, s):
    keys = np.random.default_rng(seed).normal(size=(count, 2))
    segment = int(np.random.default_rng(seed + 1).integers(1, count - 2))
    R, Q = pictures.parabolas(keys, segment)
    assert np.allclose(R([-1.0, 0.0, 1.0]), keys[segment - 1 : segment + 2])
    assert np.allclose(Q([0.0, 1.0, 2.0]), keys[segment : segment + 3])
    blend = (1 - s) * R([s])[0] + s * Q([s])[0]
    assert np.allclose(blend, curves.BlendedParabolas(keys)(segment + s))


@pytest.mark.parametrize(
    ("segment", "match"), [(0, "interior segment"), (4, "interior"), (9, "0..4")]
)
def test_parabolas_need_an_interior_segment(segment, match):
    keys = np.arange(12.0).reshape(6, 2) ** 1.5
    with pytest.raises(ValueError, match=match):
        pictures.parabolas(keys, segment)


# --------------------------------------------------------------------------------------------
# Explorers
# --------------------------------------------------------------------------------------------

EXPLORERS = {
    "curve_explorer": (lambda: pictures.curve_explorer("catmull-rom"), ["dx", "dy", "point"]),
    "hermite_explorer": (pictures.hermite_explorer, ["angle P'0", "|P'0|", "angle P'1", "|P'1|"]),
    "de_casteljau_explorer": (pictures.de_casteljau_explorer, ["u", "point", "dx", "dy"]),
    "catmull_rom_explorer": (pictures.catmull_rom_explorer, ["tension", "alpha"]),
    "kochanek_bartels_explorer": (
        pictures.kochanek_bartels_explorer,
        ["tension", "continuity", "bias", "key"],
    ),
    "blended_parabolas_explorer": (pictures.blended_parabolas_explorer, ["s", "segment"]),
    "bspline_explorer": (pictures.bspline_explorer, ["knot", "degree"]),
    "nurbs_explorer": (pictures.nurbs_explorer, ["weight", "point"]),
    "multiplicity_explorer": (pictures.multiplicity_explorer, ["multiplicity", "degree"]),
    "bernstein_explorer": (pictures.bernstein_explorer, ["degree"]),
}


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_is_an_interactive_panel_with_its_sliders(name):
    make, descriptions = EXPLORERS[name]
    check_panel(make(), descriptions)


#: The live walk also takes the curve explorer's other kinds of curve (the Bezier polygon, the
#: polyline's keys alone), whose artists differ.
LIVE = {
    **{name: make for name, (make, _) in EXPLORERS.items()},
    "curve_explorer-bezier": lambda: pictures.curve_explorer("bezier"),
    "curve_explorer-polyline": lambda: pictures.curve_explorer("polyline"),
}


@pytest.mark.parametrize("name", LIVE)
def test_live_explorer_updated_in_place_draws_what_a_fresh_static_figure_draws(name, monkeypatch):
    pytest.importorskip("ipympl")
    # a new multiplicity or degree changes the title, the panels' layout and limits: drawn in full
    often = "full" if name == "multiplicity_explorer" else "blit"
    check_live_matches_static(LIVE[name], monkeypatch, often)


#: The curve explorers whose legend is pinned where loc="best" first put it.
PINNED = [n for n in LIVE if n not in ("multiplicity_explorer", "bernstein_explorer")]


@pytest.mark.parametrize("name", PINNED)
def test_a_curve_explorer_legend_starts_where_best_puts_it_and_stays_when_data_covers_it(
    name, monkeypatch
):
    """The first picture is the one loc="best" gives, pixel for pixel; then the legend stays
    where it is through every control's walk (its corner, when a label's length changes), and
    even when the curve is laid right across it (at "best" it would jump away)."""
    monkeypatch.setenv("MOTIONLIB_VIZ", "live")
    plt.close("all")
    try:
        panel = LIVE[name]()
        fig = panel.figure
        ax = fig.axes[0]
        legend = ax.get_legend()
        first = pixels(fig)
        pinned = legend.get_window_extent()
        legend.set_loc("best")
        assert np.array_equal(pixels(fig), first), name
        panel = LIVE[name]()
        fig = panel.figure
        ax = fig.axes[0]
        legend = ax.get_legend()
        for control in panel.kwargs_widgets:
            for value in walk_values(control):
                control.value = value
                fig.canvas.draw()
                box = legend.get_window_extent()
                assert (box.y1 == pinned.y1 or box.y0 == pinned.y0) and (
                    box.x0 == pinned.x0 or box.x1 == pinned.x1
                ), (control.description, value, box, pinned)
        # a zigzag of the curve over the legend's box, in data coordinates
        corners = ax.transData.inverted().transform(
            [[pinned.x0, pinned.y0], [pinned.x1, pinned.y1]]
        )
        x = np.linspace(corners[0, 0], corners[1, 0], 60)
        y = np.where(np.arange(60) % 2, corners[0, 1], corners[1, 1])
        before = legend.get_window_extent().bounds
        ax.lines[0].set_data(x, y)
        fig.canvas.draw()
        assert legend.get_window_extent().bounds == before, name
    finally:
        plt.close("all")
        plt.switch_backend("agg")


def pixels(fig):
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


@pytest.mark.parametrize("name", EXPLORERS)
def test_every_slider_of_an_explorer_changes_the_picture(name):
    check_every_control_changes_the_picture(EXPLORERS[name][0]())


@pytest.mark.parametrize("name", EXPLORERS)
def test_moving_the_first_slider_redraws(name):
    check_first_slider_redraws(EXPLORERS[name][0]())


@pytest.mark.parametrize("kind", pictures.KINDS)
def test_curve_explorer_draws_every_kind_and_moves_the_chosen_point(kind):
    panel = pictures.curve_explorer(kind)
    plt.close("all")
    panel.f(dx=1.0, dy=-0.5, point=2)
    ax = plt.gcf().axes[0]
    moved = ax.lines[-1].get_xydata()[0]
    assert np.allclose(moved, pictures.KEYS[2] + (1.0, -0.5))


def test_curve_explorer_passes_options_to_the_curve():
    panel = pictures.curve_explorer("bspline", degree=2)
    plt.close("all")
    panel.f(dx=0.0, dy=0.0, point=0)
    curve_line = plt.gcf().axes[0].lines[2].get_xydata()
    expected = curves.BSpline(pictures.KEYS, degree=2)
    assert np.allclose(curve_line[0], expected(0.0))


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: pictures.curve_explorer("spiral"), "kind must be one of"),
        (lambda: pictures.curve_explorer("polyline", [[0, 0, 0], [1, 1, 1]]), "dimension"),
        (lambda: pictures.curve_explorer("bspline", [[0, 0], [1, 1]]), "at least 4"),
        (lambda: pictures.curve_explorer("catmull-rom", alpha=2.0), "alpha must be at most 1"),
        (lambda: pictures.hermite_explorer(start=(0.0, 0.0, 1.0)), "start and end"),
        (lambda: pictures.de_casteljau_explorer([[0.0, 0.0]]), "at least 2"),
        (lambda: pictures.catmull_rom_explorer([[0, 0], [1, 1], [1, 1]]), "must not repeat"),
        (lambda: pictures.kochanek_bartels_explorer([[0, 0], [1, 1]]), "at least 3"),
        (lambda: pictures.blended_parabolas_explorer([[0, 0], [1, 1], [2, 0]]), "at least 4"),
        (lambda: pictures.bspline_explorer([[0, 0], [1, 1], [2, 0], [3, 1]]), "at least 5"),
        (lambda: pictures.nurbs_explorer([[0, 0], [1, 1], [2, 0]]), "at least 4"),
        (lambda: pictures.nurbs_explorer(degree=0), "degree"),
    ],
)
def test_explorers_reject_bad_input_before_showing_anything(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_live_de_casteljau_drag_picks_the_point_and_keeps_the_slider_offset(monkeypatch):
    pytest.importorskip("ipympl")
    from math import comb

    from matplotlib.backend_bases import MouseEvent

    monkeypatch.setenv("MOTIONLIB_VIZ", "live")
    panel = pictures.de_casteljau_explorer()
    panel.controls["point"].value = 1
    panel.controls["dx"].value = 1.0  # control point 1 moved right by the sliders
    fig = panel.figure
    ax = fig.axes[0]
    start = pictures.BEZIER_POINTS[3]
    end = start + np.array([-0.5, 0.8])
    fig.canvas.draw()
    a, b = ax.transData.transform([start, end])
    MouseEvent("button_press_event", fig.canvas, *a, button=1)._process()
    MouseEvent("motion_notify_event", fig.canvas, *b, button=1)._process()
    MouseEvent("button_release_event", fig.canvas, *b, button=1)._process()
    assert panel.error is None
    assert panel.controls["point"].value == 3 and panel.controls["dx"].value == 0.0
    moved = pictures.BEZIER_POINTS.copy()
    moved[1] += (1.0, 0.0)
    moved[3] = end
    u = np.linspace(0, 1, 400)[:, None]
    bernstein = np.hstack([comb(3, i) * u**i * (1 - u) ** (3 - i) for i in range(4)])
    assert np.allclose(ax.lines[0].get_xydata(), bernstein @ moved)  # the Bezier curve
    assert np.allclose(ax.lines[1].get_xydata(), moved)  # the control polygon
    assert np.allclose(ax.lines[-1].get_xydata(), [end])  # the circle: the sliders' point
    plt.close("all")


@pytest.mark.parametrize(
    ("degree", "knot"), [(1, 0.05), (1, 0.95), (2, 0.5), (3, 0.95), (4, 0.05), (4, 0.95)]
)
def test_bspline_explorer_draws_at_every_degree_and_knot_position(degree, knot):
    panel = pictures.bspline_explorer()
    plt.close("all")
    panel.f(knot=knot, degree=degree)
    top, bottom = plt.gcf().axes[:2]
    points = pictures.ZIGZAG[:7]
    assert len(top.lines) == 3  # polygon, curve, points at the knots
    curve = top.lines[1].get_xydata()
    assert np.allclose(curve[[0, -1]], points[[0, -1]])  # clamped: starts and ends on them
    assert len(bottom.lines) == len(points) + 2
    assert np.allclose(bottom.lines[-2].get_ydata(), 1.0)


# --------------------------------------------------------------------------------------------
# The parametric-motion animation
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("steps", [2, 5])
def test_parametric_ball_animation_has_one_frame_per_parameter_value(steps):
    html = pictures.parametric_ball_animation(
        curves.Bezier([[0, 0], [1, 2], [3, 2], [4, 0]]), steps
    )
    text = html.data
    assert re.search(rf"new Array\({steps + 1}\)", text)
    assert text.count("data:image/png;base64") == steps + 1
    assert plt.get_fignums() == [], "the animation's figure is closed"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(steps=1), "between 2 and 59"),
        (dict(steps=60), "between 2 and 59"),
        (dict(steps=2.0), "steps must be an integer"),
        (dict(steps=True), "steps must be an integer"),
        (dict(interval=0), "interval must be at least 1"),
    ],
)
def test_parametric_ball_animation_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.parametric_ball_animation(curves.Bezier([[0, 0], [1, 1]]), **kwargs)


def test_parametric_ball_animation_needs_a_planar_curve():
    with pytest.raises(ValueError, match="2-D points"):
        pictures.parametric_ball_animation(curves.Bezier([[0, 0, 0], [1, 1, 1]]))


# --------------------------------------------------------------------------------------------
# Knot multiplicity
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_multiplicity_knots_merge_the_middle_knots_and_continuity_drops_by_one_each(degree):
    from scipy.interpolate import BSpline as ScipyBSpline

    points = np.random.default_rng(degree).normal(size=(10, 2))
    for m in range(1, degree + 1):
        t = pictures.multiplicity_knots(len(points), degree, m)
        assert t.size == len(points) + degree + 1 and np.all(np.diff(t) >= 0)
        values, counts = np.unique(t[degree + 1 : len(points)], return_counts=True)
        assert counts.max() == m  # one interior knot repeated m times
        knot = values[np.argmax(counts)]
        oracle = ScipyBSpline(t, points, degree)  # scipy: the same knots and control points
        jumps = [
            np.linalg.norm(oracle(knot, nu=k) - oracle(knot - 1e-10, nu=k))
            for k in range(degree + 1)
        ]
        # C^(p - m): derivatives up to p - m continuous, order p - m + 1 jumps
        assert max(jumps[: degree - m + 1]) < 1e-6 * max(1.0, max(jumps))
        assert jumps[degree - m + 1] > 1e-3
        ours = curves.BSpline(points, degree=degree, knots=t)
        u = np.linspace(0, 1, 41)
        np.testing.assert_allclose(ours(u), oracle(u), atol=1e-12)


def test_multiplicity_knots_errors():
    with pytest.raises(ValueError, match="multiplicity must be at most the degree"):
        pictures.multiplicity_knots(8, 3, 4)
    with pytest.raises(ValueError, match="count must be at least"):
        pictures.multiplicity_knots(5, 3, 2)
    with pytest.raises(ValueError, match="degree must be a positive integer"):
        pictures.multiplicity_knots(8, 0, 1)


def test_knot_multiplicity_figure_shades_the_first_derivative_that_jumps():
    fig = pictures.knot_multiplicity_figure(degree=3, multiplicities=(1, 2, 3))
    axes = np.array(fig.axes).reshape(4, 3)
    points = pictures.MULTIPLICITY_POINTS
    for column, m in enumerate((1, 2, 3)):
        top = axes[0, column]
        assert f"repeated {m}x" in top.get_title() and f"C^{{{3 - m}}}" in top.get_title()
        spline = curves.BSpline(points, 3, pictures.multiplicity_knots(len(points), 3, m))
        curve = top.lines[1].get_xydata()
        np.testing.assert_allclose(curve, spline(np.linspace(0, 1, len(curve))), atol=1e-12)
        for row in range(1, 4):
            shaded = axes[row, column].get_facecolor()[:3] != (1.0, 1.0, 1.0)
            assert shaded == (row == 3 - m + 1)
            assert axes[row, column].get_legend() is not None
    assert axes[-1, 0].get_xlabel() == "u"
    with pytest.raises(ValueError, match="degree must be an integer from 2 to 4"):
        pictures.knot_multiplicity_figure(degree=1)
    with pytest.raises(ValueError, match="multiplicity must be at most the degree"):
        pictures.knot_multiplicity_figure(degree=2, multiplicities=(3,))


def test_multiplicity_explorer_sliders_redraw():
    panel = pictures.multiplicity_explorer()
    check_panel(panel, ["multiplicity", "degree"])
    check_every_control_changes_the_picture(panel)
    check_first_slider_redraws(panel, one_step=True)
    plt.close("all")
    panel.f(multiplicity=4, degree=2)  # cut back to the degree: C0
    assert "repeated 2x" in plt.gcf().axes[0].get_title()


@pytest.mark.parametrize(("multiplicity", "degree"), [(1, 3), (2, 2), (3, 4), (3, 3)])
def test_live_multiplicity_explorer_draws_the_derivatives_scipy_computes(
    monkeypatch, multiplicity, degree
):
    """The panels of orders 1..p hold scipy's derivatives of the same B-spline on either side of
    the knot; the panels above p are hidden; the shaded one is order p - m + 1."""
    pytest.importorskip("ipympl")
    scipy_interpolate = pytest.importorskip("scipy.interpolate")
    monkeypatch.setenv("MOTIONLIB_VIZ", "live")
    panel = pictures.multiplicity_explorer()
    panel.controls["degree"].value = degree
    panel.controls["multiplicity"].value = multiplicity
    assert panel.error is None
    points = pictures.MULTIPLICITY_POINTS
    m = min(multiplicity, degree, len(points) - degree - 1)
    knots = pictures.multiplicity_knots(len(points), degree, m)
    oracle = scipy_interpolate.BSpline(knots, points, degree)
    axes = panel.figure.axes
    assert [ax.get_visible() for ax in axes[1:]] == [order <= degree for order in range(1, 5)]
    for order in range(1, degree + 1):
        ax = axes[order]
        for line in ax.lines[:4]:
            u, value = line.get_xdata(), line.get_ydata()
            component = 0 if line.get_color() == ax.lines[0].get_color() else 1
            assert np.allclose(value, oracle(u, nu=order)[:, component], rtol=1e-9,
                               atol=1e-9 * np.abs(value).max())  # fmt: skip
        shaded = ax.get_facecolor()[:3] != (1.0, 1.0, 1.0)
        assert shaded == (order == degree - m + 1), order
    plt.switch_backend("agg")


def test_bspline_explorer_knot_merges_with_an_interior_neighbour_not_with_the_ends():
    t = pictures._knots_with(7, 3, 0.252)
    assert np.count_nonzero(t == 0.25) == 2  # snapped onto 0.25: a double knot
    assert np.count_nonzero(t == 0.0) == 4  # the clamped end keeps multiplicity p + 1
    t1 = pictures._knots_with(7, 1, 0.05)
    assert np.all(np.diff(t1[1:-1]) >= 0.02 - 1e-12)  # degree 1: no double knot
    t4 = pictures._knots_with(7, 4, 0.05)
    assert np.count_nonzero(t4 == 0.0) == 5 and np.count_nonzero(t4 == t4[5]) == 2
    panel = pictures.bspline_explorer()
    plt.close("all")
    panel.f(knot=0.25, degree=3)  # draws with the double knot
