"""Pictures of Lesson 2, *Arc length*: tables, quadrature, inversion and arc-length motion.

Static figures return the :class:`matplotlib.figure.Figure` they draw; explorers return the
panel made by :func:`motionlib.viz.explorer` (in JupyterLab a live canvas whose artists a slider
updates in place; elsewhere an ``ipywidgets.interactive`` panel; its first slider always
changes the picture); the animation returns JavaScript HTML from
:func:`motionlib.viz.animation_html`. The mathematics comes from :mod:`motionlib.arclength`;
this module draws it, and adds the few small helpers a picture needs (the lecture's two
cubics, the nearest table entries, plain Newton steps, the error of each method).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from numpy.typing import ArrayLike

from .. import arclength, curves
from .._validate import FloatArray, as_float_array, as_scalar, require_finite
from ._common import COLORS, animation_html, float_slider, int_slider
from ._explorer import explorer

#: The lecture's parametric cubic P(t) = a t^3 + b t^2 + c t + d (Lesson 1 ends with it):
#: fast at the start (speed 8), slow at the end (speed 2).
CUBIC = np.array([[2.0, -4.0], [-7.0, 7.0], [8.0, 0.0], [0.0, 0.0]])

#: A cubic that stops and turns back: x = 3 (t - 0.4)^2, y = 4 (t - 0.4)^3, a cusp at t = 0.4.
CUSP = np.array([[0.0, 4.0], [3.0, -4.8], [-2.4, 1.92], [0.48, -0.256]])

#: Tolerances of the adaptive rule in :func:`convergence`.
TOLERANCES = tuple(10.0 ** -np.arange(1, 14))

#: Where :data:`CUSP` stops.
CUSP_AT = 0.4


# --------------------------------------------------------------------------------------------
# Helpers: curves, checks, small pieces of mathematics the pictures need
# --------------------------------------------------------------------------------------------


def power_cubic(
    a: ArrayLike, b: ArrayLike, c: ArrayLike, d: ArrayLike
) -> curves.PiecewisePolynomial:
    """The cubic ``P(t) = a t^3 + b t^2 + c t + d`` on ``[0, 1]`` as a motionlib curve."""
    rows = [
        require_finite(as_float_array(v, name), name)
        for v, name in zip((a, b, c, d), "abcd", strict=True)
    ]
    shapes = {r.shape for r in rows}
    if len(shapes) != 1 or rows[0].ndim != 1 or rows[0].size not in (1, 2, 3):
        raise ValueError(
            "a, b, c and d must be vectors of one dimension d = 1, 2 or 3; "
            f"got shapes {', '.join(str(r.shape) for r in rows)}."
        )
    return curves.PiecewisePolynomial(np.stack(rows)[:, None, :], [0.0, 1.0])


def lecture_cubic() -> curves.PiecewisePolynomial:
    """The lecture's cubic, :data:`CUBIC`."""
    return power_cubic(*CUBIC)


def cusp_cubic() -> curves.PiecewisePolynomial:
    """The cubic :data:`CUSP`, whose speed is zero at ``t = 0.4``."""
    return power_cubic(*CUSP)


def _curve(curve: Any) -> Any:
    """``curve``, or the lecture's cubic for None; a ``ValueError`` for anything else."""
    if curve is None:
        return lecture_cubic()
    if not curves.is_curve(curve):
        raise ValueError(
            "curve must be a curve: an object with curve(u), curve.derivative(u, order) and "
            f"curve.domain; got {type(curve).__name__}."
        )
    return curve


def _planar_points(curve: Any, u: FloatArray) -> FloatArray:
    points = np.atleast_2d(np.asarray(curve(u), dtype=float))
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(f"curve must have 2-D points; got points of shape {points.shape[1:]}.")
    return points


