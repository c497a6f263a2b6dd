"""Explorers without a kernel: precomputed pictures switched by real sliders in the page.

When the static site is built (``MOTIONLIB_VIZ=site``), an explorer does not show its widget
(which would need a kernel); it renders a picture for each of a few steps of each slider, the
other controls at their starting values, and shows them under HTML range inputs with a short
inline script that swaps the picture. Everything is inside the page (PNG data URIs), so it works
offline and from ``file://``.

An explorer declared by a ``setup`` (:func:`motionlib.viz.explorer`) keeps one figure on a
:class:`motionlib.viz._blit.BlittingCanvas` and hands over each picture's pixels as drawn: most
steps repaint only what they changed over the kept background, with a full draw's picture,
instead of re-rendering every tick label and title that never changes (Lesson 1: about 25 ms
a picture instead of 39; much of the rest is legends painted again over moved data). An
explorer written as a draw function makes a new figure for each picture, saved here by a full
draw.
"""

from __future__ import annotations

import base64
import html
import io
import json
from collections.abc import Callable
from typing import Any

import numpy as np
from PIL import Image

#: At most this many values per slider (evenly spread over its range, its start among them).
MAX_STEPS = 6
#: Resolution of the precomputed pictures (matplotlib's inline pictures are 72 dpi too).
DPI = 72
#: zlib level of the PNG pictures an explorer drew itself (:func:`encode_rgba`): zlib's default,
#: as ``savefig`` uses. Level 1 encodes a picture about 1 ms faster (of some 25 ms per picture)
#: but makes it about 5 % larger; 9 saves 3 % more for five times the time.
PNG_LEVEL = 6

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


def _png(picture: Any) -> str:
    """A picture as a PNG data URI: an RGBA array as it is (an explorer drew it already, see
    :func:`encode_rgba`), or a figure saved at :data:`DPI` (a full draw)."""
    if isinstance(picture, np.ndarray):
        data = encode_rgba(picture)
    else:
        drop_placeholder_layout(picture)
        buffer = io.BytesIO()
        picture.savefig(buffer, format="png", dpi=DPI)
        data = buffer.getvalue()
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def encode_rgba(rgba: np.ndarray) -> bytes:
    """An ``(height, width, 4)`` RGBA picture (a canvas' ``buffer_rgba()``) as PNG bytes at
    zlib level :data:`PNG_LEVEL`; an opaque picture (every alpha 255, as a figure on its white
    patch is) without its alpha channel, which decodes to the same pixels and is about a tenth
    smaller."""
    pixels = np.ascontiguousarray(rgba, dtype=np.uint8)
    if np.all(pixels[..., 3] == 255):
        pixels = np.ascontiguousarray(pixels[..., :3])
    with io.BytesIO() as out:
        Image.fromarray(pixels).save(out, format="png", compress_level=PNG_LEVEL)
        return out.getvalue()


def player_html(render: Callable[[dict[str, Any]], Any], controls: dict[str, Any]) -> str:
    """The HTML of a precomputed explorer.

    ``render(values)`` (all controls by name) returns the picture for ``values``: a figure
    drawn for them (saved as a PNG here, by a full draw), or the RGBA pixels of one already
    drawn (an explorer that blits its steps). Either may be reused by the next call: each is
    encoded as a PNG data URI before the next.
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
