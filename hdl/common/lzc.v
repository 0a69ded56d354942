// Leading-zero counter, combinational, as a radix-4 tree: three levels of "first of
// four" selections (about 5 LUT levels on a 4-input-LUT FPGA for up to 64 bits).
//
// out_count = number of zeros above the most significant 1 of in_data; C_WIDTH when
// in_data is 0. The input is padded at the bottom to 64 bits with ones (the padding
// folds away in synthesis), so the count saturates at C_WIDTH.
// Written as one small vector per tree level rather than a loop or one vector for all
// nodes: Icarus re-evaluates a part-assigned vector as a whole, and those forms made
// the whole multiplier simulate 4 to 30 times slower.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module lzc #(
    // width of the counted vector, 2 to 64
    parameter integer C_WIDTH = 24,
    // width of out_count; must hold C_WIDTH
    parameter integer C_COUNT_WIDTH = 5
) (
    input  wire [C_WIDTH-1:0]       in_data,
    output wire [C_COUNT_WIDTH-1:0] out_count
);

    initial begin
        if (C_WIDTH < 2 || C_WIDTH > 64) begin
            $display("lzc: C_WIDTH = %0d, must be 2..64", C_WIDTH);
            $finish;
        end
        if ((1 << C_COUNT_WIDTH) <= C_WIDTH || C_COUNT_WIDTH > 7) begin
            $display("lzc: C_COUNT_WIDTH = %0d must hold %0d and be at most 7",
                     C_COUNT_WIDTH, C_WIDTH);
            $finish;
        end
    end

    wire [63:0] x;
    generate
        if (C_WIDTH < 64) begin : g_pad
            assign x = {in_data, {(64-C_WIDTH){1'b1}}};
        end else begin : g_nopad
            assign x = in_data;
        end
    endgenerate

    // level 1: 16 groups of 4 bits (group 15 is the most significant)
    wire [15:0] any1;
    wire [31:0] cnt1;
    // level 2: 4 groups of 16 bits
    wire [3:0]  any2;
    wire [15:0] cnt2;

    genvar g;
    generate
        for (g = 0; g < 16; g = g + 1) begin : g_l1
            wire [3:0] q = x[4*g +: 4];
            assign any1[g] = |q;
            assign cnt1[2*g +: 2] = q[3] ? 2'd0 : q[2] ? 2'd1 : q[1] ? 2'd2 : 2'd3;
        end
        for (g = 0; g < 4; g = g + 1) begin : g_l2
            wire [3:0] v = any1[4*g +: 4];
            wire [7:0] c = cnt1[8*g +: 8];
            assign any2[g] = |v;
            assign cnt2[4*g +: 4] = v[3] ? {2'd0, c[7:6]} : v[2] ? {2'd1, c[5:4]} :
                                    v[1] ? {2'd2, c[3:2]} : {2'd3, c[1:0]};
        end
    endgenerate

    wire [5:0] root = any2[3] ? {2'd0, cnt2[15:12]} : any2[2] ? {2'd1, cnt2[11:8]} :
                      any2[1] ? {2'd2, cnt2[7:4]} : {2'd3, cnt2[3:0]};
    wire [6:0] count = (any2 != 4'd0) ? {1'b0, root} : 7'd64;

    // (the padding keeps count <= C_WIDTH; the saturation only makes that visible)
    generate
        if (C_COUNT_WIDTH < 7) begin : g_narrow
            assign out_count = (count[6:C_COUNT_WIDTH] != 0) ? {C_COUNT_WIDTH{1'b1}} :
                                                               count[C_COUNT_WIDTH-1:0];
        end else begin : g_full
            assign out_count = count;
        end
    endgenerate

endmodule

`resetall
