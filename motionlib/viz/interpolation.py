"""Pictures of Lesson 1, *Interpolation*: keys, continuity, local control and the curve families.

Static figures return the :class:`matplotlib.figure.Figure` they draw; explorers return the
panel made by :func:`motionlib.viz.explorer` or :func:`motionlib.viz.explore` (in JupyterLab a
live canvas whose keys or control points can be dragged; elsewhere an ``ipywidgets.interactive``
panel; its first slider always changes the picture); the animation returns JavaScript HTML from
:func:`motionlib.viz.animation_html`. The curves themselves come from :mod:`motionlib.curves`;
this module only draws them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from numpy.typing import ArrayLike

from .. import curves
from .._validate import FloatArray, as_order, as_parameter, as_points, as_scalar, shape_output
from ._common import COLORS, animation_html, figure, float_slider, int_slider, plot_polygon
from ._explorer import Draggable, explorer

if TYPE_CHECKING:
    from IPython.display import HTML
    from ipywidgets import interactive
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..curves import CurveLike

#: Keys of most pictures: a path in the plane with a bump and a dip.
KEYS = np.array([[0.0, 0.0], [1.0, 1.8], [2.6, 2.2], [3.6, 0.6], [5.0, 0.2], [6.0, 1.6]])

#: Eight keys on a zigzag, long enough that moving one key shows how far its influence reaches.
ZIGZAG = np.array(
    [[0, 0], [1, 1.2], [2, 0.4], [3, 1.5], [4, 0.5], [5, 1.4], [6, 0.3], [7, 1.0]], dtype=float
)

#: Seven control points of the knot-multiplicity pictures, uneven enough that every derivative
#: that may jump at the middle knot does.
MULTIPLICITY_POINTS = np.array(
    [[0.0, 0.0], [1.0, 2.0], [2.5, 2.6], [3.5, 1.2], [5.0, 0.4], [5.6, 2.0], [7.0, 2.2]]
)
#: The largest degree of :func:`multiplicity_explorer` (its degree slider runs from 2).
_MAX_MULTIPLICITY_DEGREE = 4

#: Keys with very uneven spacing: uniform Catmull-Rom loops between the close pairs.
UNEVEN = np.array([[0.0, 0.0], [2.0, 3.0], [2.4, 3.0], [4.4, 0.0], [4.8, 0.1], [6.5, 2.0]])

#: Control points of the Bezier pictures (a cubic).
BEZIER_POINTS = np.array([[0.0, 0.0], [0.8, 2.2], [3.2, 2.4], [4.0, 0.4]])

#: The curve families of :func:`curve_explorer`, by name.
KINDS = (
    "polyline",
    "bezier",
    "catmull-rom",
    "kochanek-bartels",
    "blended-parabolas",
    "bspline",
    "nurbs",
)

_INTERPOLATING = {"polyline", "catmull-rom", "kochanek-bartels", "blended-parabolas"}


def _planar(points: ArrayLike | None, default: FloatArray, name: str, min_count: int = 2):
    """Validated 2-D points, or a copy of ``default`` when ``points`` is None."""
    if points is None:
        return default.copy()
    return as_points(points, name, min_count=min_count, dims=(2,))


def _index(value: Any, name: str, count: int) -> int:
    """A point index in ``0 .. count - 1``, or a ``ValueError``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer index; got {value!r}.")
    if not 0 <= value < count:
        raise ValueError(f"{name} must be in 0..{count - 1}; got {value}.")
    return int(value)


def _samples(curve, count: int = 400) -> tuple[FloatArray, FloatArray]:
    u = np.linspace(*curve.domain, count)
    return u, np.atleast_2d(curve(u))


def _draw(ax, curve, count: int = 400, **style: Any):
    """Draw a planar curve; returns the line."""
    _, p = _samples(curve, count)
    style.setdefault("color", COLORS["curve"])
    style.setdefault("lw", 2)
    return ax.plot(p[:, 0], p[:, 1], **style)[0]


def _keys(ax, points: FloatArray, label: str | None = "keys", **style: Any):
    """Draw keys as large dots (no connecting line)."""
    style.setdefault("color", COLORS["keys"])
    return ax.plot(points[:, 0], points[:, 1], "o", ms=7, zorder=4, label=label, **style)[0]


#: The style of tangent arrows (the colour is added per arrow).
_ARROW = {"arrowstyle": "-|>", "lw": 1.8, "shrinkA": 0, "shrinkB": 0}


def _arrow(ax, start: ArrayLike, vector: ArrayLike, color: str) -> None:
    """An arrow in data units; the axes' limits are widened to contain it."""
    start = np.asarray(start, dtype=float)
    end = start + np.asarray(vector, dtype=float)
    ax.annotate(
        "",
        xy=tuple(end),
        xytext=tuple(start),
        arrowprops=_ARROW | {"color": color},
    )
    ax.update_datalim(np.array([start, end]))
    ax.autoscale_view()


def _polygon(ax, points: FloatArray, label: str | None = "control polygon"):
    """A thin dotted polygon through points (no markers: the points are drawn by :func:`_keys`)."""
    return ax.plot(*points.T, ":", color=COLORS["control"], lw=1.2, label=label)[0]


def _finish(
    ax,
    title: str | None = None,
    legend: bool = True,
    equal: bool = True,
    around: FloatArray | None = None,
    margin: float = 1.5,
    legend_stays: bool = False,
) -> None:
    """Title, legend, labels; equal aspect; fixed limits ``margin`` around points ``around``.

    Fixed limits keep an explorer's axes still while its sliders move things; so does
    ``legend_stays`` for its legend (:func:`_pin_legend`).
    """
    if around is not None:
        ax.set_xlim(around[:, 0].min() - margin, around[:, 0].max() + margin)
        ax.set_ylim(around[:, 1].min() - margin, around[:, 1].max() + margin)
    if equal:
        ax.set_aspect("equal", adjustable="box" if around is not None else "datalim")
    if title:
        ax.set_title(title)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if legend:
        ax.legend(loc="best", fontsize=8, framealpha=0.8)
        if legend_stays:
            _pin_legend(ax)


def _pin_legend(ax) -> None:
    """Keep the legend where ``loc="best"`` puts it for what the axes shows now.

    At ``"best"`` a legend moves away from the data at every draw, so an explorer's legend
    would jump about while a point is dragged, and the live canvas would have to paint it again
    at every step. Pinned at the fixed location "best" chose (one of nine: a corner, the middle
    of a side, the centre; the same pixels), it stays still, and is painted again only when
    something moves under it.
    """
    legend = ax.get_legend()
    ax.figure.draw_without_rendering()  # places it (and applies the axes' aspect first)
    box, anchor = legend.get_window_extent(), legend.get_bbox_to_anchor()
    # "best" picks one of the nine places of a fixed location: the side each edge is nearest
    # to (a label that grows later then grows away from that side, as at that location)
    across = ("left", "center", "right")[
        int(np.argmin([box.x0 - anchor.x0, abs(box.x0 + box.x1 - anchor.x0 - anchor.x1) / 2,
                       anchor.x1 - box.x1]))
    ]  # fmt: skip
    up = ("lower", "center", "upper")[
        int(np.argmin([box.y0 - anchor.y0, abs(box.y0 + box.y1 - anchor.y0 - anchor.y1) / 2,
                       anchor.y1 - box.y1]))
    ]  # fmt: skip
    legend.set_loc("center" if across == up == "center" else f"{up} {across}")


# --------------------------------------------------------------------------------------------
# Keys, interpolation and approximation
# --------------------------------------------------------------------------------------------


