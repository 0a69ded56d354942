// IEEE-754 binary32 reciprocal 1 / x for matinv6x6 (its only division), correctly
// rounded (round to nearest even) with subnormal inputs and outputs, bit-identical with
// fp32_div(1.0, x) and with the same flags, in a fraction of its area: a reciprocal
// needs no general normaliser or denormaliser.
//
// Why it is small. x = M * 2^E with M in [1, 2). A subnormal x below 2^-128 has a
// reciprocal above 2^128: Inf (overflow) without computing, so only subnormals with one
// of their two top fraction bits set are divided, and their significand is the fraction
// shifted left by 1 or 2. For M > 1, 1/x = (2/M) * 2^(-E-1) with 2/M in (1, 2): the
// result is subnormal only for x >= 2^126, where it is (2/M) shifted right by 1 or 2.
// M = 1 (a power of two) is exact.
//
// Interface (as fp32_div): an operation is accepted at a clock edge where in_valid = 1
// and in_ready = 1; out_valid = 1 with its result exactly C_LATENCY clocks later. One
// operation at a time: in_ready is 0 from the acceptance until the last iteration.
// rst clears the control state only. out_flags = {invalid, divide-by-zero, overflow,
// underflow, inexact} (SoftFloat order; underflow = tiny after rounding and inexact);
// any NaN result is 0x7FC00000, a signalling NaN raises invalid, 1/0 = Inf with
// divide-by-zero, 1/Inf = 0.
//
// Datapath: accept (decode, significand M and its odd multiples, exponent), IT =
// ceil(27 / C_RADIX_BITS) iteration clocks of a restoring recurrence (fp_div_step:
// C_RADIX_BITS quotient bits per clock from 2^C_RADIX_BITS - 1 subtractions in
// parallel, one carry chain per clock at every radix) giving the quotient to NQ = 27
// or 28 bits (integer bit, 23 fraction bits, the guard bit, 2 more into the sticky bit;
// a subnormal result's recurrence starts from its dividend shifted right by 1 or 2, so
// its fraction is the same quotient bits) and the remainder (sticky), then one clock
// to round and pack (C_LATENCY = IT + 2) or two (IT + 3: a register between the
// rounding decision and the increment).
//   C_RADIX_BITS  iterations  C_LATENCY  operations accepted
//        1            27        29, 30    one every 28 clocks
//        2            14        16, 17    one every 15 clocks
//        4             7         9, 10    one every 8 clocks
// Default: C_RADIX_BITS = 2, C_LATENCY = 17 (the register inside the rounding).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp32_recip #(
    // quotient bits per clock: 1, 2 or 4
    parameter integer C_RADIX_BITS = 2,
    // clocks from acceptance to result: ceil(27 / C_RADIX_BITS) + 2 or + 3
    parameter integer C_LATENCY = 17
) (
    input  wire        clk,
    input  wire        rst,

    // operation in
    input  wire        in_valid,
    output wire        in_ready,
    input  wire [31:0] in_x,

    // result 1 / x, C_LATENCY clocks after acceptance
    output wire        out_valid,
    output wire [31:0] out_result,
    output wire [4:0]  out_flags
);

    // ---------------------------------------------------------------- parameters
    localparam integer K  = C_RADIX_BITS;
    localparam integer IT = (K >= 1) ? (27 + K - 1) / K : 27;
    localparam integer QW = IT * K;
    // K = 4 starts from 1.0 instead of 2.0 (see the recurrence): one bit of QW unused
    localparam integer HALF = (K == 4) ? 1 : 0;
    localparam integer NQ = QW - HALF;
    localparam integer NO = 1 << (K - 1);       // odd multiples of m: 1, 3, .. 2^K - 1
    localparam integer MW = 24 + K;             // their width (k * m < 2^(24 + K))
    localparam integer CW = $clog2(IT + 1);
    localparam [CW-1:0] LAST = IT[CW-1:0];
    localparam integer PACK_REG = (C_LATENCY == IT + 3) ? 1 : 0;

    initial begin
        if (K != 1 && K != 2 && K != 4) begin
            $display("fp32_recip: C_RADIX_BITS = %0d, must be 1, 2 or 4", C_RADIX_BITS);
            $finish;
        end
        if (C_LATENCY != IT + 2 && C_LATENCY != IT + 3) begin
            $display("fp32_recip: C_LATENCY = %0d, must be %0d or %0d for C_RADIX_BITS = %0d",
                     C_LATENCY, IT + 2, IT + 3, C_RADIX_BITS);
            $finish;
        end
    end

    // ---------------------------------------------------------------- decode (comb)
    wire        x_s    = in_x[31];
    wire [7:0]  x_e    = in_x[30:23];
    wire [22:0] x_f    = in_x[22:0];
    wire        x_nan  = (x_e == 8'hFF) && (x_f != 23'd0);
    wire        x_inf  = (x_e == 8'hFF) && (x_f == 23'd0);
    wire        x_zero = (x_e == 8'h00) && (x_f == 23'd0);
    wire        x_sub  = (x_e == 8'h00) && (x_f != 23'd0);
    // a subnormal below 2^-128: the reciprocal overflows
    wire        x_huge = x_sub && (x_f[22:21] == 2'b00);
    // a subnormal result ((2/M) * 2^-127 for x_e = 253, * 2^-128 for 254): the
    // recurrence starts from its dividend shifted right by 1 or 2, so that its quotient
    // comes out aligned to the subnormal fraction (the rounding then takes the same bits
    // in every case); the bits shifted out of the bottom are the remainder's (sticky)
    wire [24:0] r_init = ((HALF != 0) ? 25'h080_0000 : 25'h100_0000) >>
                         {(x_e >= 8'd254), (x_e == 8'd253)};

    // significand M * 2^23 (leading one at bit 23); M == 1 is exact
    reg  [23:0] d_m;
    reg         d_exact;
    // biased exponent of (2/M) * 2^(-E-1), as a signed 10-bit value: 253 - x_e for a
    // normal x, 253 / 254 for the two subnormal cases (<= 0: subnormal result)
    reg  [9:0]  d_b;

    always @* begin
        if (!x_sub) begin
            d_m     = {1'b1, x_f};
            d_exact = (x_f == 23'd0);
            d_b     = 10'd253 - {2'b00, x_e};
        end else if (x_f[22]) begin
            d_m     = {x_f, 1'b0};
            d_exact = (x_f[21:0] == 22'd0);
            d_b     = 10'd253;
        end else begin
            d_m     = {x_f[21:0], 2'b00};
            d_exact = (x_f[20:0] == 21'd0);
            d_b     = 10'd254;
        end
    end

    // ---------------------------------------------------------------- control
    reg          busy_q;
    // !busy_q in a flip-flop of its own: the operand registers' enable (an inverted
    // enable costs an inverter per flip-flop in the Spartan-3 mapping)
    reg          idle_q;
    reg [CW-1:0] count_q;       // iterations done
    reg          round_q;       // the last iteration is done: round and pack next edge
    reg          pack_q;        // PACK_REG = 1: the rounding decision is registered
    reg          out_valid_q;

    assign in_ready = !busy_q;
    wire   accept   = in_valid && !busy_q;

    always @(posedge clk) begin
        if (rst) begin
            busy_q      <= 1'b0;
            idle_q      <= 1'b1;
            count_q     <= {CW{1'b0}};
            round_q     <= 1'b0;
            pack_q      <= 1'b0;
            out_valid_q <= 1'b0;
        end else begin
            round_q     <= busy_q && (count_q == LAST - 1'b1);
            pack_q      <= round_q;
            out_valid_q <= (PACK_REG != 0) ? pack_q : round_q;
            if (accept) begin
                busy_q  <= 1'b1;
                idle_q  <= 1'b0;
                count_q <= {CW{1'b0}};
            end else if (busy_q) begin
                count_q <= count_q + 1'b1;
                if (count_q == LAST - 1'b1) begin
                    busy_q <= 1'b0;
                    idle_q <= 1'b1;
                end
            end
        end
    end

    // ---------------------------------------------------------------- recurrence
    // r: partial remainder, scaled like d_m (2.0 = 2^24), always < 2 * m. Each clock is
    // one fp_div_step: digit q = floor(2^(K-1) r / m) from the signs of 2^(K-1) r - k m
    // (k = 1 .. 2^K - 1, one carry chain each, in parallel), r = 2 * (2^(K-1) r - q m).
    // The odd multiples k m are registers: at acceptance m, 3m, 5m, 7m (one adder
    // each); for K = 4, 9m .. 15m = 8m + m .. 8m + 7m (one adder each) a clock later,
    // all ones (never chosen) meanwhile. So that the first digit needs no more than 7m,
    // K = 4 starts from 1.0 (r = 2^23: Q = 1/M, first digit 4 .. 7, its top bit 0)
    // and keeps one quotient bit more; K = 1, 2 start from 2.0.
    reg  [24:0]   r_q;
    reg  [QW-1:0] q_q;          // quotient bits, the first on top
    reg           s_q;
    reg  [9:0]    b_q;
    reg           exact_q;
    reg  [2:0]    cls_q;        // 0 finite, 1 NaN, 2 sNaN, 3 Inf, 4 zero, 5 huge
    reg  [NO*MW-1:0] mo_q, mo_d;    // odd multiples (2j + 1) m at [j * MW +: MW]

    wire [24:0]   r_n;
    wire [K-1:0]  qb_n;
    wire [MW-1:0] dm = {{K{1'b0}}, d_m};
    wire [MW-1:0] m8 = mo_q[0 +: MW] << 3;

    always @* begin : multiples
        integer j;
        mo_d = mo_q;
        if (idle_q) begin
            mo_d[0 +: MW] = dm;
            for (j = 1; j < NO; j = j + 1) begin
                case (j)
                    1:       mo_d[j * MW +: MW] = dm + (dm << 1);
                    2:       mo_d[j * MW +: MW] = dm + (dm << 2);
                    3:       mo_d[j * MW +: MW] = (dm << 3) - dm;
                    default: mo_d[j * MW +: MW] = {MW{1'b1}};
                endcase
            end
        end else begin
            for (j = 4; j < NO; j = j + 1) begin
                mo_d[j * MW +: MW] = m8 + mo_q[(j - 4) * MW +: MW];
            end
        end
    end

    fp_div_step #(.C_RADIX_BITS(K), .C_DIV_WIDTH(24)) u_step (
        .in_r(r_q), .in_odd(mo_q), .out_digit(qb_n), .out_r(r_n));

    // the operand registers load in every idle clock (the clock of an acceptance among
    // them; in the others nothing reads them but the rounding, whose inputs are taken
    // at the same edge): their enable is idle_q (= !busy_q), not in_valid
    always @(posedge clk) begin
        mo_q <= mo_d;
        if (idle_q) begin
            r_q     <= r_init;      // 1.0 or 2.0 (0.5, 0.25: subnormal result)
            s_q     <= x_s;
            b_q     <= d_b;
            exact_q <= d_exact;
            cls_q   <= x_nan  ? (x_f[22] ? 3'd1 : 3'd2) :
                       x_inf  ? 3'd3 :
                       x_zero ? 3'd4 :
                       x_huge ? 3'd5 : 3'd0;
        end else if (busy_q) begin
            r_q <= r_n;
            q_q <= {q_q[QW-K-1:0], qb_n};
        end
    end

    // the NQ quotient bits used (K = 4: the top bit of the first digit is 0)
    wire [NQ-1:0] q_w = q_q[NQ-1:0];
    wire          unused_q = q_q[QW-1];

    // ---------------------------------------------------------------- round and pack
    // decision: quotient bit k after the integer bit is q_w[NQ-1-k]
    wire        sticky_r = (r_q != 25'd0);
    reg  [30:0] pre;            // {exponent, fraction} before rounding
    reg         guard;
    reg         sticky;
    reg         tiny;
    // a result that needs no rounding (special class or M = 1) and its flags
    reg         ov;
    reg  [31:0] ov_res;
    reg  [4:0]  ov_flg;

    always @* begin
        // fraction f1..f23, guard f24; a subnormal result's quotient starts 1 or 2 bits
        // lower (r_init): the same bits are its fraction 0 q0 f1..f22 or 0 0 q0 f1..f21
        pre    = {(b_q == 10'd0 || b_q[9]) ? 8'd0 : b_q[7:0], q_w[NQ-2 -: 23]};
        guard  = q_w[NQ-25];
        sticky = (|q_w[NQ-26:0]) || sticky_r;
        // tiny after rounding: below 2^-126 even if the exponent were unbounded, i.e.
        // not (2/M) * 2^-127 rounding up to 2^-126 at 24 bits (q0 f1..f23 all ones, its
        // guard f24 set and f23 or a lower bit set: q_w one bit down)
        tiny = (b_q == 10'd0 || b_q[9]) && (guard || sticky) &&
               !(b_q == 10'd0 && (&q_w[NQ-3 -: 23]) && q_w[NQ-26] &&
                 ((|q_w[NQ-27:0]) || sticky_r || q_w[NQ-25]));
        // M = 1: 1/x = 2^(-E) exactly, biased exponent b + 1
        ov     = exact_q;
        ov_res = (b_q == 10'd254) ? {s_q, 8'hFF, 23'd0} :
                 (b_q[9])         ? {s_q, 31'h0040_0000} :
                                    {s_q, b_q[7:0] + 8'd1, 23'd0};
        ov_flg = (b_q == 10'd254) ? 5'b00101 : 5'b00000;
        case (cls_q)
            3'd1: begin ov = 1'b1; ov_res = 32'h7FC0_0000;       ov_flg = 5'b00000; end
            3'd2: begin ov = 1'b1; ov_res = 32'h7FC0_0000;       ov_flg = 5'b10000; end
            3'd3: begin ov = 1'b1; ov_res = {s_q, 31'd0};        ov_flg = 5'b00000; end
            3'd4: begin ov = 1'b1; ov_res = {s_q, 8'hFF, 23'd0}; ov_flg = 5'b01000; end
            3'd5: begin ov = 1'b1; ov_res = {s_q, 8'hFF, 23'd0}; ov_flg = 5'b00101; end
            default: ;
        endcase
    end

    // PACK_REG = 1: the decision is registered, the increment and packing follow
    localparam integer WP = 1 + 31 + 1 + 1 + 1 + 1 + 32 + 5;
    wire [WP-1:0] pk_d = {s_q, pre, guard && (sticky || pre[0]), guard || sticky, tiny, ov,
                          ov_res, ov_flg};
    reg  [WP-1:0] pk_q;

    always @(posedge clk) begin
        if (round_q) begin
            pk_q <= pk_d;
        end
    end

    wire [WP-1:0] pk = (PACK_REG != 0) ? pk_q : pk_d;
    wire        p_s       = pk[WP-1];
    wire [30:0] p_pre     = pk[41 +: 31];
    wire        p_inc     = pk[40];
    wire        p_inexact = pk[39];
    wire        p_tiny    = pk[38];
    wire        p_ov      = pk[37];
    wire [31:0] p_ov_res  = pk[5 +: 32];
    wire [4:0]  p_ov_flg  = pk[0 +: 5];

    // increment, overflow, selection
    wire [30:0] mag = p_pre + {30'd0, p_inc};
    wire [31:0] res = p_ov ? p_ov_res : {p_s, mag};
    wire [4:0]  flg = p_ov ? p_ov_flg :
                      {2'b00, (mag[30:23] == 8'hFF), p_tiny, p_inexact};

    reg [31:0] res_q;
    reg [4:0]  flg_q;
    wire       load_res = (PACK_REG != 0) ? pack_q : round_q;

    always @(posedge clk) begin
        if (load_res) begin
            res_q <= res;
            flg_q <= flg;
        end
    end

    assign out_valid  = out_valid_q;
    assign out_result = res_q;
    assign out_flags  = flg_q;

endmodule

`resetall
