// Multiply-accumulate array of dwt_db5_pipeline: C_MACS signed products of a data word
// and an 18-bit constant per cycle, summed, and accumulated over the phases of one dot
// product (in_first .. in_last, issued on consecutive enabled cycles) on top of a bias
// given with the first phase (the caller's rounding constant, so no adder follows).
//
// Pipeline (every register advances only when en = 1, so a stall freezes it whole):
//   operands -> partial products -> products -> adder tree ($clog2(C_MACS) levels of
//   two-input adders, a register after each inner level) -> sum -> accumulator.
// Latency from in_valid to out_valid: 5 + max($clog2(C_MACS) - 1, 0) enabled cycles. The registered tree keeps Yosys from
// merging the sum of products into one $macc cell, which it would build from LUTs
// (about 2,000 LUTs for 10 products of 45 bits instead of 9 carry chains of 45), and
// every adder's register sits in the slices of its own LUTs.
// out_valid is high for one enabled cycle per dot product, with the sum on out_acc and
// the tag given with its last phase (in_last). Sums wrap modulo 2^(C_DW + C_CW): exact
// whenever the final sum fits, which the caller guarantees.
// A C_DW x 18 product is one MULT18X18 for C_DW <= 18 and two (a 17-bit unsigned low
// part and a signed high part, added a stage later) for C_DW <= 35.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_mac #(
    // multipliers (products per cycle)
    parameter integer C_MACS = 10,
    // data operand width, 2..35
    parameter integer C_DW   = 27,
    // coefficient width, 18 (one MULT18X18 input)
    parameter integer C_CW   = 18,
    // width of the tag carried along with each operation
    parameter integer C_TW   = 16
) (
    input  wire                   clk,
    input  wire                   rst,
    input  wire                   en,

    // one phase of a dot product
    input  wire                   in_valid,
    input  wire                   in_first,
    input  wire                   in_last,
    input  wire [C_MACS*C_DW-1:0] in_data,
    input  wire [C_MACS*C_CW-1:0] in_coef,
    // added once, with the first phase
    input  wire [C_DW+C_CW-1:0]   in_bias,
    input  wire [C_TW-1:0]        in_tag,

    // a finished dot product
    output wire                   out_valid,
    output wire [C_DW+C_CW-1:0]   out_acc,
    output wire [C_TW-1:0]        out_tag,
    // an operation is somewhere in the pipeline
    output wire                   busy
);

    initial begin
        if (C_MACS < 1) begin
            $display("dwt_mac: C_MACS = %0d, must be >= 1", C_MACS);
            $finish;
        end
        if (C_DW < 2 || C_DW > 35) begin
            $display("dwt_mac: C_DW = %0d, must be 2..35", C_DW);
            $finish;
        end
    end

    // products, sums and the accumulator: C_AW bits, modulo 2^C_AW
    localparam integer C_AW   = C_DW + C_CW;
    localparam integer LEVELS = $clog2(C_MACS);               // adder levels
    localparam integer DL     = (LEVELS > 1) ? LEVELS - 1 : 0; // registered inner levels
    localparam integer KW     = 2 + C_TW + C_AW;              // first, last, tag, bias

    // partial sums at tree level lv
    function integer nodes(input integer lv);
        nodes = (C_MACS + (1 << lv) - 1) >> lv;
    endfunction

    // ---------------------------------------------------------------- stage 1: operands
    reg [C_MACS*C_DW-1:0] a_q;
    reg [C_MACS*C_CW-1:0] c_q;
    reg [KW-1:0]          k1_q;
    reg                   v1_q;

    // ---------------------------------------------------------------- stage 2: partial products
    // one 18 x 18 multiplier per partial product, between registers (the MULT18X18D's
    // input and output registers): for C_DW > 18 the low 17 data bits (unsigned) and
    // the signed high part separately, added in stage 3
    localparam integer LW  = 17 + C_CW;                      // low partial product
    localparam integer HDW = (C_DW > 18) ? C_DW - 17 : C_DW;  // data bits of the high part
    localparam integer HPW = HDW + C_CW;                      // high partial product
    reg [C_MACS*HPW-1:0]  ph_q;
    reg [KW-1:0]          kp_q;
    reg                   vp_q;

    // ---------------------------------------------------------------- stage 3: products
    reg [C_MACS*C_AW-1:0] p_q;
    reg [KW-1:0]          k2_q;
    reg                   v2_q;
    wire [C_MACS*C_AW-1:0] p_d;

    genvar m;
    generate
        for (m = 0; m < C_MACS; m = m + 1) begin : g_mul
            wire signed [C_CW-1:0] c = c_q[m*C_CW +: C_CW];
            always @(posedge clk) begin
                if (en) begin
                    ph_q[m*HPW +: HPW] <= $signed(a_q[m*C_DW+C_DW-HDW +: HDW]) * c;
                end
            end
            if (C_DW > 18) begin : g_split
                reg [LW-1:0] pl_q;
                always @(posedge clk) begin
                    if (en) begin
                        pl_q <= $signed({1'b0, a_q[m*C_DW +: 17]}) * c;
                    end
                end
                // HPW + 17 = C_AW: the high part shifted needs no extension
                assign p_d[m*C_AW +: C_AW] = {ph_q[m*HPW +: HPW], 17'd0} +
                                             {{(C_AW-LW){pl_q[LW-1]}}, pl_q};
            end else begin : g_one
                assign p_d[m*C_AW +: C_AW] = ph_q[m*HPW +: HPW];
            end
        end
    endgenerate

    // ---------------------------------------------------------------- adder tree
    // level 0: the products; level lv: pairs of level lv - 1 added, registered for
    // 1 <= lv < LEVELS; the last level feeds the sum register
    genvar lv, e;
    generate
        for (lv = 0; lv <= LEVELS; lv = lv + 1) begin : g_level
            wire [nodes(lv)*C_AW-1:0] sums;   // this level's sums
            wire [nodes(lv)*C_AW-1:0] out;    // as the next level sees them
            if (lv == 0) begin : g_in
                assign sums = p_q;
            end else begin : g_add
                for (e = 0; e < nodes(lv); e = e + 1) begin : g_node
                    if (2 * e + 1 < nodes(lv - 1)) begin : g_two
                        assign sums[e*C_AW +: C_AW] = g_level[lv-1].out[2*e*C_AW +: C_AW] +
                                                      g_level[lv-1].out[(2*e+1)*C_AW +: C_AW];
                    end else begin : g_one
                        assign sums[e*C_AW +: C_AW] = g_level[lv-1].out[2*e*C_AW +: C_AW];
                    end
                end
            end
            if (lv >= 1 && lv < LEVELS) begin : g_reg
                reg [nodes(lv)*C_AW-1:0] sums_q;
                always @(posedge clk) begin
                    if (en) begin
                        sums_q <= sums;
                    end
                end
                assign out = sums_q;
            end else begin : g_comb
                assign out = sums;
            end
        end
    endgenerate

    // control alongside the registered tree levels
    wire [KW-1:0] kt;
    wire          vt;
    wire          vt_busy;
    generate
        if (DL > 0) begin : g_delay
            reg [KW*DL-1:0] k_q;
            reg [DL-1:0]    v_q;
            integer         d;
            always @(posedge clk) begin
                if (en) begin
                    k_q[0 +: KW] <= k2_q;
                    for (d = 1; d < DL; d = d + 1) begin
                        k_q[d*KW +: KW] <= k_q[(d-1)*KW +: KW];
                    end
                end
            end
            always @(posedge clk) begin
                if (rst) begin
                    v_q <= {DL{1'b0}};
                end else if (en) begin
                    v_q[0] <= v2_q;
                    for (d = 1; d < DL; d = d + 1) begin
                        v_q[d] <= v_q[d-1];
                    end
                end
            end
            assign kt      = k_q[(DL-1)*KW +: KW];
            assign vt      = v_q[DL-1];
            assign vt_busy = |v_q;
        end else begin : g_nodelay
            assign kt      = k2_q;
            assign vt      = v2_q;
            assign vt_busy = 1'b0;
        end
    endgenerate

    // ---------------------------------------------------------------- stage 3: sum
    reg [C_AW-1:0]        s_q;
    reg [KW-1:0]          k3_q;
    reg                   v3_q;

    // ---------------------------------------------------------------- stage 4: accumulator
    reg [C_AW-1:0]        acc_q;
    reg [C_TW-1:0]        t4_q;
    reg                   v4_q;

    wire                  f3 = k3_q[KW-1];
    wire                  l3 = k3_q[KW-2];
    wire [C_TW-1:0]       t3 = k3_q[C_AW +: C_TW];
    wire [C_AW-1:0]       b3 = k3_q[C_AW-1:0];
    wire [C_AW-1:0]       acc_d = (f3 ? b3 : acc_q) + s_q;

    // data registers: no reset needed (the valid bits say what they hold)
    always @(posedge clk) begin
        if (en) begin
            a_q  <= in_data;
            c_q  <= in_coef;
            k1_q <= {in_first, in_last, in_tag, in_bias};
            kp_q <= k1_q;
            p_q  <= p_d;
            k2_q <= kp_q;
            s_q  <= g_level[LEVELS].out;
            k3_q <= kt;
            if (v3_q) begin
                acc_q <= acc_d;
            end
            if (v3_q && l3) begin
                t4_q <= t3;
            end
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            v1_q <= 1'b0;
            vp_q <= 1'b0;
            v2_q <= 1'b0;
            v3_q <= 1'b0;
            v4_q <= 1'b0;
        end else if (en) begin
            v1_q <= in_valid;
            vp_q <= v1_q;
            v2_q <= vp_q;
            v3_q <= vt;
            v4_q <= v3_q && l3;
        end
    end

    assign out_valid  = v4_q;
    assign out_acc    = acc_q;
    assign out_tag    = t4_q;
    assign busy       = v1_q || vp_q || v2_q || vt_busy || v3_q || v4_q;

endmodule

`resetall
