"""Tests of motionlib.coaster: the closed track, speed from energy, the cart's frames, the ride.

Oracles: scipy's periodic CubicSpline (the track), scipy quad and solve_ivp (time along the
lap), closed forms (free fall, constant braking, a flat circle's lean atan(v^2 / (g R)), the
g-forces at the bottom and top of a vertical loop) and hypothesis properties on random closed
tracks (energy conserved, v continuous at phase changes, frames orthonormal and never flipping).
"""

from __future__ import annotations

import numpy as np
import pytest
from _curvetools import left_derivative
from hypothesis import example, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import CubicSpline

from motionlib import coaster, curves, frames
from motionlib.coaster import G


class Circle:
    """An exact circle of radius r about the origin, in the xy plane (flat) or xz (a loop)."""

    def __init__(self, radius=20.0, plane="xy", height=0.0):
        self.r, self.plane, self.height = radius, plane, height
        self.domain = (0.0, 2 * np.pi)

    def __call__(self, u):
        return self.derivative(u, 0)

    def derivative(self, u, order=1):
        u = np.asarray(u, dtype=float)
        k = order % 4
        a = self.r * [np.cos(u), -np.sin(u), -np.cos(u), np.sin(u)][k]
        b = self.r * [np.sin(u), np.cos(u), -np.sin(u), -np.cos(u)][k]
        zero = np.zeros_like(u)
        lift = self.height + zero if order == 0 else zero
        if self.plane == "xy":
            return np.stack([a, b, lift], axis=-1)
        # A vertical loop: u = 0 at the bottom, going forward along +x.
        return np.stack([b, zero, -a + (self.r if order == 0 else 0) + lift], axis=-1)


class Crest:
    """An open hill z = -x^2 / (2 rho) (curvature 1 / rho at its top) along x, bending
    sideways as y = lean x^2 (planar for lean = 0)."""

    def __init__(self, rho=10.0, half_width=6.0, lean=0.0):
        self.rho, self.lean = rho, lean
        self.domain = (-half_width, half_width)

    def __call__(self, u):
        return self.derivative(u, 0)

    def derivative(self, u, order=1):
        u = np.asarray(u, dtype=float)
        zero = np.zeros_like(u)
        x = [u, 1 + zero, zero, zero][min(order, 3)]
        z = [-(u**2) / (2 * self.rho), -u / self.rho, -1 / self.rho + zero, zero][min(order, 3)]
        y = self.lean * np.stack([u**2, 2 * u, 2 + zero, zero])[min(order, 3)]
        return np.stack([x, y, z], axis=-1)


#: A small coaster: station, a lift to 20 m, a drop, a turn, a hill and the way home.
POINTS = np.array(
    [
        [0, 0, 1],
        [15, 0, 3],
        [30, 0, 14],
        [40, 0, 20],
        [50, 3, 14],
        [60, 8, 3],
        [72, 16, 4],
        [76, 30, 8],
        [64, 40, 6],
        [48, 38, 9],
        [32, 40, 4],
        [14, 36, 2],
        [-4, 26, 1.5],
        [-10, 10, 1],
    ],
    dtype=float,
)


@pytest.fixture(scope="module")
def ride():
    return coaster.Ride(coaster.closed_track(POINTS), lift_speed=3.0, brake_length=25.0)


def random_track(seed: int, hill: tuple[float, float] = (6.0, 10.0)) -> np.ndarray:
    """Points on a wobbly loop of radius 35 to 50 m, low hills and one lift hill.

    With the default hill heights the rider stays pressed into the seat all the way round
    (more than 0.2 g, for lift speeds up to 6 m/s); taller hills make crests with airtime.
    """
    rng = np.random.default_rng(seed)
    n = int(rng.integers(8, 13))
    step = 2 * np.pi / n
    angle = step * (np.arange(n) + rng.uniform(-0.2, 0.2, n))
    radius = rng.uniform(35, 50) * (1 + rng.uniform(-0.15, 0.15, n))
    z = rng.uniform(1, 3, n)
    z[int(rng.integers(n))] += rng.uniform(*hill)
    return np.column_stack([radius * np.cos(angle), radius * np.sin(angle), z])


