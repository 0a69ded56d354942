// IEEE-754 binary32 adder / subtracter, fully pipelined (one operation per clock),
// round to nearest even, subnormal inputs and outputs exact (gradual underflow).
//
// Interface: in_sub = 1 computes a - b, 0 computes a + b. out_valid is in_valid delayed
// by exactly C_LATENCY clocks; out_result and out_flags belong to the operation issued
// C_LATENCY clocks before. There is no back-pressure. rst clears the valid pipeline
// only (data registers have no reset); an operation offered in a reset clock is dropped.
//
// out_flags = {invalid, divide-by-zero (always 0), overflow, underflow, inexact}
// (SoftFloat / TestFloat order and bit values 16/8/4/2/1). Underflow is never raised:
// a sum below 2^-126 in magnitude is a multiple of 2^-149 and so exact. Any NaN result
// is the quiet NaN 0x7FC00000; a signalling NaN input and Inf - Inf raise invalid.
// An exact zero sum of operands of opposite effective signs is +0; (-0) + (-0) = -0.
//
// Datapath, six combinational steps; C_LATENCY picks which of them end in a register
// (the last one always does):
//   A   unpack, classify, compare magnitudes, swap so that |x| >= |y|, exponent
//       difference (both differences in parallel with the compare, then selected)
//   B   align y: right shift by the exponent difference into 24 + guard + round bits
//       and a sticky bit (the OR of everything shifted out)
//   C   add or subtract the 27-bit significands (x - y >= 0 by the swap); in parallel,
//       a one-hot mask at the bit where the exponent would reach 1
//   D1  leading-zero count of the sum ORed with that mask: the count is limited so the
//       exponent stays >= 1 (subnormal) without a compare after it
//   D2  normalising shift (left by that count, or right by 1 on a carry out)
//   E   rounding increment (carry into the exponent field), overflow, special values
//   C_LATENCY  registers after
//       6      A B C D1 D2 E
//       5      A B   D1 D2 E
//       4      A B   D1    E
//       3        B   D1    E
//       2          C       E
//       1                  E
// (measured area and post-route clock: `ncu area`, `ncu timing`)
// Default C_LATENCY = 6 (every step in a clock of its own: the fastest clock).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp32_addsub #(
    // pipeline depth in clocks, 1 to 6 (see the table above); default 6
    parameter integer C_LATENCY = 6
) (
    input  wire        clk,
    input  wire        rst,

    // operation in
    input  wire        in_valid,
    input  wire [31:0] in_a,
    input  wire [31:0] in_b,
    input  wire        in_sub,

    // result out, C_LATENCY clocks later
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    // ---------------------------------------------------------------- parameters
    // bit k: step k (A=0, B, C, D1, D2, E=5) ends in a register
    localparam [5:0] REGS = (C_LATENCY == 6) ? 6'b111111 :
                            (C_LATENCY == 5) ? 6'b111011 :
                            (C_LATENCY == 4) ? 6'b101011 :
                            (C_LATENCY == 3) ? 6'b101010 :
                            (C_LATENCY == 2) ? 6'b100100 : 6'b100000;

    initial begin
        if (C_LATENCY < 1 || C_LATENCY > 6) begin
            $display("fp32_addsub: C_LATENCY = %0d, must be 1..6", C_LATENCY);
            $finish;
        end
    end

    // ---------------------------------------------------------------- valid pipeline
    fp_valid_pipe #(.C_LATENCY(C_LATENCY)) u_valid (
        .clk(clk), .rst(rst), .in_valid(in_valid), .out_valid(out_valid));

    // ---------------------------------------------------------------- A: unpack, swap
    wire        a_sign = in_a[31];
    wire        b_sign = in_b[31] ^ in_sub;       // effective sign of the second operand
    wire [7:0]  a_exp  = in_a[30:23];
    wire [7:0]  b_exp  = in_b[30:23];
    wire        a_frac_zero = (in_a[22:0] == 23'd0);
    wire        b_frac_zero = (in_b[22:0] == 23'd0);
    wire        a_inf  = (a_exp == 8'hFF) && a_frac_zero;
    wire        b_inf  = (b_exp == 8'hFF) && b_frac_zero;
    wire        a_nan  = (a_exp == 8'hFF) && !a_frac_zero;
    wire        b_nan  = (b_exp == 8'hFF) && !b_frac_zero;
    wire        a_snan = a_nan && !in_a[22];
    wire        b_snan = b_nan && !in_b[22];
    wire        a_eff_sub = a_sign ^ b_sign;
    wire        a_inf_inf = a_inf && b_inf && a_eff_sub;
    wire        a_spec_nan = a_nan || b_nan || a_inf_inf;
    wire        a_spec_inv = a_snan || b_snan || a_inf_inf;
    wire        a_spec_inf = a_inf || b_inf;
    wire        a_inf_sign = a_inf ? a_sign : b_sign;

    // x is the operand of larger magnitude (ties: a)
    wire        a_swap   = (in_a[30:0] < in_b[30:0]);
    wire [22:0] a_x      = a_swap ? in_b[22:0] : in_a[22:0];
    wire [22:0] a_y      = a_swap ? in_a[22:0] : in_b[22:0];
    wire        a_x_sign = a_swap ? b_sign : a_sign;
    // exponents with subnormals at 1 (ex >= ey after the swap); both differences are
    // computed before the swap is known, each saturated at 31 (a shift of 26 or more
    // moves everything into the sticky bit: 5 bits of shift amount instead of 8, which
    // the Spartan-3 mapping of the alignment shifter pays for in wide multiplexers)
    wire        a_a_zero = (a_exp == 8'd0);
    wire        a_b_zero = (b_exp == 8'd0);
    wire [7:0]  a_ea = {a_exp[7:1], a_exp[0] | a_a_zero};
    wire [7:0]  a_eb = {b_exp[7:1], b_exp[0] | a_b_zero};
    wire [7:0]  a_d_ab = a_ea - a_eb;
    wire [7:0]  a_d_ba = a_eb - a_ea;
    wire [4:0]  a_s_ab = a_d_ab[4:0] | {5{|a_d_ab[7:5]}};
    wire [4:0]  a_s_ba = a_d_ba[4:0] | {5{|a_d_ba[7:5]}};
    wire [4:0]  a_shr  = a_swap ? a_s_ba : a_s_ab;
    wire [7:0]  a_ex   = a_swap ? a_eb : a_ea;
    wire        a_ex_zero = a_swap ? a_b_zero : a_a_zero;
    wire        a_ey_zero = a_swap ? a_a_zero : a_b_zero;
    wire [23:0] a_mx = {!a_ex_zero, a_x[22:0]};
    wire [23:0] a_my = {!a_ey_zero, a_y[22:0]};

    // ------------------------------------------------ A -> B (optional register)
    localparam integer WA = 6 + 8 + 5 + 24 + 24;
    wire [WA-1:0] sa_d = {a_spec_nan, a_spec_inv, a_spec_inf, a_inf_sign, a_x_sign,
                          a_eff_sub, a_ex, a_shr, a_mx, a_my};
    wire [WA-1:0] sa;

    fp_stage #(.C_WIDTH(WA), .C_REG(REGS[0] ? 1 : 0)) u_sa (
        .clk(clk), .in_d(sa_d), .out_q(sa));

    wire [5:0]  b_pass    = sa[WA-1 -: 6];       // {nan, inv, inf, inf sign, x sign, eff sub}
    wire [7:0]  b_ex      = sa[53 +: 8];
    wire [4:0]  b_shr     = sa[48 +: 5];
    wire [23:0] b_mx      = sa[24 +: 24];
    wire [23:0] b_my      = sa[0 +: 24];

    // ---------------------------------------------------------------- B: align
    // {my, guard, round} shifted right by the exponent difference (saturated at 31); 26
    // and more: everything goes to the sticky bit
    wire [25:0] b_y26   = {b_my, 2'b00};
    wire [25:0] b_ys    = b_y26 >> b_shr;
    wire [25:0] b_mask  = ~({26{1'b1}} << b_shr);
    wire        b_stick = |(b_y26 & b_mask);
    wire [26:0] b_y27   = {b_ys, b_stick};
    wire [26:0] b_x27   = {b_mx, 3'b000};

    localparam integer WB = 6 + 8 + 27 + 27;
    wire [WB-1:0] sb_d = {b_pass, b_ex, b_x27, b_y27};
    wire [WB-1:0] sb;

    fp_stage #(.C_WIDTH(WB), .C_REG(REGS[1] ? 1 : 0)) u_sb (
        .clk(clk), .in_d(sb_d), .out_q(sb));

    wire [5:0]  c_pass    = sb[WB-1 -: 6];
    wire        c_eff_sub = sb[WB-6];
    wire [7:0]  c_ex      = sb[54 +: 8];
    wire [26:0] c_x27     = sb[27 +: 27];
    wire [26:0] c_y27     = sb[0 +: 27];

    // ---------------------------------------------------------------- C: add / subtract
    // [27] carry, [26:3] significand, [2] guard, [1] round, [0] sticky
    wire [27:0] c_sum = c_eff_sub ? ({1'b0, c_x27} - {1'b0, c_y27}) :
                                    ({1'b0, c_x27} + {1'b0, c_y27});
    // the left shift may be at most ex - 1 (then the exponent is 1: subnormal): a 1 at
    // sum bit 26 - (ex - 1) stops the count there (no bit when ex - 1 > 26)
    wire [7:0]  c_room  = c_ex - 8'd1;
    wire [26:0] c_limit = (c_room > 8'd26) ? 27'd0 : (27'h400_0000 >> c_room[4:0]);

    localparam integer WC = 6 + 8 + 28 + 27;
    wire [WC-1:0] sc_d = {c_pass, c_ex, c_sum, c_limit};
    wire [WC-1:0] sc;

    fp_stage #(.C_WIDTH(WC), .C_REG(REGS[2] ? 1 : 0)) u_sc (
        .clk(clk), .in_d(sc_d), .out_q(sc));

    wire [4:0]  d_pass    = sc[WC-1 -: 5];      // {nan, inv, inf, inf sign, x sign}
    wire        d_eff_sub = sc[WC-6];
    wire [7:0]  d_ex      = sc[55 +: 8];
    wire [27:0] d_sum     = sc[27 +: 28];
    wire [26:0] d_limit   = sc[0 +: 27];

    // ---------------------------------------------------------------- D1: count
    wire [4:0]  d_lz;

    // left shift = leading zeros, at most ex - 1 (the limit bit)
    lzc #(.C_WIDTH(27), .C_COUNT_WIDTH(5)) u_lzc (
        .in_data(d_sum[26:0] | d_limit), .out_count(d_lz));

    wire [4:0]  d_shl  = d_lz;
    wire        d_zero = (d_sum == 28'd0);
    // sign of an exact zero: -0 only for (-0) + (-0), i.e. when nothing was subtracted
    wire        d_sign = d_zero ? (d_pass[0] && !d_eff_sub) : d_pass[0];

    localparam integer WD1 = 6 + 8 + 28 + 5;
    wire [WD1-1:0] sd1_d = {d_pass[4:1], d_sign, d_zero, d_ex, d_sum, d_shl};
    wire [WD1-1:0] sd1;

    fp_stage #(.C_WIDTH(WD1), .C_REG(REGS[3] ? 1 : 0)) u_sd1 (
        .clk(clk), .in_d(sd1_d), .out_q(sd1));

    wire [4:0]  n_pass = sd1[WD1-1 -: 5];      // {nan, inv, inf, inf sign, sign}
    wire        n_zero = sd1[WD1-6];
    wire [7:0]  n_ex   = sd1[33 +: 8];
    wire [27:0] n_sum  = sd1[5 +: 28];
    wire [4:0]  n_shl  = sd1[0 +: 5];

    // ---------------------------------------------------------------- D2: normalise
    wire [26:0] n_left  = n_sum[26:0] << n_shl;
    wire [26:0] n_norm  = n_sum[27] ? {n_sum[27:2], n_sum[1] | n_sum[0]} : n_left;
    // exponent field minus the hidden bit (which the packing adds back): 0 .. 254
    wire [7:0]  n_epk   = n_zero    ? 8'd0 :
                          n_sum[27] ? n_ex : n_ex - 8'd1 - {3'b000, n_shl};

    localparam integer WD2 = 5 + 8 + 27;
    wire [WD2-1:0] sd2_d = {n_pass, n_epk, n_norm};
    wire [WD2-1:0] sd2;

    fp_stage #(.C_WIDTH(WD2), .C_REG(REGS[4] ? 1 : 0)) u_sd2 (
        .clk(clk), .in_d(sd2_d), .out_q(sd2));

    wire        e_nan      = sd2[WD2-1];
    wire        e_inv      = sd2[WD2-2];
    wire        e_inf      = sd2[WD2-3];
    wire        e_inf_sign = sd2[WD2-4];
    wire        e_sign     = sd2[WD2-5];
    wire [7:0]  e_epk      = sd2[27 +: 8];
    wire [26:0] e_norm     = sd2[0 +: 27];

    // ---------------------------------------------------------------- E: round, pack
    wire        e_guard    = e_norm[2];
    wire        e_sticky   = e_norm[1] | e_norm[0];
    wire        e_round_up = e_guard && (e_sticky || e_norm[3]);
    wire        e_inexact  = e_guard || e_sticky;
    wire [30:0] e_packed   = {e_epk, 23'd0} + {7'd0, e_norm[26:3]} + {30'd0, e_round_up};
    // overflow = exponent field epk + hidden bit + carry of the rounding >= 255, from
    // the operands beside the adder rather than after it (epk <= 254)
    wire        e_carry    = e_round_up && (&e_norm[25:3]);
    wire        e_ovf      = ((e_epk == 8'd254) && (e_norm[26] || e_carry)) ||
                             ((e_epk == 8'd253) && e_norm[26] && e_carry);

    reg [31:0] e_result;
    reg [4:0]  e_flags;

    always @* begin
        if (e_nan) begin
            e_result = 32'h7FC00000;
            e_flags  = {e_inv, 4'b0000};
        end else if (e_inf) begin
            e_result = {e_inf_sign, 31'h7F800000};
            e_flags  = 5'b00000;
        end else if (e_ovf) begin
            e_result = {e_sign, 31'h7F800000};
            e_flags  = 5'b00101;
        end else begin
            e_result = {e_sign, e_packed[30:0]};
            e_flags  = {4'b0000, e_inexact};
        end
    end

    reg [31:0] result_q;
    reg [4:0]  flags_q;

    always @(posedge clk) begin
        result_q <= e_result;
        flags_q  <= e_flags;
    end

    assign out_result = result_q;
    assign out_flags  = flags_q;

endmodule

`resetall
