"""Tests of motionlib.viz.rotation, the pictures of Lesson 3 (Agg backend, no display).

Every public function runs and returns what it promises: figures with the expected axes and
artists, explorers whose children include their sliders and whose first slider redraws a
different picture, animations with the expected number of frames. Where a picture draws a
number with a known value (the end of a turned vector, a quaternion's components, a constant
slerp speed) it is checked against a closed form or scipy's ``Rotation``. Bad input raises a
``ValueError`` naming the argument.
"""

from __future__ import annotations

import json
import re

import matplotlib

matplotlib.use("Agg")

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pytest
from _livetools import (
    check_live_is_the_fresh_picture,
    check_turned_view_survives_every_control,
    live_session,
)
from _viztools import check_live_matches_static, frame_count
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from scipy.spatial.transform import Rotation

from motionlib import viz
from motionlib.quaternion import Quaternion
from motionlib.viz import _arrows3d as arrows3d
from motionlib.viz import rotation as pictures


def sliders(panel) -> list[widgets.widget_float.FloatSlider]:
    return [w for w in panel.children if isinstance(w, widgets.FloatSlider)]


def rendered(fig) -> np.ndarray:
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def assert_first_slider_redraws(panel):
    """Moving the first slider by three steps draws a new, different picture."""
    before = rendered(plt.gcf())
    first = sliders(panel)[0]
    count = len(plt.get_fignums())
    first.value = first.value + 3 * first.step
    assert len(plt.get_fignums()) == count + 1, "the slider did not draw a new figure"
    after = rendered(plt.gcf())
    assert before.shape != after.shape or np.any(before != after)


def scipy_rotation(q: Quaternion) -> Rotation:
    w, x, y, z = q.wxyz
    return Rotation.from_quat([x, y, z, w])  # scipy keeps the real part last


# ---------------------------------------------------------------------------------------------
# The airplane and Euler angles
# ---------------------------------------------------------------------------------------------


def test_airplane_is_the_body_turned_scaled_and_moved():
    body, colors = pictures.airplane()
    assert body.ndim == 3 and body.shape[1:] == (3, 3) and len(colors) == len(body)
    q = Quaternion.from_axis_angle([1.0, 2.0, -0.5], 1.1)
    moved, _ = pictures.airplane(q, position=(1.0, -2.0, 3.0), scale=2.5)
    expected = (1.0, -2.0, 3.0) + 2.5 * scipy_rotation(q).apply(body.reshape(-1, 3))
    np.testing.assert_allclose(moved.reshape(-1, 3), expected, atol=1e-12)


def test_airplane_points_its_nose_along_x_and_its_left_wing_along_y():
    body, _ = pictures.airplane()
    points = body.reshape(-1, 3)
    assert np.argmax(points[:, 0]) == np.argmax(points @ pictures.NOSE)
    left, _ = pictures.AIRPLANE_PARTS["left wing (+y)"]
    right, _ = pictures.AIRPLANE_PARTS["right wing (-y)"]
    assert left[..., 1].min() >= 0 and right[..., 1].max() <= 0
    assert points[:, 2].max() == pictures.AIRPLANE_PARTS["tail"][0][..., 2].max()


def test_draw_airplane_adds_one_collection():
    _, ax = viz.figure(3, 3, projection="3d")
    polygons = pictures.draw_airplane(ax, Quaternion.identity(), alpha=0.5)
    assert isinstance(polygons, Poly3DCollection) and polygons in ax.collections


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: pictures.airplane([0.0, 0.0, 0.0, 0.0]), "non-zero"),
        (lambda: pictures.airplane(np.eye(4)), "one quaternion"),
        (lambda: pictures.airplane(scale=0.0), "scale"),
        (lambda: pictures.airplane(position=(1.0, 2.0)), "position"),
        (
            lambda: pictures.draw_airplane(plt.figure().add_subplot(projection="3d"), alpha=2),
            "alpha",
        ),
    ],
)
def test_airplane_rejects_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_euler_quaternion_is_scipy_extrinsic_xyz_in_degrees():
    angles = np.array([[30.0, -20.0, 45.0], [170.0, 80.0, -120.0], [0.0, 90.0, 10.0]])
    q = pictures.euler_quaternion(angles)
    expected = Rotation.from_euler("xyz", angles, degrees=True).as_matrix()
    np.testing.assert_allclose(q.to_matrix(), expected, atol=1e-12)


