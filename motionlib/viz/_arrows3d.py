"""3-D arrows drawn as line segments, so that an explorer can move them in place.

``Axes3D.quiver`` builds a new collection for every arrow it draws; an explorer that updates its
artists instead keeps one :class:`~mpl_toolkits.mplot3d.art3d.Line3DCollection` per arrow and
gives it new segments (:meth:`Arrow3D.move`). An arrow is its shaft from ``start`` to
``start + vector`` and a head of four short lines from the tip, in two perpendicular planes
through the shaft, so that the head reads from any angle the view is turned to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from mpl_toolkits.mplot3d.art3d import Line3DCollection
from numpy.typing import ArrayLike

from .._validate import FloatArray

#: Half the opening angle of an arrow's head (radians).
HEAD_ANGLE = np.radians(18.0)


def arrow_segments(start: ArrayLike, vector: ArrayLike, ratio: float = 0.12) -> FloatArray:
    """The five segments of one 3-D arrow: the shaft, then four lines of its head.

    With :math:`\\hat d = v / |v|` and two unit vectors :math:`w_1, w_2` perpendicular to it and
    to each other, the head lines run from the tip :math:`s + v` to

    .. math:: s + v - r|v|\\,\\hat d \\pm r|v|\\tan(18°)\\, w_k

    (``ratio`` :math:`r` is the head's length as a fraction of the arrow's). A zero vector
    gives five segments of zero length at ``start`` (nothing shows).

    Returns
    -------
    (5, 2, 3) array of segments.
    """
    s = np.asarray(start, dtype=float)
    v = np.asarray(vector, dtype=float)
    tip = s + v
    length = float(np.linalg.norm(v))
    if length == 0.0:
        return np.broadcast_to(s, (5, 2, 3)).copy()
    d = v / length
    helper = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    w1 = np.cross(d, helper)
    w1 /= np.linalg.norm(w1)
    w2 = np.cross(d, w1)
    back = tip - ratio * length * d
    spread = ratio * length * np.tan(HEAD_ANGLE)
    ends = back + spread * np.array([w1, -w1, w2, -w2])
    heads = np.stack([np.broadcast_to(tip, ends.shape), ends], axis=1)
    return np.concatenate([[[s, tip]], heads])


@dataclass
class Arrow3D:
    """One arrow on 3-D axes: its collection and the head ratio it was drawn with."""

    lines: Line3DCollection
    ratio: float = 0.12

    def move(self, start: ArrayLike, vector: ArrayLike) -> None:
        """Redraw the arrow from ``start`` along ``vector`` (the same artist, new segments)."""
        self.lines.set_segments(arrow_segments(start, vector, self.ratio))


def arrow3d(
    ax,
    start: ArrayLike,
    vector: ArrayLike,
    color: str,
    label: str | None = None,
    lw: float = 2.0,
    ratio: float = 0.12,
) -> Arrow3D:
    """Add an arrow from ``start`` along ``vector`` to 3-D axes (its label shows in a legend)."""
    lines = Line3DCollection(arrow_segments(start, vector, ratio), colors=color, lw=lw, label=label)
    ax.add_collection3d(lines)
    return Arrow3D(lines, ratio)
