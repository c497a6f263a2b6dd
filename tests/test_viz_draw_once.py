"""A picture the site or an animation saves is drawn once, not twice.

``fig.tight_layout()`` leaves a placeholder layout engine on the figure, and ``savefig`` draws a
figure that has any layout engine once without rendering (to place it) before the real draw: a
third of the site build's picture time went to that second draw.
"""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.animation import FuncAnimation

from motionlib import viz
from motionlib.viz import _precomputed


def _counting(fig) -> list[int]:
    count = [0]
    fig.canvas.mpl_connect("draw_event", lambda event: count.__setitem__(0, count[0] + 1))
    return count


def test_each_precomputed_picture_is_drawn_once(monkeypatch):
    monkeypatch.setenv("MOTIONLIB_VIZ", "site")
    monkeypatch.setattr("IPython.display.display", lambda *args, **kwargs: None)
    seen = {}

    def setup(fig):
        seen["draws"] = _counting(fig)
        seen["made"] = []
        canvas, draw_changed = fig.canvas, fig.canvas.draw_changed

        def counted() -> None:
            draw_changed()
            seen["made"].append(canvas.last_draw)

        canvas.draw_changed = counted
        ax = fig.subplots()
        (line,) = ax.plot([0.0, 1.0], [0.0, 1.0])
        ax.set_title("slope 1.00")
        fig.tight_layout()  # leaves the placeholder layout engine that cost a second draw

        def update(slope: float) -> None:
            line.set_ydata([0.0, slope])
            ax.set_title(f"slope {slope:.2f}")

        return update

    panel = viz.explorer(setup, slope=viz.float_slider(1.0, 0.0, 2.0, 0.5, "slope"))
    pictures = panel.html.count("data:image/png;base64,") - 1  # the first is shown twice
    assert pictures == len(_precomputed.steps(panel.controls["slope"])) == 5
    # each picture made once: a full draw (one draw event), or a blit over the kept background
    assert len(seen["made"]) == pictures, seen["made"]
    assert seen["draws"][0] == seen["made"].count("full")
    assert seen["made"].count("full") + seen["made"].count("blit") == pictures


def test_each_animation_frame_is_drawn_once():
    fig, ax = plt.subplots()
    (point,) = ax.plot([0.0], [0.0], "o")
    ax.set_xlim(0, 1)
    fig.tight_layout()
    draws = _counting(fig)
    frames = 6
    animation = FuncAnimation(
        fig, lambda i: point.set_data([i / frames], [0.5]), frames=frames, interval=50
    )
    html = viz.animation_html(animation).data
    assert html.count("data:image/png;base64,") == frames
    assert draws[0] <= frames + 1, f"{draws[0]} draws for {frames} frames"


@pytest.mark.parametrize("engine", ["constrained", "tight"])
def test_a_real_layout_engine_is_kept(monkeypatch, engine):
    """Only the placeholder goes: a figure that asked for a layout engine keeps it."""
    fig = plt.figure(layout=engine)
    fig.subplots().plot(np.arange(3))
    _precomputed.drop_placeholder_layout(fig)
    assert fig.get_layout_engine() is not None
    plt.close(fig)
