"""ncu.linalg: the Gauss-Jordan inverse (bit-true model of matinv6x6).

- bit-identical with an independent scalar transcription of Numerical Recipes' `gaussj`
  (pivinv = 1/a[c][c], a[c][c] = 1, scale the row, eliminate with dum = a[r][c] and
  a[r][c] = 0, NR's column unscrambling), with and without scaled partial pivoting, and
  in the product-first order of matinv6x6's C_PRODUCT_FIRST (a[r][j] - (a'[c][j] * dum) *
  pivinv with the row before its scaling);
- accurate against numpy.linalg.inv (float64) with the issue's thresholds;
- status word: singular, invalid, overflow (and not for 1/0), discards 0;
- float64 mode, other sizes, argument checks.
"""

from __future__ import annotations

import numpy as np
import pytest

from ncu.linalg import (
    CANONICAL_NAN32,
    STATUS_INVALID,
    STATUS_OVERFLOW,
    STATUS_SINGULAR,
    from_words,
    gauss_jordan_inv,
    gauss_jordan_inv_status,
    to_words,
)

R_EARTH = 6378137.0


def innovation_covariance(rng: np.random.Generator) -> np.ndarray:
    """Positions in rad, height in m, velocities in m/s; correlated (see sim/test_matinv)."""
    sd = np.r_[rng.uniform(0.5, 20, 2) / R_EARTH, rng.uniform(0.5, 20), rng.uniform(0.02, 1, 3)]
    w = rng.standard_normal((6, 6))
    c = w @ w.T
    d = np.sqrt(np.diag(c))
    c = 0.5 * np.eye(6) + 0.5 * c / np.outer(d, d)
    return (c * np.outer(sd, sd)).astype(np.float32)


def scaled_error(s: np.ndarray, x: np.ndarray) -> float:
    s64 = s.astype(np.float64)
    d = np.sqrt(np.diag(s64))
    return float(np.max(np.abs(d[:, None] * (x - np.linalg.inv(s64)) * d[None, :])))


def _bits(x: np.float32) -> int:
    return int(np.array(x, dtype=np.float32).view(np.uint32))


def nr_gaussj(a: np.ndarray, pivot: bool, product_first: bool = False) -> np.ndarray:
    """Scalar NR gaussj in binary32, one np.float32 operation at a time (the reference
    for the operation order); pivot search as docs/design.md §4.1 (NaN scores lowest).
    product_first: each elim multiplies the pivot row as it was before its scaling."""
    one, zero = np.float32(1), np.float32(0)
    n = a.shape[0]
    m = [[np.float32(v) for v in row] for row in np.asarray(a, np.float32)]
    q = []
    if pivot:
        for row in m:
            s = max((abs(v) for v in row), key=lambda v: _bits(v) & 0x7FFFFFFF)
            q.append(one / s)
    swaps = []
    for c in range(n):
        if pivot:
            best, best_key = c, None
            for p in range(c, n):
                score = np.float32(abs(m[p][c])) * q[p]
                key = -1 if np.isnan(score) else _bits(score) & 0x7FFFFFFF
                if best_key is None or key > best_key:
                    best, best_key = p, key
            m[c], m[best] = m[best], m[c]
            q[c], q[best] = q[best], q[c]
            swaps.append((c, best))
        pivinv = one / m[c][c]
        m[c][c] = one
        unscaled = list(m[c])
        for j in range(n):
            m[c][j] = m[c][j] * pivinv
        for r in range(n):
            if r != c:
                dum = m[r][c]
                m[r][c] = zero
                for j in range(n):
                    if product_first:
                        m[r][j] = m[r][j] - (unscaled[j] * dum) * pivinv
                    else:
                        m[r][j] = m[r][j] - m[c][j] * dum
    for c, p in reversed(swaps):
        for row in m:
            row[c], row[p] = row[p], row[c]
    return np.array(m, dtype=np.float32)


@pytest.fixture(autouse=True)
def _quiet():
    with np.errstate(all="ignore"):
        yield


@pytest.mark.parametrize("pivot", [False, True])
def test_bit_identical_with_scalar_gaussj(pivot: bool) -> None:
    rng = np.random.default_rng(6)
    cases = [innovation_covariance(rng) for _ in range(60)]
    cases += [rng.standard_normal((6, 6)).astype(np.float32) for _ in range(60)]
    ties = np.ones((6, 6), np.float32) + np.eye(6, dtype=np.float32)  # equal scores
    cases += [ties, ties[::-1].copy(), np.eye(6, dtype=np.float32)[[2, 0, 1, 5, 3, 4]]]
    special = rng.standard_normal((6, 6)).astype(np.float32)
    special[1, 2], special[4, 0], special[3, 3] = np.nan, np.inf, 1e-40
    cases += [special, np.zeros((6, 6), np.float32)]
    for a in cases:
        assert to_words(gauss_jordan_inv(a, pivot=pivot)) == to_words(nr_gaussj(a, pivot))
        if not pivot:
            pf = gauss_jordan_inv(a, product_first=True)
            assert to_words(pf) == to_words(nr_gaussj(a, False, product_first=True))


def test_product_first_other_rounding_same_accuracy() -> None:
    """The product-first order rounds differently (not a relabelled NR) and is as
    accurate on innovation covariances; its status bits come from its own operations
    (an overflowing first product is an overflow)."""
    rng = np.random.default_rng(8)
    differ, worst = 0, 0.0
    for _ in range(300):
        s = innovation_covariance(rng)
        x, status = gauss_jordan_inv_status(s, product_first=True)
        assert status == 0
        differ += to_words(x) != to_words(gauss_jordan_inv(s))
        worst = max(worst, scaled_error(s, x.astype(np.float64)))
    assert differ > 100
    assert worst <= 1e-6
    big = np.eye(6, dtype=np.float32)
    big[0, 1] = big[1, 0] = np.float32(1e30)  # 1e30 * 1e30 overflows before 1/pivot
    big[0, 0] = np.float32(1e30)
    _, status = gauss_jordan_inv_status(big, product_first=True)
    assert status & STATUS_OVERFLOW


