"""Driving a notebook in JupyterLab the way a student does: open, run all, drag, step, read."""

from __future__ import annotations

import re
import time
from pathlib import Path

from playwright.sync_api import Page

CODE_PROMPTS = ".jp-CodeCell .jp-InputArea-prompt"
ERROR_OUTPUT = ".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']"
SLIDER_HANDLE = ".widget-slider .noUi-handle"
INTERACT_IMAGE = ".widget-interact .widget-output img"
ANIMATION_FRAME = "img[id^='_anim_img']"
NEXT_FRAME = ".anim-buttons button[title='Next frame']"


def open_notebook(page: Page, url: str) -> None:
    page.goto(url)
    page.wait_for_selector(".jp-Notebook .jp-Cell", timeout=60_000)
    wait_idle(page, timeout=60)


def kernel_idle(page: Page) -> bool:
    """The status bar reads "Python 3 (ipykernel) | Idle"."""
    # The page's own querySelectorAll, not a Playwright locator: a locator's query walks every
    # shadow root of JupyterLab's page (about 15 ms of its main thread each time), and this is
    # asked many times a second while a test waits.
    return page.evaluate(_KERNEL_IDLE)


_KERNEL_IDLE = """() => [...document.querySelectorAll('.jp-StatusBar-TextItem')]
  .some((item) => item.textContent.includes('| Idle'))"""


def wait_idle(page: Page, timeout: float = 60, settle: float = 0.5) -> None:
    """Wait until the kernel reports Idle and no cell is queued or running."""
    deadline = time.monotonic() + timeout
    idle_since = None
    while time.monotonic() < deadline:
        if kernel_idle(page) and not busy_prompts(page):
            idle_since = idle_since or time.monotonic()
            if time.monotonic() - idle_since >= settle:
                return
        else:
            idle_since = None
        page.wait_for_timeout(100)
    raise AssertionError(f"the kernel was not idle within {timeout} s; prompts: {prompts(page)}")


def prompts(page: Page) -> list[str]:
    # textContent, not innerText: JupyterLab's default windowing (content-visibility) leaves
    # cells out of view unrendered, and their innerText empty
    return page.evaluate(
        "(css) => [...document.querySelectorAll(css)].map((p) => p.textContent.trim())",
        CODE_PROMPTS,
    )


def run_all(page: Page, timeout: float = 120) -> None:
    """Run > Run All Cells, retried if the first click raced the kernel connection."""
    for _attempt in range(3):
        before = prompts(page)
        page.click(".lm-MenuBar-item:has-text('Run')")
        page.click(".lm-Menu-item[data-command='runmenu:run-all']")
        changed = _wait_until(lambda b=before: prompts(page) != b, 10)
        if changed:
            break
    else:
        raise AssertionError("Run All did not start any cell")
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        current = prompts(page)
        if current and all(re.fullmatch(r"\[\d+\]:", p) for p in current):
            break
        errors = error_outputs(page)
        if errors and kernel_idle(page):  # Run All stops at the first cell that raises
            raise AssertionError("a cell raised during Run All:\n" + "\n---\n".join(errors))
        page.wait_for_timeout(250)
    else:
        raise AssertionError(f"not every cell ran within {timeout} s; prompts: {prompts(page)}")
    wait_idle(page, timeout=timeout)


def error_outputs(page: Page) -> list[str]:
    return page.locator(ERROR_OUTPUT).all_text_contents()


def slider_image(page: Page, index: int = 0) -> str:
    images = page.locator(INTERACT_IMAGE)
    return images.nth(index).get_attribute("src") or ""


def _wait_until(condition, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.1)
    return False


def wait_image_change(page: Page, before: str, index: int = 0, timeout: float = 20) -> str:
    """Wait for the explorer's picture to differ from ``before`` and the kernel to settle."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        wait_idle(page, timeout=timeout, settle=0.3)
        after = slider_image(page, index)
        if after and after != before:
            return after
        page.wait_for_timeout(200)
    errors = error_outputs(page)
    detail = ("; the page shows an error:\n" + "\n---\n".join(errors)) if errors else ""
    raise AssertionError("the plot under the slider did not change" + detail)


def move_slider_by_keyboard(page: Page, index: int = 0, steps: int = 3) -> None:
    handle = page.locator(SLIDER_HANDLE).nth(index)
    handle.scroll_into_view_if_needed()
    handle.focus()
    for _ in range(steps):
        handle.press("ArrowRight")


def move_slider_by_mouse(page: Page, index: int = 0, fraction: float = 0.3) -> None:
    """Drag the slider handle by a fraction of its track's width (left if it is near the end)."""
    handle = page.locator(SLIDER_HANDLE).nth(index)
    handle.scroll_into_view_if_needed()
    track = handle.locator("xpath=ancestor::*[contains(@class, 'noUi-target')][1]")
    box, track_box = handle.bounding_box(), track.bounding_box()
    assert box and track_box, "the slider is not visible"
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    right_room = track_box["x"] + track_box["width"] - x
    dx = track_box["width"] * fraction * (1 if right_room > track_box["width"] * fraction else -1)
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + dx / 2, y, steps=5)
    page.mouse.move(x + dx, y, steps=5)
    page.mouse.up()