def _count(value: Any, name: str, low: int, high: int | None = None) -> int:
    """An integer in ``low .. high``, or a ``ValueError``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer; got {value!r}.")
    if value < low or (high is not None and value > high):
        bound = f"between {low} and {high}" if high is not None else f"at least {low}"
        raise ValueError(f"{name} must be {bound}; got {value}.")
    return int(value)


def equally_spaced_entries(table: arclength.ArcLengthTable, count: int) -> np.ndarray:
    """Indices of the ``count`` table entries nearest to equally spaced arc lengths.

    The lecture's reduction of a table "to be as equally spaced as possible", without
    interpolation: for ``k = 0 .. count - 1`` the entry ``i_k`` whose accumulated length is
    closest to ``k / (count - 1)`` of the total,

    .. math:: i_k = \\arg\\min_i \\left| G(u_i) - \\frac{k}{\\mathrm{count} - 1}\\, G(u_{n-1}) \\right| .

    Returns
    -------
    (count,) integer array, non-decreasing, from 0 to ``len(table) - 1``.
    """
    if not isinstance(table, arclength.ArcLengthTable):
        raise ValueError(f"table must be an arclength.ArcLengthTable; got {type(table).__name__}.")
    count = _count(count, "count", 2)
    s = table.s
    targets = np.linspace(0.0, s[-1], count)
    above = np.clip(np.searchsorted(s, targets), 1, s.size - 1)
    below = above - 1
    nearer_below = targets - s[below] <= s[above] - targets
    return np.where(nearer_below, below, above)


def newton_iterates(arc: arclength.ArcLength, s: float, u0: float, steps: int = 6) -> FloatArray:
    """Plain (unsafeguarded) Newton-Raphson for ``s(u) = s`` from ``u0``: every iterate.

    .. math:: u_{k+1} = u_k - \\frac{s(u_k) - s}{\\lVert P'(u_k) \\rVert}

    (Parent 3.2.1). An iterate that leaves the curve's domain is clamped onto it. Where the
    speed is zero (below ``1e-12`` of the mean speed) the step is undefined: a ``ValueError`` says so (this is what the
    safeguarded solver of :class:`motionlib.arclength.ArcLength` avoids by bisecting).

    Returns
    -------
    (steps + 1,) array: ``u0`` and the iterates.
    """
    if not isinstance(arc, arclength.ArcLength):
        raise ValueError(f"arc must be an arclength.ArcLength; got {type(arc).__name__}.")
    target = as_scalar(s, "s", 0.0, arc.length)
    lo, hi = arc.domain
    u = as_scalar(u0, "u0", lo, hi)
    steps = _count(steps, "steps", 1, 100)
    # Speeds this small relative to the mean speed are rounding: the curve has stopped.
    stopped = 1e-12 * arc.length / (hi - lo)
    iterates = [u]
    for _ in range(steps):
        v = float(arclength.speed(arc.curve, u))
        if v <= stopped:
            raise ValueError(
                f"the speed is zero at u = {u:g}: the Newton step (s(u) - s) / |P'(u)| is "
                "undefined there; start elsewhere or bisect."
            )
        u = min(max(u - (arc.arc_length(u) - target) / v, lo), hi)
        iterates.append(u)
    return np.array(iterates)


def convergence(
    curve: Any = None,
    entries: ArrayLike = (2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048),
    nodes: ArrayLike = (1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 30, 40, 60, 80, 100),
    tolerances: ArrayLike = TOLERANCES,
) -> dict[str, tuple[np.ndarray, FloatArray]]:
    """Relative error of the length against evaluations of the curve, for the three methods.

    - ``"table"``: an :class:`~motionlib.arclength.ArcLengthTable` of ``n`` entries costs
      ``n`` points ``P(u)``;
    - ``"fixed Gauss"``: one ``n``-point Gauss-Legendre rule over the whole domain costs
      ``n`` derivatives ``P'(u)``;
    - ``"adaptive Gauss"``: :func:`~motionlib.arclength.adaptive_gauss` (5 nodes) at each
      tolerance costs what it reports in ``evaluations``.

    The reference length is :func:`~motionlib.arclength.arc_length` at ``tol = 1e-14``.
    Errors below ``1e-16`` (rounding) are reported as ``1e-16``, so that a log scale shows them.

    Returns
    -------
    ``{method: (evaluations, relative errors)}``.
    """
    curve = _curve(curve)
    sizes = [_count(int(n), "entries", 2) for n in np.atleast_1d(np.asarray(entries, dtype=int))]
    rules = [_count(int(n), "nodes", 1, 100) for n in np.atleast_1d(np.asarray(nodes, dtype=int))]
    tols = np.atleast_1d(require_finite(as_float_array(tolerances, "tolerances"), "tolerances"))
    if not np.all(tols > 0):
        raise ValueError("tolerances must be positive numbers such as 1e-6.")
    exact = arclength.arc_length(curve, tol=1e-14)
    lo, hi = curve.domain
    speed = lambda u: arclength.speed(curve, u)  # noqa: E731
    table = [arclength.ArcLengthTable(curve, n).length for n in sizes]
    fixed = [arclength.gauss_legendre(speed, lo, hi, n) for n in rules]
    adaptive = [arclength.adaptive_gauss(speed, lo, hi, tol=float(t)) for t in tols]

    def error(values: list[float]) -> FloatArray:
        return np.maximum(np.abs(np.array(values) - exact) / exact, 1e-16)

    return {
        "table": (np.array(sizes), error(table)),
        "fixed Gauss": (np.array(rules), error(fixed)),
        "adaptive Gauss": (
            np.array([q.evaluations for q in adaptive]),
            error([q.value for q in adaptive]),
        ),
    }


# --------------------------------------------------------------------------------------------
# The arc-length table
# --------------------------------------------------------------------------------------------


def _table_against_accurate(ax, table, accurate, fine, label: str) -> None:
    """The table's entries G(u) drawn over the accurate normalized arc length s(u) / L."""
    ax.plot(
        fine,
        accurate.arc_length(fine) / accurate.length,
        color=COLORS["control"],
        lw=3,
        alpha=0.6,
        label=label,
    )
    ax.plot(table.u, table.s, "o-", color=COLORS["curve"], ms=4, lw=1.2, label="table G(u)")


def _finish(ax, title: str, equal: bool = False, legend: bool = True) -> None:
    if equal:
        ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title, fontsize=10)
    if legend:
        ax.legend(loc="best", fontsize=8, framealpha=0.8)
    ax.grid(alpha=0.3)


