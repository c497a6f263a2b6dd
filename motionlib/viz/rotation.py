"""Pictures of Lesson 3, *Quaternions*: Euler angles, axis-angle, slerp and rotation splines.

Every picture turns a small airplane made of a few triangles (nose along +x, left wing along
+y, fin up along +z; the left wing is red and the right one green, as an aircraft's navigation
lights) or follows the tip of its nose on the unit sphere. Static figures return the
:class:`matplotlib.figure.Figure` they draw; explorers are declared with
:func:`motionlib.viz.explorer` (the figure is built once and its artists are updated in place
when a control moves, so that a 3-D view the student turned stays turned; their first slider
always turns the picture) and return its panel;
animations return JavaScript HTML from :func:`motionlib.viz.animation_html`. The rotations
themselves come from :mod:`motionlib.quaternion`; this module only draws them.

Angles given to this module are in **degrees** (they feed sliders); Euler angles are the
extrinsic ``"xyz"`` order of :meth:`motionlib.quaternion.Quaternion.from_euler`: roll about x,
then pitch about y, then yaw about z, all about the fixed axes, so that
:math:`R = R_z(\\text{yaw})\\, R_y(\\text{pitch})\\, R_x(\\text{roll})`.
"""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.ticker import NullFormatter
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from numpy.typing import ArrayLike

from .. import curves
from .._validate import FloatArray, as_float_array, as_points, as_scalar, require_finite
from ..quaternion import Quaternion, RotationSpline, angular_distance, lerp, nlerp, slerp
from ._arrows3d import arrow3d
from ._common import COLORS, animation_html, figure, float_slider
from ._explorer import explorer

# --------------------------------------------------------------------------------------------
# The airplane
# --------------------------------------------------------------------------------------------

_N, _E = (1.1, 0.0, 0.0), (-1.0, 0.0, 0.05)  # nose and tail of the fuselage
_RING = [(0.3, 0.0, 0.14), (0.3, 0.14, 0.0), (0.3, 0.0, -0.14), (0.3, -0.14, 0.0)]
_FUSELAGE = [(_N, _RING[k], _RING[(k + 1) % 4]) for k in range(4)] + [
    (_E, _RING[k], _RING[(k + 1) % 4]) for k in range(4)
]
_LEFT_WING = [
    ((0.35, 0.1, 0.0), (-0.25, 1.25, 0.0), (-0.45, 1.25, 0.0)),
    ((0.35, 0.1, 0.0), (-0.45, 1.25, 0.0), (-0.2, 0.1, 0.0)),
]
_RIGHT_WING = [[(x, -y, z) for x, y, z in triangle] for triangle in _LEFT_WING]
_STABILIZER = [((-0.65, 0.0, 0.04), (-1.0, 0.45, 0.04), (-1.0, -0.45, 0.04))]
_FIN = [((-0.55, 0.0, 0.06), (-1.0, 0.0, 0.06), (-1.05, 0.0, 0.5))]

#: The airplane's parts in body coordinates: name -> (triangles (k, 3, 3), colour).
AIRPLANE_PARTS: dict[str, tuple[FloatArray, str]] = {
    "fuselage": (np.array(_FUSELAGE), "#8fa3bf"),
    "left wing (+y)": (np.array(_LEFT_WING), COLORS["highlight"]),
    "right wing (-y)": (np.array(_RIGHT_WING), COLORS["third"]),
    "tail": (np.array(_STABILIZER + _FIN), COLORS["second"]),
}
_TRIANGLES = np.concatenate([part for part, _ in AIRPLANE_PARTS.values()])
_FACE_COLORS = [color for part, color in AIRPLANE_PARTS.values() for _ in part]

#: The body axes: the nose (x), the left wing (y) and the fin (z).
NOSE, LEFT, UP = np.eye(3)

#: Euler angles (roll, pitch, yaw in degrees) of the "strange path" example: the end is the
#: same orientation as (0, 90, 0), a quarter turn about y, but its roll and yaw also turn.
EULER_START = np.array([0.0, 0.0, 0.0])
EULER_END = np.array([90.0, 90.0, 90.0])

#: Key orientations of the flight (roll, pitch, yaw in degrees) at times 0, 1, 2, ...: a level
#: start, a banked left turn, a climb, a roll the other way and a level finish.
FLIGHT_ANGLES = np.array(
    [
        [0.0, 0.0, 0.0],
        [-50.0, -10.0, 50.0],
        [-30.0, -25.0, 110.0],
        [60.0, -10.0, 150.0],
        [0.0, 10.0, 170.0],
    ]
)
#: Positions of the airplane at the flight's keys (its path is a Catmull-Rom curve).
FLIGHT_POSITIONS = np.array(
    [[0.0, 0.0, 0.0], [3.0, 1.0, 0.3], [4.0, 4.0, 1.4], [2.0, 6.0, 2.4], [-1.0, 7.0, 2.0]]
)

#: Keys of the rotation-spline pictures (roll, pitch, yaw in degrees), at times 0, 1, 2, ...
SEQUENCE_ANGLES = np.array(
    [
        [0.0, 0.0, 0.0],
        [30.0, -50.0, 40.0],
        [0.0, 10.0, 110.0],
        [-40.0, -45.0, 170.0],
        [0.0, 20.0, 230.0],
    ]
)

METHODS = ("slerp", "bezier", "squad")
_METHOD_COLORS = {"slerp": COLORS["highlight"], "bezier": COLORS["third"], "squad": COLORS["curve"]}
_MAX_FRAMES = 60


def euler_quaternion(angles: ArrayLike) -> Quaternion:
    """The rotation of Euler angles ``(roll, pitch, yaw)`` in degrees, shape ``(3,)`` or ``(n, 3)``.

    .. math:: q = q_z(\\text{yaw})\\, q_y(\\text{pitch})\\, q_x(\\text{roll})

    (extrinsic ``"xyz"``: the roll is applied first, about the fixed x axis).
    """
    a = _angles(angles, "angles")
    return Quaternion.from_euler(np.radians(a), "xyz")


