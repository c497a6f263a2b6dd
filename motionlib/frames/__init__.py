"""Path following: moving frames along a curve, orientation along a path, following it in time.

An object (or a camera) that moves along a path needs, besides its position, an orientation at
every frame of the animation. This package builds that orientation the ways the lecture and
Parent's *Computer Animation*, section 3.4, describe, one submodule for each; every name below
is also available here (``from motionlib.frames import frenet``, ``frames.frenet``):

===========================  ================  ===================================================
name                         submodule         what
===========================  ================  ===================================================
:class:`Frames`              ``base``          what the constructions return: per sample a
                                               tangent, normal and binormal, as rotation
                                               matrices, camera matrices or quaternions
:data:`STRAIGHT_TOL`,        ``base``          where a curve counts as straight, two directions
:data:`PARALLEL_TOL`                           as parallel (no frame)
:func:`frenet`               ``frenet_frame``  the curve's own frame: tangent, normal, binormal,
                                               with curvature and torsion
:func:`normal_flips`         ``frenet_frame``  where the Frenet normal flips (inflections)
:func:`curvature`,           ``frenet_frame``  ``kappa`` and the vector ``kappa N`` (zero where
:func:`curvature_vector`                       straight)
:func:`rotation_minimizing`  ``rmf``           a frame that turns with the tangent but never
                                               twists about it (double reflection, Wang,
                                               Juttler, Zheng and Liu 2008)
:func:`roll_angle`           ``rmf``           compares two frames: the signed roll about the
                                               tangent from one normal to the other
:func:`center_of_interest`   ``look_at``       a camera that looks at a point, at another path,
                                               or ahead on its own path
:func:`from_tangent_up`      ``look_at``       a frame from a forward direction and an "up" per
                                               sample
:func:`bank`,                ``banking``       roll into turns, ``tan(phi) = v^2 kappa / g``
:func:`bank_angles`
:func:`smooth_path`          ``smoothing``     Parent's linear and cubic smoothing of noisy path
                                               points
:func:`convolve_path`,       ``smoothing``     smoothing by a convolution kernel (box, tent,
:func:`path_kernel`                            Gaussian): weighted neighbour averages
:func:`on_surface`,          ``height_field``  a path laid on a height field at a fixed height
:class:`HeightGrid`                            above it
:func:`follow_path`,         ``follow``        the whole pipeline: times, positions at a chosen
:class:`PathMotion`,                           speed, orientations (``ORIENTATIONS`` names the
:data:`ORIENTATIONS`                           choices)
===========================  ================  ===================================================

The private helpers that several submodules share (row-wise dot products and norms, a curve
sampled as ``(n, 3)`` arrays) live in ``_common``.

Conventions
-----------
All frames are **right-handed world frames**, stored as three unit vectors per sample: the
columns of :meth:`Frames.matrices` are ``(tangent, normal, binormal)`` and
``binormal = tangent x normal``. What the three columns mean depends on who made the frame:

=============================  ===========  ==============================  ===========
made by                        tangent      normal                          binormal
=============================  ===========  ==============================  ===========
:func:`frenet`                 ``P'/|P'|``  toward the centre of curvature  ``T x N``
:func:`rotation_minimizing`    ``P'/|P'|``  the carried reference vector    ``T x N``
:func:`center_of_interest`,    forward      up                              right
:func:`from_tangent_up`
=============================  ===========  ==============================  ===========

The rotation ``m = frames.matrices()[i]`` takes an object modelled with **+x forward, +y up and
+z to its right** into the world. An OpenGL-style camera (looking down its own -z, +y up, +x
right) uses :meth:`Frames.camera_matrices`. Parent's (u, v, w) camera frame is a *left-handed*
eye space (w the view direction, v up, u to the right); here the same three directions appear
as ``(binormal, normal, tangent)`` of a right-handed frame.

Curves are anything with ``curve(u)``, ``curve.derivative(u, order)`` and ``curve.domain``
(see :mod:`motionlib.curves`). Planar (2-D) curves are treated as lying in the plane z = 0.
"""

from .banking import bank, bank_angles
from .base import PARALLEL_TOL as PARALLEL_TOL
from .base import STRAIGHT_TOL as STRAIGHT_TOL
from .base import Frames
from .follow import ORIENTATIONS as ORIENTATIONS
from .follow import PathMotion, follow_path
from .frenet_frame import curvature, curvature_vector, frenet, normal_flips
from .height_field import HeightGrid, on_surface
from .look_at import center_of_interest, from_tangent_up
from .rmf import roll_angle, rotation_minimizing
from .smoothing import KERNELS as KERNELS
from .smoothing import convolve_path, path_kernel, smooth_path

# STRAIGHT_TOL, PARALLEL_TOL and ORIENTATIONS are public (re-exported above) but, as before the
# split, not part of ``import *``.
__all__ = [
    "Frames",
    "HeightGrid",
    "PathMotion",
    "bank",
    "bank_angles",
    "center_of_interest",
    "convolve_path",
    "curvature",
    "curvature_vector",
    "follow_path",
    "frenet",
    "from_tangent_up",
    "normal_flips",
    "on_surface",
    "path_kernel",
    "roll_angle",
    "rotation_minimizing",
    "smooth_path",
]
