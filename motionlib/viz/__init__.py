"""Plots, slider explorers and animations that the lessons share.

The helpers every lesson uses live here (:func:`animation_html`, :func:`explore` and
:func:`explorer` (a figure built once, updated in place, live on an ipympl canvas in JupyterLab),
the slider factories, :func:`figure`); each lesson's own pictures live in a submodule, reachable as an
attribute after ``from motionlib import viz``:

- ``viz.interpolation`` (Lesson 1), ``viz.arclength`` (Lesson 2), ``viz.rotation`` (Lesson 3),
  ``viz.paths`` (Lesson 4), ``viz.easing`` (Lesson 5).
"""

from __future__ import annotations

import importlib
from types import ModuleType

from ._common import (
    COLORS,
    animation_html,
    explore,
    figure,
    float_slider,
    int_slider,
    plot_curve,
    plot_polygon,
)
from ._explorer import Draggable, LivePanel, explorer, live_mode

_SUBMODULES = ("interpolation", "arclength", "rotation", "paths", "easing")

__all__ = [
    "COLORS",
    "Draggable",
    "LivePanel",
    "animation_html",
    "explore",
    "explorer",
    "figure",
    "float_slider",
    "int_slider",
    "live_mode",
    "plot_curve",
    "plot_polygon",
]


def __getattr__(name: str) -> ModuleType:
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