def airplane(
    q: ArrayLike | Quaternion | None = None, position: ArrayLike = (0.0, 0.0, 0.0), scale=1.0
) -> tuple[FloatArray, list[str]]:
    """The airplane's triangles turned by ``q``, scaled and moved to ``position``.

    Each vertex :math:`v` of the body goes to :math:`p + s\\, q v q^{-1}`.

    Returns
    -------
    (triangles of shape (m, 3, 3), list of m face colours).
    """
    rotation = _rotation(q)
    p = _point(position, "position")
    s = as_scalar(scale, "scale", 0.0)
    if s == 0:
        raise ValueError("scale must be positive; got 0.")
    turned = rotation.rotate(_TRIANGLES.reshape(-1, 3)).reshape(_TRIANGLES.shape)
    return p + s * turned, list(_FACE_COLORS)


def draw_airplane(
    ax,
    q: ArrayLike | Quaternion | None = None,
    position: ArrayLike = (0.0, 0.0, 0.0),
    scale: float = 1.0,
    alpha: float = 1.0,
) -> Poly3DCollection:
    """Add the airplane turned by ``q`` to 3-D axes; returns its ``Poly3DCollection``."""
    triangles, colors = airplane(q, position, scale)
    alpha = as_scalar(alpha, "alpha", 0.0, 1.0)
    polygons = Poly3DCollection(
        triangles, facecolors=colors, edgecolors="#333333", linewidths=0.3, alpha=alpha
    )
    ax.add_collection3d(polygons)
    return polygons


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------


def _angles(value: ArrayLike, name: str) -> FloatArray:
    a = require_finite(as_float_array(value, name), name)
    if a.ndim not in (1, 2) or a.shape[-1] != 3:
        raise ValueError(
            f"{name} must be Euler angles (roll, pitch, yaw) in degrees, shape (3,) or (n, 3); "
            f"got shape {a.shape}."
        )
    return a


def _point(value: ArrayLike, name: str) -> FloatArray:
    return as_points([value], name, min_count=1, dims=(3,))[0]


def _rotation(q: ArrayLike | Quaternion | None) -> Quaternion:
    """One non-zero quaternion (``None`` is the identity)."""
    if q is None:
        return Quaternion.identity()
    rotation = Quaternion(q)
    if rotation.shape != ():
        raise ValueError(f"q must be one quaternion (4 numbers); got shape {rotation.shape}.")
    if rotation.norm() == 0:
        raise ValueError("q must be a non-zero quaternion; got (0, 0, 0, 0).")
    return rotation


def _unit(q: ArrayLike | Quaternion, name: str) -> Quaternion:
    rotation = Quaternion(q)
    if rotation.shape != () or not rotation.is_unit():
        raise ValueError(f"{name} must be one unit quaternion (w, x, y, z); got {rotation!r}.")
    return rotation


def _method(method: Any) -> str:
    if method not in METHODS:
        raise ValueError(f"method must be one of 'slerp', 'bezier' or 'squad'; got {method!r}.")
    return method


def _frames(frames: Any) -> int:
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)):
        raise ValueError(f"frames must be an integer number of frames; got {frames!r}.")
    if not 2 <= frames <= _MAX_FRAMES:
        raise ValueError(f"frames must be between 2 and {_MAX_FRAMES}; got {frames}.")
    return int(frames)


def _space(
    ax,
    center: ArrayLike = (0.0, 0.0, 0.0),
    radius: float = 1.3,
    title: str = "",
    bare: bool = False,
) -> None:
    """Equal-scaled 3-D axes of half-width ``radius`` around ``center``, light ticks.

    ``bare`` hides the panes, grid and labels (three times faster to draw: for animations).
    """
    c = np.asarray(center, dtype=float)
    ax.set_xlim(c[0] - radius, c[0] + radius)
    ax.set_ylim(c[1] - radius, c[1] + radius)
    ax.set_zlim(c[2] - radius, c[2] + radius)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x", labelpad=-10)
    ax.set_ylabel("y", labelpad=-10)
    ax.set_zlabel("z", labelpad=-10)
    ax.tick_params(labelsize=0, length=0)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        # Unseen labels, not merely tiny ones: nothing to lay out each time the figure is drawn.
        axis.set_major_formatter(NullFormatter())
    ax.view_init(elev=22, azim=-58)
    if bare:
        ax.set_axis_off()
        # A plain text, not a title: placing a title measures every tick label on each frame.
        ax.text2D(0.5, 0.97, title, transform=ax.transAxes, ha="center", va="top", fontsize=10)
    elif title:
        ax.set_title(title, fontsize=10)


def _sphere(ax, radius: float = 1.0) -> None:
    """A light wireframe sphere: five parallels and six meridians, drawn as one line."""
    s = np.linspace(0, 2 * np.pi, 61)
    rings = []
    for lat in np.radians([-60, -30, 0, 30, 60]):
        rings.append(
            np.stack([np.cos(lat) * np.cos(s), np.cos(lat) * np.sin(s), 0 * s + np.sin(lat)])
        )
    for lon in np.radians(np.arange(0, 180, 30)):
        rings.append(np.stack([np.cos(s) * np.cos(lon), np.cos(s) * np.sin(lon), np.sin(s)]))
    gap = np.full((3, 1), np.nan)  # NaN breaks the line between rings
    wire = radius * np.concatenate([part for ring in rings for part in (ring, gap)], axis=1)
    ax.plot(*wire, color=COLORS["control"], lw=0.4, alpha=0.6)


def _arrow3d(ax, start: ArrayLike, vector: ArrayLike, color: str, label: str | None = None):
    """An arrow that an explorer can move (:meth:`motionlib.viz._arrows3d.Arrow3D.move`)."""
    return arrow3d(ax, start, vector, color, label=label, lw=2, ratio=0.12)


