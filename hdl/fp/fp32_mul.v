// IEEE-754 binary32 multiplier, fully pipelined (one operation per clock), round to
// nearest even, subnormal inputs and outputs exact (gradual underflow).
//
// Interface: out_valid is in_valid delayed by exactly C_LATENCY clocks; out_result and
// out_flags belong to the operation issued C_LATENCY clocks before. There is no
// back-pressure. rst clears the valid pipeline only (data registers have no reset).
//
// out_flags = {invalid, divide-by-zero (always 0 here), overflow, underflow, inexact}
// (SoftFloat / TestFloat order and bit values 16/8/4/2/1). Underflow = tiny after
// rounding and inexact (as x86 and SoftFloat's default). Any NaN result is the quiet
// NaN 0x7FC00000; a signalling NaN input, 0 * Inf and Inf * 0 raise invalid.
//
// Datapath, seven combinational steps; C_LATENCY picks which of them end in a register
// (the last one always does):
//   A1 unpack, classify, leading-zero count of a subnormal significand, exponent sum.
//      Only one operand goes through the normaliser (a if a is subnormal, else b): if
//      both are subnormal the product is below 2^-252 and only its being nonzero matters
//      (it rounds to 0, inexact).
//   A2 normalising shift of that significand, exponent minus the count
//   B  24x24 significand product as four partial products, one MULT18X18D each
//      (17x17, 17x7, 7x17, 7x7 unsigned, as the multipliers are 18x18 signed)
//   C  sum of the partial products (two 48-bit-wide carry-chain adds)
//   D0 1-bit normalisation, shift amount into the subnormal range, tininess before
//      rounding (first step of fp32_round)
//   D  right shift with sticky bit, rounding decision, tininess after rounding
//   E  rounding increment (carry into the exponent field), overflow, special values
//      (last step of fp32_round)
//   C_LATENCY  registers after
//       7      A1 A2 B C D0 D E
//       6         A2 B C D0 D E
//       5         A2 B C    D E
//       4         A2 B      D E
//       3         A2   C      E
//       2            B        E
//       1                     E
// (1 to 5: the registers of the first version; 6 cuts the rounding's first step off,
// which is what limits 5; 7 also cuts the unpack. Measured area and post-route clock:
// `ncu area`, `ncu timing`.)
// Default C_LATENCY = 7 (every step in a clock of its own: the fastest clock).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp32_mul #(
    // pipeline depth in clocks, 1 to 7 (see the table above); default 7
    parameter integer C_LATENCY = 7
) (
    input  wire        clk,
    input  wire        rst,

    // operation in
    input  wire        in_valid,
    input  wire [31:0] in_a,
    input  wire [31:0] in_b,

    // result out, C_LATENCY clocks later
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    // ---------------------------------------------------------------- parameters
    // bit k: step k (A1=0, A2, B, C, D0, D, E=6) ends in a register
    localparam [6:0] REGS = (C_LATENCY == 7) ? 7'b1111111 :
                            (C_LATENCY == 6) ? 7'b1111110 :
                            (C_LATENCY == 5) ? 7'b1101110 :
                            (C_LATENCY == 4) ? 7'b1100110 :
                            (C_LATENCY == 3) ? 7'b1001010 :
                            (C_LATENCY == 2) ? 7'b1000100 : 7'b1000000;

    initial begin
        if (C_LATENCY < 1 || C_LATENCY > 7) begin
            $display("fp32_mul: C_LATENCY = %0d, must be 1..7", C_LATENCY);
            $finish;
        end
    end

    // ---------------------------------------------------------------- valid pipeline
    fp_valid_pipe #(.C_LATENCY(C_LATENCY)) u_valid (
        .clk(clk), .rst(rst), .in_valid(in_valid), .out_valid(out_valid));

    // ---------------------------------------------------------------- A1: unpack, count
    // s: the operand that is normalised (a if a is subnormal, else b), t: the other.
    // Everything else is symmetric in a and b, so both are unpacked and counted as
    // offered and only the significands and the count are selected.
    wire        a_subnormal = (in_a[30:23] == 8'd0);

    wire               a_sign, a_zero, a_inf, a_nan, a_snan;
    wire               b_sign, b_zero, b_inf, b_nan, b_snan;
    wire [23:0]        a_raw, b_raw;
    wire signed [9:0]  a_e, b_e;

    // both as stored (a subnormal's exponent is 1); s is normalised by a_lz in A2
    fp32_unpack #(.C_NORMALISE(0)) u_unpack_a (
        .in_word(in_a), .out_sign(a_sign), .out_zero(a_zero), .out_inf(a_inf),
        .out_nan(a_nan), .out_snan(a_snan), .out_sig(a_raw), .out_exp(a_e));
    fp32_unpack #(.C_NORMALISE(0)) u_unpack_b (
        .in_word(in_b), .out_sign(b_sign), .out_zero(b_zero), .out_inf(b_inf),
        .out_nan(b_nan), .out_snan(b_snan), .out_sig(b_raw), .out_exp(b_e));
    wire [23:0] a_sig  = a_subnormal ? a_raw : b_raw;
    wire [23:0] b_norm = a_subnormal ? b_raw : a_raw;
    wire [4:0]  a_lz;

    // the count of the selected significand (one counter: counting both operands and
    // selecting the count maps to about 140 more Spartan-3 LUTs)
    lzc #(.C_WIDTH(24), .C_COUNT_WIDTH(5)) u_lzc (.in_data(a_sig), .out_count(a_lz));

    // biased exponent of the product if its MSB is at bit 47, before the count
    wire signed [10:0] a_e1 = $signed({a_e[9], a_e}) + $signed({b_e[9], b_e}) - 11'sd126;

    wire a_res_sign = a_sign ^ b_sign;
    wire a_inv_op   = (a_inf && b_zero) || (a_zero && b_inf);
    wire a_spec_nan = a_nan || b_nan || a_inv_op;
    wire a_spec_inv = a_snan || b_snan || a_inv_op;
    wire a_spec_inf = a_inf || b_inf;
    wire a_spec_zero = a_zero || b_zero;

    // ------------------------------------------------ A1 -> A2 (optional register)
    localparam integer WA1 = 5 + 11 + 5 + 48;
    wire [WA1-1:0] sa1_d = {a_spec_nan, a_spec_inv, a_spec_inf, a_spec_zero, a_res_sign,
                            a_e1, a_lz, a_sig, b_norm};
    wire [WA1-1:0] sa1;

    fp_stage #(.C_WIDTH(WA1), .C_REG(REGS[0] ? 1 : 0)) u_sa1 (
        .clk(clk), .in_d(sa1_d), .out_q(sa1));

    // ---------------------------------------------------------------- A2: normalise
    wire [4:0]         n_spec = sa1[WA1-1 -: 5];
    wire signed [10:0] n_e1   = $signed(sa1[53 +: 11]);
    wire [4:0]         n_lz   = sa1[48 +: 5];
    wire [23:0]        n_sig  = sa1[24 +: 24];
    wire [23:0]        n_t    = sa1[0 +: 24];
    wire [23:0]        n_norm = n_sig << n_lz;
    // -170 .. 382
    wire signed [10:0] n_e0   = n_e1 - $signed({6'd0, n_lz});

    // ------------------------------------------------ A2 -> B (optional register)
    localparam integer WA = 4 + 1 + 11 + 48;
    wire [WA-1:0] sa_d = {n_spec, n_e0, n_norm, n_t};
    wire [WA-1:0] sa;

    fp_stage #(.C_WIDTH(WA), .C_REG(REGS[1] ? 1 : 0)) u_sa (
        .clk(clk), .in_d(sa_d), .out_q(sa));

    wire [4:0]  b_spec = sa[WA-1 -: 5];   // {nan, inv, inf, zero, sign}
    wire [10:0] b_e0   = sa[48 +: 11];
    wire [23:0] b_ma   = sa[24 +: 24];
    wire [23:0] b_mb   = sa[0 +: 24];

    // ---------------------------------------------------------------- B: partial products
    wire [33:0] b_ll = b_ma[16:0] * b_mb[16:0];
    wire [23:0] b_lh = b_ma[16:0] * b_mb[23:17];
    wire [23:0] b_hl = b_ma[23:17] * b_mb[16:0];
    wire [13:0] b_hh = b_ma[23:17] * b_mb[23:17];

    localparam integer WB = 5 + 11 + 34 + 24 + 24 + 14;
    wire [WB-1:0] sb_d = {b_spec, b_e0, b_ll, b_lh, b_hl, b_hh};
    wire [WB-1:0] sb;

    fp_stage #(.C_WIDTH(WB), .C_REG(REGS[2] ? 1 : 0)) u_sb (
        .clk(clk), .in_d(sb_d), .out_q(sb));

    wire [4:0]  c_spec = sb[WB-1 -: 5];
    wire [10:0] c_e0   = sb[96 +: 11];
    wire [33:0] c_ll   = sb[62 +: 34];
    wire [23:0] c_lh   = sb[38 +: 24];
    wire [23:0] c_hl   = sb[14 +: 24];
    wire [13:0] c_hh   = sb[0 +: 14];

    // ---------------------------------------------------------------- C: product
    // ll and hh<<34 do not overlap: concatenate them, add the middle terms
    wire [24:0] c_mid  = {1'b0, c_lh} + {1'b0, c_hl};
    wire [47:0] c_prod = {c_hh, c_ll} + {6'd0, c_mid, 17'd0};

    localparam integer WC = 5 + 11 + 48;
    wire [WC-1:0] sc_d = {c_spec, c_e0, c_prod};
    wire [WC-1:0] sc;

    fp_stage #(.C_WIDTH(WC), .C_REG(REGS[3] ? 1 : 0)) u_sc (
        .clk(clk), .in_d(sc_d), .out_q(sc));

    wire [4:0]         d_spec = sc[WC-1 -: 5];
    wire signed [10:0] d_e0   = $signed(sc[48 +: 11]);
    wire [47:0]        d_prod = sc[0 +: 48];

    // ---------------------------------------------------------------- D, E: round
    // both significands are normalised, so the product's MSB is at bit 47 or 46
    // (fp32_round normalises); 26 bits go to it, the rest to the sticky bit
    wire [31:0]        e_result;
    wire [4:0]         e_flags;

    // D0: normalisation, shift amount; [register: REGS[4]]; D: right shift into the
    // subnormal range, rounding decision; [register: REGS[5]]; E: rounding increment,
    // overflow, special values
    fp32_round #(.C_REG(REGS[5] ? 1 : 0), .C_REG_NORM(REGS[4] ? 1 : 0)) u_round (
        .clk(clk),
        .in_nan(d_spec[4]), .in_invalid(d_spec[3]), .in_divzero(1'b0), .in_inf(d_spec[2]),
        .in_zero(d_spec[1]), .in_sign(d_spec[0]),
        .in_exp(d_e0), .in_x(d_prod[47:22]), .in_sticky(|d_prod[21:0]),
        .out_result(e_result), .out_flags(e_flags));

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
