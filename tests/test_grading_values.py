"""The codec's shortcut: ``values.roundtrip`` gives exactly what the text in between gives.

``roundtrip`` skips the JSON and ``.npy`` text for speed; the oracle here is the long way,
``decode(json.loads(json.dumps(encode(value))))``, compared on generated values down to the
type, dtype (byte order included), memory order, bits of every float and the error raised.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from motionlib.grading import values


def the_long_way(value):
    return values.decode(json.loads(json.dumps(values.encode(value), allow_nan=False)))


def outcome(way, value):
    try:
        return "value", way(value)
    except Exception as exc:  # the error is part of what must match
        return "error", type(exc)


def assert_same(a, b, where="value"):
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, np.ndarray):
        assert a.dtype.str == b.dtype.str and a.shape == b.shape, where
        assert a.flags.f_contiguous == b.flags.f_contiguous, where
        assert a.flags.c_contiguous == b.flags.c_contiguous, where
        assert a.tobytes(order="A") == b.tobytes(order="A"), where
        assert a.flags.writeable and b.flags.writeable, where
    elif isinstance(a, float):
        assert (math.isnan(a) and math.isnan(b)) or (
            a == b and math.copysign(1, a) == math.copysign(1, b)
        ), where
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
    elif isinstance(a, dict):
        assert list(a) == list(b), where
        for key in a:
            assert_same(a[key], b[key], f"{where}[{key!r}]")
    else:
        assert a == b, where


DTYPES = [
    "?", "i1", "<i2", ">i4", "<i8", "u1", ">u2", "<u8", "<f2", ">f4", "<f8", ">f8", "<c8", ">c16",
    "<U3", "|S2", "<m8[s]",
]  # fmt: skip


@st.composite
def arrays(draw):
    dtype = np.dtype(draw(st.sampled_from(DTYPES)))
    array = draw(hnp.arrays(dtype, hnp.array_shapes(min_dims=0, max_dims=3, max_side=4)))
    view = draw(st.sampled_from(["as is", "transposed", "strided"]))
    if view == "transposed":
        array = array.T
    elif view == "strided" and array.ndim:
        array = array[::2]
    return array


NUMPY_SCALARS = [np.float32(1.5), np.int16(-3), np.bool_(True), np.complex64(1j), np.str_("x")]
NUMPY_SCALARS.append(np.float64("nan"))


class Opaque:
    pass


scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.just(10**400),  # too large for a float: both ways raise
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=5),
    arrays(),
    st.sampled_from(NUMPY_SCALARS),
    st.sampled_from([Opaque(), len, {1, 2}, b"bytes", 1j]),
)
nested = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.lists(inner, max_size=3).map(tuple),
        st.dictionaries(st.text(max_size=3), inner, max_size=3),
        st.dictionaries(st.integers(0, 3), inner, min_size=1, max_size=2),
    ),
    max_leaves=12,
)


@settings(max_examples=400, deadline=None)
@given(nested)
def test_roundtrip_is_the_long_way_for_every_value(value):
    (kind, fast), (kind_long, slow) = outcome(values.roundtrip, value), outcome(the_long_way, value)
    assert kind == kind_long, (fast, slow)
    if kind == "error":
        assert fast is slow
    else:
        assert_same(fast, slow)


def test_roundtrip_copies_arrays_and_keeps_fortran_order():
    base = np.arange(6.0).reshape(2, 3)
    for array in (base, np.asfortranarray(base), base[:, ::2]):
        got, want = values.roundtrip(array), the_long_way(array)
        assert_same(got, want)
        assert not np.shares_memory(got, array)


@pytest.mark.parametrize("depth", [values.MAX_DEPTH - 1, values.MAX_DEPTH, values.MAX_DEPTH + 1])
def test_roundtrip_of_deep_data_matches(depth):
    value = 1.0
    for _ in range(depth):
        value = [value]
    (kind, fast), (kind_long, slow) = outcome(values.roundtrip, value), outcome(the_long_way, value)
    assert kind == kind_long
    assert fast is slow if kind == "error" else assert_same(fast, slow) is None


def test_roundtrip_refuses_an_array_too_large_for_decode():
    big = np.zeros(values.MAX_ELEMENTS + 1, dtype=np.uint8)
    with pytest.raises(values.EncodingError):
        the_long_way(big)
    with pytest.raises(values.EncodingError):
        values.roundtrip(big)
