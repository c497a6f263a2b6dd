"""The static site's explorer pictures, blitted, are exactly full draws of fresh figures.

On the site (``MOTIONLIB_VIZ=site``) an explorer declared by ``explorer(setup, ...)`` builds one
figure and, for each precomputed picture, updates it and repaints only what changed over the
kept background (``motionlib.viz._blit``). A picture the page holds must be what a full draw
of a new figure, built by the same setup and updated once with the same values, gives: no
earlier step leaves a trace, and no blit paints a pixel differently. And the blit must be
what made most of the pictures (a silent fall back to full draws would pass the first check).
"""

import matplotlib

matplotlib.use("Agg")

import base64
import inspect
import io
import json
import re
from typing import Any, NamedTuple

import matplotlib.pyplot as plt
import numpy as np
import pytest
from _explorers import EXPLORERS, MODULES, declared_explorers
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from motionlib.viz import _explorer, _precomputed
from motionlib.viz._common import float_slider

#: The least share of an explorer's pictures a blit must have made ("blit", or "axes": the
#: axes whose limits changed drawn anew, the rest blitted). The first picture is a full draw,
#: and so is the first change of each artist (it joins the front).
BLITTED = 0.5
#: Explorers whose site steps a blit cannot make as often, and why.
BLITTED_LESS = {
    # each step shows lines no earlier step showed (a higher degree): they join the front, in
    # a full draw each
    "l1.bernstein_explorer": 0.0,
    # its steps show and hide panels and place them anew (a hidden axes rules out a blit):
    # drawn in full, as live
    "l1.multiplicity_explorer": 0.0,
    # a step far along t1 or t2 moves a panel's limits so far that the region drawn anew
    # reaches another axes, or shows an artist new to the front: a full draw
    "l5.constant_acceleration_explorer": 1 / 3,
}


def test_every_explorer_declared_with_a_setup_is_checked():
    assert {name.split("-")[0] for name in EXPLORERS} == declared_explorers()


class Declared(NamedTuple):
    """What an explorer declared: its ``setup``, its figure size and its controls."""

    setup: Any
    size: tuple[float, float]
    controls: dict[str, Any]


#: How ``explorer`` is called (read before any test replaces it).
SIGNATURE = inspect.signature(_explorer.explorer)


def _declare(setup, *args: Any, **kwargs: Any) -> Declared:
    bound = SIGNATURE.bind(setup, *args, **kwargs)
    bound.apply_defaults()
    return Declared(setup, tuple(bound.arguments["size"]), bound.arguments["controls"])


def _patch_explorer(monkeypatch, replacement) -> None:
    """Every way a lesson module reaches ``explorer`` (its own name, or a function's
    ``from ._explorer import explorer``) leads to ``replacement``."""
    monkeypatch.setattr(_explorer, "explorer", replacement)
    for module in MODULES.values():
        if hasattr(module, "explorer"):
            monkeypatch.setattr(module, "explorer", replacement)


def declaration(make) -> Declared:
    """The declaration ``make()`` passes to ``explorer``, made anew (a fresh ``setup``, with
    fresh state), without showing anything."""
    found = []
    with pytest.MonkeyPatch.context() as patch:
        _patch_explorer(patch, lambda *args, **kwargs: found.append(_declare(*args, **kwargs)))
        make()
    assert len(found) == 1
    return found[0]


def full_draw(make, values: dict[str, Any], draws: int = 1) -> np.ndarray:
    """The oracle: a new figure on a plain Agg canvas (no blitting), built by a fresh setup
    (at matplotlib's resolution, as the site's), updated once with ``values``, drawn in full
    (``draws`` times) at the pictures' resolution: its RGBA pixels."""
    declared = declaration(make)
    fig = Figure(figsize=declared.size)
    canvas = FigureCanvasAgg(fig)
    update, _ = _explorer._setup_result(declared.setup(fig))
    fig.set_dpi(_precomputed.DPI)
    update(**values)
    assert type(fig.canvas) is FigureCanvasAgg and not hasattr(canvas, "draw_changed")
    for _ in range(draws):
        canvas.draw()
    return np.asarray(canvas.buffer_rgba()).copy()


def decoded(uri: str) -> np.ndarray:
    """A PNG data URI's pixels as RGBA."""
    data = base64.b64decode(uri.split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))


def payload(html: str) -> dict:
    found = re.search(r'<script type="application/json">(.*?)</script>', html, re.DOTALL)
    return json.loads(found.group(1).replace("<\\/", "</"))


def site_pictures(make, monkeypatch) -> tuple[dict, dict[str, list], list[str]]:
    """The explorer shown on the site: its page's data, each control's step values, and how
    each picture was made (its figure canvas' ``last_draw`` after each render; ``""`` when
    the canvas does not say)."""
    monkeypatch.setenv("MOTIONLIB_VIZ", "site")
    real_explorer, real_player = _explorer.explorer, _precomputed.player_html
    figures: list[Any] = []
    kinds: list[str] = []
    steps: dict[str, list] = {}

    def explorer(setup, *args: Any, **kwargs: Any):
        def watched(fig):
            figures.append(fig)
            return setup(fig)

        return real_explorer(watched, *args, **kwargs)

    def player(render, controls):
        steps.update({name: _precomputed.steps(c) for name, c in controls.items()})

        def counted(values):
            picture = render(values)
            kinds.append(getattr(figures[-1].canvas, "last_draw", ""))
            return picture

        return real_player(counted, controls)

    with monkeypatch.context() as patch:
        _patch_explorer(patch, explorer)
        patch.setattr(_precomputed, "player_html", player)
        panel = make()
    assert len(figures) == 1
    return payload(panel.html), steps, kinds


