"""Pictures of Lesson 5, *Easing*: distance-time functions and the motion they give a curve.

A distance-time function ``s(t)`` (:mod:`motionlib.easing`) says which fraction of a path's
length an object has covered at time ``t``, both normalized to ``[0, 1]``. Composed with the
arc-length inverse of Lesson 2 (:class:`motionlib.arclength.ArcLength`) it places the object:

.. math:: \\text{position}(t) = P\\big(u(L\\, s(t))\\big), \\qquad L = \\text{the path's length}.

Static figures return the :class:`matplotlib.figure.Figure` they draw; explorers return the
panel made by :func:`motionlib.viz.explorer` (in JupyterLab a live canvas whose artists a slider
updates in place; elsewhere an ``ipywidgets.interactive`` panel; their first slider always
changes the picture); animations return JavaScript HTML from
:func:`motionlib.viz.animation_html`. The mathematics lives in :mod:`motionlib.easing` and
:mod:`motionlib.arclength`; this module only draws it.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation
from numpy.typing import ArrayLike

from .. import curves, easing
from .._validate import (
    FloatArray,
    as_float_array,
    as_parameter,
    as_points,
    as_scalar,
    require_finite,
)
from ..arclength import ArcLength
from ..curves.base import is_curve
from ._common import COLORS, animation_html, float_slider
from ._explorer import explorer

#: The path of the ease-in/ease-out animation: a planar Catmull-Rom curve.
PATH_KEYS = np.array([[0.0, 0.0], [1.5, 1.6], [3.5, 1.2], [4.6, -0.4], [6.5, 0.2], [7.5, 1.8]])

#: Positions A, B, C, D of the position-time example: B and C lie close together on the path.
POSITION_KEYS = np.array([[0.0, 0.0], [3.0, 3.0], [3.3, 3.2], [6.0, 3.0]])

#: Frames at which the object must be at A, B, C, D (the book's example, Parent 3.2.5).
POSITION_FRAMES = np.array([0.0, 10.0, 35.0, 60.0])

#: Velocity keys of the "general distance-time function" example: (time, drawn velocity).
VELOCITY_TIMES = np.array([0.0, 0.2, 0.5, 0.8, 1.0])
VELOCITY_KEYS = np.array([0.0, 1.0, 1.0, 2.0, 0.0])

#: Line colours of several eases drawn together, in order.
PALETTE = (COLORS["curve"], COLORS["second"], COLORS["third"], COLORS["highlight"], "#7b4ea3")

_SAMPLES = 401


# --------------------------------------------------------------------------------------------
# Checking and sampling
# --------------------------------------------------------------------------------------------


def _count(value: Any, name: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer; got {value!r}.")
    if not low <= value <= high:
        raise ValueError(f"{name} must be between {low} and {high}; got {value}.")
    return int(value)


def _eases(eases: Any) -> dict[str, Any]:
    if not isinstance(eases, Mapping) or not eases:
        raise ValueError("eases must be a non-empty dict from a name to a distance-time function.")
    for name, ease in eases.items():
        if not callable(ease):
            raise ValueError(
                f"eases[{name!r}] must be callable as s(t) with t in [0, 1]; got {ease!r}."
            )
    return dict(eases)


def _sampled(values: Any, name: str, count: int) -> FloatArray:
    array = as_float_array(values, name)
    if array.shape != (count,):
        raise ValueError(
            f"{name} must give one value per time ({count} for an array of {count} times); "
            f"got shape {array.shape}."
        )
    return require_finite(array, name)


def profile(ease: Any, t: ArrayLike, name: str = "ease") -> tuple[FloatArray, ...]:
    """Distance, velocity and acceleration of a distance-time function at the times ``t``.

    ``ease(t)`` gives the distance. The velocity and acceleration come from
    ``ease.velocity`` and ``ease.acceleration`` when the object has them (every class of
    :mod:`motionlib.easing` does); otherwise from second-order differences of the samples
    (:func:`numpy.gradient`), which is how a plain function such as the slide's parabolic
    code is drawn (then ``t`` should be sorted and fine).

    Parameters
    ----------
    ease : a vectorized function of ``t``, optionally with ``velocity`` and ``acceleration``.
    t : ``(n,)`` times in ``[0, 1]``, ``n >= 3``.
    name : how error messages call ``ease``.

    Returns
    -------
    Three ``(n,)`` arrays: distance, velocity, acceleration.
    """
    t, _ = as_parameter(t, "t", (0.0, 1.0))
    if t.size < 3:
        raise ValueError(f"t must hold at least 3 times to differentiate; got {t.size}.")
    distance = _sampled(ease(t), f"{name}(t)", t.size)
    if callable(getattr(ease, "velocity", None)):
        velocity = _sampled(ease.velocity(t), f"{name}.velocity(t)", t.size)
    else:
        velocity = np.gradient(distance, t, edge_order=2)
    if callable(getattr(ease, "acceleration", None)):
        acceleration = _sampled(ease.acceleration(t), f"{name}.acceleration(t)", t.size)
    else:
        acceleration = np.gradient(velocity, t, edge_order=2)
    return distance, velocity, acceleration


def _planar_curve(curve: Any) -> Any:
    if not is_curve(curve):
        raise ValueError(
            "curve must be a curve: callable as curve(u), with derivative(u, order) and domain."
        )
    probe = np.atleast_2d(curve(np.array(curve.domain, dtype=float)))
    if probe.shape[1] != 2:
        raise ValueError(f"curve must have 2-D points; got points of dimension {probe.shape[1]}.")
    return curve


def _ease_or_linear(ease: Any) -> Any:
    if ease is None:
        return easing.Linear()
    if not callable(ease):
        raise ValueError(f"ease must be a distance-time function s(t) or None; got {ease!r}.")
    return ease


# --------------------------------------------------------------------------------------------
# Distance-time, velocity-time and acceleration-time plots
# --------------------------------------------------------------------------------------------


#: The panels :func:`profile_figure` can draw, and their titles.
PANELS = {
    "distance": "distance s(t)",
    "velocity": "velocity ds/dt",
    "acceleration": "acceleration d²s/dt²",
}


def profile_figure(
    eases: Mapping[str, Any],
    panels: Sequence[str] = ("distance", "velocity"),
    marks: ArrayLike = (),
    title: str | None = None,
    reference: bool = True,
):
    """Distance-time, velocity-time and acceleration-time plots of several eases.

    Parameters
    ----------
    eases : mapping from a name to a distance-time function ``s(t)`` (an :class:`Easing`, or
        any vectorized function of ``t`` in ``[0, 1]``; see :func:`profile`).
    panels : which plots, in order, from :data:`PANELS`: ``"distance"``, ``"velocity"``
        (``ds/dt``), ``"acceleration"`` (``d^2 s / dt^2``).
    marks : times drawn as dotted vertical lines in every axes (``k1, k2`` or ``t1, t2``).
    title : the figure's title.
    reference : draw constant speed (``s = t``, ``v = 1``, ``a = 0``) dashed grey.

    Returns
    -------
    Figure with one axes per panel; each has one line per ease, then the reference line (if
    any), then one vertical line per mark.
    """
    eases = _eases(eases)
    if isinstance(panels, str) or not panels or any(p not in PANELS for p in panels):
        raise ValueError(
            f"panels must be a non-empty list of {', '.join(map(repr, PANELS))}; got {panels!r}."
        )
    marks = as_float_array(marks, "marks").ravel()
    require_finite(marks, "marks")
    fig = plt.figure(figsize=_profile_size(panels))
    _profile_artists(fig, eases, panels, marks, title, reference)
    fig.tight_layout()
    return fig


def _profile_size(panels: Sequence[str]) -> tuple[float, float]:
    return (3.4 * len(panels) + 0.6, 3.0)


def _profile_artists(
    fig,
    eases: Mapping[str, Any],
    panels: Sequence[str],
    marks: ArrayLike,
    title: str | None,
    reference: bool,
) -> Callable[..., None]:
    """Draw :func:`profile_figure` into ``fig``; returns ``update(eases, marks, title)``, which
    gives the same lines (one per ease, in order), marks and title new data."""
    t = np.linspace(0.0, 1.0, _SAMPLES)
    constant = {"distance": t, "velocity": np.ones_like(t), "acceleration": np.zeros_like(t)}
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    lines, verticals = [], []
    for ax, panel in zip(axes, panels, strict=True):
        lines.append(
            [
                ax.plot(t, t, color=color, lw=2, label=name)[0]
                for name, color in zip(eases, PALETTE * len(eases), strict=False)
            ]
        )
        if reference:
            ax.plot(t, constant[panel], "--", color=COLORS["control"], lw=1, label="constant speed")
        verticals.append(
            [ax.axvline(mark, color=COLORS["control"], ls=":", lw=1) for mark in marks]
        )
        ax.set_xlabel("time t")
        ax.set_title(PANELS[panel], fontsize=10)
        ax.set_xlim(0, 1)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="upper left", framealpha=0.8)
    heading = fig.suptitle(title, fontsize=11) if title else None

    def update(eases: Mapping[str, Any], marks: ArrayLike = (), title: str | None = None):
        rows = [profile(ease, t, f"eases[{name!r}]") for name, ease in eases.items()]
        for panel, row, shown in zip(panels, lines, verticals, strict=True):
            k = list(PANELS).index(panel)
            for line, values in zip(row, rows, strict=True):
                line.set_ydata(values[k])
            for line, mark in zip(shown, marks, strict=True):
                line.set_xdata([mark, mark])
        if heading is not None and title is not None:
            heading.set_text(title)

    update(eases, marks, title)
    for ax in axes:  # limits from the first data (the lines were added with placeholders)
        ax.relim()
        ax.autoscale_view()
    return update


def _nice_bound(value: float) -> float:
    """The smallest of 1, 2 and 5 times a power of ten that is at least ``value``.

    A bound of axis limits that moves in steps of about half a decade as ``value`` grows or
    shrinks, so that nearby values share limits (and tick labels). 1 for ``value <= 0``.
    """
    if not np.isfinite(value):
        raise ValueError(f"an axis bound needs a finite value; got {value!r}.")
    if value <= 0:
        return 1.0
    power = 10.0 ** np.floor(np.log10(value))
    for mantissa in (1.0, 2.0, 5.0):
        # slack for rounding: 2.0000000000000004 gives 2, not 5
        if value <= mantissa * power * (1 + 1e-12):
            return float(mantissa * power)
    return float(10 * power)


def _two_times_explorer(
    make: Callable[[float, float], Any],
    names: tuple[str, str],
    values: tuple[float, float],
    label: str,
    speed: tuple[str, Callable[[Any], float]],
):
    """An explorer of an ease made by ``make(first, second)`` from two times, first <= second.

    Draws distance, velocity and acceleration with the two times marked and the constant speed
    (``speed``: its name and how to get it from the ease) drawn on the velocity plot. The limits
    of distance and velocity stay fixed, so that every slider change shows. The acceleration
    grows without bound as a ramp gets shorter, so its limits follow it, in steps: they are
    symmetric about zero (speeding up and slowing down compare at a glance) at the first 1, 2
    or 5 times a power of ten above its largest magnitude (:func:`_nice_bound`). Most slider
    steps leave them, and the tick labels, where they were. A first time above the second is
    drawn with the second raised to it.
    """
    make(*values)  # bad defaults fail here, not in a slider callback
    speed_name, speed_of = speed
    panels = ("distance", "velocity", "acceleration")

    def setup(fig):
        ease = make(*values)
        redraw = _profile_artists(fig, {label: ease}, panels, values, " ", True)
        distance, velocity, acceleration = fig.axes
        cruise = velocity.axhline(0.0, color=COLORS["highlight"], lw=1, ls="-.")
        note = velocity.text(0.03, 0.0, "", va="bottom", fontsize=8)
        velocity.set_ylim(-0.05, 2.3)
        distance.set_ylim(-0.05, 1.05)
        fig.tight_layout()

        def update(**times: float) -> None:
            first = times[names[0]]
            second = max(first, times[names[1]])
            ease = make(first, second)
            level = speed_of(ease)
            redraw(
                {label: ease},
                (first, second),
                f"{label}, {names[0]} = {first:.2f}, {names[1]} = {second:.2f}: "
                f"{speed_name} = {level:.3f}",
            )
            cruise.set_ydata([level, level])
            note.set_y(level + 0.05)
            note.set_text(f"{speed_name} = {level:.3f}")
            acceleration.relim()
            bound = _nice_bound(1.1 * np.max(np.abs(acceleration.dataLim.intervaly)))
            if (-bound, bound) != acceleration.get_ylim():
                # setting the same limits again would still mark the axis changed, and a
                # blit would then paint it and its tick labels anew in every step
                acceleration.set_ylim(-bound, bound)

        return update

    sliders = {
        name: float_slider(value, 0.0, 1.0, 0.05, name)
        for name, value in zip(names, values, strict=True)
    }
    return explorer(setup, _profile_size(panels), **sliders)


def cubic_explorer(v0: float = 0.5, v1: float = 0.5):
    r"""Sliders for the end velocities of the single cubic ease ``s(t)``.

    .. math:: s(t) = (v_0 + v_1 - 2)\,t^3 + (3 - 2 v_0 - v_1)\,t^2 + v_0\,t

    While ``v0`` and ``v1`` stay within ``[0, 3]`` the cubic never turns back and
    :class:`motionlib.easing.Cubic` accepts it; beyond that it may back up, and the picture then
    draws the polynomial itself with "BACKS UP" in its title. The velocity axis shows -0.1 to
    2.1 (every velocity while ``v0, v1 <= 2``) and grows only for a velocity outside that.
    """
    sliders = {
        "v0": float_slider(as_scalar(v0, "v0"), 0.0, 4.0, 0.1, "v0"),
        "v1": float_slider(as_scalar(v1, "v1"), 0.0, 4.0, 0.1, "v1"),
    }

    def cubic(v0: float, v1: float) -> tuple[Callable[[FloatArray], Any], str]:
        try:
            return easing.Cubic(v0, v1), "monotonic"
        except ValueError:

            def ease(t):  # the polynomial itself, which backs up
                return (v0 + v1 - 2) * t**3 + (3 - 2 * v0 - v1) * t**2 + v0 * t

            return ease, "BACKS UP"

    def setup(fig):
        first, _ = cubic(sliders["v0"].value, sliders["v1"].value)
        redraw = _profile_artists(fig, {"cubic": first}, ("distance", "velocity"), (), " ", True)
        distance, velocity = fig.axes
        distance.set_ylim(-0.3, 1.3)
        velocity.set_ylim(-0.1, 2.1)
        fig.tight_layout()

        def update(v0: float, v1: float) -> None:
            ease, verdict = cubic(v0, v1)
            redraw({"cubic": ease}, (), f"v0 = {v0:.1f}, v1 = {v1:.1f}: {verdict}")
            values = velocity.lines[0].get_ydata()
            low, high = min(-0.1, values.min() - 0.1), max(2.1, values.max() + 0.1)
            if (low, high) != velocity.get_ylim():
                velocity.set_ylim(low, high)  # only a velocity outside -0.1 .. 2.1 moves it

        return update

    return explorer(setup, _profile_size(("distance", "velocity")), **sliders)


def sinusoidal_pieces_explorer(k1: float = 0.2, k2: float = 0.7):
    """Sinusoidal pieces with sliders for ``k1`` (end of the ease-in) and ``k2`` (start of the
    ease-out): distance, velocity and acceleration against time.

    The velocity rises along a quarter sine wave to the constant speed ``1 / f``, with the
    normalizer ``f = k1 2/pi + k2 - k1 + (1 - k2) 2/pi`` (Parent 3.2.2), and falls along a
    quarter cosine wave after ``k2``. A ``k1`` above ``k2`` is drawn with ``k2 = k1``.
    """
    return _two_times_explorer(
        easing.SinusoidalPieces,
        ("k1", "k2"),
        (k1, k2),
        "sinusoidal pieces",
        ("1/f", lambda e: 1 / e.f),
    )


def constant_acceleration_explorer(t1: float = 0.4, t2: float = 0.7):
    """The parabolic ease with sliders for ``t1`` (end of the acceleration) and ``t2`` (start
    of the deceleration): distance, velocity and acceleration against time.

    The velocity ramps up to ``v0 = 2 / (1 + t2 - t1)``, stays there and ramps down to 0
    (Parent 3.2.3); the acceleration is ``v0 / t1``, 0, ``-v0 / (1 - t2)``. A ``t1`` above
    ``t2`` is drawn with ``t2 = t1``.
    """
    return _two_times_explorer(
        easing.ConstantAcceleration,
        ("t1", "t2"),
        (t1, t2),
        "parabolic ease",
        ("v0", lambda e: e.v0),
    )


def standard_eases(
    k1: float = 0.3, k2: float = 0.7, t1: float = 0.3, t2: float = 0.7
) -> dict[str, easing.Easing]:
    """The lesson's eases by name: linear, sine, sinusoidal pieces, parabolic and cubic."""
    return {
        "linear": easing.Linear(),
        "sine": easing.Sine(),
        "sinusoidal pieces": easing.SinusoidalPieces(k1, k2),
        "constant acceleration": easing.ConstantAcceleration(t1, t2),
        "cubic 3t² - 2t³": easing.Cubic(0.0, 0.0),
    }