def _sampled_speed(q: Quaternion, t: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Angular speed (rad per unit t) of sampled rotations, by angles between neighbours."""
    step = np.asarray(angular_distance(q[:-1], q[1:]))
    return (t[:-1] + t[1:]) / 2, step / np.diff(t)


# --------------------------------------------------------------------------------------------
# Euler angles
# --------------------------------------------------------------------------------------------


def gimbal_axes(angles: ArrayLike) -> FloatArray:
    """The world axes about which a change of roll, pitch and yaw turns the object.

    For :math:`R = R_z(\\gamma) R_y(\\beta) R_x(\\alpha)` (extrinsic ``"xyz"``, angles in
    degrees), a small change of one angle turns the object about

    .. math:: a_\\text{roll} = R_z(\\gamma) R_y(\\beta)\\, \\hat x, \\qquad
              a_\\text{pitch} = R_z(\\gamma)\\, \\hat y, \\qquad a_\\text{yaw} = \\hat z

    (the axes of the three rings of a gimbal). At pitch :math:`\\pm 90°`,
    :math:`a_\\text{roll} = \\mp\\hat z`: roll and yaw turn about the same axis and one degree
    of freedom is lost, the **gimbal lock**.

    Returns
    -------
    (3, 3) array, rows: roll axis, pitch axis, yaw axis (unit vectors).
    """
    a = _angles(angles, "angles")
    if a.shape != (3,):
        raise ValueError(
            f"angles must be one triple (roll, pitch, yaw), shape (3,); got {a.shape}."
        )
    _, pitch, yaw = np.radians(a)  # the roll axis does not depend on the roll
    q_yaw = Quaternion.from_axis_angle(UP, yaw)
    q_pitch = Quaternion.from_axis_angle(LEFT, pitch)
    return np.array([(q_yaw * q_pitch).rotate(NOSE), q_yaw.rotate(LEFT), UP])


def euler_explorer():
    """The airplane under sliders for its roll, pitch and yaw (degrees), with the gimbal axes.

    The arrows are the three axes of :func:`gimbal_axes`; the title gives the angle between
    the roll and yaw axes, which closes to 0 or 180 degrees at pitch :math:`\\pm 90°`.

    Returns
    -------
    The interactive panel (sliders ``roll``, ``pitch``, ``yaw`` and the plot).
    """

    names = ("roll axis", "pitch axis", "yaw axis")
    colors = (COLORS["highlight"], COLORS["third"], COLORS["curve"])

    def setup(fig):
        ax = fig.add_subplot(projection="3d")
        body = draw_airplane(ax)
        arrows = [
            _arrow3d(ax, -1.4 * axis, 2.8 * axis, color, label=name)
            for axis, name, color in zip(np.eye(3), names, colors, strict=True)
        ]
        _space(ax, radius=1.4)
        ax.legend(loc="upper left", fontsize=8)

        def update(roll: float, pitch: float, yaw: float) -> None:
            angles = np.array([roll, pitch, yaw])
            body.set_verts(airplane(euler_quaternion(angles))[0])
            axes = gimbal_axes(angles)
            for arrow, axis in zip(arrows, axes, strict=True):
                arrow.move(-1.4 * axis, 2.8 * axis)
            between = np.degrees(np.arccos(np.clip(axes[0] @ axes[2], -1.0, 1.0)))
            lock = "  GIMBAL LOCK" if min(between, 180 - between) < 0.5 else ""
            ax.set_title(f"roll axis to yaw axis: {between:.0f} deg{lock}", fontsize=10)

        return update

    return explorer(
        setup,
        (5.2, 4.4),
        roll=float_slider(0.0, -180.0, 180.0, 5.0, "roll (x)"),
        pitch=float_slider(-30.0, -90.0, 90.0, 5.0, "pitch (y)"),
        yaw=float_slider(20.0, -180.0, 180.0, 5.0, "yaw (z)"),
    )


def _nose_and_up(q: Quaternion) -> tuple[FloatArray, FloatArray]:
    return q.rotate(NOSE), q.rotate(UP)


def euler_path_figure(start: ArrayLike | None = None, end: ArrayLike | None = None, samples=61):
    """Interpolating Euler angles versus slerp between the same two orientations.

    Left: the tips of the nose (solid) and of the fin (dashed) on the unit sphere, for
    :math:`(\\alpha, \\beta, \\gamma)(t) = (1 - t)\\,E_0 + t\\,E_1` and for
    :math:`\\mathrm{slerp}(q_0, q_1, t)`. Right: the angular speed of both (rad per unit t,
    from the angle between neighbouring samples); slerp's is constant, the angle of the whole
    turn.

    Parameters
    ----------
    start, end : Euler angles (roll, pitch, yaw) in degrees; default :data:`EULER_START`,
        :data:`EULER_END`.
    samples : number of samples in ``t`` (at least 3).

    Returns
    -------
    Figure with a 3-D axes (sphere, four paths, two key markers) and a 2-D axes (two lines).
    """
    e0 = _angles(EULER_START if start is None else start, "start")
    e1 = _angles(EULER_END if end is None else end, "end")
    count = int(as_scalar(samples, "samples", 3, 2001))
    t = np.linspace(0.0, 1.0, count)
    by_angles = euler_quaternion((1 - t)[:, None] * e0 + t[:, None] * e1)
    by_slerp = slerp(euler_quaternion(e0), euler_quaternion(e1), t)
    fig = plt.figure(figsize=(9.5, 4.0))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    speed = fig.add_subplot(1, 2, 2)
    _sphere(ax)
    for q, name, color in (
        (by_angles, "Euler angles", COLORS["second"]),
        (by_slerp, "slerp", COLORS["curve"]),
    ):
        nose, up = _nose_and_up(q)
        ax.plot(*nose.T, color=color, lw=2.2, label=f"{name}: nose")
        ax.plot(*up.T, color=color, lw=1.4, ls="--", label=f"{name}: fin")
        mid, rate = _sampled_speed(q, t)
        speed.plot(mid, rate, color=color, lw=2, label=name)
    nose, up = _nose_and_up(by_slerp[np.array([0, -1])])
    ax.scatter(*np.concatenate([nose, up]).T, color=COLORS["keys"], s=25, depthshade=False)
    _space(ax, radius=1.05, title="tips of the nose and the fin")
    ax.legend(loc="upper left", fontsize=7, bbox_to_anchor=(-0.1, 1.02))
    speed.set_xlabel("t")
    speed.set_ylabel("angular speed (rad per unit t)")
    speed.set_ylim(bottom=0)
    speed.set_title(f"from {_triple(e0)} to {_triple(e1)}", fontsize=10)
    speed.legend(fontsize=8, loc="lower right")
    speed.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _triple(angles: FloatArray) -> str:
    return "(" + ", ".join(f"{a:.0f}" for a in angles) + ")"


def euler_slerp_animation(
    start: ArrayLike | None = None, end: ArrayLike | None = None, frames: int = 30
):
    """Two airplanes turning from ``start`` to ``end``: by Euler angles (left) and by slerp.

    Frame ``k`` shows both at :math:`t = k / (\\text{frames} - 1)` with the trail of the nose
    so far. Angles (roll, pitch, yaw) in degrees; defaults :data:`EULER_START`,
    :data:`EULER_END`.

    Returns
    -------
    IPython HTML with ``frames`` frames (at most 60).
    """
    e0 = _angles(EULER_START if start is None else start, "start")
    e1 = _angles(EULER_END if end is None else end, "end")
    count = _frames(frames)
    t = np.linspace(0.0, 1.0, count)
    paths = [
        ("Euler angles", euler_quaternion((1 - t)[:, None] * e0 + t[:, None] * e1)),
        ("slerp", slerp(euler_quaternion(e0), euler_quaternion(e1), t)),
    ]
    fig = plt.figure(figsize=(6.4, 3.3), dpi=72)
    bodies, trails = [], []
    for k, (name, q) in enumerate(paths):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        _sphere(ax, 1.1)
        bodies.append(draw_airplane(ax, q[0]))
        trails.append(ax.plot([], [], [], color=COLORS["highlight"], lw=2)[0])
        _space(ax, radius=1.0, title=name, bare=True)
    label = fig.text(0.5, 0.04, "", ha="center")
    fig.subplots_adjust(left=0, right=1, bottom=0.06, top=0.92, wspace=0)
    noses = [q.rotate(1.1 * NOSE) for _, q in paths]

    def show(frame: int):
        for body, trail, (_, q), nose in zip(bodies, trails, paths, noses, strict=True):
            body.set_verts(airplane(q[frame])[0])
            trail.set_data_3d(*nose[: frame + 1].T)
        label.set_text(f"t = {t[frame]:.2f}")
        return [*bodies, *trails, label]

    animation = FuncAnimation(fig, show, frames=count, interval=120, blit=False)
    return animation_html(animation)


# --------------------------------------------------------------------------------------------
# Axis-angle and quaternions
# --------------------------------------------------------------------------------------------


def axis_angle_figure(
    axis: ArrayLike = (0.4, 0.3, 1.0), angle: float = 100.0, v: ArrayLike = (1.0, -0.4, 0.3)
):
    """A vector turned about an axis: Rodrigues' formula drawn.

    .. math:: v' = v\\cos\\theta + (\\hat n \\times v)\\sin\\theta
              + \\hat n\\,(\\hat n \\cdot v)(1 - \\cos\\theta)

    The vector's tip moves on a circle about the axis (drawn dashed, the swept arc solid); its
    component along :math:`\\hat n` does not change. ``angle`` in degrees.

    Returns
    -------
    Figure with one 3-D axes: the axis, v, v', the circle and the arc.
    """
    n = _point(axis, "axis")
    length = np.linalg.norm(n)
    if length == 0:
        raise ValueError("axis must be a non-zero vector; got (0, 0, 0).")
    n = n / length
    theta = np.radians(as_scalar(angle, "angle"))
    vector = _point(v, "v")
    along = n * (n @ vector)
    s = np.linspace(0.0, 1.0, 100)
    full = Quaternion.from_axis_angle(n, 2 * np.pi * s).rotate(vector)
    arc = Quaternion.from_axis_angle(n, theta * s).rotate(vector)
    turned = arc[-1]
    fig, ax = figure(4.8, 4.4, projection="3d")
    origin = np.zeros(3)
    _arrow3d(ax, origin, 1.3 * n, COLORS["keys"], "axis n")
    _arrow3d(ax, origin, vector, COLORS["curve"], "v")
    _arrow3d(ax, origin, turned, COLORS["second"], "v' (turned)")
    ax.plot(*full.T, color=COLORS["control"], lw=1, ls="--")
    ax.plot(*arc.T, color=COLORS["highlight"], lw=2, label=f"{np.degrees(theta):.0f} deg about n")
    ax.plot(*np.array([origin, along]).T, color=COLORS["control"], lw=1)
    ax.plot(*np.array([along, vector]).T, color=COLORS["control"], lw=1, ls=":")
    ax.plot(*np.array([along, turned]).T, color=COLORS["control"], lw=1, ls=":")
    radius = max(1.0, np.linalg.norm(vector), 1.3) * 1.05
    _space(ax, radius=radius, title="turning v about n (right-handed)")
    ax.view_init(elev=30, azim=-50)
    ax.legend(loc="upper left", fontsize=8)
    return fig


def _axis_guide(azimuth: float, elevation: float, radius: float) -> FloatArray:
    """Where an axis of ``azimuth`` and ``elevation`` (radians) points, drawn as one line.

    From the origin along :math:`(\\cos a, \\sin a, 0)` to ``radius``, then up the arc
    :math:`r(\\cos e \\cos a, \\cos e \\sin a, \\sin e)` for :math:`e` from 0 to the elevation.
    """
    e = np.linspace(0.0, elevation, 31)
    arc = np.stack([np.cos(e) * np.cos(azimuth), np.cos(e) * np.sin(azimuth), np.sin(e)], axis=1)
    return radius * np.concatenate([[np.zeros(3)], arc])


def quaternion_explorer():
    """The rotation :math:`q = (\\cos\\frac{\\theta}{2}, \\sin\\frac{\\theta}{2}\\hat n)` under
    sliders for the angle :math:`\\theta` (0 to 720 degrees) and the axis (azimuth, elevation).

    Left: the airplane turned by ``q`` and the axis; a dotted guide from the origin along the
    azimuth in the x-y plane, then up the elevation to the axis, shows how the two angles place
    it. Right: the four components of ``q``. At :math:`\\theta = 360°` the airplane is back
    where it started but :math:`q = -1`; only at 720 degrees is ``q`` back to 1.

    Returns
    -------
    The interactive panel (sliders ``angle``, ``azimuth``, ``elevation`` and the plot).
    """
    colors = [COLORS["keys"], COLORS["highlight"], COLORS["third"], COLORS["curve"]]

    def setup(fig):
        ax = fig.add_subplot(1, 2, 1, projection="3d")
        bars = fig.add_subplot(1, 2, 2)
        body = draw_airplane(ax)
        arrow = _arrow3d(ax, -1.4 * UP, 2.8 * UP, COLORS["keys"], "axis n")
        (guide,) = ax.plot([], [], [], color=COLORS["control"], lw=1.2, ls=":")
        _space(ax, radius=1.4, title=" ")
        ax.legend(loc="upper left", fontsize=8)
        components = bars.bar(["w", "x", "y", "z"], [1.0, 0.0, 0.0, 0.0], color=colors)
        bars.axhline(0, color=COLORS["control"], lw=0.8)
        bars.set_ylim(-1.05, 1.05)
        bars.set_title(" ", fontsize=10)
        bars.grid(axis="y", alpha=0.3)
        fig.tight_layout()

        def update(angle: float, azimuth: float, elevation: float) -> None:
            az, el = np.radians([azimuth, elevation])
            n = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
            q = Quaternion.from_axis_angle(n, np.radians(angle))
            body.set_verts(airplane(q)[0])
            arrow.move(-1.4 * n, 2.8 * n)
            guide.set_data_3d(*_axis_guide(az, el, 1.4).T)
            ax.set_title(f"{angle:.0f} deg about n", fontsize=10)
            for bar, component in zip(components, q.wxyz, strict=True):
                bar.set_height(component)
            text = f"q = ({', '.join(f'{c:.2f}' for c in q.wxyz)})"
            bars.set_title(text, fontsize=10, y=1.0)  # where it goes anyway, without measuring

        return update

    return explorer(
        setup,
        (8.0, 3.8),
        angle=float_slider(90.0, 0.0, 720.0, 10.0, "angle"),
        azimuth=float_slider(0.0, -180.0, 180.0, 10.0, "azimuth"),
        elevation=float_slider(90.0, -90.0, 90.0, 10.0, "elevation"),
    )


def _plane(q0: Quaternion, q1: Quaternion) -> tuple[FloatArray, FloatArray]:
    """An orthonormal basis (q0, e) of the plane of 4-space through 0, q0 and q1."""
    a, b = q0.wxyz, q1.wxyz
    e = b - (a @ b) * a
    length = np.linalg.norm(e)
    if length < 1e-9:
        raise ValueError(
            "q0 and q1 must be different rotations (q1 is q0 or -q0): they span no plane."
        )
    return a, e / length


def double_cover_figure(q0: ArrayLike | Quaternion | None = None, q1=None):
    """The great circle of the unit quaternions through ``q0`` and ``q1``, with ``-q1``.

    The plane through 0, ``q0`` and ``q1`` cuts the unit sphere of 4-space in a circle, drawn
    in an orthonormal basis of that plane. ``q1`` and ``-q1`` are the same rotation; the arc
    from ``q0`` to the nearer of the two (where :math:`q_0 \\cdot q_1 \\ge 0`) is the short way,
    the other is the long way round. An arc of :math:`\\Omega` on the sphere is a rotation by
    :math:`2\\Omega`. Defaults: the identity and 250 degrees about z.

    Returns
    -------
    Figure with one axes: the circle, the short and long arcs, three labelled points.
    """
    a = _unit(Quaternion.identity() if q0 is None else q0, "q0")
    default = Quaternion.from_axis_angle(UP, np.radians(250.0))
    b = _unit(default if q1 is None else q1, "q1")
    e0, e1 = _plane(a, b)
    omega = np.arctan2(b.wxyz @ e1, b.wxyz @ e0)  # the arc from q0 to q1, in (0, pi)
    fig, ax = figure(4.6, 4.4)
    s = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(s), np.sin(s), color=COLORS["control"], lw=1)
    # q1 sits at omega on the circle, -q1 at omega - pi: slerp toward each sweeps one arc.
    arcs = sorted([omega, omega - np.pi], key=abs)
    for end, way, color, style in (
        (arcs[0], "short way", COLORS["curve"], "-"),
        (arcs[1], "long way", COLORS["highlight"], "--"),
    ):
        sweep = np.linspace(0, end, 100)
        arc = np.degrees(abs(end))
        ax.plot(
            np.cos(sweep),
            np.sin(sweep),
            color=color,
            lw=3 if way == "short way" else 2,
            ls=style,
            label=f"{way}: {arc:.0f} deg on the sphere = a {2 * arc:.0f} deg turn",
        )
    for angle, name, color in ((0.0, "q0", COLORS["keys"]), (omega, "q1", COLORS["second"])):
        for sign, tag in ((1, ""), (-1, "-")):
            if name == "q0" and sign < 0:
                continue
            point = sign * np.array([np.cos(angle), np.sin(angle)])
            ax.plot(*point, "o", color=color, ms=8, zorder=5)
            ax.annotate(
                f"{tag}{name}", point, xytext=1.15 * point - (0.08, 0.04), fontsize=11, color=color
            )
    ax.plot(0, 0, "+", color=COLORS["control"])
    ax.set_aspect("equal")
    ax.set_xlim(-1.5, 1.5)
    ax.set_ylim(-1.85, 1.45)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"q0 . q1 = {a.wxyz @ b.wxyz:.3f}", fontsize=10)
    ax.legend(loc="lower center", fontsize=7.5)
    return fig


# --------------------------------------------------------------------------------------------
# lerp, nlerp, slerp
# --------------------------------------------------------------------------------------------


def interpolation_speed_figure(angle: float = 150.0, steps: int = 10):
    """lerp, nlerp and slerp between the identity and ``angle`` degrees about z.

    Left: the plane of the two keys on the unit circle: lerp's points on the chord at
    :math:`t = 0, 1/\\text{steps}, \\dots`, nlerp's (the same, pushed out to the circle) and
    slerp's (equal arcs). Middle: :math:`|\\mathrm{lerp}(t)|`, below 1 between the keys.
    Right: the angular speed of the rotation (rad per unit t); lerp turns like nlerp, but
    used as :math:`q v q^*` it also shrinks the object by :math:`|q|^2`.

    Returns
    -------
    Figure with three axes.
    """
    theta = np.radians(as_scalar(angle, "angle", 1.0, 180.0))
    steps = int(as_scalar(steps, "steps", 2, 50))
    q0, q1 = Quaternion.identity(), Quaternion.from_axis_angle(UP, theta)
    t_dots = np.linspace(0, 1, steps + 1)
    t = np.linspace(0, 1, 401)
    half = theta / 2  # the keys' angle on the sphere
    fig, (circle, norm, speed) = plt.subplots(1, 3, figsize=(11, 3.3))
    s = np.linspace(0, 2 * np.pi, 200)
    circle.plot(np.cos(s), np.sin(s), color=COLORS["control"], lw=1)
    chord = (1 - t_dots)[:, None] * np.array([1.0, 0.0]) + t_dots[:, None] * np.array(
        [np.cos(half), np.sin(half)]
    )
    pushed = chord / np.linalg.norm(chord, axis=1)[:, None]
    arc = np.stack([np.cos(t_dots * half), np.sin(t_dots * half)], axis=1)
    circle.plot(*chord.T, "o-", color=COLORS["second"], ms=4, lw=1, label="lerp")
    for c, p in zip(chord, pushed, strict=True):
        circle.plot(*np.array([c, p]).T, color=COLORS["second"], lw=0.6, ls=":")
    circle.plot(*pushed.T, "s", color=COLORS["second"], ms=5, mfc="none", label="nlerp")
    circle.plot(*arc.T, "o", color=COLORS["curve"], ms=4, label="slerp")
    circle.plot([0, 1], [0, 0], color=COLORS["control"], lw=0.6)
    circle.annotate("q0", (1.0, 0.0), xytext=(1.04, 0.04))
    circle.annotate("q1", arc[-1], xytext=tuple(arc[-1] + 0.05))
    circle.plot([0, np.cos(half)], [0, np.sin(half)], color=COLORS["control"], lw=0.6)
    circle.set_aspect("equal")
    circle.set_xlim(-0.2, 1.2)
    circle.set_ylim(-0.2, 1.2)
    circle.set_title(f"on the sphere: keys {np.degrees(half):.0f} deg apart", fontsize=10)
    circle.legend(fontsize=8, loc="lower left")
    lerped = lerp(q0, q1, t)
    norm.plot(t, np.asarray(lerped.norm()), color=COLORS["second"], lw=2, label="|lerp(t)|")
    norm.axhline(1.0, color=COLORS["curve"], lw=1.5, label="|slerp(t)| = |nlerp(t)| = 1")
    norm.set_ylim(0, 1.1)
    norm.set_xlabel("t")
    norm.set_title("length of the interpolated quaternion", fontsize=10)
    norm.legend(fontsize=8, loc="lower left")
    for q, name, color, style in (
        (nlerp(q0, q1, t), "lerp and nlerp", COLORS["second"], "-"),
        (slerp(q0, q1, t), "slerp", COLORS["curve"], "-"),
    ):
        mid, rate = _sampled_speed(q, t)
        speed.plot(mid, rate, color=color, lw=2, ls=style, label=name)
    speed.axhline(theta, color=COLORS["control"], lw=0.8, ls="--")
    speed.set_ylim(0, 1.9 * theta)
    speed.set_xlabel("t")
    speed.set_ylabel("rad per unit t")
    speed.set_title(f"angular speed, {np.degrees(theta):.0f} deg turn", fontsize=10)
    speed.legend(fontsize=8, loc="upper left")
    for ax in (norm, speed):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Sequences of keys: slerp, Bezier, squad
# --------------------------------------------------------------------------------------------


def sequence_keys(angles: ArrayLike | None = None) -> Quaternion:
    """Key orientations from Euler angles in degrees (default :data:`SEQUENCE_ANGLES`)."""
    return euler_quaternion(SEQUENCE_ANGLES if angles is None else angles)


def rotation_splines_figure(
    keys: ArrayLike | Quaternion | None = None, methods: tuple[str, ...] = METHODS
):
    """Rotation splines through the same keys: the nose's path and the angular velocity.

    Left: the tip of the nose on the unit sphere for each method (keys as dots). Right: the
    three components of the world angular velocity :math:`\\omega(t)`
    (:meth:`motionlib.quaternion.RotationSpline.angular_velocity`) with the key times marked:
    slerp's jumps at every interior key (a kink in the motion), Bezier's and squad's are
    continuous.

    Parameters
    ----------
    keys : (n, 4) unit quaternions at times 0, 1, ..., n - 1 (default :func:`sequence_keys`).
    methods : some of ``"slerp"``, ``"bezier"``, ``"squad"``.

    Returns
    -------
    Figure with a 3-D axes and three 2-D axes (one per component of omega).
    """
    q = sequence_keys() if keys is None else Quaternion(keys)
    methods = tuple(_method(m) for m in methods)
    if not methods:
        raise ValueError("methods must name at least one of 'slerp', 'bezier', 'squad'.")
    splines = {m: RotationSpline(q, method=m) for m in methods}
    first = splines[methods[0]]
    t = np.linspace(*first.domain, 401)
    fig = plt.figure(figsize=(10, 4.4))
    grid = fig.add_gridspec(3, 2, width_ratios=[1.1, 1])
    ax = fig.add_subplot(grid[:, 0], projection="3d")
    omega_axes = [fig.add_subplot(grid[k, 1]) for k in range(3)]
    _sphere(ax)
    for method, spline in splines.items():
        color = _METHOD_COLORS[method]
        ax.plot(*spline(t).rotate(NOSE).T, color=color, lw=2, label=method)
        omega = spline.angular_velocity(t)
        for k, oax in enumerate(omega_axes):
            oax.plot(t, omega[:, k], color=color, lw=1.6, label=method)
    noses = first.keys.rotate(NOSE)
    ax.scatter(*noses.T, color=COLORS["keys"], s=30, depthshade=False, label="keys")
    _space(ax, radius=1.05, title="tip of the nose")
    ax.legend(loc="upper left", fontsize=8)
    for k, oax in enumerate(omega_axes):
        for key_time in first.times:
            oax.axvline(key_time, color=COLORS["control"], lw=0.6)
        oax.set_ylabel(f"$\\omega_{'xyz'[k]}$")
        oax.grid(alpha=0.3)
        if k < 2:
            oax.tick_params(labelbottom=False)
    omega_axes[0].set_title("angular velocity (rad per unit time)", fontsize=10)
    omega_axes[-1].set_xlabel("t (keys at the grey lines)")
    fig.tight_layout()
    return fig


def flight_keys(angles: ArrayLike | None = None) -> Quaternion:
    """The flight's key orientations from Euler angles (default :data:`FLIGHT_ANGLES`)."""
    return euler_quaternion(FLIGHT_ANGLES if angles is None else angles)


class _Flight:
    """The flight's position curve and orientation spline, and how one frame is drawn."""

    def __init__(self, method: str, positions: ArrayLike | None, angles: ArrayLike | None):
        self.method = _method(method)
        points = FLIGHT_POSITIONS if positions is None else positions
        self.positions = as_points(points, "positions", min_count=2, dims=(3,))
        self.keys = flight_keys(angles)
        if len(self.keys) != len(self.positions):
            raise ValueError(
                f"positions and angles must have one row per key; got {len(self.positions)} "
                f"positions and {len(self.keys)} orientations."
            )
        self.path = curves.CatmullRom(self.positions)  # u = i at key i, like the spline's times
        self.spline = RotationSpline(self.keys, method=self.method)
        self.domain = self.spline.domain
        low, high = self.positions.min(axis=0), self.positions.max(axis=0)
        self.center = (low + high) / 2
        self.radius = 0.5 * float(np.max(high - low)) + 0.6

    def scene(self, ax, bare: bool = False) -> None:
        """The path, its shadow on the floor and faded airplanes at the keys."""
        u = np.linspace(*self.domain, 300)
        path = self.path(u)
        floor = self.center[2] - self.radius
        ax.plot(*path.T, color=COLORS["control"], lw=1)
        ax.plot(path[:, 0], path[:, 1], floor, color=COLORS["control"], lw=3, alpha=0.3)
        ghosts = [airplane(q, p, 1.1)[0] for p, q in zip(self.positions, self.keys, strict=True)]
        faded = Poly3DCollection(
            np.concatenate(ghosts), facecolors=_FACE_COLORS * len(ghosts), alpha=0.25
        )
        ax.add_collection3d(faded)  # one collection for all keys: one depth sort, one draw
        _space(ax, self.center, self.radius, bare=bare)

    def pose(self, t: float) -> tuple[Quaternion, FloatArray]:
        return self.spline(t), self.path(t)


def flight_explorer(
    method: str = "squad", positions: ArrayLike | None = None, angles: ArrayLike | None = None
):
    """The airplane flying through its keyed orientations, under a slider for the time.

    The orientation at time ``t`` is ``RotationSpline(keys, method=method)(t)``, the position
    a Catmull-Rom curve through ``positions`` (key ``i`` at ``t = i``). Faded airplanes mark
    the keys. Default keys: :data:`FLIGHT_ANGLES` (degrees), :data:`FLIGHT_POSITIONS`.

    Returns
    -------
    The interactive panel (slider ``t``, a ``method`` menu and the plot).
    """
    import ipywidgets as widgets

    flights = {m: _Flight(m, positions, angles) for m in METHODS}  # fails now, not in a callback
    _method(method)
    lo, hi = flights[method].domain

    def setup(fig):
        ax = fig.add_subplot(projection="3d")
        flights[method].scene(ax)  # the path and the keys: the same for every method
        body = draw_airplane(ax, scale=1.4)

        def update(t: float, method: str) -> None:
            q, p = flights[method].pose(t)
            body.set_verts(airplane(q, p, 1.4)[0])
            ax.set_title(f"{method}, t = {t:.2f}", fontsize=10)

        return update

    menu = widgets.Dropdown(options=list(METHODS), value=method, description="method")
    return explorer(setup, (5.6, 4.6), t=float_slider(lo + 1.25, lo, hi, 0.05, "t"), method=menu)


def flight_animation(
    method: str = "squad",
    frames: int = 40,
    positions: ArrayLike | None = None,
    angles: ArrayLike | None = None,
):
    """The flight of :func:`flight_explorer` as an animation of ``frames`` equal time steps.

    Returns
    -------
    IPython HTML with ``frames`` frames (at most 60).
    """
    flight = _Flight(method, positions, angles)
    count = _frames(frames)
    t = np.linspace(*flight.domain, count)
    q, p = flight.spline(t), flight.path(t)
    fig = plt.figure(figsize=(4.6, 4.2), dpi=72)
    ax = fig.add_subplot(projection="3d")
    flight.scene(ax, bare=True)
    body = draw_airplane(ax, q[0], p[0], scale=1.4)
    trail = ax.plot([], [], [], color=COLORS["highlight"], lw=2)[0]
    title = ax.text2D(0.5, 0.97, "", transform=ax.transAxes, ha="center", va="top")
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.95)

    def show(frame: int):
        body.set_verts(airplane(q[frame], p[frame], 1.4)[0])
        trail.set_data_3d(*p[: frame + 1].T)
        title.set_text(f"{method}, t = {t[frame]:.2f}")
        return [body, trail, title]

    animation = FuncAnimation(fig, show, frames=count, interval=100, blit=False)
    return animation_html(animation)


