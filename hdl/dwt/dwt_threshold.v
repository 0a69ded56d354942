// Threshold unit of dwt_db5_pipeline: the level-dependent threshold and its use.
// After the analysis of level j the median of |cD_j| (dwt_median_par, on values loaded
// as the analysis writes them, or dwt_median_ser, on reads of the RAM) gives med2, the
// sum of the middle pair; T_j = (med2 K_j + 2^10) >> 11, clamped to 2^(W-1) - 1, with
// K_j = round(sqrt(2 ln(N / 2^j)) / 0.6745 * 2^14) computed at elaboration (0 where
// N <= 2^j), is formed on multiplier 0 of the MAC array (thr_* is that operation) and
// stored per level in a small RAM; a synthesis of level j loads T_j and thresholds
// each cD_j word on its way from the RAM to the feed's queue (one registered stage), soft (sign(v) (|v| -
// T_j) where |v| > T_j, else 0) or hard (v where |v| > T_j, else 0). Arithmetic and
// word formats: docs/design.md §4.2.
//
// Interface: the frame's mode and levels; median start / busy and its data (loads or
// reads); the T_j operation for the MAC array and its result (res_thr with the level
// in res_lvl); the RAM's output word with its flags (for the queue, to be thresholded),
// and the word for the queue one cycle later (q_push, q_word). Every register advances only when adv = 1.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_threshold #(
    // samples per frame (for K_j)
    parameter integer      C_WINDOW       = 75,
    // sample width D in bits
    parameter integer      C_DATA_WIDTH   = 16,
    // median: 0 bit-serial passes over the RAM, 1 parallel register array
    parameter integer      C_MEDIAN_STYLE = 1,
    // memory style of the T_j store (ram_sdp's C_MEM_STYLE)
    parameter integer      C_MEM_STYLE    = 0,
    // RAM address width, median index width, the level lengths (see dwt_reader)
    parameter integer      C_RA           = 8,
    parameter integer      C_MW           = 6,
    parameter [8*C_RA-1:0] C_LENS         = {16'd0, 8'd11, 8'd13, 8'd17, 8'd25, 8'd42, 8'd75}
) (
    input  wire                    clk,
    input  wire                    rst,
    input  wire                    adv,

    input  wire [1:0]              mode,
    input  wire [2:0]              lvl,          // level of the median and of T_j
    input  wire [2:0]              start_lvl,    // level of the synthesis being started
    input  wire                    syn_start,

    // median
    input  wire                    med_start,
    output wire                    med_busy,
    input  wire                    med_load,     // parallel: cD_lvl[med_idx] written
    input  wire [C_MW-1:0]         med_idx,
    input  wire [C_DATA_WIDTH+10:0] med_word,
    output wire                    med_rd_req,   // serial: read cD_lvl[med_rd_idx]
    output wire [C_MW-1:0]         med_rd_idx,
    input  wire                    med_rd_valid, //   ... its word is on rd_word

    // T_j through multiplier 0 of the MAC array
    output wire [C_DATA_WIDTH+10:0] thr_data,
    output wire [17:0]             thr_coef,
    output wire [C_DATA_WIDTH+28:0] thr_bias,
    input  wire                    res_thr,
    input  wire [2:0]              res_lvl,
    input  wire [C_DATA_WIDTH+28:0] res_acc,

    // words from the RAM to the queue
    input  wire [C_DATA_WIDTH+10:0] rd_word,
    input  wire                    rd_q,         // a word for the queue ...
    input  wire                    rd_thr,       // ... a cD word of the synthesis
    output wire                    q_push,       // one cycle later: into the queue
    output reg  [C_DATA_WIDTH+10:0] q_word
);

    // ---------------------------------------------------------------- parameters
    localparam integer D  = C_DATA_WIDTH;
    localparam integer F  = 6;                   // fraction bits of internal words
    localparam integer W  = D + 11;              // internal word
    localparam integer HW = 18;                  // filter taps and K_j
    localparam integer AW = W + HW;              // accumulator
    localparam integer B  = D + 6;               // median magnitude bits (|v| >> 4)
    localparam integer TS = 11;                  // threshold: (med2 K + 2^10) >> 11
    localparam integer L1 = {{(32-C_RA){1'b0}}, C_LENS[C_RA +: C_RA]};
    localparam [AW-1:0] BIAS_THR = {{(AW-TS){1'b0}}, 1'b1, {(TS-1){1'b0}}};

    localparam [1:0] MODE_SOFT = 2'd0, MODE_HARD = 2'd1, MODE_NONE = 2'd2;

    // threshold factors K_j
    localparam real RN = C_WINDOW;
    localparam integer K1 = $rtoi($sqrt(2.0 * $ln((RN > 2.0) ? RN / 2.0 : 1.0)) /
                                  0.6745 * 16384.0 + 0.5);
    localparam integer K2 = $rtoi($sqrt(2.0 * $ln((RN > 4.0) ? RN / 4.0 : 1.0)) /
                                  0.6745 * 16384.0 + 0.5);
    localparam integer K3 = $rtoi($sqrt(2.0 * $ln((RN > 8.0) ? RN / 8.0 : 1.0)) /
                                  0.6745 * 16384.0 + 0.5);
    localparam integer K4 = $rtoi($sqrt(2.0 * $ln((RN > 16.0) ? RN / 16.0 : 1.0)) /
                                  0.6745 * 16384.0 + 0.5);
    localparam integer K5 = $rtoi($sqrt(2.0 * $ln((RN > 32.0) ? RN / 32.0 : 1.0)) /
                                  0.6745 * 16384.0 + 0.5);

    initial begin
        if (C_MW != $clog2(L1 + 1)) begin
            $display("dwt_threshold: C_MW = %0d, must be $clog2(L_1 + 1)", C_MW);
            $finish;
        end
    end

    function [HW-1:0] k_of(input [2:0] j);
        case (j)
            3'd1:    k_of = K1[HW-1:0];
            3'd2:    k_of = K2[HW-1:0];
            3'd3:    k_of = K3[HW-1:0];
            3'd4:    k_of = K4[HW-1:0];
            3'd5:    k_of = K5[HW-1:0];
            default: k_of = {HW{1'b0}};
        endcase
    endfunction

    // ---------------------------------------------------------------- median
    wire [B:0]      med2;
    wire [C_RA-1:0] med_len   = C_LENS[lvl*C_RA +: C_RA];
    // the median's count, registered: the level is set when its analysis starts and
    // med_start comes after that pass has drained, so the register holds L_lvl by then
    // (no table between the level and the median's start values)
    reg  [C_MW-1:0] med_count_q;

    always @(posedge clk) begin
        if (adv) begin
            med_count_q <= med_len[C_MW-1:0];
        end
    end
    // magnitudes truncated to 2 fraction bits
    wire [W-1:0]    load_abs  = med_word[W-1] ? -med_word : med_word;

    generate
        if (C_MEDIAN_STYLE == 1) begin : g_med_par
            dwt_median_par #(
                .C_BITS(B),
                .C_MAXN(L1),
                .C_IW(C_MW)
            ) u_median (
                .clk(clk),
                .rst(rst),
                .en(adv),
                .load(med_load),
                .load_idx(med_idx),
                .load_mag(load_abs[W-2:F-2]),
                .start(med_start),
                .count(med_count_q),
                .busy(med_busy),
                .med2(med2)
            );
            assign med_rd_req = 1'b0;
            assign med_rd_idx = {C_MW{1'b0}};
            // the read side is for the serial style only
            wire unused_par = ^{med_rd_valid, load_abs[F-3:0]};
        end else begin : g_med_ser
            // the magnitude of a read, registered (one more cycle of read latency)
            wire [W-1:0] rd_abs = rd_word[W-1] ? -rd_word : rd_word;
            reg  [B-1:0] mag_q;
            reg          mag_v_q;
            always @(posedge clk) begin
                if (adv) begin
                    mag_q <= rd_abs[W-2:F-2];
                end
            end
            always @(posedge clk) begin
                if (rst) begin
                    mag_v_q <= 1'b0;
                end else if (adv) begin
                    mag_v_q <= med_rd_valid;
                end
            end
            dwt_median_ser #(
                .C_BITS(B),
                .C_MAXN(L1),
                .C_IW(C_MW)
            ) u_median (
                .clk(clk),
                .rst(rst),
                .en(adv),
                .rd_req(med_rd_req),
                .rd_idx(med_rd_idx),
                .rd_valid(mag_v_q),
                .rd_mag(mag_q),
                .start(med_start),
                .count(med_count_q),
                .busy(med_busy),
                .med2(med2)
            );
            // the loads are for the parallel style only
            wire unused_ser = ^{med_load, med_idx, load_abs, rd_abs[W-1], rd_abs[F-3:0]};
        end
    endgenerate

    // ---------------------------------------------------------------- T_j
    assign thr_data = {{(W-B-1){1'b0}}, med2};
    assign thr_coef = k_of(lvl);
    assign thr_bias = BIAS_THR;

    // med2 K < 2^(D+24): positive, no wrap; clamped to 2^(W-1) - 1
    wire         t_big = (res_acc[AW-1:TS+W-1] != {(AW-TS-W+1){1'b0}});
    wire [W-1:0] t_res = t_big ? {1'b0, {(W-1){1'b1}}} : {1'b0, res_acc[TS +: W-1]};
    wire [W-1:0] t_cur;                          // T_j of the synthesis under way

    ram_sdp #(
        .C_WIDTH(W),
        .C_DEPTH(8),
        .C_MEM_STYLE(C_MEM_STYLE)
    ) u_tstore (
        .clk(clk),
        .wr_en(adv && res_thr),
        .wr_addr(res_lvl),
        .wr_data(t_res),
        .rd_en(adv && syn_start),
        .rd_addr(start_lvl),
        .rd_data(t_cur)
    );

    // ---------------------------------------------------------------- soft / hard
    // |v| > T as v > T or v < -T (T >= 0): two compares beside the two sums, no
    // magnitude in front of them. -T_j is registered (T_j is read at the synthesis'
    // start, its first cD word comes four cycles later); the compares and sums of a
    // word are registered, the choice among them is made in the next cycle (q_word,
    // with q_push one cycle after rd_q).
    reg  [W-1:0]        t_neg_q;
    reg  [W-1:0]        sub_q, add_q, word_q;
    reg                 above_q, below_q, thr_q;
    reg                 push_q;

    wire signed [W-1:0] v     = rd_word;
    wire signed [W-1:0] t_pos = t_cur;
    wire signed [W-1:0] t_neg = t_neg_q;
    wire                above = v > t_pos;
    wire                below = v < t_neg;

    always @(posedge clk) begin
        if (adv) begin
            t_neg_q <= -t_cur;
            sub_q   <= rd_word - t_cur;
            add_q   <= rd_word + t_cur;
            word_q  <= rd_word;
            above_q <= above;
            below_q <= below;
            thr_q   <= rd_thr;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            push_q <= 1'b0;
        end else if (adv) begin
            push_q <= rd_q;
        end
    end

    assign q_push = push_q;

    always @* begin
        q_word = word_q;
        if (thr_q) begin
            case (mode)
                MODE_SOFT: q_word = above_q ? sub_q : below_q ? add_q : {W{1'b0}};
                MODE_HARD: q_word = (above_q || below_q) ? word_q : {W{1'b0}};
                MODE_NONE: q_word = word_q;
                default:   q_word = word_q;
            endcase
        end
    end

    // the fraction below the rounding point, and top bits the bounds leave unused
    wire unused_bits = ^{res_acc[TS-1:0], load_abs[W-1], med_len[C_RA-1:C_MW]};

endmodule

`resetall
