"""Lesson 2's pictures: every figure, explorer and animation of motionlib.viz.arclength.

Figures are checked for what they draw (the table's entries, the Gauss bars, the accepted
intervals), explorers for their sliders and for a redraw that changes the picture whenever any
slider moves, the animation for its frame count, and every function for the ValueError it gives
on bad input. The small pieces of mathematics that live here (the lecture's cubics, the nearest
table entries, plain Newton steps, the error of each method) are checked against closed forms,
brute force and scipy (quad, brentq, fixed_quad).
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
    draw,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import fixed_quad, quad
from scipy.optimize import brentq

from motionlib import arclength, curves
from motionlib.viz import arclength as pictures


def scipy_speed(coefficients):
    """|P'(u)| of the power-form cubic with rows a, b, c, d, written independently."""
    a, b, c, _ = np.asarray(coefficients, dtype=float)
    return lambda u: float(np.linalg.norm(3 * a * u**2 + 2 * b * u + c))


def scipy_length(coefficients, u0=0.0, u1=1.0, points=None):
    return quad(scipy_speed(coefficients), u0, u1, epsabs=1e-13, epsrel=1e-13, points=points)[0]


class Helix:
    """A user's own 3-D curve: only __call__, derivative and domain."""

    domain = (0.0, 1.0)

    def __call__(self, u):
        u = np.asarray(u, dtype=float)
        return np.stack([np.cos(u), np.sin(u), u], axis=-1)

    def derivative(self, u, order=1):
        u = np.asarray(u, dtype=float)
        return np.stack([-np.sin(u), np.cos(u), np.ones_like(u)], axis=-1)


# --------------------------------------------------------------------------------------------
# The lecture's cubics
# --------------------------------------------------------------------------------------------


@settings(max_examples=50, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(1, 3))
def test_power_cubic_is_a_t3_plus_b_t2_plus_c_t_plus_d(seed, dim):
    rng = np.random.default_rng(seed)
    a, b, c, d = rng.normal(size=(4, dim))
    t = rng.uniform(size=7)
    cubic = pictures.power_cubic(a, b, c, d)
    expected = np.outer(t**3, a) + np.outer(t**2, b) + np.outer(t, c) + d
    assert np.allclose(cubic(t), expected, atol=1e-12)
    assert np.allclose(cubic.derivative(t), np.outer(3 * t**2, a) + np.outer(2 * t, b) + c)
    assert cubic.domain == (0.0, 1.0)


@pytest.mark.parametrize(
    ("rows", "match"),
    [
        (([1.0, 2.0], [1.0], [0.0, 0.0], [0.0, 0.0]), "same|one dimension"),
        (([[1.0]], [[1.0]], [[1.0]], [[1.0]]), "vectors of one dimension"),
        (([1.0, 2, 3, 4], [1.0, 2, 3, 4], [1.0, 2, 3, 4], [1.0, 2, 3, 4]), "d = 1, 2 or 3"),
        (([np.nan, 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]), "a must be finite"),
        ((["x", 0.0], [0.0, 0.0], [0.0, 0.0], [0.0, 0.0]), "a must be numbers"),
    ],
)
def test_power_cubic_rejects_bad_coefficients(rows, match):
    with pytest.raises(ValueError, match=match):
        pictures.power_cubic(*rows)


def test_lecture_cubic_is_fast_at_the_start_and_slow_at_the_end():
    cubic = pictures.lecture_cubic()
    assert np.allclose(cubic([0.0, 1.0]), [[0.0, 0.0], [3.0, 3.0]])
    assert np.allclose(np.linalg.norm(cubic.derivative([0.0, 1.0]), axis=1), [8.0, 2.0])


def test_cusp_cubic_stops_at_0_4_and_turns_back():
    cusp = pictures.cusp_cubic()
    u = np.linspace(0, 1, 11)
    assert np.allclose(cusp(u), np.column_stack([3 * (u - 0.4) ** 2, 4 * (u - 0.4) ** 3]))
    assert np.linalg.norm(cusp.derivative(pictures.CUSP_AT)) < 1e-12
    before, after = cusp.derivative(0.39), cusp.derivative(0.41)
    assert before @ after < 0  # the direction of motion reverses


