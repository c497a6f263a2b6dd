"""Arc length, part 2: the accurate s(u) and its inverse u(s) (ArcLength), and reparameterization.

Oracles: closed forms (circle, helix, the semicubical parabola with a cusp), scipy.integrate.quad
(through test_arclength.quad_length), and the `splines` package's UnitSpeedAdapter.
"""

import numpy as np
import pytest
import splines
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from test_arclength import Helix, quad_length, random_catmull_rom

from motionlib import arclength, curves
from motionlib.curves.base import Curve

SETTINGS = settings(max_examples=50, deadline=None)


class Cusp:
    """The semicubical parabola P(t) = (t^2, t^3) on [-1, 1]: it stops at t = 0 (a cusp).

    Its arc length has a closed form: |P'(t)| = |t| sqrt(4 + 9 t^2), so from t = 0 to |t| it is
    F(|t|) = ((4 + 9 t^2)^(3/2) - 8) / 27.
    """

    domain = (-1.0, 1.0)

    def __call__(self, u):
        return self.derivative(u, 0)

    def derivative(self, u, order=1):
        t = np.atleast_1d(np.asarray(u, dtype=float))
        table = {
            0: (t**2, t**3),
            1: (2 * t, 3 * t**2),
            2: (2 + 0 * t, 6 * t),
            3: (0 * t, 6 + 0 * t),
        }
        return np.stack(table.get(order, (0 * t, 0 * t)), axis=1)

    @staticmethod
    def F(x):
        return ((4 + 9 * x**2) ** 1.5 - 8) / 27

    def arc_length(self, t):
        return self.F(1.0) + np.sign(t) * self.F(np.abs(t))

    def parameter(self, s):
        y = np.abs(s - self.F(1.0))
        x = np.sqrt(((27 * y + 8) ** (2 / 3) - 4) / 9)
        return np.sign(s - self.F(1.0)) * x


# ------------------------------------------------------------------ ArcLength


@pytest.mark.parametrize("seed", [0, 1])
def test_arc_length_and_inverse_match_quad(seed):
    curve = random_catmull_rom(seed)
    tol = 1e-10
    arc = arclength.ArcLength(curve, tol=tol)
    length = quad_length(curve)
    assert arc.length == pytest.approx(length, rel=tol)
    rng = np.random.default_rng(seed)
    u = rng.uniform(*curve.domain, 12)
    expected = np.array([quad_length(curve, 0.0, x) for x in u])
    np.testing.assert_allclose(arc.arc_length(u), expected, rtol=0, atol=tol * length)
    s = rng.uniform(0, arc.length, 12)
    found = arc.parameter(s)
    true_s = np.array([quad_length(curve, 0.0, x) for x in found])
    np.testing.assert_allclose(true_s, s, rtol=0, atol=tol * length)


def test_table_edges_hold_exact_arc_lengths():
    curve = random_catmull_rom(3, n=6)
    arc = arclength.ArcLength(curve, tol=1e-11)
    assert arc.u[0] == 0.0 and arc.u[-1] == 5.0
    for u, s in zip(arc.u[::7], arc.s[::7], strict=True):
        assert s == pytest.approx(quad_length(curve, 0.0, u), abs=1e-11 * arc.length)
    # Every segment join is an edge: the rules never straddle a kink of the speed.
    assert set(curve.breakpoints) <= set(arc.u)


def test_round_trips_on_many_queries_at_once():
    curve = random_catmull_rom(4)
    arc = arclength.ArcLength(curve, tol=1e-10)
    s = np.random.default_rng(1).uniform(0, arc.length, 100_000)
    u = arc.parameter(s)
    assert u.shape == s.shape
    assert np.max(np.abs(arc.arc_length(u) - s)) <= 1e-10 * arc.length
    order = np.argsort(s)
    assert np.all(np.diff(u[order]) >= 0)  # u(s) is monotone
    u0 = np.random.default_rng(2).uniform(*curve.domain, 1000)
    speed = arclength.speed(curve, u0)
    back = arc.parameter(arc.arc_length(u0))
    assert np.all(np.abs(back - u0) <= 1e-10 * arc.length / speed + 1e-12)


def test_scalars_give_floats_and_the_ends_map_to_the_ends():
    arc = arclength.ArcLength(random_catmull_rom(5, n=4))
    assert isinstance(arc.parameter(0.5), float)
    assert isinstance(arc.arc_length(0.5), float)
    assert arc.parameter(0.0) == 0.0
    assert arc.parameter(arc.length) == pytest.approx(3.0, abs=1e-12)
    assert arc.arc_length(3.0) == pytest.approx(arc.length, rel=1e-15)
    # Within rounding of the end is the end, not an error.
    assert arc.parameter(arc.length * (1 + 1e-12)) == pytest.approx(3.0, abs=1e-12)


