"""Explorers on the static site: a precomputed picture per slider step under page sliders.

With ``MOTIONLIB_VIZ=site`` (what the site builder sets) an explorer shows no widget: it renders
its figure for a few values of each control (the others at their starting values) and writes
them, as PNG data URIs, into one HTML block with range inputs and a small inline script.
"""

import matplotlib

matplotlib.use("Agg")

import base64
import json
import re

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
import pytest

from motionlib import viz
from motionlib.viz import _precomputed
from motionlib.viz import interpolation as l1
from motionlib.viz import paths as l4


@pytest.fixture
def site(monkeypatch):
    monkeypatch.setenv("MOTIONLIB_VIZ", "site")
    plt.close("all")
    yield
    plt.close("all")


def payload(html):
    found = re.search(r'<script type="application/json">(.*?)</script>', html, re.DOTALL)
    return json.loads(found.group(1).replace("<\\/", "</"))


def test_slider_steps_are_few_on_the_grid_and_include_the_start():
    slider = widgets.FloatSlider(value=0.37, min=0.0, max=1.0, step=0.01)
    values = _precomputed.steps(slider)
    assert len(values) <= _precomputed.MAX_STEPS + 1
    assert values[0] == 0.0 and values[-1] == 1.0 and 0.37 in values
    assert np.allclose(np.round(np.array(values) / 0.01), np.array(values) / 0.01)
    assert values == sorted(values)


def test_int_slider_steps_are_ints_and_a_short_slider_keeps_every_step():
    assert _precomputed.steps(widgets.IntSlider(value=2, min=1, max=4)) == [1, 2, 3, 4]
    values = _precomputed.steps(widgets.IntSlider(value=3, min=0, max=40))
    assert all(isinstance(v, int) for v in values) and 3 in values and values[-1] == 40


def test_dropdown_steps_are_its_options():
    menu = widgets.Dropdown(options=["frenet", "rmf"], value="rmf")
    assert _precomputed.steps(menu) == ["frenet", "rmf"]


def test_site_explorer_shows_precomputed_pictures_instead_of_a_widget(site):
    panel = l1.catmull_rom_explorer()
    assert isinstance(panel, _precomputed.Precomputed)
    data = payload(panel.html)
    counts = [len(_precomputed.steps(c)) for c in panel.kwargs_widgets]
    assert [len(i) for i in data["index"]] == counts
    # one picture for the starting values, shared by every slider, and one per other step
    assert len(data["pictures"]) == 1 + sum(n - 1 for n in counts)
    assert len(set(data["pictures"])) == len(data["pictures"]), "each step changes the picture"
    for picture in data["pictures"]:
        assert base64.b64decode(picture.split(",", 1)[1])[:8] == b"\x89PNG\r\n\x1a\n"
    assert panel.html.count('type="range"') == len(panel.kwargs_widgets)
    assert "Precomputed pictures" in panel.html
    assert not plt.get_fignums()


def test_site_explorer_from_a_draw_function_leaves_no_figure_open(site):
    def draw(a):
        _, ax = viz.figure(3, 2)
        ax.plot([0, 1], [0, a])

    panel = viz.explore(draw, a=viz.float_slider(1.0, 0.0, 2.0, 0.5, "a"))
    data = payload(panel.html)
    assert data["labels"] == [["0.00", "0.50", "1.00", "1.50", "2.00"]]
    assert data["start"] == [2]
    assert len(set(data["pictures"])) == 5
    assert not plt.get_fignums()


def test_site_explorer_with_a_dropdown_has_a_step_per_option(site):
    panel = l4.smoothing_explorer()
    data = payload(panel.html)
    assert data["labels"][1] == ["linear", "cubic"]
    assert "</script" not in panel.html.split('type="application/json">')[1].split("</script>")[0]


def test_a_start_between_grid_values_is_one_of_the_steps(site):
    def draw(a):
        _, ax = viz.figure(3, 2)
        ax.plot([0, 1], [0, a])

    panel = viz.explore(draw, a=widgets.FloatSlider(value=1 / 3, min=0.0, max=1.0, step=0.5))
    data = payload(panel.html)
    assert data["labels"] == [["0.00", "0.33", "0.50", "1.00"]] and data["start"] == [1]
    assert len(data["pictures"]) == 4
