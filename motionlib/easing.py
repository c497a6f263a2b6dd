"""Speed control: distance-time functions, ease-in and ease-out (Parent 3.2.2-3.2.5).

A distance-time function ``s(t)`` says how far along a curve (as a fraction of its arc
length) an object is at time ``t``, both normalized to ``[0, 1]``: ``s(0) = 0``, ``s(1) = 1``,
and ``s`` never decreases (the object never backs up) nor jumps. Composed with the
arc-length inverse ``u(s)`` of :mod:`motionlib.arclength`, it moves an object along a path
with the speed the animator wants.

Every function here is an object ``e`` with ``e(t)`` (the distance), ``e.velocity(t)`` and
``e.acceleration(t)``: a scalar ``t`` gives a float, an array gives an array; ``t`` outside
``[0, 1]`` is a ``ValueError``. Where a function is pieced together, velocity and
acceleration at a join are those of the piece that starts there.

================================  =================================================================
``Linear``                        constant speed, ``s = t``
``Sine``                          ``(sin(pi t - pi/2) + 1) / 2``: ease in and out
``SinusoidalPieces(k1, k2)``      sine ease-in to ``k1``, constant speed, sine ease-out from ``k2``
``ConstantAcceleration(t1, t2)``  parabolic ease-in/ease-out
``Cubic(v0, v1)``                 one cubic with end velocities ``v0`` and ``v1``
``FromVelocity(times, v)``        integrated from a velocity-time curve, normalized
``DistanceTime(times, d)``        a monotone fit to position-time pairs
================================  =================================================================
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import ArrayLike

from ._validate import FloatArray, as_float_array, as_parameter, as_scalar, require_finite

__all__ = [
    "ConstantAcceleration",
    "Cubic",
    "DistanceTime",
    "Easing",
    "FromVelocity",
    "Linear",
    "Sine",
    "SinusoidalPieces",
]

_HALF_PI = 0.5 * np.pi


class Easing(ABC):
    """A distance-time function on ``[0, 1]``: ``e(t)``, ``e.velocity(t)``, ``e.acceleration(t)``.

    Subclasses implement :meth:`_distance`, :meth:`_velocity` and :meth:`_acceleration` on a
    validated 1-D array of times in ``[0, 1]``.
    """

    domain = (0.0, 1.0)

    def __call__(self, t: ArrayLike) -> float | FloatArray:
        """The distance ``s(t)`` travelled by time ``t`` (fractions of the whole)."""
        return self._apply(self._distance, t)

    def velocity(self, t: ArrayLike) -> float | FloatArray:
        """``ds/dt`` at time ``t``."""
        return self._apply(self._velocity, t)

    def acceleration(self, t: ArrayLike) -> float | FloatArray:
        """``d^2 s/dt^2`` at time ``t``."""
        return self._apply(self._acceleration, t)

    def sample(self, n: int = 101) -> tuple[FloatArray, FloatArray]:
        """``n`` equally spaced times in ``[0, 1]`` and the distances there (for plotting)."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
            raise ValueError(f"n must be an integer of at least 2 samples; got {n!r}.")
        t = np.linspace(0.0, 1.0, int(n))
        return t, self._distance(t)

    @staticmethod
    def _apply(function, t: ArrayLike) -> float | FloatArray:
        tt, scalar = as_parameter(t, "t", (0.0, 1.0))
        values = function(tt)
        return float(values[0]) if scalar else values

    @abstractmethod
    def _distance(self, t: FloatArray) -> FloatArray: ...

    @abstractmethod
    def _velocity(self, t: FloatArray) -> FloatArray: ...

    @abstractmethod
    def _acceleration(self, t: FloatArray) -> FloatArray: ...

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class Linear(Easing):
    """No easing: constant speed, ``s(t) = t``."""

    def _distance(self, t: FloatArray) -> FloatArray:
        return t.copy()

    def _velocity(self, t: FloatArray) -> FloatArray:
        return np.ones_like(t)

    def _acceleration(self, t: FloatArray) -> FloatArray:
        return np.zeros_like(t)


