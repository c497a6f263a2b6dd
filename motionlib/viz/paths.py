"""Pictures of Lesson 4, *Path following*: moving frames, cameras, banking, and the roller coaster.

Static figures return the :class:`matplotlib.figure.Figure` they draw; explorers are declared
with :func:`motionlib.viz.explorer` (the figure is built once and its artists are updated in
place when a control moves, so that a 3-D view turned with the mouse stays turned; the first
slider always changes the picture) and return its panel; animations return JavaScript HTML
from :func:`motionlib.viz.animation_html`. The frames come from :mod:`motionlib.frames` and
the ride from :mod:`motionlib.coaster`; this module only draws them.

3-D animations hide their axes (mplot3d spends most of its time on panes and ticks) and draw
the path's shadow on the ground instead, so that depth stays readable.
"""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.collections import LineCollection
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection
from numpy.typing import ArrayLike

from .. import arclength, coaster, curves, frames
from .._validate import (
    FloatArray,
    as_order,
    as_parameter,
    as_points,
    as_scalar,
    shape_output,
)
from ..curves.base import is_curve
from ._arrows3d import arrow3d
from ._common import COLORS, animation_html, figure, float_slider, int_slider
from ._explorer import explorer

__all__ = [
    "COASTER_POINTS",
    "FLIGHT_KEYS",
    "ORIENTATIONS",
    "Helix",
    "Loop",
    "banking_explorer",
    "banking_figure",
    "camera_animation",
    "camera_path",
    "camera_view",
    "flight_animation",
    "flight_explorer",
    "flight_path",
    "fly",
    "frame_explorer",
    "frames_figure",
    "frenet_problems_figure",
    "g_force_figure",
    "hills",
    "lean_explorer",
    "noisy_path",
    "path_editor",
    "profile_figure",
    "ride_animation",
    "ride_explorer",
    "smoothing_explorer",
    "smoothing_figure",
    "terrain_figure",
    "track_figure",
]

#: Keys of the flight path: a straight run, a climbing left turn, then an S-bend in the level
#: (its inflection is where the Frenet frame flips) and a last right turn.
FLIGHT_KEYS = np.array(
    [
        [-9.0, 0.0, 2.0],
        [-6.0, 0.0, 2.0],
        [-3.0, 0.0, 2.0],
        [0.0, 0.0, 2.0],
        [3.5, 1.0, 3.0],
        [5.0, 4.5, 4.0],
        [2.5, 7.5, 4.0],
        [-1.0, 9.0, 4.0],
        [-4.5, 10.5, 4.0],
        [-6.0, 14.0, 4.0],
        [-3.0, 17.0, 4.0],
    ]
)

#: Points the lesson's roller coaster passes through (metres): the station, a lift hill to
#: 24 m, the first drop into a wide left turn, a low hill on the back straight, a second turn
#: and the run home to the brakes. The rider stays pressed into the seat all the way round.
COASTER_POINTS = np.array(
    [
        [0, 0, 1], [20, 0, 2], [36, 0, 10], [50, 0, 19], [64, 0, 24], [80, 0, 19],
        [97, 3, 8], [115, 11, 3], [132, 31, 5], [132, 56, 8], [115, 73, 8], [92, 81, 5],
        [70, 84, 6], [48, 84, 4], [28, 87, 3], [8, 81, 4], [-8, 64, 4], [-17, 42, 3],
        [-14, 20, 2],
    ],
    dtype=float,
)  # fmt: skip

#: The orientations :func:`fly` knows, in the order the lesson meets them.
ORIENTATIONS = ("frenet", "rmf", "coi", "banked")

_TITLES = {
    "frenet": "Frenet frame",
    "rmf": "rotation-minimizing",
    "coi": "looking ahead (COI)",
    "banked": "banked into turns",
}


def flight_path() -> curves.BSpline:
    """The path of the flying pictures: the cubic B-spline of :data:`FLIGHT_KEYS`.

    A B-spline is C2, so its curvature (and a bank angle computed from it) has no jumps;
    four collinear control points make its first segment straight.
    """
    return curves.BSpline(FLIGHT_KEYS)


class Helix:
    """The circular helix ``(r cos u, r sin u, c u)``: a curve with exact derivatives.

    Its Frenet frame is known in closed form (do Carmo 1.6): curvature
    ``kappa = r / (r^2 + c^2)`` and torsion ``tau = c / (r^2 + c^2)``, both constant.

    Parameters
    ----------
    radius : ``r``, positive.
    pitch : ``c``, the rise per radian (``2 pi c`` per turn).
    turns : the domain is ``(0, 2 pi turns)``.
    """

    def __init__(self, radius: float = 2.0, pitch: float = 0.5, turns: float = 2.0):
        self.radius = as_scalar(radius, "radius")
        if self.radius <= 0:
            raise ValueError(f"radius must be positive; got {self.radius:g}.")
        self.pitch = as_scalar(pitch, "pitch")
        turns = as_scalar(turns, "turns")
        if turns <= 0:
            raise ValueError(f"turns must be positive; got {turns:g}.")
        self.domain = (0.0, 2 * np.pi * turns)

    def __call__(self, u: ArrayLike) -> FloatArray:
        return self.derivative(u, 0)

    def derivative(self, u: ArrayLike, order: int = 1) -> FloatArray:
        """``d^k P / du^k``: the circle's derivatives cycle with period 4; the rise is linear."""
        order = as_order(order)
        uu, scalar = as_parameter(u, "u", self.domain)
        c, s = np.cos(uu), np.sin(uu)
        x = self.radius * (c, -s, -c, s)[order % 4]
        y = self.radius * (s, c, -s, -c)[order % 4]
        rise = (self.pitch * uu, np.full_like(uu, self.pitch))[order] if order < 2 else 0 * uu
        return shape_output(np.stack([x, y, rise], axis=-1), scalar)

    @property
    def curvature(self) -> float:
        """``r / (r^2 + c^2)``."""
        return self.radius / (self.radius**2 + self.pitch**2)

    @property
    def torsion(self) -> float:
        """``c / (r^2 + c^2)``."""
        return self.pitch / (self.radius**2 + self.pitch**2)


class Loop:
    """A vertical circular loop of radius ``r``: ``(r sin u, 0, r (1 - cos u))``, exact derivatives.

    ``u = 0`` is the bottom, where the loop heads along +x; ``u = pi`` the top. Curvature
    ``1 / r`` everywhere, and the centre of curvature is the loop's centre ``(0, 0, r)``.
    """

    def __init__(self, radius: float = 8.0):
        self.radius = as_scalar(radius, "radius")
        if self.radius <= 0:
            raise ValueError(f"radius must be positive; got {self.radius:g}.")
        self.domain = (0.0, 2 * np.pi)

    def __call__(self, u: ArrayLike) -> FloatArray:
        return self.derivative(u, 0)

    def derivative(self, u: ArrayLike, order: int = 1) -> FloatArray:
        """``d^k P / du^k``: sines and cosines with period 4 in the order."""
        order = as_order(order)
        uu, scalar = as_parameter(u, "u", self.domain)
        cycle = (np.sin(uu), np.cos(uu), -np.sin(uu), -np.cos(uu))
        x = self.radius * cycle[order % 4]
        z = self.radius * (1 - np.cos(uu)) if order == 0 else self.radius * cycle[(order - 1) % 4]
        return shape_output(np.stack([x, np.zeros_like(uu), z], axis=-1), scalar)


