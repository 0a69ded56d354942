"""A register map read from its SystemRDL description (systemrdl-compiler): registers
with their byte offsets and fields (bit range, software access, reset value, read-clear),
for the checks of the RTL against the description (sw/tests/test_uart_rdl.py,
sim/test_axi_uart.py)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ncu.paths import repo_root

UART_RDL = Path("hdl") / "uart" / "uart_regs.rdl"


@dataclass(frozen=True)
class Field:
    name: str
    lsb: int
    msb: int
    readable: bool
    writable: bool
    reset: int
    rclr: bool

    @property
    def mask(self) -> int:
        return ((1 << (self.msb - self.lsb + 1)) - 1) << self.lsb


@dataclass(frozen=True)
class Register:
    name: str
    offset: int
    fields: tuple[Field, ...]

    @property
    def readable(self) -> bool:
        return any(f.readable for f in self.fields)

    def reset_read(self) -> int:
        """What a read returns after reset: the readable fields' reset values."""
        return sum(f.reset << f.lsb for f in self.fields if f.readable)

    def rw_mask(self) -> int:
        return sum(f.mask for f in self.fields if f.readable and f.writable)


def _reset(field: object) -> int:
    """A field's reset value (0 when it has none; a constant in this map)."""
    value = field.get_property("reset")  # type: ignore[attr-defined]
    if value is None:
        return 0
    if not isinstance(value, int):
        raise ValueError(f"reset of {field} is not a constant")
    return value


def load(path: Path | None = None) -> list[Register]:
    """The registers of the top address map in `path` (default: the UART's)."""
    from systemrdl import RDLCompiler
    from systemrdl.node import FieldNode, RegNode

    rdl = RDLCompiler()
    rdl.compile_file(str(path or repo_root() / UART_RDL))
    root = rdl.elaborate()
    regs = []
    for node in root.top.descendants(unroll=True):
        if isinstance(node, RegNode):
            fields = []
            for f in node.fields():
                assert isinstance(f, FieldNode)
                fields.append(
                    Field(
                        f.inst_name,
                        f.lsb,
                        f.msb,
                        f.is_sw_readable,
                        f.is_sw_writable,
                        _reset(f),
                        bool(f.get_property("rclr")),
                    )
                )
            regs.append(Register(node.inst_name, node.address_offset, tuple(fields)))
    return regs
