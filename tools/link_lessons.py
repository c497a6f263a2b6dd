"""Link each lesson section to the exercises that practise it, from the exercises' own links.

    python tools/link_lessons.py          # rewrite the "*Practise it:*" lines of the lessons
    python tools/link_lessons.py --check  # exit 1 if a line is stale or an exercise links a
                                          # heading the lesson does not have

An exercise statement in ``solutions/NN_topic.ipynb`` links the lesson section it needs as
``../lessons/NN_topic.ipynb#ANCHOR``, the anchor being the heading text with spaces replaced by
``-`` (as JupyterLab makes it). This tool inverts those links: under each linked heading of the
lesson it writes one line naming the exercises (number, title, function) and the exercise
notebook. A set whose statements link no lesson heading yet is left as it is. Markdown only:
run ``tools/nb.py canon`` afterwards (no outputs change).
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
MARK = "*Practise it:*"
HEADING = re.compile(r"## (\d+)\. (.*?) \(")


def anchor(heading: str) -> str:
    """JupyterLab's anchor of a Markdown heading line: its text, spaces replaced by '-'."""
    return heading.lstrip("#").strip().replace(" ", "-")


def exercise_links(solutions: Path, topic: str) -> dict[str, list[tuple[str, str, str]]]:
    """``{anchor: [(number, title, function), ...]}`` from a set's links into its lesson."""
    nb = nbformat.read(solutions, as_version=4)
    sections: list[list] = []  # [heading, exercise name, markdown texts]
    for cell in nb.cells:
        if cell.cell_type == "markdown" and HEADING.match(cell.source):
            sections.append([cell.source.splitlines()[0], None, [cell.source]])
        elif sections:
            if cell.cell_type == "markdown":
                sections[-1][2].append(cell.source)
            name = cell.metadata.get("motionlib", {}).get("exercise")
            if name and sections[-1][1] is None:
                sections[-1][1] = name
    links: dict[str, list[tuple[str, str, str]]] = {}
    # balanced parentheses are allowed in a Markdown link destination, as in "$G(u)$"
    pattern = re.compile(rf"\.\./lessons/{re.escape(topic)}\.ipynb#((?:[^()\s]|\([^()\s]*\))+)\)")
    for heading, name, texts in sections:
        if name is None:
            continue
        number, title = HEADING.match(heading).groups()
        for target in pattern.findall("\n".join(texts)):
            entries = links.setdefault(target, [])
            if (number, title, name) not in entries:
                entries.append((number, title, name))
    return links


def practise_line(topic: str, entries: list[tuple[str, str, str]]) -> str:
    word = "exercise" if len(entries) == 1 else "exercises"
    listed = "; ".join(f"{n}, *{t}* (`{x}`)" for n, t, x in entries)
    return f"{MARK} {word} {listed} in [`exercises/{topic}.ipynb`](../exercises/{topic}.ipynb)."


def relink(lesson: Path, solutions: Path) -> tuple[nbformat.NotebookNode, list[str]]:
    """The lesson with its practise lines rewritten, and the problems found."""
    topic = lesson.stem
    nb = nbformat.read(lesson, as_version=4)
    links = exercise_links(solutions, topic) if solutions.exists() else {}
    if not links:
        return nb, []
    headings = {}
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            cell.source = re.sub(rf"\n\n{re.escape(MARK)}[^\n]*", "", cell.source)
            for line in cell.source.split("\n"):
                if line.startswith("#"):
                    headings[anchor(line)] = (cell, line)
    problems = [
        f"{solutions.name} links {topic}.ipynb#{a}, which is no heading of the lesson"
        for a in links
        if a not in headings
    ]
    for target, entries in links.items():
        if target in headings:
            cell, line = headings[target]
            lines = cell.source.split("\n")
            i = lines.index(line)
            lines[i + 1 : i + 1] = ["", practise_line(topic, entries)]
            cell.source = "\n".join(lines)
    return nb, problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only report stale lessons")
    args = parser.parse_args(argv)
    failed = False
    for lesson in sorted((ROOT / "lessons").glob("*.ipynb")):
        nb, problems = relink(lesson, ROOT / "solutions" / lesson.name)
        for problem in problems:
            print(problem)
            failed = True
        old = nbformat.read(lesson, as_version=4)
        changed = [c.source for c in old.cells] != [c.source for c in nb.cells]
        if changed and args.check:
            print(f"{lesson.name}: its practise lines are stale; run tools/link_lessons.py")
            failed = True
        elif changed:
            nbformat.write(nb, lesson)
            print(f"relinked {lesson.relative_to(ROOT)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
