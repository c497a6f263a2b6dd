"""Distance-time functions: closed forms, properties every ease must have, the lecture's C code,
and scipy oracles (quad for areas under velocity curves, PchipInterpolator for the fit)."""

import warnings

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.interpolate import PchipInterpolator

from motionlib import easing

SETTINGS = settings(max_examples=100, deadline=None)
T = np.linspace(0, 1, 2001)


def eases():
    """Every kind of ease, with ordinary and degenerate parameters."""
    yield easing.Linear()
    yield easing.Sine()
    for k1, k2 in [(0.3, 0.7), (0.0, 0.5), (0.5, 1.0), (0.0, 1.0), (0.4, 0.4), (0, 0), (1, 1)]:
        yield easing.SinusoidalPieces(k1, k2)
    for t1, t2 in [(0.4, 0.7), (0.0, 0.6), (0.2, 1.0), (0.0, 1.0), (0.5, 0.5), (0, 0), (1, 1)]:
        yield easing.ConstantAcceleration(t1, t2)
    for v0, v1 in [(0, 0), (1, 1), (0.5, 2.0), (3.0, 0.0)]:
        yield easing.Cubic(v0, v1)
    yield easing.FromVelocity([0, 10, 20, 45, 60], [0, 4, 4, 1, 0])
    yield easing.FromVelocity([0, 1], [2, 2])
    yield easing.DistanceTime([0, 10, 35, 60], [0, 2.0, 7.5, 9.0])
    yield easing.DistanceTime([0, 1, 2, 3], [0, 1, 1, 3])  # rests between the middle keys


EASES = list(eases())
IDS = [repr(e) for e in EASES]


def joins(e):
    """Times where the ease is pieced together (velocity and acceleration may change there)."""
    if isinstance(e, easing.SinusoidalPieces):
        return [e.k1, e.k2]
    if isinstance(e, easing.ConstantAcceleration):
        return [e.t1, e.t2]
    if isinstance(e, (easing.FromVelocity, easing.DistanceTime)):
        return list((e.times - e.times[0]) / e.duration)
    return []


@pytest.mark.parametrize("e", EASES, ids=IDS)
def test_every_ease_starts_at_0_ends_at_1_and_never_goes_back(e):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no division by zero, even for degenerate parameters
        s, v, a = e(T), e.velocity(T), e.acceleration(T)
    assert e(0.0) == pytest.approx(0.0, abs=1e-15)
    assert e(1.0) == pytest.approx(1.0, abs=1e-14)
    assert np.all(np.diff(s) >= -1e-15)
    assert np.all(v >= -1e-12)
    assert np.all(np.isfinite(a))


