"""Lesson 4's pictures: every figure, explorer and animation of motionlib.viz.paths.

Figures are checked for what they draw (axes, sails, quivers, lines, the coloured track),
explorers for their controls and for a redraw that changes the picture whenever any control
moves, animations for their frame count, and every function for the ValueError it gives on
bad input. The small pieces of mathematics that live here (the helix, the camera's pinhole
projection, the gliders' poses) are checked against closed forms and the frames module.
"""

import json
import re

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from _livetools import (
    check_live_is_the_fresh_picture,
    check_turned_view_survives_every_control,
    live_session,
)
from _viztools import (
    check_every_control_changes_the_picture,
    check_first_slider_redraws,
    check_live_matches_static,
    check_panel,
    frame_count,
    other_value,
)
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from motionlib import arclength, coaster, frames
from motionlib.viz import paths as pictures


@pytest.fixture(scope="module")
def ride():
    return coaster.Ride(coaster.closed_track(pictures.COASTER_POINTS), brake_length=40.0)


# --------------------------------------------------------------------------------------------
# The helix and the flight path
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(("radius", "pitch"), [(2.0, 0.5), (1.0, 1.0), (3.0, -0.4)])
def test_helix_has_the_closed_form_curvature_and_torsion(radius, pitch):
    helix = pictures.Helix(radius, pitch)
    u = np.linspace(*helix.domain, 17)
    f = frames.frenet(helix, u)
    np.testing.assert_allclose(f.curvature, radius / (radius**2 + pitch**2), rtol=1e-12)
    np.testing.assert_allclose(f.torsion, pitch / (radius**2 + pitch**2), rtol=1e-12)
    assert helix.curvature == pytest.approx(radius / (radius**2 + pitch**2))
    assert helix.torsion == pytest.approx(pitch / (radius**2 + pitch**2))


def test_helix_derivatives_are_those_of_its_points():
    helix = pictures.Helix(2.0, 0.5, turns=1.5)
    u = np.linspace(0.1, 9.0, 7)
    h = 1e-5
    for order in (1, 2, 3):
        numeric = (helix.derivative(u + h, order - 1) - helix.derivative(u - h, order - 1)) / (
            2 * h
        )
        np.testing.assert_allclose(helix.derivative(u, order), numeric, atol=1e-6)
    assert helix(1.0).shape == (3,) and helix(u).shape == (7, 3)
    assert helix.domain == (0.0, 3 * np.pi)


def test_helix_rejects_bad_arguments():
    with pytest.raises(ValueError, match="radius must be positive"):
        pictures.Helix(radius=0)
    with pytest.raises(ValueError, match="turns must be positive"):
        pictures.Helix(turns=-1)
    with pytest.raises(ValueError, match="domain"):
        pictures.Helix()(100.0)


def test_loop_is_a_vertical_circle_with_exact_derivatives():
    loop = pictures.Loop(5.0)
    u = np.linspace(0.2, 6.0, 9)
    np.testing.assert_allclose(np.linalg.norm(loop(u) - [0, 0, 5.0], axis=1), 5.0)
    np.testing.assert_allclose(loop([0.0, np.pi]), [[0, 0, 0], [0, 0, 10.0]], atol=1e-12)
    h = 1e-5
    for order in (1, 2, 3):
        numeric = (loop.derivative(u + h, order - 1) - loop.derivative(u - h, order - 1)) / (2 * h)
        np.testing.assert_allclose(loop.derivative(u, order), numeric, atol=1e-5)
    np.testing.assert_allclose(frames.curvature(loop, u), 0.2)
    with pytest.raises(ValueError, match="radius must be positive"):
        pictures.Loop(-1.0)


