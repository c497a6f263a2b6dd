"""Calling a student's function and saying, in one sentence, what went wrong.

Used on both sides: in the student's kernel by ``check`` and by the grader's harness, so that a
student sees the same message while working as in the feedback after grading.
"""

from __future__ import annotations

import sys
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Where library code lives: a frame there is not the student's.
_LIBRARY = tuple(
    {str(Path(p).resolve()) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    | {str(Path(__file__).resolve().parent.parent)}
)
#: Longest exception message quoted back to the student.
MAX_MESSAGE = 300


class NotDefined(Exception):
    """The notebook defines no function with the exercise's name."""


def find_function(namespace: dict[str, Any], name: str) -> Callable[..., Any]:
    """The function ``name`` in ``namespace``, or :class:`NotDefined` saying what is there."""
    if name not in namespace:
        raise NotDefined(f"no function named {name} is defined (was its cell run, or deleted?)")
    function = namespace[name]
    if not callable(function):
        raise NotDefined(f"{name} is a {type(function).__name__}, not a function")
    return function


def describe_exception(exc: BaseException) -> str:
    """A short message for an exception raised by the student's code.

    ``NotImplementedError`` (the released stub) reads "not implemented yet"; other exceptions
    give their type, message and the line of the student's code where they were raised, never
    a frame of the grader.
    """
    if isinstance(exc, NotImplementedError):
        return "not implemented yet"
    if isinstance(exc, NotDefined):
        return str(exc)
    try:
        text = str(exc)
    except Exception:  # a hostile __str__
        text = ""
    text = " ".join(text.split())
    if len(text) > MAX_MESSAGE:
        text = text[: MAX_MESSAGE - 3] + "..."
    message = f"raised {type(exc).__name__}" + (f": {text}" if text else "")
    where = _student_frame(exc)
    return f"{message} ({where})" if where else message


def _student_frame(exc: BaseException) -> str:
    try:
        frames = traceback.extract_tb(exc.__traceback__)
    except Exception:
        return ""
    for frame in reversed(frames):
        filename = str(frame.filename)
        if not filename.startswith(_LIBRARY) and not filename.startswith("<frozen"):
            return f"in {frame.name}, line {frame.lineno}"
    return ""


def call(function: Callable[..., Any], inputs: dict[str, Any]) -> tuple[Any, str | None]:
    """``function(**inputs)``: ``(result, None)``, or ``(None, message)`` if it raised.

    ``SystemExit`` is reported like any exception (a student's ``sys.exit()`` must not end the
    check); ``KeyboardInterrupt`` propagates, so that an interrupt still stops a long run.
    """
    try:
        return function(**inputs), None
    except KeyboardInterrupt:
        raise
    except BaseException as exc:
        return None, describe_exception(exc)


def encoded_answers(
    function: Callable[..., Any], inputs: list[dict[str, Any]]
) -> list[tuple[str | None, str | None]]:
    """``function`` called on each case (a fresh copy of its inputs), as the grader receives a
    kernel's answers: ``(encoded result, None)`` or ``(None, error message)`` per case.

    ``validate`` and its teaching checks run the instructor's mutants and variants this way, so
    that they are judged exactly as students' results are.
    """
    from . import values

    answers: list[tuple[str | None, str | None]] = []
    for case in inputs:
        result, error = call(function, values.roundtrip(case))
        if error is not None:
            answers.append((None, error))
            continue
        try:
            answers.append((values.dumps(result), None))
        except Exception as exc:
            answers.append((None, f"the result cannot be encoded ({exc})"))
    return answers
