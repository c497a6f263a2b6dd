"""Grade one answer's source in the real sandbox (``validate``'s "library" mutant uses it).

An exercise may declare ``library=``: the body of an answer that merely calls motionlib's own
implementation. :func:`library_answer` turns that body into a function with the reference's
signature, and :func:`grade_answer` grades any such source as a one-cell submission of the set,
in the same sandbox and with the same modules as a student's kernel, so that ``validate`` can
require that the library answer earns 0 points.
"""

from __future__ import annotations

import inspect
import json
import textwrap

from .grader import ExerciseOutcome, grade_one
from .kernel import Sandbox
from .notebook import ExerciseSet
from .submissions import Submission

SETUP = "import numpy as np"


def library_answer(exercise_set: ExerciseSet, name: str, body: str) -> str:
    """``def name(<the reference's parameters>):`` with ``body`` (statements) as its body."""
    if name not in exercise_set.references:
        raise ValueError(
            f"{exercise_set.name} has no exercise {name!r}; expected one of "
            f"{', '.join(exercise_set.references)}."
        )
    signature = inspect.signature(exercise_set.references[name])
    return f"def {name}{signature}:\n{textwrap.indent(textwrap.dedent(body).strip(), '    ')}\n"


def grade_answer(
    exercise_set: ExerciseSet, name: str, source: str, sandbox: Sandbox, seed: int = 0
) -> ExerciseOutcome:
    """Grade ``source`` (a cell defining ``name``) as a submission of ``exercise_set`` alone.

    Runs in ``sandbox`` like any submission (the set's ``modules`` apply); returns the outcome
    of exercise ``name`` (its ``score`` out of ``points``). Raises ValueError if grading failed.
    """
    cells = [SETUP, source]
    notebook = {
        "nbformat": 4,
        "nbformat_minor": 5,
        "metadata": {"motionlib": {"exercise_set": exercise_set.name, "title": exercise_set.title}},
        "cells": [
            {"cell_type": "code", "source": text, "metadata": {}, "outputs": [],
             "execution_count": None}
            for text in cells
        ],
    }  # fmt: skip
    submission = Submission(f"library-{name}", f"library answer of {name}",
                            json.dumps(notebook).encode())  # fmt: skip
    result = grade_one(submission, {exercise_set.name: exercise_set}, sandbox, seed)
    if result.status != "graded":
        raise ValueError(f"the answer of {name} could not be graded: {result.message}")
    return next(e for e in result.exercises if e.name == name)