def ease_explorer(k1: float = 0.3, k2: float = 0.7, t1: float = 0.3, t2: float = 0.7):
    """Every ease at once: distance-time and velocity-time plots, sliders ``k1, k2; t1, t2``.

    ``k1, k2`` set the sinusoidal pieces, ``t1, t2`` the parabolic ease; sine and cubic have
    no parameters. A first value above the second is drawn with the second raised to it. The
    velocity axis holds the fastest of them, the triangular parabolic ease (``v0 = 2``).
    """
    standard_eases(k1, k2, t1, t2)
    panels = ("distance", "velocity")

    def setup(fig):
        redraw = _profile_artists(
            fig, standard_eases(k1, k2, t1, t2), panels, (), "five distance-time functions", False
        )
        fig.axes[0].set_ylim(-0.05, 1.05)
        fig.axes[1].set_ylim(-0.1, 2.15)
        fig.tight_layout()

        def update(k1: float, k2: float, t1: float, t2: float) -> None:
            redraw(standard_eases(k1, max(k1, k2), t1, max(t1, t2)))

        return update

    return explorer(
        setup,
        _profile_size(panels),
        k1=float_slider(k1, 0.0, 1.0, 0.05, "k1"),
        k2=float_slider(k2, 0.0, 1.0, 0.05, "k2"),
        t1=float_slider(t1, 0.0, 1.0, 0.05, "t1"),
        t2=float_slider(t2, 0.0, 1.0, 0.05, "t2"),
    )


