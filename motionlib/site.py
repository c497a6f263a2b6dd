"""The course as a static HTML site that works offline.

    python -m motionlib.site --out DIR [--solutions] [--root COURSE] [--jobs N] [--timeout S]

Each lesson notebook (``lessons/NN_topic.ipynb``, and with ``--solutions`` each
``solutions/NN_topic.ipynb``) is run top to bottom in a fresh kernel whose working folder is the
notebook's own, then converted to HTML with nbconvert's JupyterLab template. The committed
notebooks are only read; everything is written under ``DIR``:

``index.html``
    the course title and the lessons in lecture order with a one-line summary each, the lessons
    not written yet, and (with ``--solutions``) the solutions;
``lessons/NN_topic.html`` (and ``solutions/...``)
    one page per notebook with previous / next / home links, and the notebook itself beside it;
``static/``
    the site's style sheet and the part of MathJax 2.7 the pages use (TeX input, HTML-CSS output,
    STIX-Web fonts), from the package ``jupyter-server-mathjax``.

Offline means that no page loads a script, a style sheet, a font or an image from another
machine: nbconvert's references to require.js, the widget manager, mermaid and MathJax on CDNs
are taken out of the template, MathJax is served from ``static/``, and matplotlib's animation
buttons get Unicode symbols instead of Font Awesome. JavaScript animations
(``FuncAnimation.to_jshtml``) keep their inline scripts, so they play in the page. The kernels
run with ``MOTIONLIB_VIZ=site``, so every ``motionlib.viz`` explorer draws a picture for each of
a few steps of each slider (the others at their starting values) and shows them under real
sliders of the page, labelled as precomputed. Any other widget needs a running kernel, so it is
replaced by a note that names its notebook, followed by the picture it showed at its initial
values. The build ends by scanning every page; a
page that would still fetch something from the internet is an error, not a silent gap.

The site is built in a temporary folder beside ``DIR`` and moved into place only when every
page has been written, so a failing notebook never leaves a half-built or half-old site.
"""

from __future__ import annotations

import argparse
import asyncio
import html
import importlib.util
import os
import re
import shutil
import sys
import tempfile
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

COURSE_TITLE = "Interpolation and Motion"
COURSE_SUBTITLE = (
    "Curves through keys, arc length, rotations, path following and speed control for "
    "computer animation."
)
RUN_COMMAND = "python3 course.py lab"

TEMPLATES = Path(__file__).with_name("site_templates")
PAGE_TEMPLATE = "motionlib_page"
STATIC = "static"
#: A site folder holds this file; ``--out`` may replace a folder only if it holds it too.
MARKER = ".motionlib-site"

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
MODEL_REFERENCE = "IPY_MODEL_"

#: matplotlib's ``to_jshtml`` links Font Awesome from a CDN for its button icons; ``site.css``
#: draws the same buttons with Unicode symbols.
FONT_AWESOME_LINK = re.compile(
    r"<link\b[^>]*\bhref\s*=\s*[\"']?(?:https?:)?//[^\"'\s>]*font-awesome[^>]*>", re.IGNORECASE
)

#: The parts of MathJax 2.7 the pages load: the combined TeX/HTML-CSS configuration, the
#: HTML-CSS output with its STIX-Web font data and web fonts, and what TeX input loads on demand.
MATHJAX_PARTS = (
    "MathJax.js",
    "LICENSE",
    "config/TeX-AMS-MML_HTMLorMML-full.js",
    "extensions/TeX",
    "extensions/HTML-CSS",
    "extensions/MathMenu.js",
    "extensions/MathZoom.js",
    "jax/element",
    "jax/output/HTML-CSS",
    "fonts/HTML-CSS/STIX-Web/woff",
)


@dataclass(frozen=True)
class Topic:
    """One topic of the course: the notebooks' file stem, its title and a one-line summary."""

    name: str
    title: str
    summary: str


