"""The static site builder without a browser: what it writes, what it refuses, what it replaces.

The browser half (pages load, maths renders, animations step, nothing is fetched from the
internet) is ``tests/browser/test_site.py``. Here the scanner of remote references is checked on
hand-written HTML, the widget replacement on a hand-built notebook, and one small course of one
lesson is built for real (a kernel runs it, a few seconds).
"""

from __future__ import annotations

import html
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import nbformat
import pytest

from motionlib import site

PNG = "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg=="

# -- a small course on disk ---------------------------------------------------------------------

LESSON_CELLS = [
    (
        "markdown",
        "# Interpolation\n\nA segment $P(u) = [u^3\\ u^2\\ u\\ 1] M G$.\n\n$$\\int_0^1 |P'(u)|\\,du$$",
    ),
    (
        "code",
        "import matplotlib.pyplot as plt\nfrom motionlib import viz\nprint(f'{2 ** 0.5:.6f}')",
    ),
    (
        "code",
        "def draw(a=1.0):\n    fig, ax = viz.figure(3, 2)\n    ax.plot([0, 1], [0, a])\n"
        "viz.explore(draw, a=viz.float_slider(1.0, 0.0, 2.0))",
    ),
    (
        "code",
        "from matplotlib.animation import FuncAnimation\nfig, ax = viz.figure(3, 2)\n"
        "line, = ax.plot([0, 1], [0, 0])\n"
        "def step(i):\n    line.set_ydata([0, i / 4])\n    return (line,)\n"
        "viz.animation_html(FuncAnimation(fig, step, frames=4))",
    ),
]


def write_notebook(path: Path, cells) -> Path:
    notebook = nbformat.v4.new_notebook()
    for kind, source, *tags in cells:
        make = nbformat.v4.new_markdown_cell if kind == "markdown" else nbformat.v4.new_code_cell
        cell = make(source)
        if tags:
            cell.metadata["tags"] = list(tags[0])
        notebook.cells.append(cell)
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(notebook, path)
    return path


@pytest.fixture
def course(tmp_path) -> Path:
    root = tmp_path / "course"
    write_notebook(root / "lessons" / "01_interpolation.ipynb", LESSON_CELLS)
    return root


# -- an independent reader of the pages ---------------------------------------------------------