def _draw_lookups(ax, table: arclength.ArcLengthTable, u: float | None, s: float | None) -> None:
    """The two uses of a table on its graph: ``u -> s`` (dashed up and across), ``s -> u``."""
    if u is not None:
        value = table.arc_length(u)
        ax.plot([u, u, 0], [0, value, value], "--", color=COLORS["highlight"], lw=1.3)
        ax.plot(u, value, "o", color=COLORS["highlight"], label=f"G({u:.2f}) = {value:.4f}")
    if s is not None:
        found = table.parameter(s)
        ax.plot([0, found, found], [s, s, 0], "--", color=COLORS["third"], lw=1.3)
        ax.plot(found, s, "s", color=COLORS["third"], label=f"u(s = {s:.2f}) = {found:.4f}")


def table_figure(
    curve: Any = None, entries: int = 21, u: float | None = None, s: float | None = None
):
    """A normalized arc-length table: its samples on the curve and its graph ``G(u)``.

    Left, the curve with the table's samples ``P(u_i)`` joined by the chords whose lengths
    the table accumulates. Right, the entries ``(u_i, G(u_i))`` (dots, joined by the straight
    lines of the table's linear interpolation) over the accurate normalized arc length
    ``s(u) / L``; with ``u`` the lookup ``u -> s``, with ``s`` the lookup ``s -> u``.

    Returns
    -------
    Figure with two axes: the curve (curve, chords) and the table (accurate, entries[, lookups]).
    """
    curve = _curve(curve)
    entries = _count(entries, "entries", 2, 5000)
    lo, hi = curve.domain
    if u is not None:
        u = as_scalar(u, "u", lo, hi)
    if s is not None:
        s = as_scalar(s, "s", 0.0, 1.0)
    table = arclength.ArcLengthTable(curve, entries, normalized=True)
    accurate = arclength.ArcLength(curve, tol=1e-8)
    fine = np.linspace(lo, hi, 400)
    path = _planar_points(curve, fine)
    samples = _planar_points(curve, table.u)
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(9, 3.6), gridspec_kw={"width_ratios": [1.1, 1]}
    )
    left.plot(*path.T, color=COLORS["control"], lw=4, alpha=0.5, label="P(u)")
    left.plot(
        *samples.T, "o-", color=COLORS["curve"], ms=4, lw=1.2, label=f"{entries} samples, chords"
    )
    _finish(left, "the curve and the table's chords", equal=True)
    left.set_xlabel("x")
    left.set_ylabel("y")
    _table_against_accurate(right, table, accurate, fine, "s(u) / L (accurate)")
    _draw_lookups(right, table, u, s)
    right.set_xlim(lo, hi)
    right.set_ylim(0, 1.02)
    right.set_xlabel("u")
    right.set_ylabel("distance / total distance")
    error = (accurate.length - table.length) / accurate.length
    _finish(right, f"G(u): the length is {100 * error:.3g}% short")
    fig.tight_layout()
    return fig


def _path_box(ax, path: FloatArray) -> None:
    """Equal aspect around a path drawn in ``ax``: its limits come from the path's line alone
    (later ``set_data`` calls leave them), so that they stay put while sliders move the marks."""
    ax.update_datalim(path)
    ax.autoscale_view()
    ax.set_aspect("equal", adjustable="datalim")