# --------------------------------------------------------------------------------------------
# Small helpers
# --------------------------------------------------------------------------------------------


def _check_curve(curve: Any, name: str = "curve") -> None:
    if not is_curve(curve):
        raise ValueError(
            f"{name} must be a curve with curve(u), curve.derivative(u, order) and curve.domain; "
            f"got {type(curve).__name__}."
        )


def _frame_count(count: Any, name: str = "count", low: int = 2, high: int = 60) -> int:
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)):
        raise ValueError(f"{name} must be an integer; got {count!r}.")
    if not low <= count <= high:
        raise ValueError(f"{name} must be between {low} and {high}; got {count}.")
    return int(count)


def _choice(value: Any, name: str, options: tuple[str, ...]) -> str:
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(options)}; got {value!r}.")
    return value


def _points3(curve: Any, u: FloatArray) -> FloatArray:
    p = np.atleast_2d(curve(u))
    return p if p.shape[1] == 3 else np.hstack([p, np.zeros((len(p), 3 - p.shape[1]))])


def _box(
    ax, points: FloatArray, margin: float = 0.04, floor: float | None = None, zoom: float = 1.3
) -> None:
    """Equal scales on the three axes around ``points`` (and the floor, if given)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    if floor is not None:
        lo[2] = min(lo[2], floor)
    size = float(np.max(hi - lo))
    pad = margin * size
    lo, hi = lo - pad, hi + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(np.maximum(hi - lo, 0.05 * size), zoom=zoom)


def _bare(ax, elevation: float = 28, azimuth: float = -60) -> None:
    """Hide the axes of a 3-D panel (fast to redraw) and set the view."""
    ax.set_axis_off()
    ax.view_init(elev=elevation, azim=azimuth)
    ax.set_proj_type("persp", focal_length=0.6)


def _play(fig, show, count: int, interval: int):
    """``FuncAnimation(fig, show)`` as JavaScript HTML (``animation_html`` draws each frame once)."""
    return animation_html(FuncAnimation(fig, show, frames=count, interval=interval, blit=False))


def _label_axes(ax, unit: str = "") -> None:
    """Label the x, y and z axes of a 3-D plot (with a unit such as " (m)")."""
    ax.set_xlabel("x" + unit)
    ax.set_ylabel("y" + unit)
    ax.set_zlabel("z" + unit)


def _caption(ax, text: str) -> None:
    """A title for a 3-D panel of an animation, as plain text (a real title makes matplotlib
    measure the hidden axes on every frame)."""
    ax.text2D(0.5, 0.97, text, transform=ax.transAxes, ha="center", va="top", fontsize=9)


def _ground(ax, points: FloatArray, floor: float) -> None:
    """The path's shadow on the ground plane ``z = floor``."""
    ax.plot(points[:, 0], points[:, 1], np.full(len(points), floor), color="#c8c8c8", lw=1)


def _glider(position: FloatArray, matrix: FloatArray, size: float) -> list[FloatArray]:
    """A paper glider at ``position`` turned by ``matrix`` (columns forward, up, right).

    Two triangles in the glider's own coordinates (x forward, y up, z right): the wings and
    a tail fin that points up, so that a roll or a flip of the frame is plain to see.
    """
    wings = np.array([[1.0, 0.0, 0.0], [-0.6, 0.0, -0.9], [-0.6, 0.0, 0.9]])
    fin = np.array([[-0.1, 0.0, 0.0], [-0.6, 0.0, 0.0], [-0.6, 0.55, 0.0]])
    return [position + size * shape @ matrix.T for shape in (wings, fin)]


_GLIDER_COLORS = [COLORS["highlight"], COLORS["keys"]]


def _arrows(ax, base: FloatArray, vectors: dict[str, FloatArray], length: float) -> list:
    """3-D arrows from ``base`` (one per named direction), coloured tangent/normal/binormal.

    Returns the :class:`motionlib.viz._arrows3d.Arrow3D` of each, to be moved in place.
    """
    colors = [COLORS["highlight"], COLORS["second"], COLORS["third"]]
    return [
        arrow3d(ax, base, length * np.asarray(v), color, label=label, lw=2, ratio=0.2)
        for (label, v), color in zip(vectors.items(), colors, strict=False)
    ]


# --------------------------------------------------------------------------------------------
# Frames along a path
# --------------------------------------------------------------------------------------------


def frame_explorer(curve: Any = None, samples: int = 241):
    """Slide a point along a 3-D curve and watch its moving frame: tangent, normal, binormal.

    Sliders: ``position`` (how far along the curve, 0 to 1 of its parameter domain, the first
    slider) and ``kind`` ("frenet" or "rmf"). The title gives the curvature and torsion of the
    Frenet frame there. The frames are computed once on ``samples`` parameters (so that the
    rotation-minimizing frame is carried from the start, as it must be).

    Returns
    -------
    The interactive panel.
    """
    curve = Helix() if curve is None else curve
    _check_curve(curve)
    count = _frame_count(samples, "samples", 10, 5000)
    u = np.linspace(*curve.domain, count)
    points = _points3(curve, u)
    kinds = {"frenet": frames.frenet(curve, u), "rmf": frames.rotation_minimizing(curve, u)}
    size = float(np.max(np.ptp(points, axis=0)))
    import ipywidgets as widgets

    def setup(fig):
        ax = fig.add_subplot(projection="3d")
        ax.plot(*points.T, color=COLORS["control"], lw=1.5)
        (flown,) = ax.plot([], [], [], color=COLORS["curve"], lw=2.5)
        (dot,) = ax.plot([], [], [], "o", color=COLORS["keys"], ms=6)
        zero = np.zeros(3)
        arrows = _arrows(ax, points[0], {"T": zero, "N": zero, "B": zero}, 0.25 * size)
        _box(ax, points)
        ax.legend(loc="upper left", fontsize=8)
        _label_axes(ax)
        ax.set_title(" ", fontsize=9)
        fig.tight_layout()

        def update(position: float, kind: str) -> None:
            i = round(position * (count - 1))
            f, fr = kinds[kind], kinds["frenet"]
            flown.set_data_3d(*points[: i + 1].T)
            dot.set_data_3d(*points[i : i + 1].T)
            for arrow, v in zip(arrows, (f.tangent[i], f.normal[i], f.binormal[i]), strict=True):
                arrow.move(points[i], 0.25 * size * v)
            ax.set_title(
                f"{_TITLES[kind]} at u = {u[i]:.2f}:  kappa = {fr.curvature[i]:.3f}, "
                f"tau = {fr.torsion[i]:.3f}",
                fontsize=9,
            )

        return update

    return explorer(
        setup,
        (5.2, 4.4),
        position=float_slider(0.3, 0.0, 1.0, 0.01, "position"),
        kind=widgets.Dropdown(options=["frenet", "rmf"], value="frenet", description="frame"),
    )


def _sail(ax, points: FloatArray, up: FloatArray, width: float, color: str):
    """A one-sided ribbon from the path toward each frame's normal: it shows which way is up."""
    tops = points + width * up
    quads = np.stack([points[:-1], points[1:], tops[1:], tops[:-1]], axis=1)
    ax.add_collection3d(Poly3DCollection(quads, facecolor=color, edgecolor="none", alpha=0.6))
    ax.plot(*tops.T, color=color, lw=0.8)


