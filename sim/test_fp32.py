"""hdl/fp binary32 cores (fp32_addsub, fp32_mul, fp32_div) bit-exact against NumPy
float32, flags and bits against Berkeley SoftFloat (softfloatpy, round to nearest even,
tininess after rounding).

Every core runs inside sim/tb/tb_fp32.v, which drives it either cycle by cycle from
cocotb (ext_* ports) or, for bulk vectors, from a memory loaded with $readmemh (then
Python only writes the vectors and reads the results back: the checking is here).

cocotb tests (one simulation per pytest function and core configuration):

- directed: the full cross product of the special operands (+-0, +-min/max subnormal,
  +-min normal, +-1, +-max finite, +-Inf, quiet and signalling NaN) and targeted
  rounding cases: halfway cases rounded both ways, results that round up into the
  next binade, into Inf, out of the subnormal range into the normal range, exact
  results. Each category is classified by exact rational arithmetic
  (`ncu.fp32.rounding_class`) and must occur.
- random_bulk: FP_VECTORS vectors per operation (default 100,000 for the default
  configuration of each core, a tenth of that, at least 10,000, for the others; for
  the divider's others a twentieth, at least 5,000: each of its operations takes 8 to
  30 clocks, and these variants only move its registers): a mix
  of uniform bit patterns, nearly equal exponents (massive cancellation), results near
  the underflow and the overflow thresholds, subnormal operands, short significands
  (exact results), special operands; random issue gaps. Each kind of outcome (subnormal
  result, overflow, underflow, exact, NaN, cancellation, ...) must make up at least
  0.5 % of the vectors. The wrapper also measures the latency of every result (must be
  C_LATENCY).
- stream: cocotb drives the core directly with random gaps (and, for the divider,
  offers operations while in_ready=0, which must not be taken); a monitor checks every
  result at the exact clock, in order, once.
- reset_midstream: rst with operations in flight: nothing issued before it comes out.
- throughput (pytest `-m latency`): exact cycle counts of back-to-back operations,
  recorded for `ncu latency`.

Seeds: cocotb.RANDOM_SEED (fixed per pytest test, printed; SEED=n overrides).
Millions of vectors: `FP_VECTORS=10000000 make test ARGS=sim/test_fp32.py` (every
configuration then runs that many; add `-k` to pick one, e.g. `-k mul-lat4`), also with
SIM=verilator.
"""

from __future__ import annotations

import os
import random
from collections import deque

import cocotb
import numpy as np
import pytest
from cocotb.triggers import ClockCycles, FallingEdge, RisingEdge
from cocotb.utils import get_sim_time

import harness
from bfm.bench import pauses
from bfm.bulk import DEPTH, BulkBench
from ncu import fp32

PERIOD_NS = 10
CORE_NAMES = {0: "fp32_addsub", 1: "fp32_mul", 2: "fp32_div"}
CORE_OPS = {0: ("add", "sub"), 1: ("mul",), 2: ("div",)}
MAX_SHOWN = 20


# ============================================================================ vectors
def _pack(sign: np.ndarray, exp: np.ndarray, frac: np.ndarray) -> np.ndarray:
    return (
        (sign.astype(np.uint32) << np.uint32(31))
        | (exp.astype(np.uint32) << np.uint32(23))
        | frac.astype(np.uint32)
    )