def test_circle_inverts_to_its_closed_form():
    radius = 3.0
    circle = curves.NURBS.circle(radius)
    arc = arclength.ArcLength(circle, tol=1e-12)
    assert arc.length == pytest.approx(2 * np.pi * radius, rel=1e-12)
    s = np.linspace(0, arc.length, 41)
    points = circle(arc.parameter(s))
    angle = s / radius
    expected = radius * np.stack([np.cos(angle), np.sin(angle)], axis=1)
    np.testing.assert_allclose(points, expected, atol=1e-10)


def test_users_helix_with_only_three_members():
    helix = Helix(r=1.5, c=0.25, turns=2.0)
    arc = arclength.ArcLength(helix, tol=1e-12)
    rate = np.hypot(1.5, 0.25)  # constant speed
    assert arc.length == pytest.approx(rate * helix.domain[1], rel=1e-12)
    s = np.linspace(0, arc.length, 33)
    np.testing.assert_allclose(arc.parameter(s), s / rate, atol=1e-11)


def test_a_cusp_where_the_curve_stops_still_inverts():
    cusp = Cusp()
    arc = arclength.ArcLength(cusp, tol=1e-11)
    assert arc.length == pytest.approx(2 * cusp.F(1.0), rel=1e-11)
    s = np.linspace(0, arc.length, 201)  # includes s at the cusp itself
    u = arc.parameter(s)
    np.testing.assert_allclose(cusp.arc_length(u), s, atol=1e-11 * arc.length)
    away = np.abs(u) > 0.05
    np.testing.assert_allclose(u[away], cusp.parameter(s[away]), atol=1e-9)
    np.testing.assert_allclose(arc.arc_length(u), cusp.arc_length(u), atol=1e-11 * arc.length)


def test_a_hermite_key_with_zero_tangent_still_inverts():
    curve = curves.Hermite([[0, 0], [1, 0], [1, 1]], [[1, 0], [0, 0], [0, 1]])
    arc = arclength.ArcLength(curve, tol=1e-10)
    s = np.linspace(0, arc.length, 101)
    u = arc.parameter(s)
    true_s = np.array([quad_length(curve, 0.0, x) for x in u[::10]])
    np.testing.assert_allclose(true_s, s[::10], atol=1e-10 * arc.length)
    # The stop is at the key u = 1, reached at half the length (the curve is symmetric).
    assert arc.parameter(arc.length / 2) == pytest.approx(1.0, abs=1e-4)


def test_a_curve_that_rests_for_a_whole_segment():
    curve = curves.Polyline([[0, 0], [1, 0], [1, 0], [2, 0]])
    arc = arclength.ArcLength(curve)
    assert arc.length == pytest.approx(2.0)
    s = np.array([0.0, 0.25, 0.999, 1.0, 1.001, 1.75, 2.0])
    np.testing.assert_allclose(curve(arc.parameter(s))[:, 0], s, atol=1e-12)


@SETTINGS
@given(
    points=st.integers(3, 8).flatmap(
        lambda n: st.sampled_from([2, 3]).flatmap(
            lambda d: arrays(float, (n, d), elements=st.floats(-10, 10))
        )
    ),
    fractions=arrays(float, 20, elements=st.floats(0, 1)),
)
# found by hypothesis: the curve nearly stops at its end, unseen by the table's 5-point rules
@example(points=np.array([[0.5, 0.0], [0.0, 1e-5], [0.0, 0.0]]), fractions=np.zeros(20))
def test_inverse_of_random_catmull_rom_curves(points, fractions):
    curve = curves.CatmullRom(points)
    length = arclength.arc_length(curve)
    assume(length > 1e-3)
    arc = arclength.ArcLength(curve, tol=1e-9)
    assert arc.length == pytest.approx(length, rel=1e-9)
    s = fractions * arc.length
    u = arc.parameter(s)
    assert np.all((u >= curve.domain[0]) & (u <= curve.domain[1]))
    np.testing.assert_allclose(arc.arc_length(u), s, rtol=0, atol=1e-9 * arc.length)


@pytest.mark.parametrize("lift", [1e-3, 1e-5, 1e-7])
def test_a_curve_that_nearly_stops_at_its_end_is_measured_to_the_tolerance(lift):
    """(0.5, 0) -> (0, lift) -> (0, 0): the last segment swings back along x and creeps the
    last ``lift`` along y, so the speed falls to about ``lift`` within a sliver at the very end,
    between the end and a Gauss rule's first node, where the rule's estimates agree by accident.
    """
    curve = curves.CatmullRom([[0.5, 0.0], [0.0, lift], [0.0, 0.0]])
    true = quad_length(curve)
    for tol in (1e-6, 1e-9, 1e-11):
        table = arclength.ArcLength(curve, tol=tol)
        assert abs(table.length - true) <= tol * true, (tol, table.length / true - 1)
        assert abs(arclength.arc_length(curve, tol=tol) - true) <= tol * true, tol