def frames_figure(
    curve: Any = None, kinds: tuple[str, ...] = ("frenet", "rmf"), samples: int = 240
):
    """The same path with each kind of moving frame, drawn as a sail along the path.

    The sail rises from the path (black, its start marked by a circle) along each frame's
    normal, the "up" of an object flying it; the grey curve is the path's shadow on the ground
    plane below it. The axes are labelled and the legend names the three. Where the Frenet sail
    jumps to the other side, its normal has flipped (an inflection); on the straight start it
    is the filled-in normal of :func:`motionlib.frames.frenet`. The rotation-minimizing
    sail turns only as much as the path forces it to; the banked one leans into the turns.

    Parameters
    ----------
    curve : the path (default :func:`flight_path`).
    kinds : any of "frenet", "rmf", "coi", "banked" (see :func:`fly`), one panel each.
    samples : points along the path.

    Returns
    -------
    Figure with one labelled 3-D axes per kind, each with a legend.
    """
    curve = flight_path() if curve is None else curve
    _check_curve(curve)
    if not kinds or isinstance(kinds, str):
        raise ValueError("kinds must be a non-empty tuple of frame kinds, e.g. ('frenet', 'rmf').")
    for kind in kinds:
        _choice(kind, "each of kinds", ORIENTATIONS)
    count = _frame_count(samples, "samples", 10, 2000)
    u = np.linspace(*curve.domain, count)
    points = _points3(curve, u)
    size = float(np.max(np.ptp(points, axis=0)))
    floor = float(points[:, 2].min()) - 0.1 * size
    fig = plt.figure(figsize=(4.6 * len(kinds), 4.6))
    colors = [COLORS["curve"], COLORS["second"], COLORS["third"], COLORS["highlight"]]
    for k, kind in enumerate(kinds):
        ax = fig.add_subplot(1, len(kinds), k + 1, projection="3d")
        f = _orientation(curve, u, kind)
        _sail(ax, points, f.normal, 0.05 * size, colors[k % 4])
        ax.plot(*points.T, color=COLORS["keys"], lw=1.2, label="path")
        ax.plot(*points[0], "o", color=COLORS["keys"], ms=6, mfc="white", label="start")
        _ground(ax, points, floor)
        _box(ax, points, floor=floor, zoom=0.95)  # the whole path, straight start included
        ax.view_init(elev=28, azim=-60)
        _label_axes(ax)
        ax.tick_params(labelsize=7)
        ax.locator_params(axis="z", nbins=4)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_pane_color((1.0, 1.0, 1.0, 0.0))  # clear panes: the shadow shows
        ax.set_title(_TITLES[kind], fontsize=10)
        handles, labels = ax.get_legend_handles_labels()
        handles += [
            plt.Rectangle((0, 0), 1, 1, color=colors[k % 4], alpha=0.6),
            plt.Line2D([], [], color="#c8c8c8", lw=1),
        ]
        labels += ["sail: from the path along the normal", "shadow of the path on the ground"]
        ax.legend(handles, labels, fontsize=7, loc="upper left")
    fig.suptitle(
        "each frame's normal (the object's up) drawn as a sail along the path", fontsize=10
    )
    fig.tight_layout()
    return fig


def frenet_problems_figure():
    """Where the Frenet frame misbehaves: a straight stretch and an inflection, from above.

    Left: a cubic B-spline with a straight middle (four collinear control points make one
    segment straight, the spline stays C2): the normal is undefined there and :func:`motionlib.frames.frenet` interpolates it (drawn in
    the highlight colour). Right: an S-bend: at the inflection the normal jumps to the other
    side of the path.

    Returns
    -------
    Figure with two axes, each with the path and its normals as a quiver.
    """
    straight = curves.BSpline(
        [[0, 4], [0.5, 1], [2, 0], [5, 0], [7, 0], [9, 0], [11.5, 1], [12, 4]]
    )
    s_bend = curves.Bezier([[0, 0], [5, 4.5], [7, -4.5], [12, 0]])
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
    for ax, curve, title in (
        (axes[0], straight, "a straight stretch: N undefined, filled in"),
        (axes[1], s_bend, "an inflection: N flips to the other side"),
    ):
        u = np.linspace(*curve.domain, 61)
        f = frames.frenet(curve, u)
        p = f.positions
        ax.plot(*curve(np.linspace(*curve.domain, 400)).T, color=COLORS["curve"], lw=2)
        filled = f.degenerate
        for mask, color in ((~filled, COLORS["second"]), (filled, COLORS["highlight"])):
            ax.quiver(
                p[mask, 0],
                p[mask, 1],
                f.normal[mask, 0],
                f.normal[mask, 1],
                color=color,
                angles="xy",
                scale_units="xy",
                scale=1.6,
                width=0.004,
            )
        for i in frames.normal_flips(f):
            ax.plot(
                *((p[i] + p[i + 1]) / 2)[:2],
                "o",
                ms=10,
                mfc="none",
                color=COLORS["highlight"],
                mew=2,
            )
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("x")
        ax.set_ylabel("y")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Flying the path
# --------------------------------------------------------------------------------------------


def _orientation(curve: Any, u: FloatArray, kind: str, speed: float = 6.0) -> frames.Frames:
    """Frames of one orientation choice at the parameters ``u`` (in path order)."""
    if kind == "frenet":
        return frames.frenet(curve, u)
    if kind == "coi":
        return frames.center_of_interest(curve, u, 2.0, up=(0, 0, 1))
    upright = frames.rotation_minimizing(curve, u, normal0=(0, 0, 1))
    if kind == "rmf":
        return upright
    return frames.bank(upright, frames.curvature_vector(curve, u), speed, smooth=5)


def fly(curve: Any, kind: str, count: int, speed: float = 6.0) -> frames.Frames:
    """``count`` frames at equal steps of arc length along a curve, oriented by ``kind``.

    ``kind`` is one of :data:`ORIENTATIONS`: the Frenet frame, the rotation-minimizing frame
    started upright, a camera looking 2 length units ahead on the path (center of interest)
    with world up, or the upright rotation-minimizing frame banked into the turns for
    ``speed`` (:func:`motionlib.frames.bank`, ``tan(phi) = v^2 kappa / g``).
    """
    _check_curve(curve)
    _choice(kind, "kind", ORIENTATIONS)
    n = _frame_count(count, "count", 2, 5000)
    speed = as_scalar(speed, "speed", low=0.0)
    motion = frames.follow_path(curve, 1.0, n - 1, orientation="rmf", normal0=(0, 0, 1))
    return _orientation(curve, motion.u, kind, speed)