def test_euler_quaternion_rejects_other_shapes():
    with pytest.raises(ValueError, match="angles must be Euler angles"):
        pictures.euler_quaternion([1.0, 2.0])


@pytest.mark.parametrize("angles", [(10.0, 25.0, -70.0), (-120.0, -60.0, 33.0), (5.0, 89.0, 1.0)])
def test_gimbal_axes_are_the_axes_each_angle_turns_about(angles):
    """Oracle: the rotation R(angle + h) R(angle)^T of a small step h of one angle (scipy)."""
    axes = pictures.gimbal_axes(angles)
    for k in range(3):
        step = np.zeros(3)
        step[k] = 1e-6
        a, b = (Rotation.from_euler("xyz", np.add(angles, d), degrees=True) for d in (0, step))
        turn = (b * a.inv()).as_rotvec()
        np.testing.assert_allclose(turn / np.linalg.norm(turn), axes[k], atol=1e-6)
    np.testing.assert_allclose(np.linalg.det(axes), np.cos(np.radians(angles[1])), atol=1e-12)


def test_gimbal_lock_puts_the_roll_axis_on_the_yaw_axis():
    roll, _, yaw = pictures.gimbal_axes([20.0, 90.0, 50.0])
    np.testing.assert_allclose(roll, -yaw, atol=1e-12)
    with pytest.raises(ValueError, match="one triple"):
        pictures.gimbal_axes([[0.0, 0.0, 0.0]] * 2)


def test_euler_explorer_has_three_sliders_and_its_first_redraws():
    panel = pictures.euler_explorer()
    assert isinstance(panel, widgets.interactive)
    assert [s.description for s in sliders(panel)] == ["roll (x)", "pitch (y)", "yaw (z)"]
    ax = plt.gcf().axes[0]
    assert len(ax.collections) >= 4  # the airplane and three axis arrows
    assert_first_slider_redraws(panel)


def test_euler_explorer_says_gimbal_lock_at_90_degrees():
    panel = pictures.euler_explorer()
    sliders(panel)[1].value = 90.0
    assert "GIMBAL LOCK" in plt.gcf().axes[0].get_title()
    sliders(panel)[1].value = 45.0
    assert "GIMBAL LOCK" not in plt.gcf().axes[0].get_title()


def test_euler_path_figure_slerp_speed_is_the_angle_of_the_turn():
    fig = pictures.euler_path_figure()
    sphere, speed = fig.axes
    assert sphere.name == "3d" and len(speed.lines) == 2
    euler_speed, slerp_speed = (line.get_ydata() for line in speed.lines)
    np.testing.assert_allclose(slerp_speed, np.pi / 2, rtol=1e-9)  # (0,0,0) to (90,90,90): 90 deg
    assert euler_speed.max() > 1.5 * slerp_speed.max()
    labels = [line.get_label() for line in sphere.lines]
    assert {"Euler angles: nose", "Euler angles: fin", "slerp: nose", "slerp: fin"} <= set(labels)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"start": [0.0, 0.0]}, "start"),
        ({"end": [np.nan, 0, 0]}, "end"),
        ({"samples": 2}, "samples"),
    ],
)
def test_euler_path_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.euler_path_figure(**kwargs)


def test_euler_slerp_animation_has_the_frames_asked_for():
    html = pictures.euler_slerp_animation([0.0, 0.0, 0.0], [0.0, 0.0, 90.0], frames=4)
    assert frame_count(html) == 4
    assert not plt.get_fignums(), "the animation's figure should be closed"


