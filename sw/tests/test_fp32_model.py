"""ncu.fp32: bit views, the exact rational reference and the rounding classifier that
the hdl/fp bench relies on, checked on hand-worked cases."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from ncu import fp32


def test_views_round_trip() -> None:
    bits = np.array(
        [0, 1, fp32.ONE, fp32.MAX_FINITE, fp32.INF, fp32.QNAN, fp32.SNAN, 0x80000001],
        dtype=np.uint32,
    )
    assert np.array_equal(fp32.as_bits(fp32.as_float(bits)), bits)
    assert list(fp32.is_nan(bits)) == [False] * 5 + [True, True, False]


def test_exact_value() -> None:
    assert fp32.exact_value(fp32.ONE) == 1
    assert fp32.exact_value(fp32.MIN_SUBNORMAL) == Fraction(1, 2**149)
    assert fp32.exact_value(fp32.MIN_NORMAL) == Fraction(1, 2**126)
    assert fp32.exact_value(0x80000000 | fp32.MAX_SUBNORMAL) == -Fraction(2**23 - 1, 2**149)
    assert fp32.exact_value(fp32.MAX_FINITE) == (2 - Fraction(1, 2**23)) * 2**127
    assert fp32.exact_value(fp32.INF) is None and fp32.exact_value(fp32.QNAN) is None


@pytest.mark.parametrize(
    "op, a, b, cls",
    [
        ("add", fp32.ONE, 0x33800000, "tie_down"),  # 1 + 2^-24: tie, 1 is even
        ("add", 0x3F800001, 0x33800000, "tie_up"),  # odd lsb: rounds up
        ("add", 0x3FFFFFFF, 0x33800000, "binade_up"),  # (2 - 2^-23) + 2^-24 -> 2
        ("add", fp32.MAX_FINITE, 0x73000000, "to_inf"),  # max + ulp/2: tie, odd -> Inf
        ("add", fp32.ONE, fp32.ONE, "exact"),
        ("div", 0x3FFFFFFF, 0x7F000000, "sub_to_normal"),  # (2 - 2^-23)/2^127 -> 2^-126
        ("mul", fp32.MIN_SUBNORMAL, 0x3F000000, "tie_down"),  # 2^-150: tie between 0 and 2^-149
        ("mul", fp32.ONE, fp32.QNAN, "special"),
    ],
)
def test_rounding_class(op: str, a: int, b: int, cls: str) -> None:
    r = int(fp32.numpy_op(op, np.array([a], np.uint32), np.array([b], np.uint32))[0])
    assert fp32.rounding_class(op, a, b, r) == cls


def test_softfloat_agrees_with_numpy_on_specials() -> None:
    """The two references agree on every special-value pair (NaN as a class), and the
    flags follow IEEE 754 on a few worked cases."""
    sv = fp32.special_values()
    a, b = np.repeat(sv, len(sv)), np.tile(sv, len(sv))
    for op in fp32.OPS:
        ref = fp32.numpy_op(op, a, b)
        bits, _ = fp32.softfloat_op(op, a, b)
        assert np.array_equal(fp32.is_nan(ref), fp32.is_nan(bits))
        assert np.array_equal(ref[~fp32.is_nan(ref)], bits[~fp32.is_nan(ref)])
    cases = [
        ("div", fp32.ONE, 0, fp32.FLAG_DIVZERO),
        ("sub", fp32.INF, fp32.INF, fp32.FLAG_INVALID),
        ("mul", fp32.MAX_FINITE, 0x40000000, fp32.FLAG_OVERFLOW | fp32.FLAG_INEXACT),
        ("mul", fp32.MIN_NORMAL, 0x3F000001, fp32.FLAG_UNDERFLOW | fp32.FLAG_INEXACT),
        ("add", fp32.ONE, fp32.SNAN, fp32.FLAG_INVALID),
        ("add", fp32.ONE, fp32.QNAN, 0),
    ]
    for op, x, y, flags in cases:
        _, f = fp32.softfloat_op(op, np.array([x], np.uint32), np.array([y], np.uint32))
        assert int(f[0]) == flags, (op, hex(x), hex(y), fp32.flag_text(int(f[0])))


def test_tininess_after_rounding() -> None:
    """(1 - 2^-23)(1 + 2^-23) 2^-126 = 2^-126 (1 - 2^-46) rounds to 2^-126: tiny before
    rounding, not after (with an unbounded exponent it rounds to 2^-126 as well), so with
    tininess after rounding (x86, our cores) it raises inexact only; (1 - 2^-24) 2^-126
    stays below 2^-126 at 24 bits and raises underflow."""
    b = np.array([fp32.MIN_NORMAL | 0x1], np.uint32)  # 2^-126 (1 + 2^-23)
    r, f = fp32.softfloat_op("mul", np.array([0x3F7FFFFE], np.uint32), b)
    assert int(r[0]) == fp32.MIN_NORMAL and int(f[0]) == fp32.FLAG_INEXACT
    r, f = fp32.softfloat_op(
        "mul", np.array([0x3F7FFFFF], np.uint32), np.array([fp32.MIN_NORMAL], np.uint32)
    )
    assert int(r[0]) == fp32.MIN_NORMAL
    assert int(f[0]) == fp32.FLAG_UNDERFLOW | fp32.FLAG_INEXACT
