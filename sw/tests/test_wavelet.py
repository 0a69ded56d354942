"""ncu.wavelet: the float64 reference against PyWavelets, the bit-true model's arithmetic
rules and word lengths, its agreement with float64 within the derived bound, frames and
channels. (The model against the RTL, word for word: sim/test_dwt.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest
import pywt

from ncu import wavelet as wv

RNG_SEED = 20240604


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(RNG_SEED)


def full_scale_window(rng, n: int, d: int) -> np.ndarray:
    return rng.integers(-(1 << (d - 1)), 1 << (d - 1), n)


def signal_window(rng, n: int, d: int, amp: float = 0.4) -> np.ndarray:
    t = np.arange(n)
    a = amp * (1 << (d - 1))
    x = a * np.sin(2 * np.pi * rng.uniform(0.005, 0.05) * t) + 0.1 * a * rng.standard_normal(n)
    return np.clip(np.round(x), -(1 << (d - 1)), (1 << (d - 1)) - 1).astype(np.int64)


# ============================================================================ structure
def test_quantized_filters() -> None:
    w = pywt.Wavelet("db5")
    hq, gq = wv.quantized_filters()
    assert hq.dtype == np.int64 and len(hq) == 10
    assert np.all(np.abs(hq / 2**17 - w.dec_lo) <= 2**-18)
    assert np.all(np.abs(gq / 2**17 - w.dec_hi) <= 2**-18)
    assert np.all(np.abs(hq) < 2**17), "taps must fit an 18-bit signed MULT18X18 input"
    assert list(gq) == [(-1) ** (k + 1) * hq[9 - k] for k in range(10)]


@pytest.mark.parametrize("levels", [1, 2, 3, 4, 5])
def test_level_lengths(levels: int) -> None:
    for n in range(10, 300):
        lengths = wv.level_lengths(n, levels)
        expect, m = [], n
        for _ in range(levels):
            m = pywt.dwt_coeff_len(m, 10, "symmetric")
            expect.append(m)
        assert lengths == expect
    assert wv.level_lengths(75, 5) == [42, 25, 17, 13, 11]


@pytest.mark.parametrize("n", [10, 11, 12, 17, 31, 64, 75, 100, 257])
def test_filter_bank_matches_pywt(n: int, rng) -> None:
    """The model's analysis (symmetric extension, alignment) and synthesis (output
    length, the [:L] trim of waverec) reproduce pywt exactly with float64 taps."""
    w = pywt.Wavelet("db5")
    h, g = np.asarray(w.dec_lo), np.asarray(w.dec_hi)
    x = rng.standard_normal(n)
    for levels in range(1, 6):
        coeffs = wv.coefficients_reference(x, levels)
        lengths = [n] + wv.level_lengths(n, levels)
        a, details = x, []
        for j in range(1, levels + 1):
            details.append(wv._analysis_matrix(lengths[j - 1], g) @ a)
            a = wv._analysis_matrix(lengths[j - 1], h) @ a
        np.testing.assert_allclose(a, coeffs[0], atol=1e-12)
        for d, ref in zip(details[::-1], coeffs[1:], strict=True):
            np.testing.assert_allclose(d, ref, atol=1e-12)
        r = a
        for j in range(levels, 0, -1):
            r = (
                wv._synthesis_matrix(lengths[j], lengths[j - 1], h) @ r
                + wv._synthesis_matrix(lengths[j], lengths[j - 1], g) @ details[j - 1]
            )
        np.testing.assert_allclose(r, pywt.waverec(coeffs, "db5", mode="symmetric")[:n], atol=1e-12)
        np.testing.assert_allclose(r, x, atol=1e-9)  # perfect reconstruction


def test_reference_threshold_rule(rng) -> None:
    x = rng.standard_normal(75)
    for levels in (3, 5):
        coeffs = wv.coefficients_reference(x, levels)
        ts = wv.thresholds_reference(coeffs, 75)
        for i, (d, t) in enumerate(zip(coeffs[1:], ts, strict=True)):
            j = levels - i
            assert t == pytest.approx(
                np.median(np.abs(d)) / 0.6745 * math.sqrt(2 * math.log(75 / 2**j))
            )
        soft = [coeffs[0]] + [
            pywt.threshold(d, t, "soft") for d, t in zip(coeffs[1:], ts, strict=True)
        ]
        np.testing.assert_allclose(
            wv.denoise_reference(x, levels, "soft"),
            pywt.waverec(soft, "db5", mode="symmetric")[:75],
            atol=1e-12,
        )
        np.testing.assert_allclose(wv.denoise_reference(x, levels, "none"), x, atol=1e-9)
    # hard keeps |y| > T only; soft and hard give 0 at |y| == T
    d = np.array([-2.0, -1.0, 0.5, 1.0, 3.0])
    assert list(wv._threshold(d, 1.0, "hard")) == [-2.0, 0.0, 0.0, 0.0, 3.0]
    assert list(wv._threshold(d, 1.0, "soft")) == [-1.0, 0.0, 0.0, 0.0, 2.0]
    assert wv.threshold_factor(32, 5) == 0.0 and wv.threshold_factor(10, 4) == 0.0
    with pytest.raises(ValueError):
        wv.denoise_reference(x, 3, "coefficients")


# ============================================================================ fixed point
def test_word_lengths_hold() -> None:
    """The proof behind W = D + 11: worst cases below 16x (analysis, coefficients) and 32x
    (any reconstruction) full scale, for 1..5 levels and windows of 10 to 512 samples
    (the largest analysis gain for N <= 1024 is at N = 123)."""
    for n in (10, 11, 16, 33, 75, 100, 123, 150, 256, 512):
        for levels in range(1, 6):
            gains = wv.worst_case_gains(n, levels)
            assert gains["analysis"] < 16 and gains["synthesis"] < 32, (n, levels, gains)
    assert wv.worst_case_gains(123, 5)["analysis"] == pytest.approx(10.048, abs=1e-3)
    gains = wv.worst_case_gains(75, 5)
    assert 8.0 < gains["analysis"] < 8.5 and 16.0 < gains["synthesis"] < 17.5


@pytest.mark.parametrize("d", [16, 24])
def test_worst_case_inputs_do_not_overflow(d: int) -> None:
    """Inputs at +-full scale with the sign pattern of every row of the deepest
    analysis operators (each reaches its row's worst case): no internal word overflows
    (the model raises OverflowError where the RTL would wrap) in any mode."""
    n, levels = 75, 5
    w = pywt.Wavelet("db5")
    h, g = np.asarray(w.dec_lo), np.asarray(w.dec_hi)
    lengths = [n] + wv.level_lengths(n, levels)
    a = np.eye(n)
    for j in range(1, levels + 1):
        det = wv._analysis_matrix(lengths[j - 1], g) @ a
        a = wv._analysis_matrix(lengths[j - 1], h) @ a
    fmt = wv.fixed_format(d)
    for row in np.vstack([a, det]):
        x = np.where(row >= 0, fmt.sample_max, fmt.sample_min)
        for mode in wv.MODES:
            wv.denoise_fixed(x, levels, mode, data_width=d)


def test_overflow_check_fires() -> None:
    fmt = wv.fixed_format(16)
    with pytest.raises(OverflowError):
        wv._check_word(np.array([1 << (fmt.word - 1)]), fmt, "test")
    wv._check_word(np.array([(1 << (fmt.word - 1)) - 1, -(1 << (fmt.word - 1))]), fmt, "ok")


def test_rounding_rules() -> None:
    # half up at 17 bits: 2^16 -> 1, 2^16 - 1 -> 0, -2^16 -> 0, -2^16 - 1 -> -1
    acc = np.array([1 << 16, (1 << 16) - 1, -(1 << 16), -(1 << 16) - 1], dtype=np.int64)
    assert list(wv._round_shift(acc, 17)) == [1, 0, 0, -1]
    # median: magnitudes truncated to 2 fraction bits (>> 4 of 6), mean of the middle pair
    d = np.array([-70, 5, 33, -16, 47, 15], dtype=np.int64)  # |d| >> 4 = 4, 0, 2, 1, 2, 0
    assert wv.median2_fixed(d) == 1 + 2
    assert wv.median2_fixed(d[:5]) == 2 * 2
    fmt = wv.fixed_format(16)
    k = wv.threshold_constant(75, 1)
    assert k == math.floor(math.sqrt(2 * math.log(37.5)) / 0.6745 * 2**14 + 0.5) == 65398
    assert wv.threshold_word(3, k, fmt) == (3 * k + 1024) >> 11
    assert wv.threshold_word(1 << 40, k, fmt) == (1 << (fmt.word - 1)) - 1  # clamped
    assert wv.threshold_constant(16, 4) == 0 == wv.threshold_constant(16, 5)
    for n in (10, 75, 1024):
        for j in range(1, 6):
            assert 0 <= wv.threshold_constant(n, j) < 2**17


def test_threshold_fixed() -> None:
    d = np.array([-9, -4, -3, 0, 3, 4, 9], dtype=np.int64)
    assert list(wv.threshold_fixed(d, 4, "soft")) == [-5, 0, 0, 0, 0, 0, 5]
    assert list(wv.threshold_fixed(d, 4, "hard")) == [-9, 0, 0, 0, 0, 0, 9]
    assert list(wv.threshold_fixed(d, 4, "none")) == list(d)


@pytest.mark.parametrize("d", [16, 24])
@pytest.mark.parametrize("mode", ["soft", "hard", "none", "coefficients"])
def test_fixed_within_bound_of_float64(d: int, mode: str, rng) -> None:
    """Every output word within ncu.wavelet.error_bound of float64, for full-scale,
    signal and small windows at every level count; the bound is not vacuous (the
    worst error reaches a good part of it in the coefficient and hard modes, where the
    bound is tight)."""
    fmt = wv.fixed_format(d)
    worst = 0.0
    for levels in range(1, 6):
        for kind in range(6):
            if kind % 3 == 0:
                x = full_scale_window(rng, 75, d)
            elif kind % 3 == 1:
                x = signal_window(rng, 75, d)
            else:
                x = np.round(rng.standard_normal(75) * 4).astype(np.int64)
            y, status = wv.denoise_fixed(x, levels, mode, data_width=d)
            ref, bound = wv.error_bound(x, levels, mode, data_width=d)
            if mode == "coefficients":
                y = y * 2.0**-fmt.coef_frac
                assert status == 0
            assert np.all(np.abs(y - ref) <= bound), (levels, kind)
            worst = max(worst, float(np.max(np.abs(y - ref) / bound)))
    if mode in ("coefficients", "hard"):
        assert worst > 0.5
    if mode == "coefficients":
        _, bound = wv.error_bound(full_scale_window(rng, 75, d), 5, mode, data_width=d)
        assert bound.max() < 4e-4 * 2 ** (d - 1), "coefficients: within 4e-4 of full scale"


@pytest.mark.parametrize("d", [16, 24])
def test_mode_none_rms(d: int, rng) -> None:
    """Mode 2 (decompose + reconstruct) over random full-scale windows: RMS error below
    1e-4 of full scale (D = 16 reconstructs exactly)."""
    sq = []
    for levels in (1, 3, 5):
        for _ in range(20):
            x = full_scale_window(rng, 75, d)
            y, _ = wv.denoise_fixed(x, levels, "none", data_width=d)
            sq.append(np.mean((y - x) ** 2.0))
    rms = math.sqrt(np.mean(sq)) / 2 ** (d - 1)
    assert rms < 1e-4
    if d == 16:
        assert rms == 0.0


def test_coefficient_words(rng) -> None:
    x = full_scale_window(rng, 75, 16)
    for frac in (0, 2, 6):
        words, status = wv.denoise_fixed(x, 5, "coefficients", coef_frac=frac)
        assert len(words) == 11 + 11 + 13 + 17 + 25 + 42 and status == 0
        parts = wv.split_coefficients(words, 75, 5)
        assert [len(p) for p in parts] == [11, 11, 13, 17, 25, 42]
        ref = wv.coefficients_reference(x, 5)
        for p, r in zip(parts, ref, strict=True):
            assert np.max(np.abs(p * 2.0**-frac - r)) < 2.0**-frac + 3
    assert wv.default_coef_frac(16) == 6 and wv.default_coef_frac(24) == 3
    with pytest.raises(ValueError):
        wv.fixed_format(24, 4)  # 24 + 5 + 4 > 32 bits
    with pytest.raises(ValueError):
        wv.fixed_format(25)


def test_saturation_and_bad_headers(rng) -> None:
    x = full_scale_window(rng, 75, 16)
    x[10] = 40000
    _, status = wv.denoise_fixed(x, 3, "none", tag=0x5A)
    assert status == (0x5A << 8) | wv.STATUS_SATURATION
    out, status = wv.denoise_fixed(x, 6, "soft", tag=1)
    assert len(out) == 0 and status == 0x100 | wv.STATUS_BAD_HEADER
    assert wv.decode_header(wv.frame_header(5, "coefficients", 0xAB)) == (
        5,
        "coefficients",
        0xAB,
        False,
    )
    for word in (0x00, 0x06, 0x07, 0x0B, 0x41, 0x81):
        assert wv.decode_header(word)[3], hex(word)
    assert not wv.decode_header(0xFFFF0035)[3]  # bits 31:16 ignored
    assert wv.decode_header(0x03, max_levels=2)[3]
    frame = wv.core_frame(wv.frame_header(2, "hard", 7), x)
    assert len(frame) == 76 and frame[-1] == ((7 << 8) | wv.STATUS_SATURATION, 1)
    assert all(c == 0 and 0 <= v < 2**32 for v, c in frame[:-1])
    assert wv.core_frame(0x0700, x) == [(0x0700 | wv.STATUS_BAD_HEADER, 1)]


def test_output_saturation() -> None:
    """A full-scale square wave, hard threshold: the float64 reconstruction overshoots
    full scale by more than the fixed-point error, so the core must saturate and say so
    (bit 16); a window that stays inside does not set it."""
    t = np.arange(75)
    flagged = 0
    for period in range(3, 30):
        x = np.where((t // period) % 2 == 0, 32767, -32768)
        for levels in (1, 2, 3):
            y, status = wv.denoise_fixed(x, levels, "hard")
            ref = wv.denoise_reference(x, levels, "hard")
            if np.max(np.abs(ref)) > 32768 + 20:
                assert status & wv.STATUS_SATURATION, (period, levels)
                assert y.max() == 32767 or y.min() == -32768
                flagged += 1
            elif np.max(np.abs(ref)) < 32767 - 20:
                assert not status & wv.STATUS_SATURATION
    assert flagged > 0


# ============================================================================ channels
@pytest.mark.parametrize("model", ["float", "fixed"])
def test_denoise_signal(model: str, rng) -> None:
    n = 75 * 4 + 20  # a partial window at the end
    t = np.arange(n) / 75.0
    clean = 2.0 * np.sin(2 * np.pi * 0.5 * t)
    x = clean + 0.2 * rng.standard_normal(n)
    y = wv.denoise_signal(x, 3, model=model, full_scale=4.0)
    assert y.shape == x.shape
    # 3 levels keep 0..4.7 Hz: about 0.4 of the white noise's RMS is left
    assert np.std(y - clean) < 0.6 * np.std(x - clean), "no de-noising happened"
    # the partial window: de-noised as its symmetric extension to a full window
    tail = np.pad(x[300:], (0, 55), mode="symmetric")
    if model == "float":
        np.testing.assert_allclose(y[300:], wv.denoise_reference(tail, 3)[:20])
    else:
        scale = 2**15 / 4.0
        xi = np.clip(np.round(tail * scale), -32768, 32767).astype(np.int64)
        np.testing.assert_allclose(y[300:], wv.denoise_fixed(xi, 3)[0][:20] / scale)
        yf = wv.denoise_signal(x, 3, model="float")
        assert np.max(np.abs(y - yf)) < 0.01, "fixed and float models disagree"
    # full windows are independent of each other
    np.testing.assert_allclose(
        y[75:150], wv.denoise_signal(x[75:150], 3, model=model, full_scale=4.0)
    )
    assert wv.denoise_signal(np.zeros(0), 3, model=model).size == 0
    with pytest.raises(ValueError):
        wv.denoise_signal(x, 3, model="other")
