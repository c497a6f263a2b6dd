"""Arc length, part 1: the integrand, Gauss-Legendre quadrature, adaptive Gauss, arc_length and
the forward-differencing tables.

Oracles: closed forms (lines, circles, helices, polynomials), scipy.integrate.quad,
scipy.special.roots_legendre, numpy.interp, and the `splines` package's arc lengths.
"""

from itertools import pairwise

import numpy as np
import pytest
import splines
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.special import roots_legendre

from motionlib import arclength, curves

SETTINGS = settings(max_examples=60, deadline=None)


class Helix:
    """A user's own curve with only the three members: radius r, rise c per radian."""

    def __init__(self, r=2.0, c=0.5, turns=3.0):
        self.r, self.c = r, c
        self.domain = (0.0, 2 * np.pi * turns)

    def __call__(self, u):
        return self.derivative(u, 0)

    def derivative(self, u, order=1):
        u = np.atleast_1d(np.asarray(u, dtype=float))
        r, c = self.r, self.c
        if order == 0:
            return np.stack([r * np.cos(u), r * np.sin(u), c * u], axis=1)
        # d^k/du^k of (cos, sin) is (cos, sin)(u + k pi/2)
        phase = u + order * np.pi / 2
        rise = c * np.ones_like(u) if order == 1 else np.zeros_like(u)
        return np.stack([r * np.cos(phase), r * np.sin(phase), rise], axis=1)


def quad_length(curve, u0=None, u1=None):
    """Oracle: scipy's quad of the speed, piece by piece between the curve's breakpoints."""
    lo, hi = curve.domain
    u0 = lo if u0 is None else u0
    u1 = hi if u1 is None else u1
    joins = np.asarray(getattr(curve, "breakpoints", [lo, hi]), dtype=float)
    edges = np.unique(np.concatenate([[u0, u1], joins[(joins > u0) & (joins < u1)]]))

    def speed(u):
        return float(np.linalg.norm(curve.derivative(np.array([u]))[0]))

    return sum(quad(speed, a, b, epsabs=0, epsrel=1e-13, limit=400)[0] for a, b in pairwise(edges))


def random_catmull_rom(seed, n=21, d=3):
    return curves.CatmullRom(np.random.default_rng(seed).normal(size=(n, d)))


# ------------------------------------------------------------------ the integrand


def test_cubic_speed_coefficients_give_the_squared_speed():
    rng = np.random.default_rng(0)
    a, b, c = rng.normal(size=(3, 3))
    A = arclength.cubic_speed_coefficients(a, b, c)
    u = np.linspace(-1, 2, 50)
    derivative = 3 * a * u[:, None] ** 2 + 2 * b * u[:, None] + c
    np.testing.assert_allclose(np.polyval(A, u), np.sum(derivative**2, axis=1), rtol=1e-12)
    # The lecture's formulas, term by term.
    np.testing.assert_allclose(
        A, [9 * a @ a, 12 * a @ b, 6 * a @ c + 4 * b @ b, 4 * b @ c, c @ c], rtol=1e-14
    )


def test_cubic_speed_coefficients_of_every_segment_of_a_spline():
    curve = random_catmull_rom(1, n=6)
    coefficients = curve.coefficients  # (4, m, d), highest power first, in u - x_i
    A = arclength.cubic_speed_coefficients(*coefficients[:3])
    assert A.shape == (5, curve.segments)
    u = np.linspace(0, 1, 7, endpoint=False)
    for i in range(curve.segments):
        np.testing.assert_allclose(
            np.sqrt(np.polyval(A[:, i], u)), arclength.speed(curve, i + u), rtol=1e-11
        )


def test_cubic_speed_coefficients_reject_bad_shapes():
    with pytest.raises(ValueError, match="same shape"):
        arclength.cubic_speed_coefficients([1, 2, 3], [1, 2], [1, 2, 3])
    with pytest.raises(ValueError, match="a must be a"):
        arclength.cubic_speed_coefficients(np.zeros((2, 2, 2)), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="finite"):
        arclength.cubic_speed_coefficients([np.nan, 0], [0, 0], [0, 0])


# ------------------------------------------------------------------ Gauss-Legendre


