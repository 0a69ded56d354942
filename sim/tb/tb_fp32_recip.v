// Bench wrapper for fp32_recip (sim/test_matinv.py): driven directly from the ext_*
// ports (cocotb, clock by clock) or, for bulk vectors, from a memory loaded with
// $readmemh, so that hundreds of thousands of reciprocals run without Python in every
// clock.
//
// Bulk mode: sim/tb/tb_bulk.v, vectors {gap[7:0], x[31:0]}; see there and
// sim/bfm/bulk.py.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_fp32_recip #(
    // C_RADIX_BITS and C_LATENCY of the unit
    parameter integer C_RADIX_BITS = 2,
    parameter integer C_LATENCY    = 17,
    // bulk vectors per load
    parameter integer C_DEPTH      = 65536
) (
    input  wire        clk,
    input  wire        rst,

    // direct drive (while no bulk run is active)
    input  wire        ext_valid,
    input  wire [31:0] ext_x,
    output wire        in_ready,

    // unit outputs
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags,

    // bulk mode (tb_bulk)
    input  wire        go,
    input  wire [31:0] count,
    output wire        busy,
    output wire        done,
    output wire [31:0] extra
);

    // ---------------------------------------------------------------- bulk driver
    wire        core_clk;
    wire        bulk_valid;
    wire [31:0] bulk_x;

    tb_bulk #(.C_VEC_BITS(32), .C_DEPTH(C_DEPTH)) u_bulk (
        .clk(clk), .rst(rst), .core_clk(core_clk),
        .go(go), .count(count), .busy(busy), .done(done), .extra(extra),
        .bulk_valid(bulk_valid), .bulk_vec(bulk_x), .in_ready(in_ready),
        .out_valid(out_valid), .out_result(out_result), .out_flags(out_flags));

    wire        dut_valid = busy ? bulk_valid : ext_valid;
    wire [31:0] dut_x     = busy ? bulk_x : ext_x;

    fp32_recip #(
        .C_RADIX_BITS(C_RADIX_BITS),
        .C_LATENCY(C_LATENCY)
    ) u_dut (
        .clk(core_clk),
        .rst(rst),
        .in_valid(dut_valid),
        .in_ready(in_ready),
        .in_x(dut_x),
        .out_valid(out_valid),
        .out_result(out_result),
        .out_flags(out_flags)
    );

endmodule

`resetall