@pytest.mark.parametrize("e", EASES, ids=IDS)
def test_velocity_and_acceleration_are_derivatives(e):
    h = 1e-6
    t = np.linspace(0.003, 0.997, 300)
    far = np.ones(t.size, bool)  # central differences need both sides on one piece
    for j in joins(e):
        far &= np.abs(t - j) > 2e-3
    t = t[far]
    np.testing.assert_allclose(e.velocity(t), (e(t + h) - e(t - h)) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(
        e.acceleration(t), (e.velocity(t + h) - e.velocity(t - h)) / (2 * h), atol=1e-5
    )


@pytest.mark.parametrize("e", EASES, ids=IDS)
def test_distance_is_the_integral_of_velocity(e):
    points = [j for j in joins(e) if 0 < j < 1] or None
    for t in (0.37, 1.0):
        area = quad(lambda x: e.velocity(x), 0, t, points=points, epsabs=1e-13, limit=200)[0]
        assert area == pytest.approx(e(t), abs=1e-10)


@pytest.mark.parametrize("e", EASES, ids=IDS)
def test_distance_and_velocity_are_continuous_at_the_joins(e):
    for j in joins(e):
        if 0 < j < 1:
            for f in (e, e.velocity):
                assert f(j - 1e-9) == pytest.approx(f(j + 1e-9), abs=1e-7)


@pytest.mark.parametrize("e", EASES, ids=IDS)
def test_scalars_give_floats_and_arrays_give_arrays(e):
    assert isinstance(e(0.5), float)
    assert isinstance(e.velocity(0.5), float)
    assert isinstance(e.acceleration(0.5), float)
    assert e(np.array([0.1, 0.2])).shape == (2,)
    assert e(1.0 + 1e-12) == pytest.approx(1.0)  # rounding at the end is not an error
    with pytest.raises(ValueError, match=r"t must lie in the domain \[0, 1\]"):
        e(1.1)
    with pytest.raises(ValueError, match="t must lie in the domain"):
        e.velocity(np.array([0.5, -0.2]))
    with pytest.raises(ValueError, match="t must be finite"):
        e(np.nan)
    t, s = e.sample(11)
    np.testing.assert_allclose(s, e(t))


# ------------------------------------------------------------------ closed forms


def test_sine_ease_closed_form():
    e = easing.Sine()
    np.testing.assert_allclose(e(T), (np.sin(np.pi * T - np.pi / 2) + 1) / 2, atol=1e-15)
    np.testing.assert_allclose(e.velocity(T), np.pi / 2 * np.sin(np.pi * T), atol=1e-15)
    np.testing.assert_allclose(e.acceleration(T), np.pi**2 / 2 * np.cos(np.pi * T), atol=1e-14)
    assert e.velocity(0.0) == 0 and e.velocity(1.0) == pytest.approx(0, abs=1e-15)


def test_sinusoidal_pieces_normalizer_and_constant_speed():
    k1, k2 = 0.2, 0.6
    e = easing.SinusoidalPieces(k1, k2)
    f = k1 * 2 / np.pi + k2 - k1 + (1 - k2) * 2 / np.pi
    assert e.f == pytest.approx(f)
    middle = np.linspace(k1, k2, 30)
    np.testing.assert_allclose(e.velocity(middle), 1 / f, rtol=1e-14)
    np.testing.assert_allclose(e.acceleration(middle[1:-1]), 0.0, atol=1e-15)
    assert e(k1) == pytest.approx(k1 * 2 / np.pi / f)
    assert e.velocity(0.0) == 0.0 and e.velocity(1.0) == pytest.approx(0.0, abs=1e-15)
    # At t = 0 the acceleration is that of the quarter sine wave of length k1.
    assert e.acceleration(0.0) == pytest.approx(np.pi / (2 * k1) / f)


def test_sinusoidal_pieces_degenerate_cases():
    np.testing.assert_allclose(easing.SinusoidalPieces(0.0, 1.0)(T), T, atol=1e-15)
    # k1 = k2 = 1: the whole motion is the ease-in quarter wave, stretched to end at 1.
    np.testing.assert_allclose(
        easing.SinusoidalPieces(1.0, 1.0)(T), 1 - np.cos(np.pi * T / 2), atol=1e-15
    )
    np.testing.assert_allclose(
        easing.SinusoidalPieces(0.0, 0.0)(T), np.sin(np.pi * T / 2), atol=1e-15
    )


def test_constant_acceleration_closed_form():
    t1, t2 = 0.4, 0.7
    e = easing.ConstantAcceleration(t1, t2)
    v0 = 2 / (1 + t2 - t1)
    assert e.v0 == pytest.approx(v0)
    assert e.acceleration(0.2) == pytest.approx(v0 / t1)
    assert e.acceleration(0.5) == 0.0
    assert e.acceleration(0.9) == pytest.approx(-v0 / (1 - t2))
    # At a join the piece that starts there answers: coasting at t1, braking at t2.
    assert e.acceleration(t1) == 0.0
    assert e.acceleration(t2) == pytest.approx(-v0 / (1 - t2))
    assert e.acceleration(0.0) == pytest.approx(v0 / t1)
    assert e.velocity(0.5) == pytest.approx(v0)
    assert e(t1) == pytest.approx(v0 * t1 / 2)
    assert e(t2) == pytest.approx(v0 * t1 / 2 + v0 * (t2 - t1))
    # The area under the velocity (a trapezoid) is 1.
    area = quad(lambda x: e.velocity(x), 0, 1, points=[t1, t2])[0]
    assert area == pytest.approx(1.0, abs=1e-13)
    assert (t1 / 2 + (t2 - t1) + (1 - t2) / 2) * v0 == pytest.approx(1.0)


def test_constant_acceleration_degenerate_cases():
    np.testing.assert_allclose(easing.ConstantAcceleration(0, 1)(T), T, atol=1e-15)
    triangle = easing.ConstantAcceleration(0.5, 0.5)
    assert triangle.v0 == pytest.approx(2.0)
    assert triangle.velocity(0.5) == pytest.approx(2.0)
    assert triangle(0.5) == pytest.approx(0.5)
    brake = easing.ConstantAcceleration(0, 0)  # full speed at once, then brake to a stop
    np.testing.assert_allclose(brake(T), 2 * T - T**2, atol=1e-15)
    start = easing.ConstantAcceleration(1, 1)  # accelerate all the way
    np.testing.assert_allclose(start(T), T**2, atol=1e-15)


def slide_ease(t, t1, t2, vo, b):
    """The lecture's C code for the parabolic ease, transcribed line by line, bugs included.

    The slide computes ``v0`` but then uses ``vo`` in the last branch, and ``t2*b/2`` where
    ``b`` is never defined (it should be ``t2*t2/2``); ``d`` is never declared.
    """
    v0 = 2 / (1 + t2 - t1)
    if t < t1:
        d = v0 * t * t / (2 * t1)
    else:
        d = v0 * t1 / 2
        if t < t2:
            d += (t - t1) * v0
        else:
            d += (t2 - t1) * vo
            d += (t - t * t / 2 - t2 + t2 * b / 2) * vo / (1 - t2)
    return d


def test_the_slide_code_as_printed_is_wrong_and_the_erratum_fixes_it():
    t1, t2 = 0.4, 0.7
    e = easing.ConstantAcceleration(t1, t2)
    v0 = e.v0
    times = np.linspace(0, 1, 101)
    # With the errata (vo means v0, b means t2) the slide's code is the ease.
    fixed = [slide_ease(t, t1, t2, vo=v0, b=t2) for t in times]
    np.testing.assert_allclose(fixed, e(times), atol=1e-14)
    # As printed, b is whatever happens to be in it: the motion does not end at 1 ...
    for b in (0.0, 1.0, t1):
        assert abs(slide_ease(1.0, t1, t2, vo=v0, b=b) - 1.0) > 1e-3
        # ... and jumps at t2, where the third branch takes over.
        assert abs(slide_ease(t2, t1, t2, v0, b) - slide_ease(t2 - 1e-12, t1, t2, v0, b)) > 1e-3
    # An uninitialized vo (say 0) throws the object back to where it was at t1, and freezes it.
    assert slide_ease(1.0, t1, t2, vo=0.0, b=t2) == pytest.approx(e(t1))
    assert e(1.0) == pytest.approx(1.0)


def test_cubic_closed_form_and_end_velocities():
    e = easing.Cubic()
    np.testing.assert_allclose(e(T), 3 * T**2 - 2 * T**3, atol=1e-15)
    e = easing.Cubic(0.5, 2.0)
    assert e.velocity(0.0) == pytest.approx(0.5)
    assert e.velocity(1.0) == pytest.approx(2.0)
    assert e(1.0) == pytest.approx(1.0)


@SETTINGS
@given(v0=st.floats(0, 5), v1=st.floats(0, 5))
def test_cubic_is_rejected_exactly_when_it_would_go_backwards(v0, v1):
    c = [v0 + v1 - 2, 3 - 2 * v0 - v1, v0, 0.0]
    velocity = np.polyval(np.polyder(c), np.linspace(0, 1, 20001))
    try:
        e = easing.Cubic(v0, v1)
    except ValueError as error:
        assert "go backwards" in str(error)
        assert velocity.min() < 1e-9
    else:
        assert velocity.min() >= -1e-6
        assert np.all(np.diff(e(T)) >= -1e-15)


# ------------------------------------------------------------------ user-defined timing


def test_velocity_curve_trapezoid_is_constant_acceleration():
    for t1, t2 in [(0.4, 0.7), (0.5, 0.5), (0.1, 0.9)]:
        e = easing.FromVelocity([0, t1, t2, 1], [0, 1, 1, 0]) if t1 < t2 else None
        if e is None:
            e = easing.FromVelocity([0, t1, 1], [0, 1, 0])
        np.testing.assert_allclose(e(T), easing.ConstantAcceleration(t1, t2)(T), atol=1e-14)


def test_velocity_curve_in_frames_is_normalized():
    frames, speeds = [0, 12, 30, 48, 60], [0.0, 3.0, 5.0, 5.0, 0.0]
    e = easing.FromVelocity(frames, speeds)
    total = quad(lambda f: np.interp(f, frames, speeds), 0, 60, points=frames[1:-1])[0]
    assert e.total == pytest.approx(total)
    assert e.scale == pytest.approx(60 / total)
    for f in (7.0, 30.0, 51.5):
        covered = quad(lambda x: np.interp(x, frames, speeds), 0, f, points=frames[1:-1])[0]
        assert e(f / 60) == pytest.approx(covered / total, abs=1e-13)
        assert e.position(f) == pytest.approx(covered, abs=1e-12)
        # The normalized velocity is the drawn one times duration / total.
        assert e.velocity(f / 60) == pytest.approx(np.interp(f, frames, speeds) * e.scale)
    assert e.position(30.0, order=1) == pytest.approx(5.0)


def test_distance_time_matches_pchip():
    times, distances = [0, 10, 35, 60], [0.0, 2.0, 7.5, 9.0]  # the book's keys A, B, C, D
    e = easing.DistanceTime(times, distances)
    oracle = PchipInterpolator(times, distances)
    frames = np.linspace(0, 60, 601)
    for order in (0, 1, 2):
        np.testing.assert_allclose(e.position(frames, order), oracle(frames, order), atol=1e-12)
    np.testing.assert_allclose(e(frames / 60), oracle(frames) / 9.0, atol=1e-14)
    np.testing.assert_allclose(e.velocity(frames / 60), oracle(frames, 1) * 60 / 9.0, atol=1e-12)
    np.testing.assert_allclose(e.position(np.array(times, float)), distances, atol=1e-14)


@SETTINGS
@given(
    steps=st.lists(st.floats(0.01, 10), min_size=1, max_size=8),
    rises=st.lists(st.floats(0, 10), min_size=8, max_size=8),
    start=st.floats(-100, 100),
    offset=st.floats(-50, 50),
)
@example(steps=[1.0, 2.0], rises=[0.0, 5e-324, 0, 0, 0, 0, 0, 0], start=0.0, offset=0.0)
def test_distance_time_is_pchip_and_monotone_on_random_keys(steps, rises, start, offset):
    times = start + np.concatenate([[0.0], np.cumsum(steps)])
    distances = offset + np.concatenate([[0.0], np.cumsum(rises[: len(steps)])])
    rise = distances[-1] - distances[0]
    if rise <= max(64 * np.finfo(float).eps * np.max(np.abs(distances)), np.finfo(float).tiny):
        with pytest.raises(ValueError, match="must increase"):  # no motion, or rounding only
            easing.DistanceTime(times, distances)
        return
    e = easing.DistanceTime(times, distances)
    dense = np.linspace(times[0], times[-1], 2001)
    oracle = PchipInterpolator(times, distances)
    scale = max(1.0, float(np.max(np.abs(distances))))
    np.testing.assert_allclose(e.position(dense), oracle(dense), atol=1e-9 * scale)
    s = e(np.linspace(0, 1, 2001))
    assert np.all(np.diff(s) >= -1e-12)
    assert e(0.0) == pytest.approx(0.0, abs=1e-12) and e(1.0) == pytest.approx(1.0)


def test_distance_time_with_raw_units_and_offsets():
    e = easing.DistanceTime([100, 110, 135, 160], [5.0, 7.0, 12.5, 14.0])
    assert e.duration == 60 and e.total == 9.0 and e.start == 5.0
    assert e.position(100) == pytest.approx(5.0)
    assert e.position(160) == pytest.approx(14.0)
    assert e((135 - 100) / 60) == pytest.approx((12.5 - 5.0) / 9.0)


# ------------------------------------------------------------------ bad input


def test_ease_parameters_are_validated():
    with pytest.raises(ValueError, match="k1 must not exceed k2"):
        easing.SinusoidalPieces(0.7, 0.3)
    with pytest.raises(ValueError, match="k1 must be at least 0"):
        easing.SinusoidalPieces(-0.1, 0.3)
    with pytest.raises(ValueError, match="k2 must be at most 1"):
        easing.SinusoidalPieces(0.1, 1.3)
    with pytest.raises(ValueError, match="t1 must not exceed t2"):
        easing.ConstantAcceleration(0.8, 0.2)
    with pytest.raises(ValueError, match="t2 must be finite"):
        easing.ConstantAcceleration(0.1, np.nan)
    with pytest.raises(ValueError, match="t1 must be a single number"):
        easing.ConstantAcceleration([0.1, 0.2], 0.5)
    with pytest.raises(ValueError, match="go backwards"):
        easing.Cubic(5.0, 5.0)
    with pytest.raises(ValueError, match="v0 must be at least 0"):
        easing.Cubic(-1.0, 0.0)


def test_user_timing_is_validated():
    with pytest.raises(ValueError, match="velocities must be non-negative"):
        easing.FromVelocity([0, 1, 2], [0, -1, 0])
    with pytest.raises(ValueError, match="must not all be zero"):
        easing.FromVelocity([0, 1, 2], [0, 0, 0])
    with pytest.raises(ValueError, match="times must be strictly increasing"):
        easing.FromVelocity([0, 2, 1], [1, 1, 1])
    with pytest.raises(ValueError, match="one value per time"):
        easing.FromVelocity([0, 1, 2], [1, 1])
    with pytest.raises(ValueError, match="distances must be non-decreasing"):
        easing.DistanceTime([0, 10, 35, 60], [0, 5, 4, 9])
    with pytest.raises(ValueError, match="must increase from the first key"):
        easing.DistanceTime([0, 1], [3, 3])
    with pytest.raises(ValueError, match="at least 2 times"):
        easing.DistanceTime([0], [0])
    with pytest.raises(ValueError, match="distances must be finite"):
        easing.DistanceTime([0, 1], [0, np.inf])
    e = easing.DistanceTime([0, 10], [0, 1])
    with pytest.raises(ValueError, match=r"T must lie in the domain \[0, 10\]"):
        e.position(11)
    with pytest.raises(ValueError, match="order must be 0, 1 or 2"):
        e.position(5, order=3)


@pytest.mark.parametrize(
    "distances", [[0.0, 0.0, 5e-324], [1e6, 1e6, 1e6 + 1e-9], [-3.0, -3.0, -3.0 + 1e-14]]
)
def test_distance_time_refuses_a_rise_within_rounding(distances):
    """A total rise of a subnormal float or of rounding noise gave an ease that never reached 1."""
    with pytest.raises(ValueError, match="more than their rounding"):
        easing.DistanceTime([0.0, 1.0, 3.0], distances)
