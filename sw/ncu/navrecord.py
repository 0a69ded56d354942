"""The navigation record the NCU sends once per epoch over the UART (60 bytes,
big-endian as MicroBlaze; layout in ncu.studies.cores.uart): the reference for the C
packer sw/drivers/nav_record.c."""

from __future__ import annotations

import struct
from dataclasses import dataclass

from ncu.studies.cores.uart import NAV_RECORD_BYTES, NAV_RECORD_FORMAT

SYNC = b"\xa5\x5a"
RECORD_ID = 0x01


@dataclass(frozen=True)
class NavFields:
    """One epoch's output: t GPS time of week (s), lat / lon (rad), h (m), velocity
    east / north / up (m/s), roll / pitch / heading (rad), status bits."""

    t: float
    lat: float
    lon: float
    h: float
    v_enu: tuple[float, float, float]
    rph: tuple[float, float, float]
    status: int


def fletcher16(data: bytes) -> int:
    """Fletcher-16: (sum2 << 8) | sum1, both mod 255."""
    s1 = s2 = 0
    for b in data:
        s1 = (s1 + b) % 255
        s2 = (s2 + s1) % 255
    return (s2 << 8) | s1


def pack(f: NavFields) -> bytes:
    """The 60-byte record of `f` (float32 fields rounded to nearest, as C's cast)."""
    body = struct.pack(
        NAV_RECORD_FORMAT[:-1],
        SYNC,
        RECORD_ID,
        NAV_RECORD_BYTES - 8,
        f.t,
        f.lat,
        f.lon,
        f.h,
        *f.v_enu,
        *f.rph,
        f.status,
    )
    return body + struct.pack(">H", fletcher16(body[2:]))