class Sine(Easing):
    """Sine ease-in/ease-out: the part of the sine curve from its trough to its crest.

    .. math::
        s(t) = \\frac{\\sin(\\pi t - \\pi / 2) + 1}{2}, \\qquad
        v(t) = \\frac{\\pi}{2} \\sin(\\pi t), \\qquad a(t) = \\frac{\\pi^2}{2} \\cos(\\pi t)

    (Parent 3.2.3). It starts and ends at rest; the speed peaks at ``pi / 2`` at ``t = 1/2``.
    """

    def _distance(self, t: FloatArray) -> FloatArray:
        return 0.5 * (np.sin(np.pi * t - _HALF_PI) + 1.0)

    def _velocity(self, t: FloatArray) -> FloatArray:
        return _HALF_PI * np.sin(np.pi * t)

    def _acceleration(self, t: FloatArray) -> FloatArray:
        return 0.5 * np.pi**2 * np.cos(np.pi * t)


def _ordered_pair(first: float, second: float, names: tuple[str, str]) -> tuple[float, float]:
    a = as_scalar(first, names[0], 0.0, 1.0)
    b = as_scalar(second, names[1], 0.0, 1.0)
    if a > b:
        raise ValueError(
            f"{names[0]} must not exceed {names[1]} (0 <= {names[0]} <= {names[1]} <= 1); "
            f"got {names[0]} = {a:g} and {names[1]} = {b:g}."
        )
    return a, b