def keyframes_figure(tracks: dict[str, ArrayLike] | None = None, key_spacing: int = 12) -> Figure:
    """Keyed parameters over frames, with the in-between frames filled by Catmull-Rom.

    Each track is one animated parameter (a coordinate, a joint angle, a transparency) with a
    key every ``key_spacing`` frames; the key at index ``k`` sits at frame ``k * key_spacing``.
    The in-betweens are the interpolating curve evaluated at ``u = frame / key_spacing``.

    Parameters
    ----------
    tracks : mapping from a parameter's name to its key values (at least two each).
    key_spacing : frames between consecutive keys, at least 2.

    Returns
    -------
    Figure with one axes per track, each with three lines: curve, in-between frames, keys.
    """
    if tracks is None:
        tracks = {
            "x position": [0.0, 2.0, 2.5, 4.0, 6.0],
            "elbow angle (deg)": [10.0, 45.0, 90.0, 60.0, 20.0],
            "transparency": [0.0, 0.3, 0.8, 0.9, 0.6],
        }
    if not isinstance(tracks, dict) or not tracks:
        raise ValueError("tracks must be a non-empty dict from a parameter name to key values.")
    if isinstance(key_spacing, bool) or not isinstance(key_spacing, (int, np.integer)):
        raise ValueError(f"key_spacing must be an integer number of frames; got {key_spacing!r}.")
    if key_spacing < 2:
        raise ValueError(f"key_spacing must be at least 2 frames; got {key_spacing}.")
    fig, axes = plt.subplots(len(tracks), 1, figsize=(7, 1.9 * len(tracks)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, (name, values) in zip(axes, tracks.items(), strict=True):
        keys = as_points(values, f"tracks[{name!r}]", dims=(1,))[:, 0]
        curve = curves.CatmullRom(keys)
        last = (len(keys) - 1) * key_spacing
        u = np.linspace(0, len(keys) - 1, 400)
        frames = np.arange(last + 1)
        ax.plot(u * key_spacing, curve(u)[:, 0], color=COLORS["curve"], lw=1.5)
        ax.plot(frames, curve(frames / key_spacing)[:, 0], ".", color=COLORS["control"], ms=4)
        key_frames = np.arange(len(keys)) * key_spacing
        ax.plot(key_frames, keys, "o", color=COLORS["keys"], ms=7, zorder=4)
        ax.set_ylabel(name)
        ax.set_xticks(key_frames)
        ax.grid(alpha=0.3)
    axes[0].legend(["interpolated", "in-between frames", "keys"], fontsize=8, loc="upper left")
    axes[-1].set_xlabel("frame")
    fig.tight_layout()
    return fig


def interpolation_approximation_figure(points: ArrayLike | None = None) -> Figure:
    """The same points as keys of an interpolating curve and as controls of an approximating one.

    Left: uniform Catmull-Rom, which passes through every point. Right: the uniform cubic
    B-spline, which the points only pull on.

    Returns
    -------
    Figure with two axes, each with the control polygon, the points and the curve.
    """
    points = _planar(points, KEYS, "points", min_count=4)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4))
    pairs = [
        (curves.CatmullRom(points), "interpolation (Catmull-Rom)"),
        (curves.BSpline(points), "approximation (cubic B-spline)"),
    ]
    for ax, (curve, title) in zip(axes, pairs, strict=True):
        _polygon(ax, points)
        _keys(ax, points, label="given points")
        _draw(ax, curve, label="curve")
        _finish(ax, title)
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Continuity and local control
# --------------------------------------------------------------------------------------------


def continuity_joins() -> dict[str, tuple[curves.Hermite, curves.Hermite]]:
    """Four pairs of cubic Hermite segments meeting at one key with increasing continuity.

    Both segments of a pair run over ``u`` in ``[0, 1]``: the first from ``P_0`` to ``P_1``, the
    second from ``P_1`` to ``P_2``. Only the tangents at ``P_1`` differ between the pairs:

    - **C0**: the incoming and outgoing tangents point different ways (a corner);
    - **G1**: same direction, the outgoing tangent 2.5 times as long (a speed jump);
    - **C1**: one tangent, the Catmull-Rom choice :math:`(P_2 - P_0) / 2`;
    - **C2**: the tangent that also matches the second derivatives. For unit segments
      :math:`P''` is continuous at the join exactly when

      .. math:: T_0 + 4 T_1 + T_2 = 3 (P_2 - P_0),

      the condition behind the interpolating cubic spline (Parent, Appendix B.4).

    Returns
    -------
    dict from "C0", "G1", "C1", "C2" to (first segment, second segment).
    """
    p0, p1, p2 = np.array([[0.0, 0.0], [2.0, 1.5], [4.0, 0.0]])
    t0, t2 = np.array([0.0, 3.0]), np.array([3.0, -1.0])
    smooth = (p2 - p0) / 2
    c2 = (3 * (p2 - p0) - t0 - t2) / 4
    tangents = {
        "C0": (np.array([1.5, 2.5]), np.array([2.0, -2.5])),
        "G1": (0.6 * smooth, 1.5 * smooth),
        "C1": (smooth, smooth),
        "C2": (c2, c2),
    }
    return {
        name: (curves.Hermite([p0, p1], [t0, t_in]), curves.Hermite([p1, p2], [t_out, t2]))
        for name, (t_in, t_out) in tangents.items()
    }


def continuity_figure() -> Figure:
    """C0, G1, C1 and C2 joins: each curve above, its speed and second derivative below.

    The top row shows the two segments of each pair of :func:`continuity_joins` and their
    tangents at the join (drawn at a third of their length). The bottom row plots
    :math:`|P'(u)|` and :math:`|P''(u)|` over both segments (the second on ``u`` from 1 to 2):
    a jump in a line is a break in that derivative.

    Returns
    -------
    Figure with two rows of four axes. Each top axes has three lines (the two segments and
    the join), each bottom axes five (speed and second derivative of both segments, and the
    vertical line at the join).
    """
    joins = continuity_joins()
    fig, axes = plt.subplots(2, 4, figsize=(11, 5), gridspec_kw={"height_ratios": [3, 2]})
    u = np.linspace(0, 1, 200)
    for column, (name, (first, second)) in enumerate(joins.items()):
        top, bottom = axes[0, column], axes[1, column]
        _draw(top, first, color=COLORS["curve"], label="segment 1")
        _draw(top, second, color=COLORS["second"], label="segment 2")
        join = first(1.0)
        _arrow(top, join, first.derivative(1.0) / 3, COLORS["curve"])
        _arrow(top, join, second.derivative(0.0) / 3, COLORS["second"])
        top.plot(*join, "o", color=COLORS["keys"], ms=6, zorder=5)
        top.set_aspect("equal", adjustable="datalim")
        top.set_title(name)
        top.set_xticks([])
        top.set_yticks([])
        for segment, offset, color in ((first, 0, COLORS["curve"]), (second, 1, COLORS["second"])):
            speed = np.linalg.norm(segment.derivative(u), axis=1)
            bend = np.linalg.norm(segment.derivative(u, 2), axis=1)
            bottom.plot(u + offset, speed, color=color, lw=2)
            bottom.plot(u + offset, bend, color=color, lw=1, ls="--")
        bottom.axvline(1.0, color=COLORS["control"], lw=0.8)
        bottom.set_xlabel("u")
        bottom.set_ylim(bottom=0)
    axes[1, 0].set_ylabel("|P'(u)| solid, |P''(u)| dashed", fontsize=8)
    axes[0, 0].legend(fontsize=8, loc="lower center")
    fig.tight_layout()
    return fig


class PolynomialCurve:
    """The single polynomial of degree ``n - 1`` through ``n`` keys at ``u = 0, 1, ..., n - 1``.

    The classic *global* interpolant (Lagrange's), used as the counterexample of local control:
    every key influences the whole curve. A curve in the sense of :mod:`motionlib.curves`
    (``__call__``, ``derivative``, ``domain``).

    .. math:: P(u) = \\sum_i P_i \\prod_{j \\ne i} \\frac{u - j}{i - j}
    """

    def __init__(self, points: ArrayLike):
        self.points = as_points(points)
        n = len(self.points)
        self.domain = (0.0, float(n - 1))
        # Power-basis coefficients, lowest power first; exact enough for the few keys of a picture.
        vandermonde = np.vander(np.arange(n, dtype=float), n, increasing=True)
        self._c = np.linalg.solve(vandermonde, self.points)

    def __call__(self, u: ArrayLike) -> FloatArray:
        return self.derivative(u, 0)

    def derivative(self, u: ArrayLike, order: int = 1) -> FloatArray:
        order = as_order(order)
        uu, scalar = as_parameter(u, "u", self.domain)
        c = np.polynomial.polynomial.polyder(self._c, order) if order else self._c
        return shape_output(np.polynomial.polynomial.polyval(uu, c).T, scalar)