def table_explorer(curve: Any = None):
    """Build and use a table with sliders: ``entries`` (the table's size), ``u`` and ``s``.

    ``entries`` changes the samples and chords on the curve and the steps of ``G(u)``;
    ``u`` is the lookup ``u -> s`` and ``s`` the lookup ``s -> u`` (see :func:`table_figure`).
    """
    curve = _curve(curve)
    lo, hi = curve.domain
    _planar_points(curve, np.array([lo]))
    accurate = arclength.ArcLength(curve, tol=1e-8)
    fine = np.linspace(lo, hi, 400)
    path = _planar_points(curve, fine)
    normalized = accurate.arc_length(fine) / accurate.length

    def setup(fig):
        left, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.1, 1]})
        left.plot(*path.T, color=COLORS["control"], lw=4, alpha=0.5, label="P(u)")
        (chords,) = left.plot([], [], "o-", color=COLORS["curve"], ms=4, lw=1.2, label="chords")
        _path_box(left, path)
        _finish(left, "the curve and the table's chords")
        left.set_xlabel("x")
        left.set_ylabel("y")
        right.plot(fine, normalized, color=COLORS["control"], lw=3, alpha=0.6)
        right.lines[0].set_label("s(u) / L (accurate)")
        (graph,) = right.plot([], [], "o-", color=COLORS["curve"], ms=4, lw=1.2, label="table G(u)")
        (up,) = right.plot([], [], "--", color=COLORS["highlight"], lw=1.3)
        (at_u,) = right.plot([], [], "o", color=COLORS["highlight"], label="G(u)")
        (across,) = right.plot([], [], "--", color=COLORS["third"], lw=1.3)
        (at_s,) = right.plot([], [], "s", color=COLORS["third"], label="u(s)")
        right.set_xlim(lo, hi)
        right.set_ylim(0, 1.02)
        right.set_xlabel("u")
        right.set_ylabel("distance / total distance")
        _finish(right, "G(u)")
        chords_label = left.get_legend().get_texts()[1]
        u_label, s_label = right.get_legend().get_texts()[2:4]
        fig.tight_layout()

        def update(entries: int, u: float, s: float) -> None:
            table = arclength.ArcLengthTable(curve, entries, normalized=True)
            chords.set_data(*_planar_points(curve, table.u).T)
            chords_label.set_text(f"{entries} samples, chords")
            graph.set_data(table.u, table.s)
            value = table.arc_length(u)
            up.set_data([u, u, 0], [0, value, value])
            at_u.set_data([u], [value])
            u_label.set_text(f"G({u:.2f}) = {value:.4f}")
            found = table.parameter(s)
            across.set_data([0, found, found], [s, s, 0])
            at_s.set_data([found], [s])
            s_label.set_text(f"u(s = {s:.2f}) = {found:.4f}")
            error = (accurate.length - table.length) / accurate.length
            right.set_title(f"G(u): the length is {100 * error:.3g}% short", fontsize=10)

        return update

    return explorer(
        setup,
        (9.0, 3.6),
        entries=int_slider(5, 2, 41, description="entries"),
        u=float_slider(lo + 0.73 * (hi - lo), lo, hi, 0.01 * (hi - lo), "u"),
        s=float_slider(0.75, 0.0, 1.0, 0.01, "s"),
    )


# --------------------------------------------------------------------------------------------
# Parametric versus arc-length motion
# --------------------------------------------------------------------------------------------