def readout(page: Page, index: int = 0) -> str:
    return (
        page.locator(".widget-slider .widget-readout")
        .nth(index)
        .inner_text()
        .replace("\u2212", "-")
    )


def animation_frame(page: Page, index: int = 0) -> str:
    return page.locator(ANIMATION_FRAME).nth(index).get_attribute("src") or ""


def step_animation(page: Page, index: int = 0) -> None:
    button = page.locator(NEXT_FRAME).nth(index)
    button.scroll_into_view_if_needed()
    button.click()


def screenshot(page: Page, folder: Path, name: str) -> Path:
    path = folder / f"{name}.png"
    page.screenshot(path=str(path), full_page=False)
    return path


# --------------------------------------------------------------------------------------------
# Explorers: live ipympl canvases (or inline PNGs under MOTIONLIB_VIZ=static), timed in the page
# --------------------------------------------------------------------------------------------

#: An explorer's panel: a live one (``motionlib.viz.LivePanel``) or an ``interact`` panel.
EXPLORER = ".motionlib-explorer, .widget-interact"

#: Run before any page script: stamp every canvas with the page time of its last drawImage /
#: putImageData (ipympl paints a new picture so) and every <img> with the time it was added;
#: ``__mlNextPicture(panel, after, timeout)`` resolves with the time of the panel's first
#: picture later than ``after`` (told by each painting, so nothing polls the page meanwhile).
PICTURE_CLOCK = """
(() => {
  const waiters = new Set();
  const tell = () => { for (const waiter of [...waiters]) waiter(); };
  for (const name of ['drawImage', 'putImageData']) {
    const original = CanvasRenderingContext2D.prototype[name];
    CanvasRenderingContext2D.prototype[name] = function (...args) {
      const result = original.apply(this, args);
      if (this.canvas) {
        this.canvas.__mlDrawn = performance.now();
        this.canvas.__mlCount = (this.canvas.__mlCount || 0) + 1;
        if (waiters.size) tell();
      }
      return result;
    };
  }
  window.__mlPictureTime = (panel) => {
    let t = -1;
    for (const c of panel.querySelectorAll('canvas')) if (c.__mlDrawn > t) t = c.__mlDrawn;
    for (const i of panel.querySelectorAll('.widget-output img')) if (i.__mlAdded > t) t = i.__mlAdded;
    return t;
  };
  window.__mlNextPicture = (panel, after, timeout) => new Promise((resolve) => {
    const check = () => {
      const t = window.__mlPictureTime(panel);
      if (t > after) { waiters.delete(check); clearTimeout(timer); resolve(t); }
    };
    const timer = setTimeout(() => { waiters.delete(check); resolve(-1); }, timeout);
    waiters.add(check);
    check();
  });
  // The moment a key press reaches the page (Playwright's own work before it is not ours).
  // ``__mlArm(panel, timeout)`` sets ``__mlArmed``: a promise of [the next keydown's time, the
  // time of the panel's first picture after it], or [-1, -1] when either has not come within
  // ``timeout`` ms. Armed before the key press, so that the driver asks the page nothing
  // between the key press and the picture, as nobody does in a student's browser.
  let armed = null;
  window.__mlArm = (panel, timeout) => {
    window.__mlArmed = new Promise((resolve) => {
      const timer = setTimeout(() => { armed = null; resolve([-1, -1]); }, timeout);
      armed = (pressed) => {
        clearTimeout(timer);
        const left = Math.max(timeout - (performance.now() - pressed), 0);
        window.__mlNextPicture(panel, pressed, left).then((t) => resolve(t > 0 ? [pressed, t] : [-1, -1]));
      };
    });
  };
  document.addEventListener('keydown', () => {
    window.__mlKeyDown = performance.now();
    if (armed) { const go = armed; armed = null; go(window.__mlKeyDown); }
  }, true);
  new MutationObserver((records) => {
    const now = performance.now();
    for (const record of records) {
      for (const node of record.addedNodes) {
        if (node.nodeType !== 1) continue;
        const images = node.tagName === 'IMG' ? [node] : node.querySelectorAll('img');
        for (const image of images) image.__mlAdded = now;
      }
    }
    if (waiters.size) tell();
  }).observe(document, {childList: true, subtree: true});
})();
"""