def test_innovation_covariances_accurate() -> None:
    rng = np.random.default_rng(7)
    worst = {False: 0.0, True: 0.0}
    for _ in range(500):
        s = innovation_covariance(rng)
        for pivot in (False, True):
            x, status = gauss_jordan_inv_status(s, pivot=pivot)
            assert status == 0
            worst[pivot] = max(worst[pivot], scaled_error(s, x.astype(np.float64)))
    assert worst[False] <= 1e-6
    assert worst[True] <= 5e-5


def test_general_matrices_with_pivoting() -> None:
    rng = np.random.default_rng(8)
    for _ in range(300):
        a = rng.standard_normal((6, 6)).astype(np.float32)
        ref = np.linalg.inv(a.astype(np.float64))
        if np.linalg.cond(a.astype(np.float64)) > 1e3:
            continue
        x = gauss_jordan_inv(a, pivot=True).astype(np.float64)
        assert np.max(np.abs(x - ref)) / np.max(np.abs(ref)) <= 1e-3


def test_permutation_needs_pivoting() -> None:
    p = np.zeros((6, 6), np.float32)
    p[np.arange(6), [3, 0, 4, 5, 1, 2]] = [1, 2, 4, 8, 16, 32]
    x, status = gauss_jordan_inv_status(p, pivot=True)
    assert status == 0
    assert np.array_equal(x, np.linalg.inv(p.astype(np.float64)).astype(np.float32))
    _, status = gauss_jordan_inv_status(p, pivot=False)
    assert status & STATUS_SINGULAR


@pytest.mark.parametrize("pivot", [False, True])
def test_status_bits(pivot: bool) -> None:
    eye = np.eye(6, dtype=np.float32)
    assert gauss_jordan_inv_status(eye, pivot=pivot) == (pytest.approx(eye), 0)
    # singular: zero matrix, zero row; NaN appears (0 * Inf), no overflow (1/0 is not one)
    assert (
        gauss_jordan_inv_status(np.zeros((6, 6)), pivot=pivot)[1]
        == STATUS_SINGULAR | STATUS_INVALID
    )
    d = np.diag([0, 1, 1, 1, 1, 1]).astype(np.float32)
    assert gauss_jordan_inv_status(d, pivot=pivot)[1] == STATUS_SINGULAR | STATUS_INVALID
    # NaN input: invalid, canonical NaN words (with pivoting the row holding the NaN
    # has q = NaN and is never the pivot, so here a zero pivot follows: bit 0 too)
    a = eye.copy()
    a[2, 3] = np.nan
    x, status = gauss_jordan_inv_status(a, pivot=pivot)
    assert status == (STATUS_INVALID | STATUS_SINGULAR if pivot else STATUS_INVALID)
    words = to_words(x)
    assert CANONICAL_NAN32 in words
    assert all(w == CANONICAL_NAN32 for w, v in zip(words, x.ravel(), strict=True) if np.isnan(v))
    # overflow: 3e38 + 3e38
    h = eye.copy()
    h[0, 1], h[1, 0], h[1, 1] = 3e38, -1, 3e38
    assert gauss_jordan_inv_status(h, pivot=pivot)[1] & STATUS_OVERFLOW
    # 1 / (min subnormal) overflows
    t = eye.copy()
    t[3, 3] = np.float32(1e-45)
    assert gauss_jordan_inv_status(t, pivot=pivot)[1] == STATUS_OVERFLOW | STATUS_INVALID
    # Inf input: not an overflow (not from finite operands)
    i = np.diag([np.inf, 1, 1, 1, 1, 1]).astype(np.float32)
    assert not gauss_jordan_inv_status(i, pivot=pivot)[1] & STATUS_OVERFLOW


def test_float64_mode_and_other_sizes() -> None:
    rng = np.random.default_rng(9)
    for n in (1, 3, 6, 15):
        a = rng.standard_normal((n, n)) + n * np.eye(n)
        x = gauss_jordan_inv(a, dtype=np.float64)
        assert x.dtype == np.float64
        assert np.allclose(x @ a, np.eye(n), atol=1e-12)
        x32 = gauss_jordan_inv(a, pivot=True)
        assert x32.dtype == np.float32
        assert np.allclose(x32 @ a.astype(np.float32), np.eye(n), atol=1e-4)
    s = innovation_covariance(rng).astype(np.float64)
    assert scaled_error(s, gauss_jordan_inv(s, dtype=np.float64)) < 1e-13


def test_input_untouched_and_argument_checks() -> None:
    a = np.arange(36, dtype=np.float32).reshape(6, 6) + 10 * np.eye(6, dtype=np.float32)
    before = a.copy()
    gauss_jordan_inv(a, pivot=True)
    assert np.array_equal(a, before)
    with pytest.raises(ValueError):
        gauss_jordan_inv(np.ones((2, 3)))
    with pytest.raises(ValueError):
        gauss_jordan_inv(np.ones((2, 2)), dtype=np.int32)
    with pytest.raises(ValueError):
        gauss_jordan_inv_status(np.eye(3))


def test_word_helpers_roundtrip() -> None:
    x = np.array([1.5, -0.0, np.inf, 1e-45], np.float32)
    assert from_words(to_words(x)).tobytes() == x.tobytes()
