"""Start and stop a real JupyterLab on 127.0.0.1 over a temporary copy of the course.

Shared by the browser tests (``conftest.py``) and the browser benchmark
(``benchmarks/bench_browser.py``). The server runs on a random free port with a random token,
with its own Jupyter config, runtime, settings and workspace folders; :func:`stop` stops it
through its API and kills its process group if it does not stop, so no kernel outlives it.
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = os.environ.get("MOTIONLIB_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


class LabError(RuntimeError):
    """JupyterLab did not start."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Lab:
    """A running JupyterLab server over a temporary copy of the course."""

    def __init__(self, root: Path, port: int, token: str, process: subprocess.Popen, log: Path):
        self.root, self.port, self.token, self.process, self.log = root, port, token, process, log
        self.base = f"http://127.0.0.1:{port}"

    def url(self, path: str) -> str:
        return f"{self.base}/lab/tree/{path}?reset&token={self.token}"

    def api(self, path: str, method: str = "GET") -> bytes:
        request = urllib.request.Request(
            f"{self.base}/api/{path}?token={self.token}", method=method
        )
        with urllib.request.urlopen(request, timeout=10) as response:
            return response.read()

    def log_tail(self, lines: int = 40) -> str:
        text = self.log.read_text(errors="replace") if self.log.exists() else ""
        return "\n".join(text.splitlines()[-lines:])


#: JupyterLab's own windowing mode (4.7): the browser skips rendering cells out of view.
DEFAULT_WINDOWING = "contentVisibility"


def start(
    base: Path, extra_env: dict[str, str] | None = None, windowing: str | None = "none"
) -> Lab:
    """A JupyterLab over a copy of ``lessons/`` and ``exercises/`` in ``base`` (an empty folder).

    ``extra_env`` is added to the server's (and so its kernels') environment, for instance
    ``MOTIONLIB_VIZ=static`` to measure the inline-PNG explorers. ``windowing``: the notebook's
    windowing mode; the tests render every cell ("none"), so that every prompt and output can
    be read, while ``None`` keeps JupyterLab's default (:data:`DEFAULT_WINDOWING`), what a
    student's browser does, for the latency benchmark.
    """
    root = base / "course"
    for folder in ("lessons", "exercises"):
        shutil.copytree(
            ROOT / folder, root / folder, ignore=shutil.ignore_patterns(".ipynb_checkpoints")
        )
    env = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "MOTIONLIB_VIZ")}
    env.update(extra_env or {})
    for name in ("config", "runtime", "settings", "workspaces", "data"):
        (base / name).mkdir()
    env.update(
        JUPYTER_CONFIG_DIR=str(base / "config"),
        JUPYTER_RUNTIME_DIR=str(base / "runtime"),
        JUPYTERLAB_SETTINGS_DIR=str(base / "settings"),
        JUPYTERLAB_WORKSPACES_DIR=str(base / "workspaces"),
        IPYTHONDIR=str(base / "ipython"),
    )
    # No "would you like news?" toast over the notebook.
    notifications = base / "settings" / "@jupyterlab" / "apputils-extension"
    notifications.mkdir(parents=True)
    (notifications / "notification.jupyterlab-settings").write_text('{"fetchNews": "false"}')
    # "none" renders every cell (JupyterLab 4 otherwise virtualizes cells outside the viewport,
    # and their prompts and outputs may not be in the page to be read).
    if windowing is not None:
        notebook = base / "settings" / "@jupyterlab" / "notebook-extension"
        notebook.mkdir(parents=True)
        settings = json.dumps({"windowingMode": windowing})
        (notebook / "tracker.jupyterlab-settings").write_text(settings)
    port, token = _free_port(), secrets.token_hex(16)
    log = base / "jupyterlab.log"
    command = [
        sys.executable,
        "-m",
        "jupyterlab",
        "--no-browser",
        "--ip=127.0.0.1",
        f"--port={port}",
        "--ServerApp.port_retries=0",
        f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
        "--allow-root",
    ]
    with open(log, "wb") as out:
        process = subprocess.Popen(
            command, stdout=out, stderr=subprocess.STDOUT, env=env, cwd=root, start_new_session=True
        )
    server = Lab(root, port, token, process, log)
    deadline = time.monotonic() + 60
    while True:
        if process.poll() is not None:
            raise LabError(f"JupyterLab exited at start:\n{server.log_tail()}")
        try:
            json.loads(server.api("status"))
            return server
        except (urllib.error.URLError, ConnectionError, TimeoutError, json.JSONDecodeError):
            if time.monotonic() > deadline:
                stop(server)
                raise LabError(f"JupyterLab did not answer in 60 s:\n{server.log_tail()}") from None
            time.sleep(0.5)


def stop(server: Lab) -> None:
    try:
        server.api("shutdown", method="POST")
    except (urllib.error.URLError, ConnectionError, TimeoutError):
        pass
    try:
        server.process.wait(timeout=20)
    except subprocess.TimeoutExpired:
        os.killpg(server.process.pid, signal.SIGKILL)
        server.process.wait(timeout=10)
    # Kernels run in the server's session: none may outlive it.
    try:
        os.killpg(server.process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


@contextmanager
def lab_and_browser(
    base: Path, extra_env: dict[str, str] | None = None, windowing: str | None = "none"
) -> Iterator[tuple[Lab, object]]:
    """A JupyterLab (:func:`start`'s arguments) and headless Chromium, both stopped after."""
    from playwright.sync_api import sync_playwright

    server = start(base, extra_env, windowing)
    try:
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            try:
                yield server, browser
            finally:
                browser.close()
    finally:
        stop(server)