@pytest.mark.parametrize("n", [1, 2, 3, 5, 10, 20, 37])
def test_nodes_and_weights_match_scipy(n):
    x, w = arclength.gauss_legendre_nodes(n)
    xs, ws = roots_legendre(n)
    np.testing.assert_allclose(x, xs, atol=1e-14)
    np.testing.assert_allclose(w, ws, atol=1e-14)
    assert w.sum() == pytest.approx(2.0, abs=1e-13)


def test_small_rules_match_their_closed_forms():
    x, w = arclength.gauss_legendre_nodes(2)
    np.testing.assert_allclose(x, [-1 / np.sqrt(3), 1 / np.sqrt(3)], atol=1e-15)
    np.testing.assert_allclose(w, [1, 1], atol=1e-15)
    x, w = arclength.gauss_legendre_nodes(3)
    np.testing.assert_allclose(x, [-np.sqrt(0.6), 0, np.sqrt(0.6)], atol=1e-15)
    np.testing.assert_allclose(w, [5 / 9, 8 / 9, 5 / 9], atol=1e-15)


def test_ten_point_weights_fix_the_printing_erratum():
    _, w = arclength.gauss_legendre_nodes(10)
    rounded = np.round(w, 10)
    assert np.any(np.isclose(rounded, 0.2955242247, atol=1e-10))
    assert not np.any(np.isclose(rounded, 0.2966242247, atol=1e-10))


def test_nodes_are_read_only():
    x, _ = arclength.gauss_legendre_nodes(4)
    with pytest.raises(ValueError):
        x[0] = 0.0


@SETTINGS
@given(
    n=st.integers(1, 12),
    seed=st.integers(0, 2**32 - 1),
    a=st.floats(-5, 5),
    width=st.floats(0.01, 10),
)
def test_rule_is_exact_for_degree_2n_minus_1(n, seed, a, width):
    b = a + width
    coefficients = np.random.default_rng(seed).normal(size=2 * n)  # degree 2n - 1
    exact = np.polyval(np.polyint(coefficients), b) - np.polyval(np.polyint(coefficients), a)
    value = arclength.gauss_legendre(lambda u: np.polyval(coefficients, u), a, b, n)
    scale = np.sum(np.abs(coefficients)) * max(abs(a), abs(b), 1) ** (2 * n) * width
    assert abs(value - exact) <= 1e-12 * scale


@pytest.mark.parametrize("n", [1, 3, 6])
def test_rule_is_not_exact_for_degree_2n(n):
    value = arclength.gauss_legendre(lambda u: u ** (2 * n), -1, 1, n)
    assert abs(value - 2 / (2 * n + 1)) > 1e-6


def test_gauss_legendre_integrates_many_intervals_at_once():
    a = np.array([0.0, 1.0, 2.0])
    b = np.array([1.0, 3.0, 2.5])
    values = arclength.gauss_legendre(np.cos, a, b, 12)
    assert values.shape == (3,)
    np.testing.assert_allclose(values, np.sin(b) - np.sin(a), atol=1e-14)
    assert isinstance(arclength.gauss_legendre(np.cos, 0, 1), float)


def test_gauss_legendre_accepts_a_constant_integrand():
    assert arclength.gauss_legendre(lambda u: 2.0, 1, 4, 3) == pytest.approx(6.0)


def test_gauss_legendre_bad_input():
    with pytest.raises(ValueError, match="n must be an integer"):
        arclength.gauss_legendre(np.sin, 0, 1, 0)
    with pytest.raises(ValueError, match="n must be an integer"):
        arclength.gauss_legendre(np.sin, 0, 1, 2.5)
    with pytest.raises(ValueError, match="f must be a callable"):
        arclength.gauss_legendre("sin", 0, 1)
    with pytest.raises(ValueError, match="vectorized"):
        arclength.gauss_legendre(lambda u: np.array([1.0, 2.0]), 0, 1, 5)
    with pytest.raises(ValueError, match="vectorized"):  # one value for five nodes is no constant
        arclength.gauss_legendre(lambda u: u[:1], 0, 1, 5)
    with pytest.raises(ValueError, match="finite"):
        arclength.gauss_legendre(lambda u: np.where(u > 0.5, np.inf, 1.0), 0, 1)
    with pytest.raises(ValueError, match="a must be finite"):
        arclength.gauss_legendre(np.sin, np.nan, 1)