def random_vectors(op: str, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """n operand pairs for `op`, a mix (in equal parts) of: uniform bit patterns;
    nearly equal exponents (for add/sub with opposite effective signs: massive
    cancellation, often with equal leading fraction bits); results near the underflow
    threshold; results near the overflow threshold; subnormal operands; short
    significands (exact results); special operands (Inf, 0, NaNs with random payloads)
    against random ones."""
    kinds = rng.integers(0, 7, n)
    sa, sb = rng.integers(0, 2, n), rng.integers(0, 2, n)
    fa, fb = rng.integers(0, 1 << 23, n), rng.integers(0, 1 << 23, n)
    ea = rng.integers(1, 255, n)
    eb = rng.integers(1, 255, n)
    a = rng.integers(0, 1 << 32, n, dtype=np.uint64).astype(np.uint32)
    b = rng.integers(0, 1 << 32, n, dtype=np.uint64).astype(np.uint32)

    # 1: nearly equal exponents; half of them share the leading fraction bits
    k = kinds == 1
    eb[k] = np.clip(ea[k] + rng.integers(-2, 3, n)[k], 0, 254)
    keep = rng.integers(0, 24, n)
    same = k & (rng.integers(0, 2, n) == 1)
    low_mask = (np.uint32(1) << keep.astype(np.uint32)) - np.uint32(1)
    fb[same] = (fa[same] & ~low_mask[same]) | (fb[same] & low_mask[same])
    if op in ("add", "sub"):  # opposite effective signs: cancellation
        sb[k] = sa[k] ^ (1 if op == "add" else 0)

    # 2: near the underflow threshold; 3: near the overflow threshold
    for kind, lo, hi in ((2, -30, 3), (3, 250, 258)):
        m = kinds == kind
        target = rng.integers(lo, hi, n)  # biased exponent of the result
        if op == "mul":  # ea + eb - 127 = target
            eb[m] = np.clip(target[m] + 127 - ea[m], 0, 254)
        elif op == "div":  # ea - eb + 127 = target
            eb[m] = np.clip(ea[m] + 127 - target[m], 0, 254)
        else:  # both operands near the target
            ea[m] = np.clip(target[m] + rng.integers(-1, 2, n)[m], 0, 254)
            eb[m] = np.clip(target[m] + rng.integers(-3, 1, n)[m], 0, 254)
            if kind == 3:
                sb[m] = sa[m] ^ (rng.random(n)[m] < 0.2) ^ (1 if op == "sub" else 0)

    # 4: subnormal operands (one, or both)
    m = kinds == 4
    both = rng.integers(0, 3, n) == 0
    ea[m] = 0
    eb[m & both] = 0

    structured = (kinds != 0) & (kinds < 5)
    a[structured] = _pack(sa, ea, fa)[structured]
    b[structured] = _pack(sb, eb, fb)[structured]

    # 5: short significands (at most 9 bits), mid-range exponents: mostly exact
    m = kinds == 5
    short_a = fa & np.uint32(0x7FC000)
    short_b = fb & np.uint32(0x7FC000)
    e_a = rng.integers(100, 155, n)
    e_b = rng.integers(100, 155, n)
    xa, xb = _pack(sa, e_a, short_a), _pack(sb, e_b, short_b)
    if op == "div":  # a = q * b exactly, so that a / b = q
        with np.errstate(all="ignore"):
            xa = fp32.as_bits(fp32.as_float(xa) * fp32.as_float(xb))
    a[m], b[m] = xa[m], xb[m]

    # 6: a special operand (Inf, 0, quiet or signalling NaN with a random payload)
    m = kinds == 6
    payload = rng.integers(1, 1 << 22, n).astype(np.uint32)
    spec = np.choose(
        rng.integers(0, 4, n),
        [
            np.full(n, fp32.INF, np.uint32),
            np.zeros(n, np.uint32),
            np.uint32(fp32.QNAN) | payload,
            np.uint32(fp32.INF) | payload,
        ],
    )
    spec |= sa.astype(np.uint32) << np.uint32(31)
    first = rng.integers(0, 2, n) == 1
    a[m & first] = spec[m & first]
    b[m & ~first] = spec[m & ~first]
    return a, b


def _near(rng: np.random.Generator, a: np.ndarray, target: float, op: str) -> np.ndarray:
    """Second operands that put a op b within a few ulps of target (mul/div)."""
    with np.errstate(all="ignore"):
        fa = fp32.as_float(a).astype(np.float64)
        q = target / fa if op == "mul" else fa / target
    b = fp32.as_bits(q.astype(np.float32)).astype(np.int64) + rng.integers(-3, 4, len(a))
    return np.clip(b, 0, fp32.MAX_FINITE).astype(np.uint32)


def directed_vectors(op: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Special-value cross product plus targeted rounding cases for `op`."""
    sv = fp32.special_values()
    a_list, b_list = [np.repeat(sv, len(sv))], [np.tile(sv, len(sv))]

    def add(a, b) -> None:
        a_list.append(np.asarray(a, dtype=np.uint32))
        b_list.append(np.asarray(b, dtype=np.uint32))

    n = 400
    sign = rng.integers(0, 2, n).astype(np.uint32) << np.uint32(31)
    exps = rng.integers(30, 220, n).astype(np.uint32)
    fracs = rng.integers(0, 1 << 23, n).astype(np.uint32)
    normals = sign | (exps << np.uint32(23)) | fracs
    if op in ("add", "sub"):
        s = np.uint32(0 if op == "add" else fp32.SIGN)
        # b = (k + 1/2) ulp(a) for k = 0, 1, 2: halfway cases, ties to even both ways
        for k in (1, 3, 5):
            b_exp = exps - np.uint32(24)
            half = (b_exp << np.uint32(23)) | (np.uint32(k // 2) << np.uint32(22))
            add(normals, (sign ^ s) | half)
        # top of a binade + 1/2 or 3/4 ulp: rounds up into the next binade / to Inf
        top = sign | (exps << np.uint32(23)) | np.uint32(0x7FFFFF)
        add(top, (sign ^ s) | ((exps - np.uint32(24)) << np.uint32(23)))
        add(top, (sign ^ s) | ((exps - np.uint32(24)) << np.uint32(23)) | np.uint32(0x400000))
        maxf = sign | np.uint32(fp32.MAX_FINITE)
        add(maxf, (sign ^ s) | np.uint32(0x72FFFFFF) - rng.integers(0, 4, n).astype(np.uint32))
        add(maxf, (sign ^ s) | np.uint32(0x73000000) + rng.integers(0, 4, n).astype(np.uint32))
        # subnormal + subnormal, crossing into the normal range (exact)
        sub_a = rng.integers(0x400000, 0x800000, n).astype(np.uint32)
        sub_b = rng.integers(0x400000, 0x800000, n).astype(np.uint32)
        add(sub_a, sub_b ^ s)
        # exact: integers, and x - x
        ints_a = fp32.as_bits(rng.integers(-1000, 1000, n).astype(np.float32))
        ints_b = fp32.as_bits(rng.integers(-1000, 1000, n).astype(np.float32))
        add(ints_a, ints_b)
        add(normals, normals ^ s ^ np.uint32(fp32.SIGN))
    else:
        if op == "mul":
            # [1, 4/3) * 1.5 * 2^k is a halfway case of the product (lsb random)
            sig = rng.integers(1 << 23, (1 << 25) // 3, n).astype(np.uint32)
            e1 = rng.integers(100, 150, n).astype(np.uint32)
            e2 = rng.integers(100, 150, n).astype(np.uint32)
            add(
                sign | (e1 << np.uint32(23)) | (sig & np.uint32(0x7FFFFF)),
                (e2 << np.uint32(23)) | np.uint32(0x400000),
            )
        else:
            # subnormal halfway cases: odd multiples of 2^-149 divided by 2 and 4
            odd = (rng.integers(0, 1 << 21, n).astype(np.uint32) << np.uint32(1)) | np.uint32(1)
            add(sign | odd, np.full(n, 0x40000000, dtype=np.uint32))
            add(sign | (odd << np.uint32(1)), np.full(n, 0x40800000, dtype=np.uint32))
            # (2 - 2^-23) 2^e / 2^(e+127): a halfway case just below 2^-126, which rounds
            # up to the smallest normal; near it, below and above
            e = rng.integers(1, 127, n).astype(np.uint32)
            top = (
                sign
                | (e << np.uint32(23))
                | (np.uint32(0x7FFFFF) - rng.integers(0, 3, n).astype(np.uint32))
            )
            add(top, (e + np.uint32(127)) << np.uint32(23))
        for target in (
            2.0 ** float(rng.integers(-20, 20)),
            1.0,
            3.4028234663852886e38,
            2.0**-126,
            2.0**-140,
        ):
            add(normals, _near(rng, normals, target, op))
        pow2 = rng.integers(60, 190, n).astype(np.uint32) << np.uint32(23)
        ints = fp32.as_bits(rng.integers(1, 1 << 12, n).astype(np.float32))
        if op == "mul":
            add(normals, pow2)
            add(ints, fp32.as_bits(rng.integers(-4096, 4096, n).astype(np.float32)))
        else:
            prod = fp32.as_float(ints) * rng.integers(1, 1 << 12, n).astype(np.float32)
            add(fp32.as_bits(prod), ints)
            add(normals, pow2)
    return np.concatenate(a_list), np.concatenate(b_list)


#: rounding classes each op's directed set must contain (see fp32.rounding_class).
#: A quotient never rounds up to a normal power of two (binade_up): that needs
#: m_a / m_b within 2^-25 below 1 or 2^-24 below 2 for 24-bit integers m, impossible.
REQUIRED_CLASSES = {
    "add": {"tie_up", "tie_down", "binade_up", "to_inf", "exact"},
    "sub": {"tie_up", "tie_down", "binade_up", "to_inf", "exact"},
    "mul": {"tie_up", "tie_down", "binade_up", "to_inf", "sub_to_normal", "exact"},
    "div": {"tie_up", "tie_down", "to_inf", "sub_to_normal", "exact"},
}


# ============================================================================ checking
def check_results(
    log,
    op_of: np.ndarray,
    ops: tuple[str, ...],
    a: np.ndarray,
    b: np.ndarray,
    res: np.ndarray,
    flags: np.ndarray,
) -> int:
    """Compare hardware results with NumPy (bits; NaN: the hardware must give QNAN) and
    SoftFloat (bits and flags). Returns the number of vectors checked; fails on any
    mismatch (the first MAX_SHOWN are logged)."""
    bad_total = 0
    checked = 0
    for i, op in enumerate(ops):
        sel = op_of == i
        if not sel.any():
            continue
        xa, xb, r, f = a[sel], b[sel], res[sel], flags[sel]
        ref = fp32.numpy_op(op, xa, xb)
        sf_bits, sf_flags = fp32.softfloat_op(op, xa, xb)
        ref_nan = fp32.is_nan(ref)
        ok_np = np.where(ref_nan, r == np.uint32(fp32.QNAN), r == ref)
        ok_sf = np.where(fp32.is_nan(sf_bits), ref_nan, sf_bits == ref)
        ok_flags = f == sf_flags
        bad = ~(ok_np & ok_sf & ok_flags)
        for j in np.flatnonzero(bad)[: max(0, MAX_SHOWN - bad_total)]:
            log.error(
                "%s %08x %08x: hw %08x %s, numpy %08x, softfloat %08x %s",
                op,
                xa[j],
                xb[j],
                r[j],
                fp32.flag_text(int(f[j])),
                ref[j],
                sf_bits[j],
                fp32.flag_text(int(sf_flags[j])),
            )
        bad_total += int(bad.sum())
        checked += int(sel.sum())
    assert bad_total == 0, f"{bad_total} of {checked} vectors wrong"
    assert checked > 0, "no vector checked"
    return checked


# ============================================================================ bench
class TB(BulkBench):
    def __init__(self, dut) -> None:
        self.op = harness.param("C_OP")
        self.core = CORE_NAMES[self.op]
        self.ops = CORE_OPS[self.op]
        assert len(dut.out_result) == 32 and len(dut.out_flags) == 5
        assert len(dut.ext_a) == 32 and len(dut.ext_b) == 32
        dut.ext_a.value = 0
        dut.ext_b.value = 0
        dut.ext_sub.value = 0
        # clocks per operation at full rate: 1 for the pipelined cores, iterations + 1
        # for the divider (+ 1 more with its unpack register, C_LATENCY >= iterations + 4)
        rate = 1
        if self.op == 2:
            iterations = -(-26 // harness.param("C_RADIX_BITS"))
            rate = iterations + 1 + (harness.param("C_LATENCY") >= iterations + 4)
        super().__init__(dut, latency=harness.param("C_LATENCY"), rate=rate, period_ns=PERIOD_NS)

    async def bulk(
        self, sub: np.ndarray, a: np.ndarray, b: np.ndarray, gaps: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """(result, flags) of vectors run through tb_bulk's memory (sub: 1 for a - b)."""
        return await super().bulk([(sub, 2), (a, 8), (b, 8)], gaps)


def _bulk_gaps(rng: np.random.Generator, n: int) -> np.ndarray:
    """Issue gaps: back to back mostly, else 1-3 idle clocks."""
    g = rng.integers(0, 4, n)
    return np.where(rng.random(n) < 0.8, 0, g).astype(np.int64)


async def run_checked(
    tb: TB,
    rng: np.random.Generator,
    a: np.ndarray,
    b: np.ndarray,
    op_of: np.ndarray,
    coverage: dict | None = None,
) -> int:
    sub = (op_of == 1).astype(np.int64) if tb.op == 0 else np.zeros(len(a), dtype=np.int64)
    res, flg = await tb.bulk(sub, a, b, _bulk_gaps(rng, len(a)))
    checked = check_results(tb.log, op_of, tb.ops, a, b, res, flg)
    if coverage is not None:
        for i, op in enumerate(tb.ops):
            sel = op_of == i
            for name, hit in outcome_classes(op, a[sel], b[sel], res[sel], flg[sel]).items():
                coverage.setdefault(op, {}).setdefault(name, 0)
                coverage[op][name] += int(hit.sum())
    return checked


def outcome_classes(
    op: str, a: np.ndarray, b: np.ndarray, res: np.ndarray, flags: np.ndarray
) -> dict[str, np.ndarray]:
    """What the (checked) results of a random run exercised, per vector."""
    exp = (res >> np.uint32(23)) & np.uint32(0xFF)
    frac = res & np.uint32(0x7FFFFF)
    ea = ((a >> np.uint32(23)) & np.uint32(0xFF)).astype(np.int64)
    eb = ((b >> np.uint32(23)) & np.uint32(0xFF)).astype(np.int64)
    finite_in = (ea < 255) & (eb < 255)
    out = {
        "subnormal result": (exp == 0) & (frac != 0),
        "overflow": (flags & fp32.FLAG_OVERFLOW) != 0,
        "inexact": (flags & fp32.FLAG_INEXACT) != 0,
        "exact finite": finite_in & ((flags & fp32.FLAG_INEXACT) == 0) & (exp < 255),
        "NaN": fp32.is_nan(res),
        "subnormal operand": finite_in & ((ea == 0) | (eb == 0)),
    }
    if op in ("add", "sub"):
        # massive cancellation: the result at least 8 binades below the larger operand
        out["cancellation >= 8 bits"] = (
            finite_in & (exp != 0) & (exp < 255) & (exp.astype(np.int64) <= np.maximum(ea, eb) - 8)
        )
    else:
        out["underflow"] = (flags & fp32.FLAG_UNDERFLOW) != 0
    return out


# ============================================================================ tests
@cocotb.test()
async def directed(dut) -> None:
    """Special-value cross product and rounding cases, each category present."""
    tb = TB(dut)
    seed = cocotb.RANDOM_SEED
    tb.log.info("%s: directed vectors, seed %d", tb.core, seed)
    rng = np.random.default_rng(seed)
    await tb.reset()
    parts = [directed_vectors(op, rng) for op in tb.ops]
    a = np.concatenate([p[0] for p in parts])
    b = np.concatenate([p[1] for p in parts])
    op_of = np.concatenate([np.full(len(p[0]), i) for i, p in enumerate(parts)])
    checked = await run_checked(tb, rng, a, b, op_of)
    for i, op in enumerate(tb.ops):
        sel = np.flatnonzero(op_of == i)
        ref = fp32.numpy_op(op, a[sel], b[sel])
        classes: dict[str, int] = {}
        for x, y, r in zip(a[sel].tolist(), b[sel].tolist(), ref.tolist(), strict=True):
            c = fp32.rounding_class(op, x, y, r)
            classes[c] = classes.get(c, 0) + 1
        tb.log.info(
            "%s: %d directed vectors, rounding classes %s",
            op,
            len(sel),
            dict(sorted(classes.items())),
        )
        missing = REQUIRED_CLASSES[op] - set(classes)
        assert not missing, f"{op}: directed set lacks {sorted(missing)}"
    tb.log.info("%d directed vectors checked", checked)


@cocotb.test()
async def random_bulk(dut) -> None:
    """FP_VECTORS random vectors per operation (mix of kinds), bits and flags."""
    tb = TB(dut)
    n = int(os.environ.get("FP32_VECTORS", "100000"))
    seed = cocotb.RANDOM_SEED
    tb.log.info("%s: %d random vectors per operation, seed %d", tb.core, n, seed)
    rng = np.random.default_rng(seed)
    await tb.reset()
    checked = 0
    coverage: dict[str, dict[str, int]] = {}
    block = 4 * DEPTH
    for lo in range(0, n, block):
        m = min(block, n - lo)
        parts = [random_vectors(op, m, rng) for op in tb.ops]
        a = np.concatenate([p[0] for p in parts])
        b = np.concatenate([p[1] for p in parts])
        op_of = np.concatenate([np.full(m, i) for i in range(len(parts))])
        order = rng.permutation(len(a))
        checked += await run_checked(tb, rng, a[order], b[order], op_of[order], coverage)
    assert checked == n * len(tb.ops)
    tb.log.info("%d random vectors checked", checked)
    # every kind of outcome must be well represented (at least 0.5 % of the vectors)
    for op, counts in coverage.items():
        tb.log.info("%s coverage: %s", op, counts)
        thin = {k: v for k, v in counts.items() if v < n // 200}
        assert not thin, f"{op}: random mix too thin in {thin}"


class StreamChecker:
    """Drives ext_* from a list of (op index, a, b); a monitor checks every result at
    its exact clock (issue edge + C_LATENCY), in order, once."""

    def __init__(self, tb: TB, idle_gen, offer_when_busy: bool, rng: random.Random) -> None:
        self.tb, self.idle, self.offer_when_busy, self.rng = tb, idle_gen, offer_when_busy, rng
        self.pending: deque[tuple[float, int, int, int]] = deque()  # (edge ns, i, a, b)
        self.results: list[tuple[int, int, int]] = []
        self.values: list[tuple[int, int]] = []  # (result, flags)
        self.times: list[tuple[float, float]] = []  # (issue edge, capture edge) ns
        self.errors = 0
        self.extra = 0
        self.checked = 0
        self.offered_busy = 0

    async def drive(self, vectors: list[tuple[int, int, int]]) -> None:
        d = self.tb.dut
        queue = deque(vectors)
        while queue:
            await FallingEdge(d.clk)
            pause = next(self.idle) if self.idle is not None else 0
            ready = int(d.in_ready.value)
            op, a, b = queue[0]
            if pause:
                d.ext_valid.value = 0
            elif not ready:
                # offer a decoy while busy: it must not be taken
                if self.offer_when_busy and self.rng.random() < 0.5:
                    d.ext_valid.value = 1
                    d.ext_a.value = self.rng.getrandbits(32)
                    d.ext_b.value = self.rng.getrandbits(32)
                    self.offered_busy += 1
                else:
                    d.ext_valid.value = 0
            else:
                d.ext_valid.value = 1
                d.ext_a.value = a
                d.ext_b.value = b
                d.ext_sub.value = int(op == 1 and self.tb.op == 0)
                await RisingEdge(d.clk)
                self.pending.append((get_sim_time(unit="ns"), op, a, b))
                queue.popleft()
        await FallingEdge(d.clk)
        d.ext_valid.value = 0

    async def monitor(self) -> None:
        d, lat = self.tb.dut, self.tb.latency
        while True:
            await FallingEdge(d.clk)
            if not int(d.out_valid.value):
                continue
            capture = get_sim_time(unit="ns") + PERIOD_NS / 2
            if not self.pending:
                self.extra += 1
                continue
            t_issue, op, a, b = self.pending.popleft()
            cycles = round((capture - t_issue) / PERIOD_NS)
            if cycles != lat:
                self.errors += 1
                if self.errors <= MAX_SHOWN:
                    self.tb.log.error(
                        "result of %08x,%08x after %d clocks, not %d", a, b, cycles, lat
                    )
            self.results.append((op, a, b))
            self.values.append((int(d.out_result.value), int(d.out_flags.value)))
            self.times.append((t_issue, capture))
            self.checked += 1


async def stream_run(
    tb: TB, vectors: list[tuple[int, int, int]], idle: str, rng: random.Random
) -> StreamChecker:
    chk = StreamChecker(tb, pauses[idle](rng.getrandbits(32)), tb.op == 2, rng)
    mon = cocotb.start_soon(chk.monitor())
    n = len(vectors)
    await tb.within(chk.drive(vectors), (tb.rate + 2) * 4 * n + 100)
    await tb.within(_drained(chk), 10 * tb.latency + 100)
    await ClockCycles(tb.dut.clk, tb.latency + 4)
    mon.cancel()
    return chk


async def _drained(chk: StreamChecker) -> None:
    while chk.pending:
        await FallingEdge(chk.tb.dut.clk)


def _stream_vectors(tb: TB, rng: np.random.Generator, n: int) -> list[tuple[int, int, int]]:
    out = []
    for i, op in enumerate(tb.ops):
        a, b = random_vectors(op, n // len(tb.ops), rng)
        out += [(i, x, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)]
    order = rng.permutation(len(out))
    return [out[j] for j in order]


def _check_stream(tb: TB, chk: StreamChecker, vectors: list[tuple[int, int, int]]) -> None:
    assert chk.errors == 0, f"{chk.errors} results at the wrong clock"
    assert chk.extra == 0, f"{chk.extra} results with no operation pending"
    assert chk.checked == len(vectors), f"{chk.checked} results for {len(vectors)} operations"
    assert chk.results == vectors, "results out of order"
    _check_values(tb, vectors, chk.values)


def _check_values(
    tb: TB, vectors: list[tuple[int, int, int]], values: list[tuple[int, int]]
) -> None:
    op_of = np.array([v[0] for v in vectors])
    a = np.array([v[1] for v in vectors], dtype=np.uint32)
    b = np.array([v[2] for v in vectors], dtype=np.uint32)
    res = np.array([v[0] for v in values], dtype=np.uint32)
    flg = np.array([v[1] for v in values], dtype=np.uint8)
    check_results(tb.log, op_of, tb.ops, a, b, res, flg)


@cocotb.test()
@cocotb.parametrize(idle=["none", "random30", "bursty"])
async def stream(dut, idle: str) -> None:
    """Back-to-back issue with random gaps, every result at its exact clock."""
    tb = TB(dut)
    seed = cocotb.RANDOM_SEED
    rng = np.random.default_rng(seed)
    prng = random.Random(seed)
    await tb.reset()
    vectors = _stream_vectors(tb, rng, 600)
    chk = await stream_run(tb, vectors, idle, prng)
    _check_stream(tb, chk, vectors)
    if tb.op == 2:
        assert chk.offered_busy > 0, "no operation was offered while busy"
    tb.log.info(
        "stream (%s): %d results at latency %d, seed %d", idle, chk.checked, tb.latency, seed
    )


@cocotb.test()
async def reset_midstream(dut) -> None:
    """rst with operations in flight (issued back to back, one more offered in the
    reset clock): exactly the operations issued C_LATENCY-1 or fewer clocks before the
    reset edge are lost, every earlier one comes out correct; a new stream after the
    reset comes out complete and correct."""
    tb = TB(dut)
    d = dut
    seed = cocotb.RANDOM_SEED
    rng = np.random.default_rng(seed)
    prng = random.Random(seed)
    await tb.reset()
    for trial in range(4):
        chk = StreamChecker(tb, None, False, prng)
        mon = cocotb.start_soon(chk.monitor())
        vectors = _stream_vectors(tb, rng, 3 + 2 * trial + tb.latency)
        issued: list[tuple[int, int, int]] = []
        issue_times: list[tuple[float, int]] = []
        for op, a, b in vectors:  # back to back, in_ready permitting
            await FallingEdge(d.clk)
            while not int(d.in_ready.value):
                d.ext_valid.value = 0
                await FallingEdge(d.clk)
            d.ext_valid.value = 1
            d.ext_a.value, d.ext_b.value = a, b
            d.ext_sub.value = int(op == 1 and tb.op == 0)
            await RisingEdge(d.clk)
            chk.pending.append((get_sim_time(unit="ns"), op, a, b))
            issue_times.append((get_sim_time(unit="ns"), op))
            issued.append((op, a, b))
        await FallingEdge(d.clk)
        d.rst.value = 1  # reset edge: also offer a decoy
        d.ext_valid.value = 1
        d.ext_a.value, d.ext_b.value = prng.getrandbits(32), prng.getrandbits(32)
        await RisingEdge(d.clk)
        t_reset = get_sim_time(unit="ns")
        await FallingEdge(d.clk)
        d.rst.value = 0
        d.ext_valid.value = 0
        out_at_reset = chk.checked
        for _ in range(tb.latency + 40):
            await FallingEdge(d.clk)
            assert not int(d.out_valid.value), "a result of an operation issued before rst"
        mon.cancel()
        # results sampled before the reset edge survive: issued at k <= R - C_LATENCY
        survive = sum(1 for t, *_ in issue_times if t <= t_reset - tb.latency * PERIOD_NS)
        tb.log.info(
            "trial %d: %d issued, %d came out, %d lost in the reset",
            trial,
            len(issued),
            chk.checked,
            len(issued) - chk.checked,
        )
        assert chk.checked == out_at_reset
        assert chk.errors == 0 and chk.extra == 0
        assert chk.checked == survive, f"{chk.checked} results survived the reset, not {survive}"
        # (at C_LATENCY 1 only the operation offered in the reset clock is in flight)
        assert len(issued) > survive or tb.latency == 1, "no operation in flight at the reset"
        assert chk.results == issued[: chk.checked]
        _check_values(tb, issued[: chk.checked], chk.values)
        after = _stream_vectors(tb, rng, 50)
        chk2 = await stream_run(tb, after, "random30", prng)
        _check_stream(tb, chk2, after)


@cocotb.test()
async def throughput(dut) -> None:
    """Exact cycle counts of 1000 back-to-back operations, for `ncu latency`."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    vectors = _stream_vectors(tb, rng, 1000)
    chk = await stream_run(tb, vectors, "none", random.Random(1))
    _check_stream(tb, chk, vectors)
    n = len(vectors)
    issue_cycles = (chk.times[-1][0] - chk.times[0][0]) / PERIOD_NS + 1
    first, last = chk.times[0][0], chk.times[-1][1]
    total = (last - first) / PERIOD_NS
    latency = (chk.times[0][1] - chk.times[0][0]) / PERIOD_NS
    tb.log.info(
        "%s latency %d: %d operations back to back, issued over %d clocks, "
        "first issue to last result %d clocks",
        tb.core,
        latency,
        n,
        issue_cycles,
        total,
    )
    assert latency == tb.latency
    assert issue_cycles == tb.rate * (n - 1) + 1, "not issued at the full rate"
    from ncu.studies import figures

    params = {"C_LATENCY": tb.latency}
    if tb.op == 2:
        params["C_RADIX_BITS"] = harness.param("C_RADIX_BITS")
    name = "_".join([tb.core] + [f"{k.removeprefix('C_').lower()}{v}" for k, v in params.items()])
    default = tb.latency == DEFAULT_LATENCY[tb.op] and params.get("C_RADIX_BITS", 2) == 2
    figures.record(
        name,
        {
            "core": "fp32",
            "unit": tb.core,
            **params,
            "default": "yes" if default else "",
            "latency_cycles": latency,
            "ops": n,
            "cycles_per_op": (issue_cycles - 1) / (n - 1),
            "ops_per_cycle": (n - 1) / (issue_cycles - 1),
            "total_cycles": total,
        },
    )


# ============================================================================ pytest
DEFAULT_LATENCY = {0: 6, 1: 7, 2: 18}
CONFIGS = (
    [{"C_OP": 1, "C_LATENCY": lat} for lat in (7, 1, 2, 3, 4, 5, 6)]
    + [{"C_OP": 0, "C_LATENCY": lat} for lat in (6, 1, 2, 3, 4, 5)]
    + [
        {"C_OP": 2, "C_RADIX_BITS": k, "C_LATENCY": lat}
        for k, lat in (
            (2, 18),
            (2, 15),
            (2, 16),
            (2, 17),
            (1, 29),
            (1, 28),
            (1, 30),
            (1, 31),
            (4, 10),
            (4, 9),
            (4, 11),
            (4, 12),
        )
    ]
)


def _id(cfg: dict) -> str:
    name = CORE_NAMES[cfg["C_OP"]].removeprefix("fp32_")
    extra = f"-radix{cfg['C_RADIX_BITS']}" if "C_RADIX_BITS" in cfg else ""
    return f"{name}-lat{cfg['C_LATENCY']}{extra}"


def _vectors(cfg: dict) -> int:
    """random_bulk's vectors per operation (see the module's docstring). The divider's
    latency variants take 5,000: every outcome class still makes up more than 0.5 % of
    them (at least 165 vectors of its thinnest class, overflow, with these seeds)."""
    n = int(os.environ.get("FP_VECTORS", "100000"))
    if "FP_VECTORS" in os.environ or cfg["C_LATENCY"] == DEFAULT_LATENCY[cfg["C_OP"]]:
        return n
    if cfg["C_OP"] == 2:
        return max(5000, n // 20)
    return max(10000, n // 10)


@pytest.mark.parametrize("cfg", CONFIGS, ids=_id)
def test_fp32(cfg: dict) -> None:
    harness.run(
        core="fp",
        module="test_fp32",
        parameters=cfg,
        testcase=["directed", "random_bulk", "stream", "reset_midstream"],
        extra_env={"FP32_VECTORS": str(_vectors(cfg))},
    )


@pytest.mark.latency
@pytest.mark.parametrize("cfg", CONFIGS, ids=_id)
def test_fp32_throughput(cfg: dict) -> None:
    harness.run(core="fp", module="test_fp32", parameters=cfg, testcase="throughput")
