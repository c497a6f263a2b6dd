"""Lesson 5's pictures: every figure, explorer and animation of motionlib.viz.easing.

Figures are checked for what they draw (axes, lines and their data), explorers for their
sliders and for a redraw that changes the picture whenever any slider moves, the animation for
its frame count, and every function for the ValueError it gives on bad input. The pieces of
mathematics that live here (the eased positions P(u(L s(t))), the position-time fit and the
naive fit it is compared with, the velocity-curve example) are checked against scipy and
against closed forms.
"""

import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from _livetools import live_session
from _viztools import (
    check_every_control_changes_the_picture,
    check_first_slider_redraws,
    check_live_matches_static,
    check_panel,
)
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.interpolate import CubicHermiteSpline

from motionlib import curves, easing
from motionlib.viz import easing as pictures


def path_length(curve, u0, u1):
    """Arc length by scipy's adaptive quadrature of the speed (independent of motionlib)."""
    return quad(lambda u: np.linalg.norm(curve.derivative(u)), u0, u1, limit=200)[0]


# --------------------------------------------------------------------------------------------
# Sampling and the profile figure
# --------------------------------------------------------------------------------------------


def test_profile_uses_the_ease_s_own_derivatives():
    t = np.linspace(0, 1, 11)
    ease = easing.ConstantAcceleration(0.2, 0.6)
    distance, velocity, acceleration = pictures.profile(ease, t)
    assert np.allclose(distance, ease(t))
    assert np.allclose(velocity, ease.velocity(t))
    assert np.allclose(acceleration, ease.acceleration(t))


def test_profile_differentiates_a_plain_function_numerically():
    t = np.linspace(0, 1, 2001)
    distance, velocity, acceleration = pictures.profile(lambda t: (1 - np.cos(np.pi * t)) / 2, t)
    assert np.allclose(distance, (1 - np.cos(np.pi * t)) / 2)
    assert np.allclose(velocity, np.pi / 2 * np.sin(np.pi * t), atol=1e-3)
    inner = slice(2, -2)  # one-sided differences at the ends are less accurate
    assert np.allclose(acceleration[inner], np.pi**2 / 2 * np.cos(np.pi * t[inner]), atol=1e-2)


def test_profile_rejects_bad_times():
    with pytest.raises(ValueError, match="at least 3 times"):
        pictures.profile(easing.Sine(), [0.0, 1.0])
    with pytest.raises(ValueError, match=r"t must lie in the domain \[0, 1\]"):
        pictures.profile(easing.Sine(), [0.0, 0.5, 2.0])


@pytest.mark.parametrize(
    ("ease", "match"),
    [
        (lambda t: t[:-1], r"ease\(t\) must give one value per time"),
        (lambda t: np.full_like(t, np.nan), "finite"),
        (lambda t: 0.5, r"ease\(t\) must give one value per time"),
    ],
)
def test_profile_rejects_a_function_that_does_not_give_one_distance_per_time(ease, match):
    with pytest.raises(ValueError, match=match):
        pictures.profile(ease, np.linspace(0, 1, 5))


@pytest.mark.parametrize(
    "panels",
    [("distance", "velocity"), ("distance", "velocity", "acceleration"), ("acceleration",)],
)
def test_profile_figure_draws_each_ease_the_reference_and_the_marks(panels):
    eases = {"sine": easing.Sine(), "cubic": easing.Cubic(0.5, 0.5)}
    fig = pictures.profile_figure(eases, panels=panels, marks=(0.3, 0.7))
    assert len(fig.axes) == len(panels)
    sine = eases["sine"]
    for panel, ax in zip(panels, fig.axes, strict=True):
        assert ax.get_title() == pictures.PANELS[panel]
        assert len(ax.lines) == 2 + 1 + 2  # eases, reference, marks
        t = ax.lines[0].get_xdata()
        of = {"distance": sine, "velocity": sine.velocity, "acceleration": sine.acceleration}
        assert np.allclose(ax.lines[0].get_ydata(), of[panel](t))
        constant = {"distance": t, "velocity": 1.0, "acceleration": 0.0}[panel]
        assert np.allclose(ax.lines[2].get_ydata(), constant)
        assert [line.get_xdata()[0] for line in ax.lines[3:]] == [0.3, 0.7]
    labels = [text.get_text() for text in fig.axes[0].get_legend().get_texts()]
    assert labels == ["sine", "cubic", "constant speed"]