# --------------------------------------------------------------------------------------------
# Nearest table entries, Newton steps, convergence data
# --------------------------------------------------------------------------------------------


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(3, 300), st.integers(2, 40), st.booleans())
def test_equally_spaced_entries_are_the_nearest_by_brute_force(seed, n, count, normalized):
    rng = np.random.default_rng(seed)
    s = np.concatenate([[0.0], np.cumsum(rng.exponential(size=n - 1))])
    table = arclength.ArcLengthTable.from_entries(np.arange(n, dtype=float), s, normalized)
    picked = pictures.equally_spaced_entries(table, count)
    targets = np.linspace(0, table.s[-1], count)
    distance = np.abs(table.s[None, :] - targets[:, None])
    # the picked entry is as near as the nearest (ties may go either way)
    assert np.allclose(distance[np.arange(count), picked], distance.min(axis=1), atol=1e-12)
    assert picked[0] == 0 and picked[-1] == n - 1
    assert np.all(np.diff(picked) >= 0)
    assert picked.dtype.kind == "i"


def test_equally_spaced_entries_of_a_straight_line_are_evenly_spaced():
    line = curves.Polyline([[0.0, 0.0], [3.0, 4.0]])
    table = arclength.ArcLengthTable(line, 101)
    assert np.array_equal(pictures.equally_spaced_entries(table, 11), np.arange(0, 101, 10))


@pytest.mark.parametrize(
    ("table", "count", "match"),
    [
        ("table", 1, "count must be at least 2"),
        ("table", 2.0, "count must be an integer"),
        ([0.0, 1.0], 3, "table must be an arclength.ArcLengthTable"),
    ],
)
def test_equally_spaced_entries_rejects_bad_input(table, count, match):
    if table == "table":
        table = arclength.ArcLengthTable(pictures.lecture_cubic(), 10)
    with pytest.raises(ValueError, match=match):
        pictures.equally_spaced_entries(table, count)


@pytest.mark.parametrize("fraction", [0.05, 0.5, 0.75, 0.95])
def test_newton_iterates_converge_to_the_root_found_by_brentq(fraction):
    arc = arclength.ArcLength(pictures.lecture_cubic())
    total = scipy_length(pictures.CUBIC)
    target = fraction * total
    root = brentq(lambda u: scipy_length(pictures.CUBIC, 0.0, u) - target, 0.0, 1.0, xtol=1e-14)
    iterates = pictures.newton_iterates(arc, target, fraction, steps=6)
    assert iterates.shape == (7,) and iterates[0] == fraction
    assert abs(iterates[-1] - root) < 1e-9
    # Newton's convergence is quadratic: the error falls much faster than by halving
    errors = np.abs(iterates - root)
    assert errors[3] < 1e-3 * errors[1] or errors[3] < 1e-11


def test_newton_iterates_stop_with_an_error_where_the_curve_stops():
    arc = arclength.ArcLength(pictures.cusp_cubic())
    with pytest.raises(ValueError, match=r"speed is zero at u = 0\.4"):
        pictures.newton_iterates(arc, 0.5 * arc.length, pictures.CUSP_AT)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(arc="arc", s=1.0, u0=0.5), "arc must be an arclength.ArcLength"),
        (dict(s=-1.0, u0=0.5), "s must be at least 0"),
        (dict(s=1e3, u0=0.5), "s must be at most"),
        (dict(s=1.0, u0=1.5), "u0 must be at most 1"),
        (dict(s=1.0, u0=0.5, steps=0), "steps must be between 1 and 100"),
        (dict(s=np.nan, u0=0.5), "s must be finite"),
    ],
)
def test_newton_iterates_rejects_bad_input(kwargs, match):
    arc = kwargs.pop("arc", arclength.ArcLength(pictures.lecture_cubic()))
    with pytest.raises(ValueError, match=match):
        pictures.newton_iterates(arc, **kwargs)