@pytest.mark.parametrize("frames", [1, 61, 2.5, True])
def test_animations_reject_bad_frame_counts(frames):
    with pytest.raises(ValueError, match="frames"):
        pictures.euler_slerp_animation(frames=frames)
    with pytest.raises(ValueError, match="frames"):
        pictures.flight_animation(frames=frames)


# ---------------------------------------------------------------------------------------------
# Axis-angle and quaternions
# ---------------------------------------------------------------------------------------------


def test_axis_angle_figure_ends_where_rodrigues_formula_does():
    axis, angle, v = np.array([0.0, 1.0, 1.0]), 70.0, np.array([1.0, 0.5, 0.0])
    fig = pictures.axis_angle_figure(axis, angle, v)
    (ax,) = fig.axes
    arc = next(line for line in ax.lines if "about n" in line.get_label())
    end = np.array([coordinate[-1] for coordinate in arc.get_data_3d()])
    n, theta = axis / np.linalg.norm(axis), np.radians(angle)
    rodrigues = (
        v * np.cos(theta) + np.cross(n, v) * np.sin(theta) + n * (n @ v) * (1 - np.cos(theta))
    )
    np.testing.assert_allclose(end, rodrigues, atol=1e-12)


@pytest.mark.parametrize(
    "kwargs, match", [({"axis": (0, 0, 0)}, "axis"), ({"angle": np.inf}, "angle"), ({"v": 1}, "v")]
)
def test_axis_angle_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.axis_angle_figure(**kwargs)


def test_quaternion_explorer_shows_the_half_angle_components():
    panel = pictures.quaternion_explorer()
    angle, azimuth, elevation = sliders(panel)
    assert (angle.description, angle.min, angle.max) == ("angle", 0.0, 720.0)
    angle.value, azimuth.value, elevation.value = 360.0, 30.0, 90.0
    bars = plt.gcf().axes[1].patches
    heights = [bar.get_height() for bar in bars]
    np.testing.assert_allclose(heights, [-1.0, 0.0, 0.0, 0.0], atol=1e-12)  # q = -1 at 360 deg
    angle.value, elevation.value = 120.0, 0.0
    heights = [bar.get_height() for bar in plt.gcf().axes[1].patches]
    half = np.radians(60.0)
    expected = [np.cos(half), np.sin(half) * np.cos(np.radians(30)), np.sin(half) / 2, 0.0]
    np.testing.assert_allclose(heights, expected, atol=1e-12)


def test_quaternion_explorer_first_slider_redraws():
    assert_first_slider_redraws(pictures.quaternion_explorer())


def test_double_cover_figure_labels_the_short_and_the_long_way():
    fig = pictures.double_cover_figure()
    (ax,) = fig.axes
    labels = [line.get_label() for line in ax.lines]
    assert any("short way" in s and "110 deg turn" in s for s in labels)
    assert any("long way" in s and "250 deg turn" in s for s in labels)
    q1 = Quaternion.from_axis_angle([1.0, 0.0, 0.0], np.radians(60.0))
    labels = [line.get_label() for line in pictures.double_cover_figure(None, q1).axes[0].lines]
    assert any("short way" in s and " 60 deg turn" in s for s in labels)


@pytest.mark.parametrize(
    "q0, q1, match",
    [
        (None, Quaternion.identity(), "different rotations"),
        (None, -Quaternion.identity(), "different rotations"),
        ([2.0, 0.0, 0.0, 0.0], None, "q0 must be one unit quaternion"),
        (None, np.ones((2, 4)) / 2, "q1 must be one unit quaternion"),
    ],
)
def test_double_cover_figure_rejects_bad_keys(q0, q1, match):
    with pytest.raises(ValueError, match=match):
        pictures.double_cover_figure(q0, q1)