def test_flight_path_has_a_straight_start_and_an_inflection_in_the_level():
    path = pictures.flight_path()
    straight = np.linspace(0.0, 1.0, 20)  # the first segment: four collinear control points
    np.testing.assert_allclose(frames.curvature(path, straight), 0, atol=1e-12)
    u = np.linspace(*path.domain, 400)
    f = frames.frenet(path, u)
    assert len(frames.normal_flips(f)) >= 1
    level = np.isclose(path(u)[:, 2], 4.0)
    assert level[frames.normal_flips(f)].all()  # the flip lies in the planar S-bend


@pytest.mark.parametrize("kind", pictures.ORIENTATIONS)
def test_fly_gives_frames_at_equal_steps_of_arc_length(kind):
    path = pictures.flight_path()
    poses = pictures.fly(path, kind, 25)
    assert poses.tangent.shape == (25, 3)
    m = poses.matrices()
    np.testing.assert_allclose(np.linalg.det(m), 1, atol=1e-10)
    s = np.asarray(arclength.ArcLength(path).arc_length(poses.u))
    np.testing.assert_allclose(np.diff(s), s[-1] / 24, rtol=1e-8)


def test_fly_banks_the_upright_frame_by_the_coordinated_turn_angle():
    path = pictures.flight_path()
    upright = pictures.fly(path, "rmf", 30)
    banked = pictures.fly(path, "banked", 30, speed=5.0)
    np.testing.assert_allclose(upright.normal[0], [0, 0, 1], atol=1e-12)
    expected = frames.bank_angles(upright, frames.curvature_vector(path, upright.u), 5.0, smooth=5)
    np.testing.assert_allclose(frames.roll_angle(banked, upright), expected, atol=1e-10)
    ahead = pictures.fly(path, "coi", 30)
    assert np.all(ahead.normal[:, 2] > 0)  # the camera keeps world up


def test_fly_rejects_bad_input():
    path = pictures.flight_path()
    with pytest.raises(ValueError, match="kind must be one of"):
        pictures.fly(path, "wobbly", 10)
    with pytest.raises(ValueError, match="count must be between"):
        pictures.fly(path, "rmf", 1)
    with pytest.raises(ValueError, match="must be a curve"):
        pictures.fly([[0, 0, 0]], "rmf", 10)
    with pytest.raises(ValueError, match="speed must be at least 0"):
        pictures.fly(path, "banked", 10, speed=-1)


# --------------------------------------------------------------------------------------------
# Static figures
# --------------------------------------------------------------------------------------------


def test_frames_figure_has_a_3d_panel_with_a_sail_per_kind():
    fig = pictures.frames_figure(kinds=("frenet", "rmf", "banked"), samples=60)
    fig.canvas.draw()  # 3-D collections are projected into paths when drawn
    assert len(fig.axes) == 3
    for ax in fig.axes:
        assert ax.name == "3d"
        sails = [c for c in ax.collections if isinstance(c, Poly3DCollection)]
        assert len(sails) == 1 and len(sails[0].get_paths()) == 59


def test_frames_figure_rejects_bad_kinds():
    with pytest.raises(ValueError, match="non-empty tuple"):
        pictures.frames_figure(kinds=())
    with pytest.raises(ValueError, match="non-empty tuple"):
        pictures.frames_figure(kinds="frenet")
    with pytest.raises(ValueError, match="each of kinds must be one of"):
        pictures.frames_figure(kinds=("frenet", "spin"))
    with pytest.raises(ValueError, match="samples must be between"):
        pictures.frames_figure(samples=3)


def test_frenet_problems_figure_marks_the_filled_normals_and_the_flip():
    fig = pictures.frenet_problems_figure()
    straight, bend = fig.axes
    assert len(straight.collections) == 2 and len(bend.collections) == 2  # valid and filled
    filled = straight.collections[1]
    assert len(filled.get_offsets()) > 0  # the straight stretch's normals are filled in
    assert len(bend.collections[1].get_offsets()) <= 1  # at most the inflection's own sample
    flips = [line for line in bend.lines if line.get_marker() == "o"]
    assert len(flips) == 1
    x, _ = flips[0].get_xydata()[0]
    assert x == pytest.approx(6.0, abs=0.3)  # the S-bend's inflection, at its centre