#: The five lessons in lecture order.
TOPICS = (
    Topic(
        "01_interpolation",
        "Interpolation",
        "Curves through keys and control points: continuity, local control, Hermite, Bezier, "
        "Catmull-Rom, Kochanek-Bartels, B-splines and NURBS.",
    ),
    Topic(
        "02_arc_length",
        "Arc length",
        "Distance along a curve: Gaussian quadrature, arc-length tables, adaptive "
        "integration and the inverse from distance to parameter.",
    ),
    Topic(
        "03_quaternions",
        "Quaternions",
        "Interpolating rotations: Euler angles and gimbal lock, quaternion algebra, slerp, "
        "Shoemake's Bezier and squad.",
    ),
    Topic(
        "04_path_following",
        "Path following",
        "Orientation along a path: Frenet and rotation-minimizing frames, a center of "
        "interest, banking, and a roller coaster.",
    ),
    Topic(
        "05_easing",
        "Easing",
        "Speed control: sine and parabolic ease-in/ease-out, distance-time functions and "
        "fitting them to keys.",
    ),
)

#: The folders a site can show, in the order of the index, with the label of one of their pages.
SECTIONS = {"lessons": "Lesson", "solutions": "Solutions"}


class SiteBuildError(RuntimeError):
    """A notebook or a page that stops the site from being built (the message says which)."""


@dataclass(frozen=True)
class Page:
    """One notebook of the site and where its page goes."""

    section: str
    number: int
    topic: Topic
    source: Path

    @property
    def href(self) -> str:
        """The page's address relative to the site's root."""
        return f"{self.section}/{self.topic.name}.html"

    @property
    def notebook(self) -> str:
        """The notebook's path in the course (and in the site, beside its page)."""
        return f"{self.section}/{self.topic.name}.ipynb"

    @property
    def label(self) -> str:
        return f"{SECTIONS[self.section]} {self.number}"

    @property
    def title(self) -> str:
        return f"{self.label}: {self.topic.title}"


@dataclass(frozen=True)
class Plan:
    """The pages a course root can give, and the topics it does not have yet, per section."""

    root: Path
    pages: tuple[Page, ...]
    missing: dict[str, tuple[Topic, ...]]

    def section(self, name: str) -> tuple[Page, ...]:
        return tuple(p for p in self.pages if p.section == name)


@dataclass(frozen=True)
class Site:
    """What :func:`build_site` wrote."""

    out: Path
    plan: Plan

    @property
    def pages(self) -> tuple[Page, ...]:
        return self.plan.pages


# ---------------------------------------------------------------------------------------------
# Arguments


def course_root(root: str | os.PathLike | None = None) -> Path:
    """The course folder (the one holding ``lessons/``); the working folder by default."""
    path = Path.cwd() if root is None else Path(root)
    if not path.is_dir():
        raise ValueError(f"root must be the course folder; {str(path)!r} is not a folder.")
    if not (path / "lessons").is_dir():
        raise ValueError(
            f"root must be the course folder holding lessons/; {str(path)!r} has no lessons/ "
            "folder (run from the course folder or pass --root)."
        )
    return path.resolve()


def output_folder(out: str | os.PathLike, root: Path) -> Path:
    """Check ``out``: a new or empty folder, or a site built before, outside the sources."""
    if out is None or str(out).strip() == "":
        raise ValueError("out must name a folder for the site; got an empty path.")
    path = Path(out).resolve()
    if path.exists() and not path.is_dir():
        raise ValueError(f"out must be a folder; {str(path)!r} is a file.")
    if path == root or path in root.parents:
        raise ValueError(
            f"out must not be the course folder or hold it; {str(path)!r} would replace "
            f"{str(root)!r}."
        )
    for source in ("lessons", "solutions", "exercises", "motionlib"):
        folder = root / source
        if path == folder or folder in path.parents:
            raise ValueError(
                f"out must be outside the course's sources; {str(path)!r} is inside {source}/."
            )
    if path.is_dir() and any(path.iterdir()) and not (path / MARKER).exists():
        raise ValueError(
            f"out must be a new or empty folder, or a site built before; {str(path)!r} holds "
            f"other files (no {MARKER} file), so it is left alone."
        )
    return path


def _check_positive(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} must be a positive whole number; got {value!r}.")
    return value