def flight_animation(
    curve: Any = None, kinds: tuple[str, ...] = ("frenet", "rmf", "banked"), count: int = 40
):
    """A glider flies the path once in each panel, each oriented its own way.

    At constant speed (equal steps of arc length, Lesson 2). Watch the Frenet glider fly the
    straight start tilted at one constant angle (:func:`motionlib.frames.frenet` fills the
    undefined normal there with the first bend's normal; it does not spin) and turn over once,
    at the inflection, the rotation-minimizing one stay level but never lean, and the banked one
    lean into every turn.

    Parameters
    ----------
    curve : the path (default :func:`flight_path`).
    kinds : orientations (see :func:`fly`), one panel each, at most four.
    count : number of animation frames, 2 to 60.

    Returns
    -------
    IPython HTML with ``count`` frames.
    """
    curve = flight_path() if curve is None else curve
    _check_curve(curve)
    if not kinds or isinstance(kinds, str) or len(kinds) > 4:
        raise ValueError(
            "kinds must be a tuple of one to four orientations, e.g. ('frenet', 'rmf')."
        )
    for kind in kinds:
        _choice(kind, "each of kinds", ORIENTATIONS)
    count = _frame_count(count)
    poses = [fly(curve, kind, count) for kind in kinds]
    points = poses[0].positions
    size = float(np.max(np.ptp(points, axis=0)))
    floor = float(points[:, 2].min()) - 0.15 * size
    fig = plt.figure(figsize=(2.9 * len(kinds), 3.0), dpi=72)
    gliders = []
    for k, kind in enumerate(kinds):
        ax = fig.add_subplot(1, len(kinds), k + 1, projection="3d")
        ax.plot(*points.T, color=COLORS["control"], lw=1.2)
        _ground(ax, points, floor)
        glider = Poly3DCollection(
            _glider(points[0], poses[k].matrices()[0], 0.09 * size),
            facecolors=_GLIDER_COLORS,
            edgecolor="k",
            lw=0.4,
        )
        ax.add_collection3d(glider)
        gliders.append(glider)
        _box(ax, points, margin=0.06, floor=floor, zoom=1.0)
        _bare(ax)
        _caption(ax, _TITLES[kind])
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1, wspace=0)

    def show(i: int):
        for glider, pose in zip(gliders, poses, strict=True):
            glider.set_verts(_glider(points[i], pose.matrices()[i], 0.09 * size))
        return gliders

    return _play(fig, show, count, 120)


def flight_explorer(curve: Any = None, samples: int = 200):
    """Scrub time with a slider: the glider on the path at time ``t`` (0 to 1 of the flight).

    Sliders: ``t`` (the first) and ``frame`` (the orientation, one of :data:`ORIENTATIONS`).
    The path flown so far is drawn darker, with a few earlier poses as a trail.

    Returns
    -------
    The interactive panel.
    """
    curve = flight_path() if curve is None else curve
    _check_curve(curve)
    count = _frame_count(samples, "samples", 10, 2000)
    poses = {kind: fly(curve, kind, count) for kind in ORIENTATIONS}
    matrices = {kind: pose.matrices() for kind, pose in poses.items()}
    points = poses["rmf"].positions
    size = float(np.max(np.ptp(points, axis=0)))
    floor = float(points[:, 2].min()) - 0.15 * size
    import ipywidgets as widgets

    def setup(fig):
        ax = fig.add_subplot(projection="3d")
        ax.plot(*points.T, color=COLORS["control"], lw=1.2)
        (flown,) = ax.plot([], [], [], color=COLORS["curve"], lw=2.2)
        _ground(ax, points, floor)
        trail = Poly3DCollection([], facecolor=COLORS["control"], alpha=0.35)
        ax.add_collection3d(trail)
        glider = Poly3DCollection([], facecolors=_GLIDER_COLORS, edgecolor="k", lw=0.5)
        ax.add_collection3d(glider)
        _box(ax, points, floor=floor)
        ax.view_init(elev=28, azim=-60)
        _label_axes(ax)
        ax.set_title(" ", fontsize=10)
        fig.tight_layout()

        def update(t: float, frame: str) -> None:
            i = round(t * (count - 1))
            m = matrices[frame]
            flown.set_data_3d(*points[: i + 1].T)
            earlier = range(max(0, i - 40), i, 10)
            trail.set_verts(
                [face for j in earlier for face in _glider(points[j], m[j], 0.06 * size)]
            )
            glider.set_verts(_glider(points[i], m[i], 0.08 * size))
            ax.set_title(f"{_TITLES[frame]}, t = {t:.2f}", fontsize=10)

        return update

    return explorer(
        setup,
        (5.6, 4.2),
        t=float_slider(0.35, 0.0, 1.0, 0.01, "t"),
        frame=widgets.Dropdown(options=list(ORIENTATIONS), value="frenet", description="frame"),
    )


# --------------------------------------------------------------------------------------------
# A camera with a center of interest
# --------------------------------------------------------------------------------------------

#: Edges of the little scene the camera films: a cube and a tower on a ground square.
_CUBE = np.array([[x, y, z] for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (0.0, 2.0)])
_CUBE_EDGES = [
    (a, b) for a in range(8) for b in range(a + 1, 8) if np.count_nonzero(_CUBE[a] != _CUBE[b]) == 1
]


def _scene_segments() -> FloatArray:
    """Line segments of the scene: the cube, a tower and the ground grid, shape ``(m, 2, 3)``."""
    cube = [(_CUBE[a], _CUBE[b]) for a, b in _CUBE_EDGES]
    tower = [((3.0, -2.5, 0.0), (3.0, -2.5, 4.0)), ((3.0, -2.5, 4.0), (3.5, -2.5, 3.5))]
    ticks = np.linspace(-5, 5, 6)
    grid = [((t, -5.0, 0.0), (t, 5.0, 0.0)) for t in ticks]
    grid += [((-5.0, t, 0.0), (5.0, t, 0.0)) for t in ticks]
    return np.array(cube + tower + grid, dtype=float)


def camera_path() -> curves.CatmullRom:
    """A closed camera path circling the scene, rising and falling as it goes."""
    angle = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    radius = 9 + 1.5 * np.cos(2 * angle)
    keys = np.column_stack(
        [radius * np.cos(angle), radius * np.sin(angle), 3 + 1.5 * np.sin(angle)]
    )
    return curves.CatmullRom(keys, closed=True)


def camera_view(
    points: ArrayLike, position: ArrayLike, camera: frames.Frames, focal: float = 1.2
) -> FloatArray:
    """Pinhole projection of world points into a camera at ``position`` with frame ``camera``.

    With the camera's forward ``F`` (its frame's tangent), up ``U`` and right ``R``, a point
    ``p`` has eye coordinates ``x = (p - c) . R``, ``y = (p - c) . U``, depth
    ``d = (p - c) . F``, and lands on the image at

    .. math:: (X, Y) = f \\left( \\frac{x}{d}, \\frac{y}{d} \\right)

    Points behind the camera (``d <= 0.05``) give NaN, which matplotlib leaves undrawn.
    """
    p = np.asarray(points, dtype=float)
    c = np.asarray(position, dtype=float)
    rel = p - c
    depth = rel @ camera.tangent
    x, y = rel @ camera.binormal, rel @ camera.normal
    visible = depth > 0.05
    safe = np.where(visible, depth, 1.0)
    f = as_scalar(focal, "focal")
    return np.where(visible[..., None], f * np.stack([x / safe, y / safe], axis=-1), np.nan)


