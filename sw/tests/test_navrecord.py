"""ncu.navrecord: the navigation record of docs/design.md §4.6 (layout, checksum,
stream splitting), and the per-epoch budget's reading of the thesis table (§6)."""

import struct

import pytest

from ncu import navrecord
from ncu.studies import budget

REC = navrecord.NavRecord(
    345600.25,
    0.7853981634,
    -1.2915436465,
    93.5,
    (1.0, -2.5, 0.125),
    (0.01, -0.02, 3.0),
    navrecord.STATUS_GNSS | navrecord.STATUS_ALIGNED,
)


def test_layout() -> None:
    data = navrecord.encode(REC)
    assert len(data) == navrecord.NAV_RECORD_BYTES == 60
    assert data[:4] == b"\xa5\x5a\x01\x34"
    assert struct.unpack(">d", data[4:12])[0] == REC.t
    assert struct.unpack(">f", data[28:32])[0] == 93.5
    assert struct.unpack(">H", data[56:58])[0] == 0x0005
    assert navrecord.decode(data) == navrecord.NavRecord(
        REC.t,
        REC.lat,
        REC.lon,
        93.5,
        (1.0, -2.5, 0.125),
        tuple(float(struct.unpack(">f", struct.pack(">f", x))[0]) for x in REC.rpy),
        5,
    )


def test_fletcher16() -> None:
    # the classic check values of Fletcher-16
    assert navrecord.fletcher16(b"abcde") == 0xC8F0
    assert navrecord.fletcher16(b"abcdef") == 0x2057
    assert navrecord.fletcher16(b"abcdefgh") == 0x0627


@pytest.mark.parametrize("pos", [2, 3, 10, 40, 57, 58, 59])
def test_corruption_detected(pos: int) -> None:
    data = bytearray(navrecord.encode(REC))
    data[pos] ^= 0x10
    with pytest.raises(ValueError):
        navrecord.decode(bytes(data))


def test_split_stream() -> None:
    recs = [
        navrecord.encode(navrecord.NavRecord(float(i), 0.1, 0.2, 3.0, (0, 0, 0), (0, 0, 0)))
        for i in range(3)
    ]
    assert navrecord.split_stream(b"".join(recs)) == recs
    with pytest.raises(ValueError):
        navrecord.split_stream(b"".join(recs)[1:])


def test_thesis_table() -> None:
    t = budget.thesis_cycles()
    assert t == {"inverse": 11021, "kf": 420236, "mech": 9471, "dwt3": 147829, "dwt5": 196361}
