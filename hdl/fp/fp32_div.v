// IEEE-754 binary32 divider a / b, iterative (restoring digit recurrence,
// C_RADIX_BITS quotient bits per clock), round to nearest even, subnormal inputs and
// outputs exact (gradual underflow).
//
// Interface: an operation is accepted at a clock edge where in_valid = 1 and
// in_ready = 1; its result is on out_result / out_flags with out_valid = 1 exactly
// C_LATENCY clocks later (sampled at that edge). in_ready is 0 while the divider
// iterates; an operation offered then is not taken. rst clears the control state
// (busy, valid) only; an operation offered in a reset clock is not taken.
//
// out_flags = {invalid, divide-by-zero, overflow, underflow, inexact} (SoftFloat /
// TestFloat order and bit values 16/8/4/2/1). Underflow = tiny after rounding and
// inexact. Any NaN result is the quiet NaN 0x7FC00000; a signalling NaN input, 0/0 and
// Inf/Inf raise invalid; finite nonzero / 0 gives Inf with divide-by-zero.
//
// Datapath: unpack and normalise both significands (leading-zero count + shift) into
// the recurrence registers; IT = ceil(26 / C_RADIX_BITS) iteration clocks compute
// Q = floor(ma * 2^(NQ-1) / mb), NQ = IT * C_RADIX_BITS >= 26 bits (the quotient in
// [0.5, 2) with 24 bits, a guard bit and at least one more), the remainder's nonzero
// test gives the sticky bit; then fp32_round denormalises, rounds and packs. Two
// quotient bits are one radix-4 digit chosen from three subtractions in parallel
// (2r - d, 2r - 2d, 2r - 3d; 3d is formed beside the normalisation), so radix 2 is one
// carry chain per clock and radix 4 two. C_LATENCY adds registers on the two
// longest paths outside the recurrence:
//   C_LATENCY  registers
//     IT + 2   (none: fp32_round in one clock after the last iteration)
//     IT + 3   inside fp32_round (between the rounding decision and the increment)
//     IT + 4   and the operands as offered: the unpack is a clock of its own
//     IT + 5   and inside fp32_round's first step (after the 1-bit normalisation)
//   C_RADIX_BITS  iterations  C_LATENCY       operations accepted
//        1            26      28, 29          one every 27 clocks
//                             30, 31          one every 28 clocks
//        2            13      15, 16          one every 14 clocks
//                             17, 18          one every 15 clocks
//        4             7       9, 10          one every 8 clocks
//                             11, 12          one every 9 clocks
// (measured area and post-route clock: `ncu area`, `ncu timing`)
// Default: C_RADIX_BITS = 2, C_LATENCY = 18 (the default C_LATENCY is the + 5 value of
// whatever C_RADIX_BITS is set: every register of the table).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp32_div #(
    // quotient bits per clock: 1, 2 or 4
    parameter integer C_RADIX_BITS = 2,
    // clocks from acceptance to result: ceil(26 / C_RADIX_BITS) + 2 .. + 5 (table
    // above); default + 5 (18 for the default radix)
    parameter integer C_LATENCY = (26 + C_RADIX_BITS - 1) / C_RADIX_BITS + 5
) (
    input  wire        clk,
    input  wire        rst,

    // operation in
    input  wire        in_valid,
    output wire        in_ready,
    input  wire [31:0] in_a,
    input  wire [31:0] in_b,

    // result out, C_LATENCY clocks after acceptance
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    // ---------------------------------------------------------------- parameters
    localparam integer K  = C_RADIX_BITS;
    localparam integer IT = (26 + K - 1) / K;
    localparam integer NQ = IT * K;
    localparam integer ROUND_REG = (C_LATENCY >= IT + 3) ? 1 : 0;
    localparam integer PRE       = (C_LATENCY >= IT + 4) ? 1 : 0;
    localparam integer NORM_REG  = (C_LATENCY == IT + 5) ? 1 : 0;
    localparam integer CW = $clog2(IT);
    localparam [CW-1:0] LAST = IT[CW-1:0] - 1'b1;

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

    // ---------------------------------------------------------------- control
    // busy_q: from acceptance to the last iteration (count_q = iterations done);
    // load_q (PRE = 1): the operands are in pre_a_q / pre_b_q, the recurrence registers
    // load their unpacked values at the next edge; done_q: the quotient register holds
    // a finished quotient this clock (read by the rounding step at the next edge)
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

    // ---------------------------------------------------------------- operands
    // leading zeros of both significands as stored (0 for a normal number) from the
    // operands as offered; PRE = 1: operands and counts registered, the normalising
    // shifts and the exponent in the next clock
    wire [4:0]  in_lz_a, in_lz_b;
    // 3 * b's significand as stored, beside the counts (< 2^26)
    wire [23:0] in_sig_b = {in_b[30:23] != 8'd0, in_b[22:0]};
    wire [25:0] in_b3    = {2'b00, in_sig_b} + {1'b0, in_sig_b, 1'b0};

    lzc #(.C_WIDTH(24), .C_COUNT_WIDTH(5)) u_lzc_a (
        .in_data({in_a[30:23] != 8'd0, in_a[22:0]}), .out_count(in_lz_a));
    lzc #(.C_WIDTH(24), .C_COUNT_WIDTH(5)) u_lzc_b (.in_data(in_sig_b), .out_count(in_lz_b));

    reg  [31:0] pre_a_q;
    reg  [31:0] pre_b_q;
    reg  [4:0]  pre_lz_a_q;
    reg  [4:0]  pre_lz_b_q;
    reg  [25:0] pre_b3_q;

    always @(posedge clk) begin
        if (accept) begin
            pre_a_q    <= in_a;
            pre_b_q    <= in_b;
            pre_lz_a_q <= in_lz_a;
            pre_lz_b_q <= in_lz_b;
            pre_b3_q   <= in_b3;
        end
    end

    wire [31:0] op_a = (PRE != 0) ? pre_a_q : in_a;
    wire [31:0] op_b = (PRE != 0) ? pre_b_q : in_b;
    wire [4:0]  lz_a = (PRE != 0) ? pre_lz_a_q : in_lz_a;
    wire [4:0]  lz_b = (PRE != 0) ? pre_lz_b_q : in_lz_b;
    wire [25:0] b3   = (PRE != 0) ? pre_b3_q : in_b3;
    wire        load = (PRE != 0) ? load_q : accept;

    // ---------------------------------------------------------------- unpack
    wire               a_sign, a_zero, a_inf, a_nan, a_snan;
    wire               b_sign, b_zero, b_inf, b_nan, b_snan;
    wire [23:0]        a_raw, b_raw;
    wire signed [9:0]  a_exp_raw, b_exp_raw;

    // both as stored (a subnormal's exponent is 1), normalised here by lz_a / lz_b
    fp32_unpack #(.C_NORMALISE(0)) u_unpack_a (
        .in_word(op_a), .out_sign(a_sign), .out_zero(a_zero), .out_inf(a_inf),
        .out_nan(a_nan), .out_snan(a_snan), .out_sig(a_raw), .out_exp(a_exp_raw));
    fp32_unpack #(.C_NORMALISE(0)) u_unpack_b (
        .in_word(op_b), .out_sign(b_sign), .out_zero(b_zero), .out_inf(b_inf),
        .out_nan(b_nan), .out_snan(b_snan), .out_sig(b_raw), .out_exp(b_exp_raw));

    wire [23:0]       a_sig  = a_raw << lz_a;
    wire [23:0]       b_sig  = b_raw << lz_b;
    // 3 * b (< 2^26 before and after the shift: b_raw < 2^(24 - lz))
    wire [25:0]       b_sig3 = b3 << lz_b;

    wire inv_op = (a_zero && b_zero) || (a_inf && b_inf);
    // {nan, invalid, divide-by-zero, inf, zero, sign}
    wire [5:0] spec_d = {a_nan || b_nan || inv_op,
                         a_snan || b_snan || inv_op,
                         b_zero && !a_zero && !a_inf && !a_nan,
                         a_inf || b_zero,
                         a_zero || b_inf,
                         a_sign ^ b_sign};
    // biased exponent of the quotient if it is in [1, 2): -149 .. 403, as
    // (ea - eb + 127) + (lz_b - lz_a): the counts enter at the last addition
    wire signed [10:0] exp_base = $signed({a_exp_raw[9], a_exp_raw}) -
                                  $signed({b_exp_raw[9], b_exp_raw}) + 11'sd127;
    wire signed [5:0]  lz_diff  = $signed({1'b0, lz_b}) - $signed({1'b0, lz_a});
    wire signed [10:0] exp_d    = exp_base + {{5{lz_diff[5]}}, lz_diff};

    // ---------------------------------------------------------------- recurrence
    // partial remainder r < 2 * mb (25 bits). Radix 2 (C_RADIX_BITS = 1): quotient bit
    // = (r >= mb), r = 2 * (r - bit * mb). Radix 4 (two bits, the same two steps): digit
    // q = floor(2r / mb) in 0..3 from the signs of 2r - k * mb (k = 1, 2, 3), r =
    // 2 * (2r - q * mb)
    reg  [5:0]         spec_q;
    reg  signed [10:0] exp_q;
    reg  [23:0]        div_q;
    reg  [25:0]        div3_q;
    reg  [24:0]        rem_q;
    reg  [NQ-1:0]      quo_q;

    wire [24:0]  rem_next;
    wire [K-1:0] step_bits;

    genvar j;
    generate
        if (K == 1) begin : g_radix2
            wire [25:0] diff = {1'b0, rem_q} - {2'b00, div_q};
            assign step_bits = !diff[25];
            assign rem_next  = {(diff[25] ? rem_q[23:0] : diff[23:0]), 1'b0};
            wire unused_div3 = ^div3_q;
        end else begin : g_radix4
            wire [24:0] r [0:K/2];
            assign r[0] = rem_q;
            for (j = 0; j < K / 2; j = j + 1) begin : g_digit
                // 2r < 4 * mb < 2^26 and k * mb < 2^26: signs at bit 26
                wire [26:0] r2 = {1'b0, r[j], 1'b0};
                wire [26:0] t1 = r2 - {3'b000, div_q};
                wire [26:0] t2 = r2 - {2'b00, div_q, 1'b0};
                wire [26:0] t3 = r2 - {1'b0, div3_q};
                // the kept value is < mb < 2^24
                wire [23:0] kept = !t3[26] ? t3[23:0] : !t2[26] ? t2[23:0] :
                                   !t1[26] ? t1[23:0] : r2[23:0];
                assign step_bits[K-1-2*j -: 2] = !t3[26] ? 2'd3 : !t2[26] ? 2'd2 :
                                                 !t1[26] ? 2'd1 : 2'd0;
                assign r[j+1] = {kept, 1'b0};
                wire unused_t = ^{t1[25:24], t2[25:24], t3[25:24], r2[26:24]};
            end
            assign rem_next = r[K/2];
        end
    endgenerate

    always @(posedge clk) begin
        if (load) begin
            spec_q <= spec_d;
            exp_q  <= exp_d;
            div_q  <= b_sig;
            div3_q <= b_sig3;
            rem_q  <= {1'b0, a_sig};
            quo_q  <= {NQ{1'b0}};
        end else if (iterate) begin
            rem_q  <= rem_next;
            quo_q  <= {quo_q[NQ-K-1:0], step_bits};
        end
    end

    // ---------------------------------------------------------------- round
    // Q in [2^(NQ-1), 2^NQ) when ma >= mb, else one bit shorter (fp32_round normalises);
    // its top 26 bits go to fp32_round, the rest and the remainder to the sticky bit
    wire               sticky;

    generate
        if (NQ > 26) begin : g_more
            assign sticky = (|quo_q[NQ-27:0]) || (rem_q != 25'd0);
        end else begin : g_exact
            assign sticky = (rem_q != 25'd0);
        end
    endgenerate
    wire [31:0]        result_d;
    wire [4:0]         flags_d;

    fp32_round #(.C_REG(ROUND_REG), .C_REG_NORM(NORM_REG)) u_round (
        .clk(clk),
        .in_nan(spec_q[5]), .in_invalid(spec_q[4]), .in_divzero(spec_q[3]),
        .in_inf(spec_q[2]), .in_zero(spec_q[1]), .in_sign(spec_q[0]),
        .in_exp(exp_q), .in_x(quo_q[NQ-1 -: 26]), .in_sticky(sticky),
        .out_result(result_d), .out_flags(flags_d));

    reg [31:0] result_q;
    reg [4:0]  flags_q;

    always @(posedge clk) begin
        result_q <= result_d;
        flags_q  <= flags_d;
    end

    assign out_result = result_q;
    assign out_flags  = flags_q;

endmodule

`resetall