def camera_animation(coi: Any = None, count: int = 40):
    """A camera flies around a small scene and keeps looking at its center of interest.

    Left, the world: the camera's path, the camera (a small pyramid along its view direction)
    and the center of interest. Right, what the camera sees (a pinhole projection,
    :func:`camera_view`). With the default ``coi`` the camera keeps the cube centred; pass a
    number to look that far ahead along the path instead.

    Returns
    -------
    IPython HTML with ``count`` frames.
    """
    coi = (0.0, 0.0, 1.0) if coi is None else coi
    count = _frame_count(count)
    path = camera_path()
    u = np.linspace(*path.domain, count + 1)[:-1]
    cameras = frames.center_of_interest(path, u, coi, up=(0, 0, 1))
    positions = cameras.positions
    scene = _scene_segments()
    trace = _points3(path, np.linspace(*path.domain, 200))
    fig = plt.figure(figsize=(8.0, 3.4), dpi=72)
    world = fig.add_subplot(1, 2, 1, projection="3d")
    view = fig.add_subplot(1, 2, 2)
    world.add_collection3d(Line3DCollection(scene, colors=COLORS["control"], lw=0.8))
    world.plot(*trace.T, color=COLORS["curve"], lw=1.2)
    target = _targets(path, u, positions, coi)
    marker = world.plot(*target[0], "*", color=COLORS["highlight"], ms=10)[0]
    camera = Poly3DCollection(
        _pyramid(positions[0], cameras, 0),
        facecolor=COLORS["second"],
        edgecolor="k",
        lw=0.4,
        alpha=0.9,
    )
    world.add_collection3d(camera)
    _box(world, np.vstack([trace, scene.reshape(-1, 3)]))
    _bare(world, elevation=30)
    _caption(world, "the world")
    lines = LineCollection([], colors=COLORS["keys"], lw=1.2)
    view.add_collection(lines)
    view.set_xlim(-1, 1)
    view.set_ylim(-0.75, 0.75)
    view.set_aspect("equal")
    view.set_xticks([])
    view.set_yticks([])
    view.set_title("what the camera sees", fontsize=9)
    fig.tight_layout()

    def show(k: int):
        one = _single(cameras, k)
        lines.set_segments(list(camera_view(scene, positions[k], one)))
        camera.set_verts(_pyramid(positions[k], cameras, k))
        marker.set_data_3d(*target[k, :, None])
        return [lines, camera, marker]

    return _play(fig, show, count, 120)


def _targets(path: Any, u: FloatArray, positions: FloatArray, coi: Any) -> FloatArray:
    """Where the camera looks: a fixed point, or a distance ahead around the closed path."""
    if isinstance(coi, (int, float, np.integer, np.floating)) and not isinstance(coi, bool):
        table = arclength.ArcLength(path)
        ahead = np.mod(np.asarray(table.arc_length(u)) + float(coi), table.length)
        return _points3(path, np.asarray(table.parameter(ahead)))
    point = as_points(np.atleast_2d(coi), "coi", min_count=1, dims=(3,))
    if len(point) != 1:
        raise ValueError(
            f"coi must be one point (3,) or a distance ahead; got {len(point)} points."
        )
    return np.repeat(point, len(positions), axis=0)


def _single(f: frames.Frames, k: int) -> frames.Frames:
    return frames.Frames(f.tangent[k], f.normal[k], f.binormal[k])


def _pyramid(apex: FloatArray, f: frames.Frames, k: int, size: float = 1.2) -> list[FloatArray]:
    """Four triangles of a view pyramid from the camera at ``apex`` along its forward axis."""
    forward, up, right = f.tangent[k], f.normal[k], f.binormal[k]
    centre = apex + size * forward
    corners = [
        centre + 0.5 * size * (a * right + b * 0.75 * up)
        for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))
    ]
    return [np.array([apex, corners[i], corners[(i + 1) % 4]]) for i in range(4)]


# --------------------------------------------------------------------------------------------
# Banking
# --------------------------------------------------------------------------------------------


def banking_figure(curve: Any = None, speeds: tuple[float, ...] = (3.0, 6.0, 9.0)):
    """Bank angles along a path for several speeds: ``phi = atan(v^2 kappa_lat / g)``.

    Top: the path seen from above. Bottom: the roll angle of the upright rotation-minimizing
    frame banked by :func:`motionlib.frames.bank_angles` (clamped at 60 degrees), against the
    distance flown.

    Returns
    -------
    Figure with two axes; the bottom one has a line per speed.
    """
    curve = flight_path() if curve is None else curve
    _check_curve(curve)
    if not len(speeds):
        raise ValueError("speeds must hold at least one speed.")
    motion = frames.follow_path(curve, 1.0, 300, normal0=(0, 0, 1))
    upright = frames.rotation_minimizing(curve, motion.u, normal0=(0, 0, 1))
    kappa = frames.curvature_vector(curve, motion.u)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5.6), gridspec_kw={"height_ratios": [3, 2]})
    top.plot(motion.positions[:, 0], motion.positions[:, 1], color=COLORS["curve"], lw=2)
    top.set_aspect("equal", adjustable="datalim")
    top.set_title("the path from above", fontsize=10)
    top.set_xlabel("x")
    top.set_ylabel("y")
    colors = [COLORS["third"], COLORS["second"], COLORS["highlight"], COLORS["curve"]]
    for k, v in enumerate(speeds):
        v = as_scalar(v, "each of speeds", low=0.0)
        phi = frames.bank_angles(upright, kappa, v)
        bottom.plot(motion.s, np.degrees(phi), color=colors[k % 4], lw=2, label=f"v = {v:g}")
    bottom.axhline(0, color=COLORS["control"], lw=0.8)
    bottom.set_xlabel("distance along the path s")
    bottom.set_ylabel("bank angle (degrees)")
    bottom.legend(fontsize=8, loc="best")
    fig.tight_layout()
    return fig


def banking_explorer(curve: Any = None):
    """Gliders along the path, banked for the speed on the slider (``speed``, the first one).

    ``gain`` exaggerates (> 1) or softens (< 1) the physical lean.

    Returns
    -------
    The interactive panel.
    """
    curve = flight_path() if curve is None else curve
    _check_curve(curve)
    upright = fly(curve, "rmf", 13)
    u = upright.u
    kappa = frames.curvature_vector(curve, u)
    points = upright.positions
    dense = _points3(curve, np.linspace(*curve.domain, 300))
    size = float(np.max(np.ptp(dense, axis=0)))
    floor = float(dense[:, 2].min()) - 0.15 * size

    def setup(fig):
        ax = fig.add_subplot(projection="3d")
        ax.plot(*dense.T, color=COLORS["control"], lw=1.2)
        _ground(ax, dense, floor)
        gliders = Poly3DCollection(
            [], facecolors=_GLIDER_COLORS * len(points), edgecolor="k", lw=0.4
        )
        ax.add_collection3d(gliders)
        _box(ax, dense, floor=floor)
        ax.view_init(elev=20, azim=-75)
        ax.set_title(" ", fontsize=10)
        fig.tight_layout()

        def update(speed: float, gain: float) -> None:
            m = frames.bank(upright, kappa, speed, gain=gain).matrices()
            gliders.set_verts(
                [face for i in range(len(points)) for face in _glider(points[i], m[i], 0.07 * size)]
            )
            phi = frames.bank_angles(upright, kappa, speed, gain=gain)
            largest = np.degrees(np.max(np.abs(phi)))
            ax.set_title(f"banked for v = {speed:.1f}: largest lean {largest:.0f} deg", fontsize=10)

        return update

    return explorer(
        setup,
        (5.6, 4.2),
        speed=float_slider(6.0, 0.0, 12.0, 0.5, "speed"),
        gain=float_slider(1.0, 0.0, 2.0, 0.1, "gain"),
    )


# --------------------------------------------------------------------------------------------
# Smoothing a hand-drawn path, and a path on a terrain
# --------------------------------------------------------------------------------------------


def noisy_path(count: int = 60, noise: float = 0.12, seed: int = 4) -> FloatArray:
    """A "hand-drawn" path: points along a smooth planar arc, each jittered by the hand.

    The smooth arc is ``(t, sin(t) + 0.3 t)`` for ``t`` in ``[0, 2 pi]``; every point moves by
    a normal random offset of standard deviation ``noise`` (a seeded generator, so the
    lesson's numbers do not change).

    Returns
    -------
    ``(count, 2)`` points.
    """
    n = _frame_count(count, "count", 5, 10000)
    sigma = as_scalar(noise, "noise", low=0.0)
    t = np.linspace(0, 2 * np.pi, n)
    rng = np.random.default_rng(int(seed))
    return np.column_stack([t, np.sin(t) + 0.3 * t]) + rng.normal(scale=sigma, size=(n, 2))