def test_profile_figure_limits_hold_every_line():
    eases = {"sine": easing.Sine(), "parabolic": easing.ConstantAcceleration(0.1, 0.9)}
    fig = pictures.profile_figure(eases, panels=("distance", "velocity", "acceleration"))
    for ax in fig.axes:
        low, high = ax.get_ylim()
        for line in ax.lines[:2]:
            y = line.get_ydata()
            assert low <= y.min() and y.max() <= high, ax.get_title()


def test_profile_figure_without_reference_or_marks():
    fig = pictures.profile_figure({"linear": easing.Linear()}, reference=False, title="one")
    assert [len(ax.lines) for ax in fig.axes] == [1, 1]
    assert fig.texts[0].get_text() == "one"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(eases={}), "eases must be a non-empty dict"),
        (dict(eases=[easing.Sine()]), "eases must be a non-empty dict"),
        (dict(eases={"x": 3.0}), r"eases\['x'\] must be callable"),
        (dict(eases={"x": lambda t: t[::2]}), r"eases\['x'\]\(t\) must give one value"),
        (dict(eases={"x": easing.Sine()}, marks=[0.2, np.nan]), "marks must be finite"),
        (dict(eases={"x": easing.Sine()}, panels="distance"), "panels must be a non-empty list"),
        (dict(eases={"x": easing.Sine()}, panels=()), "panels must be a non-empty list"),
        (dict(eases={"x": easing.Sine()}, panels=["speed"]), "panels must be a non-empty list"),
    ],
)
def test_profile_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.profile_figure(**kwargs)


def test_standard_eases_are_normalized_and_never_go_back():
    t = np.linspace(0, 1, 2001)
    eases = pictures.standard_eases(0.1, 0.9, 0.25, 0.5)
    assert list(eases) == [
        "linear",
        "sine",
        "sinusoidal pieces",
        "constant acceleration",
        "cubic 3t² - 2t³",
    ]
    for ease in eases.values():
        assert ease(0.0) == pytest.approx(0.0, abs=1e-15)
        assert ease(1.0) == pytest.approx(1.0)
        assert np.all(np.diff(ease(t)) >= -1e-15)


# --------------------------------------------------------------------------------------------
# The rules figure
# --------------------------------------------------------------------------------------------


def test_rule_examples_break_exactly_the_rules_they_are_named_after():
    t = np.linspace(0, 1, 20001)
    (_, good, _), (_, backs, _), (_, jumps, jump_at) = pictures.RULE_EXAMPLES
    for s in (good, backs, jumps):
        assert s(0.0) == pytest.approx(0.0, abs=1e-15) and s(1.0) == pytest.approx(1.0)
    # the one that backs up is the cubic Hermite ease with end velocities 4 and 4
    v0 = v1 = 4.0
    closed = (v0 + v1 - 2) * t**3 + (3 - 2 * v0 - v1) * t**2 + v0 * t
    assert np.allclose(backs(t), closed)
    assert np.min(np.diff(backs(t))) < 0
    assert np.all(np.diff(good(t)) >= 0) and np.max(np.diff(good(t))) < 1e-3
    steps = np.diff(jumps(t))
    assert np.all(steps >= 0) and steps.max() == pytest.approx(0.4, abs=1e-3)
    assert t[np.argmax(steps) + 1] == pytest.approx(jump_at, abs=1e-4)


@pytest.mark.parametrize("steps", [2, 10])
def test_rules_figure_puts_the_object_where_each_function_says(steps):
    fig = pictures.rules_figure(steps)
    assert len(fig.axes) == 6
    times = np.linspace(0, 1, steps + 1)
    for column, (_, s, jump) in enumerate(pictures.RULE_EXAMPLES):
        top, bottom = fig.axes[column], fig.axes[3 + column]
        assert len(top.lines) == (2 if jump is None else 3)  # curve (in pieces) and samples
        assert np.allclose(top.lines[-1].get_ydata(), s(times))
        offsets = bottom.collections[0].get_offsets()
        assert np.allclose(offsets[:, 0], s(times)) and np.allclose(offsets[:, 1], times)


@pytest.mark.parametrize(("steps", "match"), [(1, "between 2 and 40"), (2.5, "integer")])
def test_rules_figure_rejects_bad_steps(steps, match):
    with pytest.raises(ValueError, match=match):
        pictures.rules_figure(steps)