class SinusoidalPieces(Easing):
    """Sine ease-in up to ``k1``, constant speed, sine ease-out from ``k2`` (Parent 3.2.3).

    Velocity is a quarter sine wave rising from 0 on ``[0, k1]``, constant on ``[k1, k2]``
    and a quarter cosine wave falling to 0 on ``[k2, 1]``; the pieces of distance are

    .. math::
        s(t) = \\frac{1}{f} \\begin{cases}
            k_1 \\frac{2}{\\pi} \\left(\\sin\\left(\\frac{t}{k_1} \\frac{\\pi}{2} - \\frac{\\pi}{2}\\right) + 1\\right)
                & t < k_1 \\\\
            k_1 \\frac{2}{\\pi} + t - k_1 & k_1 \\le t \\le k_2 \\\\
            k_1 \\frac{2}{\\pi} + k_2 - k_1 + (1 - k_2) \\frac{2}{\\pi}
                \\sin\\left(\\frac{t - k_2}{1 - k_2} \\frac{\\pi}{2}\\right) & t > k_2
        \\end{cases}

    with the normalizer ``f = k1 2/pi + k2 - k1 + (1 - k2) 2/pi`` (the distance travelled
    before scaling), so that ``s(1) = 1``; the constant speed is ``1 / f``. Velocity and
    acceleration are continuous. ``k1 = 0`` or ``k2 = 1`` drop a piece; ``k1 = k2`` has no
    constant part; ``k1 = 0, k2 = 1`` is :class:`Linear`.
    """

    def __init__(self, k1: float = 0.3, k2: float = 0.7):
        self.k1, self.k2 = _ordered_pair(k1, k2, ("k1", "k2"))
        self.f = self.k1 * 2 / np.pi + self.k2 - self.k1 + (1 - self.k2) * 2 / np.pi

    def __repr__(self) -> str:
        return f"SinusoidalPieces(k1={self.k1:g}, k2={self.k2:g})"

    def _pieces(self, t: FloatArray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # A join belongs to the piece that starts there; a piece of length 0 never holds a t.
        first = t < self.k1
        last = t >= self.k2 if self.k2 < 1 else np.zeros(t.shape, dtype=bool)
        return first, ~(first | last), last

    # The pieces below are the formulas above with sin(x - pi/2) = -cos(x), which keeps the
    # velocity at the ends exactly 0. Each piece divides only by its own length, which is
    # positive whenever some t falls in it.

    def _distance(self, t: FloatArray) -> FloatArray:
        k1, k2 = self.k1, self.k2
        first, middle, last = self._pieces(t)
        s = np.empty_like(t)
        s[first] = k1 * 2 / np.pi * (1 - np.cos(t[first] / k1 * _HALF_PI))
        s[middle] = k1 * 2 / np.pi + t[middle] - k1
        s[last] = (
            k1 * 2 / np.pi
            + k2
            - k1
            + (1 - k2) * 2 / np.pi * np.sin((t[last] - k2) / (1 - k2) * _HALF_PI)
        )
        return s / self.f

    def _velocity(self, t: FloatArray) -> FloatArray:
        k1, k2 = self.k1, self.k2
        first, middle, last = self._pieces(t)
        v = np.empty_like(t)
        v[first] = np.sin(t[first] / k1 * _HALF_PI)
        v[middle] = 1.0
        # cos((t - k2) / (1 - k2) pi/2), written as a sine so that it is exactly 0 at t = 1
        v[last] = np.sin((1 - t[last]) / (1 - k2) * _HALF_PI)
        return v / self.f

    def _acceleration(self, t: FloatArray) -> FloatArray:
        k1, k2 = self.k1, self.k2
        first, middle, last = self._pieces(t)
        a = np.empty_like(t)
        a[first] = np.cos(t[first] / k1 * _HALF_PI) * _HALF_PI / k1
        a[middle] = 0.0
        a[last] = -np.sin((t[last] - k2) / (1 - k2) * _HALF_PI) * _HALF_PI / (1 - k2)
        return a / self.f


class ConstantAcceleration(Easing):
    """Parabolic ease-in/ease-out: constant acceleration to ``t1``, coasting, braking from ``t2``.

    The velocity ramps linearly from 0 to ``v0`` on ``[0, t1]``, stays ``v0`` to ``t2`` and
    ramps back to 0 at ``t = 1``; the area under it is 1 when

    .. math:: v_0 = \\frac{2}{1 + t_2 - t_1}

    and the distance is (Parent 3.2.3; the lecture's C code, corrected as in the slides' errata)

    .. math::
        s(t) = \\begin{cases}
            v_0 \\frac{t^2}{2 t_1} & t < t_1 \\\\
            v_0 \\frac{t_1}{2} + v_0 (t - t_1) & t_1 \\le t \\le t_2 \\\\
            v_0 \\frac{t_1}{2} + v_0 (t_2 - t_1) + v_0 (t - t_2)
                - v_0 \\frac{(t - t_2)^2}{2 (1 - t_2)} & t > t_2
        \\end{cases}

    The acceleration is ``v0 / t1``, 0 and ``-v0 / (1 - t2)`` on the three pieces.
    ``t1 = 0`` starts at full speed, ``t2 = 1`` ends at full speed, ``t1 = t2`` accelerates
    then brakes at once (a triangular velocity), ``t1 = 0, t2 = 1`` is :class:`Linear`.
    """

    def __init__(self, t1: float = 0.3, t2: float = 0.7):
        self.t1, self.t2 = _ordered_pair(t1, t2, ("t1", "t2"))
        self.v0 = 2.0 / (1.0 + self.t2 - self.t1)

    def __repr__(self) -> str:
        return f"ConstantAcceleration(t1={self.t1:g}, t2={self.t2:g})"

    def _pieces(self, t: FloatArray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # A join belongs to the piece that starts there; a piece of length 0 never holds a t.
        first = t < self.t1
        last = t >= self.t2 if self.t2 < 1 else np.zeros(t.shape, dtype=bool)
        return first, ~(first | last), last

    def _distance(self, t: FloatArray) -> FloatArray:
        t1, t2, v0 = self.t1, self.t2, self.v0
        first, middle, last = self._pieces(t)
        s = np.empty_like(t)
        s[first] = v0 * t[first] ** 2 / (2 * t1)
        s[middle] = v0 * t1 / 2 + v0 * (t[middle] - t1)
        tail = t[last] - t2
        s[last] = v0 * t1 / 2 + v0 * (t2 - t1) + v0 * tail - v0 * tail**2 / (2 * (1 - t2))
        return s

    def _velocity(self, t: FloatArray) -> FloatArray:
        t1, t2, v0 = self.t1, self.t2, self.v0
        first, middle, last = self._pieces(t)
        v = np.empty_like(t)
        v[first] = v0 * t[first] / t1
        v[middle] = v0
        v[last] = v0 * (1 - (t[last] - t2) / (1 - t2))
        return v

    def _acceleration(self, t: FloatArray) -> FloatArray:
        first, middle, last = self._pieces(t)
        a = np.empty_like(t)
        a[first] = self.v0 / self.t1 if first.any() else 0.0
        a[middle] = 0.0
        a[last] = -self.v0 / (1 - self.t2) if last.any() else 0.0
        return a


class Cubic(Easing):
    """One cubic ``s(t)`` from rest-or-not to rest-or-not: Hermite with end velocities.

    .. math::
        s(t) = (v_0 + v_1 - 2) t^3 + (3 - 2 v_0 - v_1) t^2 + v_0 t

    has ``s(0) = 0``, ``s(1) = 1``, ``s'(0) = v0`` and ``s'(1) = v1``; ``v0 = v1 = 0`` is
    ``3 t^2 - 2 t^3``, the lecture's "cubic interpolation of the distance with respect to
    time". End velocities that would make the cubic go backwards are rejected (the region
    of monotone cubics is Fritsch and Carlson's, 1980; ``v0 + v1 <= 3`` is always safe).
    """

    def __init__(self, v0: float = 0.0, v1: float = 0.0):
        self.v0 = as_scalar(v0, "v0", 0.0)
        self.v1 = as_scalar(v1, "v1", 0.0)
        self._c = np.array([self.v0 + self.v1 - 2, 3 - 2 * self.v0 - self.v1, self.v0, 0.0])
        # The velocity is a quadratic; its least value on [0, 1] is at an end or the vertex.
        a3, b2 = 3 * self._c[0], 2 * self._c[1]
        if a3 > 0:
            vertex = -b2 / (2 * a3)
            if 0 < vertex < 1 and np.polyval([a3, b2, self.v0], vertex) < 0:
                raise ValueError(
                    f"v0 = {self.v0:g} and v1 = {self.v1:g} make the cubic go backwards "
                    f"(its velocity is negative near t = {vertex:.3g}); choose smaller end "
                    "velocities, for instance v0 + v1 <= 3."
                )

    def __repr__(self) -> str:
        return f"Cubic(v0={self.v0:g}, v1={self.v1:g})"

    def _distance(self, t: FloatArray) -> FloatArray:
        return np.polyval(self._c, t)

    def _velocity(self, t: FloatArray) -> FloatArray:
        return np.polyval(np.polyder(self._c), t)

    def _acceleration(self, t: FloatArray) -> FloatArray:
        return np.polyval(np.polyder(self._c, 2), t)


def _key_times(times: ArrayLike) -> FloatArray:
    t = require_finite(as_float_array(times, "times"), "times")
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"times must be a 1-D array of at least 2 times; got shape {t.shape}.")
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0)) + 1
        raise ValueError(
            f"times must be strictly increasing; times[{i}] = {t[i]:g} does not come after "
            f"times[{i - 1}] = {t[i - 1]:g}."
        )
    return t