# --------------------------------------------------------------------------------------------
# The rules for s(t)
# --------------------------------------------------------------------------------------------


def _backs_up(t: FloatArray) -> FloatArray:
    """A cubic with end speeds 4 and 4: ``s(0) = 0``, ``s(1) = 1``, but it goes backwards."""
    return np.polyval([6.0, -9.0, 4.0, 0.0], t)


def _jumps(t: FloatArray) -> FloatArray:
    """Constant speed 0.6 with a jump of 0.4 at ``t = 1/2``."""
    return 0.6 * t + np.where(t >= 0.5, 0.4, 0.0)


#: The three functions of :func:`rules_figure`: (title, s(t), time of a jump or None).
RULE_EXAMPLES: tuple[tuple[str, Callable[[FloatArray], FloatArray], float | None], ...] = (
    ("monotonic and continuous", easing.ConstantAcceleration(0.3, 0.7), None),
    ("not monotonic: it backs up", _backs_up, None),
    ("not continuous: it jumps", _jumps, 0.5),
)


def rules_figure(steps: int = 10):
    """Three distance-time functions: one obeys the rules, one backs up, one jumps.

    Top row: ``s(t)`` with the ``steps + 1`` sample times marked. Bottom row: the object's
    position along a straight track of length 1 at those times (time runs upward), so that
    going backwards and jumping are seen as a motion.

    Returns
    -------
    Figure with 6 axes (2 rows of 3).
    """
    steps = _count(steps, "steps", 2, 40)
    t = np.linspace(0.0, 1.0, _SAMPLES)
    times = np.linspace(0.0, 1.0, steps + 1)
    fig, axes = plt.subplots(2, 3, figsize=(10, 4.6), gridspec_kw={"height_ratios": [3, 2]})
    for column, (title, s, jump) in enumerate(RULE_EXAMPLES):
        top, bottom = axes[0, column], axes[1, column]
        pieces = [t] if jump is None else [t[t < jump], t[t >= jump]]  # no line across a jump
        for piece in pieces:
            top.plot(piece, s(piece), color=COLORS["curve"], lw=2)
        top.plot(times, s(times), "o", color=COLORS["highlight"], ms=4)
        top.set_title(title, fontsize=10)
        top.set_xlabel("time t")
        top.set_ylim(-0.1, 1.15)
        top.grid(alpha=0.3)
        bottom.plot([0, 1], [0, 0], color=COLORS["control"], lw=3)
        bottom.scatter(s(times), times, c=times, cmap="viridis", s=22, zorder=3)
        bottom.set_xlim(-0.1, 1.1)
        bottom.set_xlabel("position along the track")
        bottom.set_yticks([0, 1])
        bottom.grid(alpha=0.3)
    axes[0, 0].set_ylabel("distance s(t)")
    axes[1, 0].set_ylabel("time")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# Ease-in/ease-out along a curve