def test_banking_figure_has_a_line_per_speed_and_larger_leans_for_faster():
    fig = pictures.banking_figure(speeds=(2.0, 4.0, 8.0))
    _, bottom = fig.axes
    leans = [np.max(np.abs(line.get_ydata())) for line in bottom.lines[:3]]
    assert len(bottom.lines) == 4  # three speeds and the zero line
    assert leans[0] < leans[1] < leans[2] <= 60 + 1e-9
    with pytest.raises(ValueError, match="at least one speed"):
        pictures.banking_figure(speeds=())
    with pytest.raises(ValueError, match="at least 0"):
        pictures.banking_figure(speeds=(-1.0,))


def test_noisy_path_is_seeded_noise_around_the_arc():
    a, b = pictures.noisy_path(50, 0.1, seed=1), pictures.noisy_path(50, 0.1, seed=1)
    np.testing.assert_array_equal(a, b)
    t = np.linspace(0, 2 * np.pi, 50)
    offsets = a - np.column_stack([t, np.sin(t) + 0.3 * t])
    assert 0.05 < offsets.std() < 0.2
    np.testing.assert_allclose(pictures.noisy_path(20, 0.0), np.column_stack(
        [np.linspace(0, 2 * np.pi, 20), np.sin(np.linspace(0, 2 * np.pi, 20)) + 0.3 * np.linspace(0, 2 * np.pi, 20)]
    ))  # fmt: skip
    with pytest.raises(ValueError, match="noise must be at least 0"):
        pictures.noisy_path(noise=-0.1)


def test_smoothing_figure_draws_the_library_smoothing():
    raw = pictures.noisy_path()
    fig = pictures.smoothing_figure(raw, iterations=(1, 3))
    for ax, method in zip(fig.axes, ("linear", "cubic"), strict=True):
        assert len(ax.lines) == 3
        np.testing.assert_allclose(ax.lines[2].get_xydata(), frames.smooth_path(raw, method, 3))
    with pytest.raises(ValueError, match="at least 5 points"):
        pictures.smoothing_figure([[0, 0], [1, 1]])
    with pytest.raises(ValueError, match="at least one number"):
        pictures.smoothing_figure(iterations=())


def test_hills_and_terrain_figure_lay_the_path_on_the_surface():
    assert pictures.hills(3.0, 2.0) == pytest.approx(
        3.0 + 2.0 * np.exp(-(36 + 9) / 4) - np.exp(-(6.25 + 30.25) / 3)
    )
    fig = pictures.terrain_figure(offset=0.5)
    ax = fig.axes[0]
    route = ax.lines[0].get_data_3d()
    np.testing.assert_allclose(route[2], pictures.hills(route[0], route[1]) + 0.5)
    assert any(isinstance(c, Poly3DCollection) for c in ax.collections)  # the surface
    with pytest.raises(ValueError, match="height must be a callable"):
        pictures.terrain_figure(height=3.0)


def test_track_profile_and_g_force_figures_of_a_ride(ride):
    fig = pictures.track_figure(ride, pictures.COASTER_POINTS)
    assert len(fig.axes) == 2  # the track and its colour bar
    track = [c for c in fig.axes[0].collections if isinstance(c, Line3DCollection)]
    assert len(track) == 1
    speeds = track[0].get_array()
    assert speeds.min() == pytest.approx(ride.lift_speed, rel=1e-3)
    top, bottom = pictures.profile_figure(ride, samples=200).axes
    s, h = top.lines[0].get_data()
    np.testing.assert_allclose(h, ride.height(s))
    np.testing.assert_allclose(bottom.lines[0].get_ydata(), ride.speed(s))
    ax = pictures.g_force_figure(ride, samples=200).axes[0]
    assert len(ax.lines) == 5  # up, forward, unbanked sideways, the 0 g and 1 g lines
    np.testing.assert_allclose(ax.lines[0].get_ydata(), ride.g_forces(s)[:, 1])
    assert len(pictures.g_force_figure(ride, samples=200, upright=False).axes[0].lines) == 4


