"""Wavelet de-noising of IMU channels (thesis §2.11, §3.4.5): the float64 reference and the
bit-true fixed-point model of `hdl/dwt_db5_pipeline.v` (docs/design.md §4.2).

A window of N samples is decomposed to J levels with the Daubechies-5 filter bank
(thesis eq. 2.48-2.51, PyWavelets' `db5`, half-sample symmetric extension = pywt mode
'symmetric'), the detail coefficients cD_j of each level are thresholded with

    sigma_j = median(|cD_j|) / 0.6745,   T_j = sigma_j * sqrt(2 ln(N / 2^j))   (eq. 2.54-2.55)

(soft: sign(y) max(|y| - T, 0); hard: y if |y| > T else 0; cA_J is never thresholded;
the median of an even count is the mean of the two middle values) and the window is
reconstructed (eq. 2.52). Where N <= 2^j the logarithm is not positive: T_j = 0 there.

Fixed point (the RTL's arithmetic, mirrored exactly by `denoise_fixed`), for a sample
width D = `data_width` (8..24 bits):

- words: W = D + 11 bits two's complement with F = 6 fraction bits (unit: one input
  LSB), i.e. D + 5 integer bits: 32x the input range. Worst case (`worst_case_gains`,
  J <= 5, N = 10..1024): analysis |cA_j|, |cD_j| <= 10.05 x full scale (at N = 123;
  8.30 for N = 75; row sums of |equivalent filter| including the boundary folding; per
  level sum|h| = 2.0009, so the naive bound would be 2.0009^5 = 32.07) and every
  reconstruction in any threshold mode <= 19.9 x full scale (16.8 for N = 75; each
  thresholded coefficient anywhere between 0 and its unthresholded value, bounded
  independently). So no word can overflow for any input; only the final D-bit output
  can saturate (reconstruction overshoot), which sets status bit 16.
- filters: h_q = round(h * 2^17) (18-bit signed, round half away from zero), g_q[k] =
  (-1)^(k+1) h_q[9-k] (the quadrature mirror of h_q, as pywt derives dec_hi).
- one filter output = exact integer sum of 10 products, rounded half up to F fraction
  bits: (acc + 2^16) >> 17 (arithmetic shift). The final reconstruction rounds the same
  sum once, to an integer: (acc + 2^22) >> 23, then saturates to D bits.
- median: on |cD| truncated to 2 fraction bits (m = |v| >> 4; truncation is monotone,
  so this is the exact order statistic of the truncated magnitudes). med2 = m[(L-1)//2]
  + m[L//2] (the sorted middle pair; twice the middle value for odd L), exact, 3 fraction
  bits.
- threshold: K_j = floor(sqrt(2 ln(N/2^j)) / 0.6745 * 2^14 + 0.5) (0 where N <= 2^j), the
  RTL computes the same constant at elaboration; T_j = (med2 * K_j + 2^10) >> 11 (F
  fraction bits), clamped to 2^(W-1) - 1 (no coefficient reaches that, so the clamp
  never changes a result).
- mode 3 words: a coefficient v rounded half up to C = `coef_frac` fraction bits,
  (v + 2^(F-C-1)) >> (F-C) (v itself when C = F), sign-extended to 32 bits. Default C:
  min(6, 27 - D) (all fraction bits that fit a 32-bit word with D + 5 integer bits).
- input words are 32-bit signed; a value outside the D-bit range is saturated and sets
  status bit 16.

Status word (control=1) after each frame: bits[15:8] channel tag, bit 16 saturation,
bit 17 bad header (levels 0 or above C_MAX_LEVELS, reserved header bits 3, 7:6 set; no
data words), bit 18 truncated frame (a control word arrived before C_WINDOW samples: the
partial frame is dropped, the control word starts a new frame; no data words).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
import pywt
from numpy.typing import NDArray

#: integer sample words of one frame: a list or an integer array
Samples = Sequence[int] | NDArray[np.integer[Any]]

WAVELET = "db5"
FILTER_LEN = 10
#: mode names of the float / fixed functions and their header codes (docs/design.md §4.2)
MODES = {"soft": 0, "hard": 1, "none": 2, "coefficients": 3}
STATUS_SATURATION = 1 << 16
STATUS_BAD_HEADER = 1 << 17
STATUS_TRUNCATED = 1 << 18

FILTER_FRAC = 17  # fraction bits of the quantized filter taps (18-bit signed)
WORD_FRAC = 6  # F: fraction bits of the internal words
GROWTH_BITS = 5  # integer bits above the sample width (32x full scale)
MEDIAN_FRAC = 2  # fraction bits kept of |cD| for the median
K_FRAC = 14  # fraction bits of the threshold factors K_j
MAX_LEVELS = 5  # the deepest decomposition the word lengths are proven for


# ============================================================================ float64
def level_lengths(n: int, levels: int) -> list[int]:
    """[L_1, ..., L_J]: coefficients per level, L_j = floor((L_{j-1} + 9) / 2), L_0 = n
    (pywt.dwt_coeff_len for db5, mode 'symmetric')."""
    out, length = [], n
    for _ in range(levels):
        length = (length + FILTER_LEN - 1) // 2
        out.append(length)
    return out


def threshold_factor(n: int, j: int) -> float:
    """sqrt(2 ln(N/2^j)) / 0.6745, the factor from median(|cD_j|) to T_j (eq. 2.54-2.55);
    0 where N <= 2^j."""
    ratio = n / 2.0**j
    return math.sqrt(2.0 * math.log(ratio)) / 0.6745 if ratio > 1.0 else 0.0


def _threshold(d: np.ndarray, t: float, mode: str) -> np.ndarray:
    if mode == "soft":
        return np.sign(d) * np.maximum(np.abs(d) - t, 0.0)
    if mode == "hard":
        return np.where(np.abs(d) > t, d, 0.0)
    if mode == "none":
        return d
    raise ValueError(f"mode {mode!r}: use 'soft', 'hard' or 'none'")


def coefficients_reference(x: npt.ArrayLike, levels: int) -> list[NDArray[np.float64]]:
    """pywt.wavedec(x, 'db5', mode='symmetric', level=levels): [cA_J, cD_J, ..., cD_1]."""
    with warnings.catch_warnings():  # short windows: "all coefficients have boundary effects"
        warnings.simplefilter("ignore", UserWarning)
        return pywt.wavedec(
            np.asarray(x, dtype=np.float64), WAVELET, mode="symmetric", level=levels
        )


def thresholds_reference(coeffs: list[np.ndarray], n: int) -> list[float]:
    """[T_J, ..., T_1] for the detail arrays of `coeffs` (wavedec order), window length n."""
    levels = len(coeffs) - 1
    return [
        float(np.median(np.abs(d))) * threshold_factor(n, levels - i)
        for i, d in enumerate(coeffs[1:])
    ]


def denoise_reference(x: npt.ArrayLike, levels: int, mode: str = "soft") -> NDArray[np.float64]:
    """float64 de-noise of one window: pywt.wavedec(x, 'db5', mode='symmetric',
    level=levels), threshold cD_j (thesis eq. 2.54-2.55, docs/design.md §4.2), waverec, [:N].
    mode: 'soft' | 'hard' | 'none' (decompose + reconstruct)."""
    if mode not in ("soft", "hard", "none"):
        raise ValueError(f"mode {mode!r}: use 'soft', 'hard' or 'none'")
    x = np.asarray(x, dtype=np.float64)
    n = len(x)
    coeffs = coefficients_reference(x, levels)
    if mode != "none":
        ts = thresholds_reference(coeffs, n)
        coeffs = [coeffs[0]] + [_threshold(d, t, mode) for d, t in zip(coeffs[1:], ts, strict=True)]
    return pywt.waverec(coeffs, WAVELET, mode="symmetric")[:n]


# ============================================================================ fixed point
@dataclass(frozen=True)
class FixedFormat:
    """Word lengths of the core for one sample width (see the module docstring)."""

    data_width: int  # D
    coef_frac: int  # C: fraction bits of the mode-3 output words

    @property
    def frac(self) -> int:  # F
        return WORD_FRAC

    @property
    def word(self) -> int:  # W
        return self.data_width + GROWTH_BITS + WORD_FRAC

    @property
    def median_bits(self) -> int:  # B: bits of the truncated magnitudes
        return self.data_width + GROWTH_BITS - 1 + MEDIAN_FRAC

    @property
    def sample_min(self) -> int:
        return -(1 << (self.data_width - 1))

    @property
    def sample_max(self) -> int:
        return (1 << (self.data_width - 1)) - 1


def default_coef_frac(data_width: int) -> int:
    """The default C_COEF_FRAC: min(6, 27 - D)."""
    return min(WORD_FRAC, 32 - data_width - GROWTH_BITS)


def fixed_format(data_width: int = 16, coef_frac: int | None = None) -> FixedFormat:
    if not 8 <= data_width <= 24:
        raise ValueError(f"data_width {data_width}: supported 8..24")
    c = default_coef_frac(data_width) if coef_frac is None else coef_frac
    if not 0 <= c <= default_coef_frac(data_width):
        raise ValueError(f"coef_frac {c}: 0..{default_coef_frac(data_width)} for D={data_width}")
    return FixedFormat(data_width, c)


def quantized_filters() -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(h_q, g_q): db5 dec_lo rounded to 17 fraction bits (half away from zero) and its
    quadrature mirror g_q[k] = (-1)^(k+1) h_q[9-k] (int64)."""
    h = np.asarray(pywt.Wavelet(WAVELET).dec_lo)
    hq = (np.sign(h) * np.floor(np.abs(h) * 2**FILTER_FRAC + 0.5)).astype(np.int64)
    gq = np.array(
        [(-1) ** (k + 1) * hq[FILTER_LEN - 1 - k] for k in range(FILTER_LEN)], dtype=np.int64
    )
    return hq, gq


