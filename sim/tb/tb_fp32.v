// Bench wrapper for the binary32 cores (sim/test_fp32.py): one core (C_OP) driven
// either directly from the ext_* ports (cocotb, cycle by cycle) or, for bulk random
// vectors, from a memory loaded with $readmemh, so that hundreds of thousands of
// vectors run without Python in every clock.
//
// Bulk mode: sim/tb/tb_bulk.v, vectors {gap[7:0], sub[7:0], a[31:0], b[31:0]} (only
// bit 0 of sub is used); see there and sim/bfm/bulk.py.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_fp32 #(
    // core under test: 0 fp32_addsub, 1 fp32_mul, 2 fp32_div
    parameter integer C_OP      = 1,
    // C_LATENCY of the core
    parameter integer C_LATENCY = 7,
    // fp32_div only: quotient bits per clock (C_RADIX_BITS of fp32_div)
    parameter integer C_RADIX_BITS = 2,
    // bulk vectors per load
    parameter integer C_DEPTH   = 65536
) (
    input  wire        clk,
    input  wire        rst,

    // direct drive (used while no bulk run is active)
    input  wire        ext_valid,
    input  wire [31:0] ext_a,
    input  wire [31:0] ext_b,
    input  wire        ext_sub,
    output wire        in_ready,

    // core outputs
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
    wire [71:0] vec;

    tb_bulk #(.C_VEC_BITS(72), .C_DEPTH(C_DEPTH)) u_bulk (
        .clk(clk), .rst(rst), .core_clk(core_clk),
        .go(go), .count(count), .busy(busy), .done(done), .extra(extra),
        .bulk_valid(bulk_valid), .bulk_vec(vec), .in_ready(in_ready),
        .out_valid(out_valid), .out_result(out_result), .out_flags(out_flags));

    wire        dut_valid = busy ? bulk_valid : ext_valid;
    wire [31:0] dut_a     = busy ? vec[63:32] : ext_a;
    wire [31:0] dut_b     = busy ? vec[31:0] : ext_b;
    wire        dut_sub   = busy ? vec[64] : ext_sub;

    generate
        if (C_OP == 0) begin : g_addsub
            fp32_addsub #(.C_LATENCY(C_LATENCY)) u_dut (
                .clk(core_clk), .rst(rst), .in_valid(dut_valid), .in_a(dut_a), .in_b(dut_b),
                .in_sub(dut_sub), .out_valid(out_valid), .out_result(out_result),
                .out_flags(out_flags));
            assign in_ready = 1'b1;
        end else if (C_OP == 1) begin : g_mul
            fp32_mul #(.C_LATENCY(C_LATENCY)) u_dut (
                .clk(core_clk), .rst(rst), .in_valid(dut_valid), .in_a(dut_a), .in_b(dut_b),
                .out_valid(out_valid), .out_result(out_result), .out_flags(out_flags));
            assign in_ready = 1'b1;
        end else begin : g_div
            fp32_div #(.C_LATENCY(C_LATENCY), .C_RADIX_BITS(C_RADIX_BITS)) u_dut (
                .clk(core_clk), .rst(rst), .in_valid(dut_valid), .in_ready(in_ready),
                .in_a(dut_a), .in_b(dut_b), .out_valid(out_valid),
                .out_result(out_result), .out_flags(out_flags));
        end
    endgenerate

endmodule

`resetall
