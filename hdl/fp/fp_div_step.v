// One clock of the restoring digit recurrence that fp32_div and fp32_recip share: a
// radix-2^K quotient digit and the next partial remainder, with ONE carry chain
// between the remainder register and its next value whatever the radix: the 2^K - 1
// candidates 2^(K-1) r - k d (k = 1 .. 2^K - 1) are formed in parallel from multiples
// of d that the caller keeps in registers, the digit q is the largest k whose candidate
// is not negative (the signs are a thermometer: a tree of 2:1 multiplexers on them
// picks it), and the next remainder is that candidate doubled. The quotient bits are those of K radix-2 steps (the same
// restoring division, K bits at a time), so every radix gives the same quotient.
//
// Interface (combinational): in_r = r < 2d, in_odd = the odd multiples k d (k = 1, 3,
// .., 2^K - 1, k = 1 at the bottom, C_DIV_WIDTH + K bits each; the even ones are their
// shifts); out_digit = q = floor(2^(K-1) r / d), out_r = 2 (2^(K-1) r - q d) < 2d.
// A candidate whose multiple is set to all ones is never chosen (the callers use this
// while the upper multiples are still being formed).
// Parameters: C_RADIX_BITS = K (1 .. 4), C_DIV_WIDTH = bits of d.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fp_div_step #(
    // quotient bits per step: 1 .. 4
    parameter integer C_RADIX_BITS = 2,
    // width of the divisor d (in_r has one bit more)
    parameter integer C_DIV_WIDTH  = 24
) (
    // partial remainder r < 2d and the odd multiples of d
    input  wire [C_DIV_WIDTH:0]                                        in_r,
    input  wire [(1 << (C_RADIX_BITS - 1)) * (C_DIV_WIDTH + C_RADIX_BITS) - 1:0] in_odd,

    // quotient digit and next remainder
    output wire [C_RADIX_BITS-1:0]                                     out_digit,
    output wire [C_DIV_WIDTH:0]                                        out_r
);

    // ---------------------------------------------------------------- parameters
    localparam integer K  = C_RADIX_BITS;
    localparam integer W  = C_DIV_WIDTH;
    localparam integer NK = (1 << K) - 1;   // candidates k = 1 .. NK
    localparam integer NO = 1 << (K - 1);   // odd multiples
    localparam integer MW = W + K;          // a multiple's width (k d < 2^(W + K))
    localparam integer CW = W + K + 1;      // a candidate's width, its sign on top

    initial begin
        if (K < 1 || K > 4) begin
            $display("fp_div_step: C_RADIX_BITS = %0d, must be 1 .. 4", C_RADIX_BITS);
            $finish;
        end
        if (W < 2) begin
            $display("fp_div_step: C_DIV_WIDTH = %0d, must be at least 2", C_DIV_WIDTH);
            $finish;
        end
    end

    // ---------------------------------------------------------------- candidates
    // 2^(K-1) r < 2^K d < 2^(W + K): the top bit of dd is 0
    wire [CW-1:0] dd = {{K{1'b0}}, in_r} << (K - 1);
    // k d at [(k - 1) * MW +: MW]: the odd multiple o, shifted left by s for k = o 2^s
    wire [NK*MW-1:0] mult;
    // 2^(K-1) r - k d at [(k - 1) * CW +: CW]
    wire [NK*CW-1:0] cand;

    genvar j, s, k;
    generate
        for (j = 0; j < NO; j = j + 1) begin : g_odd
            for (s = 0; ((2 * j + 1) << s) <= NK; s = s + 1) begin : g_shift
                assign mult[(((2 * j + 1) << s) - 1) * MW +: MW] = in_odd[j * MW +: MW] << s;
            end
        end
        for (k = 1; k <= NK; k = k + 1) begin : g_cand
            assign cand[(k - 1) * CW +: CW] = dd - {1'b0, mult[(k - 1) * MW +: MW]};
        end
    endgenerate

    // ---------------------------------------------------------------- selection
    // nn[k]: candidate k is not negative (nn[0] = 1); the signs fall as k grows (a
    // thermometer), so the chosen candidate is found by a tree of 2:1 multiplexers, each
    // on the sign at the middle of its range: level l, node i covers k = i 2^l ..
    // (i + 1) 2^l - 1 and takes its upper half if nn[(2i + 1) 2^(l-1)]. The digit is
    // the thermometer's count, from its one-hot edge (not on the remainder's path).
    reg [NK:0]          nn;
    reg [NK+1:0]        nx;
    reg [NK:0]          hot;
    reg [(NK+1)*W-1:0]  tree;
    reg [K-1:0]         digit;

    always @* begin : select
        integer i, l;
        nn    = {(NK + 1){1'b1}};
        for (i = 1; i <= NK; i = i + 1) begin
            nn[i] = !cand[i * CW - 1];
        end
        // level 0: the candidates (k = 0: 2^(K-1) r itself); the chosen one is < d < 2^W
        tree = {((NK + 1) * W){1'b0}};
        tree[0 +: W] = dd[W-1:0];
        for (i = 1; i <= NK; i = i + 1) begin
            tree[i * W +: W] = cand[(i - 1) * CW +: W];
        end
        // levels 1 .. K in place: node i of level l at tree[i * W +: W]
        for (l = 1; l <= K; l = l + 1) begin
            for (i = 0; i < ((NK + 1) >> l); i = i + 1) begin
                tree[i * W +: W] = nn[(2 * i + 1) << (l - 1)] ? tree[(2 * i + 1) * W +: W] :
                                                                tree[(2 * i) * W +: W];
            end
        end
        nx    = {1'b0, nn};
        hot   = nx[NK:0] & ~nx[NK+1:1];
        digit = {K{1'b0}};
        for (i = 1; i <= NK; i = i + 1) begin
            digit = digit | ({K{hot[i]}} & i[K-1:0]);
        end
    end

    assign out_digit = digit;
    assign out_r     = {tree[0 +: W], 1'b0};

    // the candidates' bits above W (their value is < 2^W once chosen) and dd's top
    wire unused = ^{cand, dd[CW-1:W]};

endmodule

`resetall