def _per_time(values: ArrayLike, name: str, times: FloatArray) -> FloatArray:
    v = require_finite(as_float_array(values, name), name)
    if v.shape != times.shape:
        raise ValueError(
            f"{name} must have one value per time ({times.size}); got shape {v.shape}."
        )
    return v


class _Keyed(Easing):
    """A distance-time function given in the animator's units: times ``T`` and distances ``D``.

    The normalized function is ``s(t) = (D(T_0 + t (T_n - T_0)) - D_0) / (D_n - D_0)``;
    :meth:`position` gives ``D(T)`` itself.
    """

    times: FloatArray
    duration: float
    total: float  # the distance covered, D(T_n) - D(T_0)
    start: float  # D(T_0)

    def _segments(self, T: FloatArray) -> tuple[np.ndarray, FloatArray]:
        index = np.clip(np.searchsorted(self.times, T, side="right") - 1, 0, self.times.size - 2)
        return index, T - self.times[index]

    @abstractmethod
    def _raw(self, T: FloatArray, order: int) -> FloatArray:
        """``d^order D / dT^order`` at raw times, measured from ``D(T_0)``."""

    def position(self, T: ArrayLike, order: int = 0) -> float | FloatArray:
        """Distance ``D(T)`` at the animator's times (``order=1``: speed, ``2``: acceleration)."""
        if order not in (0, 1, 2):
            raise ValueError(f"order must be 0, 1 or 2; got {order!r}.")
        TT, scalar = as_parameter(T, "T", (float(self.times[0]), float(self.times[-1])))
        values = self._raw(TT, order) + (self.start if order == 0 else 0.0)
        return float(values[0]) if scalar else values

    def _normalized(self, t: FloatArray, order: int) -> FloatArray:
        T = self.times[0] + t * self.duration
        return self._raw(T, order) * self.duration**order / self.total

    def _distance(self, t: FloatArray) -> FloatArray:
        return self._normalized(t, 0)

    def _velocity(self, t: FloatArray) -> FloatArray:
        return self._normalized(t, 1)

    def _acceleration(self, t: FloatArray) -> FloatArray:
        return self._normalized(t, 2)


