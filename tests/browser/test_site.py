"""The static site of the course in headless Chromium, with the internet cut off.

The site is built from the committed lessons and solutions into the test's temporary folder
(``python -m motionlib.site --out DIR --solutions``, in a subprocess as a user runs it), then
served by a ``http.server`` on 127.0.0.1. Every request that is not to that server is blocked and
recorded; a local file that is missing (a 404, say a MathJax font left out of the copy) is
recorded too. On every page: it loads without page errors, its maths is typeset by the local
MathJax with its web fonts, its widgets are replaced by a note naming the notebook, and its
animation advances a frame. The pages are also opened straight from disk (``file://``), the way
a reader double-clicks ``index.html``. Screenshots of every page are kept under the test's
temporary folder and named in the failure message.
"""

from __future__ import annotations

import functools
import http.server
import os
import re
import subprocess
import sys
import threading
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[2]
LESSON_ORDER = [
    "01_interpolation",
    "02_arc_length",
    "03_quaternions",
    "04_path_following",
    "05_easing",
]
ANIMATION_FRAME = "img[id^='_anim_img']"
NEXT_FRAME = ".anim-buttons button[title='Next frame']"
MATH = re.compile(r"\$[^$]|\\\(|\\\[|\\begin\{")


def present(section: str) -> list[str]:
    return [n for n in LESSON_ORDER if (ROOT / section / f"{n}.ipynb").is_file()]


def has_maths(section: str, name: str) -> bool:
    notebook = nbformat.read(ROOT / section / f"{name}.ipynb", as_version=4)
    return any(c.cell_type == "markdown" and MATH.search(c.source) for c in notebook.cells)


@pytest.fixture(scope="module")
def built_site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site") / "course-site"
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    command = [sys.executable, "-m", "motionlib.site", "--out", str(out), "--solutions"]
    command += ["--timeout", "120"]  # a stuck cell fails the build instead of hanging the test
    result = subprocess.run(command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, f"the site did not build:\n{result.stdout}\n{result.stderr}"
    return out


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format, *args):
        pass


@pytest.fixture(scope="module")
def server(built_site):
    handler = functools.partial(_QuietHandler, directory=str(built_site))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()
    thread.join(timeout=10)


class Watched:
    """A browser page whose requests outside the site are blocked and written down."""

    def __init__(self, browser, local: list[str], shots: Path):
        self.context = browser.new_context(viewport={"width": 1280, "height": 900})
        self.page = self.context.new_page()
        self.page.set_default_timeout(30_000)
        self.local, self.shots = tuple(local), shots
        self.blocked: list[str] = []
        self.missing: list[str] = []
        self.errors: list[str] = []
        self.context.route("**/*", self._route)
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.on("response", self._response)
        self.page.on("requestfailed", self._failed)

    def _is_local(self, url: str) -> bool:
        # MathJax probes font loading with url('about:blank'); data: URIs are inside the page.
        return url.startswith((*self.local, "about:", "data:"))

    def _route(self, route):
        url = route.request.url
        if self._is_local(url):
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort()

    def _response(self, response):
        if response.status >= 400:
            self.missing.append(f"{response.status} {response.url}")

    def _failed(self, request):
        url = request.url
        # ERR_ABORTED: the page was left while the request was on its way (a click on "next").
        # A file missing from the site is a 404 over http, ERR_FILE_NOT_FOUND from disk.
        if url.startswith(self.local) and url not in self.blocked:
            if "ERR_ABORTED" not in (request.failure or ""):
                self.missing.append(f"failed {url}: {request.failure}")

    def shot(self, name: str) -> Path:
        path = self.shots / f"{name}.png"
        self.page.screenshot(path=str(path), full_page=False)
        return path

    def close(self):
        self.context.close()


@pytest.fixture
def watched(browser, server, built_site, tmp_path):
    view = Watched(browser, [server, built_site.as_uri()], tmp_path)
    yield view
    view.close()


def check_maths(page, where: str) -> int:
    """Wait for the first typeset; check it used the site's STIX-Web fonts. Returns the count."""
    page.wait_for_selector("body[data-mathjax='done']", state="attached", timeout=60_000)
    typeset = page.locator(".MathJax, .MathJax_Display").count()
    errors = page.locator(".MathJax_Error, merror").all_inner_texts()
    assert not errors, f"{where}: MathJax could not typeset: {errors}"
    text = "\n".join(page.locator(".jp-MarkdownCell").all_inner_texts())
    assert "$$" not in text, f"{where}: raw $$ left in the page"
    assert not re.search(r"\\(frac|int|sum|mathbf)\b", text), f"{where}: raw TeX left in the page"
    if typeset:
        font = page.evaluate("MathJax.OutputJax['HTML-CSS'].fontInUse")
        assert font == "STIX-Web", f"{where}: MathJax fell back to {font!r} fonts"
        loaded = page.evaluate(
            "[...document.fonts].filter(f => f.family.startsWith('STIXMathJax')"
            " && f.status === 'loaded').length"
        )
        assert loaded > 0, f"{where}: no STIX-Web web font was loaded"
    return typeset


def step_first_animation(page, where: str) -> bool:
    """Press "Next frame" on the page's first animation; it must show another picture."""
    frames = page.locator(ANIMATION_FRAME)
    if frames.count() == 0:
        return False
    frame = frames.first
    frame.scroll_into_view_if_needed()
    page.wait_for_function("img => img.src.startsWith('data:image')", arg=frame.element_handle())
    before = frame.get_attribute("src")
    page.locator(NEXT_FRAME).first.click()
    page.wait_for_function("([img, old]) => img.src !== old", arg=[frame.element_handle(), before])
    assert frame.get_attribute("src") != before, f"{where}: Next frame did not change the frame"
    return True


