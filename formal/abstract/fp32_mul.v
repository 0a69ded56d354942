// Abstract fp32_mul for the framing proofs (formal/*.sby read it instead of
// hdl/fp/fp32_mul.v): the same module name, parameters and ports, out_valid exactly
// in_valid delayed by C_LATENCY clocks (the real unit's fp_valid_pipe), and the result
// and flags left undriven, so the proof script (setundef -undriven -anyseq) makes them
// free in every clock: the proof holds for any arithmetic.
//
// Interface and parameters: as hdl/fp/fp32_mul.v (docs/design.md §3.4).

`resetall
`timescale 1ns / 1ps
`default_nettype none

// the results are left undriven on purpose (free in the proof)
/* verilator lint_off UNDRIVEN */
module fp32_mul #(
    // pipeline depth in clocks, 1 to 7
    parameter integer C_LATENCY = 4
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        in_valid,
    input  wire [31:0] in_a,
    input  wire [31:0] in_b,
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    initial begin
        if (C_LATENCY < 1 || C_LATENCY > 7) begin
            $display("fp32_mul: C_LATENCY = %0d, must be 1..7", C_LATENCY);
            $finish;
        end
    end

    wire unused_ops = ^{in_a, in_b};

    fp_valid_pipe #(.C_LATENCY(C_LATENCY)) u_valid (
        .clk(clk), .rst(rst), .in_valid(in_valid), .out_valid(out_valid));

endmodule
/* verilator lint_on UNDRIVEN */

`resetall