class FromVelocity(_Keyed):
    """A distance-time function integrated from a velocity-time curve (Parent 3.2.4).

    The animator gives velocities ``v_i`` at times ``T_i``; the velocity is interpolated
    linearly between them and integrated exactly (a parabola on each interval):

    .. math:: D(T) = D(T_i) + v_i (T - T_i) + \\frac{v_{i+1} - v_i}{2 h_i} (T - T_i)^2

    Normalizing to total distance 1 scales every velocity by ``duration / total``
    (:attr:`scale`): the velocities the animator drew are only relative speeds, which is why
    "user-specified values on the velocity-time curve" give non-intuitive results.

    Parameters
    ----------
    times : (n,) strictly increasing times, n >= 2 (any units: seconds, frames).
    velocities : (n,) non-negative velocities there, not all zero.
    """

    def __init__(self, times: ArrayLike, velocities: ArrayLike):
        self.times = _key_times(times)
        self.velocities = _per_time(velocities, "velocities", self.times)
        if np.any(self.velocities < 0):
            i = int(np.argmax(self.velocities < 0))
            raise ValueError(
                "velocities must be non-negative (the object must not back up); "
                f"velocities[{i}] = {self.velocities[i]:g}."
            )
        h = np.diff(self.times)
        self._slope = np.diff(self.velocities) / h
        pieces = h * (self.velocities[:-1] + self.velocities[1:]) / 2
        self._cumulative = np.concatenate([[0.0], np.cumsum(pieces)])
        self.total = float(self._cumulative[-1])
        if not self.total > 0:
            raise ValueError("velocities must not all be zero: the object would never move.")
        self.start = 0.0
        self.duration = float(self.times[-1] - self.times[0])
        self.scale = self.duration / self.total

    def __repr__(self) -> str:
        return f"FromVelocity({self.times.size} keys, total={self.total:g})"

    def _raw(self, T: FloatArray, order: int) -> FloatArray:
        i, dT = self._segments(T)
        v, slope = self.velocities[i], self._slope[i]
        if order == 0:
            return self._cumulative[i] + v * dT + 0.5 * slope * dT**2
        if order == 1:
            return v + slope * dT
        return slope


