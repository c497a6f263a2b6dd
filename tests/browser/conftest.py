"""A real JupyterLab on 127.0.0.1 and headless Chromium driven by Playwright.

The server (see ``labserver.py``) runs on a random free port with a random token, over a
temporary copy of the course (the committed notebooks are never touched), with its own Jupyter
config, runtime, settings and workspace folders. It is stopped through its API at the end of
the session, and killed if it does not stop, so no process outlives the tests.
"""

from __future__ import annotations

import os
from pathlib import Path

import labserver
import pytest

ROOT = labserver.ROOT
CHROMIUM = labserver.CHROMIUM
CHROMIUM_ARGS = labserver.CHROMIUM_ARGS


def pytest_collection_modifyitems(items):
    for item in items:
        if "tests/browser/" in str(item.fspath).replace(os.sep, "/"):
            item.add_marker(pytest.mark.browser)


@pytest.fixture(scope="session")
def lab(tmp_path_factory):
    if not Path(CHROMIUM).exists():
        pytest.fail(
            f"Chromium is not at {CHROMIUM}: install it (apt-get install chromium) or deselect the "
            "browser tests with -m 'not browser'.",
            pytrace=False,
        )
    try:
        server = labserver.start(tmp_path_factory.mktemp("jupyterlab"))
    except labserver.LabError as exc:
        pytest.fail(str(exc), pytrace=False)
    yield server
    labserver.stop(server)


@pytest.fixture(scope="session")
def browser():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


@pytest.fixture
def page(browser, lab, tmp_path, request):
    """A fresh browser page; collects page errors; screenshots go under the test's tmp folder."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    page.errors = []
    page.on("pageerror", lambda error: page.errors.append(str(error)))
    page.shots = tmp_path
    yield page
    context.close()
