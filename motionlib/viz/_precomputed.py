"""Explorers without a kernel: precomputed pictures switched by real sliders in the page.

When the static site is built (``MOTIONLIB_VIZ=site``), an explorer does not show its widget
(which would need a kernel); it renders a picture for each of a few steps of each slider, the
other controls at their starting values, and shows them under HTML range inputs with a short
inline script that swaps the picture. Everything is inside the page (PNG data URIs), so it works
offline and from ``file://``.
"""

from __future__ import annotations

import base64
import html
import io
import json
from collections.abc import Callable
from typing import Any

import numpy as np

#: At most this many values per slider (evenly spread over its range, its start among them).
MAX_STEPS = 6
#: Resolution of the precomputed pictures (matplotlib's inline pictures are 72 dpi too).
DPI = 72

_SCRIPT = """
(function () {
  var root = document.currentScript.parentElement;
  var data = JSON.parse(root.querySelector('script[type="application/json"]').textContent);
  var image = root.querySelector('img.ml-frame');
  var inputs = root.querySelectorAll('input.ml-step');
  var outputs = root.querySelectorAll('output.ml-value');
  function show(moved) {
    for (var i = 0; i < inputs.length; i++) {
      if (i !== moved) {
        inputs[i].value = data.start[i];
        outputs[i].textContent = data.labels[i][data.start[i]];
      }
    }
    var step = Number(inputs[moved].value);
    outputs[moved].textContent = data.labels[moved][step];
    image.src = data.pictures[data.index[moved][step]];
  }
  for (var i = 0; i < inputs.length; i++) {
    (function (i) {
      inputs[i].addEventListener('input', function () { show(i); });
    })(i);
  }
})();
"""


def steps(control: Any) -> list[Any]:
    """The values a control's precomputed pictures show: a dropdown's options, or up to
    :data:`MAX_STEPS` values of a slider on its step grid, evenly spread, its value among them."""
    if hasattr(control, "options"):
        return [value for _, value in _options(control)]
    low, high, step = float(control.min), float(control.max), float(control.step)
    count = round((high - low) / step) + 1
    grid = np.unique(np.round(np.linspace(0, count - 1, min(count, MAX_STEPS))).astype(int))
    values = [*(low + grid * step), float(control.value)]
    if isinstance(control.value, (int, np.integer)) and not isinstance(control.value, bool):
        return sorted({round(v) for v in values})
    return sorted({round(float(v), 10) for v in values})  # -1 + 20 * 0.05 is 0.0, once


def _options(control: Any) -> list[tuple[str, Any]]:
    options = list(control.options)
    if options and isinstance(options[0], tuple):
        return [(str(label), value) for label, value in options]
    return [(str(value), value) for value in options]


def _nearest(values: list[Any], value: Any) -> int:
    """The index of ``value`` among a control's steps (the nearest, for a slider)."""
    if value in values:
        return values.index(value)
    return int(np.argmin([abs(v - value) for v in values]))


def _label(control: Any, value: Any) -> str:
    if hasattr(control, "options"):
        return next(label for label, v in _options(control) if v == value)
    if isinstance(value, int):
        return str(value)
    return f"{value:.2f}"


def drop_placeholder_layout(fig) -> None:
    """Forget the placeholder layout engine ``fig.tight_layout()`` leaves behind.

    ``savefig`` first draws, without rendering, any figure that has a layout engine (to place
    it), then draws it for real: with the placeholder, which places nothing, every saved picture
    cost two draws. A real engine (``layout="constrained"`` or ``"tight"``) is kept.
    """
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    if isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine):
        fig.set_layout_engine(None)


def _png(fig) -> str:
    drop_placeholder_layout(fig)
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def player_html(render: Callable[[dict[str, Any]], Any], controls: dict[str, Any]) -> str:
    """The HTML of a precomputed explorer.

    ``render(values)`` returns a figure drawn for ``values`` (all controls by name); it is
    saved as a PNG data URI and may be reused by the next call.
    """
    names = list(controls)
    values = {name: steps(controls[name]) for name in names}
    starts = [_nearest(values[name], controls[name].value) for name in names]
    start = {name: values[name][i] for name, i in zip(names, starts, strict=True)}
    pictures: list[str] = []
    seen: dict[tuple, int] = {}

    def picture(values: dict[str, Any]) -> int:
        key = tuple(repr(values[n]) for n in names)
        if key not in seen:
            seen[key] = len(pictures)
            pictures.append(_png(render(values)))
        return seen[key]

    index = [[picture({**start, name: v}) for v in values[name]] for name in names]
    labels = [[_label(controls[name], v) for v in values[name]] for name in names]
    rows = []
    for i, name in enumerate(names):
        description = html.escape(controls[name].description or name)
        rows.append(
            f'<div class="ml-control"><label>{description} '
            f'<input class="ml-step" type="range" min="0" max="{len(index[i]) - 1}" step="1" '
            f'value="{starts[i]}" aria-label="{description}"></label> '
            f'<output class="ml-value">{html.escape(labels[i][starts[i]])}</output></div>'
        )
    data = {"pictures": pictures, "index": index, "labels": labels, "start": starts}
    payload = json.dumps(data).replace("</", "<\\/")
    note = (
        "Precomputed pictures: each slider steps through a few of its values while the others "
        "stay at their starting values. Run the notebook in JupyterLab for the live explorer."
    )
    return (
        '<div class="ml-precomputed">'
        f'<p class="ml-precomputed-note">{note}</p>'
        + "".join(rows)
        + f'<img class="ml-frame" alt="explorer picture" src="{pictures[index[0][starts[0]]]}">'
        + f'<script type="application/json">{payload}</script>'
        + f"<script>{_SCRIPT}</script>"
        + "</div>"
    )


class Precomputed:
    """What an explorer returns on the site: its controls and the HTML it displayed."""

    def __init__(self, html_text: str, controls: dict[str, Any]):
        self.html = html_text
        self.controls = controls
        self.kwargs_widgets = list(controls.values())

    def _ipython_display_(self, **kwargs: Any) -> None:
        return None  # displayed once, by the explorer


def show_player(render: Callable[[dict[str, Any]], Any], controls: dict[str, Any]) -> Precomputed:
    """Display the precomputed explorer once and return it."""
    from IPython.display import HTML, display

    text = player_html(render, controls)
    display(HTML(text))
    return Precomputed(text, controls)