def plan_site(root: Path, solutions: bool = False) -> Plan:
    """The lessons (and solutions) that exist under ``root``, in lecture order."""
    pages: list[Page] = []
    missing: dict[str, tuple[Topic, ...]] = {}
    for section in ("lessons", "solutions") if solutions else ("lessons",):
        absent = []
        for number, topic in enumerate(TOPICS, start=1):
            source = root / section / f"{topic.name}.ipynb"
            if source.is_file():
                pages.append(Page(section, number, topic, source))
            else:
                absent.append(topic)
        missing[section] = tuple(absent)
    if not any(p.section == "lessons" for p in pages):
        names = ", ".join(f"{t.name}.ipynb" for t in TOPICS)
        raise ValueError(
            f"root must hold at least one lesson; {str(root / 'lessons')!r} has none of "
            f"{names}, so there is nothing to build."
        )
    return Plan(root, tuple(pages), missing)


# ---------------------------------------------------------------------------------------------
# Running the notebooks


def execute_notebook(path: Path, timeout: int = 600):
    """Run a notebook top to bottom in a fresh kernel in its own folder; return the result.

    The kernel gets the environment without ``MPLBACKEND``, so that matplotlib's inline backend
    draws PNG pictures (``MPLBACKEND=Agg`` would draw nothing). A cell that raises, or a kernel
    that dies or exceeds ``timeout`` seconds on one cell, is a :class:`SiteBuildError`.
    """
    return execute_notebooks([path], timeout, jobs=1)[0]


def execute_notebooks(paths: list[Path], timeout: int = 600, jobs: int = 2) -> list:
    """Run several notebooks, at most ``jobs`` at once, each as :func:`execute_notebook` does.

    The kernels are driven from one asyncio loop (nbclient's clients are not safe to drive
    from several threads). Every notebook runs to its end even when another fails; the first
    failure, in the order of ``paths``, is raised after all kernels have stopped.
    """
    from jupyter_core.utils import run_sync

    async def run_all() -> list:
        limit = asyncio.Semaphore(jobs)

        async def one(path: Path):
            async with limit:
                return await _execute(path, timeout)

        return await asyncio.gather(*(one(p) for p in paths), return_exceptions=True)

    results = run_sync(run_all)()
    for result in results:
        if isinstance(result, BaseException):
            raise result
    return results


async def _execute(path: Path, timeout: int):
    import nbformat
    from traitlets.config import Config

    notebook = nbformat.read(path, as_version=4)
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    # Explorers show precomputed pictures under page sliders (motionlib.viz._precomputed).
    env["MOTIONLIB_VIZ"] = "site"
    with tempfile.TemporaryDirectory(prefix="motionlib-site-kernel-") as sockets:
        # Local sockets, not TCP: nothing else on the machine can talk to the build's kernels,
        # and ipykernel has no reason to warn that its traffic is unencrypted.
        config = Config({"KernelManager": {"transport": "ipc", "ip": str(Path(sockets) / "k")}})
        client = notebook_client_class()(
            notebook,
            timeout=timeout,
            kernel_name="python3",
            resources={"metadata": {"path": str(path.parent)}},
            config=config,
        )
        await _run_client(client, env, path, timeout)
    return notebook


async def _run_client(client, env: dict[str, str], path: Path, timeout: int) -> None:
    from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError

    notebook = client.nb
    try:
        await client.async_execute(env=env)
    except CellExecutionError as exc:
        number, error = _first_error(notebook)
        where = f"cell {number}" if number else "a cell"
        detail = f"{error.ename}: {error.evalue}" if error else str(exc).splitlines()[-1]
        raise SiteBuildError(
            f"{path} failed when run top to bottom: {where} raised {detail}"
        ) from exc
    except CellTimeoutError as exc:
        raise SiteBuildError(f"{path}: a cell ran longer than {timeout} s.") from exc
    except DeadKernelError as exc:
        raise SiteBuildError(f"{path}: the kernel died while running the notebook.") from exc