# ------------------------------------------------------------------ adaptive Gauss


class Counting:
    """Wraps a vectorized integrand and counts the values it computes."""

    def __init__(self, f):
        self.f, self.count = f, 0

    def __call__(self, u):
        self.count += np.size(u)
        return self.f(u)


@pytest.mark.parametrize(
    ("f", "a", "b", "exact"),
    [
        (np.exp, 0.0, 3.0, np.expm1(3.0)),
        (np.sin, 0.0, 10.0, 1 - np.cos(10.0)),
        (lambda u: 1 / (1 + 25 * u**2), -1.0, 1.0, 2 * np.arctan(5) / 5),
        (lambda u: np.sqrt(u), 0.0, 1.0, 2 / 3),  # infinite slope at 0
    ],
)
@pytest.mark.parametrize("n", [3, 5, 10])
def test_adaptive_gauss_meets_a_relative_tolerance(f, a, b, exact, n):
    # The tolerance is relative to the integral of |f| (equal to |exact| but for sin).
    zeros = [z for z in (np.pi, 2 * np.pi, 3 * np.pi) if a < z < b]  # of sin
    scale = quad(lambda u: abs(f(u)), a, b, limit=200, points=zeros or None)[0]
    counting = Counting(f)
    result = arclength.adaptive_gauss(counting, a, b, tol=1e-10, n=n)
    assert abs(result.value - exact) <= 1e-10 * scale
    assert result.evaluations == counting.count
    assert result.error <= 1e-10 * scale * 1.001
    assert result.intervals[0] == a and result.intervals[-1] == b
    assert np.all(np.diff(result.intervals) > 0)


def test_adaptive_gauss_agrees_with_quad_on_a_curve_speed():
    curve = random_catmull_rom(3)
    speed = lambda u: arclength.speed(curve, u)  # noqa: E731
    result = arclength.adaptive_gauss(speed, 0, 20, tol=1e-12, n=7, points=np.arange(1, 20))
    assert result.value == pytest.approx(quad_length(curve), rel=1e-12)


def test_adaptive_gauss_splits_at_given_points():
    kink = lambda u: np.abs(u - 0.3)  # noqa: E731
    exact = (0.3**2 + 0.7**2) / 2
    with_point = arclength.adaptive_gauss(kink, 0, 1, tol=1e-12, points=[0.3])
    without = arclength.adaptive_gauss(kink, 0, 1, tol=1e-12)
    assert with_point.value == pytest.approx(exact, rel=1e-14)
    assert without.value == pytest.approx(exact, rel=1e-12)
    assert with_point.evaluations < without.evaluations


def test_adaptive_gauss_is_exact_on_polynomials_in_one_round():
    result = arclength.adaptive_gauss(lambda u: 5 * u**4 - u, 0, 2, tol=1e-14, n=3)
    assert result.value == pytest.approx(32 - 2, rel=1e-15)
    assert result.evaluations == 9  # the whole and its two halves


def test_min_depth_starts_from_finer_pieces():
    result = arclength.adaptive_gauss(np.cos, 0, 1, tol=1e-8, n=5, min_depth=2)
    assert result.intervals.size - 1 >= 4
    assert result.value == pytest.approx(np.sin(1.0), rel=1e-12)


def test_adaptive_gauss_of_zero_and_of_an_empty_range():
    result = arclength.adaptive_gauss(lambda u: 0 * u, 0, 1)
    assert result.value == 0.0 and result.error == 0.0
    empty = arclength.adaptive_gauss(np.exp, 2.0, 2.0)
    assert empty.value == 0.0 and empty.evaluations == 0


def test_adaptive_gauss_cannot_hang_on_a_singular_integrand():
    with pytest.raises(ValueError, match="could not be met"):
        arclength.adaptive_gauss(lambda u: 1 / np.sqrt(u), 0, 1, tol=1e-12, max_evaluations=5000)


