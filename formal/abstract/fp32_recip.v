// Abstract fp32_recip for the framing proofs (formal/*.sby read it instead of
// hdl/fp/fp32_recip.v): the same module name, parameters and ports, and the real
// unit's control (busy from acceptance to the last iteration, so in_ready and the
// out_valid clock, C_LATENCY clocks after acceptance, are exact), with the result and
// flags left undriven, so the proof script (setundef -undriven -anyseq) makes them free
// in every clock: the proof holds for any arithmetic.
//
// Interface and parameters: as hdl/fp/fp32_recip.v (docs/design.md §3.4).

`resetall
`timescale 1ns / 1ps
`default_nettype none

// the results are left undriven on purpose (free in the proof)
/* verilator lint_off UNDRIVEN */
module fp32_recip #(
    // quotient bits per clock: 1, 2 or 4
    parameter integer C_RADIX_BITS = 2,
    // clocks from acceptance to result: ceil(27 / C_RADIX_BITS) + 2 or + 3
    parameter integer C_LATENCY = 16
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        in_valid,
    output wire        in_ready,
    input  wire [31:0] in_x,
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    localparam integer K  = C_RADIX_BITS;
    localparam integer IT = (K >= 1) ? (27 + K - 1) / K : 27;
    localparam integer CW = $clog2(IT + 1);
    localparam [CW-1:0] LAST = IT[CW-1:0];
    localparam integer PACK_REG = (C_LATENCY == IT + 3) ? 1 : 0;

    initial begin
        if (K != 1 && K != 2 && K != 4) begin
            $display("fp32_recip: C_RADIX_BITS = %0d, must be 1, 2 or 4", C_RADIX_BITS);
            $finish;
        end
        if (C_LATENCY != IT + 2 && C_LATENCY != IT + 3) begin
            $display("fp32_recip: C_LATENCY = %0d, must be %0d or %0d for C_RADIX_BITS = %0d",
                     C_LATENCY, IT + 2, IT + 3, C_RADIX_BITS);
            $finish;
        end
    end

    wire unused_x = ^in_x;

    reg          busy_q;
    reg [CW-1:0] count_q;
    reg          round_q;
    reg          pack_q;
    reg          out_valid_q;

    assign in_ready = !busy_q;
    wire   accept   = in_valid && !busy_q;

    always @(posedge clk) begin
        if (rst) begin
            busy_q      <= 1'b0;
            count_q     <= {CW{1'b0}};
            round_q     <= 1'b0;
            pack_q      <= 1'b0;
            out_valid_q <= 1'b0;
        end else begin
            round_q     <= busy_q && (count_q == LAST - 1'b1);
            pack_q      <= round_q;
            out_valid_q <= (PACK_REG != 0) ? pack_q : round_q;
            if (accept) begin
                busy_q  <= 1'b1;
                count_q <= {CW{1'b0}};
            end else if (busy_q) begin
                count_q <= count_q + 1'b1;
                if (count_q == LAST - 1'b1) begin
                    busy_q <= 1'b0;
                end
            end
        end
    end

    assign out_valid = out_valid_q;

endmodule
/* verilator lint_on UNDRIVEN */

`resetall