def notebook_client_class():
    """nbclient's ``NotebookClient``, with Output widgets that keep what they capture to themselves.

    nbclient plays the part of a browser for Output widgets (an ``interact`` draws into one):
    it records what the widget captures in the notebook's widget state, which is where
    :func:`make_static` finds the first picture, and also sends it back to the kernel on the
    shell socket, from inside the handler of an IOPub message, while that socket waits for the
    cell's reply. That send can make the waiting receive miss the reply until its timeout
    expires: builds stalled for the whole cell timeout on slider cells. A static page needs no
    kernel to know what the widget shows, so the send is left out.
    """
    from nbclient import NotebookClient
    from nbclient.output_widget import OutputWidget

    class StaticPageClient(NotebookClient):
        def on_comm_open_jupyter_widget(self, msg: dict) -> Any:
            widget = super().on_comm_open_jupyter_widget(msg)
            if isinstance(widget, OutputWidget):
                widget.sync_state = _no_echo
            return widget

    return StaticPageClient


def _no_echo() -> None:
    """What an Output widget does instead of echoing its outputs to the kernel."""


def _first_error(notebook) -> tuple[int, Any]:
    for number, cell in enumerate(notebook.cells, start=1):
        for output in cell.get("outputs", []):
            if output.get("output_type") == "error":
                return number, output
    return 0, None


# ---------------------------------------------------------------------------------------------
# Making a run notebook static


def _model_references(value: Any) -> Iterable[str]:
    """The widget model ids a widget's state refers to (``"IPY_MODEL_<id>"`` strings)."""
    if isinstance(value, str):
        if value.startswith(MODEL_REFERENCE):
            yield value[len(MODEL_REFERENCE) :]
    elif isinstance(value, list | tuple):
        for item in value:
            yield from _model_references(item)
    elif isinstance(value, dict):
        for item in value.values():
            yield from _model_references(item)


def _widget_tree(states: dict, model_id: str) -> list[dict]:
    """The model of ``model_id`` and every model it holds, parents before children."""
    seen: set[str] = set()
    order: list[dict] = []
    stack = [model_id]
    while stack:
        current = stack.pop()
        if current in seen or current not in states:
            continue
        seen.add(current)
        model = states[current]
        order.append(model)
        stack.extend(reversed(list(_model_references(model.get("state", {}).get("children", [])))))
        stack.extend(_model_references(model.get("state", {}).get("outputs", [])))
    return order


def _snapshot(models: list[dict]) -> list[dict]:
    """What the Output widgets of a widget showed when the notebook ran (no nested widgets)."""
    shown = []
    for model in models:
        if model.get("model_name") != "OutputModel":
            continue
        for output in model.get("state", {}).get("outputs", []):
            if output.get("output_type") in ("display_data", "execute_result", "stream"):
                if WIDGET_VIEW not in output.get("data", {}):
                    shown.append(output)
    return shown


def kernel_note(page: Page, models: list[dict], has_snapshot: bool) -> str:
    """The HTML that stands in a static page for a widget, naming the notebook to open."""
    sliders = sum("Slider" in m.get("model_name", "") for m in models)
    what = {0: "This widget needs", 1: "This slider needs"}.get(sliders, "These sliders need")
    link = f'<a href="{html.escape(page.topic.name)}.ipynb"><code>{html.escape(page.notebook)}</code></a>'
    text = (
        f"<p><strong>{what} a running kernel:</strong> open {link} in JupyterLab "
        f"(<code>{RUN_COMMAND}</code>) to move it.</p>"
    )
    if has_snapshot:
        text += '<p class="ml-snapshot-caption">Below: the picture at its initial values.</p>'
    return f'<div class="ml-kernel-note" data-widget="replaced">{text}</div>'


