"""Figure, slider and animation helpers shared by every lesson.

Sliders are ipywidgets driving a function that draws a matplotlib figure; animations are
``matplotlib.animation.FuncAnimation`` objects shown as JavaScript HTML, so that they play in a
static page or a notebook without a running kernel.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import Animation

from ._explorer import live_explore, live_mode, site_mode

#: A colour per role, so that every lesson draws keys, curves and control polygons alike.
COLORS = {
    "curve": "#1f5fa8",
    "second": "#d2691e",
    "third": "#2e8b57",
    "keys": "#222222",
    "control": "#9a9a9a",
    "highlight": "#c0392b",
}


def figure(width: float = 6.0, height: float = 4.0, projection: str | None = None, **kwargs: Any):
    """A new figure and axes of a lesson's usual size (``projection="3d"`` for 3-D axes)."""
    fig = plt.figure(figsize=(width, height), **kwargs)
    ax = fig.add_subplot(projection=projection)
    return fig, ax


def plot_curve(ax, curve, samples: int = 400, label: str | None = None, **style: Any):
    """Draw a curve (anything with ``curve(u)`` and ``curve.domain``) as a polyline of samples."""
    u = np.linspace(*curve.domain, samples)
    points = np.atleast_2d(curve(u))
    style.setdefault("color", COLORS["curve"])
    style.setdefault("lw", 2)
    if points.shape[1] == 1:
        return ax.plot(u, points[:, 0], label=label, **style)
    if points.shape[1] == 3 and hasattr(ax, "plot3D"):
        return ax.plot3D(*points.T, label=label, **style)
    return ax.plot(points[:, 0], points[:, 1], label=label, **style)


def plot_polygon(ax, points, label: str | None = "control points", fmt: str = "o--", **style: Any):
    """Draw control points joined by a thin polygon (``fmt`` as in ``ax.plot``; ``""`` for none)."""
    points = np.asarray(points, dtype=float)
    style.setdefault("color", COLORS["control"])
    style.setdefault("lw", 1)
    if "o" in fmt:
        style.setdefault("ms", 5)
    args = (fmt,) if fmt else ()
    return ax.plot(*points.T, *args, label=label, **style)


def float_slider(value: float, low: float, high: float, step: float = 0.01, description: str = ""):
    """A float slider that redraws when released or stepped with the arrow keys."""
    import ipywidgets as widgets

    return widgets.FloatSlider(
        value=value,
        min=low,
        max=high,
        step=step,
        description=description,
        continuous_update=False,
        readout_format=".2f",
    )


def int_slider(value: int, low: int, high: int, step: int = 1, description: str = ""):
    """An integer slider that redraws when released or stepped with the arrow keys."""
    import ipywidgets as widgets

    return widgets.IntSlider(
        value=value, min=low, max=high, step=step, description=description, continuous_update=False
    )


def explore(draw: Callable[..., Any], drag_points: Sequence[np.ndarray] = (), **controls: Any):
    """Show ``draw(**values)`` under its controls; every change redraws the figure.

    ``draw`` makes a figure with matplotlib. In a kernel with a browser on the other end (see
    :func:`motionlib.viz.live_mode`) it draws into one live ipympl canvas, cleared before each
    call; otherwise the figure is shown as an inline PNG (and closed) after each call, so that
    exactly one picture sits under the sliders. The panel is displayed once, here; the returned
    panel does not display itself again when it is the last expression of a cell.

    ``drag_points``: ``(n, 2)`` arrays that ``draw`` reads and draws in its first axes; in a live
    kernel the mouse drags their points (the array is changed in place) and the figure follows.
    """
    if live_mode():
        return live_explore(draw, drag_points, **controls)
    if site_mode():
        return _precomputed_panel(draw, **controls)
    return static_panel(draw, **controls)


def _precomputed_panel(draw: Callable[..., Any], **controls: Any):
    """:func:`explore` on the static site: a picture per slider step, no widget."""
    from ._precomputed import show_player

    def render(values: dict[str, Any]):
        plt.close("all")
        draw(**values)
        return plt.gcf()

    try:
        return show_player(render, controls)
    finally:
        plt.close("all")


def static_panel(draw: Callable[..., Any], **controls: Any):
    """The ``ipywidgets.interactive`` panel of :func:`explore` (inline PNG after each call)."""
    import ipywidgets as widgets
    from IPython.display import display

    def redraw(**values: Any) -> None:
        draw(**values)
        plt.show()

    panel = widgets.interactive(redraw, **controls)
    display(panel)
    # The panel is on screen now; when a cell ends with this call (or an explorer that returns
    # it), the returned widget must not be displayed a second time below the first.
    panel._ipython_display_ = lambda **kwargs: None
    return panel


def animation_html(animation: Animation, default_mode: str = "loop"):
    """A ``FuncAnimation`` as JavaScript HTML (plays without a kernel); closes its figure."""
    from IPython.display import HTML

    from ._precomputed import drop_placeholder_layout

    drop_placeholder_layout(animation._fig)  # each frame is drawn once, not twice
    canvas = animation._fig.canvas
    # Saving draws every frame twice (a draw_idle after each update, then the grab renders it
    # again); the grab alone is enough, so the idle redraw is switched off while saving.
    canvas.draw_idle = lambda *args, **kwargs: None
    try:
        html = animation.to_jshtml(default_mode=default_mode)
    finally:
        del canvas.draw_idle
    plt.close(animation._fig)
    return HTML(html)
