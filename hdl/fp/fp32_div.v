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
// Q = floor(ma * 2^(NQ-1) / mb), NQ = 26 or 27 bits (the quotient in [0.5, 2) with 24
// bits, a guard bit and one more at radix 16), the remainder's nonzero test gives the
// sticky bit; then fp32_round denormalises, rounds and packs. Each iteration is one
// fp_div_step: C_RADIX_BITS quotient bits from 2^C_RADIX_BITS - 1 subtractions in
// parallel (the divisor's odd multiples are formed beside the normalisation and in the
// first iteration), so every radix is one carry chain per clock. C_LATENCY adds
// registers on the two longest paths outside the recurrence:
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
    localparam integer QW = IT * K;
    // K = 4 divides by 2 * mb (see the recurrence): one bit of QW unused
    localparam integer DS = (K == 4) ? 1 : 0;
    localparam integer NQ = QW - DS;
    localparam integer W  = 24 + DS;            // width of the divisor
    localparam integer NO = 1 << (K - 1);       // its odd multiples 1, 3, .. 2^K - 1
    localparam integer NA = (NO < 4) ? NO : 4;  // those formed beside the counts (<= 7)
    localparam integer MW = W + K;              // their width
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
    // the odd multiples 1, 3, 5, 7 of b's significand as stored (< 2^27), as many as
    // NA, beside the counts: one adder each
    wire [23:0] in_sig_b = {in_b[30:23] != 8'd0, in_b[22:0]};
    wire [26:0] in_s     = {3'b000, in_sig_b};
    reg  [27*NA-1:0] in_bo;

    always @* begin : odd_in
        integer j;
        in_bo = {27*NA{1'b0}};
        for (j = 0; j < NA; j = j + 1) begin
            case (j)
                0:       in_bo[j * 27 +: 27] = in_s;
                1:       in_bo[j * 27 +: 27] = in_s + (in_s << 1);
                2:       in_bo[j * 27 +: 27] = in_s + (in_s << 2);
                default: in_bo[j * 27 +: 27] = (in_s << 3) - in_s;
            endcase
        end
    end

    lzc #(.C_WIDTH(24), .C_COUNT_WIDTH(5)) u_lzc_a (
        .in_data({in_a[30:23] != 8'd0, in_a[22:0]}), .out_count(in_lz_a));
    lzc #(.C_WIDTH(24), .C_COUNT_WIDTH(5)) u_lzc_b (.in_data(in_sig_b), .out_count(in_lz_b));

    reg  [31:0] pre_a_q;
    reg  [31:0] pre_b_q;
    reg  [4:0]  pre_lz_a_q;
    reg  [4:0]  pre_lz_b_q;
    reg  [27*NA-1:0] pre_bo_q;

    // the operand registers load in every idle clock (an acceptance's among them):
    // their enable is busy_q, not in_valid
    always @(posedge clk) begin
        if (!busy_q) begin
            pre_a_q    <= in_a;
            pre_b_q    <= in_b;
            pre_lz_a_q <= in_lz_a;
            pre_lz_b_q <= in_lz_b;
            pre_bo_q   <= in_bo;
        end
    end

    wire [31:0] op_a = (PRE != 0) ? pre_a_q : in_a;
    wire [31:0] op_b = (PRE != 0) ? pre_b_q : in_b;
    wire [4:0]  lz_a = (PRE != 0) ? pre_lz_a_q : in_lz_a;
    wire [4:0]  lz_b = (PRE != 0) ? pre_lz_b_q : in_lz_b;
    wire [27*NA-1:0] bo = (PRE != 0) ? pre_bo_q : in_bo;
    wire        load = (PRE != 0) ? load_q : !busy_q;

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
    // b's significand as stored is bo's first multiple
    wire              unused_b_raw = ^b_raw;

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
    // partial remainder r < 2d (W + 1 bits), d = mb (K = 1, 2) or 2 * mb (K = 4). Each
    // clock is one fp_div_step: digit q = floor(2^(K-1) r / d) from the signs of
    // 2^(K-1) r - k d (k = 1 .. 2^K - 1, one carry chain each, in parallel), r = 2 *
    // (2^(K-1) r - q d). The odd multiples k d are registers: d, 3d, 5d, 7d at the load
    // (formed beside the counts, shifted with the significand); for K = 4, 9d .. 15d =
    // 8d + d .. 8d + 7d (one adder each) a clock later, all ones (never chosen)
    // meanwhile. K = 4 divides by 2 * mb so that the first digit, floor(4 ma / mb) < 8,
    // needs no more than 7d: its top bit is 0 and the quotient has NQ = QW - 1 bits.
    reg  [5:0]         spec_q;
    reg  signed [10:0] exp_q;
    reg  [NO*MW-1:0]   mo_q, mo_d;      // odd multiples (2j + 1) d at [j * MW +: MW]
    reg  [W:0]         rem_q;
    reg  [QW-1:0]      quo_q;

    wire [W:0]    rem_next;
    wire [K-1:0]  step_bits;
    wire [MW-1:0] d8 = mo_q[0 +: MW] << 3;

    // the multiples as loaded: (2j + 1) mb < 2^(24 + K) before and after the shift
    // (b_raw < 2^(24 - lz)), times 2^DS; those formed a clock later all ones
    wire [NO*MW-1:0] mo_load;

    genvar g;
    generate
        for (g = 0; g < NO; g = g + 1) begin : g_load
            if (g < NA) begin : g_now
                wire [31:0] sh = ({5'd0, bo[g * 27 +: 27]} << lz_b) << DS;
                assign mo_load[g * MW +: MW] = sh[MW-1:0];
                wire unused_sh = ^sh[31:MW];
            end else begin : g_later
                assign mo_load[g * MW +: MW] = {MW{1'b1}};
            end
        end
    endgenerate

    always @* begin : multiples
        integer j;
        mo_d = mo_q;
        if (load) begin
            mo_d = mo_load;
        end else begin
            for (j = 4; j < NO; j = j + 1) begin
                mo_d[j * MW +: MW] = d8 + mo_q[(j - 4) * MW +: MW];
            end
        end
    end

    fp_div_step #(.C_RADIX_BITS(K), .C_DIV_WIDTH(W)) u_step (
        .in_r(rem_q), .in_odd(mo_q), .out_digit(step_bits), .out_r(rem_next));

    always @(posedge clk) begin
        mo_q <= mo_d;
        if (load) begin
            spec_q <= spec_d;
            exp_q  <= exp_d;
            rem_q  <= {{(W + 1 - 24){1'b0}}, a_sig};
            quo_q  <= {QW{1'b0}};
        end else if (iterate) begin
            rem_q  <= rem_next;
            quo_q  <= {quo_q[QW-K-1:0], step_bits};
        end
    end

    // ---------------------------------------------------------------- round
    // Q in [2^(NQ-1), 2^NQ) when ma >= mb, else one bit shorter (fp32_round normalises);
    // its top 26 bits go to fp32_round, the rest and the remainder to the sticky bit
    wire               sticky;
    wire               unused_quo = quo_q[QW-1];

    generate
        if (NQ > 26) begin : g_more
            assign sticky = (|quo_q[NQ-27:0]) || (rem_q != {(W + 1){1'b0}});
        end else begin : g_exact
            assign sticky = (rem_q != {(W + 1){1'b0}});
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