def test_arclength_bad_input():
    line = curves.Polyline([[0, 0], [2, 0]])
    arc = arclength.ArcLength(line)
    with pytest.raises(ValueError, match=r"s must lie in the domain \[0, 2\]"):
        arc.parameter(2.5)
    with pytest.raises(ValueError, match="s must lie in the domain"):
        arc.parameter(np.array([0.5, -1.0]))
    with pytest.raises(ValueError, match="s must be finite"):
        arc.parameter(np.nan)
    with pytest.raises(ValueError, match="u must lie in the domain"):
        arc.arc_length(-0.5)
    with pytest.raises(ValueError, match="zero length"):
        arclength.ArcLength(curves.Polyline([[1, 1], [1, 1], [1, 1]]))
    with pytest.raises(ValueError, match="tol must be a positive"):
        arclength.ArcLength(line, tol=0.0)
    with pytest.raises(ValueError, match="tol must be a positive"):
        arclength.ArcLength(line, tol=-1e-9)
    with pytest.raises(ValueError, match="curve must be a curve"):
        arclength.ArcLength(lambda u: u)

    broken = Helix()
    broken.domain = (1.0, 1.0)
    with pytest.raises(ValueError, match="u_min < u_max"):
        arclength.ArcLength(broken)


# ------------------------------------------------------------------ reparameterize


def test_reparameterized_curve_has_unit_speed():
    curve = random_catmull_rom(8)
    unit = arclength.reparameterize(curve, tol=1e-11)
    assert isinstance(unit, Curve)
    assert unit.domain == (0.0, pytest.approx(arclength.arc_length(curve), rel=1e-11))
    assert unit.dim == 3
    s = np.linspace(0, unit.length, 500)
    np.testing.assert_allclose(np.linalg.norm(unit.derivative(s), axis=1), 1.0, atol=1e-12)
    # Equal steps in s are equal distances along the curve: chords of a tiny step are the step.
    h = 1e-4
    inner = s[1:-1]
    chords = np.linalg.norm(unit(inner + h) - unit(inner), axis=1)
    np.testing.assert_allclose(chords, h, rtol=1e-3)


def test_reparameterized_derivatives_match_finite_differences():
    curve = random_catmull_rom(9, n=6)
    unit = arclength.reparameterize(curve, tol=1e-12)
    joins = unit.breakpoints
    s = np.linspace(0.05, unit.length - 0.05, 60)
    s = s[np.min(np.abs(s[:, None] - joins[None, :]), axis=1) > 1e-3]  # C1 curve: skip joins
    h = 1e-5
    np.testing.assert_allclose(unit.derivative(s), (unit(s + h) - unit(s - h)) / (2 * h), atol=1e-6)
    np.testing.assert_allclose(
        unit.derivative(s, 2),
        (unit.derivative(s + h) - unit.derivative(s - h)) / (2 * h),
        atol=1e-4,
    )
    # The second derivative is the curvature vector: normal to the tangent.
    np.testing.assert_allclose(
        np.sum(unit.derivative(s) * unit.derivative(s, 2), axis=1), 0.0, atol=1e-10
    )


def test_reparameterized_circle_is_the_closed_form():
    radius = 2.0
    unit = arclength.reparameterize(curves.NURBS.circle(radius, center=(1.0, 1.0)), tol=1e-12)
    s = np.linspace(0, unit.length, 50)
    a = s / radius
    np.testing.assert_allclose(
        unit(s), 1.0 + radius * np.stack([np.cos(a), np.sin(a)], axis=1), atol=1e-10
    )
    np.testing.assert_allclose(unit.derivative(s), np.stack([-np.sin(a), np.cos(a)], 1), atol=1e-9)
    np.testing.assert_allclose(
        unit.derivative(s, 2), -np.stack([np.cos(a), np.sin(a)], 1) / radius, atol=1e-9
    )


def test_reparameterized_matches_the_splines_unit_speed_adapter():
    points = np.random.default_rng(11).normal(size=(6, 3))
    ours = arclength.reparameterize(curves.CatmullRom(points))
    theirs = splines.UnitSpeedAdapter(
        splines.CatmullRom(
            points, endconditions=[list(points[1] - points[0]), list(points[-1] - points[-2])]
        )
    )
    assert ours.length == pytest.approx(theirs.grid[-1], rel=1e-9)
    s = np.linspace(0.1, ours.length - 0.1, 7)
    np.testing.assert_allclose(ours(s), theirs.evaluate(s), atol=1e-7)


