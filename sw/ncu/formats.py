"""File formats of navigation data beyond the generic CSV (docs/design.md §5): GNSS input
from RTKLIB solution files (`.pos`, llh with or without velocities) and from NMEA 0183
(GGA positions with RMC or VTG velocities, GST standard deviations when present),
RTKLIB time-tag files (IMU tick -> GPST), and track output as KML and GPX.

Readers return `GnssData` with t in seconds since the GPS epoch (GPST); the dataset
loader (`ncu.data.load`) moves every time to GPS seconds of week. Bad input raises
`DataError` naming the file and the line.
"""

from __future__ import annotations

import datetime as _dt
import math
import struct
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from ncu.records import Q_DGPS, Q_FIX, Q_FLOAT, Q_SINGLE, DataError, GnssData

GPS_EPOCH = _dt.datetime(1980, 1, 6, tzinfo=_dt.UTC)
UNIX_TO_GPS = (GPS_EPOCH - _dt.datetime(1970, 1, 1, tzinfo=_dt.UTC)).total_seconds()
WEEK = 604800.0
KNOT = 1852.0 / 3600.0  # [m/s]


def check_time(path: Path, lines: np.ndarray, t: np.ndarray) -> None:
    """Strictly increasing times, else a DataError naming the line."""
    bad = np.nonzero(np.diff(t) <= 0)[0]
    if len(bad):
        i = int(bad[0]) + 1
        raise DataError(
            path,
            f"time is not increasing (t = {float(t[i])} after {float(t[i - 1])})",
            int(lines[i]),
        )


# -- RTKLIB -------------------------------------------------------------------------------


def _gpst_seconds(stamp: str) -> float:
    """'YYYY/MM/DD HH:MM:SS.sss' (GPST) -> seconds since the GPS epoch."""
    d = _dt.datetime.strptime(stamp, "%Y/%m/%d %H:%M:%S.%f").replace(tzinfo=_dt.UTC)
    return (d - GPS_EPOCH).total_seconds()


def read_rtklib_pos(path: Path | str) -> GnssData:
    """An RTKLIB llh solution (GPST time stamps): lat/lon/height, Q, ns, sdn/sde/sdu and
    cross terms, age, ratio, and optionally vn/ve/vu with their sds. Returns GnssData
    (t since the GPS epoch; velocity NaN when the file has none)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(path, "file not found")
    rows, lines = [], []
    with path.open() as fh:
        for lineno, line in enumerate(fh, start=1):
            if line.startswith("%") or not line.strip():
                continue
            parts = line.split()
            if len(parts) not in (15, 16) and len(parts) < 21:
                raise DataError(
                    path,
                    f"{len(parts)} fields, expected an RTKLIB llh solution "
                    "(15 fields, or 21 and more with velocities)",
                    lineno,
                )
            try:
                t = _gpst_seconds(parts[0] + " " + parts[1])
                vals = [float(x) for x in parts[2:21]]
            except ValueError as err:
                raise DataError(path, f"cannot parse: {err}", lineno) from None
            if any(math.isnan(x) for x in vals[:3]):
                raise DataError(path, "NaN position", lineno)
            if abs(vals[0]) > 90.0:
                raise DataError(path, f"latitude {vals[0]} deg out of range", lineno)
            vals += [math.nan] * (19 - len(vals))
            rows.append([t, *vals])
            lines.append(lineno)
    if not rows:
        raise DataError(path, "no solution epochs")
    a = np.array(rows)
    check_time(path, np.array(lines), a[:, 0])
    # columns: t | lat lon h Q ns sdn sde sdu sdne sdeu sdun age ratio vn ve vu sdvn sdve sdvu
    #            1   2   3 4 5  6   7   8   9    10   11   12  13    14 15 16 17   18   19
    return GnssData(
        a[:, 0],
        np.radians(a[:, 1]),
        np.radians(a[:, 2]),
        a[:, 3],
        a[:, [15, 14, 16]],
        a[:, [7, 6, 8]],
        a[:, [18, 17, 19]],
        a[:, 4].astype(int),
    )


def read_rtklib_tag(path: Path | str) -> tuple[float, np.ndarray]:
    """RTKLIB time-tag file: 64-byte header (text, ending with the uint32 start tick),
    uint32 start time (Unix-format seconds, GPST) + float64 fraction, then records of
    (uint32 ms since start, uint32 file position after the write). Returns (start time
    since the GPS epoch [s], records [K,2] as float)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(path, "time-tag file not found")
    raw = path.read_bytes()
    if len(raw) < 76 or not raw.startswith(b"TIMETAG RTKLIB"):
        raise DataError(path, "not an RTKLIB time-tag file (no 'TIMETAG RTKLIB' header)")
    sec, frac = struct.unpack_from("<Id", raw, 64)
    start = sec + frac - UNIX_TO_GPS
    body = raw[76:]
    if len(body) % 8:
        raise DataError(path, f"truncated record at byte {76 + len(body) // 8 * 8}")
    rec = np.frombuffer(body, dtype="<u4").reshape(-1, 2).astype(float)
    if len(rec) < 2 or np.any(np.diff(rec[:, 0]) < 0):
        raise DataError(path, "time tags missing or not increasing")
    return float(start), rec