def smoothing_figure(points: ArrayLike | None = None, iterations: tuple[int, ...] = (1, 5, 25)):
    """Parent's linear and cubic smoothing of a hand-drawn path, after a few passes each.

    Returns
    -------
    Figure with two axes (linear, cubic), each with the raw points and one line per entry of
    ``iterations``.
    """
    raw = noisy_path() if points is None else as_points(points, "points", min_count=5, dims=(2,))
    if not len(iterations):
        raise ValueError("iterations must hold at least one number of passes.")
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.4), sharey=True)
    colors = [COLORS["third"], COLORS["second"], COLORS["highlight"], COLORS["curve"]]
    for ax, method in zip(axes, ("linear", "cubic"), strict=True):
        ax.plot(*raw.T, "o", color=COLORS["control"], ms=3, label="drawn")
        for k, n in enumerate(iterations):
            smooth = frames.smooth_path(raw, method, n)
            ax.plot(
                *smooth.T, color=colors[k % 4], lw=1.8, label=f"{n} pass" + ("es" if n != 1 else "")
            )
        ax.set_title(f"{method} smoothing", fontsize=10)
        ax.set_xlabel("x")
        ax.legend(fontsize=8, loc="upper left")
    axes[0].set_ylabel("y")
    fig.tight_layout()
    return fig


def smoothing_explorer(points: ArrayLike | None = None):
    """Smooth a hand-drawn path pass by pass (``passes``, the first slider) by either method.

    Returns
    -------
    The interactive panel.
    """
    raw = noisy_path() if points is None else as_points(points, "points", min_count=5, dims=(2,))
    import ipywidgets as widgets

    most = 40  # the slider's last value
    # Every path the sliders can ask for, pass by pass; the axis limits hold them all (the
    # cubic's negative weights may push a point past the drawn ones).
    smoothed = {}
    for method in ("linear", "cubic"):
        steps = [raw]
        for _ in range(most):
            steps.append(frames.smooth_path(steps[-1], method, 1))
        smoothed[method] = steps
    every = np.concatenate([p for steps in smoothed.values() for p in steps])
    lo, hi = every.min(axis=0), every.max(axis=0)
    pad = 0.05 * (hi - lo)

    def setup(fig):
        ax = fig.add_subplot()
        ax.plot(*raw.T, "o", color=COLORS["control"], ms=3, label="drawn")
        (line,) = ax.plot(*raw.T, ".-", color=COLORS["curve"], lw=1.8, ms=4, label="passes")
        ax.set_xlim(lo[0] - pad[0], hi[0] + pad[0])
        ax.set_ylim(lo[1] - pad[1], hi[1] + pad[1])
        label = ax.legend(fontsize=8, loc="upper left").get_texts()[1]
        ax.set_xlabel("x")
        ax.set_ylabel("y")
        ax.set_title(" ", fontsize=10)
        fig.tight_layout()  # the live canvas shows the figure as it is: keep the labels inside

        def update(passes: int, method: str) -> None:
            smooth = smoothed[method][passes]
            line.set_data(*smooth.T)
            label.set_text(f"{passes} passes")
            bend = np.abs(np.diff(smooth, 2, axis=0)).sum()
            title = f"{method} smoothing: total |second difference| {bend:.2f}"
            ax.set_title(title, fontsize=10, y=1.0)  # where it goes anyway, without measuring

        return update

    return explorer(
        setup,
        (6.0, 3.2),
        passes=int_slider(3, 0, most, description="passes"),
        method=widgets.Dropdown(options=["linear", "cubic"], value="linear", description="method"),
    )


