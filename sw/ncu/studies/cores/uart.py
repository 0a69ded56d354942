"""OPB UART with deep FIFOs (hdl/opb_uart_buffered.v): area, measured latencies, and the
TX FIFO depth a 75 Hz navigation record needs at 115200 baud 8N1 (thesis table 3.1).

The navigation record (one per epoch, ncu.navrecord, docs/design.md §4.6) is 60 bytes.
At 75 Hz that is 4,500 bytes/s, 39% of the 11,520 bytes/s an 8N1 line at 115200 baud
carries (153.6 bytes per epoch), so the line keeps up and each record has left the FIFO
long before the next (it takes 60/153.6 = 0.39 of an epoch). The processor never waits
if the whole record fits the TX FIFO at once: depth >= 60, i.e. 64. UART Lite's 16 bytes
make every epoch stall for 60 - 16 - 1 = 43 frame times, 3.73 ms of the 13.3 ms epoch
(186,600 cycles at 50 MHz). An ASCII record of the same fields (ASCII_RECORD) is 112
bytes (73% of the line) and needs 128; the core's default of 256 holds either with
room, and costs the same one RAMB16 as 64 (block RAM from 33 bytes up).
"""

from __future__ import annotations

import math

from ncu.navrecord import NAV_RECORD_BYTES, NAV_RECORD_FORMAT  # noqa: F401 (re-exported)
from ncu.studies.area import AreaConfig

#: an ASCII record of the same fields, at the resolution of the binary one
ASCII_RECORD = ("$NCUNAV,345600.000,0.7853981634,-1.2915436465,12345.678,"
                "-12.345,23.456,-0.123,0.01234,-0.02345,3.14159,00FF*5A\r\n")
ASCII_RECORD_BYTES = len(ASCII_RECORD)

NAV_RATE_HZ = 75.0          # thesis: IMU and navigation output at 75 Hz
BAUD = 115200               # thesis table 3.1: 115200 baud, 8N1, no flow control
FRAME_BITS = 10             # 8N1: start + 8 data + stop
UART_LITE_FIFO = 16


def line_bytes_per_s(baud: float = BAUD, frame_bits: int = FRAME_BITS) -> float:
    """Line limit in bytes/s: one byte per frame of `frame_bits` bit times."""
    return baud / frame_bits


#: 153.6 at 115200 8N1 and 75 Hz
LINE_FRAMES_PER_EPOCH = line_bytes_per_s() / NAV_RATE_HZ


def fifo_depth_for(record_bytes: int, rate_hz: float = NAV_RATE_HZ, baud: float = BAUD,
                   frame_bits: int = FRAME_BITS) -> int:
    """Smallest power-of-two TX FIFO depth (>= 16) into which a record of
    `record_bytes`, written at once every 1/rate_hz, always fits: the bytes of the
    previous record still waiting when the next is written, plus the new record."""
    per_epoch = line_bytes_per_s(baud, frame_bits) / rate_hz
    if record_bytes > per_epoch:
        raise ValueError(f"{record_bytes} bytes per epoch exceed the line's "
                         f"{per_epoch:.1f}: no FIFO depth avoids stalls")
    backlog = 0      # the previous record left within the epoch (record <= per_epoch)
    need = backlog + record_bytes
    return max(UART_LITE_FIFO, 1 << math.ceil(math.log2(need)))


def stall_per_epoch_s(record_bytes: int, fifo_depth: int, baud: float = BAUD,
                      frame_bits: int = FRAME_BITS) -> float:
    """Time the processor busy-waits per epoch writing a record into an empty FIFO of
    `fifo_depth` (the transmitter takes the first byte at once): the bytes beyond
    depth + 1 wait one frame time each."""
    waiting = max(0, record_bytes - fifo_depth - 1)
    return waiting * frame_bits / baud


AREA = [
    AreaConfig(f"opb_uart_buffered fifo {d}", "opb_uart_buffered",
               {"C_TX_FIFO_DEPTH": d, "C_RX_FIFO_DEPTH": d},
               note="50 MHz, 115200 8N1; UART Lite v1.00b: 51 slices (thesis table 4.3)")
    for d in (16, 256, 4096)
]

LATENCY = {
    "title": "OPB UART (opb_uart_buffered), exact cycle counts from simulation",
    "match": {"core": "opb_uart_buffered"},
    "columns": [("figure", "figure"), ("config", "config"), ("value", "value"),
                ("unit", "unit"), ("UART Lite", "uart_lite")],
    "reference": "UART Lite (opb_uartlite v1.00b): ack 3 cycles after select, 16-byte "
                 "FIFOs, 27-clock 16x divider at 50 MHz / 115200 (+0.47%); line limit at "
                 "115200 8N1: 11,520 bytes/s",
}