def test_convergence_measures_each_method_against_scipy():
    entries, nodes, tols = (2, 8, 64), (1, 3, 5, 9), (1e-3, 1e-8)
    data = pictures.convergence(pictures.lecture_cubic(), entries, nodes, tols)
    assert list(data) == ["table", "fixed Gauss", "adaptive Gauss"]
    exact = scipy_length(pictures.CUBIC)
    speed = scipy_speed(pictures.CUBIC)

    evaluations, errors = data["table"]
    assert np.array_equal(evaluations, entries)
    for n, error in zip(entries, errors, strict=True):
        points = pictures.lecture_cubic()(np.linspace(0, 1, n))
        chords = np.linalg.norm(np.diff(points, axis=0), axis=1).sum()
        assert error == pytest.approx((exact - chords) / exact, rel=1e-6)

    evaluations, errors = data["fixed Gauss"]
    assert np.array_equal(evaluations, nodes)
    for n, error in zip(nodes, errors, strict=True):
        estimate = fixed_quad(np.vectorize(speed), 0.0, 1.0, n=n)[0]
        assert error == pytest.approx(
            max(abs(estimate - exact) / exact, 1e-16), rel=1e-5, abs=1e-14
        )

    evaluations, errors = data["adaptive Gauss"]
    assert evaluations[0] <= evaluations[1]
    assert errors[1] <= 1e-8 and np.all(errors >= 1e-16)


def test_convergence_shows_the_fixed_rule_stalling_at_the_cusp():
    data = pictures.convergence(pictures.cusp_cubic(), nodes=(50, 100), tolerances=(1e-10,))
    assert np.all(data["fixed Gauss"][1] > 1e-6)  # the kink at the cusp stalls a fixed rule
    assert data["adaptive Gauss"][1][0] < 1e-9


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(entries=(1,)), "entries must be at least 2"),
        (dict(nodes=(0,)), "nodes must be between 1 and 100"),
        (dict(tolerances=(0.0,)), "tolerances must be positive"),
        (dict(tolerances=(np.inf,)), "tolerances must be finite"),
        (dict(curve=[[0, 0], [1, 1]]), "curve must be a curve"),
    ],
)
def test_convergence_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.convergence(**kwargs)


# --------------------------------------------------------------------------------------------
# Static figures
# --------------------------------------------------------------------------------------------


def test_table_figure_draws_the_chords_and_the_table_with_both_lookups():
    fig = pictures.table_figure(entries=21, u=0.73, s=0.75)
    left, right = fig.axes
    cubic = pictures.lecture_cubic()
    table = arclength.ArcLengthTable(cubic, 21, normalized=True)
    samples = left.lines[1].get_xydata()
    assert np.allclose(samples, cubic(np.linspace(0, 1, 21)))
    entries = right.lines[1].get_xydata()
    assert np.allclose(entries, np.column_stack([table.u, table.s]))
    accurate = right.lines[0].get_xydata()
    fine = accurate[:, 0]
    expected = [scipy_length(pictures.CUBIC, 0.0, u) for u in fine[::50]]
    assert np.allclose(
        accurate[::50, 1], np.array(expected) / scipy_length(pictures.CUBIC), atol=1e-7
    )
    # the lookups: u -> s by linear interpolation of the entries, s -> u by the inverse
    u_point = right.lines[3].get_xydata()[0]
    assert np.allclose(u_point, [0.73, np.interp(0.73, table.u, table.s)])
    s_point = right.lines[5].get_xydata()[0]
    assert np.allclose(s_point, [np.interp(0.75, table.s, table.u), 0.75])
    assert "short" in right.get_title()


def test_table_figure_without_lookups_draws_only_the_table():
    fig = pictures.table_figure(pictures.cusp_cubic(), entries=5)
    assert [len(ax.lines) for ax in fig.axes] == [2, 2]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(entries=1), "entries must be between 2 and 5000"),
        (dict(entries=3.0), "entries must be an integer"),
        (dict(u=1.5), "u must be at most 1"),
        (dict(s=-0.1), "s must be at least 0"),
        (dict(curve="cubic"), "curve must be a curve"),
        (dict(curve=Helix()), "2-D points"),
    ],
)
def test_table_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.table_figure(**kwargs)


def test_stopping_figure_marks_where_the_speed_vanishes():
    fig = pictures.stopping_figure()
    path, speed, table = fig.axes
    star = path.lines[2].get_xydata()[0]
    assert np.allclose(star, [0.0, 0.0], atol=1e-4)  # the cusp is at the origin
    u, v = speed.lines[0].get_xydata().T
    assert u[np.argmin(v)] == pytest.approx(0.4, abs=1e-3)
    entries = table.lines[1].get_ydata()
    assert entries[0] == 0.0 and entries[-1] == 1.0 and np.all(np.diff(entries) >= 0)


