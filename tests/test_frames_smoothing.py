"""Tests of motionlib.frames.convolve_path and path_kernel: smoothing by a convolution kernel.

Oracles: scipy.ndimage.convolve1d (wrap mode for closed paths, and on the interior of open
ones), the kernels' closed forms written out here, frames.smooth_path (the tent of half-width 1
is its linear rule), and properties (fixed ends, straight even paths unchanged, rigid motions).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.ndimage import convolve1d
from scipy.spatial.transform import Rotation

from motionlib import frames


@pytest.mark.parametrize("h", [1, 2, 3, 5])
def test_kernels_follow_their_closed_forms(h):
    k = np.arange(-h, h + 1)
    box = frames.path_kernel("box", h)
    np.testing.assert_allclose(box, np.full(2 * h + 1, 1 / (2 * h + 1)))
    tent = frames.path_kernel("tent", h)
    np.testing.assert_allclose(tent, (h + 1 - np.abs(k)) / (h + 1) ** 2)  # sum is (h + 1)^2
    gauss = frames.path_kernel("gaussian", h)
    np.testing.assert_allclose(gauss / gauss[h], np.exp(-2 * k**2 / h**2))
    for w in (box, tent, gauss):
        assert w.sum() == pytest.approx(1.0)
        np.testing.assert_array_equal(w, w[::-1])


def test_tent_of_half_width_one_is_the_linear_smoothing():
    p = np.random.default_rng(2).normal(size=(17, 3))
    np.testing.assert_allclose(
        frames.convolve_path(p, "tent", 1), frames.smooth_path(p, "linear"), atol=1e-15
    )
    np.testing.assert_allclose(
        frames.convolve_path(p, "tent", 1, closed=True),
        frames.smooth_path(p, "linear", closed=True),
        atol=1e-15,
    )


@pytest.mark.parametrize("kernel", frames.KERNELS)
@pytest.mark.parametrize("h", [1, 3])
def test_closed_path_is_a_circular_convolution(kernel, h):
    p = np.random.default_rng(3).normal(size=(23, 2))
    w = frames.path_kernel(kernel, h)
    expected = convolve1d(p, w, axis=0, mode="wrap")
    np.testing.assert_allclose(frames.convolve_path(p, kernel, h, closed=True), expected)


@pytest.mark.parametrize("kernel", frames.KERNELS)
def test_open_path_interior_is_the_convolution_and_ends_narrow_symmetrically(kernel):
    h = 3
    p = np.random.default_rng(5).normal(size=(20, 3))
    q = frames.convolve_path(p, kernel, h)
    w = frames.path_kernel(kernel, h)
    full = convolve1d(p, w, axis=0, mode="nearest")
    np.testing.assert_allclose(q[h:-h], full[h:-h])
    np.testing.assert_array_equal(q[[0, -1]], p[[0, -1]])
    # point 1 averages only offsets -1, 0, 1, with the kernel's middle weights renormalized
    middle = w[h - 1 : h + 2] / w[h - 1 : h + 2].sum()
    np.testing.assert_allclose(q[1], middle @ p[0:3])
    np.testing.assert_allclose(q[-2], middle @ p[-3:])


@settings(max_examples=60, deadline=None)
@given(
    kernel=st.sampled_from(frames.KERNELS),
    h=st.integers(1, 6),
    n=st.integers(3, 30),
    start=st.floats(-5, 5),
    step=st.floats(0.1, 3),
    closed=st.booleans(),
)
def test_straight_even_paths_are_unchanged_and_rigid_motions_commute(
    kernel, h, n, start, step, closed
):
    line = np.stack([start + step * np.arange(n), -0.5 * step * np.arange(n), np.ones(n)], 1)
    if not closed:
        np.testing.assert_allclose(frames.convolve_path(line, kernel, h), line, atol=1e-9)
    if closed and n < 2 * h + 1:
        return
    p = np.random.default_rng(n).normal(size=(n, 3))
    r = Rotation.from_euler("xyz", [0.3, -1.1, 2.0]).as_matrix()
    moved = p @ r.T + [1.0, 2.0, -3.0]
    np.testing.assert_allclose(
        frames.convolve_path(moved, kernel, h, closed=closed),
        frames.convolve_path(p, kernel, h, closed=closed) @ r.T + [1.0, 2.0, -3.0],
        atol=1e-9,
    )


def test_wider_kernels_smooth_more():
    rng = np.random.default_rng(4)
    s = np.linspace(0, 1, 200)
    clean = np.stack([s, np.sin(3 * s), 0 * s], 1)
    noisy = clean + rng.normal(scale=0.01, size=clean.shape)
    for kernel in frames.KERNELS:
        errors = [np.linalg.norm(frames.convolve_path(noisy, kernel, h) - clean) for h in (1, 2, 4)]
        assert errors[0] < np.linalg.norm(noisy - clean)
        assert errors[2] < errors[1] < errors[0]


def test_convolution_errors():
    with pytest.raises(ValueError, match="kernel must be one of"):
        frames.path_kernel("triangle", 2)
    with pytest.raises(ValueError, match="half_width must be a positive integer"):
        frames.path_kernel("box", 0)
    with pytest.raises(ValueError, match="half_width must be a positive integer"):
        frames.convolve_path(np.zeros((5, 2)), "box", 1.5)
    with pytest.raises(ValueError, match="points needs at least 5 points"):
        frames.convolve_path(np.zeros((4, 2)), "tent", 2, closed=True)
    with pytest.raises(ValueError, match="closed must be True or False"):
        frames.convolve_path(np.zeros((5, 2)), closed="yes")
    with pytest.raises(ValueError, match="points"):
        frames.convolve_path([[0.0, 0.0], [1.0, np.nan], [2.0, 0.0]])