_PICTURE_TIME = """(panel) => {
  let t = -1;
  for (const c of panel.querySelectorAll('canvas')) if (c.__mlDrawn > t) t = c.__mlDrawn;
  for (const i of panel.querySelectorAll('.widget-output img')) if (i.__mlAdded > t) t = i.__mlAdded;
  return t;
}"""

_NEXT_PICTURE = "(panel, [after, timeout]) => window.__mlNextPicture(panel, after, timeout)"

_ARM = "(panel, timeout) => window.__mlArm(panel, timeout)"

_PICTURE = """(panel) => {
  let best = null;
  for (const c of panel.querySelectorAll('canvas')) {
    if (c.__mlCount && (!best || c.__mlCount > best.__mlCount)) best = c;
  }
  if (best) return best.toDataURL();
  const image = panel.querySelector('.widget-output img');
  return image ? image.src : '';
}"""


def new_page(browser, init_script: str | None = None):
    """A fresh context and page of the size the tests and benchmarks use, with the picture clock
    (and ``init_script`` before it); returns ``(context, page)``."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    if init_script:
        page.add_init_script(init_script)
    install_picture_clock(page)
    return context, page


def install_picture_clock(page: Page) -> None:
    """Stamp canvases and images with page times (call before the first ``goto``)."""
    page.add_init_script(PICTURE_CLOCK)


def explorers(page: Page):
    """The explorer panels of the notebook, in order."""
    panels = page.locator(EXPLORER)
    return [panels.nth(i) for i in range(panels.count())]


def picture(panel) -> str:
    """What the panel shows now: its canvas as a data URL, or its image's source."""
    return panel.evaluate(_PICTURE)


def picture_time(panel) -> float:
    return panel.evaluate(_PICTURE_TIME)


def wait_live_canvas(panel, timeout: float = 30) -> None:
    """Wait until the panel shows a picture: a painted canvas of non-zero size, or an image."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if picture_time(panel) > 0:
            box = (
                panel.locator("canvas").first.bounding_box()
                if panel.locator("canvas").count()
                else None
            )
            if box is None or (box["width"] > 0 and box["height"] > 0):
                return
        time.sleep(0.1)
    raise AssertionError("the explorer never showed a picture")


#: Seconds between focusing a slider and pressing its key: a person clicks a slider (or tabs to
#: it) and then presses a key, never within the same few milliseconds, and JupyterLab answers a
#: focus inside a cell by making that cell the active one (its classes, its toolbar, a frame).
FOCUS_PAUSE = 0.15


def press_and_time(
    page: Page, panel, slider: int, timeout: float = 20, pause: float = FOCUS_PAUSE
) -> tuple[float, str]:
    """Press an arrow key on slider ``slider`` of ``panel``; the page time from the keydown event
    to the next new picture in the panel (ms), and the readout after the press.

    ArrowRight, or ArrowLeft when the slider is at its maximum. Raises when no picture comes.
    ``panel``: a locator or, cheaper in a loop, its element handle.
    """
    # Timed in the page, from the keydown event (Playwright's own work before it is not ours) to
    # the panel's next picture. One call before the key press finds the slider, focuses it and
    # tells the page what to wait for; one call after it is answered when the picture comes.
    # Between them the driver asks the page nothing, as nobody does in a student's browser: a
    # locator resolved there cost the page 15 ms of its main thread in the middle of the step,
    # and polling kept this process, Playwright's driver and the page busy on the two cores the
    # kernel was timed on.
    at_max = panel.evaluate(_FOCUS_AND_ARM, [SLIDER_HANDLE, slider, timeout * 1000])
    if pause:
        page.wait_for_timeout(pause * 1000)
    page.keyboard.press("ArrowLeft" if at_max else "ArrowRight")
    pressed, drawn = page.evaluate("window.__mlArmed")
    if drawn > pressed > 0:
        return drawn - pressed, panel.evaluate(_READOUT, slider)
    errors = panel.evaluate(
        "(panel) => [...panel.querySelectorAll('.motionlib-error')].map((e) => e.innerText)"
    )
    raise AssertionError(f"no new picture within {timeout} s of the key press {errors}")


#: Find slider ``index`` of the panel, bring it into view, focus it and arm the picture clock;
#: whether it is at its maximum. Raises in the page when the focus did not go to the slider.
_FOCUS_AND_ARM = """(panel, [css, index, timeout]) => {
  const handle = panel.querySelectorAll(css)[index];
  if (!handle) throw new Error(`the panel has no slider ${index}`);
  const box = handle.getBoundingClientRect();
  if (box.top < 0 || box.bottom > window.innerHeight) handle.scrollIntoView({block: 'center'});
  handle.focus();
  if (document.activeElement !== handle) throw new Error(`slider ${index} did not take the focus`);
  window.__mlArm(panel, timeout);
  return handle.getAttribute('aria-valuenow') === handle.getAttribute('aria-valuemax');
}"""

_READOUT = "(panel, index) => panel.querySelectorAll('.widget-readout')[index].innerText"


def settle(page: Page, panel, quiet: float = 0.4, timeout: float = 20) -> None:
    """Wait until the kernel is idle and the panel has not painted for ``quiet`` seconds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        wait_idle(page, timeout=timeout, settle=0.1)
        last = picture_time(panel)
        gap = page.evaluate("performance.now()") - last
        if gap >= quiet * 1000:
            return
        # Wait out the rest of the quiet time at once (not in polls, each of which would add
        # a kernel-idle check of 0.1 s or more); quiet when nothing painted meanwhile and the
        # kernel is still idle.
        page.wait_for_timeout(quiet * 1000 - gap + 10)
        if picture_time(panel) == last and kernel_idle(page) and not busy_prompts(page):
            return


