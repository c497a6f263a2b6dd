"""Reading notebooks: solutions (trusted, executed here) and submissions (untrusted, only parsed).

A solutions notebook ``solutions/NN_topic.ipynb`` has the notebook metadata
``{"motionlib": {"exercise_set": "NN_topic", "title": "...", "modules": ["curves"]}}`` (``modules``:
the motionlib subpackages its graded kernel may import, see :mod:`motionlib.grading.library`;
default none) and cells recognised by tag:

============  ==========================================================================
(untagged)    markdown: the statement; code: kept as it is (``check("name")`` calls, demos)
``setup``     imports and ``check = checker("NN_topic")``; kept verbatim
``answer``    defines the function named by the cell metadata ``{"motionlib": {"exercise":
              "name"}}``; its reference body sits between ``### BEGIN SOLUTION`` and
              ``### END SOLUTION``
``checks``    declares the exercise's checks with :mod:`motionlib.grading.spec`; solutions only
============  ==========================================================================

:func:`load_set` runs the ``setup``, ``answer`` and ``checks`` cells of a solutions notebook in
a fresh namespace of this process (the instructor's code is trusted) and returns the exercises
with their reference functions. :func:`read_notebook` parses any notebook without running it;
it is the only thing the grader does with a student's file in its own process.
"""

from __future__ import annotations

import ast
import json
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import library, spec
from ._parse import parse
from .spec import Exercise

#: Largest notebook file read (bytes).
MAX_NOTEBOOK_BYTES = 20_000_000
BEGIN = "### BEGIN SOLUTION"
END = "### END SOLUTION"
SET_NAME = re.compile(r"^\d\d_[A-Za-z0-9_]+$")


class NotebookError(ValueError):
    """A notebook that cannot be read, or a solutions notebook that breaks the format."""


@dataclass(frozen=True)
class Cell:
    """The parts of a notebook cell the grader uses."""

    index: int
    kind: str  # "code", "markdown" or "raw"
    source: str
    tags: tuple[str, ...] = ()
    exercise: str | None = None  # cell metadata motionlib.exercise (answer cells)
    raw: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)


@dataclass(frozen=True)
class Notebook:
    """A parsed notebook: its ``motionlib`` metadata and its cells."""

    metadata: dict[str, Any]
    cells: tuple[Cell, ...]
    raw: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def exercise_set(self) -> str | None:
        value = self.metadata.get("exercise_set")
        return value if isinstance(value, str) else None

    @property
    def code_cells(self) -> tuple[Cell, ...]:
        return tuple(cell for cell in self.cells if cell.kind == "code")


def _text(source: Any) -> str:
    if isinstance(source, str):
        return source
    if isinstance(source, list) and all(isinstance(line, str) for line in source):
        return "".join(source)
    return ""


def parse_notebook(text: str | bytes, label: str = "the notebook") -> Notebook:
    """Parse notebook JSON (nbformat 4) without trusting any part of it.

    Raises :class:`NotebookError` for text that is not a notebook; odd cells (unknown types,
    sources that are not text) are kept with an empty source rather than rejected, so that a
    damaged submission still gets credit for its readable cells.
    """
    if len(text) > MAX_NOTEBOOK_BYTES:
        raise NotebookError(f"{label} is larger than {MAX_NOTEBOOK_BYTES // 1_000_000} MB.")
    try:
        data = json.loads(text)
    except (ValueError, RecursionError) as exc:
        where = f" (line {exc.lineno})" if isinstance(exc, json.JSONDecodeError) else ""
        raise NotebookError(f"{label} is not valid JSON{where}.") from None
    if not isinstance(data, dict) or not isinstance(data.get("cells"), list):
        raise NotebookError(f"{label} is not a Jupyter notebook (no list of cells).")
    if data.get("nbformat") != 4:
        raise NotebookError(
            f"{label} has nbformat {data.get('nbformat')!r}; expected a version 4 notebook."
        )
    metadata = data.get("metadata") if isinstance(data.get("metadata"), dict) else {}
    ours = metadata.get("motionlib") if isinstance(metadata.get("motionlib"), dict) else {}
    cells = []
    for index, raw in enumerate(data["cells"]):
        if not isinstance(raw, dict):
            continue
        meta = raw.get("metadata") if isinstance(raw.get("metadata"), dict) else {}
        tags = meta.get("tags") if isinstance(meta.get("tags"), list) else []
        cell_ours = meta.get("motionlib") if isinstance(meta.get("motionlib"), dict) else {}
        exercise = cell_ours.get("exercise")
        kind = raw.get("cell_type")
        cells.append(
            Cell(
                index=index,
                kind=kind if kind in ("code", "markdown", "raw") else "raw",
                source=_text(raw.get("source")),
                tags=tuple(t for t in tags if isinstance(t, str)),
                exercise=exercise if isinstance(exercise, str) else None,
                raw=raw,
            )
        )
    return Notebook(dict(ours), tuple(cells), data)


def read_notebook(path: str | Path) -> Notebook:
    """Read and parse the notebook at ``path`` (see :func:`parse_notebook`)."""
    path = Path(path)
    try:
        with path.open("rb") as file:
            text = file.read(MAX_NOTEBOOK_BYTES + 1)
    except OSError as exc:
        raise NotebookError(f"{path.name} cannot be read: {exc.strerror}.") from None
    return parse_notebook(text, path.name)


