"""Plain data between processes: the only thing the grader accepts from a student's kernel.

A value crosses a process boundary (grader and kernel, release and ``check``) as JSON text. The
JSON holds ``None``, booleans, integers, strings and lists as themselves; everything else is a
one-key object with a tag:

=====================  ==================================================================
``{"$npy": "..."}``    a numpy array: the bytes of ``numpy.save`` in base64, read back with
                       ``allow_pickle=False``; only bool, integer, float and complex dtypes
``{"$float": "..."}``  a float: ``repr`` of the number, which also carries ``nan`` and ``inf``
``{"$dict": {...}}``   a dict with string keys
``{"$unsupported":``   a value that has no plain form (an object, a function, ...): only its
``"..."}``             type name travels, so that the grader can say what came back
=====================  ==================================================================

Decoding is defensive because the text may come from hostile code: sizes are capped, every
unknown shape of data is an :class:`EncodingError`, and nothing is ever unpickled or executed.
"""

from __future__ import annotations

import base64
import binascii
import io
import json
import math
from typing import Any

import numpy as np

#: Largest JSON text accepted by :func:`loads` (characters).
MAX_TEXT = 16_000_000
#: Largest array accepted by :func:`decode` (elements).
MAX_ELEMENTS = 2_000_000
#: Deepest nesting of lists and dicts accepted by :func:`decode`.
MAX_DEPTH = 32
#: dtype kinds an array may have: bool, signed and unsigned integers, floats, complex numbers.
ARRAY_KINDS = "biufc"
#: How an array of another dtype is named in an ``$unsupported`` tag.
ARRAY_PREFIX = "ndarray of dtype "


class EncodingError(ValueError):
    """A value that is not plain data, or text that does not decode to plain data."""


def _type_name(value: Any) -> str:
    name = getattr(type(value), "__name__", "object")
    return name[:80] if isinstance(name, str) else "object"


def encode(value: Any, depth: int = 0) -> Any:
    """Return a JSON-ready form of ``value``; anything that is not plain data becomes a tag.

    Tuples become lists. A numpy scalar becomes the Python number it holds; a numpy array of an
    unsupported dtype (object, strings) becomes ``$unsupported``. Never raises for a strange value:
    the point is to report what came back, whatever it is.
    """
    if depth > MAX_DEPTH:
        return {"$unsupported": "data nested too deeply"}
    # Exact type checks: a subclass of list or float could override anything.
    kind = type(value)
    if value is None or kind is bool or kind is str:
        return value
    if kind is int:
        return value if abs(value) < 2**63 else {"$float": repr(float(value))}
    if kind is float:
        return value if math.isfinite(value) else {"$float": repr(value)}
    if kind is np.ndarray:
        return _encode_array(value)
    if isinstance(value, np.generic) and kind.__module__ == "numpy":
        if value.dtype.kind in "biuf":
            return encode(value.item(), depth)
        return {"$unsupported": f"numpy {value.dtype} scalar"}
    if kind is list or kind is tuple:
        return [encode(item, depth + 1) for item in value]
    if kind is dict:
        if not all(type(key) is str for key in value):
            return {"$unsupported": "dict with keys that are not strings"}
        return {"$dict": {key: encode(item, depth + 1) for key, item in value.items()}}
    return {"$unsupported": _type_name(value)}


def _encode_array(array: np.ndarray) -> Any:
    if array.dtype.kind not in ARRAY_KINDS or array.dtype.fields is not None:
        return {"$unsupported": f"{ARRAY_PREFIX}{array.dtype}"}
    buffer = io.BytesIO()
    np.save(buffer, array, allow_pickle=False)
    return {"$npy": base64.b64encode(buffer.getvalue()).decode("ascii")}


def decode(data: Any, depth: int = 0) -> Any:
    """Inverse of :func:`encode`: plain Python values and numpy arrays.

    Raises :class:`EncodingError` for anything :func:`encode` cannot have written. An
    ``$unsupported`` tag decodes to an :class:`Unsupported` marker that keeps the type name.
    """
    if depth > MAX_DEPTH:
        raise EncodingError("the value is nested too deeply")
    kind = type(data)
    if data is None or kind in (bool, int, str):
        return data
    if kind is float:
        return data
    if kind is list:
        return [decode(item, depth + 1) for item in data]
    if kind is dict and len(data) == 1:
        ((tag, body),) = data.items()
        if tag == "$npy" and type(body) is str:
            return _decode_array(body)
        if tag == "$float" and type(body) is str:
            try:
                return float(body)
            except ValueError:
                raise EncodingError(f"{body[:20]!r} is not a float") from None
        if tag == "$dict" and type(body) is dict:
            return {str(key): decode(item, depth + 1) for key, item in body.items()}
        if tag == "$unsupported" and type(body) is str:
            return Unsupported(body)
    raise EncodingError(f"unexpected data of type {kind.__name__}")


