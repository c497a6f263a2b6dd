"""Smoothing noisy path points by averaging each with its neighbours (Parent 3.4)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .._validate import FloatArray, as_points


def smooth_path(
    points: ArrayLike, method: str = "linear", iterations: int = 1, closed: bool = False
) -> FloatArray:
    """Smooth noisy path points by averaging each with its neighbours (Parent 3.4).

    Each pass moves every point halfway toward a value interpolated from its neighbours:

    * ``"linear"``: toward the midpoint of its two neighbours,

      .. math:: P'_i = \\tfrac12 P_i + \\tfrac12 \\cdot \\tfrac{P_{i-1} + P_{i+1}}{2}
                     = \\tfrac14 (P_{i-1} + 2 P_i + P_{i+1});

    * ``"cubic"``: toward the cubic through ``P_{i-2}, P_{i-1}, P_{i+1}, P_{i+2}`` evaluated
      where ``P_i`` sits,

      .. math:: C_i = \\tfrac16 (-P_{i-2} + 4 P_{i-1} + 4 P_{i+1} - P_{i+2}), \\quad
                P'_i = \\tfrac12 (P_i + C_i).

    Ends of an open path: the first and last points stay where the animator put them; with the
    cubic, the second point uses the parabola through ``P_0, P_2, P_3`` at ``P_1``'s place,
    ``(P_0 + 3 P_2 - P_3) / 3`` (and the second-to-last point likewise). A closed path wraps
    around. A straight, evenly spaced path is left unchanged by both methods (and a cubic one
    by ``"cubic"``).

    Parameters
    ----------
    points : ``(n, d)`` path points; at least 3 (linear) or 4 (cubic), 5 for a closed cubic.
    method : ``"linear"`` or ``"cubic"``.
    iterations : number of passes (0 returns a copy).
    closed : the path is a loop (the last point connects back to the first, not repeated).
    """
    if method not in ("linear", "cubic"):
        raise ValueError(f"method must be 'linear' or 'cubic'; got {method!r}.")
    if not isinstance(closed, (bool, np.bool_)):
        raise ValueError(f"closed must be True or False; got {closed!r}.")
    needed = 3 if method == "linear" else (5 if closed else 4)
    p = as_points(points, "points", min_count=needed).copy()
    if (
        isinstance(iterations, bool)
        or not isinstance(iterations, (int, np.integer))
        or iterations < 0
    ):
        raise ValueError(f"iterations must be a non-negative integer; got {iterations!r}.")
    step = _smooth_linear if method == "linear" else _smooth_cubic
    for _ in range(int(iterations)):
        p = step(p, bool(closed))
    return p


def _smooth_linear(p: FloatArray, closed: bool) -> FloatArray:
    if closed:
        return (np.roll(p, 1, axis=0) + 2 * p + np.roll(p, -1, axis=0)) / 4
    out = p.copy()
    out[1:-1] = (p[:-2] + 2 * p[1:-1] + p[2:]) / 4
    return out


def _smooth_cubic(p: FloatArray, closed: bool) -> FloatArray:
    if closed:
        c = (
            -np.roll(p, 2, axis=0)
            + 4 * np.roll(p, 1, axis=0)
            + 4 * np.roll(p, -1, axis=0)
            - np.roll(p, -2, axis=0)
        ) / 6
        return (p + c) / 2
    out = p.copy()
    out[2:-2] = (p[2:-2] + (-p[:-4] + 4 * p[1:-3] + 4 * p[3:-1] - p[4:]) / 6) / 2
    out[1] = (p[1] + (p[0] + 3 * p[2] - p[3]) / 3) / 2
    out[-2] = (p[-2] + (p[-1] + 3 * p[-3] - p[-4]) / 3) / 2
    return out


#: The kernels of :func:`path_kernel`, by name.
KERNELS = ("box", "tent", "gaussian")


def path_kernel(kernel: str = "tent", half_width: int = 2) -> FloatArray:
    """The weights of a discrete smoothing kernel, offsets ``-h .. h``, summing to 1 (Parent 3.4).

    For offsets :math:`k = -h, \\dots, h` (``h = half_width``) the weights are, before they are
    divided by their sum,

    * ``"box"``: :math:`w_k = 1` (a plain average of :math:`2h + 1` points);
    * ``"tent"``: :math:`w_k = h + 1 - |k|` (``h = 1`` gives ``(1, 2, 1) / 4``, the linear
      smoothing of :func:`smooth_path`);
    * ``"gaussian"``: :math:`w_k = \\exp(-k^2 / (2\\sigma^2))` with :math:`\\sigma = h / 2`.

    Parent (*Computer Animation*, 3.4, "smoothing with convolution kernels") smooths a path by
    convolving it with such a kernel: each point becomes the weighted average of its
    neighbours.

    Returns
    -------
    ``(2 h + 1,)`` weights, symmetric, positive, summing to 1.
    """
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be one of {', '.join(map(repr, KERNELS))}; got {kernel!r}.")
    if (
        isinstance(half_width, bool)
        or not isinstance(half_width, (int, np.integer))
        or half_width < 1
    ):
        raise ValueError(f"half_width must be a positive integer; got {half_width!r}.")
    h = int(half_width)
    k = np.arange(-h, h + 1, dtype=float)
    if kernel == "box":
        w = np.ones_like(k)
    elif kernel == "tent":
        w = h + 1 - np.abs(k)
    else:
        w = np.exp(-(k**2) / (2 * (h / 2) ** 2))
    return w / w.sum()


def convolve_path(
    points: ArrayLike, kernel: str = "tent", half_width: int = 2, closed: bool = False
) -> FloatArray:
    """Smooth path points by convolving them with a kernel (Parent 3.4): weighted neighbour averages.

    .. math:: P'_i = \\sum_{k=-h}^{h} w_k\\, P_{i+k}, \\qquad \\sum_k w_k = 1,

    with the weights of :func:`path_kernel`. A closed path wraps around. On an open path the
    kernel is narrowed symmetrically near the ends: point ``i`` averages only the offsets
    :math:`|k| \\le \\min(i, n - 1 - i)`, with the remaining weights divided by their sum. So the
    first and last points stay where the animator put them, and a straight, evenly spaced path
    is left unchanged everywhere (a symmetric average of evenly spaced collinear points is the
    middle one).

    Parameters
    ----------
    points : ``(n, d)`` path points, at least 3 (a closed path: at least ``2 h + 1``).
    kernel : ``"box"``, ``"tent"`` or ``"gaussian"`` (see :func:`path_kernel`).
    half_width : ``h``, the number of neighbours on each side.
    closed : the path is a loop (the last point connects back to the first, not repeated).

    Returns
    -------
    ``(n, d)`` smoothed points.
    """
    w = path_kernel(kernel, half_width)
    if not isinstance(closed, (bool, np.bool_)):
        raise ValueError(f"closed must be True or False; got {closed!r}.")
    h = (w.size - 1) // 2
    p = as_points(points, "points", min_count=2 * h + 1 if closed else 3)
    n = len(p)
    offsets = np.arange(-h, h + 1)
    index = np.arange(n)[:, None] + offsets[None, :]
    if closed:
        return np.einsum("k,nkd->nd", w, p[index % n])
    reach = np.minimum(np.arange(n), n - 1 - np.arange(n))
    weights = np.where(np.abs(offsets)[None, :] <= reach[:, None], w[None, :], 0.0)
    weights /= weights.sum(axis=1, keepdims=True)
    return np.einsum("nk,nkd->nd", weights, p[np.clip(index, 0, n - 1)])