def make_static(notebook, page: Page) -> int:
    """Replace every widget by a note and its first picture; unlink Font Awesome; in place.

    Returns the number of widgets replaced. The notebook's widget state is removed as well, so
    nbconvert loads no widget manager. In a solutions page the ``checks`` cells (the hidden
    checks' code) are left out: they ran, so ``check(...)`` printed its table, but the page
    shows the exercises, not the grader's tests.
    """
    import nbformat

    widgets = notebook.metadata.get("widgets", {}).get(WIDGET_STATE, {}).get("state", {})
    replaced = 0
    for cell in notebook.cells:
        if cell.cell_type != "code":
            continue
        outputs, seen = [], set()
        for output in cell.get("outputs", []):
            view = output.get("data", {}).get(WIDGET_VIEW)
            if view is None:
                if "text/html" in output.get("data", {}):
                    output.data["text/html"] = FONT_AWESOME_LINK.sub(
                        "", _text(output.data["text/html"])
                    )
                outputs.append(output)
                continue
            model_id = view.get("model_id", "")
            if model_id in seen:  # the same widget displayed and returned: one note
                continue
            seen.add(model_id)
            models = _widget_tree(widgets, model_id)
            shown = _snapshot(models)
            note = kernel_note(page, models, bool(shown))
            outputs.append(nbformat.v4.new_output("display_data", data={"text/html": note}))
            outputs.extend(nbformat.from_dict(o) for o in shown)
            replaced += 1
        cell.outputs = outputs
    notebook.metadata.pop("widgets", None)
    if page.section == "solutions":
        notebook.cells = [c for c in notebook.cells if "checks" not in _tags(c)]
    return replaced


def _text(value: Any) -> str:
    return value if isinstance(value, str) else "".join(value)


def _tags(cell) -> list[str]:
    return list(cell.get("metadata", {}).get("tags", []))


# ---------------------------------------------------------------------------------------------
# Finding what a page would fetch


_REMOTE = re.compile(r"^\s*(?:[a-z][a-z0-9+.-]*:)?//", re.IGNORECASE)
_LOCAL_SCHEMES = re.compile(r"^\s*(?:data|blob|about|javascript|mailto|file):", re.IGNORECASE)
_CSS_COMMENT = re.compile(r"/\*.*?\*/", re.DOTALL)
_CSS_REFERENCE = re.compile(
    r"""@import\s+(?:url\(\s*)?["']?([^"')\s;]+)|url\(\s*["']?([^"')]+?)["']?\s*\)""",
    re.IGNORECASE,
)
_SCRIPT_URL = re.compile(
    r"""(?:https?:)?//[a-z0-9][a-z0-9.-]*\.[a-z]{2,}[^\s"'`)]*""", re.IGNORECASE
)
#: Attributes that make a browser fetch what they name (``href`` only on the tags that load it).
_FETCHING = {"src", "data", "poster", "background", "srcset", "imagesrcset"}
_LINK_TAGS = {"a", "area", "base"}  # href on these navigates when clicked; it fetches nothing


def is_remote(url: str) -> bool:
    """True for a URL on another machine (``https://``, ``http://``, ``//host/...``)."""
    return bool(_REMOTE.match(url)) and not _LOCAL_SCHEMES.match(url)


def css_references(css: str) -> list[str]:
    """Every ``url(...)`` and ``@import`` target of a style sheet (comments ignored)."""
    css = _CSS_COMMENT.sub("", css)
    return [a or b for a, b in _CSS_REFERENCE.findall(css)]