def imu_clock_fit(
    tick_s: np.ndarray, row_end: np.ndarray, tags: np.ndarray, block: float = 10.0
) -> tuple[float, float, np.ndarray]:
    """Map the IMU's own clock to the logger's clock with the time tags.

    tick_s: IMU tick of each row [s, from the first row]; row_end: byte position after
    each row in the logged file; tags: (ms since the log start, byte position). A row
    is complete at the first tag whose position reaches its end: that is its arrival
    time, the sample time plus a transport delay that is never negative. The lower
    envelope of arrival - tick (minimum per `block` seconds, least squares line through
    the minima) gives arrival_min = offset + (1 + drift) tick. Returns (offset [s],
    drift [-], arrival [s] per row)."""
    k = np.searchsorted(tags[:, 1], row_end, side="left")
    k = np.minimum(k, len(tags) - 1)
    arrival = tags[k, 0] / 1000.0
    d = arrival - tick_s
    blk = np.floor(tick_s / block).astype(int)
    order = np.lexsort((d, blk))
    first = np.r_[True, np.diff(blk[order]) != 0]
    sel = order[first]  # per block, the smallest delay
    slope, offset = np.polyfit(tick_s[sel], d[sel], 1)
    return float(offset), float(slope), arrival


def tagged_times(
    tick_s: np.ndarray, line_ends: np.ndarray, data_rows: np.ndarray, tag_path: Path
) -> tuple[np.ndarray, dict]:
    """GPST sample times (since the GPS epoch) of rows whose IMU tick is `tick_s` [s
    from the first row], from an RTKLIB time-tag file of the log they were written to.
    line_ends: byte position after each line as read with LF endings (CRLF detected from
    the last tag); data_rows: which lines are samples. Returns (t, notes)."""
    start, tags = read_rtklib_tag(tag_path)
    n_lines = len(line_ends)
    if tags[-1, 1] == line_ends[-1] + n_lines:  # CRLF: one byte more per line
        ends = line_ends + np.arange(1, n_lines + 1)
    elif tags[-1, 1] == line_ends[-1]:
        ends = line_ends
    else:
        raise DataError(
            tag_path,
            f"last tag at byte {int(tags[-1, 1])} does not match the "
            f"IMU file ({int(line_ends[-1])} bytes, {n_lines} lines)",
        )
    offset, drift, _ = imu_clock_fit(tick_s, ends[data_rows], tags)
    t = start + offset + tick_s * (1.0 + drift)
    return t, {"imu_clock_offset_s": offset, "imu_clock_drift_ppm": drift * 1e6}


# -- NMEA 0183 ----------------------------------------------------------------------------

NMEA_QUALITY = {1: Q_SINGLE, 2: Q_DGPS, 4: Q_FIX, 5: Q_FLOAT}