def hills(x: ArrayLike, y: ArrayLike) -> FloatArray:
    """The lesson's terrain: two round hills and a valley, ``h(x, y)`` in metres."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    return (
        3.0 * np.exp(-((x - 3) ** 2 + (y - 2) ** 2) / 6)
        + 2.0 * np.exp(-((x + 3) ** 2 + (y + 1) ** 2) / 4)
        - 1.0 * np.exp(-((x - 0.5) ** 2 + (y + 3.5) ** 2) / 3)
    )


def terrain_figure(height: Any = None, path_xy: ArrayLike | None = None, offset: float = 0.3):
    """A path drawn on the map and laid onto a terrain, ``offset`` above the ground.

    Returns
    -------
    Figure with a 3-D axes: the surface and the path on it, with its two ends.
    """
    height = hills if height is None else height
    if path_xy is None:
        keys = [[-6, -5], [-4, 0], [-1, 3], [2, 0], [4, -3], [6, 1], [5, 5]]
        planar = curves.CatmullRom(keys, alpha=0.5)
        path_xy = planar(np.linspace(*planar.domain, 200))
    route = frames.on_surface(path_xy, height, offset)
    x = np.linspace(-7, 7, 40)
    gx, gy = np.meshgrid(x, x, indexing="ij")
    fig = plt.figure(figsize=(6.4, 4.6))
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    ax.plot_surface(
        gx,
        gy,
        height(gx, gy),
        cmap="terrain",
        alpha=0.7,
        lw=0,
        antialiased=False,
        rstride=1,
        cstride=1,
        vmin=-2,
        vmax=5,
    )
    ax.plot(*route.T, color=COLORS["highlight"], lw=2.5, zorder=10)
    ax.plot(*route[[0, -1]].T, "o", color=COLORS["keys"], ms=5, zorder=11)
    ax.set_box_aspect((1, 1, 0.45))
    ax.view_init(elev=35, azim=-55)
    ax.set_title(f"a path laid on the terrain, {offset:g} above it", fontsize=10)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("h")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# The roller coaster
# --------------------------------------------------------------------------------------------


def _check_ride(ride: Any) -> None:
    if not isinstance(ride, coaster.Ride):
        raise ValueError(f"ride must be a motionlib.coaster.Ride; got {type(ride).__name__}.")


def _coloured_track(ax, points: FloatArray, values: FloatArray, cmap: str = "viridis"):
    segments = np.stack([points[:-1], points[1:]], axis=1)
    lines = Line3DCollection(segments, cmap=cmap, lw=3)
    lines.set_array((values[:-1] + values[1:]) / 2)
    ax.add_collection3d(lines)
    return lines


def track_figure(ride: coaster.Ride, points: ArrayLike | None = None, samples: int = 600):
    """The coaster's track in 3-D, coloured by the cart's speed, with its control points.

    Returns
    -------
    Figure with a 3-D axes and a colour bar (speed in m/s).
    """
    _check_ride(ride)
    s = np.linspace(0, ride.length, _frame_count(samples, "samples", 10, 20000))
    p = ride.position(s)
    fig, ax = figure(8.0, 4.6, projection="3d")
    lines = _coloured_track(ax, p, ride.speed(s))
    _ground(ax, p, 0.0)
    if points is not None:
        q = as_points(points, "points", min_count=1, dims=(3,))
        ax.scatter(*q.T, color=COLORS["keys"], s=14, depthshade=False, label="control points")
        ax.legend(loc="upper left", fontsize=8)
    top = ride.position(ride.top)
    ax.scatter(*top, color=COLORS["highlight"], s=40, depthshade=False)
    ax.text(*top, "  top of the lift", fontsize=8)
    _box(ax, p, floor=0.0, zoom=1.25)
    ax.view_init(elev=30, azim=-70)
    fig.colorbar(lines, ax=ax, shrink=0.5, pad=0.12, label="speed (m/s)")
    _label_axes(ax, " (m)")
    ax.set_title("the track, coloured by speed", fontsize=10)
    fig.tight_layout()
    return fig


def _phase_spans(ax, ride: coaster.Ride) -> None:
    for (lo, hi), name, color in zip(
        ((0.0, ride.top), (ride.top, ride.brake_start), (ride.brake_start, ride.length)),
        coaster.PHASES,
        ("#f2e6d8", "#ffffff", "#f4d6d2"),
        strict=True,
    ):
        ax.axvspan(lo, hi, color=color, zorder=0)
        ax.text(
            (lo + hi) / 2,
            0.97,
            name,
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="top",
            fontsize=8,
        )


def profile_figure(ride: coaster.Ride, samples: int = 800):
    """Height and speed along the lap, with the three phases shaded.

    Returns
    -------
    Figure with two axes sharing the arc length: height ``h(s)`` and speed ``v(s)``.
    """
    _check_ride(ride)
    s = np.linspace(0, ride.length, _frame_count(samples, "samples", 10, 20000))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 4.6), sharex=True)
    top.plot(s, ride.height(s), color=COLORS["curve"], lw=2)
    top.axhline(ride.top_height, color=COLORS["control"], lw=0.8, ls="--")
    top.set_ylabel("height h (m)")
    bottom.plot(s, ride.speed(s), color=COLORS["second"], lw=2)
    bottom.set_ylabel("speed v (m/s)")
    bottom.set_xlabel("distance along the track s (m)")
    for ax in (top, bottom):
        _phase_spans(ax, ride)
        ax.set_xlim(0, ride.length)
    fig.tight_layout()
    return fig


def g_force_figure(ride: coaster.Ride, samples: int = 800, upright: bool = True):
    """The g-forces the rider feels along the lap: through the seat, forward, and sideways.

    With ``upright=True`` the sideways g of an *unbanked* cart (the upright rotation-minimizing
    frame) is drawn too: what banking spares the rider. The banked cart's sideways g is zero.

    Returns
    -------
    Figure with one axes.
    """
    _check_ride(ride)
    s = np.linspace(0, ride.length, _frame_count(samples, "samples", 10, 20000))
    g = ride.g_forces(s)
    fig, ax = plt.subplots(figsize=(8, 3.4))
    _phase_spans(ax, ride)
    ax.plot(s, g[:, 1], color=COLORS["curve"], lw=2, label="through the seat (up)")
    ax.plot(s, g[:, 0], color=COLORS["third"], lw=1.5, label="forward")
    if upright:
        plain = frames.rotation_minimizing(ride.track, ride.parameter(s), normal0=(0, 0, 1))
        side = ride.g_forces(s, frames=plain)[:, 2]
        ax.plot(
            s, side, color=COLORS["highlight"], lw=1.2, ls="--", label="sideways, unbanked cart"
        )
    ax.axhline(0, color=COLORS["control"], lw=0.8)
    ax.axhline(1, color=COLORS["control"], lw=0.8, ls=":")
    ax.set_xlim(0, ride.length)
    ax.set_xlabel("distance along the track s (m)")
    ax.set_ylabel("g")
    ax.legend(fontsize=8, loc="lower right", ncol=3)
    fig.tight_layout()
    return fig


def _cart(position: FloatArray, matrix: FloatArray, size: float) -> list[FloatArray]:
    """A box-shaped cart with a seat back: its floor, sides and back, in cart coordinates."""
    length, width, height = size, 0.45 * size, 0.3 * size
    corners = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (0.0, 1.0) for z in (-0.5, 0.5)])
    corners *= (length, height, width)
    faces = [(0, 4, 5, 1), (0, 1, 3, 2), (4, 6, 7, 5), (0, 2, 6, 4), (1, 5, 7, 3)]
    world = position + corners @ matrix.T
    up = position + np.array([[0, 0, 0], [0, 1.6 * height, 0]]) @ matrix.T
    return [world[list(f)] for f in faces] + [np.array([up[0], up[1], up[1]])]


def ride_animation(ride: coaster.Ride, count: int = 48):
    """One lap of the ride: the cart on the track, and the g-force along the lap beside it.

    The cart's frame comes from :meth:`motionlib.coaster.Ride.frames` (up along the felt
    acceleration), the timing from :meth:`~motionlib.coaster.Ride.distance` (speed from
    energy), sampled at ``count`` equal steps of time.

    Returns
    -------
    IPython HTML with ``count`` frames.
    """
    _check_ride(ride)
    count = _frame_count(count)
    times = np.linspace(0, ride.lap_time, count + 1)[:-1]
    s = ride.distance(times)
    cart = ride.frames(s)
    m = cart.matrices()
    lap = np.linspace(0, ride.length, 500)
    track = ride.position(lap)
    g = ride.g_forces(lap)
    size = float(np.max(np.ptp(track, axis=0)))
    fig = plt.figure(figsize=(9.0, 3.6), dpi=72)
    world = fig.add_subplot(1, 2, 1, projection="3d")
    plot = fig.add_subplot(1, 2, 2)
    _coloured_track(world, track, ride.speed(lap))
    _ground(world, track, 0.0)
    body = Poly3DCollection(
        _cart(cart.positions[0], m[0], 0.08 * size),
        facecolor=COLORS["highlight"],
        edgecolor="k",
        lw=0.4,
    )
    world.add_collection3d(body)
    _box(world, track, floor=0.0, zoom=1.2)
    _bare(world, elevation=38, azimuth=-70)
    _caption(world, "the ride")
    _phase_spans(plot, ride)
    plot.plot(lap, g[:, 1], color=COLORS["curve"], lw=1.8, label="up (through the seat)")
    plot.plot(lap, g[:, 0], color=COLORS["third"], lw=1.2, label="forward")
    plot.axhline(0, color=COLORS["control"], lw=0.8)
    marker = plot.plot([], [], "o", color=COLORS["highlight"], ms=8)[0]
    label = plot.text(0.02, 0.05, "", transform=plot.transAxes, fontsize=8)
    gs = ride.g_forces(s)
    plot.set_xlim(0, ride.length)
    plot.set_xlabel("s (m)")
    plot.set_ylabel("g")
    plot.legend(fontsize=7, loc="upper right", bbox_to_anchor=(1.0, 0.9))
    fig.tight_layout()

    def show(k: int):
        body.set_verts(_cart(cart.positions[k], m[k], 0.08 * size))
        marker.set_data([s[k]], [gs[k, 1]])
        label.set_text(
            f"t = {times[k]:5.1f} s   v = {ride.speed(s[k]):4.1f} m/s   up {gs[k, 1]:4.2f} g"
        )
        return [body, marker, label]

    return _play(fig, show, count, 150)


def ride_explorer(ride: coaster.Ride):
    """Scrub through the ride with a time slider (``t``, seconds): the cart and its g-forces.

    Returns
    -------
    The interactive panel.
    """
    _check_ride(ride)
    lap = np.linspace(0, ride.length, 500)
    track = ride.position(lap)
    size = float(np.max(np.ptp(track, axis=0)))
    speed = ride.speed(lap)

    def setup(fig):
        ax = fig.add_subplot(projection="3d")
        _coloured_track(ax, track, speed)
        _ground(ax, track, 0.0)
        cart = Poly3DCollection([], facecolor=COLORS["highlight"], edgecolor="k", lw=0.4)
        ax.add_collection3d(cart)
        _box(ax, track, floor=0.0)
        ax.view_init(elev=32, azim=-70)
        ax.set_title(" ", fontsize=9)
        fig.tight_layout()

        def update(t: float) -> None:
            s = float(ride.distance(t))
            pose = ride.frames(s)
            g = ride.g_forces(s)
            cart.set_verts(_cart(pose.positions, pose.matrices(), 0.07 * size))
            ax.set_title(
                f"t = {t:.1f} s, s = {s:.0f} m ({coaster.PHASES[ride.phase(s)]}): "
                f"v = {ride.speed(s):.1f} m/s, {g[1]:.2f} g up, {g[0]:+.2f} g forward",
                fontsize=9,
            )

        return update

    return explorer(
        setup, (6.0, 4.4), t=float_slider(12.0, 0.0, float(np.floor(ride.lap_time)), 0.5, "t")
    )


def kernel_smoothing_figure(points: ArrayLike | None = None, half_width: int = 3):
    """Smoothing a hand-drawn path by convolution with a box, a tent and a Gaussian kernel.

    Left: the three kernels' weights :math:`w_k` for offsets :math:`k = -h .. h`
    (:func:`motionlib.frames.path_kernel`). Right: the drawn points and each kernel's one-pass
    result, :math:`P'_i = \\sum_k w_k P_{i+k}` (:func:`motionlib.frames.convolve_path`).

    Returns
    -------
    Figure with two axes: three kernel lines, then the drawn points and three smoothed paths.
    """
    raw = noisy_path() if points is None else as_points(points, "points", min_count=5, dims=(2,))
    h = _frame_count(half_width, "half_width", 1, 50)
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(10, 3.4), gridspec_kw={"width_ratios": [1, 2.2]}
    )
    colors = [COLORS["third"], COLORS["second"], COLORS["curve"]]
    offsets = np.arange(-h, h + 1)
    right.plot(*raw.T, "o", color=COLORS["control"], ms=3, label="drawn")
    for kernel, color in zip(frames.KERNELS, colors, strict=True):
        left.plot(offsets, frames.path_kernel(kernel, h), "o-", color=color, lw=1.5, label=kernel)
        smooth = frames.convolve_path(raw, kernel, h)
        right.plot(*smooth.T, color=color, lw=1.8, label=f"{kernel}, h = {h}")
    left.set(xlabel="offset k", ylabel="weight w_k")
    left.set_title(f"kernels, h = {h} (each sums to 1)", fontsize=10)
    left.legend(fontsize=8)
    left.grid(alpha=0.3)
    right.set(xlabel="x", ylabel="y")
    right.set_title("one pass of each kernel", fontsize=10)
    right.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# A path the student shapes, then flies
# --------------------------------------------------------------------------------------------


def path_editor(keys: ArrayLike | None = None, samples: int = 120):
    """Shape a path with the mouse, then fly it with each kind of frame.

    Left, the path seen from above: in a live kernel (JupyterLab with ipympl) its control
    points are dragged with the mouse; their heights stay as given. Right, the path in 3-D
    (it turns when dragged) with a glider at time ``t``, oriented by ``frame`` (one of
    :data:`ORIENTATIONS`), flown at constant speed. The path is the cubic B-spline of the
    control points (C2, so no frame jumps from a kink).

    Parameters
    ----------
    keys : (n, 3) control points, n >= 4 (default :data:`FLIGHT_KEYS`).
    samples : frames computed along the path (10 to 400).

    Returns
    -------
    The explorer panel (sliders ``t`` and ``frame``).
    """
    import ipywidgets as widgets

    from ._explorer import Draggable, explorer

    control = FLIGHT_KEYS.copy() if keys is None else as_points(keys, "keys", 4, dims=(3,))
    count = _frame_count(samples, "samples", 10, 400)
    plan = control[:, :2]  # a view of the x, y columns: dragging writes into ``control``
    fly(curves.BSpline(control), "rmf", count)  # a path that cannot be flown fails now
    size = float(np.max(np.ptp(control, axis=0)))

    def setup(fig):
        top = fig.add_subplot(1, 2, 1)
        space = fig.add_subplot(1, 2, 2, projection="3d")
        (polygon,) = top.plot(*plan.T, "o--", color=COLORS["control"], lw=1, ms=6)
        (track,) = top.plot([], [], color=COLORS["curve"], lw=2)
        lo, hi = plan.min(axis=0) - 0.3 * size, plan.max(axis=0) + 0.3 * size
        top.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), xlabel="x", ylabel="y")
        top.set_aspect("equal", adjustable="box")
        top.set_title("drag the points (seen from above)", fontsize=9)
        (path3,) = space.plot([], [], [], color=COLORS["curve"], lw=2)
        glider = Poly3DCollection([], facecolors=_GLIDER_COLORS, edgecolor="k", lw=0.5)
        space.add_collection3d(glider)
        _box(space, np.vstack([control, [*lo, control[:, 2].min()], [*hi, control[:, 2].max()]]))
        space.view_init(elev=28, azim=-60)
        _label_axes(space)
        fig.tight_layout()

        def update(t: float, frame: str) -> None:
            curve = curves.BSpline(control)
            pose = fly(curve, frame, count)
            points = pose.positions
            i = round(t * (count - 1))
            polygon.set_data(*plan.T)
            track.set_data(points[:, 0], points[:, 1])
            path3.set_data_3d(*points.T)
            glider.set_verts(_glider(points[i], pose.matrices()[i], 0.08 * size))
            space.set_title(f"{_TITLES[frame]}, t = {t:.2f}", fontsize=9)

        return update, [Draggable(plan, top)]

    return explorer(
        setup,
        (9.0, 4.0),
        continuous=False,
        t=float_slider(0.35, 0.0, 1.0, 0.01, "t"),
        frame=widgets.Dropdown(options=list(ORIENTATIONS), value="frenet", description="frame"),
    )


def lean_explorer(radius: float = 20.0, g: float = 9.81):
    """The lean of a coordinated turn against speed, with a slider ``radius`` (5 to 100 m).

    .. math:: \\tan \\phi = \\frac{v^2}{g\\, r}

    (the lean at which the felt acceleration, gravity plus the centripetal ``v^2 / r``, points
    along the up axis; :func:`motionlib.frames.bank_angles` with ``kappa = 1 / r``), for speeds
    from 0 to 30 m/s, in degrees. One curve, given new data at each step.
    """
    radius = as_scalar(radius, "radius", 5.0, 100.0)
    g = as_scalar(g, "g")
    if not g > 0:
        raise ValueError(f"g must be positive; got {g:g}.")
    v = np.linspace(0, 30, 200)

    def setup(fig):
        ax = fig.add_subplot()
        (lean,) = ax.plot(v, 0 * v, color=COLORS["curve"])
        ax.set(xlabel="speed v (m/s)", ylabel="lean (deg)", ylim=(0, 90))
        ax.set_xlim(-1.5, 31.5)  # what autoscaling gives v from 0 to 30
        title = ax.set_title("")

        def update(radius: float) -> None:
            lean.set_ydata(np.degrees(np.arctan(v**2 / (g * radius))))
            title.set_text(f"coordinated turn of radius {radius:.0f} m")

        return update

    return explorer(setup, (5.5, 3.0), radius=float_slider(radius, 5.0, 100.0, 5.0, "radius"))
