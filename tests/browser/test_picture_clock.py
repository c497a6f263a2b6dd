"""The page clock the latency benchmark times pictures with (``labdriver.PICTURE_CLOCK``).

``__mlNextPicture(panel, after, timeout)`` is answered by the page itself when a picture is
painted in the panel (a canvas's ``drawImage`` / ``putImageData``, or an ``<img>`` added): the
benchmark then makes one call per key press instead of polling the page every few ms, which
kept the driver, Playwright and the page busy on the two cores the kernel was timed on. A plain
page, no JupyterLab: the pictures are painted by the page's own timers.
"""

from __future__ import annotations

import labdriver
import pytest

PAGE = (
    "data:text/html,<div id='panel'><canvas id='inside' width='8' height='8'></canvas>"
    "<div class='widget-output'></div></div><canvas id='outside' width='8' height='8'></canvas>"
)

#: Paint a picture on canvas ``id`` after ``ms`` (the page's timer; nothing waits for it here).
PAINT_LATER = """([id, ms]) => setTimeout(() => {
  const canvas = document.getElementById(id);
  canvas.getContext('2d').putImageData(new ImageData(8, 8), 0, 0);
}, ms)"""


@pytest.fixture
def clocked(browser):
    context = browser.new_context()
    page = context.new_page()
    labdriver.install_picture_clock(page)
    page.goto(PAGE)
    yield page, page.locator("#panel")
    context.close()


def drawn(page, id_: str) -> float:
    return page.evaluate(f"document.getElementById('{id_}').__mlDrawn || -1")


def test_the_next_picture_in_the_panel_is_told_not_polled(clocked):
    """A painting outside the panel is not the panel's picture; the one inside is, with its
    own paint time; each canvas painted once (nothing asks the page in between)."""
    page, panel = clocked
    after = page.evaluate("performance.now()")
    page.evaluate(PAINT_LATER, ["outside", 20])
    page.evaluate(PAINT_LATER, ["inside", 120])
    told = panel.evaluate(labdriver._NEXT_PICTURE, [after, 10_000])
    assert told == drawn(page, "inside")
    assert after < drawn(page, "outside") < told
    counts = page.evaluate("[...document.querySelectorAll('canvas')].map(c => c.__mlCount)")
    assert counts == [1, 1]


def test_a_picture_painted_already_is_told_at_once(clocked):
    page, panel = clocked
    after = page.evaluate("performance.now()")
    page.evaluate(PAINT_LATER, ["inside", 0])
    page.wait_for_function("document.getElementById('inside').__mlDrawn > 0")
    assert panel.evaluate(labdriver._NEXT_PICTURE, [after, 10_000]) == drawn(page, "inside")
    assert labdriver.picture_time(panel) == drawn(page, "inside")


def test_an_inline_image_added_to_the_panel_is_a_picture(clocked):
    """The static explorers (``MOTIONLIB_VIZ=static``) show a new ``<img>`` per change."""
    page, panel = clocked
    after = page.evaluate("performance.now()")
    page.evaluate(
        """() => setTimeout(() => document.querySelector('#panel .widget-output')
             .appendChild(document.createElement('img')), 30)"""
    )
    told = panel.evaluate(labdriver._NEXT_PICTURE, [after, 10_000])
    assert told > after
    assert told == page.evaluate("document.querySelector('#panel img').__mlAdded")


def test_no_picture_is_told_as_minus_one_once_the_wait_is_over(clocked):
    page, panel = clocked
    after = page.evaluate("performance.now()")
    page.evaluate(PAINT_LATER, ["outside", 10])
    assert panel.evaluate(labdriver._NEXT_PICTURE, [after, 300]) == -1
    assert page.evaluate("document.getElementById('inside').__mlCount || 0") == 0


#: Paint ``id`` at the next keydown, ``ms`` later (the page's timer).
PAINT_AFTER_KEY = """([id, ms]) => document.addEventListener('keydown', () => setTimeout(() => {
  document.getElementById(id).getContext('2d').putImageData(new ImageData(8, 8), 0, 0);
}, ms), {once: true})"""


def test_an_armed_wait_tells_the_key_press_and_the_first_picture_after_it(clocked):
    """``press_and_time`` arms the page before the key press, then makes one call: a picture
    painted before the key press is not the answer, the first one in the panel after it is, and
    the key press's own time comes with it."""
    page, panel = clocked
    panel.evaluate(labdriver._ARM, 10_000)
    page.evaluate(PAINT_LATER, ["inside", 0])
    page.wait_for_function("document.getElementById('inside').__mlDrawn > 0")
    before_key = drawn(page, "inside")
    page.evaluate(PAINT_AFTER_KEY, ["outside", 10])
    page.evaluate(PAINT_AFTER_KEY, ["inside", 80])
    page.keyboard.press("ArrowRight")
    pressed, told = page.evaluate("window.__mlArmed")
    assert pressed == page.evaluate("window.__mlKeyDown")
    assert before_key < pressed < drawn(page, "outside") < told
    assert told == drawn(page, "inside")


def test_an_armed_wait_without_a_key_press_or_without_a_picture_is_minus_one(clocked):
    page, panel = clocked
    panel.evaluate(labdriver._ARM, 300)
    assert page.evaluate("window.__mlArmed") == [-1, -1]
    panel.evaluate(labdriver._ARM, 300)
    page.evaluate(PAINT_AFTER_KEY, ["outside", 10])
    page.keyboard.press("ArrowRight")
    assert page.evaluate("window.__mlArmed") == [-1, -1]
    assert page.evaluate("document.getElementById('inside').__mlCount || 0") == 0