class Links(HTMLParser):
    """Every tag's attributes, in document order."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict]] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))


def tags(text: str) -> list[tuple[str, dict]]:
    parser = Links()
    parser.feed(text)
    return parser.tags


def loads_from_internet(text: str) -> list[str]:
    """A second, simpler scanner: any fetching attribute or CSS url() that leaves the machine."""
    remote = re.compile(r"^\s*(https?:)?//", re.IGNORECASE)
    found = []
    for tag, attrs in tags(text):
        for name, value in attrs.items():
            if (
                value
                and name in ("src", "href", "data", "poster", "srcset")
                and remote.match(value)
            ):
                if not (tag == "a" and name == "href"):
                    found.append(value)
    css = re.sub(r"/\*.*?\*/", "", text, flags=re.DOTALL)
    found += re.findall(r"url\(\s*['\"]?((?:https?:)?//[^'\")]+)", css, flags=re.IGNORECASE)
    found += re.findall(r"@import\s+(?:url\()?\s*['\"]?((?:https?:)?//[^'\")\s;]+)", css)
    return found


# -- the scanner of remote references -----------------------------------------------------------


@pytest.mark.parametrize(
    "snippet, url",
    [
        (
            '<script src="https://cdn.example.org/require.js"></script>',
            "https://cdn.example.org/require.js",
        ),
        (
            '<link rel="stylesheet" href="http://fonts.example.com/a.css">',
            "http://fonts.example.com/a.css",
        ),
        ('<img src="//cdn.example.org/x.png">', "//cdn.example.org/x.png"),
        ('<img srcset="a.png 1x, https://e.example.com/b.png 2x">', "https://e.example.com/b.png"),
        (
            "<div style=\"background: url('https://e.example.com/bg.png')\"></div>",
            "https://e.example.com/bg.png",
        ),
        ("<style>@import 'https://e.example.com/s.css';</style>", "https://e.example.com/s.css"),
        (
            "<style>@font-face { src: url(https://e.example.com/f.woff) }</style>",
            "https://e.example.com/f.woff",
        ),
        ('<script>fetch("https://api.example.com/data")</script>', "https://api.example.com/data"),
        ('<script>import("//cdn.example.org/m.mjs")</script>', "//cdn.example.org/m.mjs"),
        (
            '<iframe src="https://www.example.com/embed/1"></iframe>',
            "https://www.example.com/embed/1",
        ),
        ('<svg><image href="https://e.example.com/i.svg"/></svg>', "https://e.example.com/i.svg"),
    ],
)
def test_remote_references_finds_every_kind_of_load(snippet, url):
    assert site.remote_references(f"<html><body>{snippet}</body></html>") == [url]


def test_remote_references_leaves_links_data_and_local_files_alone():
    text = """
    <link rel="stylesheet" href="../static/site.css">
    <script src="../static/mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full"></script>
    <a href="https://en.wikipedia.org/wiki/Slerp">a link to read</a>
    <img src="data:image/png;base64,AAAA">
    <svg xmlns="http://www.w3.org/2000/svg"></svg>
    <style>/* see https://github.com/example/colors */ .x { background: url(data:image/png;base64,AA) }</style>
    <script type="application/json">{"home": "https://example.org"}</script>
    <form action="#n"></form>
    """
    assert site.remote_references(text) == []
    assert loads_from_internet(text) == []


def test_css_references_ignores_comments():
    css = "/* @import url(https://a.example.com/x.css); */ .a { background: url('b.png') }"
    assert site.css_references(css) == ["b.png"]


# -- widgets become notes -----------------------------------------------------------------------


def widget_notebook() -> nbformat.NotebookNode:
    """A run notebook as nbclient leaves it: an interact (VBox of a slider and an Output)."""
    notebook = nbformat.v4.new_notebook()
    view = {"version_major": 2, "version_minor": 0, "model_id": "box"}
    cell = nbformat.v4.new_code_cell("viz.explore(draw, a=slider)")
    cell.outputs = [
        nbformat.v4.new_output(
            "display_data", data={"text/plain": "interactive(...)", site.WIDGET_VIEW: view}
        ),
        nbformat.v4.new_output(
            "execute_result",
            data={"text/plain": "interactive(...)", site.WIDGET_VIEW: view},
            execution_count=1,
        ),
    ]
    html_cell = nbformat.v4.new_code_cell("animation")
    html_cell.outputs = [
        nbformat.v4.new_output(
            "execute_result",
            data={
                "text/html": '<link rel="stylesheet"\nhref="https://maxcdn.bootstrapcdn.com/font-awesome/4.4.0/css/font-awesome.min.css">\n<img id="_anim_img1">',
                "text/plain": "<HTML>",
            },
            execution_count=2,
        )
    ]
    checks = nbformat.v4.new_code_cell(
        "exercise('lerp', hidden=[...])", metadata={"tags": ["checks"]}
    )
    notebook.cells = [nbformat.v4.new_markdown_cell("# Title"), cell, html_cell, checks]
    picture = {
        "output_type": "display_data",
        "metadata": {},
        "data": {"image/png": PNG, "text/plain": "<Figure>"},
    }
    notebook.metadata["widgets"] = {
        site.WIDGET_STATE: {
            "state": {
                "box": {
                    "model_name": "VBoxModel",
                    "state": {"children": ["IPY_MODEL_slider", "IPY_MODEL_out"]},
                },
                "slider": {"model_name": "FloatSliderModel", "state": {"value": 1.0}},
                "out": {"model_name": "OutputModel", "state": {"outputs": [picture]}},
                "unrelated": {"model_name": "OutputModel", "state": {"outputs": [dict(picture)]}},
            },
            "version_major": 2,
            "version_minor": 0,
        }
    }
    return notebook


def lesson_page(section: str = "lessons") -> site.Page:
    return site.Page(section, 1, site.TOPICS[0], Path(f"/course/{section}/01_interpolation.ipynb"))


def test_make_static_replaces_each_widget_by_one_note_and_its_first_picture():
    notebook = widget_notebook()
    assert site.make_static(notebook, lesson_page()) == 1
    outputs = notebook.cells[1].outputs
    assert [sorted(o.get("data", {})) for o in outputs] == [
        ["text/html"],
        ["image/png", "text/plain"],
    ]
    note = outputs[0].data["text/html"]
    assert "This slider needs a running kernel" in note
    assert "lessons/01_interpolation.ipynb" in note and "python3 course.py lab" in note
    assert 'href="01_interpolation.ipynb"' in note
    assert outputs[1].data["image/png"] == PNG
    assert "widgets" not in notebook.metadata
    assert site.WIDGET_VIEW not in nbformat.writes(notebook)
    assert len(notebook.cells) == 4  # a lesson keeps every cell


def test_make_static_unlinks_font_awesome_but_keeps_the_animation():
    notebook = widget_notebook()
    site.make_static(notebook, lesson_page())
    html_out = notebook.cells[2].outputs[0].data["text/html"]
    assert "font-awesome" not in html_out and "_anim_img1" in html_out


def test_make_static_hides_the_hidden_checks_of_a_solutions_page():
    notebook = widget_notebook()
    site.make_static(notebook, lesson_page("solutions"))
    assert [c.source for c in notebook.cells if "checks" in c.metadata.get("tags", [])] == []
    assert len(notebook.cells) == 3


def test_kernel_note_names_a_widget_without_sliders_as_a_widget():
    note = site.kernel_note(lesson_page(), [{"model_name": "ButtonModel"}], has_snapshot=False)
    assert "This widget needs a running kernel" in note and "initial values" not in note
    two = site.kernel_note(lesson_page(), [{"model_name": "IntSliderModel"}] * 2, has_snapshot=True)
    assert "These sliders need a running kernel" in two and "initial values" in two


# -- what is built, in which order --------------------------------------------------------------


def test_plan_lists_present_lessons_in_lecture_order_and_the_missing_ones(tmp_path):
    for name in ("05_easing", "01_interpolation", "03_quaternions"):
        write_notebook(tmp_path / "lessons" / f"{name}.ipynb", [("markdown", "# x")])
    write_notebook(tmp_path / "lessons" / "99_extra.ipynb", [("markdown", "# not a lesson")])
    write_notebook(tmp_path / "solutions" / "03_quaternions.ipynb", [("markdown", "# x")])
    plan = site.plan_site(tmp_path, solutions=True)
    assert [(p.section, p.topic.name) for p in plan.pages] == [
        ("lessons", "01_interpolation"),
        ("lessons", "03_quaternions"),
        ("lessons", "05_easing"),
        ("solutions", "03_quaternions"),
    ]
    assert [t.name for t in plan.missing["lessons"]] == ["02_arc_length", "04_path_following"]
    assert len(plan.missing["solutions"]) == 4
    assert "solutions" not in site.plan_site(tmp_path).missing


def test_index_lists_lessons_in_order_and_says_which_are_missing(tmp_path):
    for name in ("04_path_following", "01_interpolation", "02_arc_length"):
        write_notebook(tmp_path / "lessons" / f"{name}.ipynb", [("markdown", "# x")])
    text = site.render_index(site.plan_site(tmp_path))
    hrefs = [a["href"] for tag, a in tags(text) if tag == "a"]
    assert hrefs == [
        "lessons/01_interpolation.html",
        "lessons/02_arc_length.html",
        "lessons/04_path_following.html",
    ]
    assert site.COURSE_TITLE in text
    titles = [t.title for t in site.TOPICS]
    positions = [text.index(f">{title}<") for title in titles]
    assert positions == sorted(positions), "topics out of lecture order"
    assert text.count("Not written yet") == 2
    assert "lessons/03_quaternions.ipynb" in text and "lessons/05_easing.ipynb" in text
    assert 'id="solutions"' not in text
    for topic in site.TOPICS:
        assert topic.summary in html.unescape(text)


def test_index_with_solutions_has_a_solutions_section(tmp_path):
    write_notebook(tmp_path / "lessons" / "01_interpolation.ipynb", [("markdown", "# x")])
    write_notebook(tmp_path / "solutions" / "01_interpolation.ipynb", [("markdown", "# x")])
    text = site.render_index(site.plan_site(tmp_path, solutions=True))
    hrefs = [a["href"] for tag, a in tags(text) if tag == "a"]
    assert hrefs == ["lessons/01_interpolation.html", "solutions/01_interpolation.html"]
    assert 'id="solutions"' in text


# -- bad arguments ------------------------------------------------------------------------------


def test_no_lesson_at_all_is_a_clear_error(tmp_path):
    (tmp_path / "lessons").mkdir()
    with pytest.raises(ValueError, match=r"at least one lesson.*nothing to build"):
        site.build_site(tmp_path / "out", root=tmp_path)


def test_root_without_lessons_folder_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"root must be the course folder.*no lessons/"):
        site.build_site(tmp_path / "out", root=tmp_path)
    with pytest.raises(ValueError, match="is not a folder"):
        site.build_site(tmp_path / "out", root=tmp_path / "nowhere")


def test_out_that_would_overwrite_something_is_refused(course):
    (course / "notes.txt").write_text("mine")
    foreign = course.parent / "photos"
    foreign.mkdir()
    (foreign / "cat.jpg").write_text("meow")
    with pytest.raises(ValueError, match=r"out must be a folder.*is a file"):
        site.build_site(course / "notes.txt", root=course)
    with pytest.raises(ValueError, match=r"new or empty folder.*left alone"):
        site.build_site(foreign, root=course)
    with pytest.raises(ValueError, match="not be the course folder"):
        site.build_site(course, root=course)
    with pytest.raises(ValueError, match="not be the course folder or hold it"):
        site.build_site(course.parent, root=course)
    with pytest.raises(ValueError, match=r"outside the course's sources.*lessons/"):
        site.build_site(course / "lessons" / "site", root=course)
    with pytest.raises(ValueError, match="out must name a folder"):
        site.build_site("", root=course)
    assert (foreign / "cat.jpg").read_text() == "meow"


@pytest.mark.parametrize(
    "options, message",
    [
        ({"timeout": 0}, "timeout must be a positive whole number"),
        ({"jobs": -1}, "jobs must be a positive whole number"),
        ({"jobs": 1.5}, "jobs must be a positive whole number"),
        ({"solutions": "yes"}, "solutions must be True or False"),
    ],
)
def test_bad_options_are_refused(course, options, message):
    with pytest.raises(ValueError, match=message):
        site.build_site(course.parent / "out", root=course, **options)


def test_command_line_reports_bad_arguments(course, tmp_path, capsys):
    assert site.main(["--out", str(tmp_path / "out"), "--root", str(tmp_path / "nowhere")]) == 1
    assert "error: root must be the course folder" in capsys.readouterr().err
    with pytest.raises(SystemExit) as stop:
        site.main(["--solutions"])
    assert stop.value.code == 2
    assert "--out" in capsys.readouterr().err


# -- one real build -----------------------------------------------------------------------------


def test_build_writes_an_offline_site_and_never_touches_the_notebooks(course, tmp_path):
    source = course / "lessons" / "01_interpolation.ipynb"
    before = source.read_bytes()
    out = tmp_path / "site"
    write_notebook(
        course / "solutions" / "01_interpolation.ipynb",
        [
            ("markdown", "# Exercises"),
            ("code", "secret = 'hidden-check-inputs'", ["checks"]),
            ("code", "print(f'answer {len(secret)}')"),
        ],
    )
    built = site.build_site(out, root=course, solutions=True, jobs=2)

    assert source.read_bytes() == before
    assert sorted(p.relative_to(out).as_posix() for p in out.iterdir()) == [
        ".motionlib-site",
        "index.html",
        "lessons",
        "solutions",
        "static",
    ]
    assert [p.href for p in built.pages] == [
        "lessons/01_interpolation.html",
        "solutions/01_interpolation.html",
    ]
    solution = (out / "solutions" / "01_interpolation.html").read_text(encoding="utf-8")
    assert "answer 19" in solution  # the checks cell ran ...
    assert "hidden-check-inputs" not in solution  # ... but is not shown
    assert (out / "lessons" / "01_interpolation.ipynb").read_bytes() == before
    assert (out / "static" / "mathjax" / "MathJax.js").is_file()
    assert list(
        (out / "static" / "mathjax" / "fonts" / "HTML-CSS" / "STIX-Web" / "woff").glob("*.woff")
    )

    page = (out / "lessons" / "01_interpolation.html").read_text(encoding="utf-8")
    index = (out / "index.html").read_text(encoding="utf-8")
    for text in (page, index, (out / "static" / "site.css").read_text()):
        assert loads_from_internet(text) == []
    scripts = [a.get("src") for tag, a in tags(page) if tag == "script" and a.get("src")]
    assert scripts == ["../static/mathjax/MathJax.js?config=TeX-AMS-MML_HTMLorMML-full"]
    assert (out / "lessons" / scripts[0].split("?")[0]).resolve().is_file()
    styles = [a["href"] for tag, a in tags(page) if tag == "link"]
    assert styles == ["../static/site.css"]

    assert "widget-view+json" not in page and "widget-state+json" not in page
    # the explorer is precomputed: a picture per step of its slider, under a slider of the page
    assert "a running kernel" not in page
    assert page.count('class="ml-precomputed"') == 1
    player = page.split('class="ml-precomputed"', 1)[1].split("_anim_img")[0]
    assert "Precomputed pictures" in player
    ranges = [a for tag, a in tags(player) if tag == "input" and a.get("type") == "range"]
    data = json.loads(
        player.split('<script type="application/json">', 1)[1].split("</script>", 1)[0]
    )
    # a slider from 0 to 2 in steps of 0.01 shows 6 values 0.4 apart and its start, 1.0
    assert data["labels"][0] == ["0.00", "0.40", "0.80", "1.00", "1.20", "1.60", "2.00"]
    assert len(ranges) == 1 and ranges[0]["max"] == "6" and ranges[0]["value"] == "3"
    assert len(set(data["pictures"])) == 7
    assert re.search(r"<img[^>]+src=\"data:image/png;base64,", player)
    assert 'id="_anim_img' in page and "Next frame" in page
    assert "1.414214" in page  # the printed output is in the page
    assert "$$\\int_0^1" in page  # the maths is left for MathJax to typeset
    home = [a["href"] for tag, a in tags(page) if tag == "a" and "ml-home" in a.get("class", "")]
    assert home == ["../index.html", "../index.html"]
    assert "Not written yet" in index and 'id="solutions"' in index
    assert 'href="solutions/01_interpolation.html"' in index


def test_a_failing_notebook_stops_the_build_and_keeps_the_previous_site(course, tmp_path):
    out = tmp_path / "site"
    site.build_site(out, root=course, jobs=1)
    first = (out / "lessons" / "01_interpolation.html").read_text(encoding="utf-8")
    cells = [*LESSON_CELLS[:2], ("code", "raise RuntimeError('the lesson is broken')")]
    write_notebook(course / "lessons" / "01_interpolation.ipynb", cells)
    with pytest.raises(
        site.SiteBuildError, match=r"cell 3 raised RuntimeError: the lesson is broken"
    ):
        site.build_site(out, root=course, jobs=1)
    assert (out / "lessons" / "01_interpolation.html").read_text(encoding="utf-8") == first
    assert sorted(p.name for p in tmp_path.iterdir()) == ["course", "site"]  # no half-built folder
