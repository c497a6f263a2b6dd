"""The arc length of a curve: adaptive Gauss on its speed, segment by segment (Parent 3.2.1).

:func:`arc_length` integrates ``|P'(u)|`` between the curve's joins; the private
``_speed_leaves`` also makes edges where the curve stops and turns back, and is shared with
:class:`~motionlib.arclength.ArcLength`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validate import FloatArray, as_parameter
from ._common import (
    _MAX_DEPTH,
    _breakpoints,
    _check_curve,
    _derivative,
    _domain,
    _speed,
    _tolerance,
)
from .quadrature import _adaptive, _Leaves, _legendre, _rule

#: Nodes of the Gauss rule :func:`arc_length` uses: the speed of a curve is analytic inside a
#: segment, where rules of high order converge fastest.
ARC_LENGTH_NODES = 25
#: Passes of the search for places where a curve stops and turns back (see _speed_leaves).
_STOP_ROUNDS = 4
#: How far inside an interval (a fraction of its width) its end tangents are compared.
_STOP_INSET = 1e-6
#: Nodes of the rule that looks inside an interval's end slivers (see _blind_slivers).
_SLIVER_NODES = 5
#: An interval whose speed just inside an end is below this share of its mean speed is
#: looked into at its ends (see _blind_slivers).
_SLOW_END = 0.1


def arc_length(
    curve: Any, u0: float | None = None, u1: float | None = None, tol: float = 1e-10
) -> float:
    """The arc length of ``curve`` from ``u0`` to ``u1`` (default: its whole domain).

    .. math:: s = \\int_{u_0}^{u_1} \\lVert P'(u) \\rVert \\, du

    by :func:`adaptive_gauss` with ``n = ARC_LENGTH_NODES``, segment by segment between
    ``curve.breakpoints`` (the speed is smooth inside a segment), to a relative tolerance
    ``tol``.
    """
    _check_curve(curve)
    lo, hi = _domain(curve)
    start = lo if u0 is None else float(as_parameter(u0, "u0", (lo, hi))[0][0])
    end = hi if u1 is None else float(as_parameter(u1, "u1", (lo, hi))[0][0])
    if end < start:
        raise ValueError(f"u0 must not exceed u1; got u0 = {start:g} > u1 = {end:g}.")
    tol = _tolerance(tol)
    if start == end:
        return 0.0
    leaves = _speed_leaves(curve, _breakpoints(curve, start, end), tol, ARC_LENGTH_NODES)
    return float(np.sum(leaves.fine))


def _speed_leaves(curve: Any, edges: FloatArray, tol: float, n: int) -> _Leaves:
    """:func:`_adaptive` on the speed of a curve, with the places where the curve stops as edges.

    Where a curve stops and turns back (a cusp, or a line that reverses), ``P'`` passes
    through zero and the speed ``|P'|`` has a kink. Gauss rules converge slowly there, their
    two estimates can agree by accident, and in the sliver between an interval's end and its
    first node no node sees the kink at all. So after each pass the tangent is compared at
    check points of every interval (just inside both ends, the first and last nodes, the
    quarter points); where it turns back between two of them (a negative dot product), the
    turning point, where ``P'(u) . P'(a) = 0``, is found by bisection and becomes an edge,
    and the pass is repeated. On the pieces between stops the speed is smooth again.

    A curve can also nearly stop without turning back, within such a sliver (it swings round
    and creeps the last little way, say). So an interval whose speed just inside an end is
    below :data:`_SLOW_END` of its mean speed is integrated once more in pieces, its end
    slivers by rules of their own (:func:`_blind_slivers`); where that disagrees by more than
    the tolerance allows, the slivers become intervals of their own, whose nodes see inside.
    """
    speed = lambda u: _speed(curve, u)  # noqa: E731
    x, _ = _legendre(n)
    node = 0.5 * (1.0 + x[0])  # the first node's fraction of its interval
    checks = np.array([_STOP_INSET, node, 0.25, 0.5, 0.75, 1.0 - node, 1.0 - _STOP_INSET])
    evaluations = 0
    for round_ in range(_STOP_ROUNDS):
        leaves = _adaptive(speed, edges, tol, n)
        evaluations += leaves.evaluations
        if round_ == _STOP_ROUNDS - 1:
            break
        u = leaves.lo[:, None] + (leaves.hi - leaves.lo)[:, None] * checks
        tangents = _derivative(curve, u.ravel()).reshape(*u.shape, -1)
        evaluations += u.size
        turned = np.einsum("ijk,ijk->ij", tangents[:, :-1], tangents[:, 1:]) < 0
        # A near-stop in a sliver keeps the speed just inside that end low (analytic
        # elsewhere, the speed of a polynomial curve varies fast only near such a stop).
        end_speed = np.linalg.norm(tangents[:, [0, -1]], axis=-1).min(axis=1)
        mean_speed = np.abs(leaves.fine) / (leaves.hi - leaves.lo)
        slow = np.flatnonzero(end_speed < _SLOW_END * mean_speed)
        slivers, spent = _blind_slivers(speed, leaves, slow, node, tol, n)
        evaluations += spent
        if not turned.any() and slivers.size == 0:
            break
        if slivers.size:
            edges = np.union1d(edges, slivers)
        if not turned.any():
            continue
        leaf, cell = np.nonzero(turned)
        lo, hi, reference = u[leaf, cell], u[leaf, cell + 1], tangents[leaf, cell]
        for _ in range(_MAX_DEPTH):  # bisection for the sign change of P'(u) . P'(lo)
            mid = 0.5 * (lo + hi)
            ahead = np.einsum("ij,ij->i", _derivative(curve, mid), reference) > 0
            lo, hi = np.where(ahead, mid, lo), np.where(ahead, hi, mid)
        evaluations += _MAX_DEPTH * lo.size
        edges = np.union1d(edges, 0.5 * (lo + hi))
    return leaves._replace(evaluations=evaluations)


def _blind_slivers(
    speed: Any, leaves: _Leaves, which: np.ndarray, node: float, tol: float, n: int
) -> tuple[FloatArray, int]:
    """New edges that cut off the end slivers of intervals whose rule missed something there.

    For each interval ``[a, b]`` (width ``h``) of ``leaves`` numbered in ``which``, the sum of
    the ``n``-point rule on its halves is compared with the sum of a
    :data:`_SLIVER_NODES`-point rule on ``[a, a + node h]`` and on ``[b - node h, b]``
    (``node``: the fraction of the first node, before which the rule sees nothing) and the
    ``n``-point rule on each half of what lies between. Where the differences add up to more
    than half the tolerance of the whole, the intervals with the largest are cut at
    ``a + node h`` and ``b - node h``. Returns those edges and the evaluations spent.
    """
    if which.size == 0:
        return np.empty(0), 0
    lo, hi, fine = leaves.lo[which], leaves.hi[which], leaves.fine[which]
    cut = node * (hi - lo)
    ends, _ = _rule(
        speed, np.concatenate([lo, hi - cut]), np.concatenate([lo + cut, hi]), _SLIVER_NODES
    )
    mid = 0.5 * (lo + hi)
    halves, _ = _rule(speed, np.concatenate([lo + cut, mid]), np.concatenate([mid, hi - cut]), n)
    pieces = ends[: lo.size] + ends[lo.size :] + halves[: lo.size] + halves[lo.size :]
    spent = lo.size * 2 * (_SLIVER_NODES + n)
    difference = np.abs(pieces - fine)
    budget = 0.5 * tol * float(np.sum(np.abs(leaves.fine)))
    total = float(np.sum(difference))
    if total <= budget:
        return np.empty(0), spent
    order = np.argsort(difference)[::-1]
    remaining = total - np.cumsum(difference[order])
    count = int(np.argmax(remaining <= budget)) + 1 if remaining[-1] <= budget else order.size
    chosen = order[:count]
    return np.concatenate([lo[chosen] + cut[chosen], hi[chosen] - cut[chosen]]), spent