# --------------------------------------------------------------------------------------------


def eased_positions(curve: Any, ease: Any, t: ArrayLike, arc: ArcLength | None = None):
    """``P(u(L s(t)))``: where an object moved along ``curve`` with distance-time ``ease`` is.

    The distance ``L s(t)`` (``L`` the curve's length) becomes a parameter ``u`` through the
    arc-length inverse of Lesson 2, and the point is the curve at ``u``.

    Parameters
    ----------
    curve : any curve.
    ease : a distance-time function (``None``: constant speed).
    t : times in ``[0, 1]`` (a number or an array).
    arc : an :class:`ArcLength` of ``curve`` to reuse.

    Returns
    -------
    ``(d,)`` for a number ``t``, ``(n, d)`` positions for an array.
    """
    ease = _ease_or_linear(ease)
    times, scalar = as_parameter(t, "t", (0.0, 1.0))
    arc = ArcLength(curve) if arc is None else arc
    s = _sampled(ease(times), "ease(t)", times.size)
    outside = (s < -1e-12) | (s > 1 + 1e-12)
    if outside.any():
        k = int(np.argmax(outside))
        raise ValueError(
            f"ease(t) must give distances in [0, 1] (normalized); got {s[k]:g} at t = {times[k]:g}."
        )
    s = np.clip(s, 0.0, 1.0)  # rounding only
    points = np.atleast_2d(curve(arc.parameter(arc.length * s)))
    return points[0] if scalar else points