def local_control_figure(
    points: ArrayLike | None = None, key: int = 3, offset: ArrayLike = (0.0, 1.2)
) -> Figure:
    """Move one key and see how much of each curve changes.

    Three curves through (or near) the same keys: Catmull-Rom and the cubic B-spline (local
    control: only a few segments move) and the global polynomial of :class:`PolynomialCurve`
    (every part moves). The part of each moved curve that differs from the original is drawn
    in the highlight colour.

    Returns
    -------
    Figure with three axes; each has four lines (before, after, changed part, keys).
    """
    points = _planar(points, ZIGZAG, "points", min_count=5)
    key = _index(key, "key", len(points))
    offset = as_points([offset], "offset", min_count=1, dims=(2,))[0]
    moved = points.copy()
    moved[key] += offset
    families = [
        ("Catmull-Rom: local", curves.CatmullRom),
        ("cubic B-spline: local", curves.BSpline),
        ("one polynomial: global", PolynomialCurve),
    ]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    for ax, (title, family) in zip(axes, families, strict=True):
        before, after = family(points), family(moved)
        u, p_before = _samples(before, 800)
        p_after = after(u)
        changed = np.linalg.norm(p_after - p_before, axis=1) > 1e-9
        ax.plot(*p_before.T, color=COLORS["control"], lw=1.5, ls="--", label="before")
        ax.plot(*p_after.T, color=COLORS["curve"], lw=1.5, label="after")
        ax.plot(*np.where(changed[:, None], p_after, np.nan).T, color=COLORS["highlight"], lw=3)
        ax.lines[-1].set_label("changed part")
        _keys(ax, moved, label="keys (one moved)")
        ax.set_title(title)
        ax.set_xlabel("x")
    axes[0].set_ylabel("y")
    axes[0].legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Blending functions
# --------------------------------------------------------------------------------------------


def blending_functions_figure(
    matrix: ArrayLike, labels: list[str] | None = None, title: str = "", show_sum: bool = False
) -> Figure:
    """The four cubic blending functions of a basis matrix: the columns of ``[u^3 u^2 u 1] M``.

    .. math:: P(u) = [u^3\\ u^2\\ u\\ 1] \\, M \\, G = \\sum_{k=0}^{3} b_k(u) \\, G_k

    so ``b_k(u)`` is how much row ``k`` of the geometry matrix contributes at ``u``.

    Parameters
    ----------
    matrix : (4, 4) basis matrix such as ``curves.HERMITE`` or ``curves.BEZIER``.
    labels : names of the four geometry rows (legend entries).
    title : axes title.
    show_sum : also draw the sum of the four functions (1 for bases that blend points only).

    Returns
    -------
    Figure with the four blending lines and the zero line (and the sum with ``show_sum``).
    """
    m = np.asarray(matrix, dtype=float)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise ValueError(f"matrix must be a finite 4x4 basis matrix; got shape {m.shape}.")
    labels = [f"G{k}" for k in range(4)] if labels is None else list(labels)
    if len(labels) != 4:
        raise ValueError(f"labels must name the 4 geometry rows; got {len(labels)} labels.")
    u = np.linspace(0, 1, 200)
    blend = curves.power_basis(u) @ m
    fig, ax = figure(5.5, 3.2)
    colors = [COLORS["curve"], COLORS["second"], COLORS["third"], COLORS["highlight"]]
    for k in range(4):
        ax.plot(u, blend[:, k], color=colors[k], lw=2, label=f"$b_{k}$: {labels[k]}")
    if show_sum:
        ax.plot(u, blend.sum(axis=1), color=COLORS["keys"], lw=1, ls=":", label="sum")
    ax.axhline(0, color=COLORS["control"], lw=0.6)
    ax.set_xlabel("u")
    ax.set_ylabel("$b_k(u)$")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.tight_layout()
    return fig


def basis_functions_figure(knots: ArrayLike, degree: int = 3, ax: Axes | None = None) -> Figure:
    """Every B-spline basis function :math:`N_{i,p}(u)` of a knot vector, and their sum.

    The functions come from the Cox-de Boor recursion (:func:`motionlib.curves.bspline_basis`),

    .. math:: N_{i,p}(u) = \\frac{u - t_i}{t_{i+p} - t_i} N_{i,p-1}(u)
              + \\frac{t_{i+p+1} - u}{t_{i+p+1} - t_{i+1}} N_{i+1,p-1}(u),

    drawn over the domain :math:`[t_p, t_{m-p}]`; the knots are marked on the u axis.

    Parameters
    ----------
    knots : non-decreasing knot vector ``t_0 .. t_m``.
    degree : p.
    ax : optional axes to draw into (a new figure otherwise).

    Returns
    -------
    Figure with ``m - p`` basis lines, the sum and the knot marks (``m - p + 2`` lines).
    """
    t = np.asarray(knots, dtype=float)
    if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) or degree < 0:
        raise ValueError(f"degree must be a non-negative integer; got {degree!r}.")
    if t.ndim != 1 or t.size < degree + 2:
        raise ValueError(
            f"knots must be a 1-D array of at least degree + 2 = {degree + 2} values; "
            f"got shape {t.shape}."
        )
    lo, hi = float(t[degree]), float(t[t.size - degree - 1])
    if not lo < hi:
        raise ValueError(f"knots give an empty domain [t_p, t_(m-p)] = [{lo:g}, {hi:g}].")
    u = np.linspace(lo, hi, 400)
    basis = curves.bspline_basis(t, degree, u)
    if ax is None:
        fig, ax = figure(6, 2.8)
    else:
        fig = ax.figure
    cmap = plt.get_cmap("viridis")
    count = basis.shape[1]
    for i in range(count):
        ax.plot(
            u, basis[:, i], color=cmap(i / max(count - 1, 1)), lw=1.8, label=f"$N_{{{i},{degree}}}$"
        )
    ax.plot(u, basis.sum(axis=1), color=COLORS["keys"], lw=1, ls=":", label="sum")
    inside = t[(t >= lo) & (t <= hi)]
    ax.plot(
        inside, np.zeros_like(inside), "|", color=COLORS["highlight"], ms=14, mew=2, label="knots"
    )
    ax.set_xlabel("u")
    ax.set_ylim(-0.05, 1.1)
    ax.legend(fontsize=7, ncol=2, loc="center left", bbox_to_anchor=(1.0, 0.5))
    fig.tight_layout()
    return fig


def de_casteljau_figure(
    control_points: ArrayLike | None = None,
    u: float = 0.3,
    ax: Axes | None = None,
    around: ArrayLike | None = None,
) -> Figure:
    """De Casteljau's construction of the Bezier point at ``u``.

    Each level interpolates linearly between neighbours of the level before,

    .. math:: P_i^r = (1 - u) P_i^{r-1} + u P_{i+1}^{r-1},

    until one point is left: the curve's point :math:`P(u)`. With ``around`` (points), the axes
    limits are fixed 2 units around those points.

    Returns
    -------
    Figure with the curve, the control polygon, one line per intermediate level and the point:
    ``n + 1`` lines for ``n`` control points.
    """
    points = _planar(control_points, BEZIER_POINTS, "control_points")
    u = as_scalar(u, "u", 0.0, 1.0)
    levels = curves.de_casteljau(points, u)
    if ax is None:
        fig, ax = figure(5.5, 4)
    else:
        fig = ax.figure
    bezier = curves.Bezier(points)
    _draw(ax, bezier, label="Bezier curve")
    plot_polygon(ax, points, label="control polygon")
    cmap = plt.get_cmap("plasma")
    for r, level in enumerate(levels[1:-1], start=1):
        shade = cmap(0.2 + 0.55 * (r - 1) / max(len(levels) - 3, 1))
        ax.plot(*level.T, "o-", color=shade, lw=1.2, ms=5, label=f"level {r}")
    ax.plot(*levels[-1][0], "o", color=COLORS["highlight"], ms=9, zorder=5, label=f"P({u:.2f})")
    box = None if around is None else as_points(around, "around", dims=(2,))
    _finish(ax, f"de Casteljau at u = {u:.2f}", around=box, margin=2.0)
    return fig


# --------------------------------------------------------------------------------------------
# Explorers
# --------------------------------------------------------------------------------------------


def _make(kind: str, points: FloatArray, options: dict[str, Any]):
    if kind == "polyline":
        return curves.Polyline(points, **options)
    if kind == "bezier":
        return curves.Bezier(points, **options)
    if kind == "catmull-rom":
        return curves.CatmullRom(points, **options)
    if kind == "kochanek-bartels":
        return curves.KochanekBartels(points, **options)
    if kind == "blended-parabolas":
        return curves.BlendedParabolas(points, **options)
    if kind == "bspline":
        return curves.BSpline(points, **options)
    weights = options.pop("weights", np.ones(len(points)))
    return curves.NURBS(points, weights, **options)