@pytest.mark.parametrize(
    "call",
    [
        lambda: pictures.track_figure("ride"),
        lambda: pictures.profile_figure(None),
        lambda: pictures.g_force_figure(3),
        lambda: pictures.ride_animation([]),
        lambda: pictures.ride_explorer({}),
    ],
)
def test_ride_pictures_reject_what_is_not_a_ride(call):
    with pytest.raises(ValueError, match=r"ride must be a motionlib\.coaster\.Ride"):
        call()


def test_ride_pictures_reject_bad_sample_counts(ride):
    with pytest.raises(ValueError, match="samples must be between"):
        pictures.profile_figure(ride, samples=2)
    with pytest.raises(ValueError, match="points must have dimension"):
        pictures.track_figure(ride, points=[[0, 0], [1, 1]])


# --------------------------------------------------------------------------------------------
# The camera
# --------------------------------------------------------------------------------------------


def test_camera_view_is_a_pinhole_projection():
    camera = frames.from_tangent_up([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])  # looks along +x
    position = np.array([1.0, 2.0, 3.0])
    # forward x, up z, right = x cross z = -y
    points = position + np.array([[4.0, 0, 0], [2.0, -1.0, 0.5], [-1.0, 0, 0]])
    image = pictures.camera_view(points, position, camera, focal=1.5)
    np.testing.assert_allclose(image[0], [0, 0], atol=1e-15)
    np.testing.assert_allclose(image[1], [1.5 * 1.0 / 2.0, 1.5 * 0.5 / 2.0])
    assert np.all(np.isnan(image[2]))  # behind the camera


def test_camera_path_is_closed_and_the_default_camera_keeps_the_cube_centred():
    path = pictures.camera_path()
    lo, hi = path.domain
    np.testing.assert_allclose(path(lo), path(hi), atol=1e-12)
    u = np.linspace(lo, hi, 9)[:-1]
    cams = frames.center_of_interest(path, u, (0.0, 0.0, 1.0))
    for k in range(len(u)):
        one = frames.Frames(cams.tangent[k], cams.normal[k], cams.binormal[k])
        np.testing.assert_allclose(
            pictures.camera_view([[0.0, 0.0, 1.0]], cams.positions[k], one), [[0, 0]], atol=1e-12
        )


# --------------------------------------------------------------------------------------------
# Animations
# --------------------------------------------------------------------------------------------


def test_flight_animation_has_the_asked_frames_and_a_panel_per_kind():
    assert frame_count(pictures.flight_animation(count=6)) == 6
    assert frame_count(pictures.flight_animation(kinds=("coi",), count=3)) == 3


def test_camera_animation_frames_fixed_and_looking_ahead():
    assert frame_count(pictures.camera_animation(count=4)) == 4
    assert frame_count(pictures.camera_animation(coi=3.0, count=3)) == 3


def test_ride_animation_frames(ride):
    assert frame_count(pictures.ride_animation(ride, count=5)) == 5


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: pictures.flight_animation(count=61), "count must be between 2 and 60"),
        (lambda: pictures.flight_animation(count=2.5), "count must be an integer"),
        (lambda: pictures.flight_animation(kinds=()), "one to four orientations"),
        (lambda: pictures.flight_animation(kinds=("rmf",) * 5), "one to four orientations"),
        (lambda: pictures.flight_animation(kinds=("barrel-roll",)), "each of kinds"),
        (lambda: pictures.flight_animation(curve="path"), "must be a curve"),
        (lambda: pictures.camera_animation(count=1), "count must be between"),
        (lambda: pictures.camera_animation(coi=[[0, 0, 0], [1, 1, 1]]), "one point"),
        (lambda: pictures.camera_animation(coi=-2.0), "coi"),
    ],
)
def test_animations_reject_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --------------------------------------------------------------------------------------------
# Explorers
# --------------------------------------------------------------------------------------------