def test_stopping_figure_rejects_bad_input():
    with pytest.raises(ValueError, match="entries must be between 2"):
        pictures.stopping_figure(entries=1)
    with pytest.raises(ValueError, match="2-D points"):
        pictures.stopping_figure(Helix())


@pytest.mark.parametrize("n", [1, 3, 5, 10])
def test_gauss_figure_bars_tile_the_interval_and_add_up_to_scipy_fixed_quad(n):
    def f(u):
        return 1.0 + np.sin(3 * u) ** 2

    fig = pictures.gauss_figure(f, 0.5, 2.0, n)
    ax = fig.axes[0]
    bars = ax.patches
    assert len(bars) == n
    lefts = np.array([p.get_x() for p in bars])
    widths = np.array([p.get_width() for p in bars])
    heights = np.array([p.get_height() for p in bars])
    assert lefts[0] == pytest.approx(0.5) and lefts[-1] + widths[-1] == pytest.approx(2.0)
    assert np.allclose(lefts[1:], lefts[:-1] + widths[:-1])
    assert np.sum(widths * heights) == pytest.approx(fixed_quad(f, 0.5, 2.0, n=n)[0], rel=1e-12)
    nodes = ax.lines[1].get_xdata()
    assert np.all((nodes > lefts) & (nodes < lefts + widths))  # each node inside its own bar


@pytest.mark.parametrize(
    ("args", "match"),
    [
        ((42, 0.0, 1.0), "f must be a callable"),
        ((np.sin, 1.0, 1.0), "a must be less than b"),
        ((np.sin, 0.0, 1.0, 0), "n must be between 1 and 100"),
        ((lambda u: 1.0, 0.0, 1.0), "f must be vectorized"),
        ((lambda u: np.log(u - 0.5), 0.0, 1.0), "f\\(u\\) must be finite"),
    ],
)
def test_gauss_figure_rejects_bad_input(args, match):
    with np.errstate(invalid="ignore", divide="ignore"), pytest.raises(ValueError, match=match):
        pictures.gauss_figure(*args)


def test_adaptive_figure_draws_the_accepted_intervals():
    cusp = pictures.cusp_cubic()
    fig = pictures.adaptive_figure(cusp, tol=1e-6)
    left, right = fig.axes

    def speed(u):
        return arclength.speed(cusp, u)

    result = arclength.adaptive_gauss(speed, 0.0, 1.0, tol=1e-6)
    edges = np.concatenate([seg[:, 0] for seg in left.collections[0].get_segments()])
    assert np.allclose(np.unique(edges), result.intervals)
    assert f"{result.evaluations} evaluations" in left.get_title()
    assert np.allclose(right.lines[1].get_xydata(), cusp(result.intervals))
    # the intervals crowd around the cusp
    widths = np.diff(result.intervals)
    assert abs(result.intervals[np.argmin(widths)] - 0.4) < 0.01


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(tol=0.0), "tol must be a positive"),
        (dict(tol=np.nan), "tol must be finite"),
        (dict(min_depth=9), "min_depth must be between 0 and 8"),
        (dict(curve=object()), "curve must be a curve"),
    ],
)
def test_adaptive_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.adaptive_figure(**kwargs)


def test_convergence_figure_has_one_log_log_axes_per_curve_with_three_methods():
    fig = pictures.convergence_figure({"line": curves.Polyline([[0.0, 0.0], [1.0, 2.0]])})
    (ax,) = fig.axes
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert [line.get_label() for line in ax.lines] == ["table", "fixed Gauss", "adaptive Gauss"]
    # a straight line has constant speed: every method is exact up to rounding
    assert all(np.all(line.get_ydata() < 1e-12) for line in ax.lines)
    assert len(pictures.convergence_figure().axes) == 2


@pytest.mark.parametrize("named", [{}, [pictures.lecture_cubic()]])
def test_convergence_figure_rejects_bad_input(named):
    with pytest.raises(ValueError, match="named_curves must be a non-empty dict"):
        pictures.convergence_figure(named)