def motion_animation(curve: Any = None, samples: int = 1000, steps: int = 20, interval: int = 200):
    """The lecture's animation: a ball stepped uniformly in ``t`` beside one stepped by arc length.

    Left, frame ``k`` puts the ball at ``P(t_k)``, ``t_k = k / steps`` of the domain. Right,
    as on the slide: a table of ``samples`` entries is reduced to ``steps + 1`` entries as
    equally spaced in distance as possible (:func:`equally_spaced_entries`, no interpolation),
    and frame ``k`` puts the ball at the ``k``-th of them. The bars under each path grow by the
    distance covered in each frame.

    Returns
    -------
    IPython HTML with ``steps + 1`` frames.
    """
    curve = _curve(curve)
    steps = _count(steps, "steps", 2, 59)
    samples = _count(samples, "samples", steps + 1, 100_000)
    interval = as_scalar(interval, "interval", 1.0)
    lo, hi = curve.domain
    table = arclength.ArcLengthTable(curve, samples, normalized=True)
    parametric = np.linspace(lo, hi, steps + 1)
    by_length = table.u[equally_spaced_entries(table, steps + 1)]
    balls = [_planar_points(curve, parametric), _planar_points(curve, by_length)]
    moved = [np.linalg.norm(np.diff(p, axis=0), axis=1) for p in balls]
    params = [parametric, by_length]
    path = _planar_points(curve, np.linspace(lo, hi, 300))
    fig, axes = plt.subplots(
        2, 2, figsize=(8, 5), dpi=72, gridspec_kw={"height_ratios": [1.5, 1]}, sharey="row"
    )
    titles = (f"parametric: t in {steps} equal steps", f"arc length: {steps} equal distances")
    artists = []
    for column, (title, points) in enumerate(zip(titles, balls, strict=True)):
        ax, bars = axes[0, column], axes[1, column]
        ax.plot(*path.T, color=COLORS["control"], lw=1.5)
        trail = ax.plot([], [], "o", color=COLORS["curve"], ms=4, alpha=0.5)[0]
        ball = ax.plot([], [], "o", color=COLORS["highlight"], ms=13)[0]
        label = ax.text(0.03, 0.95, "", transform=ax.transAxes, va="top", fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(title, fontsize=10)
        ax.set_xticks([])  # the geometry needs no ticks, and ticks are most of a frame's cost
        ax.set_yticks([])
        rects = bars.bar(np.arange(1, steps + 1), np.zeros(steps), color=COLORS["curve"])
        bars.set_xlim(0.3, steps + 0.7)
        bars.set_ylim(0, 1.15 * max(m.max() for m in moved))
        bars.set_xticks(np.arange(0, steps + 1, 5))
        bars.set_xlabel("frame")
        artists.append((trail, ball, label, rects, points, moved[column], params[column]))
    axes[1, 0].set_ylabel("distance moved")
    fig.tight_layout()

    def show(frame: int):
        changed = []
        for trail, ball, label, rects, points, distances, u in artists:
            trail.set_data(points[:frame, 0], points[:frame, 1])
            ball.set_data(points[frame : frame + 1, 0], points[frame : frame + 1, 1])
            label.set_text(f"frame {frame}, t = {u[frame]:.3f}")
            for j, rect in enumerate(rects):
                rect.set_height(distances[j] if j < frame else 0.0)
            changed += [trail, ball, label, *rects]
        return changed

    animation = FuncAnimation(fig, show, frames=steps + 1, interval=interval, blit=False)
    return animation_html(animation)


# --------------------------------------------------------------------------------------------
# Speed: where it vanishes, and Gaussian quadrature of it
# --------------------------------------------------------------------------------------------


def stopping_figure(curve: Any = None, entries: int = 21):
    """A curve whose speed goes to zero: the path, ``|P'(u)|`` and the table against ``s(u)``.

    Left, the path with the table's samples (default :func:`cusp_cubic`). Middle, the speed
    ``|P'(u)|`` with its minimum marked. Right, the normalized table ``G(u)`` over the accurate
    ``s(u) / L``: flat where the curve stops, but still non-decreasing, so it still inverts.
    """
    curve = cusp_cubic() if curve is None else _curve(curve)
    entries = _count(entries, "entries", 2, 5000)
    lo, hi = curve.domain
    fine = np.linspace(lo, hi, 801)
    path = _planar_points(curve, fine)
    table = arclength.ArcLengthTable(curve, entries, normalized=True)
    accurate = arclength.ArcLength(curve, tol=1e-8)
    speed = arclength.speed(curve, fine)
    slowest = int(np.argmin(speed))
    fig, (ax, mid, right) = plt.subplots(1, 3, figsize=(10, 3.2))
    ax.plot(*path.T, color=COLORS["control"], lw=4, alpha=0.5, label="P(u)")
    ax.plot(*_planar_points(curve, table.u).T, "o", color=COLORS["curve"], ms=4, label="samples")
    ax.plot(
        *path[slowest],
        "*",
        color=COLORS["highlight"],
        ms=14,
        label=f"stops at u = {fine[slowest]:.2f}",
    )
    _finish(ax, "the path", equal=True)
    mid.plot(fine, speed, color=COLORS["second"], lw=2, label="|P'(u)|")
    mid.plot(fine[slowest], speed[slowest], "*", color=COLORS["highlight"], ms=14)
    mid.set_xlabel("u")
    _finish(mid, "speed")
    _table_against_accurate(right, table, accurate, fine, "s(u) / L")
    right.set_xlabel("u")
    _finish(right, "arc length: flat where it stops")
    fig.tight_layout()
    return fig


def _integrand(f: Callable[[FloatArray], ArrayLike], u: FloatArray) -> FloatArray:
    """``f(u)``, checked: one finite value per ``u`` (a vectorized integrand)."""
    values = np.asarray(f(u), dtype=float)
    if values.shape != u.shape:
        raise ValueError(
            f"f must be vectorized: f(u) for {u.size} values of u must return {u.size} values; "
            f"got shape {values.shape}."
        )
    return require_finite(values, "f(u)")


def gauss_figure(
    f: Callable[[FloatArray], ArrayLike], a: float, b: float, n: int = 5, label: str = "f(u)"
):
    """The ``n``-point Gauss-Legendre rule on ``[a, b]``: the integrand, its nodes and weights.

    .. math:: \\int_a^b f \\approx \\frac{b - a}{2} \\sum_i w_i\\, f(u_i), \\qquad
              u_i = \\frac{b - a}{2} x_i + \\frac{a + b}{2}

    Each node ``u_i`` (a dot) has a bar as high as ``f(u_i)`` and as wide as its share
    ``(b - a) w_i / 2`` of the interval; the bars tile ``[a, b]`` in order, and their area is
    the rule's estimate.
    """
    if not callable(f):
        raise ValueError(f"f must be a callable f(u) -> values; got {type(f).__name__}.")
    a, b = as_scalar(a, "a"), as_scalar(b, "b")
    if not a < b:
        raise ValueError(f"a must be less than b; got a = {a:g}, b = {b:g}.")
    n = _count(n, "n", 1, 100)
    x, w = arclength.gauss_legendre_nodes(n)
    nodes = 0.5 * (b - a) * x + 0.5 * (a + b)
    widths = 0.5 * (b - a) * w
    heights = _integrand(f, nodes)
    fine = np.linspace(a, b, 400)
    estimate = float(np.sum(widths * heights))
    fig, ax = plt.subplots(figsize=(6, 3.4))
    # The widths add up to b - a (the weights sum to 2), so the bars tile the interval.
    lefts = a + np.concatenate([[0.0], np.cumsum(widths)[:-1]])
    ax.bar(
        lefts,
        heights,
        width=widths,
        align="edge",
        color=COLORS["curve"],
        alpha=0.25,
        edgecolor=COLORS["curve"],
        label=f"sum of w_i f(u_i) (b - a) / 2 = {estimate:.6f}",
    )
    ax.plot(fine, _integrand(f, fine), color=COLORS["second"], lw=2, label=label)
    ax.plot(nodes, heights, "o", color=COLORS["keys"], ms=6, label=f"{n} nodes")
    ax.set_xlabel("u")
    ax.set_xlim(a, b)
    _finish(ax, f"{n}-point Gauss-Legendre on [{a:g}, {b:g}]")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Adaptive Gaussian integration
# --------------------------------------------------------------------------------------------


def adaptive_figure(curve: Any = None, tol: float = 1e-6, min_depth: int = 0):
    """The intervals adaptive Gaussian integration accepts, on the speed and on the path.

    Left, the speed ``|P'(u)|`` with the edges of the accepted intervals (default curve:
    :func:`cusp_cubic`, whose kinked speed draws the subdivision toward its stop). Right, the
    path with the points at those edges. The title gives the evaluations and the error.
    """
    curve = cusp_cubic() if curve is None else _curve(curve)
    tol = as_scalar(tol, "tol")
    if not tol > 0:
        raise ValueError(f"tol must be a positive relative tolerance such as 1e-6; got {tol:g}.")
    lo, hi = curve.domain
    speed = lambda u: arclength.speed(curve, u)  # noqa: E731
    result = arclength.adaptive_gauss(
        speed, lo, hi, tol=tol, min_depth=_count(min_depth, "min_depth", 0, 8)
    )
    exact = arclength.arc_length(curve, tol=1e-14)
    fine = np.linspace(lo, hi, 801)
    edges = result.intervals
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(9.5, 3.4), gridspec_kw={"width_ratios": [1.5, 1]}
    )
    left.plot(fine, speed(fine), color=COLORS["second"], lw=2, label="|P'(u)|")
    left.vlines(
        edges,
        0,
        speed(fine).max(),
        color=COLORS["curve"],
        lw=0.8,
        alpha=0.7,
        label=f"{edges.size - 1} intervals",
    )
    left.set_xlabel("u")
    error = abs(result.value - exact) / exact
    _finish(left, f"tol {tol:.0e}: {result.evaluations} evaluations, error {error:.1e}")
    right.plot(*_planar_points(curve, fine).T, color=COLORS["control"], lw=3, alpha=0.6)
    right.plot(
        *_planar_points(curve, edges).T, "o", color=COLORS["curve"], ms=4, label="interval edges"
    )
    _finish(right, "where the intervals fall on the path", equal=True)
    fig.tight_layout()
    return fig


