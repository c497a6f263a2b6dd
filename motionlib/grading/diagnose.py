"""Naming the mistake: a failed result that agrees with a declared mistake gets its diagnosis.

An exercise declares its usual mistakes with :func:`motionlib.grading.spec.mistake`, each a wrong
answer and one sentence. When a student's result fails a case of a check and agrees with a
mistake's result on that case's inputs, under the check's own comparison and tolerance, the
student reads that mistake's diagnosis:

- ``check()`` runs in the student's kernel, where the mistakes do not exist: ``release`` ships,
  per public case, each diagnosed mistake's result and diagnosis (:func:`shipped_mistakes`), and
  :func:`matching` compares the student's result with them;
- the grader computes the mistakes' results on each student's inputs in its own process
  (:func:`grader_diagnoses`), so that a failed hidden check names the mistake without showing
  its inputs or expected values (:func:`hidden_message`).

Only mistakes that themselves fail the case count: agreeing with a mistake that gives the right
value there says nothing.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from . import values
from .calling import call
from .compare import COMPARISONS, compare, format_array, same_structure

#: Longest text of a case's inputs shown with a failed public check.
MAX_INPUTS = 300
#: Longest text of one input.
MAX_INPUT = 90


def _comparison(name: str) -> str:
    return name if name in COMPARISONS else "allclose"


def _quiet_compare(name: str, expected: Any, got: Any, rtol: float, atol: float) -> str | None:
    try:
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            return compare(_comparison(name), expected, got, rtol, atol)
    except Exception as exc:  # odd data: it does not agree
        return f"not comparable ({type(exc).__name__})"


def mistake_result(function: Any, inputs: dict[str, Any]) -> tuple[bool, Any]:
    """``(True, result)`` of a mistake on ``inputs`` as plain data, ``(False, None)`` if it
    raised or returned something that cannot travel as plain data."""
    result, error = call(function, values.roundtrip(inputs))
    if error is not None:
        return False, None
    try:
        return True, values.roundtrip(result)
    except (values.EncodingError, ValueError, TypeError):
        return False, None


def fails(check: Any, inputs: dict[str, Any], expected: Any, result: Any) -> bool:
    """Whether ``result`` fails ``check`` on this case (comparison, or property if it has one)."""
    prop = getattr(check, "property", None)
    if prop is not None:
        if same_structure(expected, result) is not None:
            return True
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                return prop(values.roundtrip(inputs), result) is not None
        except Exception:
            return True
    return _quiet_compare(check.compare, expected, result, check.rtol, check.atol) is not None


def shipped_mistakes(
    exercise: Any, check: Any, inputs: dict[str, Any], expected: Any
) -> list[dict[str, Any]]:
    """What ``release`` ships for one public case: each diagnosed mistake that fails it, as
    ``{"diagnosis": sentence, "result": encoded result}``, in declaration order."""
    shipped = []
    for mistake in getattr(exercise, "mistakes", ()):
        ok, result = mistake_result(mistake.function, inputs)
        if ok and fails(check, inputs, expected, result):
            shipped.append({"diagnosis": mistake.diagnosis, "result": values.encode(result)})
    return shipped


def matching(
    candidates: list[tuple[str, Any]], compare_name: str, rtol: float, atol: float, got: Any
) -> list[str]:
    """The diagnoses of the ``(diagnosis, result)`` candidates that ``got`` agrees with."""
    found: list[str] = []
    for diagnosis, result in candidates:
        if diagnosis in found:
            continue
        if _quiet_compare(compare_name, result, got, rtol, atol) is None:
            found.append(diagnosis)
    return found


def matching_shipped(case: dict[str, Any], check: dict[str, Any], got: Any) -> list[str]:
    """``check()``'s side: the shipped diagnoses of a public case that ``got`` agrees with."""
    candidates = []
    for item in case.get("mistakes") or ():
        try:
            candidates.append((str(item["diagnosis"]), values.decode(item["result"])))
        except (KeyError, TypeError, ValueError, values.EncodingError):
            continue
    return matching(candidates, check["compare"], check["rtol"], check["atol"], got)


def grader_diagnoses(planned: Any, index: int, got: Any) -> list[str]:
    """The grader's side: diagnoses of the mistakes that fail case ``index`` of a planned check
    and agree with the student's result ``got`` there (computed here, cached on ``planned``)."""
    mistakes = getattr(planned.exercise, "mistakes", ())
    if not mistakes:
        return []
    cache = planned.__dict__.setdefault("_mistake_results", {})
    if index not in cache:
        inputs, expected = planned.inputs[index], planned.expected[index]
        results = []
        for mistake in mistakes:
            ok, result = mistake_result(mistake.function, inputs)
            if ok and fails(planned.check, inputs, expected, result):
                results.append((mistake.diagnosis, result))
        cache[index] = results
    check = planned.check
    # A property check has no single right value; agreeing means equal within its tolerance.
    name = check.compare if getattr(check, "property", None) is None else "allclose"
    return matching(cache[index], name, check.rtol, check.atol, got)


def hidden_message(check: Any, expected: Any, got: Any, message: str) -> str:
    """What a student reads for a failed hidden case: the kind of failure, never the inputs or
    the expected values (``message`` is the comparison's full sentence, kept for the grader)."""
    structure = same_structure(expected, got)
    if structure is not None:
        return structure
    if check.compare == "exact":
        return "the result is not the reference's (compared exactly)"
    if check.compare == "same_rotation":
        return (
            "not the reference's rotation (up to the sign of the quaternion) within the "
            f"tolerance rtol={check.rtol:g}, atol={check.atol:g}"
        )
    return (
        f"the values differ from the reference's beyond the tolerance rtol={check.rtol:g}, "
        f"atol={check.atol:g}"
    )


def _short(value: Any) -> str:
    if isinstance(value, float):
        text = f"{value:.10g}"
    elif isinstance(value, (np.ndarray, list, tuple)):
        try:
            array = np.asarray(value)
        except ValueError:
            array = None
        if array is not None and array.dtype.kind in "biuf":
            text = format_array(array)
        elif isinstance(value, np.ndarray):
            text = f"an array of shape {value.shape} and dtype {value.dtype}"
        else:
            inner = ", ".join(_short(v) for v in value[:6])
            text = f"[{inner}{', ...' if len(value) > 6 else ''}]"
    elif isinstance(value, dict):
        inner = ", ".join(f"{k!r}: {_short(v)}" for k, v in list(value.items())[:6])
        text = "{" + inner + (", ..." if len(value) > 6 else "") + "}"
    else:
        text = repr(value)
    return text if len(text) <= MAX_INPUT else text[: MAX_INPUT - 3] + "..."


def inputs_text(inputs: dict[str, Any]) -> str:
    """The inputs of a case as ``p0=[1, 2], u=0.5``, each abbreviated when large."""
    text = ", ".join(f"{name}={_short(value)}" for name, value in inputs.items())
    return text if len(text) <= MAX_INPUTS else text[: MAX_INPUTS - 3] + "..."
