"""Helpers for the tests of the lessons' pictures (``tests/test_viz_*.py``)."""

import re

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np


def pixels(fig):
    """The rendered RGBA image of a figure."""
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def frame_count(html) -> int:
    """Frames in a ``FuncAnimation.to_jshtml()`` animation."""
    found = re.findall(r"new Array\((\d+)\)", html.data)
    assert len(found) == 1, "one jshtml animation"
    return int(found[0])


def other_value(control, fraction: float = 0.25):
    """A value of a control different from its current one: a few steps away along a slider
    (about ``fraction`` of its range), or the next option of a dropdown."""
    if isinstance(control, widgets.Dropdown):
        options = list(control.options)
        return options[(options.index(control.value) + 1) % len(options)]
    step = control.step * max(1, round(fraction * (control.max - control.min) / control.step))
    up = control.value + step
    return up if up <= control.max else control.value - step


def draw(panel, **changes):
    """Call an explorer's drawing function directly (exceptions propagate) and render it."""
    plt.close("all")
    panel.f(**{**panel.kwargs, **changes})
    return pixels(plt.gcf())


SLIDERS = (widgets.FloatSlider, widgets.IntSlider)


def check_panel(panel, descriptions, *, all_controls=False):
    """An explorer is an ``interactive`` panel: its sliders (or, with ``all_controls``, all its
    controls) carry ``descriptions`` in order, a slider leads, sliders redraw only on release or
    key steps, and the picture sits in the Output at the end."""
    assert isinstance(panel, widgets.interactive)
    sliders = [w for w in panel.children if isinstance(w, SLIDERS)]
    named = panel.kwargs_widgets if all_controls else sliders
    assert [w.description for w in named] == descriptions
    assert isinstance(panel.kwargs_widgets[0], SLIDERS), "a slider leads"
    assert all(not s.continuous_update for s in sliders)
    assert isinstance(panel.children[-1], widgets.Output)


def check_every_control_changes_the_picture(panel, fraction=0.25):
    """Moving any one control of an explorer changes the rendered picture."""
    before = draw(panel)
    for control in panel.kwargs_widgets:
        after = draw(panel, **{control._kwarg: other_value(control, fraction)})
        assert after.shape != before.shape or np.any(after != before), control.description


def check_first_slider_redraws(panel, one_step=False):
    """Moving the first slider (by one step, as one arrow key press in the browser, or by a few)
    draws exactly one new figure, with the new value, and (for one step) a different picture."""
    first = panel.kwargs_widgets[0]
    before = draw(panel) if one_step else None
    figures = set(plt.get_fignums())
    first.value = first.value + first.step if one_step else other_value(first)
    new = set(plt.get_fignums()) - figures
    assert len(new) == 1, "one new figure per slider change"
    assert panel.kwargs[first._kwarg] == first.value
    if one_step:
        after = pixels(plt.figure(new.pop()))
        assert (
            after.shape != before.shape or np.count_nonzero(np.any(after != before, axis=2)) > 200
        )


def sent(fig):
    """The picture a live canvas made for the last change (blitted, some axes drawn anew, or
    drawn in full: ``fig.canvas.last_draw``), as the browser got it: no draw here."""
    return np.asarray(fig.canvas.buffer_rgba()).copy()


def walk_values(control) -> list:
    """A control's values for a walk: a nearby value, its maximum and its minimum (a menu:
    each of its other options, then its own)."""
    if hasattr(control, "options"):
        values = [o[1] if isinstance(o, tuple) else o for o in control.options]
        return values[control.index + 1 :] + values[: control.index]
    return [other_value(control), control.max, control.min]


def check_live_matches_static(make, monkeypatch, often="blit") -> list[str]:
    """Live, after each step of a run of control changes (every control through
    :func:`walk_values`, then every one back), the picture the one figure updated in
    place sent (however the live canvas made it: a blit, the axes whose limits changed drawn
    anew, a full draw) is exactly the picture the static path draws afresh (a new figure, one
    update) for the same values: no earlier value leaves a trace (stale limits, labels or
    marks); then the same for a full draw of the live figure. So the sent picture is also the
    live figure's own full draw.

    ``often``: how the live canvas made at least a quarter of the pictures
    (``fig.canvas.last_draw``): ``"blit"`` (only the changed artists painted over the saved
    background), ``"axes"`` (for an explorer whose axis limits follow the values: only the axes
    whose limits changed drawn anew), or ``"full"``. The first steps, and those that change
    the figure's layout, are drawn in full. Returns how each picture was made."""
    monkeypatch.setattr(plt, "show", lambda *args, **kwargs: None)  # keep the static figure
    try:
        return _compare_live_with_static(make, monkeypatch, often)
    finally:
        plt.close("all")
        # Importing ipympl's canvas makes it pyplot's backend; the tests draw with Agg.
        plt.switch_backend("agg")


def _compare_live_with_static(make, monkeypatch, often):
    monkeypatch.setenv("MOTIONLIB_VIZ", "live")
    plt.close("all")
    panel = make()
    fig = panel.figure
    assert type(fig.canvas).__name__ == "LiveCanvas", type(fig.canvas)
    fig.canvas.handle_draw({"type": "draw"})  # the browser asks for the first picture
    steps = [(c, v) for c in panel.kwargs_widgets for v in walk_values(c)]
    steps += [(c, c.value) for c in panel.kwargs_widgets]
    # The static panel's function builds a new figure, sets it up and updates it at each
    # call: one panel serves every step (building it draws once more, for its start values).
    monkeypatch.setenv("MOTIONLIB_VIZ", "static")
    static = make()
    plt.close("all")
    kinds = []
    for control, value in steps:
        monkeypatch.setenv("MOTIONLIB_VIZ", "live")
        control.value = value
        assert panel.error is None, f"{control.description}: {panel.error}"
        shown, how = sent(fig), fig.canvas.last_draw
        kinds.append(how)
        live = pixels(fig)
        monkeypatch.setenv("MOTIONLIB_VIZ", "static")
        static.f(**panel.kwargs)
        fresh = plt.gcf()
        fresh.set_dpi(fig.dpi)
        after = pixels(fresh)
        plt.close(fresh)
        assert after.shape == live.shape == shown.shape, control.description
        differing = np.count_nonzero(np.any(after != shown, axis=2))
        assert differing == 0, f"{control.description} = {value} ({how}): {differing} differ"
        differing = np.count_nonzero(np.any(after != live, axis=2))
        assert differing == 0, f"{control.description} = {value}: {differing} pixels differ"
    assert kinds.count(often) >= len(steps) // 4, kinds
    return kinds
