"""hdl/matinv6x6.v between two fsl_if links (sim/tb/tb_matinv6x6.v), against its bit-true
model ncu.linalg.gauss_jordan_inv_status and against numpy.linalg.inv in float64.

Every output word and every status word is compared bit for bit with the model (an
in-order scoreboard over all frames of a test). The results are also checked against
float64 references with the issue's thresholds: innovation covariances (real scales:
positions in rad, height in m, velocities in m/s, diagonal over ~14 orders of magnitude)
scaled error max|D(X - X*)D| (D = diag(S)^1/2) <= 1e-6 without pivoting and 5e-5 with;
general well-conditioned matrices max|X - X*| / max|X*| <= 1e-3. Directed matrices
(identity, diagonal, permutations, zero diagonal, near-singular and exactly singular,
NaN / Inf / subnormal / huge entries) also have their status bits checked from first
principles, not only against the model.

Protocol: random idle on the input and back-pressure on the output, back-to-back frames,
control words in mid-frame (truncated frames; the discard count in the next status,
saturating at 255), stray words outside a frame, reset during input / compute / output.
The output link's sticky overflow flag proves the kernel never wrote while full.

Every configuration C_PIVOT x C_LANES in CONFIGS runs these tests (plus the fp latency
variants in LATENCY_VARIANTS); `latency` measures exact cycle counts for `make latency` in
every configuration of the study (STUDY_CONFIGS in sw/ncu/studies/cores/matinv.py).
MATINV_FRAMES (default 12) scales the random frames per test (frames: 4 traffic patterns x
MATINV_FRAMES, innovation: 2 x MATINV_FRAMES; truncated: every cut position 1..35 unstalled
(some of them in some configurations, see test_matinv), then MATINV_FRAMES / 2 random ones
under idle), e.g.
`MATINV_FRAMES=200 make test ARGS=sim/test_matinv.py` for a long run (also SIM=verilator).
"""

from __future__ import annotations

import os
from pathlib import Path

import cocotb
import numpy as np
import pytest
from cocotb.triggers import ClockCycles, FallingEdge, ReadOnly, RisingEdge
from cocotb.utils import get_sim_time

import harness
from bfm.bench import pauses
from bfm.bulk import BulkBench
from bfm.fsl import FslWord, KernelBench
from bfm.scoreboard import Scoreboard
from ncu import fp32
from ncu.fp32 import special_values
from ncu.linalg import from_words, gauss_jordan_inv_status, to_words
from ncu.studies.cores.matinv import (
    BUFFERS_DEFAULT,
    FP_DEFAULT,
    STAGES_DEFAULT,
    STUDY_CONFIGS,
)

PERIOD_NS = 10
FRAMES = int(os.environ.get("MATINV_FRAMES", "12"))
# innovation covariances of the recorded drive replayed through the core (kalman_replay)
KALMAN_FRAMES = int(os.environ.get("MATINV_KALMAN_FRAMES", "120"))
FRAME_BOUND = 3000  # clocks one frame may take, unstalled, before a test fails
# truncated's unstalled cut positions: every one by default (see test_matinv)
CUTS = [int(c) for c in os.environ.get("MATINV_CUTS", ",".join(map(str, range(1, 36)))).split(",")]
R_EARTH = 6378137.0

SCALED_ERR_MAX = {0: 1e-6, 1: 5e-5}  # innovation covariances, by C_PIVOT
REL_ERR_MAX = 1e-3  # general well-conditioned matrices

ST_SINGULAR, ST_INVALID, ST_OVERFLOW = 1, 2, 4


# ============================================================================ matrices
def f32(bits) -> np.ndarray:
    return np.array(bits, dtype=np.uint32).reshape(6, 6).view(np.float32)


def innovation_covariance(rng: np.random.Generator) -> np.ndarray:
    """S = H P Hᵀ + R of a GPS/INS filter (thesis eq. 2.41): latitude / longitude in
    rad, height in m, ENU velocities in m/s, correlated (half identity, half a random
    correlation matrix), so the diagonal spans ~14 orders of magnitude."""
    lat = rng.uniform(-1.2, 1.2)
    sd_pos = rng.uniform(0.5, 20.0, 3)
    sd = np.r_[
        sd_pos[0] / R_EARTH,
        sd_pos[1] / (R_EARTH * np.cos(lat)),
        sd_pos[2],
        rng.uniform(0.02, 1.0, 3),
    ]
    w = rng.standard_normal((6, 6))
    c = w @ w.T
    d = np.sqrt(np.diag(c))
    c = 0.5 * np.eye(6) + 0.5 * c / np.outer(d, d)
    return (c * np.outer(sd, sd)).astype(np.float32)


def general(rng: np.random.Generator, dominant: bool) -> np.ndarray:
    """Random well-conditioned (cond < 1e3) matrix; `dominant` adds a strong diagonal,
    so elimination without pivoting is stable too."""
    while True:
        a = rng.standard_normal((6, 6)) * rng.choice([1e-3, 1.0, 1e3])
        if dominant:
            a += np.diag(rng.choice([-1, 1], 6) * rng.uniform(4, 8, 6)) * np.abs(a).max()
        a = a.astype(np.float32)
        if np.linalg.cond(a.astype(np.float64)) < 1e3:
            return a


def needs_pivoting(rng: np.random.Generator) -> np.ndarray:
    """Zeros on the diagonal: a scaled permutation, or a general matrix with a zero
    leading pivot."""
    if rng.random() < 0.5:
        perm = rng.permutation(6)
        while np.any(perm == np.arange(6)):
            perm = rng.permutation(6)
        a = np.zeros((6, 6))
        a[np.arange(6), perm] = rng.uniform(0.5, 2, 6) * rng.choice([-1, 1], 6)
        return a.astype(np.float32)
    a = general(rng, dominant=False)
    a[0, 0] = 0
    a[3, 3] = 0
    return a


def special_entries(rng: np.random.Generator) -> np.ndarray:
    """A general matrix with a few entries replaced by NaN (quiet / signalling, with
    payloads and either sign), +-Inf, subnormals, +-0 or huge values."""
    bits = general(rng, dominant=True).view(np.uint32).ravel().copy()
    pool = [
        0x7FC00000,
        0xFFC00001,
        0x7F800001,
        0x7FA5A5A5,
        0x7F800000,
        0xFF800000,
        0x00000001,
        0x807FFFFF,
        0x00400000,
        0x00000000,
        0x80000000,
        0x7F7FFFFF,
        0xFF7FFFFF,
        0x7E800000,
    ]
    for pos in rng.choice(36, size=rng.integers(1, 4), replace=False):
        bits[pos] = (
            pool[rng.integers(len(pool))]
            if rng.random() < 0.7
            else (int(rng.integers(1, 1 << 23)) | (int(rng.integers(2)) << 31))
        )  # subnormal
    return f32(bits)