def defined_functions(source: str) -> set[str]:
    """Names of the functions a cell defines at top level (parsed, never run)."""
    try:
        tree = parse(_without_magics(source))
    except (SyntaxError, ValueError, RecursionError, MemoryError):
        return set()
    return {
        node.name for node in tree.body if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
    }


def _without_magics(source: str) -> str:
    # IPython line magics and shell escapes are not Python; the grader's process skips them.
    return "\n".join(
        "" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines()
    )


@dataclass
class ExerciseSet:
    """A loaded solutions notebook: its exercises in order, each with its reference function."""

    name: str
    title: str
    path: Path
    notebook: Notebook
    exercises: dict[str, Exercise]
    references: dict[str, Callable[..., Any]]
    modules: tuple[str, ...] = ()  # motionlib subpackages the graded kernel may import

    @property
    def points(self) -> float:
        return sum(exercise.points for exercise in self.exercises.values())


def answer_cells(notebook: Notebook) -> list[Cell]:
    """The ``answer`` cells, each naming its exercise."""
    return [cell for cell in notebook.cells if "answer" in cell.tags]


def load_set(path: str | Path) -> ExerciseSet:
    """Run the setup, answer and checks cells of the solutions notebook at ``path``.

    Raises :class:`NotebookError` with a sentence naming the notebook and the cell when the
    notebook breaks the format (see the module docstring) or one of its cells fails.
    """
    path = Path(path)
    notebook = read_notebook(path)
    name = notebook.exercise_set
    if not name or not SET_NAME.match(name):
        raise NotebookError(
            f"{path.name} needs notebook metadata motionlib.exercise_set of the form 'NN_topic'; "
            f"got {name!r}."
        )
    if name != path.stem:
        raise NotebookError(f"{path.name} declares exercise_set {name!r}; expected {path.stem!r}.")
    title = notebook.metadata.get("title")
    if not isinstance(title, str) or not title:
        raise NotebookError(f"{path.name} needs notebook metadata motionlib.title (a string).")
    modules = _modules(notebook, path)
    answers = answer_cells(notebook)
    order: list[str] = []
    for cell in answers:
        where = f"{path.name}, cell {cell.index}"
        if cell.kind != "code" or not cell.exercise:
            raise NotebookError(
                f"{where}: an answer cell must be code with metadata motionlib.exercise."
            )
        if cell.exercise not in defined_functions(cell.source):
            raise NotebookError(f"{where}: the answer cell must define def {cell.exercise}(...).")
        if BEGIN not in cell.source or END not in cell.source:
            raise NotebookError(f"{where}: the answer cell needs {BEGIN} and {END} lines.")
        if cell.exercise in order:
            raise NotebookError(f"{where}: a second answer cell for {cell.exercise!r}.")
        order.append(cell.exercise)
    namespace: dict[str, Any] = {"__name__": f"motionlib_solutions_{name}"}
    with spec.collecting() as declared:
        for cell in notebook.cells:
            if cell.kind == "code" and {"setup", "answer", "checks"} & set(cell.tags):
                _run_cell(cell, namespace, f"{path.name}, cell {cell.index}")
    exercises: dict[str, Exercise] = {}
    for exercise in declared:
        if exercise.name in exercises:
            raise NotebookError(f"{path.name} declares exercise {exercise.name!r} twice.")
        if exercise.name not in order:
            raise NotebookError(
                f"{path.name} declares checks for {exercise.name!r} but has no answer cell for it."
            )
        exercises[exercise.name] = exercise
    missing = [n for n in order if n not in exercises]
    if missing:
        raise NotebookError(f"{path.name} has answer cells without checks: {missing}.")
    ordered = {n: exercises[n] for n in order}
    references = {n: namespace[n] for n in order}
    return ExerciseSet(name, title, path, notebook, ordered, references, modules)


def _modules(notebook: Notebook, path: Path) -> tuple[str, ...]:
    """The notebook's ``modules`` metadata, checked (names, and what those modules import)."""
    declared = notebook.metadata.get("modules", [])
    if not isinstance(declared, list) or not all(isinstance(m, str) for m in declared):
        raise NotebookError(
            f"{path.name}: metadata motionlib.modules must be a list of names; got {declared!r}."
        )
    try:
        modules = library.allowed(declared)
    except ValueError as exc:
        raise NotebookError(f"{path.name}: {exc}") from None
    for module, needs in library.missing_dependencies(modules).items():
        raise NotebookError(
            f"{path.name}: motionlib.{module} imports {', '.join(sorted(needs))}, which "
            "motionlib.modules does not allow; add them (or do not allow it)."
        )
    return modules


def _run_cell(cell: Cell, namespace: dict[str, Any], where: str) -> None:
    try:
        code = compile(_without_magics(cell.source), f"<{where}>", "exec")
        exec(code, namespace)  # the instructor's own notebook: trusted code
    except Exception as exc:
        raise NotebookError(f"{where} failed: {type(exc).__name__}: {exc}") from exc


def load_sets(directory: str | Path) -> dict[str, ExerciseSet]:
    """Every ``NN_*.ipynb`` solutions notebook in ``directory``, loaded, by set name."""
    directory = Path(directory)
    if not directory.is_dir():
        raise NotebookError(f"the solutions folder {directory} does not exist.")
    sets = {}
    for path in sorted(directory.glob("[0-9][0-9]_*.ipynb")):
        loaded = load_set(path)
        sets[loaded.name] = loaded
    return sets