# ---------------------------------------------------------------------------------------------
# lerp, nlerp, slerp
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("angle", [40.0, 150.0, 180.0])
def test_interpolation_speed_figure_matches_closed_forms(angle):
    fig = pictures.interpolation_speed_figure(angle)
    circle, norm, speed = fig.axes
    lerp_norm = norm.lines[0].get_ydata()
    omega = np.radians(angle) / 2  # the keys' angle on the sphere
    np.testing.assert_allclose(lerp_norm.min(), np.cos(omega / 2), rtol=1e-9)
    nlerp_speed, slerp_speed = speed.lines[0].get_ydata(), speed.lines[1].get_ydata()
    np.testing.assert_allclose(slerp_speed, np.radians(angle), rtol=1e-6)
    # nlerp: angle phi(t) = 2 atan2(t sin W, 1 - t + t cos W); at t = 0 its rate is 2 sin W.
    np.testing.assert_allclose(nlerp_speed[0], 2 * np.sin(omega), rtol=1e-2)
    assert len(circle.lines) >= 4


@pytest.mark.parametrize("angle", [0.5, 181.0, np.nan])
def test_interpolation_speed_figure_rejects_bad_angles(angle):
    with pytest.raises(ValueError, match="angle"):
        pictures.interpolation_speed_figure(angle)


# ---------------------------------------------------------------------------------------------
# Rotation splines and the flight
# ---------------------------------------------------------------------------------------------


def test_sequence_and_flight_keys_are_unit_quaternions():
    for keys in (pictures.sequence_keys(), pictures.flight_keys()):
        assert keys.shape == (5,) and np.all(keys.is_unit(1e-12))
    np.testing.assert_allclose(
        pictures.flight_keys().to_matrix(),
        Rotation.from_euler("xyz", pictures.FLIGHT_ANGLES, degrees=True).as_matrix(),
        atol=1e-12,
    )


def test_rotation_splines_figure_draws_each_method():
    fig = pictures.rotation_splines_figure()
    sphere, *omega_axes = fig.axes
    assert sphere.name == "3d" and len(omega_axes) == 3
    labels = [line.get_label() for line in sphere.lines]
    assert all(method in labels for method in ("slerp", "bezier", "squad"))
    assert all(
        len([s for s in ax.lines if s.get_label() in pictures.METHODS]) == 3 for ax in omega_axes
    )


def test_rotation_splines_figure_slerp_omega_is_constant_per_segment():
    fig = pictures.rotation_splines_figure(methods=("slerp",))
    for ax in fig.axes[1:]:
        line = next(s for s in ax.lines if s.get_label() == "slerp")
        t, w = line.get_xdata(), line.get_ydata()
        inside = (t > 1.01) & (t < 1.99)
        assert np.ptp(w[inside]) < 1e-9


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"methods": ("linear",)}, "method"),
        ({"methods": ()}, "methods"),
        ({"keys": [[1, 0, 0, 0]]}, "keys"),
    ],
)
def test_rotation_splines_figure_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.rotation_splines_figure(**kwargs)


def test_flight_explorer_has_a_time_slider_and_a_method_menu():
    panel = pictures.flight_explorer("slerp")
    (t,) = sliders(panel)
    assert (t.description, t.min, t.max) == ("t", 0.0, 4.0)
    menus = [w for w in panel.children if isinstance(w, widgets.Dropdown)]
    assert len(menus) == 1 and list(menus[0].options) == list(pictures.METHODS)
    assert_first_slider_redraws(panel)
    menus[0].value = "bezier"
    assert plt.gcf().axes[0].get_title().startswith("bezier")


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"method": "lerp"}, "method"),
        ({"positions": [[0.0, 0.0, 0.0]] * 4}, "one row per key"),
        ({"positions": [[0.0, 0.0]] * 5}, "positions"),
        ({"angles": [[0.0, 0.0]] * 5}, "angles"),
    ],
)
def test_flight_pictures_reject_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        pictures.flight_explorer(**kwargs)
    with pytest.raises(ValueError, match=match):
        pictures.flight_animation(**kwargs)


