"""Helpers for the tests of live explorers (``MOTIONLIB_VIZ=live``): the mouse, fresh builds.

``pixels`` is :func:`_viztools.pixels`, here too so that a live test imports one module.
"""

import os
from contextlib import contextmanager

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pytest
from _viztools import other_value, pixels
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


@contextmanager
def _static():
    """``MOTIONLIB_VIZ=static`` and pyplot on Agg for a while, then both as they were."""
    previous = os.environ.get("MOTIONLIB_VIZ")
    backend = matplotlib.get_backend()
    os.environ["MOTIONLIB_VIZ"] = "static"
    plt.switch_backend("Agg")
    try:
        yield
    finally:
        plt.switch_backend(backend)
        if previous is None:
            del os.environ["MOTIONLIB_VIZ"]
        else:
            os.environ["MOTIONLIB_VIZ"] = previous


def fresh_pictures(make):
    """A function ``values -> picture``: what an explorer draws for ``values`` when its figure
    is built anew for them (its static panel, built once here, whose function makes a new
    figure, sets it up and updates it once at each call).

    Importing ipympl (which a live explorer does) makes it pyplot's backend, whose ``show``
    closes the figure: the static panel draws with Agg here, as in a headless run."""
    with _static():
        panel = make()
        plt.close("all")

    def picture(values):
        with _static():
            panel.f(**values)
            drawn = pixels(plt.gcf())
            plt.close("all")
        return drawn

    return picture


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


def check_turned_view_survives_every_control(panel):
    """Turn the panel's 3-D view with the mouse, then move every control: the view stays."""
    fig = panel.figure
    ax = next(a for a in fig.axes if a.name == "3d")
    before = (ax.elev, ax.azim)
    view = turn_view(fig, ax)
    assert view != before, "a drag turns the view"
    for control in panel.kwargs_widgets:
        control.value = other_value(control)
        assert panel.error is None, panel.error
        assert ax in fig.axes and (ax.elev, ax.azim) == view, control.description


def check_live_is_the_fresh_picture(make, render=pixels):
    """After each control moves, the live figure (``render``-ed) is the picture built afresh
    for the same values: nothing of an earlier value lingers."""
    panel = make()
    fresh = fresh_pictures(make)
    for control in panel.kwargs_widgets:
        control.value = other_value(control)
        np.testing.assert_array_equal(render(panel.figure), fresh(panel.kwargs))