def eased_ball_animation(
    curve: Any | None = None, ease: Any = None, frames: int = 25, interval: int = 120
):
    """A ball moved along a curve by a distance-time function, beside its ``s(t)`` plot.

    Frame ``k`` is time ``t_k = k / (frames - 1)``: the red ball is at ``P(u(L s(t_k)))``,
    its earlier positions stay as a trail (close together where it is slow), and a pale ball
    ("steady") moves at constant speed for comparison. The right panel shows ``s(t)`` with the current
    time marked.

    Parameters
    ----------
    curve : a planar curve (default: Catmull-Rom through :data:`PATH_KEYS`).
    ease : the distance-time function (default: the lecture's parabolic ease,
        ``ConstantAcceleration(0.4, 0.7)``).
    frames : number of frames, 2 to 60.
    interval : milliseconds between frames.

    Returns
    -------
    IPython HTML with ``frames`` frames.
    """
    curve = _planar_curve(curves.CatmullRom(PATH_KEYS) if curve is None else curve)
    ease = easing.ConstantAcceleration(0.4, 0.7) if ease is None else _ease_or_linear(ease)
    frames = _count(frames, "frames", 2, 60)
    interval = as_scalar(interval, "interval", 1.0)
    arc = ArcLength(curve)
    times = np.linspace(0.0, 1.0, frames)
    balls = eased_positions(curve, ease, times, arc)
    steady = eased_positions(curve, None, times, arc)
    path = np.atleast_2d(curve(np.linspace(*curve.domain, 400)))
    t = np.linspace(0.0, 1.0, _SAMPLES)
    fig, (ax, plot) = plt.subplots(
        1, 2, figsize=(7.5, 2.7), dpi=72, gridspec_kw={"width_ratios": [1.7, 1]}
    )
    ax.plot(*path.T, color=COLORS["control"], lw=1.5)
    (trail,) = ax.plot([], [], "o", color=COLORS["highlight"], ms=3, alpha=0.5)
    (ghost,) = ax.plot([], [], "o", color=COLORS["curve"], ms=10, alpha=0.35, label="steady")
    (ball,) = ax.plot([], [], "o", color=COLORS["highlight"], ms=12, label="eased")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_xticks([])
    ax.set_yticks([])
    plot.plot(t, _sampled(ease(t), "ease(t)", t.size), color=COLORS["highlight"], lw=2)
    plot.plot(t, t, "--", color=COLORS["curve"], lw=1, alpha=0.6)
    (marker,) = plot.plot([], [], "o", color=COLORS["highlight"], ms=8)
    clock = plot.axvline(0.0, color=COLORS["control"], lw=1)
    plot.set_xticks([0.0, 0.5, 1.0])
    plot.set_yticks([0.0, 0.5, 1.0])
    plot.set_xlabel("time t")
    plot.set_ylabel("distance s(t)")
    plot.set_title("t = 0.00, s = 0.00", fontsize=10)  # room for the title tight_layout keeps
    plot.grid(alpha=0.3)
    fig.tight_layout()
    distances = _sampled(ease(times), "ease(t)", frames)

    def show(k: int):
        trail.set_data(balls[:k, 0], balls[:k, 1])
        ball.set_data(balls[k : k + 1, 0], balls[k : k + 1, 1])
        ghost.set_data(steady[k : k + 1, 0], steady[k : k + 1, 1])
        marker.set_data(times[k : k + 1], distances[k : k + 1])
        clock.set_xdata([times[k], times[k]])
        plot.set_title(f"t = {times[k]:.2f}, s = {distances[k]:.2f}", fontsize=10)
        return [trail, ball, ghost, marker, clock]

    animation = FuncAnimation(fig, show, frames=frames, interval=interval, blit=False)
    return animation_html(animation)