EXPLORERS = {
    "frame_explorer": (pictures.frame_explorer, ["position", "frame"]),
    "flight_explorer": (lambda: pictures.flight_explorer(samples=40), ["t", "frame"]),
    "banking_explorer": (pictures.banking_explorer, ["speed", "gain"]),
    "smoothing_explorer": (pictures.smoothing_explorer, ["passes", "method"]),
    "ride_explorer": (
        lambda: pictures.ride_explorer(coaster.Ride(coaster.closed_track(pictures.COASTER_POINTS))),
        ["t"],
    ),
    "lean_explorer": (pictures.lean_explorer, ["radius"]),
}


@pytest.mark.parametrize("name", EXPLORERS)
def test_explorer_is_an_interactive_panel_with_its_controls(name):
    make, descriptions = EXPLORERS[name]
    check_panel(make(), descriptions, all_controls=True)


@pytest.mark.parametrize("name", EXPLORERS)
def test_every_control_of_an_explorer_changes_the_picture(name):
    check_every_control_changes_the_picture(EXPLORERS[name][0]())


@pytest.mark.parametrize("name", EXPLORERS)
def test_moving_the_first_slider_redraws(name):
    check_first_slider_redraws(EXPLORERS[name][0]())


def test_frame_explorer_titles_the_helix_closed_forms_and_draws_three_arrows():
    helix = pictures.Helix(2.0, 0.5)
    panel = pictures.frame_explorer(helix, samples=101)
    plt.close("all")
    panel.f(position=0.5, kind="rmf")
    ax = plt.gcf().axes[0]
    assert "kappa = 0.471" in ax.get_title() and "tau = 0.118" in ax.get_title()  # 2/4.25, .5/4.25
    assert f"u = {np.linspace(*helix.domain, 101)[50]:.2f}" in ax.get_title()
    arrows = [c for c in ax.collections if isinstance(c, Line3DCollection)]
    assert len(arrows) == 3


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: pictures.frame_explorer(samples=5), "samples must be between"),
        (lambda: pictures.frame_explorer("helix"), "must be a curve"),
        (lambda: pictures.flight_explorer(samples=10**6), "samples must be between"),
        (lambda: pictures.banking_explorer("path"), "must be a curve"),
        (lambda: pictures.smoothing_explorer([[0, 0, 0]] * 6), "dimension"),
    ],
)
def test_explorers_reject_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_frames_figure_is_labelled_and_shows_the_whole_path():
    fig = pictures.frames_figure(kinds=("frenet", "rmf"), samples=80)
    fig.canvas.draw()
    path = pictures.flight_path()
    points = path(np.linspace(*path.domain, 80))
    assert fig._suptitle is not None and "sail" in fig._suptitle.get_text()
    for ax in fig.axes:
        assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x", "y", "z")
        assert ax.get_title()
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert labels[:2] == ["path", "start"]
        assert any("sail" in label for label in labels) and any(
            "shadow" in label for label in labels
        )
        for k, limits in enumerate((ax.get_xlim(), ax.get_ylim(), ax.get_zlim())):
            assert limits[0] <= points[:, k].min() and points[:, k].max() <= limits[1]
        start = next(line for line in ax.lines if line.get_label() == "start")
        np.testing.assert_allclose(np.ravel(start.get_data_3d()), points[0])
        shadow = next(line for line in ax.lines if line.get_color() == "#c8c8c8")
        x, y, z = shadow.get_data_3d()
        np.testing.assert_allclose(np.column_stack([x, y]), points[:, :2])
        assert np.all(z < points[:, 2].min())  # on the ground, below the whole path


