// Final steps shared by fp32_mul and fp32_div: denormalise into the subnormal range,
// round to nearest even, pack, overflow, special values and exception flags.
//
// Input: a significand in_x of 26 bits whose leading 1 is bit 25 or bit 24, with the
// biased exponent in_exp of the bit-25 case (signed, may be < 1 or > 254; one less
// when in_x[25] = 0), and a sticky bit (OR of everything below in_x), or a special
// case. The 1-bit normalisation is done here: the shift amounts and exponents of both
// cases are computed from in_exp alone, in parallel with it. Output:
// combinational result and flags {invalid, divide-by-zero, overflow, underflow,
// inexact}. Underflow = tiny after rounding (as if the exponent range were unbounded)
// and inexact.
// Three steps; C_REG_NORM = 1 puts a register between the first two, C_REG = 1 one
// between the last two (the latency is the number of registers, 0 to 2 clocks):
//   0  1-bit normalisation, shift amount into the subnormal range (1 - exp,
//      saturated), packed exponent, tininess before rounding
//   1  right shift with sticky bit, rounding decision, tininess after rounding
//   2  rounding increment (the carry runs into the exponent field), overflow, selection

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp32_round #(
    // 1: register between the shift / decision step and the increment step
    parameter integer C_REG = 0,
    // 1: register between the normalisation step and the shift / decision step
    parameter integer C_REG_NORM = 0
) (
    input  wire               clk,

    // special results, each overriding what follows: NaN (with invalid or not),
    // Inf by division by zero, Inf, zero
    input  wire               in_nan,
    input  wire               in_invalid,
    input  wire               in_divzero,
    input  wire               in_inf,
    input  wire               in_zero,
    input  wire               in_sign,
    // finite nonzero result: in_x * 2^(in_exp - 127 - 25), in_x[25] or in_x[24] set
    input  wire signed [10:0] in_exp,
    input  wire [25:0]        in_x,
    input  wire               in_sticky,

    output reg  [31:0]        out_result,
    output reg  [4:0]         out_flags
);

    initial begin
        if ((C_REG != 0 && C_REG != 1) || (C_REG_NORM != 0 && C_REG_NORM != 1)) begin
            $display("fp32_round: C_REG = %0d, C_REG_NORM = %0d, must be 0 or 1", C_REG,
                     C_REG_NORM);
            $finish;
        end
    end

    // ---------------------------------------------------------------- 0: normalise
    // x: 24 significant bits and the guard bit
    wire        top    = in_x[25];
    wire [24:0] x      = top ? in_x[25:1] : in_x[24:0];
    wire        st_in  = in_sticky || (top && in_x[0]);
    // both cases from the exponent alone (off the significand's path), each straight
    // from in_exp (no subtraction feeds another): exponent e = in_exp (hi) or in_exp - 1
    // (lo); e < 1 is tiny before rounding; right shift 1 - e saturated at 31 (25 and
    // more: all of x goes to the sticky bit); exponent field minus the hidden bit e - 1
    wire        exp_neg = in_exp[10];
    wire        exp_0   = (in_exp == 11'sd0);
    wire        exp_1   = (in_exp == 11'sd1);
    wire        tiny_hi = exp_neg || exp_0;
    wire        tiny_lo = exp_neg || exp_0 || exp_1;
    // 1 - e > 31: in_exp < -30 (hi), in_exp < -29 (lo)
    wire        sat_hi  = (in_exp < -11'sd30);
    wire        sat_lo  = (in_exp < -11'sd29);
    wire [4:0]  d_hi    = 5'd1 - in_exp[4:0];
    wire [4:0]  d_lo    = 5'd2 - in_exp[4:0];
    wire [4:0]  shr_hi  = !tiny_hi ? 5'd0 : sat_hi ? 5'd31 : d_hi;
    wire [4:0]  shr_lo  = !tiny_lo ? 5'd0 : sat_lo ? 5'd31 : d_lo;
    wire [9:0]  epk_hi  = tiny_hi ? 10'd0 : in_exp[9:0] - 10'd1;
    wire [9:0]  epk_lo  = tiny_lo ? 10'd0 : in_exp[9:0] - 10'd2;

    wire        n_tiny_pre = top ? tiny_hi : tiny_lo;
    wire [4:0]  n_shr      = top ? shr_hi : shr_lo;
    // exponent field minus the hidden bit (which the packing adds back): 0 .. 1022
    wire [9:0]  n_epk      = top ? epk_hi : epk_lo;
    // tininess after rounding: a value in [2^-127, 2^-126) (e = 0) that rounds to
    // 2^-126 at 24-bit precision with an unbounded exponent is not tiny
    wire        n_e_zero   = top ? exp_0 : exp_1;

    localparam integer WN = 6 + 25 + 1 + 1 + 5 + 10 + 1;
    wire [WN-1:0] sn_d = {in_nan, in_invalid, in_divzero, in_inf, in_zero, in_sign, x, st_in,
                          n_tiny_pre, n_shr, n_epk, n_e_zero};
    wire [WN-1:0] sn;

    fp_stage #(.C_WIDTH(WN), .C_REG(C_REG_NORM)) u_stage_norm (
        .clk(clk), .in_d(sn_d), .out_q(sn));

    wire [5:0]  spec     = sn[WN-1 -: 6];
    wire [24:0] x1       = sn[18 +: 25];
    wire        st_in1   = sn[17];
    wire        tiny_pre = sn[16];
    wire [4:0]  shr      = sn[11 +: 5];
    wire [9:0]  epk      = sn[1 +: 10];
    wire        e_zero   = sn[0];

    // ---------------------------------------------------------------- 1: shift, decide
    wire [24:0] xs     = x1 >> shr;
    wire [24:0] mask   = ~({25{1'b1}} << shr);
    wire        lost   = |(x1 & mask);
    wire [23:0] sig    = xs[24:1];
    wire        guard  = xs[0];
    wire        sticky = st_in1 || lost;
    wire        round_up = guard && (sticky || sig[0]);
    wire        inexact  = guard || sticky;
    wire        carry_unb = e_zero && (&x1);
    wire        tiny = tiny_pre && !carry_unb;

    localparam integer W = 6 + 10 + 24 + 3;
    wire [W-1:0] s_d = {spec, epk, sig, round_up, inexact, tiny};
    wire [W-1:0] s;

    fp_stage #(.C_WIDTH(W), .C_REG(C_REG)) u_stage (.clk(clk), .in_d(s_d), .out_q(s));

    wire        r_nan      = s[W-1];
    wire        r_inv      = s[W-2];
    wire        r_dz       = s[W-3];
    wire        r_inf      = s[W-4];
    wire        r_zero     = s[W-5];
    wire        r_sign     = s[W-6];
    wire [9:0]  r_epk      = s[27 +: 10];
    wire [23:0] r_sig      = s[3 +: 24];
    wire        r_round_up = s[2];
    wire        r_inexact  = s[1];
    wire        r_tiny     = s[0];

    // ---------------------------------------------------------------- 2: round, pack
    wire [30:0] word = {r_epk[7:0], 23'd0} + {7'd0, r_sig} + {30'd0, r_round_up};
    // overflow = exponent field epk + hidden bit + carry of the rounding >= 255, from
    // the operands beside the adder rather than after it
    wire        carry = r_round_up && (&r_sig[22:0]);
    wire        ovf   = (r_epk >= 10'd255) ||
                        ((r_epk == 10'd254) && (r_sig[23] || carry)) ||
                        ((r_epk == 10'd253) && r_sig[23] && carry);

    always @* begin
        if (r_nan) begin
            out_result = 32'h7FC00000;
            out_flags  = {r_inv, 4'b0000};
        end else if (r_dz) begin
            out_result = {r_sign, 31'h7F800000};
            out_flags  = 5'b01000;
        end else if (r_inf) begin
            out_result = {r_sign, 31'h7F800000};
            out_flags  = 5'b00000;
        end else if (r_zero) begin
            out_result = {r_sign, 31'd0};
            out_flags  = 5'b00000;
        end else if (ovf) begin
            out_result = {r_sign, 31'h7F800000};
            out_flags  = 5'b00101;
        end else begin
            out_result = {r_sign, word[30:0]};
            out_flags  = {3'b000, r_tiny && r_inexact, r_inexact};
        end
    end

endmodule

`resetall
