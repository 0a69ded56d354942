"""Each formal proof must be able to fail: one injected bug per proof.

For every entry of MUTANTS the test copies hdl/ and formal/ to a temporary tree, applies
one textual patch to one RTL file (the patched text must occur exactly once), runs that
proof's task there with tools/formal.py and checks that it no longer passes: FAIL (a
counterexample trace from reset within the depth), UNKNOWN (the induction step fails:
the bug breaks an invariant the proof needs) or, for a reach task, UNREACHED (no trace
to its target within the depth), never ERROR (a patch that does not even elaborate
proves nothing). The same task on the unpatched copy must PASS; `make formal` and
`make formal-deep` have just run every unpatched proof and set
FORMAL_UNPATCHED_PASSED=1, so the test skips that repetition there. The mutants of the
deep tasks (formal/*.sby after `--`) are marked formal_deep (make formal-deep).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
FORMAL = [sys.executable, str(REPO / "tools" / "formal.py")]


@dataclass(frozen=True)
class Mutant:
    """A bug: in `path`, `old` (occurring once) becomes `new`; `task` must stop passing."""

    task: str
    path: str
    old: str
    new: str
    bug: str
    deep: bool = False


MUTANTS = [
    Mutant(
        "fsl_if:d16_prove",
        "hdl/fsl_if.v",
        "full_q     <= (count_d == DEPTH);",
        "full_q     <= (count_d == DEPTH - 1'b1);",
        "FSL_Full one word early (off by one)",
    ),
    Mutant(
        "fsl_if:d2_prove",
        "hdl/fsl_if.v",
        "overflow_q <= overflow_q || (FSL_M_Write && full_q);",
        "overflow_q <= FSL_M_Write && full_q;",
        "FSL_Overflow not sticky",
    ),
    Mutant(
        "fsl_if:d1_prove",
        "hdl/fsl_if.v",
        "reg [3:0] por_cnt_q = 4'd15;",
        "reg [3:0] por_cnt_q = 4'd14;",
        "power-on reset one clock short",
    ),
    Mutant(
        "fsl_if:bram5_prove",
        "hdl/fsl_if.v",
        "q1_sel  = !inflight_q;",
        "q1_sel  = inflight_q;",
        "block-RAM queue refilled from the wrong source (word order/integrity)",
    ),
    Mutant(
        "fifo_fwft:d16_prove",
        "hdl/common/fifo_fwft.v",
        "wire load    = ram_has && (!head_valid_q || do_rd);",
        "wire load    = ram_has && !head_valid_q;",
        "head register not refilled at a read (bubble after every read)",
    ),
    Mutant(
        "fifo_fwft:d2_prove",
        "hdl/common/fifo_fwft.v",
        "wire do_wr   = wr_en && (count_q != DEPTH);",
        "wire do_wr   = wr_en;",
        "a write while full is accepted (overwrites a stored word)",
    ),
    Mutant(
        "ram_sdp:d4_prove",
        "hdl/common/ram_sdp.v",
        "rd_data <= mem[rd_addr];",
        "rd_data <= (wr_en && wr_addr == rd_addr) ? wr_data : mem[rd_addr];",
        "write-first instead of read-first",
    ),
    Mutant(
        "uart_tx:n81_prove",
        "hdl/uart/uart_tx.v",
        "wire frame_end = busy_q && bit_end && (bit_q == LAST_BIT);",
        "wire frame_end = busy_q && tick && (sub_q == 4'd14) && (bit_q == LAST_BIT);",
        "stop bit one tick short",
    ),
    Mutant(
        "uart_tx:e71_prove",
        "hdl/uart/uart_tx.v",
        "wire parity = (C_ODD_PARITY != 0) ? ~^data : ^data;",
        "wire parity = (C_ODD_PARITY != 0) ? ^data : ~^data;",
        "parity sense inverted",
    ),
    Mutant(
        "uart_baud_gen:frac_prove",
        "hdl/uart/uart_baud_gen.v",
        "wire         wrap = (sum >= MOD);",
        "wire         wrap = (sum > MOD);",
        "accumulator wraps one step late (rate error)",
    ),
    Mutant(
        "uart_rx:n81_prove",
        "hdl/uart/uart_rx.v",
        "shift_q <= {vote, shift_q[C_DATA_BITS-1:1]};",
        "shift_q <= {shift_q[C_DATA_BITS-2:0], vote};",
        "data bits assembled MSB first",
    ),
    Mutant(
        "uart_rx:n81_prove",
        "hdl/uart/uart_rx.v",
        "wire decide = busy_q && tick && (sub_q == 4'd9);",
        "wire decide = busy_q && tick && (sub_q == 4'd12);",
        "bits voted 3 ticks late (off the middle of the bit)",
    ),
    Mutant(
        "opb_uart_buffered:opb_prove",
        "hdl/opb_uart_buffered.v",
        "wire        start  = hit && !ack_q;",
        "wire        start  = hit;",
        "Sl_xferAck held for two clocks (every clock of OPB_select)",
    ),
    Mutant(
        "opb_uart_buffered:opb_prove",
        "hdl/opb_uart_buffered.v",
        "dbus_q <= (rd && in_map) ? (rdata & lanes) : 32'd0;",
        "dbus_q <= rdata & lanes;",
        "Sl_DBus driven outside read acknowledges",
    ),
    Mutant(
        "matinv6x6:frame_prove",
        "hdl/matinv/matinv_frame_tx.v",
        "                st_d = (i_q == IDX_LAST);",
        "                st_d = (i_q == 3'd4);",
        "output frame a row short (status word after 30 data words)",
    ),
    Mutant(
        "matinv6x6:frame2_prove",
        "hdl/matinv/matinv_frame_rx.v",
        "(es_q == E_RUN && eng_done && (ws_q == W_FULL || !tail));",
        "(es_q == E_RUN && (ws_q == W_FULL || !tail));",
        "two frame buffers: the buffered frame starts before the one computing has issued "
        "its last row op (the computing frame is killed, its answer lost)",
    ),
    Mutant(
        "matinv6x6:frame2_prove",
        "hdl/matinv/matinv_frame_rx.v",
        "                    wdisc_d = 8'd0;",
        "                    wdisc_d = wdisc_q;",
        "two frame buffers: the discard count not cleared when a frame completes (the next "
        "frame's status word counts the earlier frames' discards too)",
    ),
    Mutant(
        "dwt_db5_pipeline:frame_prove",
        "hdl/dwt/dwt_frame.v",
        "rx_trunc_d = 1'b1;",
        "rx_trunc_d = 1'b0;",
        "truncated frame answered as a complete one (no bit 18 in its status word)",
    ),
    Mutant(
        "axis_fsl_bridge:f0_prove",
        "hdl/axi/axis_fsl_bridge.v",
        "wire push = fsl_m_write && (count_q != 2'd2);",
        "wire push = fsl_m_write;",
        "a kernel write while the output buffer is full overwrites a buffered word",
    ),
    Mutant(
        "axis_fsl_bridge:f1_prove",
        "hdl/axi/axis_fsl_bridge.v",
        "first_q <= s_axis_tlast;",
        "first_q <= 1'b0;",
        "packet framing: only the first frame after reset gets control = 1",
    ),
    Mutant(
        "axi_faces:matinv_prove",
        "hdl/axi/axis_fsl_bridge.v",
        "wire pop  = m_axis_tready && (count_q != 2'd0);",
        "wire pop  = (count_q != 2'd0);",
        "a word leaves without TREADY (TVALID / TDATA change while waiting)",
    ),
    Mutant(
        "axi_faces:dwt_prove",
        "hdl/axi/axis_fsl_bridge.v",
        "assign m_axis_tdata  = buf0_q[31:0];",
        "assign m_axis_tdata  = (count_q == 2'd2) ? buf1_q[31:0] : buf0_q[31:0];",
        "TDATA changes while TVALID waits for TREADY",
    ),
    Mutant(
        "axi_faces:uart_prove",
        "hdl/axi/axi_uart_buffered.v",
        "wire rd_req = s_axi_arvalid && !rvalid_q;",
        "wire rd_req = s_axi_arvalid;",
        "AXI4-Lite read taken while its response waits (RDATA changes, a response lost)",
    ),
]


DEEP_MUTANTS = [
    Mutant(
        "matinv6x6:frame_reach",
        "hdl/matinv/matinv_frame_tx.v",
        "assign m_write     = (cnt_q != {(QW+1){1'b0}}) && !m_full;",
        "assign m_write     = (cnt_q != {(QW+1){1'b0}}) && !m_full && !qc_q[rp_q];",
        "the status word never leaves the output queue (no frame is ever answered)",
        deep=True,
    ),
    Mutant(
        "matinv6x6:frame_live",
        "hdl/matinv/matinv_frame_tx.v",
        "{{(QW+1){1'b0}}, v2_q}) <\n                         QD[QW+1:0];",
        "{{(QW+1){1'b0}}, v2_q}) <\n                         {{QW{1'b0}}, 1'b1};",
        "the transmitter reads a word only when its queue is empty (the answer 3x slower)",
        deep=True,
    ),
    Mutant(
        "matinv6x6:frame2_reach",
        "hdl/matinv/matinv_frame_rx.v",
        "assign s_read = s_exists && (ws_q != W_FULL);",
        "assign s_read = s_exists && (ws_q != W_FULL) && (es_q != E_RUN);",
        "two frame buffers: the next frame is not read while one computes (no overlap: "
        "the link stalls for good once the first frame is replayed)",
        deep=True,
    ),
    Mutant(
        "dwt_db5_pipeline:frame_reach",
        "hdl/dwt/dwt_frame.v",
        "end else if (ana_ok) begin",
        "end else if (ana_ok && 1'b0) begin",
        "a complete frame's analysis never moves on (no good frame answered; truncated "
        "frames still are)",
        deep=True,
    ),
    Mutant(
        "uart_rx:n81_reach_slow",
        "hdl/uart/uart_rx.v",
        "                            valid_q <= 1'b1;",
        "                            valid_q <= (bit_q == 4'd0);",
        "no frame is ever flagged valid",
        deep=True,
    ),
    Mutant(
        "uart_rx:n81_reach_fast",
        "hdl/uart/uart_rx.v",
        "localparam integer ARM_TICKS = 16 * FB;",
        "localparam integer ARM_TICKS = 16 * FB + 200;",
        "the receiver arms after 360 idle ticks instead of 160 (no frame in reach)",
        deep=True,
    ),
]


def copy_tree(dst: Path) -> None:
    for sub in ("hdl", "formal", "tools"):
        shutil.copytree(REPO / sub, dst / sub, ignore=shutil.ignore_patterns("__pycache__"))
    # the tools (.venv/bin) are found through the real tree
    (dst / ".venv").symlink_to(REPO / ".venv")


def run_task(root: Path, task: str) -> str:
    """The result column of `task` run by tools/formal.py in `root`."""
    proc = subprocess.run(
        [*FORMAL, "--root", str(root), "--jobs", "1", "-k", task],
        capture_output=True,
        text=True,
        check=False,
    )
    m = re.search(rf"^{re.escape(task)}\s.*\s(\S+)\s*$", proc.stdout, re.M)
    assert m, f"no result row for {task}:\n{proc.stdout}\n{proc.stderr}"
    return m.group(1)


@pytest.mark.parametrize(
    "mutant",
    [
        pytest.param(m, marks=pytest.mark.formal_deep if m.deep else pytest.mark.formal)
        for m in MUTANTS + DEEP_MUTANTS
    ],
    ids=[f"{m.task}-{i}" for i, m in enumerate(MUTANTS + DEEP_MUTANTS)],
)
def test_mutant_fails(mutant: Mutant, tmp_path: Path) -> None:
    copy_tree(tmp_path)
    if os.environ.get("FORMAL_UNPATCHED_PASSED") != "1":
        assert run_task(tmp_path, mutant.task) == "PASS", f"{mutant.task} fails unmodified"
    target = tmp_path / mutant.path
    text = target.read_text()
    assert text.count(mutant.old) == 1, f"patch text not found once in {mutant.path}"
    target.write_text(text.replace(mutant.old, mutant.new))
    result = run_task(tmp_path, mutant.task)
    stopped = ("FAIL", "UNKNOWN", "UNREACHED") if mutant.deep else ("FAIL", "UNKNOWN")
    assert result in stopped, (
        f"{mutant.task} with bug '{mutant.bug}': {result} (expected one of {stopped})"
    )