def tolerance_explorer(curve: Any = None):
    """Adaptive Gaussian integration with sliders: ``log10 tol`` and ``min depth``.

    ``log10 tol`` sets the tolerance ``10**value``; ``min depth`` starts from ``2**depth``
    equal pieces (the lecture's "one extra subdivision can help"). See :func:`adaptive_figure`.
    """
    curve = cusp_cubic() if curve is None else _curve(curve)
    _planar_points(curve, np.array([curve.domain[0]]))
    lo, hi = curve.domain
    speed = lambda u: arclength.speed(curve, u)  # noqa: E731
    exact = arclength.arc_length(curve, tol=1e-14)
    fine = np.linspace(lo, hi, 801)
    speeds = speed(fine)
    top = float(speeds.max())
    path = _planar_points(curve, fine)

    def setup(fig):
        left, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.5, 1]})
        left.plot(fine, speeds, color=COLORS["second"], lw=2, label="|P'(u)|")
        edges = left.vlines(
            [lo, hi], 0, top, color=COLORS["curve"], lw=0.8, alpha=0.7, label="intervals"
        )
        left.set_xlabel("u")
        left.set_xlim(lo - 0.02 * (hi - lo), hi + 0.02 * (hi - lo))
        left.set_ylim(-0.02 * top, 1.05 * top)
        _finish(left, "adaptive Gauss")
        count = left.get_legend().get_texts()[1]
        right.plot(*path.T, color=COLORS["control"], lw=3, alpha=0.6)
        (dots,) = right.plot([], [], "o", color=COLORS["curve"], ms=4, label="interval edges")
        _path_box(right, path)
        _finish(right, "where the intervals fall on the path")
        fig.tight_layout()

        def update(exponent: float, depth: int) -> None:
            tol = 10.0**exponent
            result = arclength.adaptive_gauss(speed, lo, hi, tol=tol, min_depth=depth)
            at = result.intervals
            edges.set_segments(
                np.stack(
                    [np.column_stack([at, 0 * at]), np.column_stack([at, 0 * at + top])], axis=1
                )
            )
            count.set_text(f"{at.size - 1} intervals")
            error = abs(result.value - exact) / exact
            left.set_title(
                f"tol {tol:.0e}: {result.evaluations} evaluations, error {error:.1e}", fontsize=10
            )
            dots.set_data(*_planar_points(curve, at).T)

        return update

    return explorer(
        setup,
        (9.5, 3.4),
        exponent=float_slider(-3.0, -12.0, -1.0, 1.0, "log10 tol"),
        depth=int_slider(0, 0, 4, description="min depth"),
    )