# --------------------------------------------------------------------------------------------
# Eased positions and the animation
# --------------------------------------------------------------------------------------------


@settings(max_examples=30, deadline=None)
@given(
    st.floats(0.0, 0.5),
    st.floats(0.5, 1.0),
    st.lists(st.floats(0.0, 1.0), min_size=1, max_size=8),
)
def test_eased_positions_on_a_segment_are_the_start_plus_length_times_s(t1, t2, times):
    start, end = np.array([1.0, -2.0]), np.array([4.0, 2.0])  # length 5
    segment = curves.Polyline([start, end])
    ease = easing.ConstantAcceleration(t1, t2)
    t = np.array(times)
    expected = start + ease(t)[:, None] * (end - start)
    assert np.allclose(pictures.eased_positions(segment, ease, t), expected, atol=1e-9)


def test_eased_positions_are_at_distance_l_s_t_along_a_curve():
    path = curves.CatmullRom(pictures.PATH_KEYS)
    ease = easing.SinusoidalPieces(0.25, 0.6)
    t = np.array([0.0, 0.1, 0.37, 0.5, 0.81, 1.0])
    positions = pictures.eased_positions(path, ease, t)
    total = path_length(path, *path.domain)
    # where on the path each position is: the parameter of the nearest of many samples
    u = np.linspace(*path.domain, 20001)
    nearest = u[np.argmin(np.linalg.norm(path(u)[None] - positions[:, None], axis=2), axis=1)]
    travelled = np.array([path_length(path, 0.0, v) for v in nearest])
    assert np.allclose(travelled, total * ease(t), atol=2e-3)


def test_eased_positions_shapes_and_constant_speed_default():
    segment = curves.Polyline([[0.0, 0.0, 0.0], [0.0, 0.0, 2.0]])
    point = pictures.eased_positions(segment, None, 0.25)
    assert point.shape == (3,) and np.allclose(point, [0, 0, 0.5])
    assert pictures.eased_positions(segment, easing.Sine(), [0.5]).shape == (1, 3)


@pytest.mark.parametrize(
    ("ease", "t", "match"),
    [
        (easing.Sine(), [0.5, 1.5], r"t must lie in the domain \[0, 1\]"),
        ("fast", [0.5], "ease must be a distance-time function"),
        (lambda t: t[:1], [0.2, 0.4], r"ease\(t\) must give one value per time"),
        (lambda t: 2 * t, [0.2, 0.6], r"distances in \[0, 1\] \(normalized\); got 1.2 at t = 0.6"),
    ],
)
def test_eased_positions_rejects_bad_input(ease, t, match):
    with pytest.raises(ValueError, match=match):
        pictures.eased_positions(curves.Polyline([[0.0, 0.0], [1.0, 0.0]]), ease, t)


@pytest.mark.parametrize("frames", [2, 7])
def test_eased_ball_animation_has_the_frames_asked_for(frames):
    html = pictures.eased_ball_animation(frames=frames, ease=easing.Sine())
    assert re.search(rf"new Array\({frames}\)", html.data)
    assert html.data.count("data:image/png;base64") == frames
    assert plt.get_fignums() == [], "the animation's figure is closed"


def test_eased_ball_animation_accepts_a_user_s_own_curve():
    class Circle:
        domain = (0.0, 2 * np.pi)

        def __call__(self, u):
            u = np.asarray(u, dtype=float)
            return np.stack([np.cos(u), np.sin(u)], axis=-1)

        def derivative(self, u, order=1):
            u = np.asarray(u, dtype=float)
            turned = u + order * np.pi / 2
            return np.stack([np.cos(turned), np.sin(turned)], axis=-1)

    html = pictures.eased_ball_animation(Circle(), frames=3)
    assert html.data.count("data:image/png;base64") == 3


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(frames=1), "between 2 and 60"),
        (dict(frames=61), "between 2 and 60"),
        (dict(frames=3.0), "frames must be an integer"),
        (dict(frames=True), "frames must be an integer"),
        (dict(interval=0), "interval must be at least 1"),
        (dict(ease=0.5), "ease must be a distance-time function"),
        (dict(curve=curves.Polyline([[0, 0, 0], [1, 1, 1]])), "2-D points"),
        (dict(curve=np.zeros((3, 2))), "curve must be a curve"),
    ],
)
def test_eased_ball_animation_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.eased_ball_animation(**kwargs)


