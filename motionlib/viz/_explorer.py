"""Explorers: a figure built once and updated in place when a slider moves.

An explorer is declared by a ``setup(fig)`` function that draws the figure's artists once and
returns ``update(**values)``, which changes those artists' data for new slider values. The same
declaration serves three places:

- **live** (a kernel started by a Jupyter server, i.e. a browser on the other end, with
  ``ipympl`` installed): one figure on an ipympl canvas widget beside the sliders; a change
  calls ``update`` and redraws that canvas (no new figure, no PNG through an Output widget).
  Points the declaration marks as draggable follow the mouse; 3-D axes turn when dragged.
- **static** (nbconvert, nbval, the tests, the site builder): an ``ipywidgets.interactive``
  panel whose function builds a fresh figure and shows it as an inline PNG, as before.
- an explorer written as a plain draw function (``explore(draw, ...)``, as the lessons do)
  runs live too: the live figure is cleared and ``draw`` draws into it (its ``plt.figure`` /
  ``plt.subplots`` calls are pointed at the live figure while it runs).

The environment variable ``MOTIONLIB_VIZ`` forces a mode: ``live`` or ``static``; ``site`` (set
by the static-site builder) shows precomputed pictures under page sliders instead of a widget
(:mod:`motionlib.viz._precomputed`), made from one figure that blits its steps (a
:class:`motionlib.viz._blit.BlittingCanvas`, the live canvas' drawing without the widget).
"""

from __future__ import annotations

import json
import os
import warnings
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import matplotlib.pyplot as plt
import numpy as np

MODE_VARIABLE = "MOTIONLIB_VIZ"
_MODES = ("live", "static", "site")

#: How close (in pixels) a press must be to a draggable point to pick it up.
PICK_RADIUS = 12.0

Update = Callable[..., None]


def ipympl_available() -> bool:
    """Whether ipympl (matplotlib's Jupyter widget canvas) can be imported.

    Importing ipympl makes it pyplot's backend; the backend in use before is put back, so that
    the lessons' other figures stay inline pictures (only explorers get live canvases).
    """
    import matplotlib

    before = matplotlib.get_backend()
    try:
        import ipympl.backend_nbagg  # noqa: F401
    except ImportError:
        return False
    finally:
        if matplotlib.get_backend() != before:
            matplotlib.use(before)
    return True


def live_mode() -> bool:
    """Whether explorers draw on a live ipympl canvas (True) or as inline PNGs (False).

    ``MOTIONLIB_VIZ=live``, ``static`` or ``site`` decides; otherwise live exactly when this is a kernel
    started by a Jupyter server (which sets ``JPY_SESSION_NAME``: a browser shows its widgets)
    and ipympl is installed. Headless runs (nbconvert, nbval, the site) have no server: static.
    """
    mode = os.environ.get(MODE_VARIABLE, "").strip().lower()
    if mode and mode not in _MODES:
        raise ValueError(f"{MODE_VARIABLE} must be one of {', '.join(_MODES)}; got {mode!r}.")
    if mode in ("static", "site"):
        return False
    if mode == "live":
        return ipympl_available()
    return bool(os.environ.get("JPY_SESSION_NAME")) and ipympl_available()


def site_mode() -> bool:
    """Whether explorers show precomputed pictures (``MOTIONLIB_VIZ=site``, the site builder)."""
    live_mode()  # the same check of the variable
    return os.environ.get(MODE_VARIABLE, "").strip().lower() == "site"


@dataclass
class Draggable:
    """Points the mouse may move in a live explorer.

    ``points`` is an ``(n, 2)`` array that ``update`` reads; a drag writes the new position of
    the picked point into it (in place) and calls ``update`` again. ``ax`` is the axes the points
    are drawn in (None: the figure's first axes, whatever axes a redraw made last).
    ``on_pick(i)`` (optional) is told which point was picked up.
    """

    points: np.ndarray
    ax: Any = None
    on_pick: Callable[[int], None] | None = None
    picked: int | None = field(default=None, init=False)


def _setup_result(result: Any) -> tuple[Update, list[Draggable]]:
    if callable(result):
        return result, []
    update, draggables = result
    return update, list(draggables)


def _live_figure(width: float, height: float):
    """A matplotlib figure on its own ipympl canvas widget (pyplot's backend is untouched)."""
    from ipympl.backend_nbagg import FigureManager
    from matplotlib.figure import Figure

    from ._live_canvas import LiveCanvas

    fig = Figure(figsize=(width, height))
    canvas = LiveCanvas(fig)
    with warnings.catch_warnings():
        # ipympl 0.10's Toolbar passes the canvas on to traitlets' HasTraits.__init__, which
        # warns about it each time; the toolbar works (and is hidden here anyway).
        warnings.filterwarnings(
            "ignore", r"Passing unrecognized arguments to super\(Toolbar\)", DeprecationWarning
        )
        FigureManager(canvas, 0)
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.toolbar_visible = False
    canvas.resizable = False
    canvas.capture_scroll = False
    return fig