class _ReferenceFinder(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.found: list[str] = []
        self._inside: str | None = None
        self._script_type = ""

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for name, value in attrs:
            if value is None:
                continue
            if name in ("href", "xlink:href") and tag not in _LINK_TAGS:
                self._add(value)
            elif name in _FETCHING:
                candidates = value.split(",") if name.endswith("srcset") else [value]
                for candidate in candidates:
                    if candidate.strip():
                        self._add(candidate.split()[0])
            elif name == "style":
                for url in css_references(value):
                    self._add(url)
        if tag in ("style", "script"):
            self._inside = tag
            self._script_type = dict(attrs).get("type") or ""

    def handle_endtag(self, tag: str) -> None:
        if tag == self._inside:
            self._inside = None

    def handle_data(self, data: str) -> None:
        if self._inside == "style":
            for url in css_references(data):
                self._add(url)
        elif self._inside == "script" and "json" not in self._script_type:
            self.found.extend(_SCRIPT_URL.findall(data))

    def _add(self, url: str) -> None:
        if is_remote(url):
            self.found.append(url.strip())


def remote_references(page_html: str) -> list[str]:
    """The URLs on other machines that a page would load (scripts, styles, fonts, images...).

    Links a reader may click (``<a href>``) are not loads and are not listed. Inline scripts are
    searched for any ``http(s)://`` or ``//host`` address, since a script may fetch it.
    """
    finder = _ReferenceFinder()
    finder.feed(page_html)
    finder.close()
    return finder.found


# ---------------------------------------------------------------------------------------------
# Writing the site


def mathjax_folder() -> Path:
    """The MathJax 2.7 files of the package ``jupyter-server-mathjax``."""
    spec = importlib.util.find_spec("jupyter_server_mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise SiteBuildError(
            "The static site needs MathJax from the package jupyter-server-mathjax, which is "
            "not installed: pip install 'motionlib[site]' (or pip install jupyter-server-mathjax)."
        )
    folder = Path(next(iter(spec.submodule_search_locations))) / "static"
    if not (folder / "MathJax.js").is_file():
        raise SiteBuildError(f"jupyter-server-mathjax has no MathJax.js in {folder}.")
    return folder


def copy_static(destination: Path) -> None:
    """The style sheet and the MathJax subset the pages use, into ``destination``."""
    destination.mkdir(parents=True)
    shutil.copy2(TEMPLATES / "site.css", destination / "site.css")
    source = mathjax_folder()
    for part in MATHJAX_PARTS:
        origin, target = source / part, destination / "mathjax" / part
        if origin.is_dir():
            shutil.copytree(origin, target)
        elif origin.is_file():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(origin, target)
        else:
            raise SiteBuildError(f"jupyter-server-mathjax has no {part} in {source}.")


def _neighbours(pages: tuple[Page, ...], page: Page) -> tuple[Page | None, Page | None]:
    same = [p for p in pages if p.section == page.section]
    index = same.index(page)
    return (same[index - 1] if index else None, same[index + 1] if index + 1 < len(same) else None)


def _exporter():
    from nbconvert import HTMLExporter

    return HTMLExporter(
        template_name=PAGE_TEMPLATE,
        extra_template_basedirs=[str(TEMPLATES)],
        exclude_input_prompt=True,
        exclude_output_prompt=True,
        embed_images=True,
    )


def render_page(notebook, page: Page, pages: tuple[Page, ...], exporter=None) -> str:
    """The HTML of one page: the static notebook between two navigation bars."""
    previous, following = _neighbours(pages, page)

    def link(other: Page | None) -> dict | None:
        return None if other is None else {"href": f"{other.topic.name}.html", "title": other.title}

    resources = {
        "metadata": {"name": f"{page.title} - {COURSE_TITLE}", "path": str(page.source.parent)},
        "motionlib": {
            "static": f"../{STATIC}",
            "home": "../index.html",
            "course": COURSE_TITLE,
            "prev": link(previous),
            "next": link(following),
            "kicker": page.label,
            "notebook_href": f"{page.topic.name}.ipynb",
            "notebook": page.notebook,
            "run": RUN_COMMAND,
            "widget_note": "This widget needs a running kernel: open the notebook in JupyterLab.",
        },
    }
    body, _ = (exporter or _exporter()).from_notebook_node(notebook, resources=resources)
    return body


def render_index(plan: Plan) -> str:
    """The navigation page: the lessons in lecture order, what is missing, the solutions."""
    import jinja2

    environment = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATES)),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
    )
    sections = []
    for name in plan.missing:
        present = {p.topic.name: p for p in plan.section(name)}
        entries = [
            {"number": n, "topic": t, "page": present.get(t.name)}
            for n, t in enumerate(TOPICS, start=1)
        ]
        sections.append({"name": name, "label": SECTIONS[name], "entries": entries})
    return environment.get_template("index.html.j2").render(
        title=COURSE_TITLE,
        subtitle=COURSE_SUBTITLE,
        sections=sections,
        static=STATIC,
        run=RUN_COMMAND,
    )