def test_kernel_smoothing_figure_draws_the_library_kernels_and_results():
    raw = pictures.noisy_path()
    fig = pictures.kernel_smoothing_figure(raw, half_width=2)
    kernels, paths = fig.axes
    assert [line.get_label() for line in kernels.lines] == list(frames.KERNELS)
    for line, kernel in zip(kernels.lines, frames.KERNELS, strict=True):
        np.testing.assert_allclose(line.get_xdata(), np.arange(-2, 3))
        np.testing.assert_allclose(line.get_ydata(), frames.path_kernel(kernel, 2))
    np.testing.assert_allclose(paths.lines[0].get_xydata(), raw)
    for line, kernel in zip(paths.lines[1:], frames.KERNELS, strict=True):
        np.testing.assert_allclose(line.get_xydata(), frames.convolve_path(raw, kernel, 2))
    for ax in fig.axes:
        assert ax.get_xlabel() and ax.get_ylabel() and ax.get_title() and ax.get_legend()
    with pytest.raises(ValueError, match="at least 5 points"):
        pictures.kernel_smoothing_figure([[0, 0], [1, 1]])
    with pytest.raises(ValueError, match="half_width"):
        pictures.kernel_smoothing_figure(half_width=0)


# --------------------------------------------------------------------------------------------
# Live explorers: one figure, updated in place, 3-D views that turn with the mouse
# --------------------------------------------------------------------------------------------

LIVE = {
    "frame_explorer": lambda: pictures.frame_explorer(pictures.Helix(2.0, 0.5, 2)),
    "flight_explorer": lambda: pictures.flight_explorer(samples=40),
    "banking_explorer": pictures.banking_explorer,
    "smoothing_explorer": pictures.smoothing_explorer,
    "ride_explorer": lambda: pictures.ride_explorer(
        coaster.Ride(coaster.closed_track(pictures.COASTER_POINTS), brake_length=40.0)
    ),
    "path_editor": pictures.path_editor,
}
TURNING = [name for name in LIVE if name != "smoothing_explorer"]


@pytest.fixture
def live(monkeypatch):
    yield from live_session(monkeypatch)


def _artists(fig):
    return [(ax, [*ax.lines, *ax.collections, *ax.patches, *ax.texts, ax.title]) for ax in fig.axes]


@pytest.mark.parametrize("name", LIVE)
def test_live_explorer_keeps_every_axes_and_artist_when_a_control_moves(live, name):
    panel = LIVE[name]()
    fig = panel.figure
    built = _artists(fig)
    for control in panel.kwargs_widgets:
        control.value = other_value(control)
        assert panel.error is None, f"{control.description}: {panel.error}"
        now = _artists(fig)
        assert [ax for ax, _ in now] == [ax for ax, _ in built], control.description
        for (_, before), (_, after) in zip(built, now, strict=True):
            assert [id(a) for a in after] == [id(a) for a in before], control.description


@pytest.mark.parametrize("name", TURNING)
def test_live_3d_view_turned_with_the_mouse_stays_turned_when_a_control_moves(live, name):
    check_turned_view_survives_every_control(LIVE[name]())


@pytest.mark.parametrize("name", LIVE)
def test_live_picture_after_each_control_is_the_one_built_fresh_for_those_values(live, name):
    """In place or rebuilt, the picture is the same: nothing of an earlier value lingers."""
    check_live_is_the_fresh_picture(LIVE[name])


