"""The reference answers of exercise set 04 against independent oracles.

The answers in solutions/04_path_following.ipynb are written with numpy alone; motionlib.frames
and motionlib.coaster implement the same constructions another way (and are tested against
closed forms in test_frames*.py and test_coaster.py). Here each reference answer is compared
with them, and with closed forms, on random curves, so that a wrong reference cannot grade
students.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from _curvetools import Helix

from motionlib import arclength, coaster, curves, easing, frames
from motionlib.viz import paths as pictures

NOTEBOOK = Path(__file__).parent.parent / "solutions" / "04_path_following.ipynb"


@pytest.fixture(scope="module")
def answers():
    """The setup and answer cells of the solutions notebook, run in one namespace."""
    nb = json.loads(NOTEBOOK.read_text())
    namespace: dict = {}
    for cell in nb["cells"]:
        tags = cell["metadata"].get("tags", [])
        if cell["cell_type"] == "code" and ("setup" in tags or "answer" in tags):
            exec("".join(cell["source"]), namespace)
    return namespace


def random_spline(rng, count=7):
    """A clamped cubic B-spline through random 3-D control points: a generic space curve."""
    return curves.BSpline(rng.normal(size=(count, 3)) * [3.0, 3.0, 2.0], degree=3)


def samples(curve, u):
    return [np.asarray(curve.derivative(u, k), dtype=float) for k in (1, 2, 3)]


@pytest.mark.parametrize("seed", range(5))
def test_frenet_frame_and_curvature_match_frames_frenet(answers, seed):
    rng = np.random.default_rng(seed)
    curve = random_spline(rng)
    u = np.sort(rng.uniform(0.05, 0.95, 12))
    oracle = frames.frenet(curve, u)
    assert not oracle.degenerate.any()
    d1, d2, d3 = samples(curve, u)
    np.testing.assert_allclose(answers["frenet_frame"](d1, d2), oracle.matrices(), atol=1e-10)
    kappa, tau = answers["curvature_torsion"](d1, d2, d3)
    np.testing.assert_allclose(kappa, oracle.curvature, rtol=1e-9)
    np.testing.assert_allclose(tau, oracle.torsion, rtol=1e-8, atol=1e-12)


@pytest.mark.parametrize(("a", "b"), [(2.0, 1.0), (1.0, -0.5), (0.5, 3.0)])
def test_curvature_torsion_of_a_helix_is_the_closed_form(answers, a, b):
    helix = Helix(a, b)
    u = np.linspace(0, 6, 7)
    kappa, tau = answers["curvature_torsion"](*samples(helix, u))
    np.testing.assert_allclose(kappa, a / (a**2 + b**2), rtol=1e-12)
    np.testing.assert_allclose(tau, b / (a**2 + b**2), rtol=1e-12)


def test_steady_frenet_keeps_the_side_of_the_first_normal(answers):
    # (u, sin u, 0): the Frenet normal is sign(-sin u) times the left perpendicular of T; the
    # steady one keeps the sign it has at the first sample, over three inflections.
    u = np.linspace(-2.5, 7.5, 200)
    u = u[np.abs(np.sin(u)) > 0.05]
    d1 = np.column_stack([np.ones_like(u), np.cos(u), 0 * u])
    d2 = np.column_stack([0 * u, -np.sin(u), 0 * u])
    m = answers["steady_frenet"](d1, d2)
    t = d1 / np.linalg.norm(d1, axis=1)[:, None]
    left = np.column_stack([-t[:, 1], t[:, 0], 0 * u])
    np.testing.assert_allclose(m[:, :, 1], np.sign(-np.sin(u[0])) * left, atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(m), 1.0, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_rmf_step_matches_frames_rotation_minimizing(answers, seed):
    rng = np.random.default_rng(seed)
    curve = random_spline(rng)
    u = np.linspace(0.0, 1.0, 60)
    oracle = frames.rotation_minimizing(curve, u, normal0=rng.normal(size=3))
    x, t, r = oracle.positions, oracle.tangent, oracle.normal
    step = answers["rmf_step"](x[:-1], t[:-1], r[:-1], x[1:], t[1:])
    np.testing.assert_allclose(step, r[1:], atol=1e-10)


def test_rmf_steps_round_a_helix_roll_by_minus_tau_length(answers):
    helix = Helix(2.0, 0.5)
    u = np.linspace(*helix.domain, 2001)
    reference = frames.frenet(helix, u)
    x, t = helix(u), reference.tangent
    r = [reference.normal[0]]
    for k in range(len(u) - 1):
        r.append(
            answers["rmf_step"](
                x[k : k + 1], t[k : k + 1], r[-1][None], x[k + 1 : k + 2], t[k + 1 : k + 2]
            )[0]
        )
    r = np.array(r)
    n, b = reference.normal[-1], reference.binormal[-1]
    roll = np.arctan2(r[-1] @ b, r[-1] @ n)
    length = 2 * np.pi * np.hypot(2.0, 0.5)
    expected = -(0.5 / (2.0**2 + 0.5**2)) * length
    assert abs(np.angle(np.exp(1j * (roll - expected)))) < 1e-6


@pytest.mark.parametrize("seed", range(5))
def test_look_at_frames_match_frames_center_of_interest(answers, seed):
    rng = np.random.default_rng(seed)
    positions = rng.normal(size=(9, 3)) * 4
    coi = rng.normal(size=3)
    up = np.array([0.0, 0.0, 1.0])
    oracle = frames.center_of_interest(curves.Polyline(positions), np.arange(9.0), coi, up)
    got = answers["look_at_frames"](positions, coi, up, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(got, oracle.matrices(), atol=1e-10)
    moving = rng.normal(size=(9, 3))
    oracle = frames.center_of_interest(curves.Polyline(positions), np.arange(9.0), moving, up)
    got = answers["look_at_frames"](positions, moving, up, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(got, oracle.matrices(), atol=1e-10)


def test_look_at_frames_use_the_fallback_when_looking_along_up(answers):
    got = answers["look_at_frames"](
        [[0.0, 0.0, 5.0], [0.0, 0.0, -2.0]], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]
    )
    np.testing.assert_allclose(got[:, :, 0], [[0, 0, -1], [0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(got[:, :, 1], [[0, 1, 0], [0, 1, 0]], atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(got), 1.0)


@pytest.mark.parametrize("seed", range(5))
def test_bank_angles_match_frames_bank_angles(answers, seed):
    rng = np.random.default_rng(seed)
    curve = random_spline(rng)
    u = np.linspace(0.02, 0.98, 40)
    level = frames.rotation_minimizing(curve, u, normal0=(0.0, 0.0, 1.0))
    kappa_n = frames.curvature_vector(curve, u)
    speed = rng.uniform(2, 20, len(u))
    oracle = frames.bank_angles(level, kappa_n, speed, g=9.7, max_angle=1.1)
    got = answers["bank_angles"](level.tangent, level.normal, kappa_n, speed, 9.7, 1.1)
    np.testing.assert_allclose(got, oracle, rtol=1e-9, atol=1e-12)


def test_bank_angle_on_a_flat_circle_is_the_closed_form(answers):
    circle = pictures.Helix(radius=20.0, pitch=0.0, turns=1)  # counter-clockwise: left turns
    u = np.linspace(*circle.domain, 5)
    level = frames.rotation_minimizing(circle, u, normal0=(0.0, 0.0, 1.0))
    got = answers["bank_angles"](
        level.tangent, level.normal, frames.curvature_vector(circle, u), np.full(5, 10.0), 9.81, 1.5
    )
    np.testing.assert_allclose(got, -np.arctan(10.0**2 / (9.81 * 20.0)), rtol=1e-12)


@pytest.mark.parametrize("seed", range(3))
def test_camera_flight_matches_frames_follow_path(answers, seed):
    rng = np.random.default_rng(seed)
    points = np.cumsum(rng.uniform(0.5, 2.0, (6, 3)) * rng.choice([-1, 1], (6, 3)), axis=0)
    normal0 = rng.normal(size=3)
    positions, m = answers["camera_flight"](points, 3.0, 10, normal0)
    path = curves.CatmullRom(points)
    motion = frames.follow_path(path, 3.0, 10, easing=easing.Sine(), normal0=normal0)
    np.testing.assert_allclose(positions, motion.positions, atol=1e-9)
    np.testing.assert_allclose(m, motion.matrices(), atol=1e-9)
    travelled = arclength.ArcLength(path).arc_length(motion.u)
    np.testing.assert_allclose(
        travelled[[0, -1]], [0.0, arclength.ArcLength(path).length], atol=1e-8
    )


@pytest.fixture(scope="module")
def ride():
    return coaster.Ride(
        coaster.closed_track(pictures.COASTER_POINTS), lift_speed=3.0, brake_length=40.0
    )


def test_ride_speed_matches_coaster_ride(answers, ride):
    s = np.linspace(0, ride.length, 1001)
    got = answers["ride_speed"](
        s,
        np.minimum(ride.height(s), ride.top_height),
        ride.length,
        ride.top,
        ride.top_height,
        ride.brake_start,
        float(ride.height(ride.brake_start)),
        ride.lift_speed,
        ride.g,
    )
    np.testing.assert_allclose(got, ride.speed(s), rtol=1e-9, atol=1e-9)


def test_step_arclength_at_constant_speed_is_the_closed_form(answers):
    got = answers["step_arclength"](1.5, 0.25, 40, [0.0, 7.0], [3.0, 3.0], 7.0)
    np.testing.assert_allclose(got, np.mod(1.5 + 0.75 * np.arange(41), 7.0), atol=1e-12)


def test_step_arclength_converges_to_the_ride_time(answers, ride):
    # Euler steps drift by O(dt): at 240 fps the distance after one lap time is within 5 cm of
    # the exact s(t) of Ride.distance, measured from the top of the lift (smooth speed there).
    table_s = np.linspace(0, ride.length, 20001)
    dt, steps = 1 / 240, 240 * 20
    got = answers["step_arclength"](ride.top, dt, steps, table_s, ride.speed(table_s), ride.length)
    exact = ride.distance(ride.time(ride.top) + steps * dt)
    assert abs(got[-1] - exact) < 0.05


@pytest.mark.parametrize("seed", range(3))
def test_cart_frame_matches_coaster_cart_frames(answers, seed):
    rng = np.random.default_rng(seed)
    angle = np.linspace(0, 2 * np.pi, 9, endpoint=False)
    points = np.column_stack([40 * np.cos(angle), 40 * np.sin(angle), rng.uniform(1, 6, 9)])
    track = coaster.closed_track(points)
    u = np.linspace(*track.domain, 120, endpoint=False)
    speed = rng.uniform(3, 15, len(u))
    oracle = coaster.cart_frames(track, u, speed=speed)
    d1 = track.derivative(u)
    got = answers["cart_frame"](
        d1 / np.linalg.norm(d1, axis=1)[:, None],
        frames.curvature_vector(track, u),
        speed,
        coaster.G,
    )
    np.testing.assert_allclose(got, oracle.matrices(), atol=1e-9)


@pytest.mark.parametrize(("drop", "radius", "lift"), [(30.0, 8.0, 0.0), (25.0, 10.0, 4.0)])
def test_loop_g_forces_match_the_felt_acceleration(answers, drop, radius, lift):
    loop = pictures.Loop(radius=radius)
    bottom_v = np.sqrt(lift**2 + 2 * coaster.G * drop)
    top_v = np.sqrt(lift**2 + 2 * coaster.G * (drop - 2 * radius))
    felt = coaster.felt_acceleration(loop, [0.0, np.pi], speed=[bottom_v, top_v])
    ups = coaster.cart_frames(loop, [0.0, np.pi], speed=[bottom_v, top_v]).normal
    expected = np.sum(felt * ups, axis=1) / coaster.G
    np.testing.assert_allclose(
        answers["loop_g_forces"](drop, radius, lift, coaster.G), expected, rtol=1e-9
    )