def random_matrix(rng: np.random.Generator, pivot: int) -> tuple[str, np.ndarray]:
    kinds = ["innovation", "innovation", "general_dd", "special"]
    kinds += ["general", "needs_pivoting"] if pivot else ["needs_pivoting"]
    kind = kinds[rng.integers(len(kinds))]
    if kind == "innovation":
        return kind, innovation_covariance(rng)
    if kind == "general_dd":
        return kind, general(rng, dominant=True)
    if kind == "general":
        return kind, general(rng, dominant=False)
    if kind == "needs_pivoting":
        return kind, needs_pivoting(rng)
    return kind, special_entries(rng)


def directed_matrices() -> list[tuple[str, np.ndarray, int | None]]:
    """(name, matrix, status bits from first principles for both pivot modes, or None
    where they depend on the mode)."""
    eye = np.eye(6, dtype=np.float32)
    diag = np.diag(np.float32(2.0) ** np.array([-60, -20, -1, 3, 40, 90])).astype(np.float32)
    ints = np.array(
        [
            [4, 1, 2, 0, 1, 3],
            [2, 5, 1, 1, 0, 2],
            [1, 2, 6, 2, 1, 0],
            [0, 1, 2, 7, 3, 1],
            [1, 0, 1, 3, 8, 2],
            [3, 2, 0, 1, 2, 9],
        ],
        np.float32,
    )
    singular_row = ints.copy()
    singular_row[5] = 0  # a zero row: a zero pivot in either mode
    singular_col = ints.copy()
    singular_col[:, 2] = 0
    near = ints.copy()
    near[5] = near[4] + np.float32(1e-6) * near[5]  # nearly dependent rows
    with_nan = ints.copy()
    with_nan[2, 3] = np.nan
    with_snan = f32(np.where(np.arange(36) == 7, 0x7F800001, ints.view(np.uint32).ravel()))
    with_inf = ints.copy()
    with_inf[1, 4] = np.inf
    huge = eye.copy()  # m[1][1] = 3e38 + 3e38: Inf from finite
    huge[0, 1], huge[1, 0], huge[1, 1] = 3e38, -1, 3e38
    tiny_pivot = eye.copy()  # 1 / min subnormal overflows, then 0 * Inf
    tiny_pivot[3, 3] = f32(np.full(36, 1))[0, 0]
    subnormal = ints * np.float32(2.0**-128)  # subnormal and normal entries
    signed_zeros = eye.copy()  # -0 entries and a negative last pivot:
    signed_zeros[[0, 2, 4, 1, 5], [1, 5, 3, 1, 5]] = [-0.0, -0.0, -0.0, -1.0, -1.0]
    # the last row of the inverse is (-0, ..., -0, -1): (+0 * -1) passed as (-0) + (-0)
    perm = np.zeros((6, 6), np.float32)
    perm[np.arange(6), [3, 0, 4, 5, 1, 2]] = [1, 2, 4, 8, 16, 32]
    big_product = eye.copy()  # product first: 1e30 * 1e30 overflows before the 1/pivot
    big_product[0, 0], big_product[0, 1], big_product[1, 0] = 1e30, 1e30, 1e30
    return [
        ("identity", eye, 0),
        ("diagonal", diag, 0),
        ("integers", ints, None),
        ("zero", np.zeros((6, 6), np.float32), None),
        ("singular_row", singular_row, None),
        ("singular_col", singular_col, None),
        ("near_singular", near, None),
        ("nan", with_nan, None),
        ("snan", with_snan, None),
        ("inf", with_inf, None),
        ("huge", huge, None),
        ("tiny_pivot", tiny_pivot, ST_OVERFLOW | ST_INVALID),  # also with pivoting
        ("subnormal", subnormal, 0),
        ("signed_zeros", signed_zeros, 0),
        ("permutation", perm, None),
        ("big_product", big_product, None),
    ]


# ============================================================================ model
def frame_words(a: np.ndarray) -> list[tuple[int, int]]:
    """The 36 input words of `a` (bit patterns kept, NaN payloads included)."""
    bits = np.asarray(a, dtype=np.float32).view(np.uint32).ravel()
    return [(int(b), int(i == 0)) for i, b in enumerate(bits)]


def expected_words(
    a: np.ndarray, pivot: int, discards: int = 0, product_first: int = 0
) -> list[tuple[int, int]]:
    inv, status = gauss_jordan_inv_status(a, pivot=bool(pivot), product_first=bool(product_first))
    return [(w, 0) for w in to_words(inv)] + [(status | (min(discards, 255) << 8), 1)]


def scaled_error(s: np.ndarray, x: np.ndarray) -> float:
    s64 = s.astype(np.float64)
    d = np.sqrt(np.diag(s64))
    return float(
        np.max(np.abs(d[:, None] * (x.astype(np.float64) - np.linalg.inv(s64)) * d[None, :]))
    )


def relative_error(a: np.ndarray, x: np.ndarray) -> float:
    ref = np.linalg.inv(a.astype(np.float64))
    return float(np.max(np.abs(x.astype(np.float64) - ref)) / np.max(np.abs(ref)))


# ============================================================================ bench
def _fmt_word(w) -> str:
    return repr(w) if isinstance(w, FslWord) else f"(0x{w[0]:08x}, ctl={w[1]})"


