// Delay line: out_q is in_d delayed by exactly C_DELAY clocks (C_DELAY = 0: a wire).
// The one description of the shift registers that hand-written pipelines use to keep
// side information (valid bits, tags, addresses) aligned with a datapath of known
// latency. With C_RESET = 1 a synchronous reset clears every stage (for valid bits);
// with 0 the stages have no reset (data: synthesis may map them to SRLs).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module delay_line #(
    // width of the delayed bundle in bits, >= 1
    parameter integer C_WIDTH = 1,
    // delay in clocks, >= 0
    parameter integer C_DELAY = 1,
    // 1: rst clears every stage (valid bits), 0: no reset (data)
    parameter integer C_RESET = 0
) (
    input  wire               clk,
    input  wire               rst,
    input  wire [C_WIDTH-1:0] in_d,
    output wire [C_WIDTH-1:0] out_q
);

    initial begin
        if (C_WIDTH < 1 || C_DELAY < 0 || (C_RESET != 0 && C_RESET != 1)) begin
            $display("delay_line: C_WIDTH = %0d (>= 1), C_DELAY = %0d (>= 0), C_RESET = %0d (0 or 1)",
                     C_WIDTH, C_DELAY, C_RESET);
            $finish;
        end
    end

    generate
        if (C_DELAY == 0) begin : g_wire
            assign out_q = in_d;
            wire unused = ^{clk, rst};
        end else begin : g_shift
            // stage k holds in_d delayed by k + 1 clocks
            reg  [C_WIDTH*C_DELAY-1:0] stage_q;
            wire [C_WIDTH*(C_DELAY+1)-1:0] chain = {stage_q, in_d};

            always @(posedge clk) begin
                if (C_RESET != 0 && rst) begin
                    stage_q <= {(C_WIDTH*C_DELAY){1'b0}};
                end else begin
                    stage_q <= chain[C_WIDTH*C_DELAY-1:0];
                end
            end

            assign out_q = chain[C_WIDTH*(C_DELAY+1)-1 -: C_WIDTH];
        end
    endgenerate

endmodule

`resetall