def check_precomputed_explorers(page, where: str) -> int:
    """Every precomputed explorer of the page: a key press on its first page slider shows
    another picture (the pictures are in the page: no request is made, which ``watched``
    records). Returns how many there are."""
    players = page.locator(".ml-precomputed")
    for i in range(players.count()):
        player = players.nth(i)
        slider = player.locator("input.ml-step").first
        image = player.locator("img.ml-frame")
        slider.scroll_into_view_if_needed()
        before, reading = image.get_attribute("src"), player.locator("output").first.inner_text()
        slider.focus()
        at_max = slider.input_value() == slider.get_attribute("max")
        slider.press("ArrowLeft" if at_max else "ArrowRight")
        assert image.get_attribute("src") != before, f"{where}: explorer {i} kept its picture"
        assert player.locator("output").first.inner_text() != reading, f"{where}: no new value"
        assert "precomputed" in player.inner_text().lower()
    return players.count()


def test_the_site_has_the_lessons_in_order_with_working_pages(watched, server, built_site):
    page = watched.page
    lessons, solutions = present("lessons"), present("solutions")
    shots: list[Path] = []
    visited: list[str] = []
    try:
        page.goto(f"{server}/index.html")
        watched.shot("index")
        links = page.locator(".ml-toc a").evaluate_all(
            "links => links.map(a => a.getAttribute('href'))"
        )
        expected = [f"lessons/{n}.html" for n in lessons] + [
            f"solutions/{n}.html" for n in solutions
        ]
        assert links == expected, "the index does not list the notebooks in lecture order"
        missing = page.locator("#lessons .ml-missing").count()
        assert missing == len(LESSON_ORDER) - len(lessons), "the index hides a missing lesson"

        total_maths, animations, notes, players = 0, 0, 0, 0
        for href in expected:
            section, name = href.split("/")[0], Path(href).stem
            visited.append(href)
            response = page.goto(f"{server}/{href}")
            assert response and response.ok, f"{href} did not load"
            typeset = check_maths(page, href)
            if has_maths(section, name):
                assert typeset > 0, f"{href}: its notebook has maths but none was typeset"
            total_maths += typeset

            assert page.locator(".jupyter-widgets, script[type*='widget']").count() == 0, (
                f"{href}: a widget (and its manager) is still in the static page"
            )
            for note in page.locator(".ml-kernel-note").all():
                text = note.inner_text()
                assert "a running kernel" in text and f"{section}/{name}.ipynb" in text
                target = note.locator("a").first.get_attribute("href")
                assert target == f"{name}.ipynb", f"{href}: the note links {target!r}"
                download = page.request.get(f"{server}/{section}/{target}")
                assert download.ok, f"{href}: the notebook the note names is not in the site"
                notes += 1

            players += check_precomputed_explorers(page, href)
            animations += step_first_animation(page, href)
            shots.append(watched.shot(f"{section}-{name}"))

            home = page.locator(".ml-nav .ml-home").first.get_attribute("href")
            assert home == "../index.html", f"{href}: home link {home!r}"

        # Next links walk the lessons in order, and the last lesson has none.
        page.goto(f"{server}/lessons/{lessons[0]}.html")
        walked = [lessons[0]]
        while page.locator(".ml-nav .ml-next[href]").count():
            page.locator(".ml-nav .ml-next[href]").first.click()
            page.wait_for_load_state()
            walked.append(Path(page.url).stem)
            assert page.locator(".ml-nav .ml-prev[href]").count(), f"{page.url}: no previous link"
        assert walked == lessons, f"next links walk {walked}, not the lessons in order"

        assert total_maths > 0, "no page of the site has typeset maths"
        assert animations > 0, "no page of the site has an animation"
        assert players >= 5, f"only {players} precomputed explorers on the site"
        assert not watched.blocked, f"the site fetched from outside: {sorted(set(watched.blocked))}"
        assert not watched.missing, f"files missing from the site: {sorted(set(watched.missing))}"
        assert not watched.errors, f"errors in the pages: {watched.errors}"
    except Exception as exc:
        failure = watched.shot("failure")
        raise AssertionError(
            f"{exc}\npages visited: {visited}\nscreenshot of the failure: {failure}\n"
            f"screenshots of the pages: {[str(s) for s in shots]}\nsite: {built_site}"
        ) from exc


def test_the_site_works_opened_from_disk(watched, built_site):
    """file:// pages: MathJax's scripts and fonts still load, the animation still steps."""
    page = watched.page
    first = present("lessons")[0]
    try:
        page.goto((built_site / "index.html").as_uri())
        page.locator(".ml-toc a").first.click()
        page.wait_for_load_state()
        assert page.url == (built_site / "lessons" / f"{first}.html").as_uri()
        assert check_maths(page, page.url) > 0, "no maths typeset on the first lesson"
        assert step_first_animation(page, page.url), "the first lesson has no animation"
        watched.shot(f"file-{first}")
        assert not watched.blocked, f"fetched from outside: {sorted(set(watched.blocked))}"
        assert not watched.missing, f"missing from the site: {sorted(set(watched.missing))}"
        assert not watched.errors, f"errors in the page: {watched.errors}"
    except Exception as exc:
        failure = watched.shot("failure")
        raise AssertionError(f"{exc}\nscreenshot of the failure: {failure}") from exc