def _continuous(controls: dict[str, Any], on: bool) -> None:
    for control in controls.values():
        if hasattr(control, "continuous_update"):
            control.continuous_update = on


class LivePanel:
    """What a live explorer returns: its controls, its figure and its ``update``.

    ``panel.widget`` is the ``VBox`` on screen (controls above the canvas); ``panel.kwargs`` the
    current values; ``panel.kwargs_widgets`` the controls in order; ``panel.refresh()`` calls
    ``update`` with the current values and redraws.
    """

    def __init__(self, fig, update: Update, controls: dict[str, Any], draggables):
        import ipywidgets as widgets

        self.figure = fig
        self.update = update
        self.controls = controls
        self.kwargs_widgets = list(controls.values())
        self.draggables = list(draggables)
        self.error: str | None = None
        self._message = widgets.HTML()
        # Where the draggable points are, as fractions of the figure from its top left corner
        # (hidden; a browser test reads it to know where to press).
        self._handles = widgets.HTML(layout=widgets.Layout(display="none"))
        self._handles.add_class("motionlib-handles")
        # The centres of its 3-D axes, in the same fractions (hidden; where a test drags to
        # turn each view).
        self._views = widgets.HTML(layout=widgets.Layout(display="none"))
        self._views.add_class("motionlib-views")
        children = [*self.kwargs_widgets, fig.canvas, self._message, self._handles, self._views]
        self.widget = widgets.VBox(children)
        self._message.add_class("motionlib-error")
        self.widget.add_class("motionlib-explorer")
        for control in self.kwargs_widgets:
            control.observe(lambda change: self.refresh(), names="value")
        if self.draggables:
            fig.canvas.mpl_connect("button_press_event", self._press)
            fig.canvas.mpl_connect("motion_notify_event", self._move)
            fig.canvas.mpl_connect("button_release_event", self._release)

    @property
    def kwargs(self) -> dict[str, Any]:
        return {name: control.value for name, control in self.controls.items()}

    def refresh(self, at_once: bool = True) -> None:
        """Update the artists for the current values and redraw; an error is shown, not raised.

        ``at_once``: draw now and send the picture (a slider change: ipywidgets sends a control's
        next value only once the kernel is idle again, so changes never queue up behind draws);
        otherwise ask the browser to ask for a picture (``draw_idle``: a mouse drag, whose
        events are not throttled so; the browser waits for one picture at a time).
        """
        try:
            self.update(**self.kwargs)
        except Exception as exc:  # a slider callback must not die silently
            self.error = f"{type(exc).__name__}: {exc}"
            self._message.value = f"<pre style='color:#c0392b'>{self.error}</pre>"
        else:
            if self.error:
                self.error = None
                self._message.value = ""
        canvas = self.figure.canvas
        if at_once and hasattr(canvas, "draw_changed"):
            canvas.draw_changed()
        else:
            canvas.draw_idle()
        if self.draggables:
            self._handles.value = json.dumps(self.handle_positions())
        views = json.dumps(self.view_centres())
        if views != self._views.value:  # the axes are placed once: sent once
            self._views.value = views

    def view_centres(self) -> list[list[float]]:
        """The centre of each 3-D axes as fractions of the figure, from its top left corner."""
        centres = []
        for ax in self.figure.axes:
            if ax.name == "3d":
                box = ax.get_position()
                centres.append(
                    [round(0.5 * (box.x0 + box.x1), 5), round(1.0 - 0.5 * (box.y0 + box.y1), 5)]
                )
        return centres

    def handle_positions(self) -> list[list[float]]:
        """The first draggable's points as fractions of the figure, from its top left corner."""
        drag = self.draggables[0]
        ax = self._axes(drag)
        if ax is None:
            return []
        ax.apply_aspect()
        fractions = self.figure.transFigure.inverted().transform(
            ax.transData.transform(drag.points)
        )
        return [[round(float(x), 5), round(1.0 - float(y), 5)] for x, y in fractions]

    def _press(self, event) -> None:
        if event.button != 1 or event.x is None:
            return
        for drag in self.draggables:
            ax = self._axes(drag)
            if ax is None or event.inaxes is not ax:
                continue
            screen = ax.transData.transform(drag.points)
            distance = np.hypot(*(screen - (event.x, event.y)).T)
            i = int(np.argmin(distance))
            if distance[i] <= PICK_RADIUS:
                drag.picked = i
                if drag.on_pick is not None:
                    drag.on_pick(i)
                return

    def _move(self, event) -> None:
        for drag in self.draggables:
            if drag.picked is None or event.xdata is None or event.inaxes is not self._axes(drag):
                continue
            drag.points[drag.picked] = (event.xdata, event.ydata)
            self.refresh(at_once=False)

    def _axes(self, drag: Draggable):
        if drag.ax is not None:
            return drag.ax
        return self.figure.axes[0] if self.figure.axes else None

    def _release(self, event) -> None:
        for drag in self.draggables:
            drag.picked = None

    def _ipython_display_(self, **kwargs: Any) -> None:
        # Displayed once by the explorer itself; a cell ending with the panel shows nothing more.
        return None


