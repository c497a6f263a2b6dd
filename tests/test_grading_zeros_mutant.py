"""The automatic "zeros" mutant differs from every non-zero answer, strings included."""

import numpy as np
import pytest

from motionlib.grading.validate import _zeros


@pytest.mark.parametrize(
    ("value", "zeros"),
    [
        ("C1", ""),
        (3, 0),
        (2.5, 0.0),
        (True, False),
        ([1.0, "G1", (2, 3)], [0.0, "", (0, 0)]),
        ({"level": "C2", "jump": 0.5}, {"level": "", "jump": 0.0}),
    ],
)
def test_zeros_of_plain_values(value, zeros):
    assert _zeros(value) == zeros
    assert type(_zeros(value)) is type(zeros)


def test_zeros_of_an_array_keep_shape_and_dtype():
    value = np.arange(6, dtype=float).reshape(2, 3) + 1
    got = _zeros(value)
    assert got.shape == (2, 3) and got.dtype == value.dtype and not got.any()