def threshold_constant(n: int, j: int) -> int:
    """K_j = floor(sqrt(2 ln(N/2^j)) / 0.6745 * 2^14 + 0.5): the RTL's localparam."""
    return int(math.floor(threshold_factor(n, j) * 2**K_FRAC + 0.5))


def _symmetric_index(m: np.ndarray, n: int) -> np.ndarray:
    """Half-sample symmetric extension: x[-1-k] = x[k], x[n+k] = x[n-1-k] (one fold)."""
    m = np.where(m < 0, -1 - m, m)
    return np.where(m >= n, 2 * n - 1 - m, m)


def _check_word(v: np.ndarray, fmt: FixedFormat, what: str) -> np.ndarray:
    """The RTL's W-bit words cannot hold more: the word-length proof says this never
    fires; if it did, the RTL would wrap where this model raises."""
    limit = 1 << (fmt.word - 1)
    if np.any((v < -limit) | (v >= limit)):
        raise OverflowError(f"{what} exceeds the {fmt.word}-bit internal word")
    return v


def _round_shift(acc: np.ndarray, shift: int) -> np.ndarray:
    """Round half up and arithmetic shift: (acc + 2^(shift-1)) >> shift."""
    return (acc + (1 << (shift - 1))) >> shift


def analysis_fixed(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One analysis level on internal words: (cA, cD), each (acc + 2^16) >> 17 of
    acc = sum_k f_q[k] v_ext[2o+1-k]."""
    n = len(v)
    lout = (n + FILTER_LEN - 1) // 2
    hq, gq = quantized_filters()
    idx = _symmetric_index(2 * np.arange(lout)[:, None] + 1 - np.arange(FILTER_LEN)[None, :], n)
    window = v[idx]  # window[o, k] = v_ext[2o+1-k]
    return (_round_shift(window @ hq, FILTER_FRAC), _round_shift(window @ gq, FILTER_FRAC))


def synthesis_acc(a: np.ndarray, d: np.ndarray, out_len: int) -> np.ndarray:
    """The exact integer sums of one reconstruction level, before rounding:
    acc[n] = sum_i a[i] h_q[2i+1-n] + d[i] g_q[2i+1-n], n < out_len (<= 2 len(a) - 8)."""
    hq, gq = quantized_filters()
    nn = np.arange(out_len)[:, None]
    ii = np.arange(len(a))[None, :]
    k = 2 * ii + 1 - nn
    ok = (k >= 0) & (k < FILTER_LEN)
    kk = np.clip(k, 0, FILTER_LEN - 1)
    sh = np.where(ok, hq[kk], 0)
    sg = np.where(ok, gq[kk], 0)
    return sh @ a + sg @ d


def median2_fixed(d: np.ndarray) -> int:
    """Twice the median of |d| truncated to 2 fraction bits (3 fraction bits, exact)."""
    m = np.sort(np.abs(d) >> (WORD_FRAC - MEDIAN_FRAC))
    count = len(m)
    return int(m[(count - 1) // 2] + m[count // 2])


def threshold_word(med2: int, k: int, fmt: FixedFormat) -> int:
    """T_j on F fraction bits: (med2 K_j + 2^10) >> 11, clamped to 2^(W-1) - 1."""
    shift = MEDIAN_FRAC + 1 + K_FRAC - WORD_FRAC
    return min((med2 * k + (1 << (shift - 1))) >> shift, (1 << (fmt.word - 1)) - 1)


def threshold_fixed(d: np.ndarray, t: int, mode: str) -> np.ndarray:
    """Soft / hard thresholding of integer words (exact)."""
    mag = np.abs(d)
    if mode == "soft":
        return np.where(mag > t, d - np.sign(d) * t, 0)
    if mode == "hard":
        return np.where(mag > t, d, 0)
    return d


def frame_header(levels: int, mode: str | int, tag: int = 0) -> int:
    """The header word (control=1) of one frame: bits[2:0] levels, [5:4] mode, [15:8] tag."""
    code = MODES[mode] if isinstance(mode, str) else int(mode)
    return (levels & 0x7) | ((code & 0x3) << 4) | ((tag & 0xFF) << 8)


def _check_frame(levels: int, mode: str, max_levels: int) -> bool:
    if mode not in MODES:
        raise ValueError(f"mode {mode!r}: one of {sorted(MODES)}")
    return 1 <= levels <= max_levels


def denoise_fixed(
    samples: Samples,
    levels: int,
    mode: str = "soft",
    *,
    data_width: int = 16,
    window: int | None = None,
    coef_frac: int | None = None,
    tag: int = 0,
    max_levels: int = MAX_LEVELS,
) -> tuple[NDArray[np.int64], int]:
    """Bit-true model of dwt_db5_pipeline for one frame: integer samples in, integer
    samples out (or coefficients for mode 'coefficients'), and the status word.

    samples: the C_WINDOW input words as signed integers (values outside the D-bit range
    are saturated, status bit 16). window: C_WINDOW (default len(samples)), which sets
    the thresholds' N. Mode 'coefficients' returns the 32-bit words in pywt.wavedec
    order [cA_J, cD_J, ..., cD_1] concatenated, on `coef_frac` fraction bits. Levels
    outside 1..max_levels: no data words and status bit 17 (bad header), as the core.
    """
    fmt = fixed_format(data_width, coef_frac)
    x = np.asarray(samples, dtype=np.int64)
    n = len(x) if window is None else window
    if len(x) != n:
        raise ValueError(f"{len(x)} samples for a window of {n}")
    if n < FILTER_LEN:
        raise ValueError(f"window {n}: at least {FILTER_LEN} samples")
    status = (tag & 0xFF) << 8
    if not _check_frame(levels, mode, max_levels):
        return np.zeros(0, dtype=np.int64), status | STATUS_BAD_HEADER
    if np.any((x < fmt.sample_min) | (x > fmt.sample_max)):
        status |= STATUS_SATURATION
    v = np.clip(x, fmt.sample_min, fmt.sample_max) << fmt.frac

    approx, details = v, []
    for j in range(1, levels + 1):
        approx, d = analysis_fixed(approx)
        _check_word(approx, fmt, f"cA_{j}")
        details.append(_check_word(d, fmt, f"cD_{j}"))  # details[j-1] = cD_j
    if mode == "coefficients":
        drop = fmt.frac - fmt.coef_frac
        words = np.concatenate([approx] + details[::-1])
        return (_round_shift(words, drop) if drop else words), status

    lengths = [n] + level_lengths(n, levels)
    r = approx
    for j in range(levels, 0, -1):
        d = details[j - 1]
        if mode != "none":
            t = threshold_word(median2_fixed(d), threshold_constant(n, j), fmt)
            d = threshold_fixed(d, t, mode)
        acc = synthesis_acc(r, d, lengths[j - 1])
        if j > 1:
            r = _check_word(_round_shift(acc, FILTER_FRAC), fmt, f"r_{j - 1}")
        else:
            y = _round_shift(acc, FILTER_FRAC + fmt.frac)
            if np.any((y < fmt.sample_min) | (y > fmt.sample_max)):
                status |= STATUS_SATURATION
            r = np.clip(y, fmt.sample_min, fmt.sample_max)
    return r, status


def decode_header(word: int, max_levels: int = MAX_LEVELS) -> tuple[int, str, int, bool]:
    """(levels, mode, tag, bad) of a header word as the core reads it: bad when levels
    is 0 or above max_levels or a reserved bit of the level / mode fields (3, 7:6) is
    set; bits 31:16 are ignored."""
    levels = word & 0x7
    mode = {v: k for k, v in MODES.items()}[(word >> 4) & 0x3]
    bad = levels == 0 or levels > max_levels or bool(word & 0x08) or bool(word & 0xC0)
    return levels, mode, (word >> 8) & 0xFF, bad


def core_frame(
    header: int,
    samples: Samples,
    *,
    data_width: int = 16,
    window: int | None = None,
    coef_frac: int | None = None,
    max_levels: int = MAX_LEVELS,
) -> list[tuple[int, int]]:
    """The (data, control) words dwt_db5_pipeline sends for one complete frame: the
    32-bit output words (control 0) and the status word (control 1)."""
    levels, mode, tag, bad = decode_header(header, max_levels)
    n = len(samples) if window is None else window
    if bad:
        return [((tag << 8) | STATUS_BAD_HEADER, 1)]
    out, status = denoise_fixed(
        samples,
        levels,
        mode,
        data_width=data_width,
        window=n,
        coef_frac=coef_frac,
        tag=tag,
        max_levels=max_levels,
    )
    return [(int(v) & 0xFFFFFFFF, 0) for v in out] + [(status, 1)]


def split_coefficients(words: np.ndarray, n: int, levels: int) -> list[np.ndarray]:
    """Mode-3 words (one frame) -> [cA_J, cD_J, ..., cD_1] like pywt.wavedec."""
    sizes = level_lengths(n, levels)
    sizes = [sizes[-1]] + sizes[::-1]
    return np.split(np.asarray(words), np.cumsum(sizes)[:-1])


# ============================================================================ channels
def denoise_signal(
    x: npt.ArrayLike,
    levels: int,
    *,
    mode: str = "soft",
    model: str = "float",
    window: int = 75,
    full_scale: float | None = None,
    data_width: int = 16,
) -> NDArray[np.float64]:
    """A whole channel in non-overlapping windows of `window` samples (thesis §3.4.5);
    model 'fixed' scales by full_scale to data_width-bit integers, runs the bit-true
    model and scales back.

    Scaling (model 'fixed'): x_int = clip(round(x * 2^(D-1) / full_scale)) to the D-bit
    range, y = y_int * full_scale / 2^(D-1); full_scale defaults to max |x| of the
    channel. A final partial window of n < `window` samples is extended to a full window
    by half-sample symmetric reflection (repeated if needed, numpy 'symmetric' padding:
    what the transform does at a window edge anyway), de-noised as a full window, and
    its first n samples are kept, so every sample is de-noised the same way and the
    result has the length of x.
    """
    x = np.asarray(x, dtype=np.float64)
    if model not in ("float", "fixed"):
        raise ValueError(f"model {model!r}: 'float' or 'fixed'")
    if x.size == 0:
        return x.copy()
    if model == "fixed":
        fs = float(np.max(np.abs(x))) if full_scale is None else float(full_scale)
        scale = (1 << (data_width - 1)) / fs if fs > 0 else 1.0
        lo, hi = -(1 << (data_width - 1)), (1 << (data_width - 1)) - 1
    out = np.empty_like(x)
    for start in range(0, len(x), window):
        seg = x[start : start + window]
        n = len(seg)
        if n < window:
            seg = np.pad(seg, (0, window - n), mode="symmetric")
        if model == "float":
            y = denoise_reference(seg, levels, mode)
        else:
            xi = np.clip(np.round(seg * scale), lo, hi).astype(np.int64)
            yi, _ = denoise_fixed(xi, levels, mode, data_width=data_width, window=window)
            y = yi / scale
        out[start : start + n] = y[:n]
    return out


# ============================================================================ bounds
def _analysis_matrix(n: int, f: np.ndarray) -> np.ndarray:
    lout = (n + FILTER_LEN - 1) // 2
    m = np.zeros((lout, n))
    idx = _symmetric_index(2 * np.arange(lout)[:, None] + 1 - np.arange(FILTER_LEN)[None, :], n)
    for k in range(FILTER_LEN):
        np.add.at(m, (np.arange(lout), idx[:, k]), f[k])
    return m


def _synthesis_matrix(lin: int, out_len: int, f: np.ndarray) -> np.ndarray:
    k = 2 * np.arange(lin)[None, :] + 1 - np.arange(out_len)[:, None]
    ok = (k >= 0) & (k < FILTER_LEN)
    return np.where(ok, f[np.clip(k, 0, FILTER_LEN - 1)], 0.0)


def worst_case_gains(n: int, levels: int) -> dict[str, float]:
    """Worst-case magnitudes over all inputs |x| <= 1 (float64 filters): 'analysis' the
    largest |cA_j| or |cD_j| (max row sum of |analysis operator|, boundary folding
    included, exact: a sign pattern reaches it), 'synthesis' the largest value of any
    reconstruction r_{j-1} in any threshold mode (each thresholded detail coefficient
    anywhere between 0 and its own bound, independently: an upper bound)."""
    w = pywt.Wavelet(WAVELET)
    h, g = np.asarray(w.dec_lo), np.asarray(w.dec_hi)
    lengths = [n] + level_lengths(n, levels)
    approx = np.eye(n)
    d_bound, ana = [], 0.0
    for j in range(1, levels + 1):
        d = _analysis_matrix(lengths[j - 1], g) @ approx
        approx = _analysis_matrix(lengths[j - 1], h) @ approx
        d_bound.append(np.abs(d).sum(1))
        ana = max(ana, np.abs(d).sum(1).max(), np.abs(approx).sum(1).max())
    a_bound = np.abs(approx).sum(1)
    # r_{j-1} as linear maps of each source coefficient vector (cA_J, cD_J, ..., cD_j)
    maps: list[tuple[np.ndarray, np.ndarray]] = [(np.eye(lengths[levels]), a_bound)]
    syn = 0.0
    for j in range(levels, 0, -1):
        sa = _synthesis_matrix(lengths[j], lengths[j - 1], h)
        sd = _synthesis_matrix(lengths[j], lengths[j - 1], g)
        maps = [(sa @ m, b) for m, b in maps] + [(sd, d_bound[j - 1])]
        syn = max(syn, float(sum(np.abs(m) @ b for m, b in maps).max()))
    return {"analysis": float(ana), "synthesis": syn}


# ============================================================================ error bounds
def _quantized_matrices(n_in: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(H_q, G_q, H, G): analysis matrices for n_in inputs with the quantized taps
    h_q / 2^17 and with the float64 taps."""
    hq, gq = quantized_filters()
    w = pywt.Wavelet(WAVELET)
    h, g = np.asarray(w.dec_lo), np.asarray(w.dec_hi)
    scale = 2.0**-FILTER_FRAC
    return (
        _analysis_matrix(n_in, hq * scale),
        _analysis_matrix(n_in, gq * scale),
        _analysis_matrix(n_in, h),
        _analysis_matrix(n_in, g),
    )


def error_bound(
    x: npt.ArrayLike,
    levels: int,
    mode: str = "soft",
    *,
    data_width: int = 16,
    coef_frac: int | None = None,
    window: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """(reference, bound): the float64 result for the integer window x and a rigorous
    bound on |core - reference| per output word, both in input LSBs (mode
    'coefficients': pywt.wavedec order, the core's words times 2^-C; else the de-noised
    samples, the reference clipped to the D-bit range as the core saturates).

    Derivation (e = |core - exact| per coefficient, propagated as vectors; the core's
    input is x itself, so e = 0 there):
    - analysis: a'_j = H_q a'_(j-1) + rho, |rho| <= 2^-7 (rounding to F = 6 fraction
      bits), so e_A,j <= |H_q| e_A,j-1 + |H_q - H| |a_(j-1)| + 2^-7 (H_q: the quantized
      taps; |H_q - H| |a|: the tap quantization applied to the reference values); the
      same with G for e_D,j;
    - threshold: order statistics move at most as much as the largest input does, so the
      truncated median moves by <= max e_D,j + 1/4; T' = med' K_q + rho (K_q = K_j /
      2^14), dT <= K_q (max e_D,j + 1/4) + med |K_q - K| + 2^-7;
    - soft: sign(y) max(|y| - T, 0) is 1-Lipschitz in y and in T: e <= e_D + dT;
    - hard is discontinuous at |y| = T: where ||y| - T| > e_D + dT both decide alike
      (e = e_D kept, 0 zeroed); otherwise the coefficient is ambiguous and one of the two
      may keep it: e <= |y| + e_D;
    - synthesis: e_(j-1) <= |S_q| e_j + |S_q - S| |r_j| + 2^-7 for the cA and the cD
      parts, the last level rounds once to an integer (+1/2 instead of 2^-7);
    - mode-3 words round once more: + 2^-(C+1) for C < F.
    A 1e-6 LSB allowance covers the float64 rounding of the reference itself.
    """
    fmt = fixed_format(data_width, coef_frac)
    x = np.asarray(x, dtype=np.float64)
    n = len(x) if window is None else window
    lengths = [n] + level_lengths(n, levels)
    rho = 2.0 ** -(WORD_FRAC + 1)
    slack = 1e-6
    approx, e_a = x, np.zeros(n)
    refs_d, errs_d = [], []
    for j in range(1, levels + 1):
        hq, gq, h, g = _quantized_matrices(lengths[j - 1])
        d = g @ approx
        e_d = np.abs(gq) @ e_a + np.abs(gq - g) @ np.abs(approx) + rho
        e_a = np.abs(hq) @ e_a + np.abs(hq - h) @ np.abs(approx) + rho
        approx = h @ approx
        refs_d.append(d)
        errs_d.append(e_d)
    if mode == "coefficients":
        ref = np.concatenate([approx] + refs_d[::-1])
        bound = np.concatenate([e_a] + errs_d[::-1])
        if fmt.coef_frac < fmt.frac:
            bound = bound + 2.0 ** -(fmt.coef_frac + 1)
        return ref, bound + slack
    if mode not in ("soft", "hard", "none"):
        raise ValueError(f"mode {mode!r}")
    hq_taps, gq_taps = quantized_filters()
    w = pywt.Wavelet(WAVELET)
    h_taps, g_taps = np.asarray(w.dec_lo), np.asarray(w.dec_hi)
    scale = 2.0**-FILTER_FRAC
    r, e_r = approx, e_a
    for j in range(levels, 0, -1):
        d, e_d = refs_d[j - 1], errs_d[j - 1]
        if mode != "none":
            med = float(np.median(np.abs(d)))
            k_exact = threshold_factor(n, j)
            k_q = threshold_constant(n, j) * 2.0**-K_FRAC
            t = med * k_exact
            dt = k_q * (float(e_d.max()) + 2.0**-MEDIAN_FRAC) + med * abs(k_q - k_exact) + rho
            if mode == "soft":
                e_d = e_d + dt
                d = _threshold(d, t, "soft")
            else:
                sure = np.abs(np.abs(d) - t) > e_d + dt
                e_d = np.where(sure, np.where(np.abs(d) > t, e_d, 0.0), np.abs(d) + e_d)
                d = _threshold(d, t, "hard")
        out_len = lengths[j - 1]
        sh_q = _synthesis_matrix(lengths[j], out_len, hq_taps * scale)
        sg_q = _synthesis_matrix(lengths[j], out_len, gq_taps * scale)
        sh = _synthesis_matrix(lengths[j], out_len, h_taps)
        sg = _synthesis_matrix(lengths[j], out_len, g_taps)
        e_r = (
            np.abs(sh_q) @ e_r
            + np.abs(sg_q) @ e_d
            + np.abs(sh_q - sh) @ np.abs(r)
            + np.abs(sg_q - sg) @ np.abs(d)
            + (rho if j > 1 else 0.5)
        )
        r = sh @ r + sg @ d
    ref = np.clip(r, fmt.sample_min, fmt.sample_max)
    return ref, e_r + slack
