"""The per-core FuseSoC manifests: the one source of the project's HDL file lists.

Every core has a CAPI2 `.core` file (hdl/*.core, hdl/<folder>/*.core; the bench wrappers
in sim/tb/*.core). Its filesets list the files and the cores they depend on, its targets
(`default`, `lint`, `sim`, `synth`, ...) name the filesets and the toplevel. FuseSoC reads
them (`fusesoc run --target=lint ncu:ncu:matinv6x6`), and so do the cocotb harness,
`make lint`, `make area` and `make timing`, through this module, which resolves them the
way FuseSoC does: the files of a target's filesets, each preceded by the files of the
cores it depends on (their `default` target), every file once.

These are development files of a checkout: an installed `ncu` package without the
repository beside it has no HDL, and asking for it raises `ManifestError`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ncu.cli import UserError
from ncu.paths import repo_root

#: where the .core files live, relative to the repository root (as in fusesoc.conf)
LIBRARIES = ("hdl", "sim/tb")


class ManifestError(UserError):
    """A core, target or file that the manifests do not have (the CLI prints it as one
    line)."""


@dataclass(frozen=True)
class SourceFile:
    path: Path
    file_type: str


@dataclass(frozen=True)
class Core:
    """One parsed .core file."""

    vlnv: str
    root: Path
    filesets: dict[str, Any]
    targets: dict[str, Any]

    @property
    def name(self) -> str:
        """The short name: the third field of vendor:library:name:version."""
        return self.vlnv.split(":")[2]

    def target(self, name: str) -> dict[str, Any]:
        if name not in self.targets:
            raise ManifestError(
                f"core {self.name} has no target {name!r} "
                f"(it has {', '.join(sorted(self.targets))})"
            )
        return dict(self.targets[name] or {})


def _load(path: Path) -> Core:
    text = path.read_text()
    if not text.startswith("CAPI=2:"):
        raise ManifestError(f"{path}: not a CAPI2 core file")
    data = yaml.safe_load(text)
    return Core(
        vlnv=data["name"],
        root=path.parent,
        filesets=data.get("filesets") or {},
        targets=data.get("targets") or {},
    )


@functools.cache
def cores(root: Path | None = None) -> dict[str, Core]:
    """Every core of the repository, by short name."""
    base = root or repo_root()
    found: dict[str, Core] = {}
    for lib in LIBRARIES:
        folder = base / lib
        for path in sorted(folder.rglob("*.core")) if folder.is_dir() else ():
            core = _load(path)
            if core.name in found:
                raise ManifestError(
                    f"core {core.name} defined twice: {path} and {found[core.name].root}"
                )
            found[core.name] = core
    if not found:
        raise ManifestError(
            f"no .core files under {base} ({', '.join(LIBRARIES)}): the HDL "
            "is part of the repository checkout, not of the installed package"
        )
    return found


def core(name: str) -> Core:
    """A core by short name (`matinv6x6`) or full VLNV (`ncu:ncu:matinv6x6:1.0.0`)."""
    short = name.split(":")[2] if name.count(":") >= 2 else name
    table = cores()
    if short not in table:
        raise ManifestError(f"no core {name!r} (cores: {', '.join(sorted(table))})")
    return table[short]


def _dep_name(dep: str) -> str:
    """`ncu:ncu:common` or `ncu:ncu:common:1.0.0` (version constraints too) -> `common`."""
    return dep.lstrip("<>=^~!").split(":")[2]


def fileset_entries(fs: dict[str, Any]) -> list[tuple[str, str]]:
    """(relative path, file type) of every file a fileset lists."""
    default_type = fs.get("file_type", "")
    result = []
    for entry in fs.get("files", []):
        if isinstance(entry, dict):
            ((rel, attrs),) = entry.items()
            result.append((rel, (attrs or {}).get("file_type", default_type)))
        else:
            result.append((entry, default_type))
    return result


def _collect(c: Core, target: str, out: dict[Path, SourceFile], stack: tuple[str, ...]) -> None:
    if c.name in stack:
        raise ManifestError(f"dependency cycle: {' -> '.join((*stack, c.name))}")
    for fs_name in c.target(target).get("filesets", []):
        if fs_name not in c.filesets:
            raise ManifestError(f"core {c.name}, target {target}: no fileset {fs_name!r}")
        fs = c.filesets[fs_name] or {}
        for dep in fs.get("depend", []):
            _collect(core(_dep_name(dep)), "default", out, (*stack, c.name))
        for rel, ftype in fileset_entries(fs):
            path = (c.root / rel).resolve()
            if not path.is_file():
                raise ManifestError(f"core {c.name}: file {rel} not found ({path})")
            out.setdefault(path, SourceFile(path, ftype))


def files(
    name: str, target: str = "default", file_types: tuple[str, ...] = ("verilogSource",)
) -> list[Path]:
    """The files of `target` of core `name`, dependencies first, each once; only those
    of `file_types` (all types if empty)."""
    out: dict[Path, SourceFile] = {}
    _collect(core(name), target, out, ())
    return [f.path for f in out.values() if not file_types or f.file_type in file_types]


def own_files(name: str, file_types: tuple[str, ...] = ("verilogSource",)) -> list[Path]:
    """The files a core's `default` target lists itself (not those of its dependencies)."""
    c = core(name)
    result: list[Path] = []
    for fs_name in c.target("default").get("filesets", []):
        for rel, ftype in fileset_entries(c.filesets[fs_name] or {}):
            if not file_types or ftype in file_types:
                result.append((c.root / rel).resolve())
    return result


def toplevel(name: str, target: str = "default") -> str:
    """The toplevel module a target names (falling back on the default target's)."""
    c = core(name)
    top = c.target(target).get("toplevel") or c.target("default").get("toplevel")
    if not top:
        raise ManifestError(f"core {c.name}, target {target}: no toplevel")
    return str(top)
