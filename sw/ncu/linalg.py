"""Linear algebra of the Kalman update: the Gauss-Jordan inverse of the innovation
covariance, bit-true model of the `matinv6x6` core (hdl/matinv6x6.v, docs/design.md §4.1).

The gain K = P⁻Hᵀ(H P⁻ Hᵀ + R)⁻¹ (thesis eq. 2.41) needs the inverse of the 6x6
innovation covariance S = H P⁻ Hᵀ + R. The thesis inverted it with Numerical Recipes'
`gaussj` without pivoting (its diagonal is never zero); the core does the same in
IEEE-754 binary32, and this module performs the same binary32 operations on the same
operands, so its result equals the core's output word for word.

Algorithm (in place, one step per column c = 0..n-1, every operation rounded once):

    pivinv    = 1 / m[c][c]                          (division)
    m[c][j]   = m'[c][j] · pivinv   for all j        (m'[c][c] = 1, so m[c][c] = pivinv)
    dum_r     = m[r][c]             for r != c       (before the update)
    m[r][j]   = m'[r][j] − m[c][j] · dum_r           (m'[r][c] = 0: product, then subtract)

With `product_first=True` (matinv6x6's C_PRODUCT_FIRST, docs/design.md §4.1) the elim
multiplies the pivot row before it is scaled, so that the product does not wait for the
reciprocal: m[r][j] = m'[r][j] − (m'[c][j] · dum_r) · pivinv (m'[c][c] = 1; two roundings
in the product, a different result from NR's order); the scale is the same.

With `pivot=True` (scaled partial pivoting, docs/design.md §4.1): before the first step each
input row gets s_r = max_j |A[r][j]| and q_r = 1/s_r (binary32 division); q_r travels
with its row. At column c the pivot row is the p >= c that maximises the binary32
product |m[p][c]|·q_p, ties to the lowest row; rows p and c (and q_p, q_c) swap, and the
columns of the result are permuted back at the end (NR `gaussj`'s unscrambling).

Comparisons are on magnitudes as unsigned integers of the bit pattern (the order of the
non-negative floats), so they are defined for every input: in the row maximum s_r a NaN
ranks above Inf (a row holding a NaN gets q_r = NaN); in the pivot search a NaN score
ranks below +0 (it comes from 0·Inf or a NaN entry: never a useful pivot), so such a
row is chosen only when every candidate's score is NaN. NaN results are the canonical
quiet NaN 0x7FC00000, as the binary32 cores produce.

Status word (docs/design.md §4.1): bit 0 singular (a pivot is ±0), bit 1 invalid (a NaN in
the input or produced by an operation), bit 2 overflow (an operation on finite operands
rounded to ±Inf: the IEEE overflow exception; 1/0 is a zero pivot, reported as bit 0),
bits 15:8 the count of discarded partial frames (always 0 here: the model sees whole
matrices).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import SupportsInt

import numpy as np
import numpy.typing as npt
from numpy.typing import NDArray

STATUS_SINGULAR = 1 << 0
STATUS_INVALID = 1 << 1
STATUS_OVERFLOW = 1 << 2
STATUS_DISCARD_SHIFT = 8

CANONICAL_NAN32 = 0x7FC00000


class _Flags:
    """Sticky exception state of one inversion (bits of the status word)."""

    def __init__(self) -> None:
        self.singular = False
        self.invalid = False
        self.overflow = False

    def op(self, result: np.ndarray, *operands: np.ndarray) -> np.ndarray:
        """Note the exceptions of one element-wise operation; returns `result` with
        NaNs made canonical. NaN produced <=> NaN operand or invalid operation; overflow
        <=> ±Inf from finite operands (for 1/x, x = 0 is divide-by-zero, not overflow)."""
        nan = np.isnan(result)
        if nan.any():
            self.invalid = True
            result = np.where(nan, result.dtype.type(np.nan), result)
        finite = np.ones(np.shape(result), dtype=bool)
        for x in operands:
            finite &= np.isfinite(x)
        if (np.isinf(result) & finite).any():
            self.overflow = True
        return result

    def word(self) -> int:
        return (
            (STATUS_SINGULAR if self.singular else 0)
            | (STATUS_INVALID if self.invalid else 0)
            | (STATUS_OVERFLOW if self.overflow else 0)
        )


def _uint(dtype: np.dtype) -> type[np.unsignedinteger]:
    return np.uint32 if np.dtype(dtype).itemsize == 4 else np.uint64


def _magnitude_key(x: np.ndarray) -> np.ndarray:
    """|x| as an unsigned integer: orders non-negative floats, NaN above Inf."""
    return np.abs(x).view(_uint(x.dtype))


def _score_key(score: np.ndarray) -> np.ndarray:
    """Pivot-search order of the scores |m[p][c]|·q_p: magnitudes, NaN lowest."""
    return np.where(np.isnan(score), -1, _magnitude_key(score).astype(np.int64))


def _reciprocal(x: np.ndarray, flags: _Flags) -> np.ndarray:
    """1/x, one binary32 (or binary64) division per element; x = ±0 is a division by
    zero, not an overflow, so it is passed to the overflow check as non-finite."""
    return flags.op(x.dtype.type(1) / x, np.where(x != 0, x, np.inf))


def _invert(a: np.ndarray, pivot: bool, flags: _Flags, product_first: bool = False) -> np.ndarray:
    """The elimination on a copy of `a` (dtype kept); exceptions go to `flags`."""
    m = a.copy()
    n = m.shape[0]
    dt = m.dtype.type
    if np.isnan(m).any():
        flags.invalid = True
    if pivot:
        # s_r = max_j |A[r][j]| (an exact selection), q_r = 1/s_r
        s = np.abs(m)[np.arange(n), np.argmax(_magnitude_key(m), axis=1)]
        q = _reciprocal(s, flags)
    colmap = np.arange(n)  # column j of the result = column colmap[j] of m
    for c in range(n):
        if pivot:
            score = flags.op(np.abs(m[c:, c]) * q[c:], m[c:, c], q[c:])
            p = c + int(np.argmax(_score_key(score)))  # first maximum: lowest row
            if p != c:
                m[[c, p]] = m[[p, c]]
                q[[c, p]] = q[[p, c]]
                # NR unscrambling: swap columns c and p after all later swaps
                colmap = np.where(colmap == c, p, np.where(colmap == p, c, colmap))
        piv = m[c, c]
        if piv == 0:
            flags.singular = True
        pivinv = _reciprocal(np.array([piv]), flags)[0]
        prow_in = m[c].copy()
        prow_in[c] = dt(1)
        prow = flags.op(prow_in * pivinv, prow_in, np.array([pivinv]))
        m[c] = prow
        others = np.arange(n) != c
        dum = m[others, c].copy()
        rows = m[others].copy()
        rows[:, c] = dt(0)
        if product_first:
            pre = flags.op(np.multiply.outer(dum, prow_in), dum[:, None], prow_in[None, :])
            prod = flags.op(pre * pivinv, pre, np.array([pivinv]))
        else:
            prod = flags.op(np.multiply.outer(dum, prow), dum[:, None], prow[None, :])
        m[others] = flags.op(rows - prod, rows, prod)
    return m[:, colmap]


def gauss_jordan_inv(
    a: npt.ArrayLike,
    *,
    pivot: bool = False,
    dtype: npt.DTypeLike = np.float32,
    product_first: bool = False,
) -> np.ndarray:
    """Inverse of a square matrix by Gauss-Jordan elimination, the operation order of
    matinv6x6 (bit-true with the RTL for 6x6 and dtype float32; dtype float64 runs the
    same algorithm in double precision for the float64 navigator). `product_first`:
    the elim order of matinv6x6's C_PRODUCT_FIRST = 1 (module docstring).

    `a` is converted to `dtype` first (float32: rounded to nearest, as the core's
    input words). A singular matrix gives Inf/NaN entries, not an exception: use
    `gauss_jordan_inv_status` to see why.
    """
    m = np.array(a, dtype=dtype)
    if m.ndim != 2 or m.shape[0] != m.shape[1] or m.shape[0] == 0:
        raise ValueError(f"gauss_jordan_inv needs a square matrix, got shape {m.shape}")
    if m.dtype not in (np.float32, np.float64):
        raise ValueError(f"dtype must be float32 or float64, got {m.dtype}")
    with np.errstate(all="ignore"):
        return _invert(m, pivot, _Flags(), product_first)


def gauss_jordan_inv_status(
    a: npt.ArrayLike, *, pivot: bool = False, product_first: bool = False
) -> tuple[NDArray[np.float32], int]:
    """float32 6x6 inverse and the status word matinv6x6 sends (bits as docs/design.md §4.1,
    discarded-frame count 0); `product_first` as in gauss_jordan_inv."""
    m = np.array(a, dtype=np.float32)
    if m.shape != (6, 6):
        raise ValueError(f"matinv6x6 inverts 6x6 matrices, got shape {m.shape}")
    flags = _Flags()
    with np.errstate(all="ignore"):
        inv = _invert(m, pivot, flags, product_first)
    return inv, flags.word()


def to_words(x: npt.ArrayLike) -> list[int]:
    """float32 array -> its binary32 bit patterns, row-major (NaNs canonical)."""
    f = np.asarray(x, dtype=np.float32).ravel()
    bits = f.view(np.uint32).copy()
    bits[np.isnan(f)] = CANONICAL_NAN32
    return [int(b) for b in bits]


def from_words(words: Iterable[SupportsInt]) -> NDArray[np.float32]:
    """binary32 bit patterns -> float32 array (flat)."""
    return np.array([int(w) & 0xFFFFFFFF for w in words], dtype=np.uint32).view(np.float32)