# --------------------------------------------------------------------------------------------
# The velocity-curve example
# --------------------------------------------------------------------------------------------


def test_velocity_figure_scales_the_drawn_velocity_to_unit_distance():
    times, drawn = pictures.VELOCITY_TIMES, pictures.VELOCITY_KEYS
    fig = pictures.velocity_figure()
    left, right = fig.axes
    assert np.allclose(left.lines[0].get_ydata(), drawn)
    area = quad(lambda x: np.interp(x, times, drawn), 0, 1, points=times[1:-1])[0]
    t = left.lines[1].get_xdata()
    assert np.allclose(left.lines[1].get_ydata(), np.interp(t, times, drawn) / area)
    s_half = quad(lambda x: np.interp(x, times, drawn), 0, 0.5, points=[0.2])[0] / area
    assert right.lines[1].get_ydata()[0] == pytest.approx(s_half)
    assert np.allclose(right.lines[0].get_ydata()[[0, -1]], [0, 1])


@pytest.mark.parametrize(
    ("times", "velocities", "match"),
    [
        ([0.0, 0.5, 2.0], [0.0, 1.0, 0.0], "times must run from 0 to 1"),
        ([0.0, 0.5, 1.0], [0.0, -1.0, 0.0], "velocities must be non-negative"),
        ([0.0, 1.0], [0.0, 0.0], "must not all be zero"),
        ([0.0, 0.5, 1.0], [0.0, 1.0], "one value per time"),
    ],
)
def test_velocity_figure_rejects_bad_keys(times, velocities, match):
    with pytest.raises(ValueError, match=match):
        pictures.velocity_figure(times, velocities)


def test_raising_the_late_velocity_slows_the_early_motion():
    halfway = []
    for late in (0.5, 1.0, 2.0, 3.0):
        keys = pictures.VELOCITY_KEYS.copy()
        keys[3] = late
        halfway.append(easing.FromVelocity(pictures.VELOCITY_TIMES, keys)(0.5))
    assert np.all(np.diff(halfway) < 0)


# --------------------------------------------------------------------------------------------
# Curve fitting to position-time pairs
# --------------------------------------------------------------------------------------------


def test_position_time_fit_pins_the_arc_length_of_each_key_to_its_frame():
    path, arc, fit = pictures.position_time_fit()
    assert np.array_equal(fit.times, pictures.POSITION_FRAMES)
    expected = [path_length(path, 0.0, float(i)) for i in range(len(pictures.POSITION_KEYS))]
    assert np.allclose(fit.distances, expected, rtol=1e-8)
    assert np.allclose(path(np.arange(4.0)), pictures.POSITION_KEYS)
    positions = path(arc.parameter(fit.position(fit.times)))
    assert np.allclose(positions, pictures.POSITION_KEYS, atol=1e-8)
    frames = np.linspace(0, 60, 3001)
    assert np.all(fit.position(frames, 1) >= 0)


@pytest.mark.parametrize(
    ("points", "frames", "match"),
    [
        ([[0, 0], [1, 1]], [0, 1], "at least 3"),
        ([[0, 0], [1, 1], [2, 0]], [0, 1], "one frame per point"),
        ([[0, 0], [1, 1], [2, 0]], [0, 2, 1], "strictly increasing"),
        ([[0, 0, 0], [1, 1, 1], [2, 0, 0]], [0, 1, 2], "dimension"),
    ],
)
def test_position_time_fit_rejects_bad_keys(points, frames, match):
    with pytest.raises(ValueError, match=match):
        pictures.position_time_fit(points, frames)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 7), st.integers(0, 10_000))
def test_naive_fit_is_the_hermite_spline_with_centred_tangents(count, seed):
    rng = np.random.default_rng(seed)
    T = np.cumsum(rng.uniform(0.5, 3.0, count))
    D = np.cumsum(rng.uniform(0.0, 2.0, count))
    tangents = np.gradient(D, T, edge_order=1)
    # numpy's gradient is not centred over uneven steps; build the centred one by hand
    tangents[1:-1] = (D[2:] - D[:-2]) / (T[2:] - T[:-2])
    oracle = CubicHermiteSpline(T, D, tangents)
    x = np.linspace(T[0], T[-1], 200)
    assert np.allclose(pictures.naive_fit(T, D)(x)[:, 0], oracle(x))


