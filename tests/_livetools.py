"""Helpers for the tests of live explorers (``MOTIONLIB_VIZ=live``): the mouse, fresh builds.

``pixels`` is :func:`_viztools.pixels`, here too so that a live test imports one module.
"""

import os

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from _viztools import pixels
from matplotlib.backend_bases import MouseEvent


def turn_view(fig, ax, by=(60.0, 25.0), steps: int = 4):
    """Drag the left button across 3-D axes from their centre by ``by`` pixels, as a student
    turning the view does; returns the view ``(elev, azim)`` afterwards."""
    canvas = fig.canvas
    pixels(fig)  # lay out the axes, as the browser's first draw does
    a = ax.transAxes.transform([0.5, 0.5])
    b = a + np.asarray(by)
    MouseEvent("button_press_event", canvas, *a, button=1)._process()
    for f in np.linspace(0, 1, steps + 1)[1:]:
        MouseEvent("motion_notify_event", canvas, *(a + f * (b - a)), button=1)._process()
    MouseEvent("button_release_event", canvas, *b, button=1)._process()
    return ax.elev, ax.azim


def fresh_picture(make, values):
    """The picture an explorer draws for ``values`` when its figure is built anew for them
    (its static panel: a new figure, set up, then updated once).

    Importing ipympl (which a live explorer does) makes it pyplot's backend, whose ``show``
    closes the figure: the static panel draws with Agg here, as in a headless run."""
    previous = os.environ.get("MOTIONLIB_VIZ")
    backend = matplotlib.get_backend()
    os.environ["MOTIONLIB_VIZ"] = "static"
    plt.switch_backend("Agg")
    try:
        panel = make()
        plt.close("all")
        panel.f(**values)
        picture = pixels(plt.gcf())
        plt.close("all")
        return picture
    finally:
        plt.switch_backend(backend)
        if previous is None:
            del os.environ["MOTIONLIB_VIZ"]
        else:
            os.environ["MOTIONLIB_VIZ"] = previous


def live_session(monkeypatch):
    """The body of a ``live`` fixture: ``MOTIONLIB_VIZ=live`` for one test, no figure left open,
    and pyplot's backend as it was (importing ipympl, as a live explorer does, makes ipympl
    pyplot's backend, whose ``show`` would close the figures of the static tests after it)."""
    backend = matplotlib.get_backend()
    pytest.importorskip("ipympl")
    monkeypatch.setenv("MOTIONLIB_VIZ", "live")
    plt.close("all")
    try:
        yield
    finally:
        plt.close("all")
        if matplotlib.get_backend() != backend:
            plt.switch_backend(backend)