def _nmea_checksum_ok(s: str) -> bool:
    if "*" not in s:
        return True
    body, _, cs = s[1:].partition("*")
    x = 0
    for ch in body:
        x ^= ord(ch)
    try:
        return x == int(cs[:2], 16)
    except ValueError:
        return False


def _nmea_angle(v: str, hemi: str) -> float:
    if not v:
        return math.nan
    d = float(v)
    deg = math.floor(d / 100.0)
    x = deg + (d - 100.0 * deg) / 60.0
    return -x if hemi in ("S", "W") else x


def _nmea_tod(v: str) -> float:
    return int(v[0:2]) * 3600.0 + int(v[2:4]) * 60.0 + float(v[4:])


def read_nmea(
    path: Path | str, *, leap_seconds: float = 18.0, hdop_sd: float = 2.0, date: str | None = None
) -> GnssData:
    """NMEA 0183: GGA (position, fix quality, HDOP, ellipsoidal height = altitude +
    geoid separation), RMC or VTG (speed over ground and course: horizontal velocity,
    vertical unknown), GST (position standard deviations; without it sd = HDOP x
    `hdop_sd` horizontally and twice that vertically). UTC times become GPST with
    `leap_seconds`; the date comes from RMC (or `date` = 'YYYY-MM-DD'). Epochs with
    quality 0 (no fix) are skipped. Any talker (GP, GN, GL, ...)."""
    path = Path(path)
    if not path.is_file():
        raise DataError(path, "file not found")
    epochs: dict[float, dict] = {}
    day: _dt.date | None = _dt.date.fromisoformat(date) if date else None
    with path.open(errors="replace") as fh:
        for lineno, line in enumerate(fh, start=1):
            s = line.strip()
            if not s.startswith("$") or len(s) < 7:
                continue
            if not _nmea_checksum_ok(s):
                raise DataError(path, "NMEA checksum mismatch", lineno)
            f = s[1:].split("*")[0].split(",")
            kind = f[0][2:]
            try:
                if kind == "GGA" and len(f) >= 12 and f[1] and f[6]:
                    q = int(f[6])
                    if q == 0 or not f[2]:
                        continue
                    e = epochs.setdefault(_nmea_tod(f[1]), {"line": lineno})
                    e["lat"] = _nmea_angle(f[2], f[3])
                    e["lon"] = _nmea_angle(f[4], f[5])
                    e["h"] = float(f[9]) + (float(f[11]) if f[11] else 0.0)
                    e["q"] = NMEA_QUALITY.get(q, 0)
                    e["hdop"] = float(f[8]) if f[8] else math.nan
                elif kind == "RMC" and len(f) >= 10 and f[1] and f[2] == "A":
                    e = epochs.setdefault(_nmea_tod(f[1]), {"line": lineno})
                    if f[7]:
                        e["speed"] = float(f[7]) * KNOT
                        e["course"] = float(f[8]) if f[8] else math.nan
                    if f[9] and day is None:
                        day = _dt.date(2000 + int(f[9][4:6]), int(f[9][2:4]), int(f[9][0:2]))
                elif kind == "VTG" and len(f) >= 8 and f[1]:
                    # VTG has no time: it belongs to the latest GGA/RMC epoch
                    if epochs:
                        e = epochs[max(epochs)]
                        e["course"] = float(f[1])
                        e["speed"] = float(f[7]) / 3.6 if f[7] else float(f[5]) * KNOT
                elif kind == "GST" and len(f) >= 9 and f[1] and f[6]:
                    e = epochs.setdefault(_nmea_tod(f[1]), {"line": lineno})
                    e["sd"] = (float(f[7]), float(f[6]), float(f[8]))  # E, N, U
            except ValueError as err:
                raise DataError(path, f"cannot parse {kind}: {err}", lineno) from None
    if day is None:
        raise DataError(path, "no date: the file has no RMC sentence (give the date)")
    base = (
        _dt.datetime(day.year, day.month, day.day, tzinfo=_dt.UTC) - GPS_EPOCH
    ).total_seconds() + leap_seconds
    rows = []
    prev_tod = -1.0
    day_shift = 0.0
    for tod in sorted(epochs):  # (a log crossing midnight: times wrap)
        e = epochs[tod]
        if "lat" not in e:
            continue
        if tod < prev_tod:
            day_shift += 86400.0
        prev_tod = tod
        sp, co = e.get("speed", math.nan), e.get("course", math.nan)
        ve, vn = (
            (sp * math.sin(math.radians(co)), sp * math.cos(math.radians(co)))
            if math.isfinite(sp) and math.isfinite(co)
            else (math.nan, math.nan)
        )
        sd = e.get("sd")
        if sd is None:
            hd = e["hdop"] * hdop_sd
            sd = (hd, hd, 2.0 * hd)
        rows.append(
            (base + day_shift + tod, e["lat"], e["lon"], e["h"], ve, vn, *sd, e["q"], e["line"])
        )
    if not rows:
        raise DataError(path, "no GGA fixes")
    a = np.array(rows, dtype=float)
    check_time(path, a[:, 10], a[:, 0])
    n = len(a)
    v = np.column_stack([a[:, 4], a[:, 5], np.full(n, math.nan)])
    sd_vel = np.full((n, 3), math.nan)
    return GnssData(
        a[:, 0],
        np.radians(a[:, 1]),
        np.radians(a[:, 2]),
        a[:, 3],
        v,
        a[:, 6:9],
        sd_vel,
        a[:, 9].astype(int),
    )