def test_naive_fit_backs_up_on_the_lesson_s_keys_where_the_monotone_fit_does_not():
    _, _, fit = pictures.position_time_fit()
    naive = pictures.naive_fit(fit.times, fit.distances)
    frames = np.linspace(0, 60, 6001)
    assert naive.derivative(frames)[:, 0].min() < 0
    assert fit.position(frames, 1).min() > 0


@pytest.mark.parametrize(
    ("frames", "distances"), [([0, 1, 2], [0, 1]), ([[0, 1]], [[0, 1]]), ([0], [0])]
)
def test_naive_fit_rejects_mismatched_keys(frames, distances):
    with pytest.raises(ValueError, match="frames and distances must be 1-D arrays"):
        pictures.naive_fit(frames, distances)


def test_position_time_figure_draws_path_keys_and_both_fits():
    fig = pictures.position_time_figure()
    left, right = fig.axes
    assert len(left.lines) == 3  # path, every 2nd frame, keys
    assert np.allclose(left.lines[2].get_xydata(), pictures.POSITION_KEYS)
    assert len(left.lines[1].get_xydata()) == 31  # frames 0, 2, ..., 60
    assert len(right.lines) == 3  # naive fit, monotone fit, keys
    assert [t.get_text() for t in left.texts] == ["A (0)", "B (10)", "C (35)", "D (60)"]


# --------------------------------------------------------------------------------------------
# Explorers
# --------------------------------------------------------------------------------------------

EXPLORERS = {
    "cubic_explorer": (pictures.cubic_explorer, ["v0", "v1"]),
    "sinusoidal_pieces_explorer": (pictures.sinusoidal_pieces_explorer, ["k1", "k2"]),
    "constant_acceleration_explorer": (pictures.constant_acceleration_explorer, ["t1", "t2"]),
    "ease_explorer": (pictures.ease_explorer, ["k1", "k2", "t1", "t2"]),
    "velocity_explorer": (pictures.velocity_explorer, ["v(0.8)"]),
    "position_time_explorer": (pictures.position_time_explorer, ["frame of C"]),
}


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_is_an_interactive_panel_with_its_sliders(name):
    make, descriptions = EXPLORERS[name]
    check_panel(make(), descriptions)


#: The walk's steps jump far (to a slider's ends and back): the acceleration's limits of these
#: change at most of them, so that axes is drawn anew and the rest blitted. Single key steps
#: mostly blit (test_two_times_explorers_blit_most_single_key_steps_...).
REDRAWN = {"constant_acceleration_explorer": "axes", "sinusoidal_pieces_explorer": "axes"}


@pytest.mark.parametrize("name", EXPLORERS)
def test_live_explorer_updated_in_place_draws_what_a_fresh_static_figure_draws(name, monkeypatch):
    pytest.importorskip("ipympl")
    check_live_matches_static(EXPLORERS[name][0], monkeypatch, often=REDRAWN.get(name, "blit"))


@pytest.fixture
def live(monkeypatch):
    yield from live_session(monkeypatch)


TWO_TIMES = (pictures.constant_acceleration_explorer, pictures.sinusoidal_pieces_explorer)


def check_acceleration_limits(fig, where):
    """The acceleration axes holds every value of the ease's acceleration; its limits are -b
    and b, with b the first of 1, 2 or 5 times a power of ten at or above 1.1 times the largest
    magnitude."""
    acceleration = fig.axes[2]
    label = fig.axes[0].lines[0].get_label()  # the ease's own line, on each panel
    (ease,) = (line for line in acceleration.lines if line.get_label() == label)
    largest = 1.1 * np.max(np.abs(ease.get_ydata()))
    low, high = acceleration.get_ylim()
    assert low == -high and largest <= high * (1 + 1e-12), (where, low, high, largest)
    mantissa = round(high / 10 ** np.floor(np.log10(high)), 9)
    assert mantissa in (1, 2, 5), (where, high)
    below = high * {1: 0.5, 2: 0.5, 5: 0.4}[mantissa]  # the level under it
    assert below < largest, (where, high, largest)


def single_key_steps(panel, check=None) -> list[str]:
    """Each slider of the panel one step at a time up, down past its start and back (as arrow
    keys move it), ``check()`` after each step; how each picture was made."""
    kinds = []
    for control in panel.kwargs_widgets:
        start = control.value
        for k in [*range(1, 4), *range(2, -4, -1), *range(-2, 1)]:
            control.value = min(max(start + k * control.step, control.min), control.max)
            kinds.append(panel.figure.canvas.last_draw)
            if check is not None:
                check()
    return kinds


