"""The C drivers (sw/drivers) against the RTL: each test program (sw/tests/c/) is
built with gcc -std=c99 -Wall -Wextra -Werror -pedantic and linked with a host port
layer that drives the Verilated core (sim/host/, built once per fingerprint by
verilated.py); its output is compared with the NumPy models:

- matinv6x6: Kalman innovation covariances (SPD, mixed position / velocity scales) and
  a singular matrix, inverted by ncu_matinv6x6_invert(), bit-exact with
  ncu.linalg.gauss_jordan_inv_status, status words included;
- dwt_db5_pipeline: de-noising windows (soft, hard, none, coefficients, a bad header)
  through ncu_dwt_denoise(), bit-exact with ncu.wavelet.core_frame;
- axi_uart_buffered: navigation records packed by ncu_nav_record_pack() and sent with
  ncu_uart_write_all(), looped back and read with ncu_uart_recv_byte(): the line and
  the received bytes equal ncu.navrecord.encode, no SLVERR, no frame error.
"""

from __future__ import annotations

import re

import numpy as np
import verilated as v

from ncu import wavelet as wv
from ncu.linalg import gauss_jordan_inv_status, to_words
from ncu.navrecord import NavRecord, encode

C = v.ROOT / "sw" / "tests" / "c"
D = v.DRIVERS


def kalman_spd(rng: np.random.Generator) -> np.ndarray:
    """An innovation covariance H P H^T + R of a loosely coupled GPS/INS filter: SPD,
    positions (m^2) and velocities ((m/s)^2) on different scales, correlated."""
    m = rng.standard_normal((6, 6))
    scales = np.concatenate([rng.uniform(1.0, 30.0, 3), rng.uniform(0.01, 0.3, 3)])
    return ((m @ m.T + 0.5 * np.eye(6)) * np.outer(scales, scales)).astype(np.float32)


def test_matinv6x6_driver() -> None:
    exe = v.build(
        "app_matinv",
        core="matinv6x6",
        host="host_fsl",
        c_sources=[D / "matinv6x6.c", C / "app_matinv.c"],
    )
    rng = np.random.default_rng(14)
    mats = [kalman_spd(rng) for _ in range(8)] + [np.zeros((6, 6), np.float32)]
    stdin = "\n".join(" ".join(f"{w:08x}" for w in to_words(a)) for a in mats) + "\n"
    out, err = v.run(exe, stdin)
    blocks = out.strip().split("status ")
    assert out.strip().endswith(f"ok {len(mats) - 1}"), out[-200:]
    for k, a in enumerate(mats):
        inv, status = gauss_jordan_inv_status(a)
        words = [int(t, 16) for t in blocks[k].split()[-36:]]
        got_status = int(blocks[k + 1].split()[0], 16)
        assert words == to_words(inv), f"matrix {k}: inverse differs from the model"
        assert got_status == status, f"matrix {k}: status {got_status:#x}, model {status:#x}"
        if k < len(mats) - 1:
            ref = np.linalg.inv(a.astype(np.float64))
            x = np.array(words, dtype=np.uint32).view(np.float32).reshape(6, 6)
            assert np.max(np.abs(x - ref)) <= 1e-3 * np.max(np.abs(ref))
    m = re.search(r"(\d+) cycles", err)
    assert m, err
    cycles = int(m.group(1))
    assert 0 < cycles < 50_000