# --------------------------------------------------------------------------------------------
# The track
# --------------------------------------------------------------------------------------------


def test_closed_track_is_scipys_periodic_cubic_spline_through_the_points():
    track = coaster.closed_track(POINTS)
    n = len(POINTS)
    assert track.domain == (0.0, float(n))
    oracle = CubicSpline(np.arange(n + 1), np.vstack([POINTS, POINTS[:1]]), bc_type="periodic")
    u = np.linspace(0, n, 777)
    np.testing.assert_allclose(track(u), oracle(u), atol=1e-10)
    np.testing.assert_allclose(track.derivative(u, 2), oracle(u, 2), atol=1e-9)
    np.testing.assert_allclose(track(np.arange(n, dtype=float)), POINTS, atol=1e-12)


def test_closed_track_is_c2_at_its_joins_and_around_the_loop():
    track = coaster.closed_track(POINTS)
    for j in range(1, len(POINTS)):
        for order in (0, 1, 2):
            np.testing.assert_allclose(
                left_derivative(track, float(j), order), track.derivative(float(j), order),
                atol=1e-9,
            )  # fmt: skip
    lo, hi = track.domain
    for order in (0, 1, 2):
        np.testing.assert_allclose(
            track.derivative(lo, order), track.derivative(hi, order), atol=1e-9
        )


def test_closed_track_rejects_too_few_or_planar_points():
    with pytest.raises(ValueError, match="at least 4 points"):
        coaster.closed_track(POINTS[:3])
    with pytest.raises(ValueError, match="dimension"):
        coaster.closed_track(POINTS[:, :2])
    with pytest.raises(ValueError, match="finite"):
        coaster.closed_track(np.where(POINTS == 20, np.nan, POINTS))


# --------------------------------------------------------------------------------------------
# Speed
# --------------------------------------------------------------------------------------------


def test_free_fall_speed_closed_forms_and_energy():
    assert coaster.free_fall_speed(0.0, 20.0) == pytest.approx(np.sqrt(2 * G * 20))
    assert coaster.free_fall_speed(20.0, 20.0, lift_speed=3.0) == pytest.approx(3.0)
    h = np.linspace(-5, 20, 11)
    v = coaster.free_fall_speed(h, 20.0, lift_speed=3.0, g=9.0)
    np.testing.assert_allclose(v**2 / 2 + 9.0 * h, 3.0**2 / 2 + 9.0 * 20, rtol=1e-13)


def test_free_fall_speed_rejects_climbing_above_the_top_and_bad_arguments():
    with pytest.raises(ValueError, match="cannot climb above"):
        coaster.free_fall_speed([0.0, 21.0], 20.0)
    with pytest.raises(ValueError, match="lift_speed must be at least 0"):
        coaster.free_fall_speed(0.0, 20.0, lift_speed=-1)
    with pytest.raises(ValueError, match="g must be positive"):
        coaster.free_fall_speed(0.0, 20.0, g=0)
    with pytest.raises(ValueError, match="height must be finite"):
        coaster.free_fall_speed([0.0, np.nan], 20.0)


def test_brake_speed_has_v_squared_linear_in_distance_from_end_to_end():
    s = np.linspace(100, 130, 31)
    v = coaster.brake_speed(s, 100, 130, 20.0, 4.0)
    assert v[0] == pytest.approx(20.0) and v[-1] == pytest.approx(4.0)
    np.testing.assert_allclose(np.diff(v**2, 2), 0, atol=1e-10)
    # constant deceleration: a = (v_e^2 - v_b^2) / (2 d) everywhere, so v dv/ds is constant
    np.testing.assert_allclose(np.gradient(v**2, s) / 2, (16 - 400) / 60, rtol=1e-10)


def test_brake_speed_rejects_bad_sections():
    with pytest.raises(ValueError, match="end must lie after start"):
        coaster.brake_speed(5, 10, 10, 1, 1)
    with pytest.raises(ValueError, match="braking section"):
        coaster.brake_speed([9.0], 10, 20, 5, 1)
    with pytest.raises(ValueError, match="start_speed must be at least 0"):
        coaster.brake_speed(12, 10, 20, -5, 1)


