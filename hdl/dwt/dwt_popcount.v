// Population count for the median selection of dwt_db5_pipeline: the input bits in
// groups of three, each summed by a full adder (two LUTs, no carry chain), then a
// balanced adder tree over the group sums ($clog2(ceil(C_N / 3)) adder levels). Level
// 0 holds ceil(C_N / 3) sums of 2 bits; level lv holds ceil(nodes / 2^lv) partial sums
// of lv + 2 bits, each the sum of two nodes of level lv - 1; the one node of the top
// level, zero-extended, is the count.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_popcount #(
    // number of input bits, >= 2
    parameter integer C_N  = 42,
    // width of the count: $clog2(C_N) + 1
    parameter integer C_CW = 7
) (
    input  wire [C_N-1:0]  bits,
    output wire [C_CW-1:0] count
);

    localparam integer G      = (C_N + 2) / 3;       // groups of three bits
    localparam integer LEVELS = $clog2(G);           // adder levels over the groups
    localparam integer TW     = LEVELS + 2;          // width of the tree's result

    initial begin
        if (C_N < 2) begin
            $display("dwt_popcount: C_N = %0d, must be >= 2", C_N);
            $finish;
        end
        if (C_CW != $clog2(C_N) + 1) begin
            $display("dwt_popcount: C_CW = %0d, must be $clog2(C_N) + 1 = %0d", C_CW,
                     $clog2(C_N) + 1);
            $finish;
        end
    end

    // partial sums at level lv
    function integer nodes(input integer lv);
        nodes = (G + (1 << lv) - 1) >> lv;
    endfunction

    // the input padded to whole groups
    wire [3*G-1:0] in;

    genvar lv, e;
    generate
        if (3 * G > C_N) begin : g_pad
            assign in = {{(3*G-C_N){1'b0}}, bits};
        end else begin : g_whole
            assign in = bits;
        end
        for (lv = 0; lv <= LEVELS; lv = lv + 1) begin : g_level
            wire [nodes(lv)*(lv+2)-1:0] sums;
            if (lv == 0) begin : g_in
                for (e = 0; e < G; e = e + 1) begin : g_fa
                    wire a = in[3*e];
                    wire b = in[3*e+1];
                    wire c = in[3*e+2];
                    assign sums[2*e +: 2] = {(a & b) | (a & c) | (b & c), a ^ b ^ c};
                end
            end else begin : g_add
                for (e = 0; e < nodes(lv); e = e + 1) begin : g_node
                    if (2 * e + 1 < nodes(lv - 1)) begin : g_two
                        assign sums[e*(lv+2) +: lv+2] =
                            {1'b0, g_level[lv-1].sums[2*e*(lv+1) +: lv+1]} +
                            {1'b0, g_level[lv-1].sums[(2*e+1)*(lv+1) +: lv+1]};
                    end else begin : g_one
                        assign sums[e*(lv+2) +: lv+2] =
                            {1'b0, g_level[lv-1].sums[2*e*(lv+1) +: lv+1]};
                    end
                end
            end
        end
    endgenerate

    generate
        if (C_CW > TW) begin : g_ext
            assign count = {{(C_CW-TW){1'b0}}, g_level[LEVELS].sums};
        end else begin : g_fit
            assign count = g_level[LEVELS].sums[C_CW-1:0];
            // a count of C_N < 2^C_CW never sets the bits above
            if (TW > C_CW) begin : g_unused
                wire unused_top = ^g_level[LEVELS].sums[TW-1:C_CW];
            end
        end
    endgenerate

endmodule

`resetall