def test_dwt_db5_driver() -> None:
    n, max_levels = 75, 5
    exe = v.build(
        "app_dwt",
        core="dwt_db5_pipeline",
        host="host_fsl",
        c_sources=[D / "dwt_db5.c", C / "app_dwt.c"],
        parameters={"C_WINDOW": n, "C_MAX_LEVELS": max_levels, "C_MACS": 10},
    )
    rng = np.random.default_rng(14)
    fmt = wv.fixed_format(16)
    frames = []
    for k, (levels, mode) in enumerate(
        [(5, "soft"), (3, "hard"), (4, "none"), (5, "coefficients"), (0, "soft"), (4, "soft")]
    ):
        t = np.arange(n)
        x = 0.4 * fmt.sample_max * np.sin(2 * np.pi * rng.uniform(0.005, 0.05) * t)
        x += 0.05 * fmt.sample_max * rng.standard_normal(n)
        x = np.clip(np.round(x), fmt.sample_min, fmt.sample_max).astype(np.int64)
        frames.append((levels, mode, 0x20 + k, x))
    lines = [f"{n} {max_levels}"] + [
        f"{lv} {wv.MODES[md]} {tag} " + " ".join(str(int(s)) for s in x)
        for lv, md, tag, x in frames
    ]
    out, _ = v.run(exe, "\n".join(lines) + "\n")
    rows = out.strip().split("\n")
    assert len(rows) == 2 * len(frames), out[-300:]
    for k, (levels, mode, tag, x) in enumerate(frames):
        header = wv.frame_header(levels, mode, tag)
        model = wv.core_frame(header, x, data_width=16, window=n, max_levels=max_levels)
        exp_words = [d - (1 << 32) if d & 0x80000000 else d for d, _ in model[:-1]]
        got_words = [int(s) for s in rows[2 * k].split()]
        assert got_words == exp_words, f"frame {k} ({levels}, {mode}) differs from the model"
        m = re.match(r"status ([0-9a-f]+) ok (\d) expected (\d+)", rows[2 * k + 1])
        assert m, rows[2 * k + 1]
        assert int(m.group(1), 16) == model[-1][0]
        assert int(m.group(2)) == int(levels != 0)
        if levels != 0:
            assert int(m.group(3)) == len(exp_words)  # ncu_dwt_output_words


def test_uart_driver() -> None:
    params = {
        "C_S_AXI_ACLK_FREQ_HZ": 50_000_000,
        "C_BAUDRATE": 781_250,
        "C_TX_FIFO_DEPTH": 64,
        "C_RX_FIFO_DEPTH": 64,
    }
    exe = v.build(
        "app_uart",
        core="axi_uart_buffered",
        host="host_axil",
        c_sources=[D / "uart_buffered.c", D / "nav_record.c", C / "app_uart.c"],
        parameters=params,
    )
    records = [
        NavRecord(
            t=345600.0 + k / 75,
            lat=0.7853981634 + 1e-7 * k,
            lon=-1.2915436465 - 2e-7 * k,
            h=12345.678 + 0.1 * k,
            v=(-12.345, 23.456 + k, -0.123),
            rpy=(0.01234, -0.02345, 3.14159),
            status=0x00FF ^ k,
        )
        for k in range(3)
    ]
    stdin = "".join(
        " ".join(float(x).hex() for x in (r.t, r.lat, r.lon, r.h, *r.v, *r.rpy))
        + f" {r.status:x}\n"
        for r in records
    )
    out, err = v.run(exe, stdin, "+bit_clocks=64")
    expected = [encode(r) for r in records]
    got_rx = [bytes.fromhex(line[3:]) for line in out.splitlines() if line.startswith("rx ")]
    assert got_rx == expected, "looped-back bytes differ from ncu.navrecord.encode"
    m = re.search(r"line:(.*)", err)
    assert m, err
    line = bytes.fromhex(m.group(1))
    assert line == b"".join(expected), "bytes on the TX line differ from the records"
    assert re.search(r" 0 SLVERR, 0 frame errors", err), err
    info = re.search(r"info ([0-9a-f]+) tx_depth (\d+) rx_depth (\d+)", out)
    assert info and int(info.group(1), 16) == 0x0100_0866
    assert info.group(2) == info.group(3) == "64"
    # the whole record went into the FIFO at once: all but the byte in the shifter
    assert out.count("tx_occ_after_write 59") == len(records)
    end = re.search(r"rx_occ (\d+) stat ([0-9a-f]+) line ([0-9a-f]+) rx_thr ([0-9a-f]+)", out)
    assert end and end.group(1) == "0" and int(end.group(4), 16) == 60
    assert int(end.group(2), 16) & 0xE1 == 0  # no RX data, no sticky errors


def test_microblaze_port_compiles(tmp_path) -> None:
    """sw/drivers/port/ncu_port_microblaze.c compiles as C99 (-Wall -Wextra -Werror
    -pedantic) against stand-ins of the BSP headers with the BSP's macro signatures
    (sw/tests/c/fake_bsp): a compile check only, no MicroBlaze toolchain here."""
    import subprocess

    subprocess.run(
        [
            "gcc",
            *v.C_FLAGS,
            f"-I{C / 'fake_bsp'}",
            "-c",
            str(D / "port" / "ncu_port_microblaze.c"),
            "-o",
            str(tmp_path / "mb.o"),
        ],
        check=True,
    )
