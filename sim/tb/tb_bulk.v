// Bulk vector driver for the arithmetic bench wrappers (tb_fp32, tb_fp32_recip),
// used with sim/bfm/bulk.py: runs hundreds of thousands of operations through a
// valid/ready unit without Python in every clock.
//
// Bulk mode: the bench writes `count` vectors to bulk_vectors.hex in the simulator's
// working directory, one per line {gap[7:0], operands[C_VEC_BITS-1:0]} (hex), and
// raises `go`. At the next clock the driver loads them, then offers vector i on
// bulk_vec with bulk_valid = 1 after `gap` idle clocks (its own gap byte; the first
// vector's is ignored) and holds it until in_ready accepts it. It records the clock
// of each acceptance and of each result, and when all `count` results are in writes
// bulk_results.hex, one line per result {latency[15:0], 11'b0, flags[4:0],
// result[31:0]} (latency = result clock - acceptance clock), and raises `done`
// (cleared by the first clock with go = 0). `extra` counts results that came with no
// operation pending (must stay 0). The checking is done in Python. The wrapper gives
// the unit bulk_valid / bulk_vec while `busy`, its direct-drive ports otherwise.
//
// Clock: the unit and this driver run on core_clk = clk ^ free_clk. Under Icarus a
// bulk run is clocked by free_clk, generated here (10 ns period) from `go` until
// `done`, while the bench holds clk low: cocotb's clock costs about 20 us of Python
// per cycle, this one nothing. Verilator (no --timing) has no free_clk: clk runs on.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_bulk #(
    // operand bits of a vector (below its gap byte)
    parameter integer C_VEC_BITS = 32,
    // vectors per load (at most 65536)
    parameter integer C_DEPTH    = 65536
) (
    input  wire                  clk,
    input  wire                  rst,
    output wire                  core_clk,

    // control (from the bench)
    input  wire                  go,
    input  wire [31:0]           count,
    output reg                   busy,
    output reg                   done,
    output reg  [31:0]           extra,

    // to and from the unit
    output wire                  bulk_valid,
    output wire [C_VEC_BITS-1:0] bulk_vec,
    input  wire                  in_ready,
    input  wire                  out_valid,
    input  wire [31:0]           out_result,
    input  wire [4:0]            out_flags
);

    // ---------------------------------------------------------------- clock
`ifdef VERILATOR
    assign core_clk = clk;
`else
    reg free_clk = 1'b0;

    always @(posedge go) begin : free_run
        while (go && !done) begin
            #5 free_clk = 1'b1;
            #5 free_clk = 1'b0;
        end
    end

    assign core_clk = clk ^ free_clk;
`endif

    // ---------------------------------------------------------------- driver
    reg [C_VEC_BITS+7:0] vec_mem   [0:C_DEPTH-1];
    reg [63:0]           res_mem   [0:C_DEPTH-1];
    reg [31:0]           issue_mem [0:C_DEPTH-1];
    reg [31:0] cycle_q;
    reg [31:0] in_idx_q;
    reg [31:0] out_idx_q;
    reg [7:0]  gap_q;

    wire [C_VEC_BITS+7:0] vec     = vec_mem[in_idx_q[15:0]];
    wire [31:0]           latency = cycle_q - issue_mem[out_idx_q[15:0]];
    wire                  accept  = bulk_valid && in_ready;

    assign bulk_valid = busy && (in_idx_q < count) && (gap_q == 8'd0);
    assign bulk_vec   = vec[C_VEC_BITS-1:0];

    always @(posedge core_clk) begin
        cycle_q <= rst ? 32'd0 : cycle_q + 32'd1;
        if (!go) begin
            done <= 1'b0;
        end
        if (go && !busy && !done) begin
            $readmemh("bulk_vectors.hex", vec_mem, 0, count - 1);
            busy      <= 1'b1;
            extra     <= 32'd0;
            in_idx_q  <= 32'd0;
            out_idx_q <= 32'd0;
            gap_q     <= 8'd0;
        end else if (busy) begin
            if (accept) begin
                issue_mem[in_idx_q[15:0]] <= cycle_q;
                in_idx_q <= in_idx_q + 32'd1;
                gap_q    <= vec_mem[in_idx_q[15:0] + 16'd1][C_VEC_BITS+7:C_VEC_BITS];
            end else if (gap_q != 8'd0) begin
                gap_q <= gap_q - 8'd1;
            end
            if (out_valid) begin
                if (out_idx_q < in_idx_q) begin
                    res_mem[out_idx_q[15:0]] <= {latency[15:0], 11'd0, out_flags, out_result};
                    out_idx_q <= out_idx_q + 32'd1;
                end else begin
                    extra <= extra + 32'd1;
                end
            end
            if (out_idx_q == count) begin
                $writememh("bulk_results.hex", res_mem, 0, count - 1);
                busy <= 1'b0;
                done <= 1'b1;
            end
        end
    end

    initial begin
        busy      = 1'b0;
        done      = 1'b0;
        extra     = 32'd0;
        cycle_q   = 32'd0;
        in_idx_q  = 32'd0;
        out_idx_q = 32'd0;
        gap_q     = 8'd0;
    end

endmodule

`resetall
