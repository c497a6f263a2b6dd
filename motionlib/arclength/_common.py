"""Helpers every submodule of :mod:`motionlib.arclength` shares.

Reading a curve (its domain, its derivatives, its speed, its joins), checking a tolerance, and
the two limits of the adaptive rules.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import FloatArray, as_float_array, as_scalar, require_finite
from ..curves.base import is_curve

#: Differences this many machine epsilons of an interval's integral are rounding, not error:
#: an interval whose two estimates agree this well is accepted whatever the tolerance.
_ROUNDING = 64 * np.finfo(float).eps
#: Subdivision levels of the adaptive rules; 2**-60 of an interval is below double precision.
_MAX_DEPTH = 60


def _check_curve(curve: Any) -> None:
    if not is_curve(curve):
        raise ValueError(
            "curve must be a curve: an object with curve(u), curve.derivative(u, order) and "
            f"curve.domain; got {type(curve).__name__}."
        )


def _domain(curve: Any) -> tuple[float, float]:
    domain = require_finite(as_float_array(curve.domain, "curve.domain"), "curve.domain")
    if domain.shape != (2,) or not domain[0] < domain[1]:
        raise ValueError(
            f"curve.domain must be a pair (u_min, u_max) with u_min < u_max; got {curve.domain!r}."
        )
    return float(domain[0]), float(domain[1])


def _derivative(curve: Any, u: FloatArray, order: int = 1) -> FloatArray:
    """``curve.derivative(u, order)`` as an ``(n, d)`` array, checked."""
    values = np.asarray(curve.derivative(u, order), dtype=float)
    if values.ndim == 1 and u.size == 1:
        values = values[np.newaxis]
    if values.ndim != 2 or values.shape[0] != u.size:
        raise ValueError(
            f"curve.derivative(u, {order}) must return an (n, d) array for n = {u.size} "
            f"parameters; got shape {values.shape}."
        )
    return require_finite(values, f"curve.derivative(u, {order})")


#: Below this squared speed, ``|P'|^2`` has lost digits to underflow (subnormal numbers).
_TINY_SQUARE = 1e-290


def _speed(curve: Any, u: FloatArray) -> FloatArray:
    """``|P'(u)|``; scaled where squaring would underflow (a curve of size 1e-160, say)."""
    d = _derivative(curve, u)
    squared = np.einsum("ij,ij->i", d, d)
    tiny = squared < _TINY_SQUARE
    if tiny.any():
        small = d[tiny]
        scale = np.max(np.abs(small), axis=1)
        scaled = np.divide(
            small, scale[:, None], out=np.zeros_like(small), where=scale[:, None] > 0
        )
        speed = np.sqrt(squared)
        speed[tiny] = scale * np.sqrt(np.einsum("ij,ij->i", scaled, scaled))
        return speed
    return np.sqrt(squared)


def _breakpoints(curve: Any, lo: float, hi: float) -> FloatArray:
    """The curve's joins strictly inside ``(lo, hi)``, with ``lo`` and ``hi`` at the ends."""
    joins = getattr(curve, "breakpoints", None)
    inner = np.empty(0)
    if joins is not None:
        joins = require_finite(as_float_array(joins, "curve.breakpoints"), "curve.breakpoints")
        if joins.ndim != 1:
            raise ValueError(
                f"curve.breakpoints must be a 1-D array of parameters; got shape {joins.shape}."
            )
        inner = np.unique(joins[(joins > lo) & (joins < hi)])
    return np.concatenate([[lo], inner, [hi]])


def _tolerance(tol: Any) -> float:
    value = as_scalar(tol, "tol")
    if not value > 0:
        raise ValueError(f"tol must be a positive relative tolerance such as 1e-10; got {value:g}.")
    return value