# --------------------------------------------------------------------------------------------
# General distance-time functions: from a velocity curve
# --------------------------------------------------------------------------------------------


def velocity_figure(times: ArrayLike | None = None, velocities: ArrayLike | None = None):
    """A velocity-time curve as the animator draws it, and what normalizing makes of it.

    :class:`motionlib.easing.FromVelocity` integrates the drawn (piecewise linear) velocity
    and scales it so that the distance at ``t = 1`` is 1: every velocity is multiplied by
    ``scale = duration / total``, so the speeds the object really has are not those drawn.

    Parameters
    ----------
    times, velocities : the velocity keys (default :data:`VELOCITY_TIMES`,
        :data:`VELOCITY_KEYS`), times normalized to ``[0, 1]``.

    Returns
    -------
    Figure with 2 axes: velocity (drawn dashed, actual solid, keys), distance.
    """
    times = VELOCITY_TIMES if times is None else times
    velocities = VELOCITY_KEYS if velocities is None else velocities
    ease = easing.FromVelocity(times, velocities)
    if ease.times[0] != 0.0 or ease.times[-1] != 1.0:
        raise ValueError(
            f"times must run from 0 to 1 (normalized); got {ease.times[0]:g} to {ease.times[-1]:g}."
        )
    fig = plt.figure(figsize=(8, 3.0))
    _velocity_artists(fig)(ease)
    fig.axes[0].set_ylim(0, max(3.2, 1.1 * float(np.max(ease.velocities))))
    fig.tight_layout()
    return fig


def _velocity_artists(fig) -> Callable[[easing.FromVelocity], None]:
    """The two axes of :func:`velocity_figure` in ``fig``; returns ``update(ease)``."""
    t = np.linspace(0.0, 1.0, _SAMPLES)
    left, right = fig.subplots(1, 2)
    (drawn,) = left.plot([], [], "o--", color=COLORS["control"], label="drawn")
    (actual,) = left.plot(t, t, color=COLORS["curve"], lw=2, label="after normalizing")
    left.legend(fontsize=8, loc="upper left")
    (distance,) = right.plot(t, t, color=COLORS["curve"], lw=2)
    (half,) = right.plot([0.5], [0.5], "o", color=COLORS["highlight"], ms=7)
    note = right.annotate("", (0.5, 0.5), xytext=(8, -12), textcoords="offset points")
    right.set_title("distance s(t)", fontsize=10)
    for ax in (left, right):
        ax.set_xlabel("time t")
        ax.set_xlim(0, 1)
        ax.grid(alpha=0.3)
    right.set_ylim(0, 1.05)

    def update(ease: easing.FromVelocity) -> None:
        drawn.set_data(ease.times, ease.velocities)
        actual.set_ydata(ease.velocity(t))
        left.set_title(f"velocity: every value times {ease.scale:.3f}", fontsize=10)
        distance.set_ydata(ease(t))
        s_half = float(ease(0.5))
        half.set_ydata([s_half])
        note.xy = (0.5, s_half)
        note.set_text(f"s(0.5) = {s_half:.3f}")

    return update


def velocity_explorer(late: float = 2.0):
    """The velocity keys of :func:`velocity_figure`, with a slider for the key at ``t = 0.8``.

    Raising the late speed makes the object *slower* early on: normalizing to a distance of 1
    scales the whole curve down, so ``s(0.5)`` falls even though nothing before ``t = 0.5``
    was touched. The velocity axis holds the highest key the slider gives (4).
    """
    late = as_scalar(late, "late", 0.0, 4.0)

    def ease(late: float) -> easing.FromVelocity:
        keys = VELOCITY_KEYS.copy()
        keys[3] = late
        return easing.FromVelocity(VELOCITY_TIMES, keys)

    def setup(fig):
        redraw = _velocity_artists(fig)
        redraw(ease(late))
        fig.axes[0].set_ylim(0, 1.1 * 4.0)
        fig.tight_layout()
        return lambda late: redraw(ease(late))

    return explorer(setup, (8.0, 3.0), late=float_slider(late, 0.0, 4.0, 0.1, "v(0.8)"))


# --------------------------------------------------------------------------------------------
# Curve fitting to position-time pairs
# --------------------------------------------------------------------------------------------


def position_time_fit(
    points: ArrayLike | None = None, frames: ArrayLike | None = None
) -> tuple[Any, ArcLength, easing.DistanceTime]:
    """The path through ``points``, its arc length and the distance-time fit of the keys.

    ``points[i]`` must be reached at ``frames[i]``: the path is the centripetal Catmull-Rom
    curve through the points (``u = i`` at ``points[i]``), the key distances are the arc lengths at ``u = 0, 1, 2, ...`` and
    :class:`motionlib.easing.DistanceTime` fits a monotone curve through (frame, distance).

    Returns
    -------
    ``(path, arc, fit)``.
    """
    points = POSITION_KEYS if points is None else points
    frames = POSITION_FRAMES if frames is None else frames
    points = as_points(points, "points", min_count=3, dims=(2,))
    frames = require_finite(as_float_array(frames, "frames"), "frames")
    if frames.shape != (len(points),):
        raise ValueError(
            f"frames must give one frame per point ({len(points)}); got shape {frames.shape}."
        )
    path = curves.CatmullRom(points, alpha=0.5)  # centripetal: no loop between close keys
    arc = ArcLength(path)
    distances = arc.arc_length(np.arange(len(points), dtype=float))
    return path, arc, easing.DistanceTime(frames, distances)