def _picker(base: FloatArray, sliders: dict[str, Any]) -> Callable[[int], None]:
    """What a press on point ``i`` does in an explorer whose ``dx``, ``dy`` sliders move the
    ``point`` slider's point off ``base``: the offsets so far stay with the point they moved
    (written into ``base``), and the picked point becomes the sliders' point, at offset 0."""

    def pick(i: int) -> None:
        base[sliders["point"].value] += (sliders["dx"].value, sliders["dy"].value)
        sliders["dx"].value = sliders["dy"].value = 0.0
        sliders["point"].value = i

    return pick


def curve_explorer(
    kind: str = "polyline", points: ArrayLike | None = None, **options: Any
) -> interactive:
    """Move one key (or control point) of a curve with sliders.

    Sliders: ``dx`` and ``dy`` move point ``point`` away from where it started; the original
    curve stays drawn, dashed, so that the part that moved shows how local the control is.

    Parameters
    ----------
    kind : one of :data:`KINDS`.
    points : (n, 2) keys or control points (default :data:`KEYS`).
    **options : passed to the curve's class (``alpha=0.5``, ``degree=2``, ``weights=...``).

    Returns
    -------
    The interactive panel (sliders ``dx``, ``dy``, ``point`` and the plot).
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}; got {kind!r}.")
    points = _planar(points, KEYS, "points")
    original = _make(kind, points, dict(options))  # fails now, not in a slider callback
    interpolating = kind in _INTERPOLATING
    base = points.copy()  # where the points are before dx, dy; the mouse moves these
    sliders = {
        "dx": float_slider(0.0, -2.0, 2.0, 0.1, "dx"),
        "dy": float_slider(0.0, -2.0, 2.0, 0.1, "dy"),
        "point": int_slider(len(points) // 2, 0, len(points) - 1, description="point"),
    }

    pick = _picker(base, sliders)

    def setup(fig):
        ax = fig.add_subplot()
        _draw(ax, original, color=COLORS["control"], lw=1.2, ls="--", label="before")
        polygon = None if interpolating else _polygon(ax, points)
        line = _draw(ax, original, label=kind)
        keys = _keys(ax, points, label="keys" if interpolating else "control points")
        (mark,) = ax.plot(
            *points[0], "o", color=COLORS["highlight"], ms=11, zorder=5, label="moved"
        )
        _finish(ax, kind, around=points, margin=2.2, legend_stays=True)

        def update(dx: float, dy: float, point: int) -> None:
            moved = base.copy()
            moved[point] += (dx, dy)
            line.set_data(*_samples(_make(kind, moved, dict(options)))[1].T)
            if polygon is not None:
                polygon.set_data(*moved.T)
            keys.set_data(*moved.T)
            mark.set_data(moved[point : point + 1].T)
            ax.set_title(f"{kind}: moving point {point}")

        return update, [Draggable(base, ax, pick)]

    return explorer(setup, (6, 3.6), **sliders)


def hermite_explorer(start: ArrayLike = (0.0, 0.0), end: ArrayLike = (4.0, 0.0)) -> interactive:
    """One cubic Hermite segment from ``start`` to ``end`` with sliders for its two tangents.

    .. math:: P(u) = [u^3\\ u^2\\ u\\ 1] \\, M_H \\, [P_0\\ P_1\\ P'_0\\ P'_1]^T

    Sliders: direction (degrees) and length of :math:`P'_0`, then of :math:`P'_1`. The arrows
    are a third of the tangents, one leaving :math:`P_0`, one arriving at :math:`P_1`; their free
    ends :math:`P_0 + P'_0/3` and :math:`P_1 - P'_1/3` are the inner control points of the same
    curve written as a Bezier curve.
    """
    p = as_points([start, end], "start and end", dims=(2,))
    frame = p.copy()  # the box the axes show stays put while the mouse moves the keys

    def tangents(angle0: float, length0: float, angle1: float, length1: float):
        a0, a1 = np.radians([angle0, angle1])
        return (
            length0 * np.array([np.cos(a0), np.sin(a0)]),
            length1 * np.array([np.cos(a1), np.sin(a1)]),
        )

    def setup(fig):
        ax = fig.add_subplot()
        t0, t1 = tangents(60.0, 6.0, -60.0, 6.0)
        curve = _draw(ax, curves.Hermite(p, [t0, t1]), label="P(u)")
        arrows = [
            ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=_ARROW | {"color": c})
            for c in (COLORS["second"], COLORS["third"])
        ]
        keys = _keys(ax, p, label="P0, P1")
        ax.plot([], [], color=COLORS["second"], label="P'0 / 3")
        ax.plot([], [], color=COLORS["third"], label="P'1 / 3")
        _finish(ax, "Hermite segment", around=frame, margin=3.5, legend_stays=True)

        def update(angle0: float, length0: float, angle1: float, length1: float) -> None:
            t0, t1 = tangents(angle0, length0, angle1, length1)
            curve.set_data(*_samples(curves.Hermite(p, [t0, t1]))[1].T)
            for arrow, start, vector in ((arrows[0], p[0], t0), (arrows[1], p[1] - t1 / 3, t1)):
                arrow.set_position(tuple(start))  # leaves P0 / arrives at P1
                arrow.xy = tuple(start + vector / 3)
            keys.set_data(*p.T)

        return update, [Draggable(p, ax)]

    return explorer(
        setup,
        (6, 3.6),
        angle0=float_slider(60.0, -180.0, 180.0, 5.0, "angle P'0"),
        length0=float_slider(6.0, 0.0, 12.0, 0.5, "|P'0|"),
        angle1=float_slider(-60.0, -180.0, 180.0, 5.0, "angle P'1"),
        length1=float_slider(6.0, 0.0, 12.0, 0.5, "|P'1|"),
    )


def de_casteljau_explorer(control_points: ArrayLike | None = None) -> interactive:
    """De Casteljau's construction with sliders: ``u``, and one control point moved by dx, dy.

    The control point that ``dx`` and ``dy`` move is circled. In a live kernel the control
    points can be dragged; the point picked up becomes the one the sliders move.
    """
    points = _planar(control_points, BEZIER_POINTS, "control_points")
    base = points.copy()  # the mouse moves these (in a live kernel); dx, dy move one further
    sliders = {
        "u": float_slider(0.3, 0.0, 1.0, 0.01, "u"),
        "point": int_slider(1, 0, len(points) - 1, description="point"),
        "dx": float_slider(0.0, -2.0, 2.0, 0.1, "dx"),
        "dy": float_slider(0.0, -2.0, 2.0, 0.1, "dy"),
    }

    pick = _picker(base, sliders)

    def setup(fig):
        ax = fig.add_subplot()
        curve = _draw(ax, curves.Bezier(points), label="Bezier curve")
        polygon = plot_polygon(ax, points, label="control polygon")[0]
        levels = curves.de_casteljau(points, 0.3)
        cmap = plt.get_cmap("plasma")
        inner = [
            ax.plot(
                *level.T,
                "o-",
                color=cmap(0.2 + 0.55 * (r - 1) / max(len(levels) - 3, 1)),
                lw=1.2,
                ms=5,
                label=f"level {r}",
            )[0]
            for r, level in enumerate(levels[1:-1], start=1)
        ]
        (dot,) = ax.plot(*levels[-1].T, "o", color=COLORS["highlight"], ms=9, zorder=5, label="P")
        _finish(ax, "de Casteljau", around=points, margin=2.0, legend_stays=True)
        label = ax.get_legend().get_texts()[-1]
        (circle,) = ax.plot(*points[:1].T, "o", mfc="none", mec=COLORS["highlight"], ms=13, mew=2)

        def update(u: float, point: int, dx: float, dy: float) -> None:
            moved = base.copy()
            moved[point] += (dx, dy)
            levels = curves.de_casteljau(moved, u)
            curve.set_data(*_samples(curves.Bezier(moved))[1].T)
            polygon.set_data(*moved.T)
            for line, level in zip(inner, levels[1:-1], strict=True):
                line.set_data(*level.T)
            dot.set_data(*levels[-1].T)
            circle.set_data(*moved[point : point + 1].T)
            label.set_text(f"P({u:.2f})")
            ax.set_title(f"de Casteljau at u = {u:.2f}")

        return update, [Draggable(base, ax, pick)]

    return explorer(setup, (5.5, 4.0), **sliders)


def catmull_rom_explorer(points: ArrayLike | None = None) -> interactive:
    """Catmull-Rom with sliders for ``tension`` and ``alpha`` (knot spacing).

    ``alpha`` 0 is uniform, 0.5 centripetal, 1 chordal; the default keys are unevenly spaced,
    so that the uniform curve (drawn dashed for reference) loops where the centripetal one does
    not. ``tension`` scales every tangent by ``1 - tension``.
    """
    points = _planar(points, UNEVEN, "points", min_count=3)
    if np.any(np.linalg.norm(np.diff(points, axis=0), axis=1) == 0):
        raise ValueError("points must not repeat consecutively (alpha > 0 needs distinct keys).")
    uniform = curves.CatmullRom(points)
    keys = points.copy()  # the mouse moves these

    def setup(fig):
        ax = fig.add_subplot()
        reference = _draw(ax, uniform, color=COLORS["control"], lw=1.2, ls="--")
        reference.set_label("uniform, tension 0")
        line = _draw(ax, uniform, label="alpha 0.00, tension 0.00")
        dots = _keys(ax, points)
        _finish(
            ax, "Catmull-Rom", around=points, legend_stays=True
        )  # fixed limits: a dragged key moves alone
        label = ax.get_legend().get_texts()[1]

        def update(tension: float, alpha: float) -> None:
            curve = curves.CatmullRom(keys, alpha=alpha, tension=tension)
            line.set_data(*_samples(curve)[1].T)
            reference.set_data(*_samples(curves.CatmullRom(keys))[1].T)
            dots.set_data(*keys.T)
            label.set_text(f"alpha {alpha:.2f}, tension {tension:.2f}")

        return update, [Draggable(keys, ax)]

    return explorer(
        setup,
        (6, 3.6),
        tension=float_slider(0.0, -1.0, 1.0, 0.05, "tension"),
        alpha=float_slider(0.0, 0.0, 1.0, 0.05, "alpha"),
    )


def kochanek_bartels_explorer(points: ArrayLike | None = None) -> interactive:
    """Kochanek-Bartels with sliders for tension, continuity and bias at one key.

    The parameters apply to key ``key`` only (the others stay 0, i.e. Catmull-Rom, drawn dashed
    for reference). The arrows are that key's incoming tangent (arriving at the key) and
    outgoing tangent (leaving it), drawn at a third of their length:

    .. math::
        T^{in}_i = \\tfrac{(1-t)(1-c)(1+b)}{2} (P_i - P_{i-1}) + \\tfrac{(1-t)(1+c)(1-b)}{2} (P_{i+1} - P_i)

        T^{out}_i = \\tfrac{(1-t)(1+c)(1+b)}{2} (P_i - P_{i-1}) + \\tfrac{(1-t)(1-c)(1-b)}{2} (P_{i+1} - P_i)
    """
    points = _planar(points, KEYS, "points", min_count=3)
    n = len(points)
    keys = points.copy()  # the mouse moves these
    sliders = {
        "tension": float_slider(0.0, -1.0, 1.0, 0.05, "tension"),
        "continuity": float_slider(0.0, -1.0, 1.0, 0.05, "continuity"),
        "bias": float_slider(0.0, -1.0, 1.0, 0.05, "bias"),
        "key": int_slider(2, 0, n - 1, description="key"),
    }

    def pick(i: int) -> None:
        sliders["key"].value = i  # the key picked up is the one whose parameters the sliders set

    def setup(fig):
        ax = fig.add_subplot()
        catmull = curves.CatmullRom(points)
        reference = _draw(ax, catmull, color=COLORS["control"], lw=1.2, ls="--")
        reference.set_label("Catmull-Rom")
        line = _draw(ax, catmull, label="Kochanek-Bartels")
        arrows = [
            ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=_ARROW | {"color": c})
            for c in (COLORS["second"], COLORS["third"])
        ]
        ax.plot([], [], color=COLORS["second"], label="incoming / 3")
        ax.plot([], [], color=COLORS["third"], label="outgoing / 3")
        dots = _keys(ax, points)
        (mark,) = ax.plot(*points[0], "o", color=COLORS["highlight"], ms=11, zorder=5)
        mark.set_label("key")
        _finish(ax, "Kochanek-Bartels", around=points, legend_stays=True)
        label = ax.get_legend().get_texts()[-1]

        def update(tension: float, continuity: float, bias: float, key: int) -> None:
            parameters = np.zeros((3, n))
            parameters[:, key] = tension, continuity, bias
            curve = curves.KochanekBartels(keys, *parameters)
            line.set_data(*_samples(curve)[1].T)
            reference.set_data(*_samples(curves.CatmullRom(keys))[1].T)
            incoming, outgoing = curve.incoming[key] / 3, curve.outgoing[key] / 3
            arrows[0].set_position(tuple(keys[key] - incoming))  # arrives at the key
            arrows[0].xy = tuple(keys[key])
            arrows[1].set_position(tuple(keys[key]))  # leaves it
            arrows[1].xy = tuple(keys[key] + outgoing)
            dots.set_data(*keys.T)
            mark.set_data(keys[key : key + 1].T)
            label.set_text(f"key {key}")
            ax.set_title(f"t = {tension:.2f}, c = {continuity:.2f}, b = {bias:.2f}")

        return update, [Draggable(keys, ax, pick)]

    return explorer(setup, (6.5, 3.8), **sliders)


def parabolas(
    points: ArrayLike, segment: int
) -> tuple[Callable[[ArrayLike], FloatArray], Callable[[ArrayLike], FloatArray]]:
    """The two parabolas blended on a segment of :class:`motionlib.curves.BlendedParabolas`.

    On segment ``i`` with local parameter ``s``, ``R`` passes through ``P_{i-1}, P_i, P_{i+1}``
    at ``s = -1, 0, 1`` and ``Q`` through ``P_i, P_{i+1}, P_{i+2}`` at ``s = 0, 1, 2``:

    .. math::
        R(s) = P_i + s \\frac{P_{i+1} - P_{i-1}}{2} + s^2 \\frac{P_{i+1} - 2 P_i + P_{i-1}}{2}

        Q(s) = P_i + s \\frac{-3 P_i + 4 P_{i+1} - P_{i+2}}{2} + s^2 \\frac{P_i - 2 P_{i+1} + P_{i+2}}{2}

    Returns
    -------
    (R, Q): functions of an array ``s`` giving points of shape ``(len(s), d)``.
    """
    p = as_points(points, min_count=4)
    i = _index(segment, "segment", len(p) - 1)
    if not 1 <= i <= len(p) - 3:
        raise ValueError(
            f"segment must be an interior segment in 1..{len(p) - 3} (both parabolas need a "
            f"neighbour on each side); got {i}."
        )
    before, p0, p1, after = p[i - 1], p[i], p[i + 1], p[i + 2]

    def R(s: ArrayLike) -> FloatArray:
        s = np.asarray(s, dtype=float)[:, None]
        return p0 + s * (p1 - before) / 2 + s**2 * (p1 - 2 * p0 + before) / 2

    def Q(s: ArrayLike) -> FloatArray:
        s = np.asarray(s, dtype=float)[:, None]
        return p0 + s * (-3 * p0 + 4 * p1 - after) / 2 + s**2 * (p0 - 2 * p1 + after) / 2

    return R, Q


def blended_parabolas_explorer(points: ArrayLike | None = None) -> interactive:
    """Blended parabolas: the point ``C(s) = (1 - s) R(s) + s Q(s)`` on one segment, with sliders.

    Sliders: ``s`` in [0, 1] and the interior segment. The picture shows both parabolas, the
    points ``R(s)`` and ``Q(s)``, and ``C(s)`` at fraction ``s`` of the way from one to the other.
    """
    points = _planar(points, KEYS, "points", min_count=4)
    frame = points.copy()  # the axes' box; the mouse moves ``points`` (in a live kernel)
    r_range, q_range, ss = np.linspace(-1, 1, 100), np.linspace(0, 2, 100), np.linspace(0, 1, 100)

    def setup(fig):
        ax = fig.add_subplot()
        whole = _draw(
            ax, curves.BlendedParabolas(points), color=COLORS["control"], lw=1.2, label="blended"
        )
        whole.set_label("blended curve")
        (r_line,) = ax.plot([], [], color=COLORS["second"], lw=1.5, label="R")
        (q_line,) = ax.plot([], [], color=COLORS["third"], lw=1.5, label="Q")
        (blend,) = ax.plot([], [], color=COLORS["curve"], lw=3, label="segment")
        (chord,) = ax.plot([], [], ":", color=COLORS["keys"], lw=1)
        (r_dot,) = ax.plot([], [], "s", color=COLORS["second"], ms=7)
        (q_dot,) = ax.plot([], [], "s", color=COLORS["third"], ms=7)
        (c_dot,) = ax.plot([], [], "o", color=COLORS["highlight"], ms=9, zorder=5, label="C")
        dots = _keys(ax, points)
        _finish(ax, "blended parabolas", around=frame, legend_stays=True)
        texts = ax.get_legend().get_texts()  # blended curve, R, Q, segment, C, keys

        def update(s: float, segment: int) -> None:
            R, Q = parabolas(points, segment)
            whole.set_data(*_samples(curves.BlendedParabolas(points))[1].T)
            r_line.set_data(*R(r_range).T)
            q_line.set_data(*Q(q_range).T)
            blend.set_data(*((1 - ss[:, None]) * R(ss) + ss[:, None] * Q(ss)).T)
            r, q = R(np.array([s]))[0], Q(np.array([s]))[0]
            chord.set_data(*np.array([r, q]).T)
            r_dot.set_data([r[0]], [r[1]])
            q_dot.set_data([q[0]], [q[1]])
            c = (1 - s) * r + s * q
            c_dot.set_data([c[0]], [c[1]])
            dots.set_data(*points.T)
            texts[3].set_text(f"segment {segment}")
            texts[4].set_text(f"C({s:.2f})")

        return update, [Draggable(points, ax)]

    return explorer(
        setup,
        (6.5, 3.8),
        s=float_slider(0.5, 0.0, 1.0, 0.02, "s"),
        segment=int_slider(1, 1, len(points) - 3, description="segment"),
    )


def _knots_with(count: int, degree: int, knot: float) -> FloatArray:
    """Clamped uniform knots on [0, 1] with the interior knot nearest 1/2 moved to ``knot``.

    From degree 2 on, the knot may merge with an interior neighbour (it snaps onto one within
    0.005): a double knot, where the curve is only C^(p-2). It keeps 0.02 from the clamped end
    knots, which already repeat p + 1 times, and at degree 1 (a double knot would break the
    polyline).
    """
    t = curves.clamped_knots(count, degree)
    interior = np.arange(degree + 1, count)
    if interior.size:
        j = interior[np.argmin(np.abs(t[interior] - 0.5))]
        merge_low = degree >= 2 and j - 1 > degree
        merge_high = degree >= 2 and j + 1 < count
        low = t[j - 1] + (0.0 if merge_low else 0.02)
        high = t[j + 1] - (0.0 if merge_high else 0.02)
        value = float(np.clip(knot, low, high))
        if merge_low and value - t[j - 1] < 0.005:
            value = t[j - 1]
        if merge_high and t[j + 1] - value < 0.005:
            value = t[j + 1]
        t[j] = value
    return t


def bspline_explorer(control_points: ArrayLike | None = None) -> interactive:
    """A clamped B-spline with sliders for one interior knot and the degree; its basis below.

    Moving the knot (the interior knot nearest 1/2) reshapes the basis functions around it and
    with them the part of the curve they blend. The knots are marked on the curve as the points
    :math:`C(t_j)` where the polynomial pieces join. In a live kernel the control points can be
    dragged.
    """
    points = _planar(control_points, ZIGZAG[:7], "control_points", min_count=5)
    frame = points.copy()  # the top axes' box stays put while the mouse moves ``points``
    control = points.copy()  # the mouse moves these

    def setup(fig):
        top, bottom = fig.subplots(2, 1, gridspec_kw={"height_ratios": [3, 2]})
        t = _knots_with(len(points), 3, 0.5)
        spline = curves.BSpline(points, degree=3, knots=t)
        polygon = plot_polygon(top, points)[0]
        curve = _draw(top, spline, label="degree 3")
        (marks,) = top.plot(
            *spline(np.unique(t)).T, "D", color=COLORS["highlight"], ms=5, label="C(knots)"
        )
        _finish(top, "B-spline", equal=False, around=frame, margin=0.3, legend_stays=True)
        degree_label = top.get_legend().get_texts()[1]
        bottom.set_title("knots " + ", ".join(f"{x:.2g}" for x in t), fontsize=8)
        basis_functions_figure(t, 3, ax=bottom)  # lays the figure out once, with the title
        *basis, total, ticks = bottom.lines
        names = bottom.get_legend().get_texts()[: len(basis)]

        def update(knot: float, degree: int) -> None:
            t = _knots_with(len(points), degree, knot)
            spline = curves.BSpline(control, degree=degree, knots=t)
            polygon.set_data(*control.T)
            curve.set_data(*_samples(spline)[1].T)
            marks.set_data(*np.atleast_2d(spline(np.unique(t))).T)
            degree_label.set_text(f"degree {degree}")
            lo, hi = float(t[degree]), float(t[t.size - degree - 1])
            u = np.linspace(lo, hi, 400)
            values = curves.bspline_basis(t, degree, u)
            for i, (line, name) in enumerate(zip(basis, names, strict=True)):
                line.set_data(u, values[:, i])
                name.set_text(f"$N_{{{i},{degree}}}$")
            total.set_data(u, values.sum(axis=1))
            inside = t[(t >= lo) & (t <= hi)]
            ticks.set_data(inside, np.zeros_like(inside))
            bottom.set_title("knots " + ", ".join(f"{x:.2g}" for x in t), fontsize=8)

        return update, [Draggable(control, top)]

    return explorer(
        setup,
        (6.5, 5.5),
        knot=float_slider(0.5, 0.05, 0.95, 0.01, "knot"),
        degree=int_slider(3, 1, 4, description="degree"),
    )


def nurbs_explorer(control_points: ArrayLike | None = None, degree: int = 3) -> interactive:
    """A NURBS curve with a slider for the weight of one control point.

    .. math:: C(u) = \\frac{\\sum_i N_{i,p}(u) \\, w_i P_i}{\\sum_i N_{i,p}(u) \\, w_i}

    All other weights are 1; the curve with every weight 1 (a plain B-spline) is drawn dashed.
    A weight above 1 pulls the curve toward its point, below 1 pushes it away.
    """
    points = _planar(control_points, KEYS, "control_points", min_count=degree + 1)
    plain = curves.NURBS(points, np.ones(len(points)), degree=degree)  # fails now, not later
    control = points.copy()  # the mouse moves these
    sliders = {
        "weight": float_slider(3.0, 0.1, 10.0, 0.1, "weight"),
        "point": int_slider(2, 0, len(points) - 1, description="point"),
    }

    def pick(i: int) -> None:
        sliders["point"].value = i  # the weight slider now weighs the point picked up

    def setup(fig):
        ax = fig.add_subplot()
        polygon = plot_polygon(ax, points)[0]
        reference = _draw(ax, plain, color=COLORS["control"], lw=1.2, ls="--")
        reference.set_label("all weights 1")
        line = _draw(ax, plain, label="NURBS")
        (mark,) = ax.plot(*points[0], "o", color=COLORS["highlight"], zorder=5, label="w")
        _finish(ax, "NURBS", around=points, legend_stays=True)
        label = ax.get_legend().get_texts()[-1]

        def update(weight: float, point: int) -> None:
            weights = np.ones(len(points))
            weights[point] = weight
            line.set_data(*_samples(curves.NURBS(control, weights, degree=degree))[1].T)
            reference.set_data(
                *_samples(curves.NURBS(control, np.ones(len(points)), degree=degree))[1].T
            )
            polygon.set_data(*control.T)
            mark.set_data(control[point : point + 1].T)
            mark.set_markersize(6 + 4 * np.sqrt(weight))
            label.set_text(f"w = {weight:.2f}")
            ax.set_title(f"weight of control point {point}")

        return update, [Draggable(control, ax, pick)]

    return explorer(setup, (6.5, 3.8), **sliders)


# --------------------------------------------------------------------------------------------
# Coordinates and parametric motion
# --------------------------------------------------------------------------------------------


def coordinates_figure(curve: CurveLike, keys: ArrayLike | None = None) -> Figure:
    """A 3-D path and its coordinates ``x(u)``, ``y(u)``, ``z(u)`` drawn separately.

    Each coordinate is a function of the parameter alone, interpolated independently of the
    others; together they trace the path on the left.

    Parameters
    ----------
    curve : any curve with 3-D points.
    keys : optional (n, 3) keys, drawn at ``u = 0, 1, ..., n - 1`` (for keys at other
        parameters draw them yourself).

    Returns
    -------
    Figure with a 3-D axes and three 2-D axes; each has the curve's line and, with ``keys``,
    a line of key markers.
    """
    u, p = _samples(curve)
    if p.shape[1] != 3:
        raise ValueError(f"curve must have 3-D points; got points of dimension {p.shape[1]}.")
    k = None if keys is None else as_points(keys, "keys", dims=(3,))
    fig = plt.figure(figsize=(10, 4.2))
    grid = fig.add_gridspec(3, 2, width_ratios=[1.4, 1])
    space = fig.add_subplot(grid[:, 0], projection="3d")
    space.plot3D(*p.T, color=COLORS["curve"], lw=2)
    if k is not None:
        space.plot3D(*k.T, "o", color=COLORS["keys"], ms=6)
    space.set_xlabel("x")
    space.set_ylabel("y")
    space.set_zlabel("z")
    space.set_title("the path P(u)")
    for row, name in enumerate("xyz"):
        ax = fig.add_subplot(grid[row, 1])
        ax.plot(u, p[:, row], color=[COLORS["curve"], COLORS["second"], COLORS["third"]][row], lw=2)
        if k is not None:
            ax.plot(np.arange(len(k)), k[:, row], "o", color=COLORS["keys"], ms=5)
        ax.set_ylabel(f"{name}(u)")
        ax.grid(alpha=0.3)
        if row < 2:
            ax.tick_params(labelbottom=False)
    ax.set_xlabel("u")
    fig.tight_layout()
    return fig


def parametric_ball_animation(curve: CurveLike, steps: int = 20, interval: float = 200) -> HTML:
    """A ball moved along a curve by equal steps of its parameter, as a JavaScript animation.

    Frame ``k`` puts the ball at ``P(u_k)`` with ``u_k = u_min + k (u_max - u_min) / steps``;
    the trail keeps the earlier positions, and the bar chart beside it grows by the distance
    :math:`|P(u_k) - P(u_{k-1})|` covered in each frame. Equal steps in ``u`` are not equal
    steps in distance unless the curve has constant speed.

    Parameters
    ----------
    curve : a planar curve (anything with ``curve(u)`` and ``curve.domain``).
    steps : number of equal parameter steps, 2 to 59 (``steps + 1`` frames).
    interval : milliseconds between frames.

    Returns
    -------
    IPython HTML with ``steps + 1`` frames.
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)):
        raise ValueError(f"steps must be an integer number of parameter steps; got {steps!r}.")
    if not 2 <= steps <= 59:
        raise ValueError(f"steps must be between 2 and 59 (at most 60 frames); got {steps}.")
    interval = as_scalar(interval, "interval", 1.0)
    u = np.linspace(*curve.domain, steps + 1)
    balls = np.atleast_2d(curve(u))
    if balls.shape[1] != 2:
        raise ValueError(f"curve must have 2-D points; got points of dimension {balls.shape[1]}.")
    distances = np.linalg.norm(np.diff(balls, axis=0), axis=1)
    _, path = _samples(curve)
    fig, (ax, bars) = plt.subplots(
        1, 2, figsize=(8, 3.2), dpi=72, gridspec_kw={"width_ratios": [1.5, 1]}
    )
    ax.plot(*path.T, color=COLORS["control"], lw=1.5)
    trail = ax.plot([], [], "o", color=COLORS["curve"], ms=4, alpha=0.5)[0]
    ball = ax.plot([], [], "o", color=COLORS["highlight"], ms=14)[0]
    label = ax.text(0.02, 0.95, "", transform=ax.transAxes, va="top")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"t in {steps} equal steps")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    rects = bars.bar(np.arange(1, steps + 1), np.zeros(steps), color=COLORS["curve"])
    bars.set_xlim(0.3, steps + 0.7)
    bars.set_ylim(0, 1.15 * distances.max())
    bars.set_xlabel("frame")
    bars.set_ylabel("distance moved")
    fig.tight_layout()

    def show(frame: int):
        trail.set_data(balls[:frame, 0], balls[:frame, 1])
        ball.set_data(balls[frame : frame + 1, 0], balls[frame : frame + 1, 1])
        label.set_text(f"t = {u[frame]:.2f}")
        for j, rect in enumerate(rects):
            rect.set_height(distances[j] if j < frame else 0.0)
        return [trail, ball, label, *rects]

    animation = FuncAnimation(fig, show, frames=steps + 1, interval=interval, blit=False)
    return animation_html(animation)


