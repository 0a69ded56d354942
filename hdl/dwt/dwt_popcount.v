// Population count as a balanced adder tree ($clog2(C_N) adder levels), for the median
// selection of dwt_db5_pipeline. Level 0 is the C_N input bits; level lv holds
// ceil(C_N / 2^lv) partial sums of lv + 1 bits, each the sum of two nodes of level
// lv - 1; the one node of the top level is the count.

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

    localparam integer LEVELS = $clog2(C_N);

    initial begin
        if (C_N < 2) begin
            $display("dwt_popcount: C_N = %0d, must be >= 2", C_N);
            $finish;
        end
        if (C_CW != LEVELS + 1) begin
            $display("dwt_popcount: C_CW = %0d, must be $clog2(C_N) + 1 = %0d", C_CW, LEVELS + 1);
            $finish;
        end
    end

    // partial sums at level lv
    function integer nodes(input integer lv);
        nodes = (C_N + (1 << lv) - 1) >> lv;
    endfunction

    genvar lv, e;
    generate
        for (lv = 0; lv <= LEVELS; lv = lv + 1) begin : g_level
            wire [nodes(lv)*(lv+1)-1:0] sums;
            if (lv == 0) begin : g_in
                assign sums = bits;
            end else begin : g_add
                for (e = 0; e < nodes(lv); e = e + 1) begin : g_node
                    if (2 * e + 1 < nodes(lv - 1)) begin : g_two
                        assign sums[e*(lv+1) +: lv+1] =
                            {1'b0, g_level[lv-1].sums[2*e*lv +: lv]} +
                            {1'b0, g_level[lv-1].sums[(2*e+1)*lv +: lv]};
                    end else begin : g_one
                        assign sums[e*(lv+1) +: lv+1] = {1'b0, g_level[lv-1].sums[2*e*lv +: lv]};
                    end
                end
            end
        end
    endgenerate

    assign count = g_level[LEVELS].sums;

endmodule

`resetall