def naive_fit(frames: ArrayLike, distances: ArrayLike) -> curves.Hermite:
    """A cubic Hermite curve through (frame, distance) with centred-difference tangents.

    The tangent at an interior key is ``(D_{i+1} - D_{i-1}) / (T_{i+1} - T_{i-1})``, at an
    end the slope of its one interval: the Catmull-Rom recipe with times. Unlike the
    shape-preserving fit of :class:`motionlib.easing.DistanceTime`, it may go backwards
    between keys that move forwards.
    """
    T = require_finite(as_float_array(frames, "frames"), "frames")
    D = require_finite(as_float_array(distances, "distances"), "distances")
    if T.ndim != 1 or T.shape != D.shape or T.size < 2:
        raise ValueError(
            "frames and distances must be 1-D arrays of the same length, at least 2; "
            f"got shapes {T.shape} and {D.shape}."
        )
    slopes = np.diff(D) / np.diff(T)
    tangents = np.concatenate([slopes[:1], (D[2:] - D[:-2]) / (T[2:] - T[:-2]), slopes[-1:]])
    return curves.Hermite(D[:, None], tangents[:, None], times=T)


def position_time_figure(points: ArrayLike | None = None, frames: ArrayLike | None = None):
    """Curve fitting to position-time pairs: the path with the object at every other frame,
    and the distance-time fit through the keys.

    Left: the path through the keys (labelled with their frames) and the object at every
    second frame. Right: distance against frame, the monotone fit (solid) and the naive
    Catmull-Rom-in-time fit (dashed), which can go backwards.

    Returns
    -------
    Figure with 2 axes.
    """
    path, arc, fit = position_time_fit(points, frames)
    fig = plt.figure(figsize=(9, 3.4))
    _position_time_artists(fig, path, arc, fit)
    fig.tight_layout()
    return fig


def _position_time_artists(fig, path: Any, arc: ArcLength, fit: easing.DistanceTime):
    """The two axes of :func:`position_time_figure` in ``fig`` for the keys of ``fit``.

    Returns ``update(fit)``, which redraws them for a fit with new frames (same distances).
    """
    keys = np.atleast_2d(path(np.arange(len(fit.times), dtype=float)))
    left, right = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.2, 1]})
    samples = np.atleast_2d(path(np.linspace(*path.domain, 400)))
    left.plot(*samples.T, color=COLORS["control"], lw=1.5)
    (where,) = left.plot([], [], "o", color=COLORS["curve"], ms=4, label="every 2nd frame")
    left.plot(*keys.T, "o", color=COLORS["keys"], ms=8, zorder=4)
    names = [chr(ord("A") + i) if i < 26 else str(i) for i in range(len(keys))]
    notes = [
        # alternate sides: neighbours may be close
        left.annotate("", point, xytext=(-44, 4) if i % 2 else (6, -12), textcoords="offset points")
        for i, point in enumerate(keys)
    ]
    left.update_datalim(samples)
    left.autoscale_view()
    left.set_aspect("equal", adjustable="datalim")
    left.set_title("path: key (frame)", fontsize=10)
    left.legend(fontsize=8, loc="lower right")
    (naive,) = right.plot([], [], "--", color=COLORS["second"], lw=1.5, label="Catmull-Rom in time")
    (monotone,) = right.plot([], [], color=COLORS["curve"], lw=2, label="monotone fit")
    (dots,) = right.plot([], [], "o", color=COLORS["keys"], ms=7, zorder=4)
    right.set_xlabel("frame")
    right.set_ylabel("distance along the path")
    right.set_title("distance-time", fontsize=10)
    right.legend(fontsize=8, loc="lower right")
    right.grid(alpha=0.3)

    def update(fit: easing.DistanceTime) -> None:
        every = np.arange(fit.times[0], fit.times[-1] + 0.5, 2.0)
        every = every[every <= fit.times[-1]]
        where.set_data(*np.atleast_2d(path(arc.parameter(fit.position(every)))).T)
        for note, name, frame in zip(notes, names, fit.times, strict=True):
            note.set_text(f"{name} ({frame:g})")
        T = np.linspace(fit.times[0], fit.times[-1], _SAMPLES)
        naive.set_data(T, naive_fit(fit.times, fit.distances)(T)[:, 0])
        monotone.set_data(T, fit.position(T))
        dots.set_data(fit.times, fit.distances)

    update(fit)
    right.relim()
    right.autoscale_view()
    return update


def position_time_explorer(points: ArrayLike | None = None, frames: ArrayLike | None = None):
    """:func:`position_time_figure` with a slider for the frame of the third key (C).

    The slider runs between the frames of its neighbours (one frame inside each), so that the
    frames stay increasing; there must be at least four keys. The distance axis holds the
    naive fit at every frame the slider gives.
    """
    path, arc, fit = position_time_fit(points, frames)
    base = fit.times.copy()
    if base.size < 4:
        raise ValueError(f"points must hold at least 4 keys (A to D); got {base.size}.")
    low, high = base[1] + 1, base[3] - 1
    if low > high:
        raise ValueError(
            f"frames of B and D ({base[1]:g} and {base[3]:g}) must be at least 2 apart to move C."
        )

    def moved(frame: float) -> easing.DistanceTime:
        times = base.copy()
        times[2] = frame
        return easing.DistanceTime(times, fit.distances)

    def setup(fig):
        redraw = _position_time_artists(fig, path, arc, fit)
        T = np.linspace(base[0], base[-1], _SAMPLES)
        reach = [fit.distances.min(), fit.distances.max()]
        for frame in np.arange(low, high + 0.5, 1.0):
            values = naive_fit(moved(frame).times, fit.distances)(T)[:, 0]
            reach += [values.min(), values.max()]
        pad = 0.05 * (max(reach) - min(reach))
        fig.axes[1].set_ylim(min(reach) - pad, max(reach) + pad)
        fig.tight_layout()
        return lambda frame: redraw(moved(frame))

    return explorer(setup, (9.0, 3.4), frame=float_slider(base[2], low, high, 1.0, "frame of C"))