def test_flight_animation_has_the_frames_asked_for():
    html = pictures.flight_animation("bezier", frames=3)
    assert frame_count(html) == 3
    assert not plt.get_fignums()


# ---------------------------------------------------------------------------------------------
# 3-D arrows that move in place
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "start, vector, ratio",
    [((0.0, 0.0, 0.0), (0.0, 0.0, 2.8), 0.12), ((1.0, -2.0, 0.5), (0.3, -1.2, 0.4), 0.2)],
)
def test_arrow_segments_are_the_shaft_and_a_head_of_four_lines_at_the_tip(start, vector, ratio):
    s, v = np.array(start), np.array(vector)
    segments = arrows3d.arrow_segments(s, v, ratio)
    assert segments.shape == (5, 2, 3)
    np.testing.assert_allclose(segments[0], [s, s + v], atol=1e-15)
    heads = segments[1:, 1] - segments[1:, 0]
    np.testing.assert_allclose(segments[1:, 0], np.broadcast_to(s + v, (4, 3)), atol=1e-15)
    length, angle = np.linalg.norm(v), arrows3d.HEAD_ANGLE
    np.testing.assert_allclose(np.linalg.norm(heads, axis=1), ratio * length / np.cos(angle))
    back = -v / length
    np.testing.assert_allclose(heads @ back / np.linalg.norm(heads, axis=1), np.cos(angle))
    # the head's two planes through the shaft are perpendicular
    across = [heads[0] - heads[1], heads[2] - heads[3]]
    assert abs(across[0] @ across[1]) < 1e-12 and abs(across[0] @ v) < 1e-12
    zero = arrows3d.arrow_segments(s, np.zeros(3))
    np.testing.assert_allclose(zero, np.broadcast_to(s, (5, 2, 3)))


def test_an_arrow_moves_in_place():
    _, ax = viz.figure(3, 3, projection="3d")
    arrow = arrows3d.arrow3d(ax, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), "k", label="x")
    lines = arrow.lines
    arrow.move((0.0, 1.0, 0.0), (0.0, 0.0, 2.0))
    assert list(ax.collections) == [lines] and lines.get_label() == "x"
    np.testing.assert_allclose(
        lines._segments3d, arrows3d.arrow_segments((0, 1, 0), (0, 0, 2), 0.12)
    )


# ---------------------------------------------------------------------------------------------
# Live explorers: one figure, updated in place, a 3-D view that turns with the mouse
# ---------------------------------------------------------------------------------------------

LIVE = {
    "euler_explorer": pictures.euler_explorer,
    "quaternion_explorer": pictures.quaternion_explorer,
    "flight_explorer": lambda: pictures.flight_explorer("squad"),
}


@pytest.fixture
def live(monkeypatch):
    yield from live_session(monkeypatch)


@pytest.mark.parametrize("name", LIVE)
def test_live_3d_view_turned_with_the_mouse_stays_turned_when_a_control_moves(live, name):
    check_turned_view_survives_every_control(LIVE[name]())


@pytest.mark.parametrize("name", LIVE)
def test_live_picture_after_each_control_is_the_one_built_fresh_for_those_values(live, name):
    """In place or rebuilt, the picture is the same: nothing of an earlier value lingers."""
    check_live_is_the_fresh_picture(LIVE[name], rendered)


def test_live_euler_explorer_turns_the_airplane_and_the_gimbal_axes(live):
    panel = pictures.euler_explorer()
    ax = panel.figure.axes[0]
    body = ax.collections[0]
    arrows = ax.collections[1:]
    panel.controls["roll"].value, panel.controls["pitch"].value = 40.0, 90.0
    expected = pictures.gimbal_axes([40.0, 90.0, 20.0])
    for arrow, axis in zip(arrows, expected, strict=True):
        np.testing.assert_allclose(arrow._segments3d[0], [-1.4 * axis, 1.4 * axis], atol=1e-12)
    assert "GIMBAL LOCK" in ax.get_title()
    panel.controls["pitch"].value = 45.0
    assert "GIMBAL LOCK" not in ax.get_title() and ax.collections[0] is body


