"""Saying which definition is graded when an exercise's function is defined in several cells.

The grader runs the code cells of a notebook top to bottom, so it grades the definition of the
*last* cell that defines the function; ``check()`` tests the definition that exists when it runs,
the one of the cell run last. Both say so when there is more than one definition, and whether
the definitions are the same code (parsed, never run).
"""

from __future__ import annotations

import ast
from collections.abc import Sequence
from typing import Any

from ._parse import parse


def _without_magics(source: str) -> str:
    return "\n".join(
        "" if line.lstrip().startswith(("%", "!")) else line for line in source.splitlines()
    )


def _definition(source: str, name: str) -> str | None:
    """The code of the last top-level ``def name`` of ``source`` (positions dropped), if any."""
    try:
        tree = parse(_without_magics(source))
    except (SyntaxError, ValueError, RecursionError, MemoryError, SystemError):
        # SystemError: CPython 3.11's cross-thread AST race, past its retries (see _parse);
        # the redefinition note is optional, so it is dropped rather than failing a grade
        return None
    found = None
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and node.name == name:
            node.body = [s for s in node.body if not _is_docstring(s)] or node.body
            found = ast.dump(node, include_attributes=False)
    return found


def _is_docstring(statement: ast.stmt) -> bool:
    return (
        isinstance(statement, ast.Expr)
        and isinstance(statement.value, ast.Constant)
        and isinstance(statement.value.value, str)
    )


def definitions(sources: Sequence[str], name: str) -> list[tuple[int, str]]:
    """``(position, code)`` of each source that defines ``name`` at top level, in order."""
    found = []
    for position, source in enumerate(sources):
        if name not in source:  # most cells: nothing to parse
            continue
        code = _definition(source, name)
        if code is not None:
            found.append((position, code))
    return found


def _cells(labels: Sequence[str]) -> str:
    return ", ".join(labels[:-1]) + f" and {labels[-1]}" if len(labels) > 1 else labels[0]


def notebook_note(cells: Sequence[Any], name: str) -> str | None:
    """The grader's note for a notebook whose code ``cells`` define ``name`` more than once
    (``cells`` have ``index``, 0-based, and ``source``); ``None`` for one definition or none."""
    found = definitions([c.source for c in cells], name)
    if len(found) < 2:
        return None
    labels = [f"cell {cells[position].index + 1}" for position, _ in found]
    same = len({code for _, code in found}) == 1
    return (
        f"{name} is defined in {len(found)} cells ({_cells(labels)}); the grader runs the "
        f"notebook top to bottom and graded the last definition, in {labels[-1]}"
        + (" (the definitions are the same code)." if same else "; the definitions differ.")
    )


def kernel_note(namespace: dict[str, Any], name: str) -> str | None:
    """``check()``'s note: which of the cells run in this kernel defined the tested ``name``.

    Reads IPython's input history (``In``) from the notebook's namespace; a cell run twice
    counts once. ``None`` outside IPython or with fewer than two different definitions.
    """
    history = namespace.get("In")
    if not isinstance(history, list) or not all(isinstance(s, str) for s in history):
        return None
    found = definitions(history, name)
    distinct: dict[str, int] = {}
    for position, code in found:
        distinct.pop(code, None)
        distinct[code] = position  # the latest run of each different definition
    if len(distinct) < 2:
        return None
    runs = [f"In [{position}]" for position in sorted(distinct.values())]
    return (
        f"note: {name} has {len(distinct)} different definitions in the cells you ran "
        f"({_cells(runs)}); this check tested the one run last, {runs[-1]}. The grader runs the "
        "notebook top to bottom and grades the definition in the last cell that defines it: "
        "keep one definition."
    )