def test_reparameterized_breakpoints_are_the_joins_in_arc_length():
    curve = random_catmull_rom(12, n=5)
    unit = arclength.reparameterize(curve)
    expected = [quad_length(curve, 0.0, u) for u in curve.breakpoints]
    np.testing.assert_allclose(unit.breakpoints, expected, atol=1e-10 * unit.length)
    np.testing.assert_allclose(unit.parameter(unit.breakpoints[1:-1]), [1, 2, 3], atol=1e-8)


def test_reparameterized_cusp_tangent_and_undefined_curvature():
    unit = arclength.reparameterize(Cusp(), tol=1e-12)
    s_cusp = Cusp.F(1.0)
    tangent = unit.derivative(np.array([0.0, s_cusp, unit.length]))
    np.testing.assert_allclose(np.linalg.norm(tangent, axis=1), 1.0, atol=1e-12)
    # Just past the cusp the curve leaves along +x (P'' = (2, 0) there).
    np.testing.assert_allclose(unit.derivative(s_cusp + 1e-6), [1.0, 0.0], atol=1e-2)
    # Near the cusp the curvature grows without bound but stays finite away from it.
    assert np.all(np.isfinite(unit.derivative(s_cusp + np.array([-1e-3, 1e-3]), 2)))
    with pytest.raises(ValueError, match="order must be 0, 1 or 2"):
        unit.derivative(1.0, 3)
    with pytest.raises(ValueError, match="u must lie in the domain"):
        unit(unit.length + 1.0)


def test_reparameterized_curve_that_starts_at_rest():
    # P'(0) = 0 and P''(0) = 6 (P1 - P0) - 4 T0 - 2 T1 = (4, 3): it sets off along (0.8, 0.6).
    start = curves.Hermite([[0, 0], [1, 0.5]], [[0, 0], [1, 0]])
    unit = arclength.reparameterize(start)
    np.testing.assert_allclose(unit.derivative(0.0), [0.8, 0.6], atol=1e-14)
    with pytest.raises(ValueError, match="zero speed"):
        unit.derivative(0.0, 2)
    assert np.all(np.isfinite(unit.derivative(np.linspace(0.01, unit.length, 20), 2)))


def total_variation(curve):
    """Oracle for a 1-D piecewise cubic: its arc length is the sum of |x| changes between the
    turning points, the real roots of each segment's quadratic x'(u)."""
    knots = [*curve.breakpoints]
    for i in range(curve.segments):
        c3, c2, c1, _ = curve.coefficients[:, i, 0]
        for r in np.roots([3 * c3, 2 * c2, c1]):
            if abs(r.imag) < 1e-12 and 0 < r.real < 1:
                knots.append(curve.breakpoints[i] + r.real)
    knots = np.sort(knots)
    return float(np.sum(np.abs(np.diff(curve(knots)[:, 0]))))


@pytest.mark.parametrize("seed", range(6))
def test_a_one_dimensional_curve_that_turns_back_and_forth(seed):
    # Integer keys make repeated values and reversals inside segments (stops with kinks).
    keys = np.random.default_rng(seed).integers(-3, 4, size=7).astype(float)
    curve = curves.CatmullRom(keys)
    exact = total_variation(curve)
    assert arclength.arc_length(curve, tol=1e-12) == pytest.approx(exact, rel=1e-12)
    arc = arclength.ArcLength(curve, tol=1e-11)
    assert arc.length == pytest.approx(exact, rel=1e-11)
    s = np.linspace(0, arc.length, 301)
    np.testing.assert_allclose(arc.arc_length(arc.parameter(s)), s, atol=1e-11 * exact)


def test_closed_curve_and_polyline_lengths():
    square = curves.Polyline([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]])
    arc = arclength.ArcLength(square)
    assert arc.length == pytest.approx(4.0, rel=1e-14)
    np.testing.assert_allclose(
        square(arc.parameter(np.array([0.5, 1.5, 2.5, 3.5]))),
        [[0.5, 0], [1, 0.5], [0.5, 1], [0, 0.5]],
        atol=1e-12,
    )
    loop = curves.CatmullRom(np.random.default_rng(3).normal(size=(6, 3)), closed=True)
    assert arclength.ArcLength(loop).length == pytest.approx(quad_length(loop), rel=1e-10)


def test_tables_never_change_the_callers_arrays():
    u = np.linspace(0, 1, 5)
    s = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    table = arclength.ArcLengthTable.from_entries(u, s)
    assert u.flags.writeable and s.flags.writeable
    assert not table.u.flags.writeable and not table.s.flags.writeable
    u[1] = 0.2  # the table keeps its own copy
    assert table.u[1] == 0.25