# --------------------------------------------------------------------------------------------
# Felt acceleration and the cart's frames: closed forms
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("radius, v", [(20.0, 10.0), (8.0, 15.0), (50.0, 3.0)])
def test_on_a_flat_circle_the_cart_leans_by_atan_v2_over_gR(radius, v):
    circle = Circle(radius)
    u = np.linspace(0, 2 * np.pi, 37)
    cart = coaster.cart_frames(circle, u, v)
    lean = np.arccos(np.clip(cart.normal[:, 2], -1, 1))
    np.testing.assert_allclose(lean, np.arctan(v**2 / (G * radius)), atol=1e-12)
    # it leans inward: the up's horizontal part points at the centre
    inward = -circle(u) / radius
    assert np.all(np.einsum("ij,ij->i", cart.normal, inward) > 0)
    felt = coaster.felt_acceleration(circle, u, v)
    np.testing.assert_allclose(np.linalg.norm(felt, axis=1), np.hypot(G, v**2 / radius))
    # nothing across the track is left sideways: the felt acceleration lies in (T, up)
    np.testing.assert_allclose(np.einsum("ij,ij->i", felt, cart.binormal), 0, atol=1e-12)


def test_in_a_vertical_loop_the_up_points_to_the_centre_and_g_is_the_closed_form():
    radius, v = 10.0, 14.0
    loop = Circle(radius, plane="xz")
    u = np.array([0.0, np.pi / 2, np.pi])  # bottom, side, top
    cart = coaster.cart_frames(loop, u, v)
    np.testing.assert_allclose(cart.normal[0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(cart.normal[2], [0, 0, -1], atol=1e-12)
    felt = coaster.felt_acceleration(loop, u, v)
    up_g = np.einsum("ij,ij->i", felt, cart.normal) / G
    assert up_g[0] == pytest.approx(1 + v**2 / (G * radius))
    assert up_g[2] == pytest.approx(v**2 / (G * radius) - 1)


def test_a_crest_taken_fast_keeps_the_cart_upright_with_negative_g():
    """Airtime: across the crest the felt acceleration turns from up to down through zero;
    the cart must not flip over (the naive normalize(felt) does)."""
    crest = Crest(rho=10.0, half_width=12.0)
    u = np.linspace(*crest.domain, 201)
    v = 14.0  # v^2 / rho = 19.6 > g: the rider is lifted over the top
    cart = coaster.cart_frames(crest, u, v)
    assert np.all(cart.normal[:, 2] > 0)
    assert np.all(np.einsum("ij,ij->i", cart.normal[:-1], cart.normal[1:]) > 0.99)
    felt = coaster.felt_acceleration(crest, 0.0, v)
    assert felt @ cart.normal[100] / G == pytest.approx(1 - v**2 / (G * 10.0))
    naive = felt / np.linalg.norm(felt)
    assert naive[2] < 0  # what the cart would do if it simply followed the felt direction


def test_a_crest_that_also_turns_a_little_does_not_roll_the_cart_over():
    """Zero-lateral banking would roll the cart over here (the felt acceleration swings from
    up through the side to down while feeble); the feeble stretch is bridged instead."""
    crest = Crest(rho=10.0, half_width=12.0, lean=0.005)
    u = np.linspace(*crest.domain, 301)
    cart = coaster.cart_frames(crest, u, 14.0)
    upright = frames.from_tangent_up(cart.tangent, (0, 0, 1))
    lean = np.degrees(np.abs(frames.roll_angle(cart, upright)))
    assert np.max(lean) < 45
    assert np.all(np.einsum("ij,ij->i", cart.normal[:-1], cart.normal[1:]) > 0.99)


def test_cart_frames_are_orthonormal_right_handed_with_the_tangent_forward():
    track = coaster.closed_track(POINTS)
    u = np.linspace(*track.domain, 400)
    cart = coaster.cart_frames(track, u, 12.0)
    m = cart.matrices()
    np.testing.assert_allclose(
        m.transpose(0, 2, 1) @ m, np.broadcast_to(np.eye(3), m.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(m), 1, atol=1e-12)
    d1 = track.derivative(u)
    np.testing.assert_allclose(cart.tangent, d1 / np.linalg.norm(d1, axis=1)[:, None], atol=1e-12)
    one = coaster.cart_frames(track, 2.5, 12.0)
    assert one.tangent.shape == (3,) and one.normal.shape == (3,)


def test_felt_acceleration_adds_the_tangential_rate():
    circle = Circle(20.0)
    u = np.array([0.3, 1.1])
    plain = coaster.felt_acceleration(circle, u, 5.0)
    pushed = coaster.felt_acceleration(circle, u, 5.0, acceleration=[2.0, -1.0])
    tangent = circle.derivative(u) / 20.0
    np.testing.assert_allclose(pushed - plain, [[2.0], [-1.0]] * tangent, atol=1e-12)
    assert coaster.felt_acceleration(circle, 0.3, 5.0).shape == (3,)


def test_cart_frames_and_felt_acceleration_reject_bad_input():
    track = coaster.closed_track(POINTS)
    with pytest.raises(ValueError, match="must be a curve"):
        coaster.cart_frames(POINTS, [0.0], 1.0)
    with pytest.raises(ValueError, match="3-D track"):
        coaster.cart_frames(curves.NURBS.circle(5.0), [0.0, 0.1], 1.0)
    with pytest.raises(ValueError, match="one speed per sample"):
        coaster.cart_frames(track, [0.0, 0.1, 0.2], [1.0, 2.0])
    with pytest.raises(ValueError, match="non-negative"):
        coaster.cart_frames(track, [0.0, 0.1], -1.0)
    with pytest.raises(ValueError, match="g must be positive"):
        coaster.cart_frames(track, [0.0, 0.1], 1.0, g=-9.81)
    with pytest.raises(ValueError, match="domain"):
        coaster.cart_frames(track, [0.0, 99.0], 1.0)
    with pytest.raises(ValueError, match="acceleration must be a number or one value"):
        coaster.felt_acceleration(track, [0.0, 0.1], 1.0, acceleration=[1.0, 2.0, 3.0])


# --------------------------------------------------------------------------------------------
# The ride
# --------------------------------------------------------------------------------------------


def test_the_lift_ends_at_the_highest_point_of_the_track(ride):
    u = np.linspace(*ride.track.domain, 20001)
    assert ride.top_height >= ride.track(u)[:, 2].max() - 1e-12
    top_u = ride.parameter(ride.top)
    assert ride.track.derivative(top_u)[2] == pytest.approx(0, abs=1e-8)
    assert ride.height(ride.top) == pytest.approx(ride.top_height, abs=1e-9)


def test_speed_is_continuous_at_every_phase_change(ride):
    eps = 1e-7
    for s in (ride.top, ride.brake_start):
        before, after = ride.speed([s - eps, s + eps])
        assert after == pytest.approx(before, abs=1e-5)
    assert ride.speed(ride.length) == pytest.approx(ride.speed(0.0))
    assert ride.speed(0.0) == ride.lift_speed
    assert list(ride.phase([0.0, ride.top + eps, ride.brake_start + eps])) == [0, 1, 2]
    assert coaster.PHASES[ride.phase(ride.length)] == "brake"


def test_energy_is_conserved_in_free_fall_and_speed_is_constant_on_the_lift(ride):
    s = np.linspace(ride.top, ride.brake_start, 500, endpoint=False)
    v, h = ride.speed(s), ride.height(s)
    energy = v**2 / 2 + G * h
    np.testing.assert_allclose(energy, ride.lift_speed**2 / 2 + G * ride.top_height, rtol=1e-12)
    np.testing.assert_allclose(ride.speed(np.linspace(0, ride.top, 50, endpoint=False)), 3.0)


def test_time_along_the_lap_matches_scipy_quad(ride):
    s = np.array([0.0, 0.5 * ride.top, ride.top, 90.0, 150.0, ride.brake_start, ride.length])
    expected = [
        quad(lambda x: 1 / ride.speed(x), 0, b, points=[p for p in (ride.top, ride.brake_start) if p < b], limit=400)[0]
        for b in s
    ]  # fmt: skip
    np.testing.assert_allclose(ride.time(s), expected, rtol=1e-9, atol=1e-9)
    assert ride.lap_time == pytest.approx(expected[-1], rel=1e-9)


def test_closed_forms_of_time_on_the_lift_and_the_brakes(ride):
    assert ride.time(ride.top) == pytest.approx(ride.top / ride.lift_speed)
    v_b = ride.speed(ride.brake_start)
    braking = ride.time(ride.length) - ride.time(ride.brake_start)
    assert braking == pytest.approx(2 * ride.brake_length / (v_b + ride.lift_speed))


def test_distance_solves_ds_dt_equals_v_like_solve_ivp(ride):
    t = np.linspace(0, ride.lap_time, 61)[:-1]
    solution = solve_ivp(
        lambda _, s: [ride.speed(np.clip(s[0], 0, ride.length))],
        (0, t[-1]), [0.0], t_eval=t, rtol=1e-11, atol=1e-11, max_step=0.5,
    )  # fmt: skip
    np.testing.assert_allclose(ride.distance(t), solution.y[0], atol=1e-6)


def test_distance_inverts_time_and_wraps_into_the_next_lap(ride):
    s = np.linspace(0, ride.length, 301)[:-1]
    np.testing.assert_allclose(ride.distance(ride.time(s)), s, atol=1e-9)
    np.testing.assert_allclose(ride.distance(ride.time(s) + ride.lap_time), s, atol=1e-8)
    assert ride.distance(0.0) == 0.0


def test_acceleration_is_the_time_derivative_of_speed(ride):
    t = np.linspace(0.2, ride.lap_time - 0.2, 4001)
    s = ride.distance(t)
    numeric = np.gradient(ride.speed(s), t)
    inside = np.ones_like(t, dtype=bool)
    for edge in (ride.top, ride.brake_start):  # a kink in v: skip its neighbours
        inside &= np.abs(s - edge) > 1.0
    np.testing.assert_allclose(ride.acceleration(s)[inside], numeric[inside], atol=2e-3)


def test_g_forces_closed_forms(ride):
    s = np.linspace(0, ride.length, 800, endpoint=False)
    g = ride.g_forces(s)
    phase = ride.phase(s)
    # The track banks exactly wherever the rider is firmly pressed (and nearly elsewhere).
    firm = np.hypot(g[:, 1], g[:, 2]) >= coaster.FEEBLE
    assert firm.mean() > 0.9
    np.testing.assert_allclose(g[firm, 2], 0, atol=1e-10)
    assert np.all(np.abs(g[:, 2]) < coaster.FEEBLE)
    # In free fall nothing pushes along the track: gravity's pull is the whole dv/dt.
    np.testing.assert_allclose(g[phase == 1, 0], 0, atol=1e-10)
    # On the lift the chain holds the cart against gravity: forward g = sin(slope) = T_z.
    lift = phase == 0
    np.testing.assert_allclose(g[lift, 0], ride.frames(s[lift]).tangent[:, 2], atol=1e-12)
    brake = phase == 2
    k = (ride.lift_speed**2 - ride.speed(ride.brake_start) ** 2) / ride.brake_length
    tz = ride.frames(s[brake]).tangent[:, 2]
    np.testing.assert_allclose(g[brake, 0], k / 2 / G + tz, atol=1e-12)


def test_an_upright_unbanked_cart_feels_sideways_g_in_the_turns(ride):
    s = np.linspace(0, ride.length, 400, endpoint=False)
    u = ride.parameter(s)
    upright = frames.rotation_minimizing(ride.track, u, normal0=(0, 0, 1))
    sideways = ride.g_forces(s, frames=upright)[:, 2]
    assert np.max(np.abs(sideways)) > 0.3
    with pytest.raises(ValueError, match="one frame per arc length"):
        ride.g_forces(s, frames=frames.rotation_minimizing(ride.track, u[:10]))


def test_ride_frames_do_not_depend_on_which_samples_are_asked_for(ride):
    s = np.linspace(0, ride.length, 97)
    everything = ride.frames(s)
    backwards = ride.frames(s[::-1])
    np.testing.assert_allclose(backwards.normal[::-1], everything.normal, atol=1e-12)
    sparse = ride.frames(s[::8])
    np.testing.assert_allclose(sparse.normal, everything.normal[::8], atol=1e-12)
    one = ride.frames(float(s[5]))
    np.testing.assert_allclose(one.normal, everything.normal[5], atol=1e-12)


def test_follow_gives_the_animation_frames_of_one_lap(ride):
    motion = ride.follow(fps=4)
    assert motion.times[0] == 0 and motion.times[-1] <= ride.lap_time
    assert len(motion.times) == int(np.floor(ride.lap_time * 4)) + 1
    np.testing.assert_allclose(motion.s, ride.distance(motion.times))
    np.testing.assert_allclose(motion.speed, ride.speed(motion.s))
    np.testing.assert_allclose(motion.positions, ride.position(motion.s), atol=1e-12)
    np.testing.assert_allclose(motion.orientations.to_matrix(), motion.matrices(), atol=1e-9)
    longer = ride.follow(fps=1, duration=2.5 * ride.lap_time)
    assert np.sum(np.diff(longer.s) < 0) == 2  # two returns to the station


def test_a_track_whose_highest_point_is_its_start_has_no_lift():
    angle = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    points = np.column_stack([40 * np.cos(angle), 40 * np.sin(angle), 10 + 8 * np.cos(angle)])
    ride = coaster.Ride(coaster.closed_track(points), lift_speed=2.0)  # symmetric about u = 0
    assert ride.top == pytest.approx(0.0, abs=1e-9) and ride.top_height == pytest.approx(18.0)
    assert ride.phase(1e-6) == 1 and ride.time(1e-6) < 1e-6
    assert ride.speed(0.0) == pytest.approx(2.0) and ride.speed(ride.length) == pytest.approx(2.0)


def test_a_flat_circular_ride_goes_round_at_the_lift_speed():
    ride = coaster.Ride(Circle(30.0, height=5.0), lift_speed=8.0, brake_length=10.0)
    s = np.linspace(0, ride.length, 50)
    np.testing.assert_allclose(ride.speed(s), 8.0, rtol=1e-12)
    assert ride.lap_time == pytest.approx(2 * np.pi * 30 / 8)
    lean = np.arccos(ride.frames(s).normal[:, 2])
    np.testing.assert_allclose(lean, np.arctan(64 / (G * 30)), atol=1e-10)
    np.testing.assert_allclose(ride.g_forces(s)[:, 1], np.hypot(1, 64 / (G * 30)), rtol=1e-10)


def test_a_vertical_loop_ride_pulls_one_plus_v2_over_gR_at_the_bottom():
    """The lift climbs the first half of a circular loop (too slowly to be pressed into the
    seat at the top: the rider hangs in the restraints there, at v^2 / (g R) - 1 < 0 g, head
    still toward the centre), then the cart falls down the second half."""
    radius, lift = 10.0, 9.0
    ride = coaster.Ride(Circle(radius, plane="xz"), lift_speed=lift, brake_length=5.0)
    assert ride.top == pytest.approx(np.pi * radius)
    assert ride.top_height == pytest.approx(2 * radius)
    bottom = ride.g_forces(0.0)
    assert bottom[1] == pytest.approx(1 + lift**2 / (G * radius))
    np.testing.assert_allclose(ride.frames(0.0).normal, [0, 0, 1], atol=1e-12)
    top = ride.g_forces(ride.top)
    assert top[1] == pytest.approx(lift**2 / (G * radius) - 1)
    np.testing.assert_allclose(ride.frames(ride.top).normal, [0, 0, -1], atol=1e-9)
    quarter = 1.5 * np.pi * radius  # halfway down, at the height of the centre
    v = np.sqrt(lift**2 + 2 * G * radius)
    assert ride.speed(quarter) == pytest.approx(v)
    assert ride.g_forces(quarter)[1] == pytest.approx(v**2 / (G * radius))  # gravity is along T


def test_ride_rejects_bad_tracks_and_arguments():
    track = coaster.closed_track(POINTS)
    with pytest.raises(ValueError, match="must be closed"):
        coaster.Ride(curves.CatmullRom(POINTS))
    with pytest.raises(ValueError, match="3-D curve"):
        coaster.Ride(curves.NURBS.circle(5.0))
    with pytest.raises(ValueError, match="must be a curve"):
        coaster.Ride(POINTS)
    with pytest.raises(ValueError, match="lift_speed must be positive"):
        coaster.Ride(track, lift_speed=0)
    with pytest.raises(ValueError, match="brake_length must be positive and shorter"):
        coaster.Ride(track, brake_length=1e6)
    with pytest.raises(ValueError, match="brake_length must be positive"):
        coaster.Ride(track, brake_length=0)
    with pytest.raises(ValueError, match="samples must be an integer"):
        coaster.Ride(track, samples=3)


def test_a_lap_that_would_end_upside_down_is_an_error():
    """A crest that is also a hard turn: the felt acceleration turns by a right angle while
    the rider is still pressed, then reverses while feeble; no up both banks and stays on
    the seat's side, and the cart would come back to the station inverted."""
    points = [[0, 0, 1], [14, 0, 2], [26, 0, 10], [36, 0, 19], [46, 0, 24], [57, 0, 20],
              [68, 2, 9], [80, 6, 3], [94, 18, 4], [98, 36, 8], [88, 52, 10], [70, 58, 7],
              [52, 58, 5], [36, 60, 7], [20, 64, 4], [4, 60, 3], [-8, 48, 4], [-14, 30, 3],
              [-10, 14, 2]]  # fmt: skip
    with pytest.raises(ValueError, match=r"upside down.*s = \d"):
        coaster.Ride(coaster.closed_track(points), lift_speed=3.0, brake_length=40.0)


def test_ride_queries_reject_bad_arc_lengths_and_times(ride):
    with pytest.raises(ValueError, match="one lap"):
        ride.speed([0.0, ride.length + 1])
    with pytest.raises(ValueError, match="one lap"):
        ride.frames(-1.0)
    with pytest.raises(ValueError, match="s must be finite"):
        ride.height([np.nan])
    with pytest.raises(ValueError, match="t must be non-negative"):
        ride.distance([-0.5])
    with pytest.raises(ValueError, match="fps must be positive"):
        ride.follow(fps=0)
    with pytest.raises(ValueError, match="1-D"):
        ride.time(np.zeros((2, 2)))


# --------------------------------------------------------------------------------------------
# Properties on random tracks
# --------------------------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), lift=st.floats(1.0, 6.0))
@example(seed=17003608, lift=6.0)  # the station is feeble: the lap closed 0.011 off
@example(seed=18080, lift=1.0)  # a crest of 0.04 g: airtime, the cart keeps its side
def test_random_rides_conserve_energy_keep_v_continuous_and_never_flip(seed, lift):
    ride = coaster.Ride(coaster.closed_track(random_track(seed)), lift_speed=lift, samples=512)
    s = np.linspace(0, ride.length, 1500)
    v, h, phase = ride.speed(s), ride.height(s), ride.phase(s)
    fall = phase == 1
    energy = v[fall] ** 2 / 2 + G * h[fall]
    np.testing.assert_allclose(energy, lift**2 / 2 + G * ride.top_height, rtol=1e-10)
    assert np.max(np.abs(np.diff(v))) < 1.0  # no jumps at 0.17 m steps
    cart = ride.frames(s)
    m = cart.matrices()
    np.testing.assert_allclose(
        m.transpose(0, 2, 1) @ m, np.broadcast_to(np.eye(3), m.shape), atol=1e-10
    )
    np.testing.assert_allclose(np.linalg.det(m), 1, atol=1e-10)
    assert np.min(np.einsum("ij,ij->i", cart.normal[:-1], cart.normal[1:])) > 0.9  # no flips
    felt = ride.g_forces(s)
    across = np.linalg.norm(felt[:, 1:], axis=1)
    firm = across >= coaster.FEEBLE
    assert firm.any()
    assert np.min(felt[firm, 1]) > 0  # firmly pressed: into the seat, never out of it
    # Feeble (a crest near weightlessness): the cart keeps its side rather than flip over,
    # so the rider may float out of the seat, but by less than the feeble share of g.
    assert np.min(felt[~firm, 1], initial=0.0) > -coaster.FEEBLE
    np.testing.assert_allclose(cart.normal[0], cart.normal[-1], atol=1e-6)  # a lap closes