def test_live_quaternion_explorer_shows_the_half_angle_components(live):
    panel = pictures.quaternion_explorer()
    bars = panel.figure.axes[1].patches
    panel.controls["angle"].value = 360.0
    panel.controls["azimuth"].value = 30.0
    heights = [bar.get_height() for bar in panel.figure.axes[1].patches]
    np.testing.assert_allclose(heights, [-1.0, 0.0, 0.0, 0.0], atol=1e-12)  # q = -1 at 360 deg
    panel.controls["angle"].value, panel.controls["elevation"].value = 120.0, 0.0
    half = np.radians(60.0)
    expected = [np.cos(half), np.sin(half) * np.cos(np.radians(30)), np.sin(half) / 2, 0.0]
    np.testing.assert_allclose([bar.get_height() for bar in bars], expected, atol=1e-12)
    assert list(panel.figure.axes[1].patches) == list(bars), "the same bars, new heights"
    guide = panel.figure.axes[0].lines[0]  # from the origin along the azimuth, in the floor
    x, y, z = (np.asarray(c) for c in guide.get_data_3d())
    np.testing.assert_allclose(np.arctan2(y[1:], x[1:]), np.radians(30.0), atol=1e-12)
    np.testing.assert_allclose(z, 0.0, atol=1e-12)


def test_site_flight_explorer_precomputes_a_different_picture_for_each_step(monkeypatch):
    """On the static site the explorer's one figure is updated for each step and saved."""
    from motionlib.viz import _precomputed

    monkeypatch.setenv("MOTIONLIB_VIZ", "site")
    plt.close("all")
    panel = pictures.flight_explorer("squad")
    assert isinstance(panel, _precomputed.Precomputed)
    found = re.search(r'<script type="application/json">(.*?)</script>', panel.html, re.DOTALL)
    data = json.loads(found.group(1).replace("<\\/", "</"))
    counts = [len(_precomputed.steps(c)) for c in panel.kwargs_widgets]
    assert len(data["pictures"]) == 1 + sum(n - 1 for n in counts)
    assert len(set(data["pictures"])) == len(data["pictures"]), "each step changes the picture"
    assert not plt.get_fignums()


def test_live_interpolation_speed_explorer_updated_in_place_draws_what_a_fresh_figure_draws(
    monkeypatch,
):
    """Every turn's speed axes get new limits: those axes are drawn anew, the rest blitted;
    the picture sent is the fresh static figure's."""
    pytest.importorskip("ipympl")
    check_live_matches_static(pictures.interpolation_speed_explorer, monkeypatch, often="axes")


def test_interpolation_speed_explorer_draws_slerps_constant_speed(monkeypatch):
    """slerp turns at the turn's angle theta per unit t; nlerp is fastest at t = 1/2, where
    the chord point's angle on the circle (half the turn's) grows at sin(W) / |c|^2 with
    W = theta / 2 and |c|^2 = cos^2(W / 2): the turn at 4 tan(theta / 4) per unit t."""
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    monkeypatch.setattr(plt, "show", lambda *args, **kwargs: None)
    panel = pictures.interpolation_speed_explorer()
    for angle in (40.0, 150.0):
        plt.close("all")
        panel.f(angle=angle)
        speed = plt.gcf().axes[2]
        nlerp_line, slerp_line = speed.lines[:2]
        theta = np.radians(angle)
        assert np.allclose(slerp_line.get_ydata(), theta, rtol=1e-6)
        top = 4 * np.tan(theta / 4)
        assert nlerp_line.get_ydata().max() == pytest.approx(top, rel=1e-4)
        assert speed.get_ylim() == pytest.approx((0.0, 1.9 * theta))
    plt.close("all")
