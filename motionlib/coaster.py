"""The roller coaster: a closed track, speed from energy, and a cart that banks into its turns.

The capstone of path following, after the classic CPSC 587 assignment. Every piece of the
lecture meets here: a closed spline through control points (Lesson 1), an arc-length table to
move along it by distance (Lesson 2), speed control (Lesson 5's idea, here from physics), and an
orientation along the path (Lesson 4) given by what the rider feels.

==============================  ==========================================================
:func:`closed_track`            the closed C2 cubic spline through the track's points
:func:`free_fall_speed`         energy conservation: ``v = sqrt(v_lift^2 + 2 g (H - h))``
:func:`brake_speed`             constant deceleration: ``v^2`` linear in distance
:func:`felt_acceleration`       what an accelerometer in the cart reads: ``a + g z``
:func:`cart_frames`             forward along the track, up along the felt acceleration
:class:`Ride`                   the whole ride: lift hill, free fall, brakes, time, frames,
                                g-forces, and the animation frames of one lap
==============================  ==========================================================

Conventions
-----------
Lengths in metres, times in seconds, ``z`` is up, gravity is ``-g z`` with ``g = 9.81`` by
default. The *felt* (specific) acceleration is the cart's acceleration minus gravity,
``f = a + g z``: at rest on a flat track the rider feels 1 g pushing up through the seat.
g-forces are ``f`` measured along the cart's axes and divided by ``g``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import curves
from ._validate import FloatArray, as_float_array, as_points, as_scalar, require_finite
from .arclength import ArcLength, gauss_legendre
from .curves.base import is_curve
from .frames import Frames, PathMotion, curvature_vector, rotation_minimizing

__all__ = [
    "PHASES",
    "G",
    "Ride",
    "brake_speed",
    "cart_frames",
    "closed_track",
    "felt_acceleration",
    "free_fall_speed",
]

#: Standard gravity, m/s^2.
G = 9.81

#: The phases of a lap, in order; :meth:`Ride.phase` returns indices into this tuple.
PHASES = ("lift", "free fall", "brake")

#: Below this felt acceleration across the track (in g) its direction is too feeble to steer
#: the cart: the rider is nearly weightless, and the cart's roll is interpolated across.
FEEBLE = 0.5

#: Between two firm samples, a felt direction that turned by more than this (radians) has
#: reversed (it passed through nearly zero), rather than turned.
REVERSAL = 0.75 * np.pi

#: Newton steps of the inverse ``t -> s`` in free fall (each one squares the error).
_NEWTON_STEPS = 8


# --------------------------------------------------------------------------------------------
# The track
# --------------------------------------------------------------------------------------------


def closed_track(points: ArrayLike) -> curves.BSpline:
    """The closed cubic spline through ``points``: C2, so the felt acceleration never jumps.

    A closed uniform cubic B-spline with control points ``C_j`` passes at ``u = j`` through

    .. math:: P(j) = \\tfrac16 \\left( C_j + 4\\, C_{j+1} + C_{j+2} \\right)

    (the segment-start formula of the uniform B-spline, Lesson 1, indices modulo ``n``). Asking
    ``P(j) = Q_j`` for every given point is a cyclic linear system for the ``C_j``; its matrix
    has the eigenvalues ``e^{i w} (4 + 2 cos w) / 6``, never zero, so the interpolating spline
    always exists and is unique: the periodic cubic spline through the points with uniform
    parameter spacing (de Boor, *A Practical Guide to Splines*, on periodic cubic splines).

    Unlike a closed Catmull-Rom spline (only C1: its curvature, and with it the rider's
    acceleration, jumps at every key), this track is curvature-continuous.

    Parameters
    ----------
    points : ``(n, 3)`` points the track passes through in order, ``n >= 4``; the last is
        joined back to the first (do not repeat it).

    Returns
    -------
    A closed :class:`motionlib.curves.BSpline` with domain ``(0, n)`` and ``P(j) = points[j]``.
    """
    q = as_points(points, "points", min_count=4, dims=(3,))
    n = len(q)
    rows = np.arange(n)
    system = np.zeros((n, n))
    for offset, weight in ((0, 1.0), (1, 4.0), (2, 1.0)):  # the three B-spline weights
        system[rows, (rows + offset) % n] = weight / 6.0
    control = np.linalg.solve(system, q)
    return curves.BSpline(control, degree=3, closed=True)


# --------------------------------------------------------------------------------------------
# Speed
# --------------------------------------------------------------------------------------------


def _positive(value: Any, name: str, what: str) -> float:
    x = as_scalar(value, name)
    if x <= 0:
        raise ValueError(f"{name} must be positive ({what}); got {x:g}.")
    return x


def free_fall_speed(
    height: ArrayLike, top: float, lift_speed: float = 0.0, g: float = G
) -> FloatArray:
    """Speed of a cart coasting freely from the top ``H`` of the lift hill (no friction).

    Energy per unit mass is conserved, kinetic plus potential:
    ``v^2 / 2 + g h = v_lift^2 / 2 + g H``, so

    .. math:: v(h) = \\sqrt{v_{lift}^2 + 2 g (H - h)}

    (Parent 3.2 on speed control; the CPSC 587 roller-coaster assignment). With
    ``lift_speed = 0`` it is the speed of a cart released at rest, ``sqrt(2 g (H - h))``.

    Parameters
    ----------
    height : heights ``h`` of the cart, a number or an array (no higher than ``top``).
    top : height ``H`` where free fall starts.
    lift_speed : speed at the top, non-negative.
    g : gravitational acceleration, positive.

    Returns
    -------
    The speeds, of the shape of ``height``.
    """
    h = require_finite(as_float_array(height, "height"), "height")
    top = as_scalar(top, "top")
    lift = as_scalar(lift_speed, "lift_speed", low=0.0)
    g = _positive(g, "g", "an acceleration")
    drop = top - h
    # Rounding may put the very top a hair above H; a real climb above it is an error.
    slack = 1e-12 * max(1.0, abs(top))
    if np.any(drop < -slack):
        i = np.argwhere(drop < -slack)[0]
        raise ValueError(
            f"height must not exceed top = {top:g}: a coasting cart cannot climb above where it "
            f"started; got {h[tuple(i)]:g}."
        )
    return np.sqrt(lift**2 + 2.0 * g * np.maximum(drop, 0.0))


def brake_speed(
    s: ArrayLike, start: float, end: float, start_speed: float, end_speed: float
) -> FloatArray:
    """Speed along a braking section that slows the cart at a constant rate.

    Constant deceleration ``a`` makes ``v^2`` linear in distance (``d(v^2)/ds = 2 a``), so
    from ``v_b`` at ``s_b`` to ``v_e`` at ``s_e``:

    .. math:: v(s)^2 = v_b^2 + (v_e^2 - v_b^2) \\frac{s - s_b}{s_e - s_b}

    Parameters
    ----------
    s : arc lengths in ``[start, end]``, a number or an array.
    start, end : where the brakes begin and end, ``start < end``.
    start_speed, end_speed : speeds there, non-negative.
    """
    x = require_finite(as_float_array(s, "s"), "s")
    s_b, s_e = as_scalar(start, "start"), as_scalar(end, "end")
    if not s_e > s_b:
        raise ValueError(f"end must lie after start; got start = {s_b:g}, end = {s_e:g}.")
    v_b = as_scalar(start_speed, "start_speed", low=0.0)
    v_e = as_scalar(end_speed, "end_speed", low=0.0)
    span = s_e - s_b
    outside = (x < s_b - 1e-9 * span) | (x > s_e + 1e-9 * span)
    if np.any(outside):
        i = np.argwhere(outside)[0]
        raise ValueError(
            f"s must lie in the braking section [{s_b:g}, {s_e:g}]; got {x[tuple(i)]:g}."
        )
    f = np.clip((x - s_b) / span, 0.0, 1.0)
    return np.sqrt(np.maximum(v_b**2 + (v_e**2 - v_b**2) * f, 0.0))


# --------------------------------------------------------------------------------------------
# What the rider feels, and the cart's frame
# --------------------------------------------------------------------------------------------


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.einsum("ij,ij->i", a, b)


def _track_samples(curve: Any, u: ArrayLike, speed: ArrayLike, g: float):
    """Tangents, curvature vectors and speeds at ``u`` (validated, ``(n, 3)`` and ``(n,)``)."""
    if not is_curve(curve):
        raise ValueError(
            "curve must be a curve with curve(u), curve.derivative(u, order) and curve.domain; "
            f"got {type(curve).__name__}."
        )
    uu = np.atleast_1d(require_finite(as_float_array(u, "u"), "u"))
    if uu.ndim != 1 or uu.size == 0:
        raise ValueError(f"u must be a number or a non-empty 1-D array; got shape {uu.shape}.")
    kappa_n = np.atleast_2d(curvature_vector(curve, uu))
    if kappa_n.shape[1] != 3 or np.atleast_2d(curve(uu[:1])).shape[1] != 3:
        raise ValueError("curve must be a 3-D track (heights along z); got a planar curve.")
    d1 = np.atleast_2d(curve.derivative(uu, 1))
    tangent = d1 / np.linalg.norm(d1, axis=1)[:, None]
    v = require_finite(as_float_array(speed, "speed"), "speed")
    if v.shape not in ((), (uu.size,)):
        raise ValueError(
            f"speed must be a number or one speed per sample ({uu.size},); got shape {v.shape}."
        )
    if np.any(v < 0):
        raise ValueError("speed must be non-negative (a speed along the track, not a velocity).")
    v = np.broadcast_to(v, uu.shape).astype(float)
    return tangent, kappa_n, v, _positive(g, "g", "an acceleration")


def felt_acceleration(
    curve: Any, u: ArrayLike, speed: ArrayLike, acceleration: ArrayLike = 0.0, g: float = G
) -> FloatArray:
    """The acceleration a rider feels: the cart's acceleration minus gravity.

    A cart moving along the track at speed ``v`` with rate of change ``dv/dt`` accelerates by
    ``(dv/dt) T + v^2 kappa N`` (tangential plus centripetal; ``kappa N`` is the curvature
    vector, :func:`motionlib.frames.curvature_vector`). The seat and the restraints must
    supply that acceleration *and* hold the rider up against gravity ``-g z``:

    .. math:: f = \\frac{dv}{dt}\\, T + v^2 \\kappa N + g\\, z

    Parameters
    ----------
    curve : the 3-D track.
    u : curve parameters of the samples (a number or an array).
    speed : speeds at the samples (a number or one per sample).
    acceleration : ``dv/dt`` at the samples (a number or one per sample).
    g : gravitational acceleration.

    Returns
    -------
    ``(n, 3)`` felt accelerations (``(3,)`` for a scalar ``u``), in length per time squared.
    """
    tangent, kappa_n, v, g = _track_samples(curve, u, speed, g)
    a = require_finite(as_float_array(acceleration, "acceleration"), "acceleration")
    if a.shape not in ((), v.shape):
        raise ValueError(
            f"acceleration must be a number or one value per sample {v.shape}; got {a.shape}."
        )
    felt = a[..., None] * tangent + (v**2)[:, None] * kappa_n + np.array([0.0, 0.0, g])
    return felt[0] if np.ndim(u) == 0 else felt


def _felt_across(tangent: FloatArray, kappa_n: FloatArray, v: FloatArray, g: float) -> FloatArray:
    """The part of the felt acceleration across the track (the tangential part removed)."""
    felt = (v**2)[:, None] * kappa_n + np.array([0.0, 0.0, g])
    return felt - _dot(felt, tangent)[:, None] * tangent


def _cart_roll(
    across: FloatArray, reference: Frames, g: float, closed: bool = False
) -> tuple[FloatArray, FloatArray]:
    """The cart's roll from the reference frame, sample by sample, and the cart's ups.

    ``theta`` is the angle of the felt acceleration across the track, measured from the
    reference normal toward its binormal. Where the rider is firmly pressed (``|p| >= FEEBLE
    g``) the cart's up is ``+-p / |p|``: the roll is ``theta`` or ``theta + pi``. The side
    changes where the felt direction reversed (turned by more than ``REVERSAL`` from one firm
    sample to the next: it went through nearly zero in between) and is kept where it turned.
    Between firm samples the roll is interpolated (by sample index); before the first and
    after the last it is carried over. If no sample is firm, the strongest one steers.

    ``closed``: the samples go once around a closed track (the last is the first again) and
    the reference frame is periodic. Feeble samples at the ends are then interpolated across
    the seam, from the last firm sample to the first one of the next lap, so that the lap
    closes: the roll comes back to its start plus whole turns (unless the felt direction
    comes back half a turn off, which the caller reports).
    """
    r, b = np.atleast_2d(reference.normal), np.atleast_2d(reference.binormal)
    theta = np.arctan2(_dot(across, b), _dot(across, r))
    size = np.linalg.norm(across, axis=1)
    firm = np.flatnonzero(size >= FEEBLE * g)
    if firm.size == 0:  # a short stretch that is all feeble: its strongest sample steers
        if not np.max(size) > 0:
            raise ValueError(
                "the rider is weightless at every sample (no felt acceleration across the "
                "track), so the cart's up is undefined; sample more of the track."
            )
        firm = np.array([int(np.argmax(size))])
    angle = theta[firm]
    # The side of the first firm sample is the one toward world up. From one firm sample to
    # the next, the felt direction either turned (follow it) or reversed through nearly zero
    # across a feeble stretch (airtime: keep the seat's side, a half turn added).
    first_up = np.cos(angle[0]) * r[firm[0]] + np.sin(angle[0]) * b[firm[0]]
    reversed_ = np.cos(np.diff(angle)) < np.cos(REVERSAL)
    flips = np.concatenate([[0.0], np.cumsum(np.where(reversed_, np.pi, 0.0))])
    angle = np.unwrap(angle + flips + (np.pi if first_up[2] < 0 else 0.0))
    index = firm
    if closed and np.cos(angle[-1] - angle[0]) >= 0:
        period = len(theta) - 1
        turns = 2 * np.pi * np.round((angle[-1] - angle[0]) / (2 * np.pi))
        before = [firm[-1] - period] if firm[-1] - period < firm[0] else []
        after = [firm[0] + period] if firm[0] + period > firm[-1] else []
        index = np.concatenate([before, firm, after])
        angle = np.concatenate([angle[-1:] - turns if before else [], angle,
                                angle[:1] + turns if after else []])  # fmt: skip
    roll = np.interp(np.arange(len(theta)), index, angle)
    up = np.cos(roll)[:, None] * r + np.sin(roll)[:, None] * b
    return roll, up


def cart_frames(curve: Any, u: ArrayLike, speed: ArrayLike, g: float = G) -> Frames:
    """The cart's frames: forward along the track, up along the felt acceleration across it.

    The rider feels ``f = (dv/dt) T + v^2 kappa N + g z`` (:func:`felt_acceleration`). A track
    that *banks correctly* rolls the cart so that the part of ``f`` across the track points
    straight through the seat, and nothing pushes the rider sideways:

    .. math::

        p = f - (f \\cdot T)\\, T = v^2 \\kappa N + g\\,(z - (z \\cdot T)\\, T), \\qquad
        U = \\pm \\frac{p}{|p|}, \\qquad R = T \\times U

    (the tangential ``dv/dt`` drops out of ``p``). On a flat curve of radius ``R`` the cart
    leans by ``atan(v^2 / (g R))`` into the turn; at the bottom of a loop ``U`` points up, at
    its top (when fast enough) down, toward the loop's centre, as the rider's head does. The
    Frenet normal flips at every inflection of the track; ``p`` does not, because gravity
    keeps it pointing up wherever the track is straight.

    What keeps the cart from flipping is the sign, and care where ``p`` is feeble. Over a
    crest taken fast, ``p`` shrinks through zero and comes out pointing *down* (airtime: the
    rider is lifted out of the seat); the cart must not turn over with it. Rolls are measured
    from the rotation-minimizing frame of the samples (:func:`motionlib.frames.rotation_minimizing`,
    which never twists by itself):

    * where the rider is firmly pressed, ``|p| >= FEEBLE g``, the up is ``+p/|p|`` or
      ``-p/|p|``. The first firm sample takes the side toward world up (+z); the side changes
      where ``p`` *reversed* between two firm samples (turned by more than 135 degrees: it
      passed through nearly zero, as over a crest taken fast), and stays where ``p`` turned.
      Where the rider is lifted, the up stays on the seat's side and the normal g-force
      ``f . U / g`` is negative;
    * where ``p`` is feeble (the rider nearly weightless, so its direction hardly matters to
      them but swings wildly), the roll is interpolated between the firm samples around, so
      the cart never spins over while weightless.

    The samples must be in path order and dense enough to follow the ride (one every metre or
    so); :class:`Ride` does this on a table of the whole lap.

    Parameters
    ----------
    curve : the 3-D track.
    u : curve parameters of the samples, in path order.
    speed : speeds at the samples (a number or one per sample).
    g : gravitational acceleration.

    Returns
    -------
    Frames with ``tangent`` (forward), ``normal`` (up), ``binormal`` (right), ``positions`` and
    ``u``; :meth:`Frames.matrices` has the columns (forward, up, right).
    """
    uu = np.atleast_1d(require_finite(as_float_array(u, "u"), "u"))
    tangent, kappa_n, v, g = _track_samples(curve, uu, speed, g)
    reference = rotation_minimizing(curve, uu)
    _, up = _cart_roll(_felt_across(tangent, kappa_n, v, g), reference, g)
    points = np.atleast_2d(curve(uu))
    right = np.cross(tangent, up)
    if np.ndim(u) == 0:
        return Frames(tangent[0], up[0], right[0], points[0], uu[0])
    return Frames(tangent, up, right, points, uu)


class Ride:
    """A lap of a roller coaster: lift hill, free fall, brakes; time, frames and g-forces.

    The cart starts at ``s = 0`` (the start of the track's parameter domain) and goes once
    around the closed track, measured by arc length ``s`` (Lesson 2):

    1. **lift**, ``0 <= s < s_top``: a chain pulls the cart at the constant ``lift_speed`` up
       to the highest point of the track, height ``H``, at arc length ``s_top``;
    2. **free fall**, ``s_top <= s < s_brake``: the cart coasts, and energy conservation gives
       ``v = sqrt(v_lift^2 + 2 g (H - h(s)))`` (:func:`free_fall_speed`);
    3. **brake**, ``s_brake <= s <= L``: the last ``brake_length`` metres slow the cart at a
       constant rate back to ``lift_speed`` (:func:`brake_speed`), ready for the next lap.

    The speed is continuous at every phase change: it is ``v_lift`` at the top, the free-fall
    speed where the brakes grip, and ``v_lift`` again at the end of the lap. Time along the lap
    is ``t(s) = int_0^s ds / v``: exact on the lift and the brakes, by Gauss-Legendre
    quadrature in free fall (:meth:`time`); :meth:`distance` inverts it.

    Parameters
    ----------
    track : a closed 3-D curve (e.g. :func:`closed_track`), ``z`` up.
    lift_speed : chain speed in m/s, positive.
    brake_length : length of the braking section at the end of the lap, in metres; must fit
        between the top of the lift and the end of the track. ``None``: a tenth of the track,
        or half of what follows the top if that is shorter.
    g : gravitational acceleration.
    samples : arc-length steps of the tables behind :meth:`time` and :meth:`frames` (at least
        16).

    Attributes
    ----------
    track, lift_speed, g : as given.
    arc : the :class:`motionlib.arclength.ArcLength` of the track (``s -> u``).
    length : ``L``, the length of the track.
    top, top_height : ``s_top`` and ``H``, where the lift ends.
    brake_start, brake_length : ``s_brake`` and ``L - s_brake``.
    lap_time : seconds for one lap.
    """

    def __init__(
        self,
        track: Any,
        lift_speed: float = 3.0,
        brake_length: float | None = None,
        g: float = G,
        samples: int = 2048,
    ):
        self.track = track
        self.lift_speed = _positive(lift_speed, "lift_speed", "the chain's speed in m/s")
        self.g = _positive(g, "g", "an acceleration")
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 16:
            raise ValueError(f"samples must be an integer of at least 16; got {samples!r}.")
        self._check_track(track)
        self.arc = ArcLength(track)
        self.length = float(self.arc.length)
        top_u = self._highest_parameter(int(samples))
        self.top = float(self.arc.arc_length(top_u))
        self.top_height = float(np.atleast_2d(track(top_u))[0, 2])
        after_top = self.length - self.top
        if brake_length is None:
            brake_length = min(0.1 * self.length, 0.5 * after_top)
        brake = as_scalar(brake_length, "brake_length")
        if not 0 < brake < after_top:
            raise ValueError(
                f"brake_length must be positive and shorter than the track after the top of the "
                f"lift ({after_top:.6g} m); got {brake:g}."
            )
        self.brake_length = brake
        self.brake_start = self.length - brake
        self._brake_entry = float(self._free_speed(np.array([self.brake_start]))[0])
        self._build_time_table(int(samples))
        self._build_up_table(int(samples))

    # -- construction -----------------------------------------------------------------------

    @staticmethod
    def _check_track(track: Any) -> None:
        if not is_curve(track):
            raise ValueError(
                "track must be a curve with track(u), track.derivative(u, order) and "
                f"track.domain; got {type(track).__name__}."
            )
        lo, hi = (float(x) for x in track.domain)
        ends = np.atleast_2d(track(np.array([lo, hi])))
        if ends.shape[1] != 3:
            raise ValueError(
                f"track must be a 3-D curve (heights along z); got points of dimension "
                f"{ends.shape[1]}."
            )
        size = float(np.max(np.ptp(np.atleast_2d(track(np.linspace(lo, hi, 64))), axis=0)))
        gap = float(np.linalg.norm(ends[1] - ends[0]))
        d = np.atleast_2d(track.derivative(np.array([lo, hi])))
        turn = float(d[0] @ d[1] / (np.linalg.norm(d[0]) * np.linalg.norm(d[1])))
        if gap > 1e-8 * max(size, 1e-300) or turn < 1 - 1e-6:
            raise ValueError(
                "track must be closed: it must end where it starts, heading the same way "
                f"(its ends are {gap:g} apart); use closed_track or a closed spline."
            )

    def _highest_parameter(self, samples: int) -> float:
        """The parameter of the highest point: the best sample, then Newton on ``h'(u) = 0``."""
        lo, hi = (float(x) for x in self.track.domain)
        u = np.linspace(lo, hi, 4 * samples + 1)
        z = np.atleast_2d(self.track(u))[:, 2]
        i = int(np.argmax(z))
        step = u[1] - u[0]
        a, b = max(u[i] - step, lo), min(u[i] + step, hi)
        best = u[i]
        x = best
        for _ in range(_NEWTON_STEPS):
            dz = float(self.track.derivative(x, 1)[2])
            ddz = float(self.track.derivative(x, 2)[2])
            if ddz >= 0:  # not curving down: the sample is as good as it gets
                break
            x = x - dz / ddz
            if not a <= x <= b:
                break
            if float(self.track(x)[2]) >= float(self.track(best)[2]):
                best = x
        # The end of a closed track is its start: a top there makes a lift of length zero.
        return lo if best >= hi - 1e-12 * (hi - lo) else float(best)

    def _build_time_table(self, samples: int) -> None:
        """Times at the edges of equal arc-length steps across the free fall."""
        fall = self.brake_start - self.top
        steps = max(16, int(np.ceil(samples * fall / self.length)))
        edges = np.linspace(self.top, self.brake_start, steps + 1)
        pieces = gauss_legendre(lambda s: 1.0 / self._free_speed(s), edges[:-1], edges[1:], n=5)
        self._fall_s = edges
        self._fall_t = self.top / self.lift_speed + np.concatenate([[0.0], np.cumsum(pieces)])
        self._brake_time = float(self._fall_t[-1])
        v_b, v_l = self._brake_entry, self.lift_speed
        # v^2 = v_b^2 + k x, so t = 2 (v - v_b) / k; with k = 0 the speed is constant.
        self._brake_k = (v_l**2 - v_b**2) / self.brake_length
        if abs(self._brake_k) > 1e-12 * (v_b**2 + v_l**2) / self.brake_length:
            brake_time = 2.0 * (v_l - v_b) / self._brake_k
        else:
            self._brake_k = 0.0
            brake_time = self.brake_length / v_b
        self.lap_time = self._brake_time + brake_time

    def _build_up_table(self, samples: int) -> None:
        """The cart's up on a table of the lap (:func:`cart_frames`' rule), from the station on.

        The reference is the lap's rotation-minimizing frame with its closing twist spread
        over the lap, so that it is the same frame at both ends. A lap must then bring the
        cart back the right way up: if the roll comes back half a turn off, the felt
        acceleration turned over somewhere while the rider was firmly pressed (a turn taken
        hard enough to roll the cart over), and no up can both bank correctly and not flip.
        """
        s = np.linspace(0.0, self.length, samples + 1)
        u = np.asarray(self.arc.parameter(s), dtype=float)
        tangent, kappa_n, v, g = _track_samples(self.track, u, self.speed(s), self.g)
        reference = rotation_minimizing(self.track, u, closed=True)
        roll, up = _cart_roll(_felt_across(tangent, kappa_n, v, g), reference, g, closed=True)
        if np.cos(roll[-1] - roll[0]) < 0:
            turn = s[np.argmax(np.abs(roll - roll[0]) > np.pi / 2)]
            raise ValueError(
                "the cart would finish the lap upside down: banking it along the felt "
                f"acceleration rolls it over from about s = {turn:.1f} m on; soften the turns "
                "and hills there or change the lift speed."
            )
        self._up_table = up

    # -- where and how fast -----------------------------------------------------------------

    def _arc_lengths(self, s: ArrayLike) -> tuple[FloatArray, bool]:
        values = require_finite(as_float_array(s, "s"), "s")
        if values.ndim > 1:
            raise ValueError(f"s must be a number or a 1-D array; got shape {values.shape}.")
        slack = 1e-9 * self.length
        flat = np.atleast_1d(values)
        if np.any((flat < -slack) | (flat > self.length + slack)):
            bad = flat[(flat < -slack) | (flat > self.length + slack)][0]
            raise ValueError(
                f"s must lie on one lap, in [0, {self.length:.6g}] m; got {bad:g} "
                "(use distance(t) for later laps)."
            )
        return np.clip(flat, 0.0, self.length), values.ndim == 0

    @staticmethod
    def _out(values: FloatArray, scalar: bool):
        return values[0] if scalar else values

    def parameter(self, s: ArrayLike) -> FloatArray:
        """The track parameter ``u`` at arc length ``s`` (the arc-length table's inverse)."""
        ss, scalar = self._arc_lengths(s)
        return self._out(np.asarray(self.arc.parameter(ss), dtype=float), scalar)

    def position(self, s: ArrayLike) -> FloatArray:
        """Points of the track at arc lengths ``s``: ``(3,)`` or ``(n, 3)``."""
        ss, scalar = self._arc_lengths(s)
        return self._out(np.atleast_2d(self.track(self.arc.parameter(ss))), scalar)

    def height(self, s: ArrayLike) -> FloatArray:
        """Heights ``h(s)`` of the track (its z coordinate)."""
        ss, scalar = self._arc_lengths(s)
        return self._out(np.atleast_2d(self.track(self.arc.parameter(ss)))[:, 2], scalar)

    def phase(self, s: ArrayLike) -> np.ndarray:
        """Index into :data:`PHASES` at each arc length: 0 lift, 1 free fall, 2 brake."""
        ss, scalar = self._arc_lengths(s)
        index = np.where(ss < self.top, 0, np.where(ss < self.brake_start, 1, 2))
        return self._out(index, scalar)

    def _free_speed(self, s: FloatArray) -> FloatArray:
        z = np.atleast_2d(self.track(self.arc.parameter(s)))[:, 2]
        # The top was found by Newton to rounding; nothing on the track is really higher.
        z = np.minimum(z, self.top_height)
        return free_fall_speed(z, self.top_height, self.lift_speed, self.g)

    def speed(self, s: ArrayLike) -> FloatArray:
        """Speed ``v(s)`` of the cart at arc lengths ``s``, phase by phase (m/s).

        .. math::

            v(s) = \\begin{cases}
              v_{lift} & s < s_{top} \\\\
              \\sqrt{v_{lift}^2 + 2 g (H - h(s))} & s_{top} \\le s < s_{brake} \\\\
              \\sqrt{v_b^2 + (v_{lift}^2 - v_b^2)(s - s_{brake}) / (L - s_{brake})} & s \\ge s_{brake}
            \\end{cases}
        """
        ss, scalar = self._arc_lengths(s)
        v = np.full(ss.shape, self.lift_speed)
        fall = (ss >= self.top) & (ss < self.brake_start)
        v[fall] = self._free_speed(ss[fall])
        braking = ss >= self.brake_start
        v[braking] = np.sqrt(
            np.maximum(self._brake_entry**2 + self._brake_k * (ss[braking] - self.brake_start), 0)
        )
        return self._out(v, scalar)

    def acceleration(self, s: ArrayLike) -> FloatArray:
        """``dv/dt`` along the track: 0 on the lift, ``-g T_z`` in free fall, constant braking.

        In free fall ``v dv/ds = -g dh/ds`` from the energy equation, and ``dh/ds = T_z``, the
        slope of the track; on the brakes ``dv/dt = v dv/ds = (v_lift^2 - v_b^2) / (2 L_b)``.
        """
        ss, scalar = self._arc_lengths(s)
        a = np.zeros(ss.shape)
        fall = (ss >= self.top) & (ss < self.brake_start)
        if np.any(fall):
            d1 = np.atleast_2d(self.track.derivative(self.arc.parameter(ss[fall]), 1))
            a[fall] = -self.g * d1[:, 2] / np.linalg.norm(d1, axis=1)
        a[ss >= self.brake_start] = 0.5 * self._brake_k
        return self._out(a, scalar)

    # -- time -------------------------------------------------------------------------------

    def time(self, s: ArrayLike) -> FloatArray:
        """Seconds from the start of the lap to arc length ``s``: ``t(s) = int_0^s ds / v``.

        Lift: ``s / v_lift``. Free fall: the table of times at equal arc-length steps plus a
        5-point Gauss-Legendre rule from the last step to ``s``. Brakes, where
        ``v^2 = v_b^2 + k x``: ``t = t_b + 2 (v - v_b) / k``.
        """
        ss, scalar = self._arc_lengths(s)
        t = ss / self.lift_speed
        fall = (ss >= self.top) & (ss < self.brake_start)
        if np.any(fall):
            t[fall] = self._fall_time(ss[fall])
        braking = ss >= self.brake_start
        if np.any(braking):
            x = ss[braking] - self.brake_start
            if self._brake_k == 0.0:
                t[braking] = self._brake_time + x / self._brake_entry
            else:
                v = np.sqrt(np.maximum(self._brake_entry**2 + self._brake_k * x, 0.0))
                t[braking] = self._brake_time + 2.0 * (v - self._brake_entry) / self._brake_k
        return self._out(t, scalar)

    def _fall_time(self, s: FloatArray) -> FloatArray:
        k = np.clip(np.searchsorted(self._fall_s, s, side="right") - 1, 0, self._fall_s.size - 2)
        start = self._fall_s[k]
        rest = gauss_legendre(lambda x: 1.0 / self._free_speed(x), start, s, n=5)
        return self._fall_t[k] + np.asarray(rest)

    def distance(self, t: ArrayLike) -> FloatArray:
        """Arc length ``s`` reached at time ``t`` (seconds, ``>= 0``), within its lap.

        The inverse of :meth:`time`; a time past one lap continues on the next lap (``t``
        modulo :attr:`lap_time`). In free fall, Newton's method on ``t(s) = t``,
        ``s <- s - (t(s) - t) v(s)``, from the table's linear interpolation.
        """
        times = require_finite(as_float_array(t, "t"), "t")
        if times.ndim > 1:
            raise ValueError(f"t must be a number or a 1-D array; got shape {times.shape}.")
        scalar = times.ndim == 0
        times = np.atleast_1d(times)
        if np.any(times < 0):
            raise ValueError(
                f"t must be non-negative (seconds since the start); got {times.min():g}."
            )
        lap = np.mod(times, self.lap_time)
        s = np.minimum(lap * self.lift_speed, self.top)
        fall = (lap >= self._fall_t[0]) & (lap < self._brake_time)
        if np.any(fall):
            s[fall] = self._fall_distance(lap[fall])
        braking = lap >= self._brake_time
        if np.any(braking):
            dt = lap[braking] - self._brake_time
            if self._brake_k == 0.0:
                x = self._brake_entry * dt
            else:
                v = self._brake_entry + 0.5 * self._brake_k * dt
                x = (np.maximum(v, 0.0) ** 2 - self._brake_entry**2) / self._brake_k
            s[braking] = np.minimum(self.brake_start + x, self.length)
        return self._out(s, scalar)

    def _fall_distance(self, t: FloatArray) -> FloatArray:
        k = np.clip(np.searchsorted(self._fall_t, t, side="right") - 1, 0, self._fall_t.size - 2)
        lo, hi = self._fall_s[k], self._fall_s[k + 1]
        f = (t - self._fall_t[k]) / (self._fall_t[k + 1] - self._fall_t[k])
        s = lo + f * (hi - lo)
        for _ in range(_NEWTON_STEPS):
            residual = self._fall_time(s) - t
            s = np.clip(s - residual * self._free_speed(s), lo, hi)
            if np.all(np.abs(residual) <= 1e-13 * self.lap_time):
                break
        return s

    # -- orientation and forces -------------------------------------------------------------

    def frames(self, s: ArrayLike) -> Frames:
        """The cart's frames at arc lengths ``s`` (see :func:`cart_frames`).

        Where the rider is firmly pressed the up is exactly along the felt acceleration
        across the track, on the side of the lap's own table (tracked from the station);
        where the felt acceleration is feeble, the table's up. So the answer does not depend
        on which ``s`` are asked for, nor on their order.
        """
        ss, scalar = self._arc_lengths(s)
        u = np.asarray(self.arc.parameter(ss), dtype=float)
        tangent, kappa_n, v, g = _track_samples(self.track, u, self.speed(ss), self.g)
        # Firm samples take the side of the felt direction nearer to the lap table's up;
        # feeble ones take the table's up, interpolated between its two nearest entries.
        position = ss / self.length * (len(self._up_table) - 1)
        k = np.minimum(position.astype(int), len(self._up_table) - 2)
        w = (position - k)[:, None]
        table = (1 - w) * self._up_table[k] + w * self._up_table[k + 1]
        table -= _dot(table, tangent)[:, None] * tangent
        table /= np.linalg.norm(table, axis=1)[:, None]
        across = _felt_across(tangent, kappa_n, v, g)
        size = np.linalg.norm(across, axis=1)
        firm = size >= FEEBLE * g
        side = np.where(_dot(across, table) < 0, -1.0, 1.0)
        direction = across / np.where(firm, size, 1.0)[:, None]
        up = np.where(firm[:, None], side[:, None] * direction, table)
        points = np.atleast_2d(self.track(u))
        right = np.cross(tangent, up)
        if scalar:
            return Frames(tangent[0], up[0], right[0], points[0], u[0])
        return Frames(tangent, up, right, points, u)

    def felt(self, s: ArrayLike) -> FloatArray:
        """The felt acceleration ``(dv/dt) T + v^2 kappa N + g z`` at arc lengths ``s``."""
        ss, scalar = self._arc_lengths(s)
        u = np.asarray(self.arc.parameter(ss), dtype=float)
        f = felt_acceleration(self.track, u, self.speed(ss), self.acceleration(ss), self.g)
        return self._out(np.atleast_2d(f), scalar)

    def g_forces(self, s: ArrayLike, frames: Frames | None = None) -> FloatArray:
        """The felt acceleration along the cart's axes, in g: ``(forward, up, right)``.

        ``forward`` pushes the rider back into the seat when positive (speeding up), ``up``
        through the seat (1 at rest, above 1 in a dip or a loop, below 0 in airtime), ``right``
        sideways. In the cart's own frames ``right`` is zero: the track banks exactly. Pass
        other ``frames`` at the same ``s`` (an unbanked, upright cart) to see what banking
        saves the rider.

        Returns
        -------
        ``(n, 3)`` (or ``(3,)``) array of g-forces.
        """
        ss, scalar = self._arc_lengths(s)
        f = np.atleast_2d(self.felt(ss))
        axes = self.frames(ss) if frames is None else frames
        if not isinstance(axes, Frames) or np.atleast_2d(axes.tangent).shape != f.shape:
            raise ValueError(
                f"frames must be Frames with one frame per arc length ({len(ss)}); got "
                f"{type(axes).__name__}."
            )
        basis = (
            np.atleast_2d(axes.tangent),
            np.atleast_2d(axes.normal),
            np.atleast_2d(axes.binormal),
        )
        g = np.column_stack([_dot(f, e) for e in basis]) / self.g
        return self._out(g, scalar)

    def follow(self, fps: float = 30.0, duration: float | None = None) -> PathMotion:
        """The ride at the frame times ``t_k = k / fps``: positions, speeds and cart frames.

        ``duration`` defaults to one lap; a longer one continues on the next laps. Returns a
        :class:`motionlib.frames.PathMotion` (``times``, ``u``, ``s``, ``speed``, ``positions``,
        ``frames``, ``orientations``).
        """
        fps = _positive(fps, "fps", "frames per second")
        total = self.lap_time if duration is None else _positive(duration, "duration", "seconds")
        count = int(np.floor(total * fps * (1 + 1e-12))) + 1
        times = np.arange(count) / fps
        s = self.distance(times)
        cart = self.frames(s)
        return PathMotion(times, cart.u, s, self.speed(s), cart.positions, cart, cart.quaternions())

    def __repr__(self) -> str:
        return (
            f"Ride(length={self.length:.6g} m, top={self.top_height:.6g} m at s={self.top:.6g}, "
            f"brakes from s={self.brake_start:.6g}, lap {self.lap_time:.6g} s)"
        )
