"""Comparisons of a student's result with the expected value, chosen by name in a check.

Each comparison takes ``(expected, got, rtol, atol)``, both plain data as
:func:`motionlib.grading.values.decode` returns it, and gives ``None`` when ``got`` is right or
one short sentence saying what is wrong ("expected shape (3,), got (2,)"). The same functions run
in the grader (hidden checks, trusted) and in the student's kernel (``check``, feedback only).

=====================  =========================================================================
``"allclose"``         same shape, numeric (ints or floats), NaN only where expected, and
                       :math:`|g - e| \\le \\mathrm{atol} + \\mathrm{rtol}\\,|e|` elementwise;
                       lists, tuples and dicts are compared item by item
``"same_rotation"``    unit quaternions (last axis 4, w first) equal up to sign: :math:`q` and
                       :math:`-q` are the same rotation
``"exact"``            equal values of the same kind: integers, strings, booleans, ``None``,
                       or integer/boolean arrays
=====================  =========================================================================
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .values import ARRAY_PREFIX, Unsupported

Comparison = Callable[[Any, Any, float, float], "str | None"]

#: Comparisons by name; checks refer to them with ``compare="..."``.
COMPARISONS: dict[str, Comparison] = {}


def register(name: str) -> Callable[[Comparison], Comparison]:
    """Decorator adding a comparison to :data:`COMPARISONS` under ``name``."""

    def add(function: Comparison) -> Comparison:
        COMPARISONS[name] = function
        return function

    return add


def compare(name: str, expected: Any, got: Any, rtol: float, atol: float) -> str | None:
    """Run the comparison ``name``; ``None`` when ``got`` matches ``expected``."""
    return COMPARISONS[name](expected, got, rtol, atol)


def describe(value: Any) -> str:
    """A few words saying what ``value`` is: "None", "an array of shape (3,)", "a str"."""
    if value is None:
        return "None"
    if isinstance(value, Unsupported):
        return f"an object of type {value.type_name}"
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape} and dtype {value.dtype}"
    if isinstance(value, bool):
        return f"the boolean {value}"
    if isinstance(value, (int, float)):
        return f"the number {value:.10g}"
    if isinstance(value, str):
        text = value if len(value) <= 40 else value[:37] + "..."
        return f"the string {text!r}"
    if isinstance(value, list):
        return f"a list of {len(value)} items"
    if isinstance(value, dict):
        return f"a dict with keys {sorted(value)[:6]}"
    return f"a {type(value).__name__}"


def _index(index: tuple[int, ...]) -> str:
    return str(index[0]) if len(index) == 1 else str(tuple(index))


def _number(x: Any, digits: int = 10) -> str:
    return f"{x:.{digits}g}" if isinstance(x, (float, np.floating)) else str(x)


def format_array(array: Any, digits: int = 10, items: int = 6) -> str:
    """A numeric array as ``[1, 2.5, -3]`` (nested for more axes), numbers with ``digits``
    significant digits, each axis longer than ``items`` abbreviated as ``[a, b, c, ..., z]``."""
    array = np.asarray(array)
    if array.ndim == 0:
        value = array.item()
        return _number(float(value), digits) if array.dtype.kind == "f" else str(value)
    rows = [format_array(row, digits, items) for row in array[: items // 2]]
    if len(array) > items:
        rows.append("...")
        rows += [format_array(row, digits, items) for row in array[-(items // 2) :]]
    else:
        rows += [format_array(row, digits, items) for row in array[items // 2 :]]
    return "[" + ", ".join(rows) + "]"


def _digits(a: Any, b: Any, least: int = 10) -> int:
    """Significant digits that show where ``a`` and ``b`` differ: one more than the fewest that
    print them differently, at least ``least``, and a count that prints them differently (at
    most 17, all a float has).

    The last condition is not implied: numbers on either side of a rounding tie differ at few
    digits and agree at more (1.625 and 1.625000000002 are 1.62 and 1.63, then both 1.625).
    """

    def differ(digits: int) -> bool:
        return f"{float(a):.{digits}g}" != f"{float(b):.{digits}g}"

    fewest = next((d for d in range(1, 18) if differ(d)), 17)
    digits = min(max(least, fewest + 1), 17)
    while digits < 17 and not differ(digits):
        digits += 1
    return digits


def _is_numeric(value: Any) -> bool:
    """Whether ``value`` is a number or a (possibly nested) rectangular array of numbers."""
    if isinstance(value, bool) or value is None:
        return False
    if isinstance(value, (int, float)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype.kind in "iuf"
    if isinstance(value, list):
        try:
            array = np.asarray(value)
        except ValueError:
            return False
        return array.dtype.kind in "iuf"
    return False


def _as_number_array(got: Any, expected: np.ndarray) -> tuple[np.ndarray | None, str | None]:
    """``got`` as a float array the shape of ``expected``, or a message saying why not."""
    wanted = "a single number" if expected.ndim == 0 else f"an array of shape {expected.shape}"
    if got is None:
        return None, "returned None"
    if isinstance(got, Unsupported):
        if got.type_name.startswith(ARRAY_PREFIX):
            return None, f"expected floats, got dtype {got.type_name[len(ARRAY_PREFIX) :]}"
        return None, f"returned an object of type {got.type_name}; expected {wanted}"
    if isinstance(got, (str, dict, bool)):
        return None, f"returned {describe(got)}; expected {wanted}"
    if isinstance(got, list):
        try:
            array = np.asarray(got)
        except ValueError:
            return None, f"returned a ragged list (items of different lengths); expected {wanted}"
    else:
        array = np.asarray(got)
    if array.dtype.kind not in "iuf":
        return None, f"expected floats, got dtype {array.dtype}"
    if array.shape != expected.shape:
        if expected.ndim == 0:
            return None, f"expected a single number, got an array of shape {array.shape}"
        return None, f"expected shape {expected.shape}, got {array.shape}"
    return array.astype(float), None


def _first_difference(
    got: np.ndarray, expected: np.ndarray, close: np.ndarray, rtol: float, atol: float
) -> str | None:
    """The message for the first element where ``close`` is False, if any."""
    if close.all():
        return None
    # A NaN the reference does not have is the likeliest bug: report it before any other.
    stray_nan = np.isnan(got) & ~np.isnan(expected)
    bad = np.argwhere(stray_nan if stray_nan.any() else ~close)
    index = tuple(int(i) for i in bad[0])
    g, e = got[index], expected[index]
    where = f" at index {_index(index)}" if expected.ndim else ""
    if np.isnan(g) and not np.isnan(e):
        return f"NaN{where}; expected {_number(e)}"
    if np.isnan(e) and not np.isnan(g):
        return f"expected NaN{where}, got {_number(g)}"
    if np.isinf(g) and not np.isinf(e):
        return f"{_number(g)}{where}; expected {_number(e)}"
    differ = int((~close).sum())
    count = f" ({differ} of {expected.size} values differ)" if expected.size > 1 else ""
    digits = _digits(g, e)
    error, allowed = abs(float(g) - float(e)), atol + rtol * abs(float(e))
    shown = _digits(error, allowed, least=3)
    return (
        f"expected {_number(e, digits)}{where}, got {_number(g, digits)}{count}; "
        f"error {error:.{shown}g} > tolerance {allowed:.{shown}g} "
        f"(atol={atol:g} + rtol={rtol:g} * |expected|)"
    )


@register("allclose")
def allclose(expected: Any, got: Any, rtol: float, atol: float) -> str | None:
    """Numbers and arrays within tolerance; containers item by item; other values exactly."""
    if isinstance(expected, dict):
        if not isinstance(got, dict):
            return f"returned {describe(got)}; expected a dict with keys {sorted(expected)}"
        if sorted(got) != sorted(expected):
            return f"expected a dict with keys {sorted(expected)}, got keys {sorted(got)[:10]}"
        for key in expected:
            message = allclose(expected[key], got[key], rtol, atol)
            if message:
                return f"[{key!r}]: {message}"
        return None
    if not _is_numeric(expected):
        if isinstance(expected, list):
            return _items(expected, got, rtol, atol)
        return exact(expected, got, rtol, atol)
    e = np.asarray(expected, dtype=float)
    g, message = _as_number_array(got, e)
    if g is None:
        return message
    return _first_difference(
        g, e, np.isclose(g, e, rtol=rtol, atol=atol, equal_nan=True), rtol, atol
    )


def _items(expected: list, got: Any, rtol: float, atol: float) -> str | None:
    if not isinstance(got, list):
        return f"returned {describe(got)}; expected a sequence of {len(expected)} items"
    if len(got) != len(expected):
        return f"expected {len(expected)} items, got {len(got)}"
    for i, (e, g) in enumerate(zip(expected, got, strict=True)):
        message = allclose(e, g, rtol, atol)
        if message:
            return f"item {i}: {message}"
    return None


@register("same_rotation")
def same_rotation(expected: Any, got: Any, rtol: float, atol: float) -> str | None:
    """Quaternions ``(..., 4)`` equal up to sign, each one separately."""
    e = np.asarray(expected, dtype=float)
    g, message = _as_number_array(got, e)
    if g is None:
        return message
    if e.ndim == 0 or e.shape[-1] != 4:
        return f"expected quaternions (last axis of length 4), the reference has shape {e.shape}"
    same = np.isclose(g, e, rtol=rtol, atol=atol).all(axis=-1)
    opposite = np.isclose(g, -e, rtol=rtol, atol=atol).all(axis=-1)
    wrong = ~(same | opposite)
    if not wrong.any():
        return None
    if np.isnan(g).any():
        index = tuple(int(i) for i in np.argwhere(np.isnan(g))[0])
        return f"NaN at index {_index(index)}"
    row = tuple(int(i) for i in np.argwhere(wrong)[0])
    where = f" at {_index(row)}" if row else ""
    nearer = e[row] if np.abs(g[row] - e[row]).max() <= np.abs(g[row] + e[row]).max() else -e[row]
    far = ~np.isclose(g[row], nearer, rtol=rtol, atol=atol)
    digits = max((_digits(a, b) for a, b in zip(g[row][far], nearer[far], strict=True)), default=10)
    error = float(np.abs(g[row] - nearer).max())
    return (
        f"expected the rotation ±{format_array(e[row], digits)}{where}, "
        f"got {format_array(g[row], digits)}; error {error:.3g}, "
        f"tolerance rtol={rtol:g}, atol={atol:g}"
    )


def _kind(value: Any) -> str:
    if value is None:
        return "None"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a float"
    if isinstance(value, str):
        return "a string"
    return describe(value)


@register("exact")
def exact(expected: Any, got: Any, rtol: float, atol: float) -> str | None:
    """Equal values of the same kind; arrays with the same shape and the same entries."""
    if isinstance(expected, np.ndarray) or (
        isinstance(expected, list) and _is_numeric(expected) and isinstance(got, np.ndarray)
    ):
        e = np.asarray(expected)
        if got is None:
            return "returned None"
        try:
            g = np.asarray(got)
        except ValueError:
            return "returned a ragged list (items of different lengths)"
        if g.dtype.kind not in "biuf" or (g.dtype.kind == "b") != (e.dtype.kind == "b"):
            return f"expected dtype {e.dtype}, got dtype {g.dtype}"
        if g.shape != e.shape:
            return f"expected shape {e.shape}, got {g.shape}"
        differ = g != e
        if differ.any():
            index = tuple(int(i) for i in np.argwhere(differ)[0])
            return f"expected {_number(e[index])} at index {_index(index)}, got {_number(g[index])}"
        return None
    if isinstance(expected, list):
        if not isinstance(got, list) or len(got) != len(expected):
            return f"expected a sequence of {len(expected)} items, got {describe(got)}"
        for i, (e, g) in enumerate(zip(expected, got, strict=True)):
            message = exact(e, g, rtol, atol)
            if message:
                return f"item {i}: {message}"
        return None
    if isinstance(expected, dict):
        return allclose(expected, got, 0.0, 0.0)
    if got is None and expected is not None:
        return "returned None"
    if _kind(got) != _kind(expected):
        return f"expected {_kind(expected)}, got {describe(got)}"
    if got != expected:
        return f"expected {expected!r}, got {got!r}"[:200]
    return None


def same_structure(expected: Any, got: Any) -> str | None:
    """``got`` has the shape and kind of ``expected`` (numbers: shape, numeric dtype, no NaN).

    The gate before a property check: a property is written for results that look like the
    reference's, so a complex, object, NaN or wrongly shaped result fails here, with the same
    message as :func:`allclose` would give, before the property sees it.
    """
    if _is_numeric(expected):
        e = np.asarray(expected, dtype=float)
        g, message = _as_number_array(got, e)
        if g is None:
            return message
        stray = np.isnan(g) & ~np.isnan(e)
        if stray.any():
            index = tuple(int(i) for i in np.argwhere(stray)[0])
            return "NaN" + (f" at index {_index(index)}" if index else "")
        return None
    if isinstance(expected, list):
        if not isinstance(got, list) or len(got) != len(expected):
            return f"returned {describe(got)}; expected a sequence of {len(expected)} items"
        for i, (e, g) in enumerate(zip(expected, got, strict=True)):
            message = same_structure(e, g)
            if message:
                return f"item {i}: {message}"
        return None
    if isinstance(expected, dict):
        if not isinstance(got, dict) or sorted(got) != sorted(expected):
            return f"returned {describe(got)}; expected a dict with keys {sorted(expected)}"
        return next(
            (f"[{k!r}]: {m}" for k in expected if (m := same_structure(expected[k], got[k]))), None
        )
    if _kind(got) != _kind(expected):
        return f"expected {_kind(expected)}, got {describe(got)}"
    return None