def check_offline(folder: Path) -> None:
    """Raise :class:`SiteBuildError` naming every page or style sheet that loads a remote URL."""
    problems = []
    for path in sorted(folder.rglob("*.html")):
        for url in remote_references(path.read_text(encoding="utf-8")):
            problems.append(f"{path.relative_to(folder)}: {url}")
    for path in sorted(folder.glob(f"{STATIC}/*.css")):
        for url in css_references(path.read_text(encoding="utf-8")):
            if is_remote(url):
                problems.append(f"{path.relative_to(folder)}: {url}")
    if problems:
        shown = "\n  ".join(problems[:20])
        raise SiteBuildError(
            "The site would load these from the internet, so it would not work offline "
            f"(remove them from the notebooks):\n  {shown}"
        )


def build_site(
    out: str | os.PathLike,
    root: str | os.PathLike | None = None,
    solutions: bool = False,
    timeout: int = 600,
    jobs: int | None = None,
    log: Callable[[str], None] | None = None,
) -> Site:
    """Build the static site of the course into ``out`` and return what was written.

    Parameters
    ----------
    out
        The site's folder: new, empty, or a site this function built before (it is replaced).
    root
        The course folder holding ``lessons/`` (and ``solutions/``); the working folder if None.
    solutions
        Also build the solutions notebooks, for self-learners.
    timeout
        Seconds one cell may run.
    jobs
        Notebooks run at once (default: 2, or 1 on a one-core machine).
    log
        Called with one line per step (``print`` in the command line); silent if None.
    """
    say = log or (lambda _line: None)
    if not isinstance(solutions, bool):
        raise ValueError(f"solutions must be True or False; got {solutions!r}.")
    timeout = _check_positive(timeout, "timeout")
    jobs = _check_positive(jobs if jobs is not None else min(2, os.cpu_count() or 1), "jobs")
    base = course_root(root)
    target = output_folder(out, base)
    plan = plan_site(base, solutions)
    mathjax_folder()  # fail before running anything if MathJax is missing

    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}-building-", dir=target.parent))
    try:
        staging.chmod(0o755)  # mkdtemp makes it private; a site is for reading
        copy_static(staging / STATIC)

        say("running " + ", ".join(p.notebook for p in plan.pages))
        results = execute_notebooks([p.source for p in plan.pages], timeout, jobs)
        exporter = _exporter()
        for page, notebook in zip(plan.pages, results, strict=True):
            make_static(notebook, page)
            folder = staging / page.section
            folder.mkdir(exist_ok=True)
            (staging / page.href).write_text(
                render_page(notebook, page, plan.pages, exporter), encoding="utf-8"
            )
            shutil.copy2(page.source, staging / page.notebook)
            say(f"wrote {page.href}")
        (staging / "index.html").write_text(render_index(plan), encoding="utf-8")
        check_offline(staging)
        (staging / MARKER).write_text(
            "Built by python -m motionlib.site; the next build replaces this folder.\n",
            encoding="utf-8",
        )
        if target.exists():
            shutil.rmtree(target)
        staging.rename(target)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    for section, topics in plan.missing.items():
        if topics:
            say(f"not in {section}/ yet: " + ", ".join(t.name for t in topics))
    say(f"the site is in {target} (open {target / 'index.html'})")
    return Site(target, plan)


def main(argv: list[str] | None = None) -> int:
    """The command line: ``python -m motionlib.site --out DIR [--solutions]``."""
    parser = argparse.ArgumentParser(
        prog="python -m motionlib.site",
        description="Build the course as a static HTML site that works offline.",
    )
    parser.add_argument("--out", required=True, help="folder of the site (new, empty, or a site)")
    parser.add_argument("--solutions", action="store_true", help="also build the solutions")
    parser.add_argument("--root", default=None, help="course folder (default: working folder)")
    parser.add_argument("--jobs", type=int, default=None, help="notebooks run at once (2)")
    parser.add_argument("--timeout", type=int, default=600, help="seconds one cell may run")
    args = parser.parse_args(argv)
    try:
        build_site(
            args.out,
            root=args.root,
            solutions=args.solutions,
            timeout=args.timeout,
            jobs=args.jobs,
            log=lambda line: print(line, flush=True),
        )
    except (ValueError, SiteBuildError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