class TB(KernelBench):
    def __init__(self, dut) -> None:
        super().__init__(dut, PERIOD_NS)
        self.pivot = harness.param("C_PIVOT")
        self.lanes = harness.param("C_LANES")
        self.product_first = harness.param("C_PRODUCT_FIRST", 0)
        assert len(dut.in_data) == 32 and len(dut.out_data) == 32
        self.sb = Scoreboard("matinv", self.log)
        self.frames: list[tuple[str, np.ndarray]] = []  # complete frames sent, in order
        self.sink.add_callback(lambda w: self.sb.check(w))

    async def reset(self, cycles: int = 2) -> None:
        """Reset the links and the kernel (KernelBench.reset), then a fresh scoreboard."""
        await super().reset(cycles)
        self.new_scoreboard()

    def new_scoreboard(self) -> Scoreboard:
        self.sb = Scoreboard("matinv", self.log, fmt=_fmt_word)
        self.frames.clear()
        return self.sb

    def send_frame(self, name: str, a: np.ndarray, discards: int = 0) -> None:
        self.sb.expect_many(expected_words(a, self.pivot, discards, self.product_first))
        self.frames.append((name, a))
        self.source.send_nowait(frame_words(a))

    async def finish(self, frames: int, slack: float = 1.0) -> None:
        """Wait until every expected word came, then check the scoreboard, the
        never-write-while-full flag and the link's input overflow flag."""
        await self.within(self.source.wait_idle(), int(FRAME_BOUND * max(frames, 1) * slack))
        await self.within(self.sb.wait_done(), int(FRAME_BOUND * max(frames, 1) * slack))
        await ClockCycles(self.dut.clk, 40)  # anything extra would come now
        self.sb.assert_done()
        assert int(self.dut.out_overflow.value) == 0, "the kernel wrote while FSL_M_Full"
        assert int(self.dut.in_overflow.value) == 0, "the bench wrote while full"

    def received_frames(self) -> list[tuple[np.ndarray, int]]:
        """(inverse, status) of each received frame."""
        words = self.sink.received
        out = []
        for f in range(len(words) // 37):
            chunk = words[37 * f : 37 * f + 37]
            assert chunk[-1].control == 1 and all(w.control == 0 for w in chunk[:-1])
            out.append((from_words([w.data for w in chunk[:-1]]).reshape(6, 6), chunk[-1].data))
        return out

    def check_accuracy(self) -> dict[str, float]:
        """Errors against numpy.linalg.inv (float64) with the issue's thresholds."""
        worst: dict[str, float] = {}
        got = self.received_frames()
        assert len(got) == len(self.frames)
        for (name, a), (x, status) in zip(self.frames, got, strict=True):
            if name == "innovation":
                assert status & 0xFF == 0, f"innovation covariance: status 0x{status:x}"
                err, limit = scaled_error(a, x), SCALED_ERR_MAX[self.pivot]
            elif name == "general_dd" or (name == "general" and self.pivot):
                assert status & 0xFF == 0, f"{name}: status 0x{status:x}"
                err, limit = relative_error(a, x), REL_ERR_MAX
            else:
                continue
            worst[name] = max(worst.get(name, 0.0), err)
            assert err <= limit, f"{name}: error {err:.3g} > {limit:g}\n{a!r}"
        for name, err in sorted(worst.items()):
            self.log.info("worst %s error: %.3g", name, err)
        return worst


# ============================================================================ tests
@cocotb.test()
@cocotb.parametrize(
    traffic=[("none", "none"), ("random30", "every4"), ("bursty", "random70"), ("none", "bursty")]
)
async def frames(dut, traffic: tuple[str, str]) -> None:
    """Random matrices of every kind, queued back to back, under input idle and output
    back-pressure: bit-exact with the model, accurate against float64."""
    tb = TB(dut)
    idle, backpressure = traffic
    seed = cocotb.RANDOM_SEED
    rng = np.random.default_rng(seed)
    tb.log.info("seed %d, idle %s, back-pressure %s", seed, idle, backpressure)
    tb.set_idle_generator(pauses[idle](int(rng.integers(1 << 31))))
    tb.set_backpressure_generator(pauses[backpressure](int(rng.integers(1 << 31))))
    await tb.reset()
    n = FRAMES
    for _ in range(n):
        tb.send_frame(*random_matrix(rng, tb.pivot))
    await tb.finish(n, slack=4.0)
    assert tb.sb.checked == 37 * n
    worst = tb.check_accuracy()
    assert "innovation" in worst, "no innovation covariance was checked"


@cocotb.test()
async def innovation(dut) -> None:
    """Many innovation covariances (the Kalman filter's matrices), unstalled: bit-exact
    and within the scaled-error threshold."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    n = 2 * FRAMES
    for _ in range(n):
        tb.send_frame("innovation", innovation_covariance(rng))
    await tb.finish(n)
    worst = tb.check_accuracy()
    tb.log.info("%d innovation covariances, worst scaled error %.3g", n, worst["innovation"])


def kalman_innovations(max_frames: int) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The 6x6 innovation covariances the float32 navigator inverts on the recorded drive
    (1 Hz GNSS, 20 s outages), with the inverses it got from the model. Captured by
    giving the navigator a recording wrapper of the Gauss-Jordan model as its inverse;
    evenly thinned to `max_frames`, the first update after every outage (the largest P)
    always kept."""
    from ncu import data, nav
    from ncu.linalg import gauss_jordan_inv
    from ncu.paths import repo_root

    drive = repo_root() / "data" / "drive_0708"
    assert (drive / "gnss_1934_sf.pos").is_file(), f"recorded drive not found at {drive}"
    captured: list[tuple[float, np.ndarray, np.ndarray]] = []

    def recording(s, **kwargs):
        x = gauss_jordan_inv(s, **kwargs)
        if np.shape(s) == (6, 6) and kwargs.get("dtype") == np.float32:
            captured.append((len(captured), np.array(s, np.float32), x))
        return x

    ds = data.load(drive)
    outages = nav.outage_series(20.0, span=float(ds.gnss.t[-1] - ds.gnss.t[0]))
    nav.run(
        ds, nav.NavConfig(precision="float32"), outages=outages, gnss_rate=1.0, inverse=recording
    )
    assert len(captured) > 100, f"only {len(captured)} 6x6 inversions captured"
    # the first inversion after a jump in the position variance: an outage just ended
    var = np.array([float(s[0, 0]) for _, s, _ in captured])
    keep = set(np.linspace(0, len(captured) - 1, max_frames).astype(int).tolist())
    keep |= {i for i in range(1, len(var)) if var[i] > 10 * var[i - 1]}
    chosen = [captured[i] for i in sorted(keep)]
    return [s for _, s, _ in chosen], [x for _, _, x in chosen]


@cocotb.test()
async def kalman_replay(dut) -> None:
    """Hardware in the loop, by replay: every innovation covariance the float32 Kalman
    filter inverted on the recorded drive (a sample of them, plus each first update
    after an outage) goes through the core, which must return exactly the inverse the
    filter used - so the navigator with matinv6x6 in the loop computes the same
    solution bit for bit."""
    tb = TB(dut)
    assert tb.pivot == 0, "the navigator uses the core without pivoting (the thesis')"
    mats, used = kalman_innovations(KALMAN_FRAMES)
    await tb.reset()
    for a in mats:
        tb.send_frame("innovation", a)
    await tb.finish(len(mats))
    got = tb.received_frames()
    for k, ((x, status), want) in enumerate(zip(got, used, strict=True)):
        assert status == 0, f"frame {k}: status 0x{status:x}"
        assert np.array_equal(x.view(np.uint32), want.view(np.uint32)), (
            f"frame {k}: the core's inverse differs from the one the filter used"
        )
    # Accuracy: these matrices (metres, m/s, strongly correlated position and velocity)
    # are worse conditioned than the synthetic ones, so the fixed 1e-6 threshold does not
    # apply; the forward-error bound of Gauss-Jordan elimination does (Higham, Accuracy
    # and Stability, ch. 14): on the equilibrated C = D⁻¹ S D⁻¹ (unit diagonal), whose
    # inverse is what scaled_error measures, error <= c_n·u·κ₂(C), taken with c_n = 2n².
    u, n = 2.0**-24, 6
    ratios = []
    for k, (a, (x, _)) in enumerate(zip(mats, got, strict=True)):
        d = 1.0 / np.sqrt(np.diag(a.astype(np.float64)))
        kappa = np.linalg.cond(a.astype(np.float64) * np.outer(d, d))
        err, bound = scaled_error(a, x), 2 * n * n * u * kappa
        assert err <= bound, f"frame {k}: scaled error {err:.3g} > {bound:.3g} (κ {kappa:.3g})"
        ratios.append(err / (u * kappa))
    tb.log.info(
        "%d innovation covariances of the recorded drive replayed, identical to "
        "the filter's inverses; worst scaled error / (u·κ) = %.2f (bound %d)",
        len(mats),
        max(ratios),
        2 * n * n,
    )


@cocotb.test()
async def directed(dut) -> None:
    """Identity, diagonal, permutation, singular, near-singular, NaN / Inf / subnormal
    / huge entries: bit-exact with the model; status bits from first principles."""
    tb = TB(dut)
    await tb.reset()
    cases = directed_matrices()
    for name, a, _ in cases:
        tb.send_frame(name, a)
    await tb.finish(len(cases))
    got = dict(zip([c[0] for c in cases], tb.received_frames(), strict=True))
    for name, _, status in cases:
        if status is not None:
            assert got[name][1] == status, f"{name}: status 0x{got[name][1]:x}"
    eye, diag = cases[0][1], cases[1][1]
    assert np.array_equal(got["identity"][0], eye)
    assert np.array_equal(got["diagonal"][0], np.diag(1 / np.diag(diag)))  # exact
    assert got["zero"][1] & ST_SINGULAR and got["zero"][1] & ST_INVALID
    assert got["singular_row"][1] & ST_SINGULAR
    assert got["singular_col"][1] & ST_SINGULAR
    for name in ("nan", "snan"):
        assert got[name][1] & ST_INVALID, name
        assert np.isnan(got[name][0]).any(), name
    assert got["huge"][1] & ST_OVERFLOW
    assert got["near_singular"][1] & ST_SINGULAR == 0
    last_row = got["signed_zeros"][0][5].view(np.uint32)
    assert list(last_row) == [0x80000000] * 5 + [0xBF800000], "the sign of zero was lost"
    if tb.pivot:
        x = got["permutation"][0]
        assert got["permutation"][1] == 0
        perm = {c[0]: c[1] for c in cases}["permutation"]
        assert np.array_equal(x, np.linalg.inv(perm).astype(np.float32))
        assert relative_error(cases[2][1], got["integers"][0]) < 1e-6
    else:
        assert got["permutation"][1] & ST_SINGULAR  # zero diagonal, no pivoting


@cocotb.test()
async def truncated(dut) -> None:
    """Control words in mid-frame discard the partial frame (at every position), stray
    words outside a frame count once per run, the count is in the next status and is
    cleared by it, and it saturates at 255."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    frames_sent = 0
    # a partial frame of every length 1..35 (MATINV_CUTS: some of them), unstalled (so
    # the restart hits every input position and the state of the work started for it at
    # a known time), each followed by a good frame: one discard each
    starts = 0

    async def count_starts() -> None:
        nonlocal starts
        while True:
            await RisingEdge(dut.u_kernel.kill)
            starts += 1

    counter = cocotb.start_soon(count_starts())
    for cut in CUTS:
        tb.source.send_nowait(frame_words(general(rng, dominant=True))[:cut])
        tb.send_frame("general_dd", general(rng, dominant=True), discards=1)
        frames_sent += 1
    await tb.finish(frames_sent, slack=2.0)
    counter.cancel()
    if harness.param("C_FRAME_BUFFERS") == 2:
        # the first partial frame meets an idle kernel and starts (a one-word one: its
        # start and the good frame's are one pulse); every later one is discarded in
        # the input buffer while the kernel computes the frame before it (test_matinv)
        assert starts == len(CUTS) + (CUTS[0] != 1), f"{starts} frame starts"
    # the same under random input idle, at random positions
    tb.new_scoreboard()
    tb.sink.clear()
    tb.set_idle_generator(pauses["random30"](int(rng.integers(1 << 31))))
    frames_sent = 0
    for cut in rng.integers(1, 36, size=max(FRAMES // 2, 1)):
        tb.source.send_nowait(frame_words(general(rng, dominant=True))[:cut])
        tb.send_frame("general_dd", general(rng, dominant=True), discards=1)
        frames_sent += 1
    # stray words (no frame start) and two truncated frames: three discards
    tb.source.send_nowait([(int(rng.integers(1 << 32)), 0) for _ in range(5)])
    for cut in (3, 30):
        tb.source.send_nowait(frame_words(innovation_covariance(rng))[:cut])
    tb.send_frame("innovation", innovation_covariance(rng), discards=3)
    tb.send_frame("innovation", innovation_covariance(rng), discards=0)  # count cleared
    frames_sent += 2
    await tb.finish(frames_sent, slack=3.0)
    # 300 one-word frames: the count saturates
    tb.new_scoreboard()
    tb.sink.clear()
    tb.source.send_nowait([(0x3F800000, 1)] * 300)
    tb.send_frame("identity", np.eye(6, dtype=np.float32), discards=300)
    await tb.finish(2, slack=3.0)
    assert tb.received_frames()[0][1] == 0xFF00


@cocotb.test()
@cocotb.parametrize(phase=["input", "compute", "queued", "output"])
async def reset_midframe(dut, phase: str) -> None:
    """Reset while a frame is being read, computed or sent, or (queued) while one
    computes and the next one has been read behind it (two frame buffers; one buffer:
    it waits in the link): nothing of them comes out afterwards, and the next frames
    are correct with no discards counted."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    tb.sink.enabled = phase != "output"  # a full output link stalls the kernel
    a = innovation_covariance(rng)
    tb.source.send_nowait(frame_words(a))
    if phase == "queued":
        tb.source.send_nowait(frame_words(innovation_covariance(rng)))
        # 72 words read unstalled take 72 clocks, far less than one frame's compute
        await ClockCycles(dut.clk, 80)
        assert tb.sink.count == 0
        if harness.param("C_FRAME_BUFFERS") == 2:
            assert tb.source.idle() and int(dut.k_s_exists.value) == 0, "not read"
    elif phase == "input":
        await ClockCycles(dut.clk, int(rng.integers(3, 30)))
        assert not tb.source.idle()
    elif phase == "compute":
        await tb.within(tb.source.wait_idle(), FRAME_BOUND)
        await ClockCycles(dut.clk, int(rng.integers(5, 40)))
        assert tb.sink.count == 0
    else:
        await tb.within(tb.source.wait_idle(), FRAME_BOUND)
        for _ in range(FRAME_BOUND):  # until the output link is full
            if int(dut.k_m_full.value):
                break
            await RisingEdge(dut.clk)
        assert int(dut.k_m_full.value)
    await tb.reset()
    tb.sink.enabled = True
    for _ in range(3):
        tb.send_frame("innovation", innovation_covariance(rng))
    await tb.finish(3)
    tb.check_accuracy()


@cocotb.test()
async def overlap(dut) -> None:
    """Back-to-back frames (docs/design.md §4.1, C_FRAME_BUFFERS): unstalled, and under
    random input idle and output back-pressure, bit-exact with the model; the period
    between frame starts is the same with and without them (with two buffers: the
    input and the output are hidden, they take less than a frame's compute here), and
    against one frame's cycles as _check_period says."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    buffers = harness.param("C_FRAME_BUFFERS")
    await tb.reset()
    one = await _frame_cycles(tb, innovation_covariance(rng))
    period, free = await _periods(tb, rng, 6)
    _check_period(one, period)
    assert len(free) == 1, f"unstalled frame starts {sorted(free)} apart: not periodic"
    tb.set_idle_generator(pauses["random30"](int(rng.integers(1 << 31))))
    tb.set_backpressure_generator(pauses["every4"](int(rng.integers(1 << 31))))
    stalled_period, starts = await _periods(tb, rng, 6)
    tb.log.info(
        "%s; %.1f clocks per frame unstalled; under idle / back-pressure: %.1f clocks per "
        "status word, frame starts %s clocks apart",
        one,
        period,
        stalled_period,
        sorted(starts),
    )
    if buffers == 2:
        # the computation never waits for the input or the output
        assert starts == free, f"frame starts {sorted(starts)} apart, unstalled {free}"
        assert abs(stalled_period - period) < 1.0
    else:
        assert min(starts) >= min(free) and max(starts) > min(free), "idle / back-pressure"


@cocotb.test()
async def overlap_restart(dut) -> None:
    """A truncated frame arriving while the previous frame computes (two buffers: it is
    read into the input buffer behind it) does not disturb that frame (its status
    counts no discard) and is counted in the next frame's status; the same order of
    words gives the same output with one buffer."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    for cut in (1, 20, 35):
        tb.new_scoreboard()
        tb.sink.clear()
        tb.send_frame("general_dd", general(rng, dominant=True))
        tb.source.send_nowait(frame_words(general(rng, dominant=True))[:cut])
        tb.send_frame("general_dd", general(rng, dominant=True), discards=1)
        if harness.param("C_FRAME_BUFFERS") == 2:
            await tb.within(tb.source.wait_idle(), FRAME_BOUND)
            await ClockCycles(dut.clk, 80)
            # every word is in the kernel and the first frame is still computing
            assert int(dut.k_s_exists.value) == 0 and tb.sink.count == 0
        await tb.finish(2)
        assert [st for _, st in tb.received_frames()] == [0, 0x100]


def _check_period(one: dict[str, int], period: float) -> None:
    """The back-to-back period against one frame's cycles: one buffer, the latency + 1
    (the next frame is read after the status word); two, the next frame is taken the
    clock the last row op has been issued and starts two clocks later (the input
    buffer's read and its register), and it issues once the results are written, so the
    period is compute + 2, at most compute + 2 + drain."""
    if harness.param("C_FRAME_BUFFERS") == 1:
        assert period == one["cycles"] + 1, f"frame period {period}, latency {one}"
    else:
        low = one["compute_cycles"] + 2
        assert low <= period <= low + one["drain_cycles"], f"frame period {period}: {one}"


async def _period(tb: TB, rng: np.random.Generator, n: int) -> float:
    """Queue n innovation covariances at once; the mean clocks between status words
    (bit-exact against the model, checked by the scoreboard)."""
    period, _ = await _periods(tb, rng, n)
    return period


async def _periods(tb: TB, rng: np.random.Generator, n: int) -> tuple[float, set[int]]:
    """As _period, and the set of clocks between the kernel's frame starts."""
    dut = tb.dut
    starts: list[int] = []

    async def probe() -> None:
        while True:
            await RisingEdge(dut.clk)
            await ReadOnly()
            if int(dut.u_kernel.kill.value):
                starts.append(int(get_sim_time(unit="ns") // PERIOD_NS))

    task = cocotb.start_soon(probe())
    tb.new_scoreboard()
    tb.sink.clear()
    for _ in range(n):
        tb.send_frame("innovation", innovation_covariance(rng))
    await tb.finish(n)
    task.cancel()
    status = [w.time_ns for w in tb.sink.received if w.control]
    assert len(status) == n and len(starts) == n
    return (status[-1] - status[0]) / PERIOD_NS / (n - 1), set(np.diff(starts).tolist())


async def _frame_cycles(tb: TB, a: np.ndarray) -> dict[str, int]:
    """Send one frame unstalled into an idle kernel; exact cycle counts from the
    kernel-side handshakes (edges at which FSL_S_Read / FSL_M_Write were high)."""
    dut = tb.dut
    reads: list[int] = []
    writes: list[int] = []
    starts: list[int] = []  # the kernel's frame start (kill)
    issued: list[int] = []  # clocks at which every row op of the frame has been issued
    written: list[int] = []  # ... and every result written back (the last step's rows)
    k = dut.u_kernel
    buffers = harness.param("C_FRAME_BUFFERS")

    def all_written() -> bool:
        if buffers == 2:
            return int(k.g_handoff.u_handoff.fin_q.value) == 0x3F
        return int(k.u_seq.rows_q.value) == 0o777777  # every row at 7: step 5 written

    async def probe() -> None:
        while len(writes) < 37:
            await RisingEdge(dut.clk)
            await ReadOnly()
            t = int(get_sim_time(unit="ns") // PERIOD_NS)
            if int(dut.k_s_read.value):
                reads.append(t)
            if int(dut.k_m_write.value) and not int(dut.k_m_full.value):
                writes.append(t)
            if int(dut.u_kernel.kill.value):
                starts.append(t)
            if starts and not issued and int(k.step.value) == 6:
                issued.append(t)
            if issued and not written and all_written():
                written.append(t)

    task = cocotb.start_soon(probe())
    tb.send_frame("latency", a)
    await tb.within(task, FRAME_BOUND)
    await tb.finish(1)
    assert len(reads) == 36 and len(starts) == 1 and len(issued) == 1 and len(written) == 1
    return {
        "cycles": writes[-1] - reads[0],
        # frame start -> every row op issued: with two frame buffers the next frame
        # is taken then (back to back the period is this + 2, _check_period)
        "compute_cycles": issued[0] - starts[0],
        # every row op issued -> every result written: with two buffers the next frame
        # issues nothing meanwhile (a short divider can make it wait for them)
        "drain_cycles": written[0] - issued[0],
        "input_cycles": reads[-1] - reads[0] + 1,
        "first_out_after_last_in": writes[0] - reads[-1],
        "output_cycles": writes[-1] - writes[0] + 1,
    }


@cocotb.test()
async def latency(dut) -> None:
    """Unstalled latency of one frame (first input word read -> status word written),
    and the period of back-to-back frames; recorded for `make latency`."""
    tb = TB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    await ClockCycles(dut.clk, 5)
    one = await _frame_cycles(tb, innovation_covariance(rng))
    again = await _frame_cycles(tb, general(rng, dominant=True))
    assert again["cycles"] == one["cycles"], "latency depends on the data"
    tb.log.info("%s", one)
    assert one["input_cycles"] == 36, "input stalled although nothing else was running"
    assert one["output_cycles"] == 37, "output not one word per clock"
    # throughput: 8 frames queued at once
    period = await _period(tb, rng, 8)
    _check_period(one, period)
    cfg = {
        k: harness.param(k)
        for k in (
            "C_PIVOT",
            "C_LANES",
            "C_MUL_LATENCY",
            "C_ADD_LATENCY",
            "C_RECIP",
            "C_DIV_RADIX_BITS",
            "C_DIV_LATENCY",
            "C_READ_REG",
            "C_OPERAND_REG",
            "C_FRAME_BUFFERS",
        )
    }
    product_first = harness.param("C_PRODUCT_FIRST", 0)
    # the memory style changes no cycle, but each study configuration keeps its own figure
    # (the LUT-RAM one would otherwise overwrite the default's)
    mem_style = harness.param("C_MEM_STYLE", 1)
    tb.log.info(
        "%s: %d cycles (first word in -> status out), %.1f cycles per frame back to back",
        cfg,
        one["cycles"],
        period,
    )
    from ncu.studies import figures

    name = "matinv6x6_" + "_".join(f"{k.removeprefix('C_').lower()}{v}" for k, v in cfg.items())
    name += "_product_first1" * product_first
    name += f"_mem_style{mem_style}" * (mem_style != 1)
    figures.record(
        name,
        {
            "core": "matinv6x6",
            **cfg,
            "C_PRODUCT_FIRST": product_first,
            "C_MEM_STYLE": mem_style,
            **one,
            "frame_period": round(period, 1),
            "speedup_vs_bram_microblaze": round(11021 / one["cycles"], 1),
        },
    )
    if cfg["C_PIVOT"] == 0 and cfg["C_LANES"] >= 2:
        # the goal of 250 cycles was set at multiply 4, add 5, reciprocal 16 clocks; each
        # of the six steps' chains (reciprocal -> scale -> elim -> next pivot) holds the
        # reciprocal once and the multiplier twice and the adder once, so the goal grows
        # by what they add
        extra = (
            cfg["C_DIV_LATENCY"] - 16 + 2 * (cfg["C_MUL_LATENCY"] - 4) + cfg["C_ADD_LATENCY"] - 5
        )
        goal = 250 + 6 * max(extra, 0)
        assert one["cycles"] <= goal, f"{one['cycles']} cycles: goal is at most {goal}"


# ============================================================================ reciprocal
RECIP_VECTORS = int(os.environ.get("MATINV_RECIP_VECTORS", "40000"))


def recip_directed() -> np.ndarray:
    """Special values; every exponent with boundary fractions; the subnormals around
    2^-128 and 2^-127 (overflow threshold, shift by 1 or 2); x near 2^126 .. 2^128
    (subnormal results, rounding into the normal range); significands next to 1 and 2."""
    fr = np.array(
        [
            0,
            1,
            2,
            3,
            0x155555,
            0x1FFFFF,
            0x200000,
            0x200001,
            0x2AAAAA,
            0x3FFFFF,
            0x400000,
            0x400001,
            0x555555,
            0x7FFFFE,
            0x7FFFFF,
        ],
        dtype=np.uint32,
    )
    e = np.arange(256, dtype=np.uint32)
    grid = ((e[:, None] << np.uint32(23)) | fr[None, :]).ravel()
    edges = [
        np.arange(0x1FFF00, 0x200100),
        np.arange(0x3FFF00, 0x400100),
        np.arange(0x7FFF00, 0x800000),
    ]
    near = [
        ((np.uint32(x) << np.uint32(23)) | np.arange(0, 0x200, dtype=np.uint32))
        for x in (252, 253, 254)
    ]
    near += [
        ((np.uint32(x) << np.uint32(23)) | np.arange(0x7FFE00, 0x800000, dtype=np.uint32))
        for x in (252, 253, 254)
    ]
    mags = np.concatenate([grid, *[a.astype(np.uint32) for a in edges], *near])
    v = np.concatenate([special_values(), mags, mags | np.uint32(0x80000000)])
    return v.astype(np.uint32)


def recip_random(rng: np.random.Generator, n: int) -> np.ndarray:
    """Uniform bit patterns, and random fractions at the exponents where the paths
    change (subnormal inputs and results, overflow)."""
    u = rng.integers(0, 1 << 32, n, dtype=np.uint64).astype(np.uint32)
    e = rng.choice(
        np.array([0, 1, 2, 125, 126, 127, 128, 129, 251, 252, 253, 254], dtype=np.uint32), n
    )
    f = rng.integers(0, 1 << 23, n, dtype=np.uint64).astype(np.uint32)
    t = (u & np.uint32(0x80000000)) | (e << np.uint32(23)) | f
    return np.where(rng.random(n) < 0.5, u, t).astype(np.uint32)


class RecipTB(BulkBench):
    def __init__(self, dut) -> None:
        assert len(dut.ext_x) == 32 and len(dut.out_result) == 32 and len(dut.out_flags) == 5
        dut.ext_x.value = 0
        super().__init__(
            dut,
            latency=harness.param("C_LATENCY"),
            rate=-(-27 // harness.param("C_RADIX_BITS")) + 1,  # clocks per op
            period_ns=PERIOD_NS,
        )


def check_reciprocals(log, x: np.ndarray, res: np.ndarray, flg: np.ndarray) -> None:
    """Bits against NumPy float32 1/x (a NaN must be the canonical 0x7FC00000), flags
    against SoftFloat f32_div(1, x) (tininess after rounding)."""
    one = np.full(len(x), fp32.ONE, np.uint32)
    ref = fp32.numpy_op("div", one, x)
    ref = np.where(fp32.is_nan(ref), np.uint32(fp32.QNAN), ref)
    sf_res, sf_flg = fp32.softfloat_op("div", one, x)
    sf_res = np.where(fp32.is_nan(sf_res), np.uint32(fp32.QNAN), sf_res)
    assert np.array_equal(ref, sf_res), "NumPy and SoftFloat disagree"
    bad = np.flatnonzero((res != ref) | (flg != sf_flg))
    for i in bad[:20]:
        log.error(
            "1/0x%08x: got 0x%08x %s, expected 0x%08x %s",
            x[i],
            res[i],
            fp32.flag_text(int(flg[i])),
            ref[i],
            fp32.flag_text(int(sf_flg[i])),
        )
    assert len(bad) == 0, f"{len(bad)} of {len(x)} reciprocals wrong"
    classes = {
        "overflow": int(np.sum(flg & fp32.FLAG_OVERFLOW > 0)),
        "underflow": int(np.sum(flg & fp32.FLAG_UNDERFLOW > 0)),
        "exact": int(np.sum(flg == 0)),
        "inexact": int(np.sum(flg & 1 > 0)),
    }
    log.info("%d reciprocals checked: %s", len(x), classes)
    assert min(classes.values()) > 0, f"an outcome class was not exercised: {classes}"


@cocotb.test()
async def recip_vectors(dut) -> None:
    """fp32_recip: directed and random operands (MATINV_RECIP_VECTORS), bit-exact
    with NumPy 1/x and SoftFloat's flags, each result at exactly C_LATENCY clocks."""
    tb = RecipTB(dut)
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    x = np.concatenate([recip_directed(), recip_random(rng, RECIP_VECTORS)])
    res, flg = await tb.bulk([(x, 8)])
    check_reciprocals(dut._log, x, res, flg)


@cocotb.test()
async def recip_stream(dut) -> None:
    """Clock by clock: operands offered continuously (also while busy: in_ready = 0 must
    keep them out), accepted every IT + 1 clocks, each result sampled exactly C_LATENCY
    clocks after its accepting edge; a reset in the middle of an operation: no result
    for it."""
    tb = RecipTB(dut)
    d = dut
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    await tb.reset()
    ops = recip_random(rng, 40).tolist()
    accepted: list[int] = []  # accepting edges
    results: list[tuple[int, int]] = []  # (sampling edge, result)

    def edge() -> int:
        return int(get_sim_time(unit="ns") // PERIOD_NS)

    async def monitor() -> None:
        while True:
            await RisingEdge(d.clk)
            await ReadOnly()
            if int(d.out_valid.value):
                results.append((edge() + 1, int(d.out_result.value)))

    mon = cocotb.start_soon(monitor())
    for v in ops:
        await FallingEdge(d.clk)
        d.ext_x.value = v
        d.ext_valid.value = 1
        for _ in range(2 * tb.rate):  # offered until taken
            if int(d.in_ready.value):  # mid-clock: taken at the next edge
                await RisingEdge(d.clk)
                accepted.append(edge())
                break
            await FallingEdge(d.clk)
    await FallingEdge(d.clk)
    d.ext_valid.value = 0
    await ClockCycles(d.clk, tb.latency + 4)
    assert len(accepted) == len(ops), "an operand was never accepted"
    gaps = {b - a for a, b in zip(accepted, accepted[1:], strict=False)}
    assert gaps == {tb.rate}, f"accepted at intervals {gaps}, expected {tb.rate}"
    assert len(results) == len(ops), f"{len(results)} results for {len(ops)} operations"
    lat = {t_out - t_in for t_in, (t_out, _) in zip(accepted, results, strict=True)}
    assert lat == {tb.latency}, f"results after {lat} clocks, expected {tb.latency}"
    one = np.full(len(ops), fp32.ONE, np.uint32)
    ref = fp32.numpy_op("div", one, np.array(ops, np.uint32))
    ref = np.where(fp32.is_nan(ref), np.uint32(fp32.QNAN), ref)
    assert [r for _, r in results] == ref.tolist()
    # reset in the middle of an operation: its result never comes
    results.clear()
    await FallingEdge(d.clk)
    d.ext_x.value = fp32.ONE
    d.ext_valid.value = 1
    await FallingEdge(d.clk)
    d.ext_valid.value = 0
    await ClockCycles(d.clk, tb.latency // 2)
    await tb.reset()
    await ClockCycles(d.clk, 2 * tb.latency)
    assert not results, "a result came for an operation issued before the reset"
    assert int(d.in_ready.value) == 1
    mon.kill()


# ============================================================================ pytest

CONFIGS = [{"C_PIVOT": p, "C_LANES": n} for p in (0, 1) for n in (1, 2, 3, 6)] + [
    {"C_PIVOT": 0, "C_LANES": 6, "C_PRODUCT_FIRST": 1}  # the model's product_first
]
# back to back: the default, pivoting with 2 lanes, one frame buffer (the frames / truncated
# / reset tests of CONFIGS run with two; one buffer runs them in LATENCY_VARIANTS)
OVERLAP_CONFIGS = [
    {"C_PIVOT": 0, "C_LANES": 1},
    {"C_PIVOT": 1, "C_LANES": 2},
    {"C_PIVOT": 0, "C_LANES": 6, "C_FRAME_BUFFERS": 1},
]
# other arithmetic: the shortest and longest fp pipelines, and the general fp32_div.
# (Not the matrix in LUT RAM, C_MEM_STYLE = 2: ram_sdp's C_MEM_STYLE only chooses a
# synthesis attribute, so the simulated RTL is CONFIGS' own; its latency is measured.)
LATENCY_VARIANTS = [
    {
        "C_PIVOT": 0,
        "C_LANES": 6,
        "C_MUL_LATENCY": 1,
        "C_ADD_LATENCY": 1,
        "C_DIV_RADIX_BITS": 4,
        "C_DIV_LATENCY": 9,
    },
    {
        "C_PIVOT": 1,
        "C_LANES": 1,
        "C_MUL_LATENCY": 1,
        "C_ADD_LATENCY": 1,
        "C_DIV_RADIX_BITS": 4,
        "C_DIV_LATENCY": 9,
        "C_FRAME_BUFFERS": 1,
    },
    {
        "C_PIVOT": 1,
        "C_LANES": 2,
        "C_MUL_LATENCY": 5,
        "C_ADD_LATENCY": 6,
        "C_DIV_RADIX_BITS": 1,
        "C_DIV_LATENCY": 29,
    },
    {"C_PIVOT": 0, "C_LANES": 1, "C_RECIP": 0, "C_FRAME_BUFFERS": 1},
    {"C_PIVOT": 1, "C_LANES": 3, "C_RECIP": 0, "C_DIV_RADIX_BITS": 4, "C_DIV_LATENCY": 10},
    # without the read and operand registers (the unpipelined schedule)
    {"C_PIVOT": 1, "C_LANES": 2, "C_READ_REG": 0, "C_OPERAND_REG": 0},
    {"C_PIVOT": 0, "C_LANES": 6, "C_READ_REG": 1, "C_OPERAND_REG": 0},
    # product first with 2 lanes (the pivot row in LUT RAM by group) and the shortest
    # units (the reciprocal due before the divider takes the pivot)
    {
        "C_PIVOT": 0,
        "C_LANES": 2,
        "C_MUL_LATENCY": 1,
        "C_ADD_LATENCY": 1,
        "C_DIV_RADIX_BITS": 4,
        "C_DIV_LATENCY": 9,
        "C_PRODUCT_FIRST": 1,
    },
]


def _id(cfg: dict) -> str:
    return "-".join(
        f"{k.removeprefix('C_').lower().replace('_latency', '')}{v}" for k, v in cfg.items()
    )


def _run(cfg: dict, tests: list[str], env: dict[str, str] | None = None) -> Path:
    return _run_tb(
        "matinv6x6", "sim", {**FP_DEFAULT, **STAGES_DEFAULT, **BUFFERS_DEFAULT, **cfg}, tests, env
    )


def _run_tb(
    core: str, target: str, params: dict, tests: list[str], env: dict[str, str] | None = None
) -> Path:
    return harness.run(
        core=core,
        target=target,
        module="test_matinv",
        parameters=params,
        testcase=tests,
        extra_env=env,
    )


#: truncated's cut positions where the full sweep adds nothing (see test_matinv): both
#: ends, the first words of a row, mid-frame
SOME_CUTS = "1,2,6,7,18,34,35"


@pytest.mark.parametrize("cfg", CONFIGS, ids=_id)
def test_matinv(cfg: dict) -> None:
    """What make sim leaves out here, and why it is covered elsewhere:

    - `innovation` (2 x MATINV_FRAMES innovation covariances) runs without pivoting,
      the Kalman filter's mode (kalman_replay); with pivoting, the innovation
      covariances among `frames`' matrices (under every traffic pattern, asserted
      present) are checked the same way (bit-exact, C_PIVOT 1's scaled-error bound).
    - `truncated`'s unstalled sweep of every cut position 1..35 runs in full with one
      lane (either pivot mode); with more lanes it takes SOME_CUTS. With two frame
      buffers a partial frame behind a good one lands in the input buffer while the
      kernel computes that frame (a frame computes for longer than 72 words take to
      arrive), so the restart at each position exercises matinv_frame_rx's buffer,
      whose RTL and state do not depend on C_PIVOT or C_LANES; only the first cut
      after the reset meets an idle kernel (kept). One buffer (the words straight into
      the kernel) sweeps every position: test_matinv_overlap.
    """
    tests = ["frames", "directed", "truncated", "reset_midframe"]
    if cfg["C_PIVOT"] == 0:
        tests.insert(1, "innovation")
    env = (
        {"MATINV_CUTS": SOME_CUTS}
        if cfg["C_LANES"] > 1 and "MATINV_CUTS" not in os.environ
        else None
    )
    _run(cfg, tests, env)


@pytest.mark.parametrize("cfg", OVERLAP_CONFIGS, ids=_id)
def test_matinv_overlap(cfg: dict) -> None:
    """Back-to-back frames with and without the second frame buffer."""
    one_buffer = cfg.get("C_FRAME_BUFFERS") == 1
    _run(cfg, ["overlap", "overlap_restart"] + (["truncated", "reset_midframe"] * one_buffer))


def test_matinv_kalman_replay() -> None:
    """The navigator's own matrices (recorded drive) through the 2-lane core."""
    _run({"C_PIVOT": 0, "C_LANES": 2}, ["kalman_replay"])


@pytest.mark.parametrize("cfg", LATENCY_VARIANTS, ids=_id)
def test_matinv_fp_latencies(cfg: dict) -> None:
    _run(cfg, ["frames", "directed"])


@pytest.mark.parametrize(
    "radix,extra", [(1, 2), (2, 2), (4, 2), (1, 3), (2, 3), (4, 3)], ids=lambda v: str(v)
)
def test_matinv_recip(radix: int, extra: int) -> None:
    """fp32_recip at C_LATENCY = iterations + 2 and + 3 (a register inside its rounding).
    The random vectors: MATINV_RECIP_VECTORS in matinv6x6's configuration (radix 2,
    + 3), a quarter of them in the others (each operation takes 8 to 28 clocks; the
    directed set, every exponent and the edges of every path, runs in all)."""
    latency = -(-27 // radix) + extra
    env = None
    if (radix, extra) != (2, 3) and "MATINV_RECIP_VECTORS" not in os.environ:
        env = {"MATINV_RECIP_VECTORS": str(RECIP_VECTORS // 4)}
    _run_tb(
        "fp",
        "sim_recip",
        {"C_RADIX_BITS": radix, "C_LATENCY": latency},
        ["recip_vectors", "recip_stream"],
        env,
    )


@pytest.mark.latency
@pytest.mark.parametrize(
    "cfg", [c for _, c, _ in STUDY_CONFIGS], ids=[_id(c) for _, c, _ in STUDY_CONFIGS]
)
def test_matinv_latency(cfg: dict) -> None:
    """Every configuration of the study (sw/ncu/studies/cores/matinv.py)."""
    _run(cfg, ["latency"])