# --------------------------------------------------------------------------------------------
# Knot multiplicity: a repeated knot lowers the continuity
# --------------------------------------------------------------------------------------------


def multiplicity_knots(count: int, degree: int, multiplicity: int) -> FloatArray:
    """Clamped uniform knots on [0, 1] whose ``multiplicity`` interior knots nearest 1/2 merge.

    The merged knots all take the value of the interior knot nearest 1/2, so the knot vector
    keeps its length ``count + degree + 1`` (the same control points fit it). At a knot of
    multiplicity ``m`` a B-spline of degree ``p`` is :math:`C^{p-m}` (Piegl and Tiller, *The
    NURBS Book*, 2.2): each repetition removes one continuous derivative.

    Parameters
    ----------
    count : number of control points, at least ``degree + 1 + multiplicity``.
    degree : ``p >= 1``.
    multiplicity : ``m``, from 1 (a simple knot) to ``p`` (the curve only C0 there).

    Returns
    -------
    ``(count + degree + 1,)`` knots.
    """
    for name, value in (("count", count), ("degree", degree), ("multiplicity", multiplicity)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise ValueError(f"{name} must be a positive integer; got {value!r}.")
    if multiplicity > degree:
        raise ValueError(
            f"multiplicity must be at most the degree {degree} (m = p + 1 breaks the curve); "
            f"got {multiplicity}."
        )
    if count < degree + 1 + multiplicity:
        raise ValueError(
            f"count must be at least degree + 1 + multiplicity = {degree + 1 + multiplicity} "
            f"for {multiplicity} interior knots; got {count}."
        )
    t = curves.clamped_knots(count, degree)
    interior = np.arange(degree + 1, count)
    order = interior[np.argsort(np.abs(t[interior] - 0.5), kind="stable")]
    t[order[:multiplicity]] = t[order[0]]
    return np.sort(t)


def _middle_knot(knots: FloatArray) -> float:
    """The interior knot of highest multiplicity nearest 1/2."""
    values, counts = np.unique(knots, return_counts=True)
    inside = (values > values[0]) & (values < values[-1])
    best = inside & (counts == counts[inside].max())
    return float(values[best][np.argmin(np.abs(values[best] - 0.5))])


def _derivative_panels(axes, spline, knot: float, orders: Sequence[int]) -> None:
    """The x and y components of the spline's derivatives, one axes per order, knot marked."""
    u = np.linspace(*spline.domain, 801)
    u = u[np.abs(u - knot) > 1e-9]  # no sample on the knot itself: the jump stays a gap
    split = [u[u < knot], u[u > knot]]
    for ax, order in zip(axes, orders, strict=True):
        for k, (name, color) in enumerate((("x", COLORS["curve"]), ("y", COLORS["second"]))):
            for side, piece in enumerate(split):
                values = np.atleast_2d(spline.derivative(piece, order))[:, k]
                ax.plot(
                    piece,
                    values,
                    color=color,
                    lw=1.6,
                    label=f"{name}{chr(39) * order}(u)" if side == 0 else None,
                )
        ax.axvline(knot, color=COLORS["highlight"], lw=1, ls=":")
        ax.set_ylabel(f"order {order}", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=7, loc="best", ncol=2)
    axes[-1].set_xlabel("u")


def knot_multiplicity_figure(
    control_points: ArrayLike | None = None,
    degree: int = 3,
    multiplicities: Sequence[int] = (1, 2, 3),
) -> Figure:
    """The same control points with the middle knot repeated m times: C^(p-m) there.

    One column per multiplicity ``m``: the curve with its control polygon and the point at the
    repeated knot (top), then the x and y components of the derivatives of order 1 to ``p``
    against u, with the knot marked. Order ``p - m + 1`` is the first that jumps at the knot;
    with ``m = p`` the curve itself has a kink and passes through a control point.

    Parameters
    ----------
    control_points : ``(n, 2)`` points (default :data:`MULTIPLICITY_POINTS`).
    degree : ``p``, 2 to 4.
    multiplicities : the ``m`` of each column, each from 1 to ``p``.

    Returns
    -------
    Figure with ``(p + 1) x len(multiplicities)`` axes.
    """
    points = _planar(control_points, MULTIPLICITY_POINTS, "control_points", min_count=4)
    if (
        isinstance(degree, bool)
        or not isinstance(degree, (int, np.integer))
        or not 2 <= degree <= 4
    ):
        raise ValueError(f"degree must be an integer from 2 to 4; got {degree!r}.")
    multiplicities = list(multiplicities)
    if not 1 <= len(multiplicities) <= 4:
        raise ValueError(f"multiplicities must name one to four values; got {multiplicities!r}.")
    splines = []
    for m in multiplicities:
        t = multiplicity_knots(len(points), degree, m)
        splines.append((m, t, curves.BSpline(points, degree=degree, knots=t)))
    rows = degree + 1
    fig, axes = plt.subplots(
        rows,
        len(multiplicities),
        figsize=(3.4 * len(multiplicities), 1.6 * rows + 1.6),
        squeeze=False,
        gridspec_kw={"height_ratios": [2.2] + [1] * degree},
    )
    for column, (m, t, spline) in enumerate(splines):
        knot = _middle_knot(t)
        top = axes[0, column]
        plot_polygon(top, points)
        _draw(top, spline, label=f"degree {degree}")
        top.plot(*spline(knot), "D", color=COLORS["highlight"], ms=7, label=f"C({knot:g}), m = {m}")
        top.set_title(f"knot u = {knot:g} repeated {m}x: $C^{{{degree - m}}}$", fontsize=10)
        top.set_xlabel("x", fontsize=8)
        top.set_ylabel("y", fontsize=8)
        top.tick_params(labelsize=7)
        top.legend(fontsize=7, loc="lower center")
        _derivative_panels(axes[1:, column], spline, knot, range(1, degree + 1))
        axes[degree - m + 1, column].set_facecolor("#fbeeee")  # the first derivative that jumps
    fig.suptitle(
        "a knot of multiplicity m: derivatives up to order p - m stay continuous "
        "(shaded: the first that jumps)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig


def multiplicity_explorer(control_points: ArrayLike | None = None) -> interactive:
    """One B-spline with sliders for the multiplicity of its middle knot and its degree.

    Above, the curve and the point at the repeated knot; below, the x and y components of its
    derivatives of order 1 to ``p``. At multiplicity ``m`` the derivatives of order up to
    ``p - m`` are continuous at the knot and order ``p - m + 1`` jumps (a multiplicity above
    the degree is cut back to it). The figure holds a panel for every order up to the largest
    degree; those above ``p`` are hidden and the others share the height.
    """
    points = _planar(control_points, MULTIPLICITY_POINTS, "control_points", min_count=6)
    degrees = range(2, min(_MAX_MULTIPLICITY_DEGREE, len(points) - 2) + 1)

    def spline_for(multiplicity: int, degree: int):
        m = min(multiplicity, degree, len(points) - degree - 1)
        knots = multiplicity_knots(len(points), degree, m)
        return m, curves.BSpline(points, degree=degree, knots=knots), _middle_knot(knots)

    def setup(fig):
        top = fig.add_subplot()
        plot_polygon(top, points)
        curve = _draw(top, curves.BSpline(points, degree=2), label="degree")
        (mark,) = top.plot([], [], "D", color=COLORS["highlight"], ms=7, label="C(u)")
        _finish(top, "middle knot", equal=False)
        labels = top.get_legend().get_texts()
        panels = []
        for order in range(1, degrees[-1] + 1):
            ax = fig.add_subplot()
            lines = [
                ax.plot([], [], color=color, lw=1.6, label=f"{name}{chr(39) * order}(u)")[0]
                for name, color in (("x", COLORS["curve"]), ("y", COLORS["second"]))
            ]
            lines += [ax.plot([], [], color=line.get_color(), lw=1.6)[0] for line in lines]
            knot_line = ax.axvline(0.5, color=COLORS["highlight"], lw=1, ls=":")
            ax.set_ylabel(f"order {order}", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.set_xlim(0.0, 1.0)
            ax.legend(fontsize=7, loc="upper left", ncol=2)
            panels.append((ax, lines, knot_line))
        layouts = {
            p: fig.add_gridspec(
                p + 1,
                1,
                height_ratios=[2.4] + [1] * p,
                left=0.1,
                right=0.97,
                top=0.95,
                bottom=0.07,
                hspace=0.55,
            )
            for p in degrees
        }

        def update(multiplicity: int, degree: int) -> None:
            m, spline, knot = spline_for(multiplicity, degree)
            curve.set_data(*_samples(spline)[1].T)
            mark.set_data([spline(knot)[0]], [spline(knot)[1]])
            labels[1].set_text(f"degree {degree}")
            labels[2].set_text(f"C({knot:g})")
            top.set_title(f"middle knot repeated {m}x: $C^{{{degree - m}}}$ there")
            grid = layouts[degree]
            top.set_position(grid[0].get_position(fig))
            u = np.linspace(*spline.domain, 801)
            u = u[np.abs(u - knot) > 1e-9]  # no sample on the knot itself: the jump stays a gap
            pieces = [u[u < knot], u[u > knot]]
            for order, (ax, lines, knot_line) in enumerate(panels, start=1):
                ax.set_visible(order <= degree)
                if order > degree:
                    continue
                ax.set_position(grid[order].get_position(fig))
                for side, piece in enumerate(pieces):
                    values = np.atleast_2d(spline.derivative(piece, order))
                    lines[2 * side].set_data(piece, values[:, 0])
                    lines[2 * side + 1].set_data(piece, values[:, 1])
                knot_line.set_xdata([knot, knot])
                ax.set_facecolor("#fbeeee" if order == degree - m + 1 else "white")
                ax.set_xlabel("u" if order == degree else "")
                ax.relim()
                ax.autoscale_view(scalex=False)

        return update

    return explorer(
        setup,
        (6.5, 2.6 + 1.2 * degrees[-1]),
        multiplicity=int_slider(1, 1, 4, description="multiplicity"),
        degree=int_slider(3, 2, degrees[-1], description="degree"),
    )


#: The highest degree on the slider of :func:`bernstein_explorer`.
BERNSTEIN_MAX_DEGREE = 10


def bernstein_explorer(degree: int = 3) -> interactive:
    r"""The ``degree + 1`` Bernstein polynomials of a degree, with a slider ``degree`` (1 to 10).

    .. math:: B_{i,n}(u) = \binom{n}{i}\, u^i (1 - u)^{n - i}, \qquad i = 0, \dots, n

    (the weights of a Bezier curve's control points, the Bernstein form of Parent's
    Appendix B.4; values from :func:`motionlib.curves.bernstein`). The curves of the highest degree
    are built once in the colour cycle's order; a degree ``n`` gives the first ``n + 1`` their
    data and hides the rest. Every degree's polynomials span ``[0, 1]`` on both axes
    (:math:`B_{0,n}(0) = 1`), so the limits are the ones autoscaling gives any degree.
    """
    integer = isinstance(degree, (int, np.integer)) and not isinstance(degree, bool)
    if not integer or not 1 <= degree <= BERNSTEIN_MAX_DEGREE:
        raise ValueError(
            f"degree must be an integer from 1 to {BERNSTEIN_MAX_DEGREE}; got {degree!r}."
        )
    u = np.linspace(0, 1, 200)

    def setup(fig):
        ax = fig.add_subplot()
        lines = ax.plot(u, np.zeros((u.size, BERNSTEIN_MAX_DEGREE + 1)))
        ax.set_xlabel("u")
        title = ax.set_title("")
        ax.set_xlim(-0.05, 1.05)
        ax.set_ylim(-0.05, 1.05)

        def update(degree: int) -> None:
            basis = curves.bernstein(degree, u)
            for i, line in enumerate(lines):
                line.set_visible(i <= degree)
                if i <= degree:
                    line.set_ydata(basis[:, i])
            title.set_text(f"the {degree + 1} Bernstein polynomials of degree {degree}")

        return update

    return explorer(
        setup,
        (5.5, 3.0),
        degree=int_slider(degree, 1, BERNSTEIN_MAX_DEGREE, description="degree"),
    )