def gps_week(t: float) -> int:
    return math.floor(t / WEEK)


# -- track output -------------------------------------------------------------------------


def _thin(t: np.ndarray, period: float) -> np.ndarray:
    keep = np.zeros(len(t), dtype=bool)
    last = -math.inf
    for i, x in enumerate(t):
        if x >= last + period - 1e-6:
            keep[i] = True
            last = x
    return keep


def write_kml(
    path: Path | str,
    t: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    h: np.ndarray,
    *,
    name: str = "ncu",
    period: float = 0.2,
) -> None:
    """A KML LineString of the track (degrees of lat/lon in rad inputs, ellipsoidal
    height written as absolute altitude), one point every `period` s."""
    k = _thin(t, period)
    coords = "\n".join(
        f"{math.degrees(b):.9f},{math.degrees(a):.9f},{c:.3f}"
        for a, b, c in zip(lat[k], lon[k], h[k], strict=True)
    )
    Path(path).write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<kml xmlns="http://www.opengis.net/kml/2.2"><Document>\n'
        f"<name>{escape(name)}</name>\n<Placemark><name>{escape(name)}</name>"
        "<LineString><altitudeMode>absolute</altitudeMode><coordinates>\n"
        f"{coords}\n</coordinates></LineString></Placemark>\n</Document></kml>\n"
    )


def write_gpx(
    path: Path | str,
    t_gpst: np.ndarray,
    lat: np.ndarray,
    lon: np.ndarray,
    h: np.ndarray,
    *,
    week: int | None,
    leap_seconds: float = 18.0,
    name: str = "ncu",
    period: float = 0.2,
) -> None:
    """A GPX track (UTC times when the GPS week is known: t in GPS seconds of week)."""
    k = _thin(t_gpst, period)
    pts = []
    for ti, a, b, c in zip(t_gpst[k], lat[k], lon[k], h[k], strict=True):
        tm = ""
        if week is not None:
            utc = GPS_EPOCH + _dt.timedelta(seconds=week * WEEK + float(ti) - leap_seconds)
            tm = f"<time>{utc.strftime('%Y-%m-%dT%H:%M:%S.%f')[:-3]}Z</time>"
        pts.append(
            f'<trkpt lat="{math.degrees(a):.9f}" lon="{math.degrees(b):.9f}">'
            f"<ele>{c:.3f}</ele>{tm}</trkpt>"
        )
    Path(path).write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        '<gpx version="1.1" creator="ncu" xmlns="http://www.topografix.com/GPX/1/1">\n'
        f"<trk><name>{escape(name)}</name><trkseg>\n"
        + "\n".join(pts)
        + "\n</trkseg></trk>\n</gpx>\n"
    )