def convergence_figure(named_curves: dict[str, Any] | None = None):
    """Error against evaluations of the curve for the table, fixed Gauss and adaptive Gauss.

    One log-log axes per curve (default: the lecture's cubic and the cusp), the three methods
    of :func:`convergence` on each.
    """
    if named_curves is None:
        named_curves = {"the lecture's cubic": lecture_cubic(), "the cusp": cusp_cubic()}
    if not isinstance(named_curves, dict) or not named_curves:
        raise ValueError("named_curves must be a non-empty dict {title: curve}.")
    fig, axes = plt.subplots(
        1, len(named_curves), figsize=(4.6 * len(named_curves), 3.6), squeeze=False
    )
    styles = {
        "table": ("o-", COLORS["curve"]),
        "fixed Gauss": ("s-", COLORS["second"]),
        "adaptive Gauss": ("^-", COLORS["third"]),
    }
    for ax, (title, curve) in zip(axes[0], named_curves.items(), strict=True):
        for method, (evaluations, errors) in convergence(curve).items():
            marker, color = styles[method]
            ax.loglog(evaluations, errors, marker, color=color, ms=4, lw=1.3, label=method)
        ax.set_xlabel("evaluations of P or P'")
        ax.set_ylim(1e-17, 2)
        _finish(ax, title)
    axes[0, 0].set_ylabel("relative error of the length")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Finding u for a given s
# --------------------------------------------------------------------------------------------


def inverse_explorer(curve: Any = None):
    """``u`` for a given ``s`` with sliders: ``s / L`` (the distance asked for) and ``entries``.

    Left, the accurate ``s(u)``: a table of ``entries`` entries gives the first guess ``u_0``
    (square), plain Newton-Raphson steps from it follow the tangent lines of ``s(u)`` (slope
    ``|P'(u)|``) down to the root. Right, the path with the guess and the answer.
    """
    curve = _curve(curve)
    arc = arclength.ArcLength(curve, tol=1e-10)
    lo, hi = curve.domain
    fine = np.linspace(lo, hi, 400)
    s_fine = arc.arc_length(fine)
    path = _planar_points(curve, fine)

    def setup(fig):
        ax, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.2, 1]})
        ax.plot(fine, s_fine, color=COLORS["control"], lw=3, alpha=0.6, label="s(u)")
        wanted = ax.axhline(0.0, color=COLORS["third"], lw=1, ls="--", label="s")
        (steps,) = ax.plot([], [], "-", color=COLORS["second"], lw=1.2, label="Newton steps")
        (first,) = ax.plot([], [], "s", color=COLORS["curve"], ms=8, label="table guess")
        (root,) = ax.plot([], [], "*", color=COLORS["highlight"], ms=13, label="u")
        ax.set_xlabel("u")
        ax.set_xlim(lo, hi)
        ax.set_ylim(-0.04 * arc.length, 1.04 * arc.length)
        _finish(ax, "table, then Newton")
        texts = ax.get_legend().get_texts()  # s(u), s, Newton steps, guess, answer
        right.plot(*path.T, color=COLORS["control"], lw=3, alpha=0.6)
        (guess_at,) = right.plot([], [], "s", color=COLORS["curve"], ms=8, label="P(u0)")
        (answer_at,) = right.plot([], [], "*", color=COLORS["highlight"], ms=13, label="P(u(s))")
        _path_box(right, path)
        _finish(right, "on the path")
        fig.tight_layout()

        def update(fraction: float, entries: int) -> None:
            target = fraction * arc.length
            guess = arclength.ArcLengthTable(curve, entries, normalized=True).parameter(fraction)
            iterates = newton_iterates(arc, target, guess, steps=4)
            answer = arc.parameter(target)
            wanted.set_ydata([target, target])
            texts[1].set_text(f"s = {target:.3f}")
            heights = np.column_stack([arc.arc_length(iterates), np.full(iterates.size, target)])
            steps.set_data(np.repeat(iterates, 2)[1:], heights.ravel()[:-1])
            first.set_data([iterates[0]], [arc.arc_length(iterates[0])])
            texts[3].set_text(f"table guess u0 = {guess:.4f}")
            root.set_data([answer], [target])
            texts[4].set_text(f"u = {answer:.6f}")
            ax.set_title(
                f"{entries}-entry table, then Newton: |u0 - u| = {abs(guess - answer):.1e}",
                fontsize=10,
            )
            guess_at.set_data(*_planar_points(curve, np.array([guess])).T)
            answer_at.set_data(*_planar_points(curve, np.array([answer])).T)

        return update

    return explorer(
        setup,
        (9.0, 3.6),
        fraction=float_slider(0.5, 0.0, 1.0, 0.01, "s / L"),
        entries=int_slider(2, 2, 41, description="entries"),
    )