# --------------------------------------------------------------------------------------------
# The slide's table with nearest-entry lookup against the accurate inverse
# --------------------------------------------------------------------------------------------


def nearest_entry_parameters(table: Any, s: ArrayLike) -> FloatArray:
    """The slide's ``s -> u``: the parameter of the table entry whose distance is nearest ``s``.

    .. math:: u = u_{i^*}, \\qquad i^* = \\arg\\min_i |G(u_i) - s|

    No interpolation between entries (the lecture's arc-length and ease-in/ease-out
    animations); ties go to the lower entry.

    Parameters
    ----------
    table : an :class:`motionlib.arclength.ArcLengthTable`.
    s : distances in the table's units (``[0, 1]`` for a normalized table).

    Returns
    -------
    Parameters ``u``, the shape of ``s``.
    """
    from ..arclength import ArcLengthTable

    if not isinstance(table, ArcLengthTable):
        raise ValueError(f"table must be an arclength.ArcLengthTable; got {type(table).__name__}.")
    values = as_float_array(s, "s")
    require_finite(values, "s")
    entries = table.s
    above = np.clip(np.searchsorted(entries, values.ravel()), 1, entries.size - 1)
    below = above - 1
    nearer_below = values.ravel() - entries[below] <= entries[above] - values.ravel()
    return table.u[np.where(nearer_below, below, above)].reshape(values.shape)


def lookup_comparison_figure(
    curve: Any | None = None, ease: Any = None, samples: int = 1000, frames: int = 25
):
    """The slide's eased motion (a table, nearest entry) beside the accurate one, frame by frame.

    Both place frame ``k`` (time ``t_k = k / (frames - 1)``) at the distance ``L s(t_k)``: the
    slide's way by the entry of a ``samples``-entry normalized table nearest ``s(t_k)``
    (:func:`nearest_entry_parameters`), the accurate way by
    :meth:`motionlib.arclength.ArcLength.parameter`. Left: the distance covered in each frame
    by both. Right: how far (along the path) the slide's object is from where it should be,
    against half the widest spacing of the table's entries,
    :math:`L \\max_i (G_{i+1} - G_i) / 2` (the entries are equally spaced in u, not in distance).

    Parameters
    ----------
    curve : the path (default: Catmull-Rom through :data:`PATH_KEYS`).
    ease : the distance-time function (default ``ConstantAcceleration(0.4, 0.7)``).
    samples : entries of the table, 2 to 100000.
    frames : number of frames, 2 to 200.

    Returns
    -------
    Figure with two axes.
    """
    from ..arclength import ArcLengthTable

    curve = curves.CatmullRom(PATH_KEYS) if curve is None else curve
    if not is_curve(curve):
        raise ValueError("curve must be a curve: callable with derivative() and domain.")
    ease = easing.ConstantAcceleration(0.4, 0.7) if ease is None else _ease_or_linear(ease)
    samples = _count(samples, "samples", 2, 100_000)
    frames = _count(frames, "frames", 2, 200)
    arc = ArcLength(curve)
    table = ArcLengthTable(curve, samples=samples, normalized=True)
    times = np.linspace(0.0, 1.0, frames)
    wanted = np.clip(_sampled(ease(times), "ease(t)", frames), 0.0, 1.0)
    u_slide = nearest_entry_parameters(table, wanted)
    s_slide = np.asarray(arc.arc_length(u_slide), dtype=float)
    s_true = arc.length * wanted
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.3))
    middle = (times[:-1] + times[1:]) / 2
    left.plot(
        middle, np.diff(s_true), "o-", color=COLORS["curve"], ms=4, label="accurate u(L s(t))"
    )
    left.plot(
        middle,
        np.diff(s_slide),
        "s--",
        color=COLORS["highlight"],
        ms=3,
        lw=1,
        label=f"slide: nearest of {samples} entries",
    )
    left.set(xlabel="time t (middle of the frame)", ylabel="distance per frame")
    left.set_title("distance covered in each frame", fontsize=10)
    left.legend(fontsize=8)
    left.grid(alpha=0.3)
    right.plot(
        times, s_slide - s_true, "s-", color=COLORS["highlight"], ms=3, label="slide's error"
    )
    bound = arc.length * float(np.diff(table.s).max()) / 2
    for sign in (1, -1):
        right.axhline(
            sign * bound,
            ls=":",
            color=COLORS["keys"],
            label="half the widest entry spacing" if sign > 0 else None,
        )
    right.set(xlabel="time t", ylabel="distance error along the path")
    right.set_title("slide's way minus accurate way", fontsize=10)
    right.legend(fontsize=8)
    right.grid(alpha=0.3)
    fig.tight_layout()
    return fig