def test_adaptive_gauss_bad_input():
    with pytest.raises(ValueError, match="tol must be a positive"):
        arclength.adaptive_gauss(np.sin, 0, 1, tol=0)
    with pytest.raises(ValueError, match="tol must be a positive"):
        arclength.adaptive_gauss(np.sin, 0, 1, tol=-1e-3)
    with pytest.raises(ValueError, match="tol must be finite"):
        arclength.adaptive_gauss(np.sin, 0, 1, tol=np.nan)
    with pytest.raises(ValueError, match="a must not exceed b"):
        arclength.adaptive_gauss(np.sin, 1, 0)
    with pytest.raises(ValueError, match="min_depth"):
        arclength.adaptive_gauss(np.sin, 0, 1, min_depth=-1)
    with pytest.raises(ValueError, match="max_evaluations"):
        arclength.adaptive_gauss(np.sin, 0, 1, max_evaluations=2)
    with pytest.raises(ValueError, match="f must be a callable"):
        arclength.adaptive_gauss(None, 0, 1)


# ------------------------------------------------------------------ arc_length


def test_length_of_a_straight_line():
    line = curves.Polyline([[0, 0, 0], [3, 4, 12]])
    assert arclength.arc_length(line) == pytest.approx(13.0, rel=1e-14)
    bezier = curves.Bezier([[0, 0], [1, 1], [2, 2], [3, 3]])  # a line, uniform speed
    assert arclength.arc_length(bezier) == pytest.approx(3 * np.sqrt(2), rel=1e-14)


@pytest.mark.parametrize("radius", [0.5, 1.0, 7.0])
def test_length_of_a_nurbs_circle(radius):
    circle = curves.NURBS.circle(radius, center=(1.0, -2.0))
    assert arclength.arc_length(circle) == pytest.approx(2 * np.pi * radius, rel=1e-12)
    # A quarter: the circle's quarter points sit at u = 0.25, 0.5, 0.75.
    assert arclength.arc_length(circle, 0.25, 0.5) == pytest.approx(np.pi * radius / 2, rel=1e-12)