def busy_prompts(page: Page) -> bool:
    """Whether a cell is queued or running (its prompt reads ``[*]``)."""
    return any("*" in p for p in prompts(page))


def handles(panel) -> list[list[float]]:
    """The draggable points of a live panel as fractions of its figure (top left origin)."""
    import json

    found = panel.locator(".motionlib-handles")
    if not found.count():
        return []
    text = found.first.inner_text() or found.first.text_content() or "[]"
    return json.loads(text)


def views(panel) -> list[list[float]]:
    """The centres of a live panel's 3-D axes as fractions of its figure (top left origin)."""
    import json

    found = panel.locator(".motionlib-views")
    if not found.count():
        return []
    return json.loads(found.first.text_content() or "[]")


def main_canvas(panel):
    """The canvas ipympl paints the figure on (the one with the most paintings)."""
    index = panel.evaluate(
        """(panel) => { const cs = [...panel.querySelectorAll('canvas')];
        let best = 0; cs.forEach((c, i) => { if ((c.__mlCount || 0) > (cs[best].__mlCount || 0)) best = i; });
        return best; }"""
    )
    return panel.locator("canvas").nth(index)


def drag_on_canvas(page: Page, panel, start: tuple[float, float], by: tuple[float, float]) -> None:
    """Press at figure fraction ``start`` of the panel's canvas, move by ``by`` pixels, release."""
    canvas = main_canvas(panel)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    assert box and box["width"] > 0, "the canvas has no size"
    x, y = box["x"] + start[0] * box["width"], box["y"] + start[1] * box["height"]
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + by[0] / 2, y + by[1] / 2, steps=4)
    page.mouse.move(x + by[0], y + by[1], steps=4)
    page.mouse.up()


def sweep_sliders(page: Page, quiet: float = 0.3, pause: float = FOCUS_PAUSE) -> list[dict]:
    """Press an arrow key once on every slider of every explorer of the open notebook
    (``pause``: seconds from the focus to the key, see :data:`FOCUS_PAUSE`; a test that times
    nothing needs none).

    Returns one record per slider: explorer and slider index, the slider's description, the
    latency from the key press to the new picture (ms), whether the picture changed, and the
    readouts before and after.
    """
    records = []
    for p, located in enumerate(explorers(page)):
        located.scroll_into_view_if_needed()
        wait_live_canvas(located)
        # the element itself, so that each call on it does not query the whole page again
        panel = located.element_handle()
        count = located.locator(SLIDER_HANDLE).count()
        settle(page, panel, quiet)
        # what the panel shows after one step is what it shows before the next one: each
        # picture is read once, after the step has settled (reading a canvas costs the page)
        before = picture(panel)
        for s in range(count):
            reading = panel.evaluate(_READOUT, s)
            latency, after_reading = press_and_time(page, panel, s, pause=pause)
            settle(page, panel, quiet)
            after = picture(panel)
            label = panel.evaluate(
                "(p, i) => p.querySelectorAll('.widget-slider .widget-label')[i].innerText", s
            )
            records.append(
                {
                    "explorer": p,
                    "slider": s,
                    "label": label,
                    "ms": latency,
                    "changed": after != before,
                    "readouts": (reading, after_reading),
                }
            )
            before = after
    return records
