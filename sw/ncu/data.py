"""Navigation data sets: a folder of files described by its `nav.toml`, or the generic
CSV format of docs/design.md §5 (imu.csv, gnss.csv, optional truth.csv) with or without one.

In memory every data set is a `Dataset` (ncu.records): IMU samples in the body frame
(x right, y forward, z up; rad/s, m/s^2), GNSS epochs (geodetic antenna position in rad
and m, ENU velocity, standard deviations, fix quality), optional truth, the `Mounting`
(lever arms, IMU-to-vehicle misalignment) and the IMU error profile. No data set's
values are in this code: axes, units, time offset, lever arms, mounting and profile
come from `nav.toml` (docs/navigation.md lists its keys) or take the conservative
defaults below, which are listed in `Dataset.defaults` and printed by the commands.

Layouts: a folder with a `nav.toml` (its [imu] and [gnss] tables name the files and
formats); else a folder with imu.csv and gnss.csv (generic); anything else is an error.
Bad input raises `DataError` naming the file and the line (the CLI prints one line).
"""

from __future__ import annotations

import csv
import math
import tomllib
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from ncu import formats
from ncu.imu import DEG, GENERIC_MEMS, PROFILES, ImuProfile, profile_from_dict, to_si
from ncu.records import (  # noqa: F401  (re-exported: the data set records live here)
    Q_DGPS,
    Q_FIX,
    Q_FLOAT,
    Q_SINGLE,
    DataError,
    Dataset,
    GnssData,
    ImuData,
    Mounting,
    Truth,
)

IMU_COLUMNS = ("t", "wx", "wy", "wz", "fx", "fy", "fz")
GNSS_COLUMNS = ("t", "lat", "lon", "h", "vE", "vN", "vU", "sd_pos", "sd_vel")
GNSS_OPTIONAL = ("vE", "vN", "vU", "sd_pos", "sd_vel")
TRUTH_COLUMNS = ("t", "lat", "lon", "h", "vE", "vN", "vU", "roll", "pitch", "yaw")
CONFIG_NAME = "nav.toml"

# the keys nav.toml may hold (a misspelt key is an error, not silently ignored)
SCHEMA: dict[str, dict[str, Any]] = {
    "": {"name": str},
    "imu": {
        "file": str,
        "columns": list,
        "time": str,
        "time_unit": str,
        "time_tags": str,
        "gyro": list,
        "accel": list,
        "gyro_unit": str,
        "accel_unit": str,
        "axes": list,
        "time_offset": float,
    },
    "gnss": {
        "file": str,
        "format": str,
        "velocity_window": float,
        "leap_seconds": float,
        "hdop_sd": float,
        "date": str,
    },
    "truth": {"file": str},
    "filter": {"scale_factors": bool, "process_noise_scale": float},
    "mounting": {
        "lever_gnss": list,
        "lever_nhc": list,
        "lever_nhc_vertical": list,
        "misalignment_deg": list,
        "estimate": bool,
        "misalignment_sd_deg": list,
    },
    "profile": {
        "name": str,
        "file": str,
        **{
            k: float
            for k in (
                "gyro_arw",
                "accel_vrw",
                "gyro_bias",
                "accel_bias",
                "gyro_gm_sd",
                "gyro_gm_tau",
                "accel_gm_sd",
                "accel_gm_tau",
                "gyro_scale",
                "accel_scale",
                "gyro_vibration",
                "accel_vibration",
            )
        },
        "source": str,
    },
}

# defaults for what a folder does not state, and how they are reported
DEFAULT_MISALIGNMENT_SD_DEG = (5.0, 5.0)  # prior of the online mounting estimate
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
AXES = {"x": 0, "y": 1, "z": 2}


# -- settings -------------------------------------------------------------------------