def _pchip_tangents(h: FloatArray, delta: FloatArray) -> FloatArray:
    """Shape-preserving tangents (Fritsch and Butland 1984; Moler, *Numerical Computing with
    MATLAB*, 3.4) for data with interval widths ``h`` and slopes ``delta``.

    Interior: zero where the slopes on either side differ in sign or one is zero, else the
    weighted harmonic mean

    .. math:: \\frac{w_1 + w_2}{m_k} = \\frac{w_1}{\\delta_{k-1}} + \\frac{w_2}{\\delta_k},
              \\quad w_1 = 2 h_k + h_{k-1},\\; w_2 = h_k + 2 h_{k-1} ;

    ends: a three-point formula, cut back so the end interval stays monotone.
    """
    m = np.empty(delta.size + 1)
    if delta.size == 1:
        m[:] = delta[0]
        return m
    left, right = delta[:-1], delta[1:]
    w1 = 2 * h[1:] + h[:-1]
    w2 = h[1:] + 2 * h[:-1]
    same = left * right > 0
    with np.errstate(divide="ignore"):
        m[1:-1] = np.where(same, (w1 + w2) / (w1 / left + w2 / right), 0.0)

    def end(h0: float, h1: float, d0: float, d1: float) -> float:
        value = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
        if np.sign(value) != np.sign(d0):
            return 0.0
        if np.sign(d0) != np.sign(d1) and abs(value) > abs(3 * d0):
            return 3 * d0
        return value

    m[0] = end(h[0], h[1], delta[0], delta[1])
    m[-1] = end(h[-1], h[-2], delta[-1], delta[-2])
    return m


class DistanceTime(_Keyed):
    """A monotone distance-time curve through position-time pairs (Parent 3.2.5).

    The animator pins the distance travelled at chosen times, for instance the book's keys
    ``(0, A), (10, B), (35, C), (60, D)`` as frames and the arc lengths of ``A .. D`` along
    the path. A piecewise cubic Hermite curve through the pairs, with shape-preserving
    tangents (PCHIP: Fritsch and Carlson 1980, Fritsch and Butland 1984), never goes
    backwards where the keys do not, so the object never backs up and never overshoots a key.

    ``e(t)`` is the normalized function on ``[0, 1]``; :meth:`position` gives the distance at
    the animator's own times, and ``e.velocity(t) = position(T, 1) * duration / total``.

    Parameters
    ----------
    times : (n,) strictly increasing times, n >= 2.
    distances : (n,) non-decreasing distances, with the last larger than the first.
    """

    def __init__(self, times: ArrayLike, distances: ArrayLike):
        self.times = _key_times(times)
        self.distances = _per_time(distances, "distances", self.times)
        steps = np.diff(self.distances)
        if np.any(steps < 0):
            i = int(np.argmax(steps < 0)) + 1
            raise ValueError(
                "distances must be non-decreasing (the object must not back up); "
                f"distances[{i}] = {self.distances[i]:g} is less than "
                f"distances[{i - 1}] = {self.distances[i - 1]:g}."
            )
        self.total = float(self.distances[-1] - self.distances[0])
        if not self.total > 0:
            raise ValueError(
                "distances must increase from the first key to the last; all are "
                f"{self.distances[0]:g}, so the object would never move."
            )
        # A rise within the distances' own rounding (or below the smallest normal float) is not
        # a motion: normalizing by it overflows and the ease loses its ends.
        noise = max(64 * np.finfo(float).eps * float(np.max(np.abs(self.distances))),
                    np.finfo(float).tiny)  # fmt: skip
        if self.total <= noise:
            raise ValueError(
                "distances must increase from the first key to the last by more than their "
                f"rounding; they rise by only {self.total:g} (from {self.distances[0]:g})."
            )
        self.start = float(self.distances[0])
        self.duration = float(self.times[-1] - self.times[0])
        h = np.diff(self.times)
        self.tangents = _pchip_tangents(h, steps / h)
        # Power coefficients in T - T_i of each Hermite piece, from the distances above D_0.
        d0 = self.distances[:-1] - self.start
        m0, m1, delta = self.tangents[:-1], self.tangents[1:], steps / h
        self._c = np.stack([(m0 + m1 - 2 * delta) / h**2, (3 * delta - 2 * m0 - m1) / h, m0, d0])

    def __repr__(self) -> str:
        return f"DistanceTime({self.times.size} keys, total={self.total:g})"

    def _raw(self, T: FloatArray, order: int) -> FloatArray:
        i, dT = self._segments(T)
        c3, c2, c1, c0 = self._c[:, i]
        if order == 0:
            return ((c3 * dT + c2) * dT + c1) * dT + c0
        if order == 1:
            return (3 * c3 * dT + 2 * c2) * dT + c1
        return 6 * c3 * dT + 2 * c2