def _decode_array(text: str) -> np.ndarray:
    try:
        raw = base64.b64decode(text.encode("ascii"), validate=True)
    except (binascii.Error, UnicodeEncodeError):
        raise EncodingError("an array is not valid base64") from None
    try:
        array = np.load(io.BytesIO(raw), allow_pickle=False)
    except Exception as exc:  # any malformed .npy header or body
        raise EncodingError(f"an array could not be read ({type(exc).__name__})") from None
    if not isinstance(array, np.ndarray) or array.dtype.kind not in ARRAY_KINDS:
        raise EncodingError("an array has an unsupported dtype")
    if array.dtype.fields is not None or array.size > MAX_ELEMENTS:
        raise EncodingError("an array is structured or too large")
    return array


class Unsupported:
    """What came back when a value had no plain form: only the name of its type."""

    __slots__ = ("type_name",)

    def __init__(self, type_name: str) -> None:
        self.type_name = type_name[:80]

    def __repr__(self) -> str:
        return f"<{self.type_name}>"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Unsupported) and other.type_name == self.type_name

    __hash__ = None  # type: ignore[assignment]


def dumps(value: Any) -> str:
    """Encode ``value`` and write it as compact, deterministic JSON text."""
    return json.dumps(encode(value), sort_keys=True, separators=(",", ":"), allow_nan=False)


def loads(text: str | bytes) -> Any:
    """Read JSON text written by :func:`dumps` (capped in size) and :func:`decode` it."""
    if len(text) > MAX_TEXT:
        raise EncodingError(f"the data is larger than {MAX_TEXT} characters")
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except (ValueError, RecursionError) as exc:
        raise EncodingError(f"the data is not valid JSON ({type(exc).__name__})") from None
    return decode(data)


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


def roundtrip(value: Any, depth: int = 0) -> Any:
    """``decode(encode(value))``: what the other side of a process boundary would see.

    Computed without the text in between (``validate`` calls this about a million times; the
    ``.npy`` and JSON detour cost 95% of it): each branch gives what :func:`decode` makes of
    what :func:`encode` writes. An array becomes a fresh copy in the memory order ``numpy.save``
    keeps (Fortran only for an array that is Fortran- but not C-contiguous), and data nested
    deeper than :data:`MAX_DEPTH` or an array over :data:`MAX_ELEMENTS` raises
    :class:`EncodingError`, as decoding them does. ``tests/test_grading_values.py`` compares the
    two ways on generated values.
    """
    if depth > MAX_DEPTH:
        raise EncodingError("the value is nested too deeply")
    kind = type(value)
    if value is None or kind is bool or kind is str:
        return value
    if kind is int:
        return value if abs(value) < 2**63 else float(value)
    if kind is float:
        return value
    if kind is np.ndarray:
        if value.dtype.kind not in ARRAY_KINDS or value.dtype.fields is not None:
            return Unsupported(f"{ARRAY_PREFIX}{value.dtype}")
        if value.size > MAX_ELEMENTS:
            raise EncodingError("an array is structured or too large")
        fortran = value.flags.f_contiguous and not value.flags.c_contiguous
        return np.array(value, order="F" if fortran else "C", copy=True)
    if isinstance(value, np.generic) and kind.__module__ == "numpy":
        if value.dtype.kind in "biuf":
            return roundtrip(value.item(), depth)
        return Unsupported(f"numpy {value.dtype} scalar")
    if kind is list or kind is tuple:
        return [roundtrip(item, depth + 1) for item in value]
    if kind is dict:
        if not all(type(key) is str for key in value):
            return Unsupported("dict with keys that are not strings")
        return {key: roundtrip(item, depth + 1) for key, item in value.items()}
    return Unsupported(_type_name(value))