def read_settings(path: Path | str) -> dict:
    """A nav.toml as a dict, its keys checked against SCHEMA."""
    path = Path(path)
    try:
        cfg = tomllib.loads(path.read_text())
    except (OSError, UnicodeDecodeError) as err:
        raise DataError(path, f"cannot read: {err}") from None
    except tomllib.TOMLDecodeError as err:
        raise DataError(path, f"not valid TOML: {err}") from None
    check_settings(cfg, path)
    return cfg


def check_settings(cfg: dict, path: Path | str) -> None:
    for key, val in cfg.items():
        if isinstance(val, dict):
            if key not in SCHEMA or key == "":
                raise DataError(
                    path, f"unknown table [{key}] (known: {', '.join(k for k in SCHEMA if k)})"
                )
            for k, v in val.items():
                _check_key(path, f"{key}.{k}", SCHEMA[key].get(k), v)
        else:
            _check_key(path, key, SCHEMA[""].get(key), val)


def _check_key(path: Any, name: str, typ: Any, val: Any) -> None:
    if typ is None:
        raise DataError(path, f"unknown key '{name}'")
    ok = isinstance(val, typ) or (
        typ is float and isinstance(val, int) and not isinstance(val, bool)
    )
    if not ok:
        raise DataError(path, f"'{name}' must be a {typ.__name__}, not {val!r}")


def merge_settings(base: dict, over: dict) -> dict:
    """base with over's keys replacing its own (one level of tables deep)."""
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
    for k, v in over.items():
        if isinstance(v, dict):
            out.setdefault(k, {}).update(v)
        else:
            out[k] = v
    return out