def _autoscaled(values: FloatArray, heights: FloatArray) -> tuple[float, float]:
    """The vertical limits matplotlib's autoscaling gives the integrand's ``values`` and bars
    of ``heights`` standing on 0: the data's span grown by 5 % at each end, except at 0, where
    the bars' bottoms stop the margin (their sticky edge)."""
    low = min(0.0, float(values.min()), float(heights.min()))
    high = max(0.0, float(values.max()), float(heights.max()))
    margin = 0.05 * (high - low)
    return (low - margin if low < 0 else 0.0), (high + margin if high > 0 else 0.0)


#: The most nodes on the slider of :func:`gauss_explorer`.
GAUSS_MAX_NODES = 12


def gauss_explorer(
    f: Callable[[FloatArray], ArrayLike] | None = None,
    a: float = 0.0,
    b: float = 1.0,
    nodes: int = 5,
    label: str = "|P'(u)|",
):
    """The picture of :func:`gauss_figure` with a slider ``nodes`` (1 to 12) for ``n``.

    .. math:: \\int_a^b f \\approx \\frac{b - a}{2} \\sum_i w_i\\, f(u_i), \\qquad
              u_i = \\frac{b - a}{2} x_i + \\frac{a + b}{2}

    ``f`` defaults to the speed ``|P'(u)|`` of :func:`lecture_cubic`. Twelve bars are built
    once; ``n`` nodes give the first ``n`` their place, width ``(b - a) w_i / 2`` and height
    ``f(u_i)`` and hide the rest (at no width in the corner ``(a, 0)``, where the legend never
    goes). The vertical limits are the ones autoscaling gives what is shown, as in the figure
    (:func:`_autoscaled`).
    """
    if f is None:
        cubic = lecture_cubic()
        f = lambda u: arclength.speed(cubic, u)  # noqa: E731
    if not callable(f):
        raise ValueError(f"f must be a callable f(u) -> values; got {type(f).__name__}.")
    a, b = as_scalar(a, "a"), as_scalar(b, "b")
    if not a < b:
        raise ValueError(f"a must be less than b; got a = {a:g}, b = {b:g}.")
    nodes = _count(nodes, "nodes", 1, GAUSS_MAX_NODES)
    fine = np.linspace(a, b, 400)
    values = _integrand(f, fine)

    def setup(fig):
        ax = fig.subplots()
        hidden = np.zeros(GAUSS_MAX_NODES)
        bars = ax.bar(
            hidden + a,
            hidden,
            width=hidden,
            align="edge",
            color=COLORS["curve"],
            alpha=0.25,
            edgecolor=COLORS["curve"],
            label="estimate",
        )
        ax.plot(fine, values, color=COLORS["second"], lw=2, label=label)
        (dots,) = ax.plot([], [], "o", color=COLORS["keys"], ms=6, label="nodes")
        ax.set_xlabel("u")
        ax.set_xlim(a, b)
        _finish(ax, "")
        _, count_text, estimate_text = ax.get_legend().get_texts()

        def update(nodes: int) -> None:
            x, w = arclength.gauss_legendre_nodes(nodes)
            at = 0.5 * (b - a) * x + 0.5 * (a + b)
            widths = 0.5 * (b - a) * w
            heights = _integrand(f, at)
            # The widths add up to b - a (the weights sum to 2), so the bars tile the interval.
            lefts = a + np.concatenate([[0.0], np.cumsum(widths)[:-1]])
            for i, bar in enumerate(bars):
                shown = i < nodes
                bar.set_visible(shown)
                bar.set_x(lefts[i] if shown else a)
                bar.set_width(widths[i] if shown else 0.0)
                bar.set_height(heights[i] if shown else 0.0)
            dots.set_data(at, heights)
            estimate = float(np.sum(widths * heights))
            estimate_text.set_text(f"sum of w_i f(u_i) (b - a) / 2 = {estimate:.6f}")
            count_text.set_text(f"{nodes} nodes")
            ax.set_title(f"{nodes}-point Gauss-Legendre on [{a:g}, {b:g}]", fontsize=10)
            limits = _autoscaled(values, heights)
            if limits[0] == limits[1]:  # an integrand of zero: matplotlib widens it
                ax.relim(visible_only=True)
                ax.autoscale_view(scalex=False)
            elif limits != ax.get_ylim():  # setting them marks the axis changed
                ax.set_ylim(*limits)

        update(nodes)  # the layout is made for the first picture's title and ticks
        fig.tight_layout()
        return update

    return explorer(
        setup, (6.0, 3.4), nodes=int_slider(nodes, 1, GAUSS_MAX_NODES, description="nodes")
    )
