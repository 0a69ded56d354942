"""The navigation record: one binary message per navigation epoch, sent by the NCU on
its UART (docs/design.md §4.6). Big-endian (as MicroBlaze stores words), 60 bytes:

    offset size field
     0      2   sync 0xA5 0x5A
     2      1   message id (MSG_NAV = 0x01)
     3      1   payload length (52: bytes 4..55)
     4      8   t        time of the epoch, s (float64: GPS time of week, or data time)
    12      8   lat      geodetic latitude, rad (float64: 1e-9 rad ~ 6 mm)
    20      8   lon      longitude, rad (float64)
    28      4   h        ellipsoidal height, m (float32)
    32     12   vE vN vU velocity in the ENU navigation frame, m/s (float32 x 3)
    44     12   roll pitch heading, rad (float32 x 3)
    56      2   status   STATUS_* bits (uint16)
    58      2   Fletcher-16 checksum of bytes 2..57: (sum2 << 8) | sum1, both sums mod 255

A receiver finds a record by the sync bytes, checks the length byte and the checksum
(`decode` raises ValueError on any mismatch) and `split_stream` cuts a byte stream into
records.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass

#: struct layout of the whole record (see the module docstring)
NAV_RECORD_FORMAT = ">2sBBdddf3f3fHH"
NAV_RECORD_BYTES = struct.calcsize(NAV_RECORD_FORMAT)
SYNC = b"\xa5\x5a"
MSG_NAV = 0x01
PAYLOAD_BYTES = NAV_RECORD_BYTES - 8  # t .. status: 52

#: status bits
STATUS_GNSS = 0x0001  # a GNSS update was used since the previous record
STATUS_OUTAGE = 0x0002  # the epoch lies in a GNSS outage
STATUS_ALIGNED = 0x0004  # heading aligned


def fletcher16(data: bytes) -> int:
    """Fletcher-16 of `data`: (sum2 << 8) | sum1 with sum1 = sum of bytes, sum2 = sum
    of the running sum1, both modulo 255."""
    s1 = s2 = 0
    for b in data:
        s1 = (s1 + b) % 255
        s2 = (s2 + s1) % 255
    return (s2 << 8) | s1


@dataclass(frozen=True)
class NavRecord:
    """The fields of one record, at the precision of the wire format."""

    t: float
    lat: float
    lon: float
    h: float
    v: tuple[float, float, float]
    rpy: tuple[float, float, float]
    status: int = 0


def encode(rec: NavRecord) -> bytes:
    """The 60 bytes of `rec`, checksum included."""
    body = struct.pack(
        NAV_RECORD_FORMAT[:-1],
        SYNC,
        MSG_NAV,
        PAYLOAD_BYTES,
        rec.t,
        rec.lat,
        rec.lon,
        rec.h,
        *rec.v,
        *rec.rpy,
        rec.status & 0xFFFF,
    )
    return body + struct.pack(">H", fletcher16(body[2:]))


def decode(data: bytes) -> NavRecord:
    """The record in `data` (exactly NAV_RECORD_BYTES); ValueError if the sync bytes,
    message id, length or checksum are wrong."""
    if len(data) != NAV_RECORD_BYTES:
        raise ValueError(f"a navigation record has {NAV_RECORD_BYTES} bytes, got {len(data)}")
    sync, msg, length, t, lat, lon, h, ve, vn, vu, r, p, y, status, check = struct.unpack(
        NAV_RECORD_FORMAT, data
    )
    if sync != SYNC or msg != MSG_NAV or length != PAYLOAD_BYTES:
        raise ValueError(f"not a navigation record: sync {sync.hex()}, id {msg}, length {length}")
    if check != fletcher16(data[2:-2]):
        raise ValueError(f"checksum 0x{check:04x}, computed 0x{fletcher16(data[2:-2]):04x}")
    return NavRecord(t, lat, lon, h, (ve, vn, vu), (r, p, y), status)


def split_stream(data: bytes) -> list[bytes]:
    """Cut a byte stream of back-to-back records into records (each starting with the
    sync bytes); ValueError where a record does not start where the previous ended."""
    out = []
    for i in range(0, len(data) - len(data) % NAV_RECORD_BYTES, NAV_RECORD_BYTES):
        chunk = data[i : i + NAV_RECORD_BYTES]
        if chunk[:2] != SYNC:
            raise ValueError(f"byte {i}: no sync bytes ({chunk[:2].hex()})")
        out.append(chunk)
    if len(data) % NAV_RECORD_BYTES:
        raise ValueError(f"{len(data) % NAV_RECORD_BYTES} bytes after the last record")
    return out