@pytest.mark.parametrize("kind", ["frenet", "rmf"])
def test_live_frame_explorer_moves_its_arrows_to_the_frame_at_the_point(live, kind):
    helix = pictures.Helix(2.0, 0.5, 2)
    panel = pictures.frame_explorer(helix, samples=101)
    panel.controls["kind"].value = kind
    panel.controls["position"].value = 0.5
    u = np.linspace(*helix.domain, 101)
    frame = (frames.frenet if kind == "frenet" else frames.rotation_minimizing)(helix, u)
    p = helix(u)
    size = np.max(np.ptp(p, axis=0))
    ax = panel.figure.axes[0]
    arrows = [c for c in ax.collections if isinstance(c, Line3DCollection)]
    assert len(arrows) == 3
    for arrow, v in zip(
        arrows, (frame.tangent[50], frame.normal[50], frame.binormal[50]), strict=True
    ):
        np.testing.assert_allclose(
            arrow._segments3d[0], [p[50], p[50] + 0.25 * size * v], atol=1e-12
        )
    flown = np.array(ax.lines[1].get_data_3d()).T
    np.testing.assert_allclose(flown, p[:51])
    assert "kappa = 0.471" in ax.get_title() and "tau = 0.118" in ax.get_title()


def test_live_smoothing_explorer_draws_the_library_smoothing_inside_its_fixed_limits(live):
    raw = pictures.noisy_path()
    panel = pictures.smoothing_explorer(raw)
    ax = panel.figure.axes[0]
    limits = (ax.get_xlim(), ax.get_ylim())
    passes = panel.controls["passes"]
    for method in ("linear", "cubic"):
        panel.controls["method"].value = method
        for n in range(passes.min, passes.max + 1):
            passes.value = n
            smooth = frames.smooth_path(raw, method, n)
            np.testing.assert_allclose(ax.lines[1].get_xydata(), smooth, atol=1e-12)
            assert (ax.get_xlim(), ax.get_ylim()) == limits
            for k, (lo, hi) in enumerate(limits):
                assert lo < smooth[:, k].min() and smooth[:, k].max() < hi, (method, n)
            assert ax.get_legend().get_texts()[1].get_text() == f"{n} passes"


def test_live_ride_explorer_puts_the_cart_where_the_ride_is_at_that_time(live, ride):
    panel = pictures.ride_explorer(ride)
    panel.controls["t"].value = 30.0
    s = float(ride.distance(30.0))
    title = panel.figure.axes[0].get_title()
    assert title.startswith(f"t = 30.0 s, s = {s:.0f} m") and f"v = {ride.speed(s):.1f}" in title


def test_site_ride_explorer_precomputes_a_different_picture_for_each_step(monkeypatch, ride):
    """On the static site the explorer's one figure is updated for each step and saved."""
    from motionlib.viz import _precomputed

    monkeypatch.setenv("MOTIONLIB_VIZ", "site")
    plt.close("all")
    panel = pictures.ride_explorer(ride)
    assert isinstance(panel, _precomputed.Precomputed)
    found = re.search(r'<script type="application/json">(.*?)</script>', panel.html, re.DOTALL)
    data = json.loads(found.group(1).replace("<\\/", "</"))
    assert len(data["pictures"]) == len(_precomputed.steps(panel.kwargs_widgets[0]))
    assert len(set(data["pictures"])) == len(data["pictures"]), "each step changes the picture"
    assert not plt.get_fignums()


def test_live_lean_explorer_updated_in_place_draws_what_a_fresh_static_figure_draws(monkeypatch):
    pytest.importorskip("ipympl")
    check_live_matches_static(pictures.lean_explorer, monkeypatch)


def test_lean_explorer_plots_the_coordinated_turn_lean(monkeypatch):
    """tan(phi) = v^2 / (g r): at v = sqrt(g r) the lean is 45 degrees, for every radius."""
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    monkeypatch.setattr(plt, "show", lambda *args, **kwargs: None)
    panel = pictures.lean_explorer()
    for radius in (5.0, 20.0, 90.0):  # v = sqrt(g r) within the plotted 0 to 30 m/s
        plt.close("all")
        panel.f(radius=radius)
        (line,) = plt.gcf().axes[0].lines
        v, lean = line.get_data()
        assert np.interp(np.sqrt(9.81 * radius), v, lean) == pytest.approx(45.0, abs=0.2)
    plt.close("all")