def parse_override(text: str) -> dict:
    """'table.key=value' (value in TOML syntax, e.g. imu.time_offset=-0.1,
    mounting.lever_gnss=[0,1,0.5], profile.name="mems") -> {table: {key: value}}."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise ValueError(f"--set {text!r}: expected TABLE.KEY=VALUE")
    try:
        v = tomllib.loads(f"v = {value.strip()}")["v"]
    except tomllib.TOMLDecodeError:
        v = value.strip()  # a bare string
    table, _, key = name.strip().rpartition(".")
    return {table: {key: v}} if table else {key: v}


# -- tables ---------------------------------------------------------------------------


def _read_csv(
    path: Path,
    required: tuple[str, ...],
    optional: tuple[str, ...] = (),
    names: list[str] | None = None,
) -> Any:
    """Columns of a CSV file, as float arrays: with a header line, or without one when
    `names` gives the columns in file order (a header, if present, is then skipped).
    Empty cells are NaN in `optional` columns and an error elsewhere; a NaN anywhere it
    is not allowed, a missing column or a value that is not a number names the line.
    Returns (line numbers [K], values [K, len(required)])."""
    if not path.is_file():
        raise DataError(path, "file not found")
    with path.open(newline="") as fh:
        rows = csv.reader(fh)
        try:
            first = next(rows)
        except StopIteration:
            raise DataError(path, "empty file (expected a header line)", 1) from None
        first = [h.strip() for h in first]
        has_header = True
        if names is not None:
            try:
                [float(x) for x in first]
                has_header = False
            except ValueError:
                pass
        header = list(names) if names is not None else first
        missing = [c for c in required if c not in header]
        if missing:
            raise DataError(
                path,
                f"missing column(s) {', '.join(missing)} in the "
                f"{'header' if names is None else 'column names'} "
                f"(expected {', '.join(required)})",
                1,
            )
        idx = [header.index(c) for c in required]
        opt = {header.index(c) for c in optional if c in header}
        out = []
        body = rows if has_header else _chain_first(first, rows)
        for lineno, row in enumerate(body, start=2 if has_header else 1):
            if not row or all(not x.strip() for x in row):
                continue
            if len(row) < len(header):
                raise DataError(path, f"{len(row)} fields, expected {len(header)}", lineno)
            vals = []
            for i in idx:
                s = row[i].strip()
                if s == "":
                    if i in opt:
                        vals.append(math.nan)
                        continue
                    raise DataError(path, f"empty value in column '{header[i]}'", lineno)
                try:
                    x = float(s)
                except ValueError:
                    raise DataError(
                        path, f"column '{header[i]}': '{s}' is not a number", lineno
                    ) from None
                if math.isnan(x) and i not in opt:
                    raise DataError(path, f"NaN in column '{header[i]}'", lineno)
                if math.isinf(x):
                    raise DataError(path, f"infinite value in column '{header[i]}'", lineno)
                vals.append(x)
            out.append((lineno, vals))
    if not out:
        raise DataError(path, "no data rows")
    lines = np.array([ln for ln, _ in out])
    arr = np.array([v for _, v in out], dtype=float)
    return lines, arr


def _chain_first(first: Any, rows: Any) -> Any:
    yield first
    yield from rows


def _line_ends(path: Path) -> np.ndarray:
    """Byte position after each line of a file (LF line ends)."""
    lines = path.read_bytes().split(b"\n")
    if lines and lines[-1] == b"":
        lines = lines[:-1]
    return np.cumsum([len(x) + 1 for x in lines])


def axes_matrix(axes: list[str], path: Path | str = CONFIG_NAME) -> np.ndarray:
    """The body axes (x right, y forward, z up) as signed sensor axes, e.g. ["y", "-x",
    "z"]: body x = sensor y, body y = -sensor x. Returns A with body = A @ sensor; it
    must be a rotation (a permutation with signs and determinant +1)."""
    if len(axes) != 3:
        raise DataError(path, f"imu.axes needs 3 entries, got {axes!r}")
    a = np.zeros((3, 3))
    for row, name in enumerate(axes):
        s = str(name).strip().lower()
        sign = -1.0 if s.startswith("-") else 1.0
        s = s.lstrip("+-")
        if s not in AXES:
            raise DataError(path, f"imu.axes: '{name}' is not one of x, y, z, -x, -y, -z")
        a[row, AXES[s]] = sign
    if abs(np.linalg.det(a) - 1.0) > 1e-9:
        raise DataError(
            path,
            f"imu.axes {axes!r} is not a right-handed rotation of the "
            "sensor axes (each axis once, determinant +1)",
        )
    return a


def _triple(path: Any, cfg: dict, key: str, default: Any) -> tuple[float, float, float]:
    v = cfg.get(key, default)
    if v is None:
        return None  # type: ignore[return-value]
    if len(v) != 3:
        raise DataError(path, f"'{key}' needs 3 numbers, got {v!r}")
    return (float(v[0]), float(v[1]), float(v[2]))


# -- readers --------------------------------------------------------------------------


def _read_imu(folder: Path, icfg: dict, cfgpath: Path, notes: dict) -> ImuData:
    p = folder / icfg.get("file", "imu.csv")
    names = icfg.get("columns")
    tcol = icfg.get("time", "t")
    gcols = list(icfg.get("gyro", ["wx", "wy", "wz"]))
    acols = list(icfg.get("accel", ["fx", "fy", "fz"]))
    lines, a = _read_csv(
        p, (tcol, *gcols, *acols), (), None if names is None else [str(x) for x in names]
    )
    try:
        tk = TIME_UNITS[icfg.get("time_unit", "s")]
        gyro, accel = to_si(
            a[:, 1:4],
            a[:, 4:7],
            gyro_unit=icfg.get("gyro_unit", "rad/s"),
            accel_unit=icfg.get("accel_unit", "m/s^2"),
        )
    except KeyError as err:
        raise DataError(
            cfgpath,
            f"unknown unit {err} (time: {', '.join(TIME_UNITS)}; "
            "gyro: rad/s, deg/s; accel: m/s^2, g)",
        ) from None
    t = a[:, 0] * tk
    if "time_tags" in icfg:
        ends = _line_ends(p)
        data_rows = np.isin(np.arange(1, len(ends) + 1), lines)
        tick = t - t[0]
        formats.check_time(p, lines, tick)
        t, tag_notes = formats.tagged_times(tick, ends, data_rows, folder / icfg["time_tags"])
        notes.update(tag_notes)
    else:
        formats.check_time(p, lines, t)
    axes = axes_matrix(list(icfg.get("axes", ["x", "y", "z"])), cfgpath)
    return ImuData(t + float(icfg.get("time_offset", 0.0)), gyro @ axes.T, accel @ axes.T)


def _read_gnss(folder: Path, gcfg: dict, cfgpath: Path) -> GnssData:
    fmt = gcfg.get("format", "generic")
    p = folder / gcfg.get("file", "gnss.csv")
    if fmt == "rtklib-pos":
        return formats.read_rtklib_pos(p)
    if fmt == "nmea":
        return formats.read_nmea(
            p,
            leap_seconds=float(gcfg.get("leap_seconds", 18.0)),
            hdop_sd=float(gcfg.get("hdop_sd", 2.0)),
            date=gcfg.get("date"),
        )
    if fmt != "generic":
        raise DataError(cfgpath, f"gnss.format '{fmt}': one of generic, rtklib-pos, nmea")
    lines, g = _read_csv(p, GNSS_COLUMNS, GNSS_OPTIONAL)
    formats.check_time(p, lines, g[:, 0])
    for col, name, lim in ((1, "lat", 90.0), (2, "lon", 360.0)):
        bad = np.nonzero(np.abs(g[:, col]) > lim)[0]
        if len(bad):
            raise DataError(p, f"{name} {g[bad[0], col]} deg out of range", int(lines[bad[0]]))
    n = len(g)
    return GnssData(
        g[:, 0].copy(),
        np.radians(g[:, 1]),
        np.radians(g[:, 2]),
        g[:, 3].copy(),
        g[:, 4:7].copy(),
        np.repeat(g[:, 7:8], 3, axis=1),
        np.repeat(g[:, 8:9], 3, axis=1),
        np.zeros(n, dtype=int),
    )


def _read_truth(p: Path) -> Truth:
    lines, r = _read_csv(p, TRUTH_COLUMNS)
    formats.check_time(p, lines, r[:, 0])
    return Truth(
        r[:, 0].copy(),
        np.radians(r[:, 1]),
        np.radians(r[:, 2]),
        r[:, 3].copy(),
        r[:, 4:7].copy(),
        np.radians(r[:, 7:10]),
    )


def _profile(folder: Path, pcfg: dict, cfgpath: Path) -> ImuProfile | str:
    if "file" in pcfg:
        p = folder / pcfg["file"]
        sub = read_settings(p).get("profile", {})
        return _profile(p.parent, {k: v for k, v in sub.items() if k != "file"}, p)
    values = {k: v for k, v in pcfg.items() if k not in ("name", "source")}
    name = pcfg.get("name", "custom" if values else GENERIC_MEMS.name)
    if not values:
        if name not in PROFILES:
            raise DataError(
                cfgpath,
                f"unknown IMU profile '{name}' (one of {', '.join(PROFILES)}, or give its values)",
            )
        return name
    try:
        return profile_from_dict({"name": name, **values})
    except (TypeError, ValueError) as err:
        raise DataError(cfgpath, f"[profile]: {err}") from None


def load(
    folder: Path | str, settings: dict | None = None, config: Path | str | None = None
) -> Dataset:
    """A data folder: its nav.toml (or `config`) describes the files; without one the
    generic layout (imu.csv, gnss.csv) with conservative defaults. `settings` (nested
    dict, as nav.toml) override the file's values (the CLI's --set)."""
    folder = Path(folder)
    if not folder.is_dir():
        raise DataError(folder, "not a folder")
    cfgpath = Path(config) if config is not None else folder / CONFIG_NAME
    if config is not None and not cfgpath.is_file():
        raise DataError(cfgpath, "settings file not found")
    if cfgpath.is_file():
        cfg, source = read_settings(cfgpath), cfgpath.name
    elif (folder / "imu.csv").exists() and (folder / "gnss.csv").exists():
        cfg, source = {}, "defaults"
    else:
        raise DataError(
            folder,
            "not a data set: no known layout (expected imu.csv and "
            f"gnss.csv in the generic format, or a {CONFIG_NAME} naming the "
            "files; see docs/navigation.md)",
        )
    if settings:
        check_settings(settings, "--set")
        cfg = merge_settings(cfg, settings)
        source += " + overrides"
    icfg, gcfg = cfg.get("imu", {}), cfg.get("gnss", {})
    mcfg, pcfg = cfg.get("mounting", {}), cfg.get("profile", {})
    fcfg = cfg.get("filter", {})
    notes: dict = {"settings": source}
    imu = _read_imu(folder, icfg, cfgpath, notes)
    gnss = _read_gnss(folder, gcfg, cfgpath)
    if gcfg.get("format", "generic") != "generic":
        # GPST since the GPS epoch -> GPS seconds of week (the IMU too when its times
        # came from time tags; otherwise its file must already be in seconds of week)
        week = formats.gps_week(float(gnss.t[0]))
        gnss = replace(gnss, t=gnss.t - week * formats.WEEK)
        if "time_tags" in icfg:
            imu = replace(imu, t=imu.t - week * formats.WEEK)
        notes["gps_week"] = week
    elif "time_tags" in icfg:
        raise DataError(
            cfgpath,
            "imu.time_tags gives GPST times: the GNSS must be in GPST "
            "too (gnss.format rtklib-pos or nmea)",
        )
    tpath = folder / cfg.get("truth", {}).get("file", "truth.csv")
    truth = _read_truth(tpath) if tpath.exists() else None

    defaults = []
    if "profile" not in cfg:
        defaults.append(f"profile: {GENERIC_MEMS.name} (conservative generic MEMS)")
    if "lever_gnss" not in mcfg:
        defaults.append("mounting.lever_gnss: 0 (antenna at the IMU)")
    if "misalignment_deg" not in mcfg:
        defaults.append(
            "mounting.misalignment_deg: 0, pitch and azimuth estimated online "
            f"(prior {DEFAULT_MISALIGNMENT_SD_DEG[0]:g} deg)"
        )
    if "time_offset" not in icfg:
        defaults.append("imu.time_offset: 0 s")
    if "velocity_window" not in gcfg:
        defaults.append("gnss.velocity_window: 0 s (instantaneous velocity)")
    if "axes" not in icfg:
        defaults.append("imu.axes: x right, y forward, z up (as the file)")
    lv = mcfg.get("lever_nhc_vertical")
    r, p, a = _triple(cfgpath, mcfg, "misalignment_deg", (0, 0, 0))
    mounting = Mounting(
        lever_gnss=_triple(cfgpath, mcfg, "lever_gnss", (0, 0, 0)),
        lever_nhc=_triple(cfgpath, mcfg, "lever_nhc", (0, 0, 0)),
        lever_nhc_vertical=None if lv is None else _triple(cfgpath, mcfg, "lever_nhc_vertical", lv),
        misalignment=(r * DEG, p * DEG, a * DEG),
    )
    msd = [float(x) for x in mcfg.get("misalignment_sd_deg", DEFAULT_MISALIGNMENT_SD_DEG)]
    if len(msd) != 2:
        raise DataError(cfgpath, "mounting.misalignment_sd_deg needs 2 numbers (pitch, azimuth)")
    return Dataset(
        str(cfg.get("name", folder.name)),
        imu,
        gnss,
        truth,
        mounting,
        _profile(folder, pcfg, cfgpath),
        float(gcfg.get("velocity_window", 0.0)),
        notes,
        source,
        tuple(defaults),
        bool(mcfg.get("estimate", True)),
        (msd[0] * DEG, msd[1] * DEG),
        bool(fcfg.get("scale_factors", False)),
        float(fcfg.get("process_noise_scale", 1.0)),
    )


def read_generic(folder: Path | str) -> Dataset:
    """A folder in the generic format (imu.csv, gnss.csv, optional truth.csv and
    nav.toml)."""
    return load(folder)


# -- writing --------------------------------------------------------------------------


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return repr(float(v))


def toml_text(cfg: dict, comments: dict | None = None) -> str:
    """A settings dict as TOML text (scalars first, then one table each)."""
    comments = comments or {}
    out = [f"{k} = {_toml_value(v)}" for k, v in cfg.items() if not isinstance(v, dict)]
    for k, v in cfg.items():
        if isinstance(v, dict):
            out.append(f"\n[{k}]")
            for kk, vv in v.items():
                c = comments.get(f"{k}.{kk}")
                if c:
                    out.append(f"# {c}")
                out.append(f"{kk} = {_toml_value(vv)}")
    return "\n".join(out) + "\n"


def profile_settings(p: ImuProfile) -> dict:
    return {
        k: getattr(p, k)
        for k in (
            "name",
            "gyro_arw",
            "accel_vrw",
            "gyro_bias",
            "accel_bias",
            "gyro_gm_sd",
            "gyro_gm_tau",
            "accel_gm_sd",
            "accel_gm_tau",
            "gyro_scale",
            "accel_scale",
            "gyro_vibration",
            "accel_vibration",
        )
    }


def write_generic(ds: Dataset, folder: Path | str) -> None:
    """Write a Dataset in the generic format (the inverse of `load`), its installation
    and profile in nav.toml."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    np.savetxt(
        folder / "imu.csv",
        np.column_stack([ds.imu.t, ds.imu.w, ds.imu.f]),
        delimiter=",",
        header=",".join(IMU_COLUMNS),
        comments="",
        fmt="%.9g",
    )
    g = ds.gnss
    cols = np.column_stack(
        [
            g.t,
            np.degrees(g.lat),
            np.degrees(g.lon),
            g.h,
            g.v,
            np.nanmax(g.sd_pos, axis=1),
            np.nanmax(g.sd_vel, axis=1),
        ]
    )
    with (folder / "gnss.csv").open("w") as fh:
        fh.write(",".join(GNSS_COLUMNS) + "\n")
        for row in cols:
            fh.write(",".join("" if np.isnan(x) else f"{x:.11g}" for x in row) + "\n")
    if ds.truth is not None:
        tr = ds.truth
        np.savetxt(
            folder / "truth.csv",
            np.column_stack(
                [tr.t, np.degrees(tr.lat), np.degrees(tr.lon), tr.h, tr.v, np.degrees(tr.rpy)]
            ),
            delimiter=",",
            header=",".join(TRUTH_COLUMNS),
            comments="",
            fmt="%.11g",
        )
    m = ds.mounting
    mount: dict = {
        "lever_gnss": list(m.lever_gnss),
        "lever_nhc": list(m.lever_nhc),
        "misalignment_deg": [math.degrees(x) for x in m.misalignment],
        "estimate": ds.estimate_mounting,
        "misalignment_sd_deg": [math.degrees(x) for x in ds.mounting_sd],
    }
    if m.lever_nhc_vertical is not None:
        mount["lever_nhc_vertical"] = list(m.lever_nhc_vertical)
    prof = {"name": ds.profile} if isinstance(ds.profile, str) else profile_settings(ds.profile)
    cfg = {
        "name": ds.name,
        "imu": {"time_offset": 0.0},
        "gnss": {"velocity_window": ds.gnss_vel_window},
        "filter": {
            "scale_factors": ds.scale_factors,
            "process_noise_scale": ds.process_noise_scale,
        },
        "mounting": mount,
        "profile": prof,
    }
    (folder / CONFIG_NAME).write_text(toml_text(cfg))