@contextmanager
def _drawing_into(fig) -> Iterator[None]:
    """While ``draw`` runs, ``plt.figure`` (and so ``plt.subplots``) hand back ``fig``, cleared.

    3-D views keep the angle the student turned them to.
    """
    views = [(ax.elev, ax.azim) for ax in fig.axes if hasattr(ax, "elev")]
    original = plt.figure

    def reuse(*args: Any, figsize: Sequence[float] | None = None, **kwargs: Any):
        fig.clf()
        if figsize is not None and tuple(fig.get_size_inches()) != tuple(figsize):
            fig.set_size_inches(*figsize)
        return fig

    plt.figure = reuse
    try:
        yield
    finally:
        plt.figure = original
    turned = [ax for ax in fig.axes if hasattr(ax, "elev")]
    for ax, (elev, azim) in zip(turned, views, strict=False):
        ax.view_init(elev=elev, azim=azim)


def explorer(
    setup: Callable[[Any], Any],
    size: tuple[float, float] = (6.0, 3.6),
    continuous: bool = True,
    **controls: Any,
):
    """Show an explorer declared by ``setup(fig) -> update`` under its ``controls``.

    Parameters
    ----------
    setup : draws the figure's artists once and returns ``update(**values)`` (or
        ``(update, draggables)``, a list of :class:`Draggable`), which changes the artists' data.
    size : the figure's (width, height) in inches.
    continuous : in a live kernel, redraw while a slider is dragged (the update is cheap).
    **controls : ipywidgets controls by argument name of ``update``.

    Returns
    -------
    A :class:`LivePanel` (live) or the ``ipywidgets.interactive`` panel (static), already
    displayed.
    """
    from IPython.display import display

    if site_mode():
        from matplotlib.figure import Figure

        from ._blit import BlittingCanvas
        from ._precomputed import DPI, show_player

        # One figure for every picture: each step repaints only what its update changed over
        # the kept background, when that is the full draw's picture (see motionlib.viz._blit),
        # else draws the whole figure. The setup lays the figure out (tight_layout, a pinned
        # legend) at matplotlib's resolution, as in a notebook and as the pictures always were
        # (saved at DPI from such a figure); the pictures are drawn at DPI.
        fig = Figure(figsize=size)
        canvas = BlittingCanvas(fig)
        update, _ = _setup_result(setup(fig))
        fig.set_dpi(DPI)

        def render(values: dict[str, Any]) -> np.ndarray:
            update(**values)
            canvas.draw_changed()
            return np.asarray(canvas.buffer_rgba())

        return show_player(render, controls)
    if not live_mode():

        def draw(**values: Any) -> None:
            fig = plt.figure(figsize=size)
            update, _ = _setup_result(setup(fig))
            update(**values)

        from ._common import static_panel

        return static_panel(draw, **controls)
    fig = _live_figure(*size)
    update, draggables = _setup_result(setup(fig))
    _continuous(controls, continuous)
    panel = LivePanel(fig, update, controls, draggables)
    panel.refresh(at_once=False)  # the browser asks for the first picture once it shows it
    display(panel.widget)
    return panel


def live_explore(
    draw: Callable[..., Any], drag_points: Sequence[np.ndarray] = (), **controls: Any
) -> LivePanel:
    """A plain draw function, live: each change clears one ipympl figure and draws into it.

    ``drag_points``: ``(n, 2)`` arrays that ``draw`` reads, drawn in the figure's first axes;
    the mouse moves their points (see :class:`Draggable`).
    """
    from IPython.display import display

    fig = _live_figure(6.0, 3.6)

    def update(**values: Any) -> None:
        with _drawing_into(fig):
            draw(**values)

    panel = LivePanel(fig, update, controls, [Draggable(p) for p in drag_points])
    panel.refresh(at_once=False)  # the browser asks for the first picture once it shows it
    display(panel.widget)
    return panel