#: The smallest turn (degrees) on the slider of :func:`interpolation_speed_explorer`.
SMALLEST_TURN = 10.0


def interpolation_speed_explorer(angle: float = 150.0, steps: int = 10):
    """The picture of :func:`interpolation_speed_figure` with a slider ``turn (deg)`` (10 to 180).

    lerp, nlerp and slerp between the identity and a turn of ``angle`` degrees about z: the
    keys' plane of the unit sphere, :math:`|\\mathrm{lerp}(t)|`, and the angular speed, which
    is constant (the turn's angle per unit t) for slerp only. The artists are built once and
    given new data at each step; the speed axes' limits follow the turn (``1.9`` times it), and
    the layout (made once) leaves room for the smallest turn's tick labels, the widest.
    """
    angle = as_scalar(angle, "angle", 1.0, 180.0)
    steps = int(as_scalar(steps, "steps", 2, 50))
    t_dots = np.linspace(0, 1, steps + 1)
    t = np.linspace(0, 1, 401)

    def setup(fig):
        circle, norm, speed = fig.subplots(1, 3)
        s = np.linspace(0, 2 * np.pi, 200)
        circle.plot(np.cos(s), np.sin(s), color=COLORS["control"], lw=1)
        (chord,) = circle.plot([], [], "o-", color=COLORS["second"], ms=4, lw=1, label="lerp")
        pushes = [circle.plot([], [], color=COLORS["second"], lw=0.6, ls=":")[0] for _ in t_dots]
        (pushed,) = circle.plot(
            [], [], "s", color=COLORS["second"], ms=5, mfc="none", label="nlerp"
        )
        (arc,) = circle.plot([], [], "o", color=COLORS["curve"], ms=4, label="slerp")
        circle.plot([0, 1], [0, 0], color=COLORS["control"], lw=0.6)
        circle.annotate("q0", (1.0, 0.0), xytext=(1.04, 0.04))
        second = circle.annotate("q1", (1.0, 0.0), xytext=(1.05, 0.05))
        (radius,) = circle.plot([], [], color=COLORS["control"], lw=0.6)
        circle.set_aspect("equal")
        circle.set_xlim(-0.2, 1.2)
        circle.set_ylim(-0.2, 1.2)
        circle_title = circle.set_title("", fontsize=10)
        circle.legend(fontsize=8, loc="lower left")
        (length,) = norm.plot(t, 0 * t, color=COLORS["second"], lw=2, label="|lerp(t)|")
        norm.axhline(1.0, color=COLORS["curve"], lw=1.5, label="|slerp(t)| = |nlerp(t)| = 1")
        norm.set_ylim(0, 1.1)
        norm.set_xlabel("t")
        norm.set_title("length of the interpolated quaternion", fontsize=10)
        norm.legend(fontsize=8, loc="lower left")
        rates = [
            speed.plot([], [], color=color, lw=2, ls="-", label=name)[0]
            for name, color in (
                ("lerp and nlerp", COLORS["second"]),
                ("slerp", COLORS["curve"]),
            )
        ]
        level = speed.axhline(1.0, color=COLORS["control"], lw=0.8, ls="--")
        speed.set_xlim(*_speed_xlim(t))
        speed.set_xlabel("t")
        speed.set_ylabel("rad per unit t")
        speed_title = speed.set_title("", fontsize=10)
        speed.legend(fontsize=8, loc="upper left")
        for ax in (norm, speed):
            ax.grid(alpha=0.3)

        def update(angle: float) -> None:
            theta = np.radians(as_scalar(angle, "angle", 1.0, 180.0))
            half = theta / 2  # the keys' angle on the sphere
            q0, q1 = Quaternion.identity(), Quaternion.from_axis_angle(UP, theta)
            key = np.array([np.cos(half), np.sin(half)])
            on_chord = (1 - t_dots)[:, None] * np.array([1.0, 0.0]) + t_dots[:, None] * key
            out = on_chord / np.linalg.norm(on_chord, axis=1)[:, None]
            on_arc = np.stack([np.cos(t_dots * half), np.sin(t_dots * half)], axis=1)
            chord.set_data(*on_chord.T)
            for line, c, p in zip(pushes, on_chord, out, strict=True):
                line.set_data(*np.array([c, p]).T)
            pushed.set_data(*out.T)
            arc.set_data(*on_arc.T)
            second.xy = tuple(on_arc[-1])
            second.set_position(tuple(on_arc[-1] + 0.05))
            radius.set_data([0, key[0]], [0, key[1]])
            circle_title.set_text(f"on the sphere: keys {np.degrees(half):.0f} deg apart")
            length.set_ydata(np.asarray(lerp(q0, q1, t).norm()))
            for line, q in zip(rates, (nlerp(q0, q1, t), slerp(q0, q1, t)), strict=True):
                line.set_data(*_sampled_speed(q, t))
            level.set_ydata([theta, theta])
            speed.set_ylim(0, 1.9 * theta)
            speed_title.set_text(f"angular speed, {np.degrees(theta):.0f} deg turn")

        # One layout for every turn, made for the widest tick labels (the smallest turn's
        # 0.00 to 0.30), so that no label of the speed axes reaches into its neighbour.
        update(SMALLEST_TURN)
        fig.tight_layout()
        update(angle)
        return update

    return explorer(setup, (11.0, 3.3), angle=float_slider(angle, 10.0, 180.0, 10.0, "turn (deg)"))


def _speed_xlim(t: FloatArray) -> tuple[float, float]:
    """The x limits autoscaling gives the speed curves, sampled at the midpoints of ``t``."""
    mid = (t[:-1] + t[1:]) / 2
    margin = 0.05 * (mid[-1] - mid[0])
    return float(mid[0] - margin), float(mid[-1] + margin)