@pytest.mark.parametrize("make", TWO_TIMES)
def test_two_times_explorers_blit_most_single_key_steps_in_symmetric_stepped_limits(live, make):
    """A key press moves a slider by one step: the acceleration's limits (symmetric, in half-
    decade steps) mostly stay, so most steps are blitted (when the limits followed every value,
    every step drew that axes anew); then both sliders to the ends of their ranges."""
    panel = make()
    fig = panel.figure
    kinds = single_key_steps(panel, lambda: check_acceleration_limits(fig, panel.kwargs))
    assert kinds.count("blit") >= 2 * len(kinds) // 3, kinds
    first, second = panel.kwargs_widgets
    for a in (first.min + first.step, first.max):
        for b in (second.min + second.step, second.max):
            first.value, second.value = a, b
            check_acceleration_limits(fig, panel.kwargs)


@pytest.mark.parametrize("make", TWO_TIMES)
def test_two_times_explorers_blit_no_axis_when_only_the_acceleration_limits_moved(live, make):
    """A step that moves the acceleration's limits draws that axes anew, axis and tick labels
    with it: its axis need not join the front, which every later blit paints (an axis with
    its tick labels was a third of each blit). Nor does a step that sets the same limits again
    mark the axis changed."""
    from matplotlib.axis import Axis

    panel = make()
    fig = panel.figure
    kinds = single_key_steps(panel)
    assert "axes" in kinds and "blit" in kinds, kinds
    axes_of = {id(axis): ax for ax in fig.axes for axis in ax._axis_map.values()}
    in_front = [axes_of[key] for key in fig.canvas._front if key in axes_of]
    assert in_front == [], f"{len(in_front)} axis painted in every blit"
    assert all(not isinstance(a, Axis) for ax in fig.axes for a in ax.get_children()
               if id(a) in fig.canvas._front)  # fmt: skip


@pytest.mark.parametrize(
    "value, bound",
    [(0.0, 1.0), (-3.0, 1.0), (1e-3, 1e-3), (0.0011, 2e-3), (1.0, 1.0), (1.5, 2.0), (2.0, 2.0),
     (2.0000000000000004, 2.0), (2.01, 5.0), (4.99, 5.0), (5.0, 5.0), (5.1, 10.0), (9.9, 10.0),
     (10.0, 10.0), (12.0, 20.0), (37.0, 50.0), (3.1e7, 5e7)],
)  # fmt: skip
def test_nice_bound_is_the_first_1_2_5_level_at_or_above(value, bound):
    assert pictures._nice_bound(value) == pytest.approx(bound, rel=1e-12)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_nice_bound_refuses_what_has_no_level(value):
    with pytest.raises(ValueError, match="finite value"):
        pictures._nice_bound(value)


@pytest.mark.parametrize("name", EXPLORERS)
def test_every_slider_of_an_explorer_changes_the_picture(name):
    check_every_control_changes_the_picture(EXPLORERS[name][0](), fraction=0.15)


@pytest.mark.parametrize("name", EXPLORERS)
def test_moving_the_first_slider_redraws(name):
    check_first_slider_redraws(EXPLORERS[name][0]())


def test_the_first_slider_of_the_lesson_s_first_explorer_moves_three_steps_and_a_drag():
    # The browser test presses ArrowRight three times, then drags 30 % of the slider's width.
    first = pictures.sinusoidal_pieces_explorer().kwargs_widgets[0]
    assert first.value + 3 * first.step < first.max
    assert first.value + 3 * first.step + 0.3 * (first.max - first.min) <= first.max + 1e-12


@pytest.mark.parametrize(
    ("make", "changes", "title"),
    [
        (pictures.sinusoidal_pieces_explorer, dict(k1=0.8, k2=0.2), "k1 = 0.80, k2 = 0.80"),
        (pictures.constant_acceleration_explorer, dict(t1=0.9, t2=0.1), "t1 = 0.90, t2 = 0.90"),
    ],
)
def test_explorers_raise_the_second_time_to_the_first_when_they_cross(make, changes, title):
    panel = make()
    plt.close("all")
    panel.f(**changes)
    assert title in plt.gcf().texts[0].get_text()