# --------------------------------------------------------------------------------------------
# Explorers
# --------------------------------------------------------------------------------------------

EXPLORERS = {
    "table_explorer": (pictures.table_explorer, ["entries", "u", "s"]),
    "tolerance_explorer": (pictures.tolerance_explorer, ["log10 tol", "min depth"]),
    "inverse_explorer": (pictures.inverse_explorer, ["s / L", "entries"]),
    "gauss_explorer": (pictures.gauss_explorer, ["nodes"]),
}


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_is_an_interactive_panel_with_its_sliders(name):
    make, descriptions = EXPLORERS[name]
    check_panel(make(), descriptions)


@pytest.mark.parametrize("name", EXPLORERS)
def test_live_explorer_updated_in_place_draws_what_a_fresh_static_figure_draws(name, monkeypatch):
    pytest.importorskip("ipympl")
    check_live_matches_static(EXPLORERS[name][0], monkeypatch)


@pytest.mark.parametrize("name", EXPLORERS)
def test_every_slider_of_an_explorer_changes_the_picture(name):
    check_every_control_changes_the_picture(EXPLORERS[name][0]())


@pytest.mark.parametrize("name", EXPLORERS)
def test_moving_the_first_slider_by_one_step_redraws_a_different_picture(name):
    check_first_slider_redraws(EXPLORERS[name][0](), one_step=True)


def test_table_explorer_uses_the_slider_values():
    panel = pictures.table_explorer()
    draw(panel, entries=7, u=0.2, s=0.9)
    left, right = plt.gcf().axes
    assert len(left.lines[1].get_xdata()) == 7
    assert right.lines[3].get_xdata()[0] == pytest.approx(0.2)
    assert right.lines[5].get_ydata()[0] == pytest.approx(0.9)


def test_inverse_explorer_finds_the_root_found_by_brentq():
    panel = pictures.inverse_explorer()
    draw(panel, fraction=0.3, entries=3)
    ax = plt.gcf().axes[0]
    total = scipy_length(pictures.CUBIC)
    root = brentq(lambda u: scipy_length(pictures.CUBIC, 0.0, u) - 0.3 * total, 0, 1, xtol=1e-14)
    answer = ax.lines[-1].get_xydata()[0]
    assert np.allclose(answer, [root, 0.3 * total], atol=1e-8)


def test_tolerance_explorer_draws_more_intervals_for_a_smaller_tolerance():
    panel = pictures.tolerance_explorer()
    counts = []
    for exponent in (-2.0, -8.0):
        draw(panel, exponent=exponent, depth=0)
        counts.append(len(plt.gcf().axes[0].collections[0].get_segments()))
    assert counts[1] > counts[0]


@pytest.mark.parametrize(
    "make", [pictures.table_explorer, pictures.tolerance_explorer, pictures.inverse_explorer]
)
def test_explorers_reject_bad_input_before_showing_anything(make):
    with pytest.raises(ValueError, match="2-D points"):
        make(Helix())
    with pytest.raises(ValueError, match="curve must be a curve"):
        make("not a curve")


# --------------------------------------------------------------------------------------------
# The side-by-side animation
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("steps", [2, 5])
def test_motion_animation_has_one_frame_per_step(steps):
    html = pictures.motion_animation(pictures.lecture_cubic(), samples=50, steps=steps)
    text = html.data
    assert re.search(rf"new Array\({steps + 1}\)", text)
    assert text.count("data:image/png;base64") == steps + 1
    assert plt.get_fignums() == [], "the animation's figure is closed"


def test_motion_animation_frames_differ():
    html = pictures.motion_animation(samples=100, steps=3).data
    frames = [
        m.replace("\\\n", "").replace("\n", "")
        for m in re.findall(r"data:image/png;base64,(.*?)\"", html, flags=re.S)
    ]
    assert len(frames) == 4 and len(set(frames)) == 4


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(steps=1), "steps must be between 2 and 59"),
        (dict(steps=60), "steps must be between 2 and 59"),
        (dict(steps=2.0), "steps must be an integer"),
        (dict(samples=10, steps=20), "samples must be between 21"),
        (dict(interval=0), "interval must be at least 1"),
        (dict(curve=Helix()), "2-D points"),
    ],
)
def test_motion_animation_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.motion_animation(**kwargs)
