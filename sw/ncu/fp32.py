"""IEEE-754 binary32 as bit patterns: views between uint32 words and float32, the
golden models of the hdl/fp cores, an exact rational reference and Berkeley SoftFloat
(softfloatpy) as the independent reference for the exception flags.

The hardware cores (hdl/fp/fp32_addsub.v, fp32_mul.v, fp32_div.v) are bit-exact with
NumPy float32 arithmetic (round to nearest even, gradual underflow) except for NaN
payloads: every NaN they produce is the canonical quiet NaN `QNAN`. Flags are
{invalid, divide-by-zero, overflow, underflow, inexact} = bits 4..0 (SoftFloat's
values 16/8/4/2/1, TestFloat's order); underflow means tiny after rounding and inexact.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import numpy.typing as npt
import softfloatpy as sf
from numpy.typing import NDArray

QNAN = 0x7FC00000
SIGN = 0x80000000
INF = 0x7F800000
MAX_FINITE = 0x7F7FFFFF
MIN_NORMAL = 0x00800000
MAX_SUBNORMAL = 0x007FFFFF
MIN_SUBNORMAL = 0x00000001
ONE = 0x3F800000
SNAN = 0x7FA00000

FLAG_INEXACT = 1
FLAG_UNDERFLOW = 2
FLAG_OVERFLOW = 4
FLAG_DIVZERO = 8
FLAG_INVALID = 16
FLAG_NAMES = ("NX", "UF", "OF", "DZ", "NV")

OPS = ("add", "sub", "mul", "div")

#: The special operands of the directed cross product, both signs of each.
SPECIAL_MAGNITUDES = {
    "0": 0x00000000,
    "min_sub": MIN_SUBNORMAL,
    "max_sub": MAX_SUBNORMAL,
    "min_norm": MIN_NORMAL,
    "1": ONE,
    "max": MAX_FINITE,
    "inf": INF,
    "qnan": QNAN,
    "snan": SNAN,
}


def special_values() -> NDArray[np.uint32]:
    """The 18 special bit patterns (+ and - of each magnitude) as uint32."""
    mags = np.array(list(SPECIAL_MAGNITUDES.values()), dtype=np.uint32)
    return np.concatenate([mags, mags | np.uint32(SIGN)])


def as_float(bits: npt.ArrayLike) -> NDArray[np.float32]:
    """uint32 words viewed as float32 (no conversion, NaN payloads kept)."""
    return np.asarray(bits, dtype=np.uint32).view(np.float32)


def as_bits(x: npt.ArrayLike) -> NDArray[np.uint32]:
    """float32 values viewed as uint32 words."""
    return np.asarray(x, dtype=np.float32).view(np.uint32)


def is_nan(bits: npt.ArrayLike) -> NDArray[np.bool_]:
    b = np.asarray(bits, dtype=np.uint32)
    return ((b & np.uint32(INF)) == np.uint32(INF)) & ((b & np.uint32(0x007FFFFF)) != 0)


def flag_text(flags: int) -> str:
    return "|".join(n for i, n in enumerate(FLAG_NAMES) if flags >> i & 1) or "-"


# ------------------------------------------------------------------------ golden model
def numpy_op(op: str, a: npt.ArrayLike, b: npt.ArrayLike) -> NDArray[np.uint32]:
    """The golden model: `a op b` in NumPy float32 on bit patterns, uint32 result."""
    fa, fb = as_float(a), as_float(b)
    with np.errstate(all="ignore"):
        if op == "add":
            r = fa + fb
        elif op == "sub":
            r = fa - fb
        elif op == "mul":
            r = fa * fb
        elif op == "div":
            r = fa / fb
        else:
            raise ValueError(f"unknown op {op!r}")
    return as_bits(r.astype(np.float32))


_SF_OPS = {"add": sf.f32_add, "sub": sf.f32_sub, "mul": sf.f32_mul, "div": sf.f32_div}


def softfloat_op(
    op: str, a: npt.ArrayLike, b: npt.ArrayLike
) -> tuple[NDArray[np.uint32], NDArray[np.uint8]]:
    """Berkeley SoftFloat: (result bits, exception flags) per vector, round to nearest
    even, tininess detected after rounding."""
    fn = _SF_OPS[op]
    sf.set_rounding_mode(sf.RoundingMode.NEAR_EVEN)
    sf.set_tininess_mode(sf.TininessMode.AFTER_ROUNDING)
    from_bytes = sf.Float32.from_bytes
    a_b = np.asarray(a, dtype=">u4").tobytes()
    b_b = np.asarray(b, dtype=">u4").tobytes()
    n = len(a_b) // 4
    out = bytearray(4 * n)
    flags = np.zeros(n, dtype=np.uint8)
    for i in range(n):
        sf.set_exception_flags(0)
        r = fn(from_bytes(a_b[4 * i : 4 * i + 4]), from_bytes(b_b[4 * i : 4 * i + 4]))
        flags[i] = int(sf.get_exception_flags())
        out[4 * i : 4 * i + 4] = r.to_bytes()
    return np.frombuffer(bytes(out), dtype=">u4").astype(np.uint32), flags


# ------------------------------------------------------------------------ exact values
def exact_value(bits: int) -> Fraction | None:
    """The exact rational value of a finite binary32 word (None for Inf and NaN)."""
    e = (bits >> 23) & 0xFF
    f = bits & 0x7FFFFF
    if e == 0xFF:
        return None
    sig = f if e == 0 else f | 0x800000
    v = Fraction(sig) * Fraction(2) ** ((max(e, 1)) - 150)
    return -v if bits & SIGN else v


def exact_op(op: str, a: int, b: int) -> Fraction | None:
    """a op b exactly, for finite operands (None when not finite or division by 0)."""
    x, y = exact_value(a), exact_value(b)
    if x is None or y is None:
        return None
    if op == "add":
        return x + y
    if op == "sub":
        return x - y
    if op == "mul":
        return x * y
    if op == "div":
        return None if y == 0 else x / y
    raise ValueError(f"unknown op {op!r}")


def ulp(bits: int) -> Fraction:
    """Spacing of binary32 numbers at the magnitude of a finite word."""
    e = max((bits >> 23) & 0xFF, 1)
    return Fraction(2) ** (e - 150)


def rounding_class(op: str, a: int, b: int, result: int) -> str:
    """How `result` relates to the exact a op b (finite operands): 'exact',
    'tie_up' / 'tie_down' (a halfway case rounded away from / toward zero),
    'binade_up' (rounded up to a power of two from below it), 'to_inf' (a finite
    value rounded to Inf), 'sub_to_normal' (an exact value below 2^-126 rounded to
    the smallest normal), 'inexact' (anything else), or 'special'."""
    x = exact_op(op, a, b)
    if x is None:
        return "special"
    if result & 0x7FFFFFFF == INF:
        return "to_inf"
    r = exact_value(result)
    assert r is not None
    if r == x:
        return "exact"
    if abs(x) < Fraction(2) ** -126 and abs(r) == Fraction(2) ** -126:
        return "sub_to_normal"
    if result & 0x7FFFFF == 0 and abs(r) > abs(x):
        return "binade_up"
    if abs(r - x) == ulp(result) / 2:
        return "tie_up" if abs(r) > abs(x) else "tie_down"
    return "inexact"