def test_constant_acceleration_explorer_marks_v0():
    panel = pictures.constant_acceleration_explorer()
    plt.close("all")
    panel.f(t1=0.2, t2=0.6)
    velocity = plt.gcf().axes[1]
    assert velocity.lines[-1].get_ydata()[0] == pytest.approx(2 / (1 + 0.6 - 0.2))


def test_sinusoidal_pieces_explorer_marks_one_over_f():
    panel = pictures.sinusoidal_pieces_explorer()
    plt.close("all")
    panel.f(k1=0.1, k2=0.5)
    f = 0.1 * 2 / np.pi + 0.5 - 0.1 + 0.5 * 2 / np.pi
    assert plt.gcf().axes[1].lines[-1].get_ydata()[0] == pytest.approx(1 / f)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: pictures.sinusoidal_pieces_explorer(k1=0.8, k2=0.2), "k1 must not exceed k2"),
        (lambda: pictures.sinusoidal_pieces_explorer(k1=-0.1), "k1 must be at least 0"),
        (lambda: pictures.constant_acceleration_explorer(t2=1.5), "t2 must be at most 1"),
        (lambda: pictures.ease_explorer(t1=0.9, t2=0.2), "t1 must not exceed t2"),
        (lambda: pictures.velocity_explorer(late=-1.0), "late must be at least 0"),
        (
            lambda: pictures.position_time_explorer([[0, 0], [1, 1], [2, 0]], [0, 5, 9]),
            "at least 4 keys",
        ),
        (
            lambda: pictures.position_time_explorer(
                [[0, 0], [1, 1], [2, 0], [3, 1]], [0, 5, 5.5, 6]
            ),
            "at least 2 apart",
        ),
    ],
)
def test_explorers_reject_bad_input_before_showing_anything(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --------------------------------------------------------------------------------------------
# The slide's nearest-entry lookup against the accurate inverse (Lesson 5, section 7)
# --------------------------------------------------------------------------------------------


def test_nearest_entry_parameters_pick_the_entry_nearest_each_distance():
    from motionlib import arclength

    path = curves.CatmullRom(pictures.PATH_KEYS)
    table = arclength.ArcLengthTable(path, samples=200, normalized=True)
    s = np.random.default_rng(7).uniform(0, 1, 300)
    brute = table.u[np.abs(table.s[None, :] - s[:, None]).argmin(axis=1)]  # written out here
    np.testing.assert_array_equal(pictures.nearest_entry_parameters(table, s), brute)
    np.testing.assert_array_equal(
        pictures.nearest_entry_parameters(table, [0.0, 1.0]), table.u[[0, -1]]
    )
    with pytest.raises(ValueError, match="table must be an arclength"):
        pictures.nearest_entry_parameters(path, s)
    with pytest.raises(ValueError, match="s"):
        pictures.nearest_entry_parameters(table, [0.5, np.nan])


def test_lookup_comparison_figure_draws_both_ways_and_the_half_spacing_bound():
    from motionlib import arclength

    path = curves.CatmullRom(pictures.PATH_KEYS)
    ease = easing.ConstantAcceleration(0.4, 0.7)
    fig = pictures.lookup_comparison_figure(path, ease, samples=50, frames=11)
    per_frame, error = fig.axes
    arc = arclength.ArcLength(path)
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(per_frame.lines[0].get_ydata(), np.diff(arc.length * ease(t)))
    table = arclength.ArcLengthTable(path, samples=50, normalized=True)
    slide = arc.arc_length(pictures.nearest_entry_parameters(table, ease(t)))
    np.testing.assert_allclose(per_frame.lines[1].get_ydata(), np.diff(slide))
    np.testing.assert_allclose(error.lines[0].get_ydata(), slide - arc.length * ease(t))
    bound = abs(error.lines[1].get_ydata()[0])
    assert bound == pytest.approx(arc.length * np.diff(table.s).max() / 2)
    # the slide's error stays within half the widest spacing plus the table's chord error
    chords = np.abs(arc.length * table.s - arc.arc_length(table.u)).max()
    assert np.abs(error.lines[0].get_ydata()).max() <= bound + chords + 1e-9
    for ax in fig.axes:
        assert ax.get_xlabel() and ax.get_ylabel() and ax.get_title() and ax.get_legend()
    with pytest.raises(ValueError, match="samples"):
        pictures.lookup_comparison_figure(samples=1)