def test_length_of_a_users_helix():
    helix = Helix(r=2.0, c=0.5, turns=3.0)
    exact = np.hypot(2.0, 0.5) * helix.domain[1]
    assert arclength.arc_length(helix) == pytest.approx(exact, rel=1e-12)
    assert arclength.arc_length(helix, 1.0, 2.5) == pytest.approx(
        np.hypot(2.0, 0.5) * 1.5, rel=1e-12
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_length_of_catmull_rom_matches_quad(seed):
    curve = random_catmull_rom(seed)
    assert arclength.arc_length(curve) == pytest.approx(quad_length(curve), rel=1e-10)
    assert arclength.arc_length(curve, 2.3, 11.7, tol=1e-12) == pytest.approx(
        quad_length(curve, 2.3, 11.7), rel=1e-12
    )


def test_length_of_a_bspline_and_a_kochanek_bartels_match_quad():
    rng = np.random.default_rng(5)
    for curve in (
        curves.BSpline(rng.normal(size=(9, 3))),
        curves.KochanekBartels(rng.normal(size=(7, 2)), tension=0.3, continuity=-0.4, bias=0.2),
        curves.Bezier(rng.normal(size=(8, 3))),
    ):
        assert arclength.arc_length(curve) == pytest.approx(quad_length(curve), rel=1e-10)


def test_length_matches_the_splines_package():
    points = np.random.default_rng(7).normal(size=(8, 3))
    ours = curves.CatmullRom(points)
    # Our open Catmull-Rom has end tangents P1 - P0 and Pn - Pn-1 (reflected phantom keys).
    theirs = splines.CatmullRom(
        points, endconditions=[list(points[1] - points[0]), list(points[-1] - points[-2])]
    )
    np.testing.assert_allclose(ours(np.linspace(0, 7, 29)), theirs.evaluate(np.linspace(0, 7, 29)))
    adapter = splines.UnitSpeedAdapter(theirs)
    assert arclength.arc_length(ours) == pytest.approx(adapter.grid[-1], rel=1e-9)
    for i in range(7):
        segment = arclength.arc_length(ours, i, i + 1)
        assert segment == pytest.approx(adapter.grid[i + 1] - adapter.grid[i], rel=1e-9)


def test_zero_length_curve_has_length_zero():
    still = curves.Polyline([[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]])
    assert arclength.arc_length(still) == 0.0


def test_arc_length_bad_input():
    line = curves.Polyline([[0, 0], [1, 0]])
    with pytest.raises(ValueError, match="u0 must not exceed u1"):
        arclength.arc_length(line, 0.8, 0.2)
    with pytest.raises(ValueError, match="u1 must lie in the domain"):
        arclength.arc_length(line, 0.0, 2.0)
    with pytest.raises(ValueError, match="curve must be a curve"):
        arclength.arc_length(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="tol must be a positive"):
        arclength.arc_length(line, tol=0.0)
    with pytest.raises(ValueError, match="u must lie in the domain"):
        arclength.speed(line, 1.5)


def test_arc_length_rejects_a_curve_whose_derivative_has_the_wrong_shape():
    class Flat(Helix):
        def derivative(self, u, order=1):
            return np.ravel(super().derivative(u, order))

    with pytest.raises(ValueError, match=r"must return an \(n, d\) array"):
        arclength.arc_length(Flat())


# ------------------------------------------------------------------ tables


def lecture_table():
    """A table like the lecture's: u = 0, 0.05, ..., 1 with s = 0.72 at 0.40 and 0.80 at 0.45."""
    u = np.linspace(0, 1, 21)
    s = np.interp(u, [0, 0.4, 0.45, 1], [0, 0.72, 0.80, 1])
    return arclength.ArcLengthTable.from_entries(u, s)


def test_lecture_lookup_reproduces_the_slide_arithmetic():
    table = lecture_table()
    step = table.lookup(0.75)
    assert (step.s_low, step.s_high) == pytest.approx((0.72, 0.80))
    assert (step.u_low, step.u_high) == pytest.approx((0.40, 0.45))
    assert step.fraction == pytest.approx((0.75 - 0.72) / (0.80 - 0.72))
    assert step.fraction == pytest.approx(0.375)
    assert step.u == pytest.approx(0.41875)
    assert table.parameter(0.75) == pytest.approx(0.41875)
    assert step.index == 8


def test_table_entries_are_accumulated_chords():
    curve = random_catmull_rom(4, n=5, d=2)
    table = arclength.ArcLengthTable(curve, samples=21)
    u = np.linspace(0, 4, 21)
    expected = [0.0]
    for i in range(20):  # the lecture's recurrence, one entry at a time
        expected.append(expected[-1] + float(np.linalg.norm(curve(u[i + 1]) - curve(u[i]))))
    np.testing.assert_allclose(table.u, u)
    np.testing.assert_allclose(table.s, expected, rtol=1e-13)
    assert table.length == pytest.approx(expected[-1])
    normalized = arclength.ArcLengthTable(curve, samples=21, normalized=True)
    np.testing.assert_allclose(normalized.s, np.array(expected) / expected[-1], rtol=1e-13)
    assert normalized.s[-1] == 1.0 and normalized.length == pytest.approx(expected[-1])
    assert len(table) == 21


def test_table_lookups_are_linear_interpolation():
    curve = random_catmull_rom(5, n=6)
    table = arclength.ArcLengthTable(curve, samples=40)
    rng = np.random.default_rng(0)
    u = rng.uniform(*curve.domain, 200)
    np.testing.assert_allclose(table.arc_length(u), np.interp(u, table.u, table.s), rtol=1e-13)
    s = rng.uniform(0, table.length, 200)
    np.testing.assert_allclose(table.parameter(s), np.interp(s, table.s, table.u), rtol=1e-13)
    np.testing.assert_allclose(table.arc_length(table.parameter(s)), s, rtol=1e-12)
    np.testing.assert_allclose(table.arc_length(table.u), table.s, atol=1e-13)
    assert isinstance(table.parameter(1.0), float)


def test_chord_table_underestimates_by_order_h_squared():
    curve = random_catmull_rom(6, n=8)
    exact = quad_length(curve)
    errors = [exact - arclength.ArcLengthTable(curve, samples=n).length for n in (101, 201, 401)]
    assert all(e > 0 for e in errors)
    assert 3.5 < errors[0] / errors[1] < 4.5 and 3.5 < errors[1] / errors[2] < 4.5


def test_table_of_a_curve_that_stops_between_samples():
    # The middle segment stays at one point: its table entries repeat.
    curve = curves.Polyline([[0, 0], [1, 0], [1, 0], [2, 0]])
    table = arclength.ArcLengthTable(curve, samples=31)
    assert np.all(np.diff(table.s) >= 0)
    u = table.parameter(np.array([0.5, 1.0, 1.5]))
    np.testing.assert_allclose(curve(u)[:, 0], [0.5, 1.0, 1.5], atol=1e-12)


def test_adaptive_table_spends_its_samples_where_the_curve_bends():
    # Long straight runs and one tight turn.
    curve = curves.CatmullRom([[0, 0], [10, 0], [10.2, 0.2], [10, 0.4], [0, 0.4]])
    exact = quad_length(curve)
    table = arclength.adaptive_table(curve, tol=1e-6)
    assert exact - table.length <= 1e-6 * exact
    uniform = arclength.ArcLengthTable(curve, samples=len(table))
    assert exact - uniform.length > 5 * (exact - table.length)
    step = np.diff(table.u)
    assert step.max() > 8 * step.min()
    s = np.linspace(0, table.length, 57)
    np.testing.assert_allclose(table.parameter(s), np.interp(s, table.s, table.u), rtol=1e-13)
    u = np.linspace(*curve.domain, 57)
    np.testing.assert_allclose(table.arc_length(u), np.interp(u, table.u, table.s), rtol=1e-13)


def test_adaptive_table_of_a_users_helix():
    helix = Helix(turns=1.0)
    table = arclength.adaptive_table(helix, tol=1e-7, normalized=True)
    assert table.s[-1] == 1.0
    assert table.length == pytest.approx(np.hypot(2.0, 0.5) * 2 * np.pi, rel=1e-7)
    # Constant speed: the normalized table is the straight line s = u / u_max.
    np.testing.assert_allclose(table.s, table.u / helix.domain[1], atol=1e-7)


def test_table_bad_input():
    with pytest.raises(ValueError, match="s must be non-decreasing"):
        arclength.ArcLengthTable.from_entries([0, 0.5, 1], [0, 0.6, 0.4])
    with pytest.raises(ValueError, match="u must be strictly increasing"):
        arclength.ArcLengthTable.from_entries([0, 0.5, 0.5], [0, 0.6, 0.8])
    with pytest.raises(ValueError, match="s must start at 0"):
        arclength.ArcLengthTable.from_entries([0, 1], [0.1, 0.8])
    with pytest.raises(ValueError, match="same length"):
        arclength.ArcLengthTable.from_entries([0, 1], [0, 0.5, 1])
    with pytest.raises(ValueError, match="zero length"):
        arclength.ArcLengthTable(curves.Polyline([[1, 1], [1, 1]]))
    with pytest.raises(ValueError, match="samples must be an integer"):
        arclength.ArcLengthTable(curves.Polyline([[0, 0], [1, 1]]), samples=1)
    with pytest.raises(ValueError, match="normalized must be True or False"):
        arclength.ArcLengthTable(curves.Polyline([[0, 0], [1, 1]]), normalized="yes")
    table = lecture_table()
    with pytest.raises(ValueError, match="s must lie in the domain"):
        table.parameter(1.2)
    with pytest.raises(ValueError, match="s must lie in the domain"):
        table.lookup(-0.1)
    with pytest.raises(ValueError, match="u must lie in the domain"):
        table.arc_length(np.array([0.5, 1.5]))
    with pytest.raises(ValueError, match="tol must be a positive"):
        arclength.adaptive_table(curves.Polyline([[0, 0], [1, 1]]), tol=0)
    with pytest.raises(ValueError, match="max_samples"):
        arclength.adaptive_table(random_catmull_rom(1), tol=1e-12, max_samples=100)


@pytest.mark.parametrize("scale", [1e-160, 1e-200, 1e150])
def test_a_curve_scaled_by_a_power_of_ten_has_its_length_scaled(scale):
    """Found by hypothesis: at 1e-160 the squared speed underflowed into subnormal numbers,
    the integrand lost its digits and the adaptive rule gave up (a ValueError)."""
    points = np.array([[0.813579795, 0.0], [0.0, 0.0], [0.0, 0.0]])
    reference = arclength.arc_length(curves.CatmullRom(points))
    scaled = arclength.arc_length(curves.CatmullRom(points * scale))
    assert scaled == pytest.approx(reference * scale, rel=1e-9)
    table = arclength.ArcLength(curves.CatmullRom(points * scale), tol=1e-9)
    assert table.length == pytest.approx(reference * scale, rel=1e-9)