@pytest.fixture
def no_figures_left():
    plt.close("all")
    yield
    plt.close("all")


@pytest.mark.parametrize("name", EXPLORERS)
def test_the_first_and_last_site_pictures_are_fresh_figures_and_most_are_blitted(
    name, monkeypatch, no_figures_left
):
    """The start picture is what the site made before it blitted (a fresh figure saved); the
    last picture, made after every control's run of steps, is a fresh figure's full draw; most
    were blitted.

    Only those two are compared with fresh figures (each costs a setup, often a
    ``tight_layout``): the last one comes after the longest run of blits, where a trace of an
    earlier step or a wrong pixel would have piled up. That each blitted step equals a fresh
    figure is shown step by step for the live canvas, whose blitting is the same code
    (``_blit.Blitting``), by each lesson's live walk (``_viztools.check_live_matches_static``);
    and all 382 pictures of the site, blitted, were once compared with the old site's: equal."""
    make = EXPLORERS[name]
    data, steps, kinds = site_pictures(make, monkeypatch)
    names = list(steps)
    start = {n: steps[n][i] for n, i in zip(names, data["start"], strict=True)}
    assert len(kinds) == len(data["pictures"])
    last = len(data["pictures"]) - 1
    (i, j), *_ = [
        (i, j)
        for i, indices in enumerate(data["index"])
        for j, k in enumerate(indices)
        if k == last
    ]
    values = {**start, names[i]: steps[names[i]][j]}
    expected, got = full_draw(make, values), decoded(data["pictures"][last])
    assert got.shape == expected.shape, values
    differing = np.count_nonzero(np.any(got != expected, axis=2))
    assert differing == 0, f"{values} ({kinds[last]}): {differing} pixels differ"
    declared = declaration(make)
    fig = Figure(figsize=declared.size)
    FigureCanvasAgg(fig)
    update, _ = _explorer._setup_result(declared.setup(fig))
    update(**start)
    saved = decoded(_precomputed._png(fig))
    assert np.array_equal(decoded(data["pictures"][data["index"][0][data["start"][0]]]), saved)
    blitted = sum(kind in ("blit", "axes") for kind in kinds)
    assert blitted >= BLITTED_LESS.get(name, BLITTED) * len(kinds), kinds


def _toy_explorer(layout: str):
    """A one-line explorer whose figure is laid out by ``tight_layout()`` once (``"once"``: a
    placeholder engine stays) or by a layout engine at every draw."""

    def setup(fig):
        ax = fig.add_subplot()
        (line,) = ax.plot([0, 1], [0, 0])
        ax.set_ylim(-1, 1)
        ax.set_title("a toy")
        if layout == "once":
            fig.tight_layout()
        else:
            fig.set_layout_engine(layout)

        def update(a: float) -> None:
            line.set_ydata([0, a])

        return update

    # through the module's name, as the lessons' modules reach it (the tests replace it there)
    return _explorer.explorer(setup, (3.0, 2.0), a=float_slider(0.0, -1.0, 1.0, 0.25, "a"))


def test_a_figure_laid_out_by_tight_layout_once_is_blitted(monkeypatch, no_figures_left):
    """``tight_layout()`` in the setup leaves a placeholder engine, which does nothing at a
    draw: the steps are blitted, each picture a fresh figure's full draw."""
    make = lambda: _toy_explorer("once")  # noqa: E731
    data, steps, kinds = site_pictures(make, monkeypatch)
    assert len(data["pictures"]) == len(steps["a"]) > 3
    for value, k in zip(steps["a"], data["index"][0], strict=True):
        assert np.array_equal(decoded(data["pictures"][k]), full_draw(make, {"a": value})), value
    assert kinds.count("blit") >= len(kinds) - 2, kinds


@pytest.mark.parametrize("layout", ["constrained", "tight"])
def test_a_figure_laid_out_at_each_draw_is_drawn_in_full_by_its_layout_engine(
    layout, monkeypatch, no_figures_left
):
    """A layout engine that places the axes at each draw rules out a blit: every picture is a
    full draw, the engine run before it. Such an engine settles over a few draws (each starts
    from the positions the last one left: the first pictures of a fresh figure differ by a
    few hundred pixels), so picture ``k``, made by the site's one figure's ``k + 1``-th draw,
    is a fresh figure's ``k + 1``-th draw (the toy's layout does not depend on its value)."""
    make = lambda: _toy_explorer(layout)  # noqa: E731
    data, steps, kinds = site_pictures(make, monkeypatch)
    assert set(kinds) == {"full"}, kinds
    for value, k in zip(steps["a"], data["index"][0], strict=True):
        expected = full_draw(make, {"a": value}, draws=k + 1)
        assert np.array_equal(decoded(data["pictures"][k]), expected), value
