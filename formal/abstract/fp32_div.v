// Abstract fp32_div for the framing proofs (formal/*.sby read it instead of
// hdl/fp/fp32_div.v): the same module name, parameters and ports, and the real unit's
// control (busy, the operand load clock, the iteration count and the registered valid
// chain, so in_ready and the out_valid clock, C_LATENCY clocks after acceptance, are
// exact), with the result and flags left undriven, so the proof script (setundef
// -undriven -anyseq) makes them free in every clock: the proof holds for any arithmetic.
//
// Interface and parameters: as hdl/fp/fp32_div.v (docs/design.md §3.4).

`resetall
`timescale 1ns / 1ps
`default_nettype none

// the results are left undriven on purpose (free in the proof)
/* verilator lint_off UNDRIVEN */
module fp32_div #(
    // quotient bits per clock: 1, 2 or 4
    parameter integer C_RADIX_BITS = 2,
    // clocks from acceptance to result: ceil(26 / C_RADIX_BITS) + 2 .. + 5
    parameter integer C_LATENCY = (26 + C_RADIX_BITS - 1) / C_RADIX_BITS + 3
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        in_valid,
    output wire        in_ready,
    input  wire [31:0] in_a,
    input  wire [31:0] in_b,
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    localparam integer K  = C_RADIX_BITS;
    localparam integer IT = (26 + K - 1) / K;
    localparam integer CW = $clog2(IT);
    localparam [CW-1:0] LAST = IT[CW-1:0] - 1'b1;
    localparam integer ROUND_REG = (C_LATENCY >= IT + 3) ? 1 : 0;
    localparam integer PRE       = (C_LATENCY >= IT + 4) ? 1 : 0;
    localparam integer NORM_REG  = (C_LATENCY == IT + 5) ? 1 : 0;

    initial begin
        if (K != 1 && K != 2 && K != 4) begin
            $display("fp32_div: C_RADIX_BITS = %0d, must be 1, 2 or 4", C_RADIX_BITS);
            $finish;
        end
        if (C_LATENCY < IT + 2 || C_LATENCY > IT + 5) begin
            $display("fp32_div: C_LATENCY = %0d, must be %0d .. %0d for C_RADIX_BITS = %0d",
                     C_LATENCY, IT + 2, IT + 5, C_RADIX_BITS);
            $finish;
        end
    end

    wire unused_ops = ^{in_a, in_b};

    reg          busy_q;
    reg          load_q;
    reg [CW-1:0] count_q;
    reg          done_q;
    reg          norm_valid_q;
    reg          round_valid_q;
    reg          out_valid_q;
    wire         accept  = in_valid && !busy_q && !rst;
    wire         iterate = busy_q && !load_q;

    assign in_ready = !busy_q;

    always @(posedge clk) begin
        if (rst) begin
            busy_q        <= 1'b0;
            load_q        <= 1'b0;
            count_q       <= {CW{1'b0}};
            done_q        <= 1'b0;
            norm_valid_q  <= 1'b0;
            round_valid_q <= 1'b0;
            out_valid_q   <= 1'b0;
        end else begin
            load_q <= accept && (PRE != 0);
            if (accept) begin
                busy_q  <= 1'b1;
                count_q <= {CW{1'b0}};
            end else if (iterate) begin
                busy_q  <= (count_q != LAST);
                count_q <= count_q + 1'b1;
            end
            done_q        <= iterate && (count_q == LAST);
            norm_valid_q  <= done_q;
            round_valid_q <= (NORM_REG != 0) ? norm_valid_q : done_q;
            out_valid_q   <= (ROUND_REG != 0) ? round_valid_q :
                             (NORM_REG != 0) ? norm_valid_q : done_q;
        end
    end

    assign out_valid = out_valid_q;

endmodule
/* verilator lint_on UNDRIVEN */

`resetall
