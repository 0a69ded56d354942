// FSL-attached Daubechies-5 wavelet de-noiser (thesis §2.11, §3.4.5; docs/design.md
// §4.2 has the frame formats, the fixed-point formats and their bounds): J-level
// decomposition (1..C_MAX_LEVELS) of a window of C_WINDOW samples with half-sample
// symmetric extension, per-level soft or hard threshold T_j = median(|cD_j|) / 0.6745 *
// sqrt(2 ln(N / 2^j)), reconstruction; or the coefficients themselves. Bit-exact with
// ncu.wavelet.denoise_fixed. Cycle counts: `make latency`; area: `make area`.
//
// Fixed point (D = C_DATA_WIDTH): internal words of W = D + 11 bits with F = 6 fraction
// bits (unit: one input LSB); taps h_q = round(h * 2^17), 18 bits; each filter output
// is the exact sum of 10 products rounded half up, (acc + 2^16) >>> 17, the final
// sample rounded once, (acc + 2^22) >>> 23. With full-scale inputs the coefficients
// stay below 16x and the reconstruction below 20x full scale for J <= 5, N = 10..1024
// (ncu.wavelet.worst_case_gains, exact bounds with the boundary folding), so no
// internal word overflows; only the final D-bit sample can saturate.
//
// Block diagram (one clock; every register advances when the output stage's adv = 1):
//
//   FSL in -> dwt_frame --(samples)--> input buffer (ram_sdp)
//              |  (pass starts)             | read (level-1 analysis)
//              |                            v
//              |            ram_sdp ----> RAM word <--(results)----------------+
//              |            ^ read          |                                  |
//              v            |               v                                  |
//           dwt_reader --(addresses)   dwt_threshold -> dwt_feed -> dwt_mac ---+
//              |                            | (dump)       ^  (T_j op) ^        |
//              |                            v              +-----------+--------+
//              +-------------------------> dwt_out <---- (samples) -------------+
//                                             |
//                                          FSL out
//
// - dwt_frame: FSL framing, the receiver and the sequence of passes of a frame;
// - input buffer: the window; the level-1 analysis reads each sample once it is written,
//   and the next frame is received while this one's later passes run;
// - ram_sdp: the detail coefficients of every level and the approximations;
// - dwt_reader: the read addresses of a pass (symmetric extension, interleaving, dump);
// - dwt_threshold: median of |cD_j|, T_j, soft / hard thresholding of cD on its way;
// - dwt_feed: queue, window and the filter taps for the C_MACS multipliers;
// - dwt_mac: the multiply-accumulate array (also forms T_j on multiplier 0);
// - dwt_out: output rounding and saturation, the output FIFO (fifo_fwft), adv.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_db5_pipeline #(
    // samples per frame (window length N), 10..1024
    parameter integer C_WINDOW       = 75,
    // deepest decomposition a header may ask for, 1..5
    parameter integer C_MAX_LEVELS   = 5,
    // sample width D in bits, 8..24 (two's complement, sign-extended to 32 bits)
    parameter integer C_DATA_WIDTH   = 16,
    // fraction bits of the mode-3 coefficient words, 0..min(6, 27 - D); default: the
    // most that fit (6 for D <= 21, 27 - D above)
    parameter integer C_COEF_FRAC    = (C_DATA_WIDTH <= 21) ? 6 : 27 - C_DATA_WIDTH,
    // multiply-accumulate units working on one filter output: 1, 2, 5 or 10
    parameter integer C_MACS         = 10,
    // median: 0 bit-serial passes over the RAM (small), 1 parallel register array (fast)
    parameter integer C_MEDIAN_STYLE = 1,
    // internal memories: 0 automatic (LUT RAM up to 32 words, block RAM above),
    // 1 block RAM, 2 LUT RAM
    parameter integer C_MEM_STYLE    = 0
) (
    input  wire        FSL_Clk,
    input  wire        FSL_Rst,

    // input link (slave side)
    input  wire        FSL_S_Clk,
    output wire        FSL_S_Read,
    input  wire [31:0] FSL_S_Data,
    input  wire        FSL_S_Control,
    input  wire        FSL_S_Exists,

    // output link (master side)
    input  wire        FSL_M_Clk,
    output wire        FSL_M_Write,
    output wire [31:0] FSL_M_Data,
    output wire        FSL_M_Control,
    input  wire        FSL_M_Full
);

    // ---------------------------------------------------------------- parameters
    localparam integer D  = C_DATA_WIDTH;
    localparam integer F  = 6;                      // fraction bits of internal words
    localparam integer W  = D + 11;                 // internal word
    localparam integer HW = 18;                     // filter taps and K_j
    localparam integer HF = 17;                     // fraction bits of the filter taps
    localparam integer AW = W + HW;                 // accumulator (a full product)
    localparam integer XW = D + 5 + C_COEF_FRAC;    // mode-3 word before sign extension

    // coefficients per level: L_j = (L_{j-1} + 9) / 2
    localparam integer L0 = C_WINDOW;
    localparam integer L1 = (L0 + 9) / 2;
    localparam integer L2 = (L1 + 9) / 2;
    localparam integer L3 = (L2 + 9) / 2;
    localparam integer L4 = (L3 + 9) / 2;
    localparam integer L5 = (L4 + 9) / 2;

    // RAM map (the window is in the input buffer): [0, L2) the even-level
    // approximations (cA_2, cA_4, r_2, r_4); cD_j at DBj; [PB, PB + L1) the odd-level
    // approximations (cA_1, cA_3, ...)
    localparam integer DB1 = (C_MAX_LEVELS >= 2) ? L2 : 0;
    localparam integer DB2 = DB1 + L1;
    localparam integer DB3 = DB2 + L2;
    localparam integer DB4 = DB3 + L3;
    localparam integer DB5 = DB4 + L4;
    localparam integer DB6 = DB5 + L5;
    localparam integer PB  = (C_MAX_LEVELS <= 1) ? DB2 : (C_MAX_LEVELS == 2) ? DB3 :
                             (C_MAX_LEVELS == 3) ? DB4 : (C_MAX_LEVELS == 4) ? DB5 : DB6;
    localparam integer DEPTH = PB + L1;
    localparam integer RA = $clog2(DEPTH);          // RAM address
    localparam integer BA = $clog2(C_WINDOW);       // input buffer address
    localparam integer MW = $clog2(L1 + 1);         // median index / count
    localparam integer TW = 2 + RA + MW;            // MAC tag: kind, address, index
    localparam integer TAG_IDX  = 0;                // dwt_feed's tag fields
    localparam integer TAG_ADDR = MW;
    localparam integer TAG_KIND = MW + RA;

    // the map by level j = 0..7 (RA bits per entry): L_j, base of cD_j, base of the
    // approximation of level j (j = 0: the window)
    localparam [8*RA-1:0] LENS   = {{(2*RA){1'b0}}, L5[RA-1:0], L4[RA-1:0], L3[RA-1:0],
                                    L2[RA-1:0], L1[RA-1:0], L0[RA-1:0]};
    localparam [8*RA-1:0] DBASES = {{(2*RA){1'b0}}, DB5[RA-1:0], DB4[RA-1:0], DB3[RA-1:0],
                                    DB2[RA-1:0], DB1[RA-1:0], {RA{1'b0}}};
    localparam [8*RA-1:0] ABASES = {{(2*RA){1'b0}}, PB[RA-1:0], {RA{1'b0}}, PB[RA-1:0],
                                    {RA{1'b0}}, PB[RA-1:0], {RA{1'b0}}};

    // what a finished dot product is (dwt_feed's tag)
    localparam [1:0] K_RAM = 2'd0, K_RAMMED = 2'd1, K_OUT = 2'd2, K_THR = 2'd3;

    initial begin
        if (C_WINDOW < 10 || C_WINDOW > 1024) begin
            $display("dwt_db5_pipeline: C_WINDOW = %0d, must be 10..1024", C_WINDOW);
            $finish;
        end
        if (C_MAX_LEVELS < 1 || C_MAX_LEVELS > 5) begin
            $display("dwt_db5_pipeline: C_MAX_LEVELS = %0d, must be 1..5", C_MAX_LEVELS);
            $finish;
        end
        if (C_DATA_WIDTH < 8 || C_DATA_WIDTH > 24) begin
            $display("dwt_db5_pipeline: C_DATA_WIDTH = %0d, must be 8..24", C_DATA_WIDTH);
            $finish;
        end
        if (C_COEF_FRAC < 0 || C_COEF_FRAC > F || XW > 32) begin
            $display("dwt_db5_pipeline: C_COEF_FRAC = %0d, must be 0..%0d for C_DATA_WIDTH = %0d",
                     C_COEF_FRAC, (27 - D < F) ? 27 - D : F, D);
            $finish;
        end
        if (C_MACS != 1 && C_MACS != 2 && C_MACS != 5 && C_MACS != 10) begin
            $display("dwt_db5_pipeline: C_MACS = %0d, must be 1, 2, 5 or 10", C_MACS);
            $finish;
        end
        if (C_MEDIAN_STYLE != 0 && C_MEDIAN_STYLE != 1) begin
            $display("dwt_db5_pipeline: C_MEDIAN_STYLE = %0d, must be 0 or 1", C_MEDIAN_STYLE);
            $finish;
        end
        if (C_MEM_STYLE < 0 || C_MEM_STYLE > 2) begin
            $display("dwt_db5_pipeline: C_MEM_STYLE = %0d, must be 0, 1 or 2", C_MEM_STYLE);
            $finish;
        end
    end

    // FSL_S_Clk / FSL_M_Clk: asynchronous mode only (fsl_v20 port compatibility)
    wire unused_clks = FSL_S_Clk ^ FSL_M_Clk;

    // ---------------------------------------------------------------- wires
    wire            adv;                 // the whole core advances this cycle
    // frame machine
    wire            smp_we;
    wire [D-1:0]    smp_word;
    wire [RA-1:0]   smp_cnt;
    wire            smp_all;
    wire            ana_start, syn_start, dump_start, med_start, thr_issue;
    wire [2:0]      start_lvl, lvl, levels;
    wire [1:0]      mode;
    wire            st_push;
    wire [31:0]     st_word;
    // reader and RAM
    wire [RA-1:0]   rd_addr;
    wire [W-1:0]    rd_data;
    wire [D-1:0]    buf_data;
    wire            rd_win;
    reg             win_q;               // the RAM word being read is the buffer's
    reg  [W-1:0]    rd_word_q;
    wire            q_inflight, w_queue, w_thr, w_dump, w_med, rd_idle;
    // threshold unit
    wire            med_busy, med_rd_req;
    wire [MW-1:0]   med_rd_idx;
    wire [W-1:0]    thr_data, q_word;
    wire            thr_push;
    wire [HW-1:0]   thr_coef;
    wire [AW-1:0]   thr_bias;
    // feed and MAC array
    wire            q_room, feed_idle;
    wire            op_valid, op_first, op_last;
    wire [C_MACS*W-1:0]  op_data;
    wire [C_MACS*HW-1:0] op_coef;
    wire [AW-1:0]   op_bias;
    wire [TW-1:0]   op_tag;
    wire            mac_valid, mac_busy;
    wire [AW-1:0]   mac_acc;
    wire [TW-1:0]   mac_tag;
    wire            y_sat;

    // a finished dot product: kind, RAM address, median index (dwt_feed's tag)
    wire [1:0]      res_kind = mac_tag[TAG_KIND +: 2];
    wire [RA-1:0]   res_addr = mac_tag[TAG_ADDR +: RA];
    wire [MW-1:0]   res_idx  = mac_tag[TAG_IDX +: MW];
    // a filter output on F fraction bits: (acc + 2^16) >>> 17 (the bias is in acc)
    wire [W-1:0]    res_word = mac_acc[HF +: W];
    wire            res_ram  = mac_valid && (res_kind == K_RAM || res_kind == K_RAMMED);
    wire            res_out  = mac_valid && (res_kind == K_OUT);

    wire            pass_done = rd_idle && feed_idle && !mac_busy;

    // ---------------------------------------------------------------- parts
    dwt_out #(
        .C_DATA_WIDTH(D),
        .C_COEF_FRAC(C_COEF_FRAC),
        .C_MEM_STYLE(C_MEM_STYLE)
    ) u_out (
        .clk(FSL_Clk), .rst(FSL_Rst), .adv(adv),
        .st_push(st_push), .st_word(st_word),
        .y_valid(res_out), .y_acc(mac_acc), .y_sat(y_sat),
        .d_valid(w_dump), .d_word(rd_word_q),
        .m_write(FSL_M_Write), .m_data(FSL_M_Data), .m_control(FSL_M_Control),
        .m_full(FSL_M_Full)
    );

    dwt_frame #(
        .C_WINDOW(C_WINDOW),
        .C_MAX_LEVELS(C_MAX_LEVELS),
        .C_DATA_WIDTH(D),
        .C_IW(RA)
    ) u_frame (
        .clk(FSL_Clk), .rst(FSL_Rst), .adv(adv),
        .s_exists(FSL_S_Exists), .s_control(FSL_S_Control), .s_data(FSL_S_Data),
        .s_read(FSL_S_Read),
        .smp_we(smp_we), .smp_word(smp_word),
        .smp_cnt(smp_cnt), .smp_all(smp_all),
        .ana_start(ana_start), .syn_start(syn_start), .dump_start(dump_start),
        .med_start(med_start), .thr_issue(thr_issue),
        .start_lvl(start_lvl), .lvl(lvl), .levels(levels), .mode(mode),
        .pass_done(pass_done), .rd_idle(rd_idle), .med_busy(med_busy),
        .mac_busy(mac_busy), .out_sat(y_sat),
        .st_push(st_push), .st_word(st_word)
    );

    dwt_reader #(
        .C_RA(RA),
        .C_MW(MW),
        .C_LENS(LENS),
        .C_DBASES(DBASES),
        .C_ABASES(ABASES)
    ) u_reader (
        .clk(FSL_Clk), .rst(FSL_Rst), .adv(adv),
        .ana_start(ana_start), .syn_start(syn_start), .dump_start(dump_start),
        .med_start(med_start), .start_lvl(start_lvl), .lvl(lvl), .levels(levels),
        .smp_cnt(smp_cnt), .smp_all(smp_all),
        .q_room(q_room), .med_rd_req(med_rd_req), .med_rd_idx(med_rd_idx),
        .rd_addr(rd_addr), .rd_win(rd_win), .q_inflight(q_inflight),
        .w_queue(w_queue), .w_thr(w_thr), .w_dump(w_dump), .w_med(w_med),
        .idle(rd_idle)
    );

    // the window: written by the receiver, read by the level-1 analysis only after each
    // sample's write edge (and the next frame is written only after that pass), so no
    // read of a word at the edge that writes it (C_RW_CHECK = 0)
    ram_sdp #(
        .C_WIDTH(D),
        .C_DEPTH(C_WINDOW),
        .C_MEM_STYLE(C_MEM_STYLE),
        .C_RW_CHECK(0)
    ) u_buf (
        .clk(FSL_Clk),
        .wr_en(adv && smp_we),
        .wr_addr(smp_cnt[BA-1:0]),
        .wr_data(smp_word),
        .rd_en(adv),
        .rd_addr(rd_addr[BA-1:0]),
        .rd_data(buf_data)
    );

    // filter outputs; a pass reads one region and writes others, and the words read
    // while the reader is idle are not used: no read of a word at the edge that writes
    // it (C_RW_CHECK = 0)
    ram_sdp #(
        .C_WIDTH(W),
        .C_DEPTH(DEPTH),
        .C_MEM_STYLE(C_MEM_STYLE),
        .C_RW_CHECK(0)
    ) u_ram (
        .clk(FSL_Clk),
        .wr_en(adv && res_ram),
        .wr_addr(res_addr),
        .wr_data(res_word),
        .rd_en(adv),
        .rd_addr(rd_addr),
        .rd_data(rd_data)
    );

    // the block RAMs' output register (in the fabric: Yosys does not use DP16KD's); a
    // sample scaled to the internal word
    always @(posedge FSL_Clk) begin
        if (adv) begin
            win_q     <= rd_win;
            rd_word_q <= win_q ? {{5{buf_data[D-1]}}, buf_data, {F{1'b0}}} : rd_data;
        end
    end

    dwt_threshold #(
        .C_WINDOW(C_WINDOW),
        .C_DATA_WIDTH(D),
        .C_MEDIAN_STYLE(C_MEDIAN_STYLE),
        .C_MEM_STYLE(C_MEM_STYLE),
        .C_RA(RA),
        .C_MW(MW),
        .C_LENS(LENS)
    ) u_threshold (
        .clk(FSL_Clk), .rst(FSL_Rst), .adv(adv),
        .mode(mode), .lvl(lvl), .start_lvl(start_lvl), .syn_start(syn_start),
        .med_start(med_start), .med_busy(med_busy),
        .med_load(mac_valid && res_kind == K_RAMMED), .med_idx(res_idx), .med_word(res_word),
        .med_rd_req(med_rd_req), .med_rd_idx(med_rd_idx), .med_rd_valid(w_med),
        .thr_data(thr_data), .thr_coef(thr_coef), .thr_bias(thr_bias),
        .res_thr(mac_valid && res_kind == K_THR), .res_lvl(res_addr[2:0]), .res_acc(mac_acc),
        .rd_word(rd_word_q), .rd_q(w_queue), .rd_thr(w_thr), .q_push(thr_push),
        .q_word(q_word)
    );

    dwt_feed #(
        .C_DATA_WIDTH(D),
        .C_MACS(C_MACS),
        .C_MEDIAN_STYLE(C_MEDIAN_STYLE),
        .C_RA(RA),
        .C_MW(MW),
        .C_LENS(LENS),
        .C_DBASES(DBASES),
        .C_ABASES(ABASES)
    ) u_feed (
        .clk(FSL_Clk), .rst(FSL_Rst), .adv(adv),
        .ana_start(ana_start), .syn_start(syn_start), .start_lvl(start_lvl), .mode(mode),
        .thr_issue(thr_issue), .thr_lvl(lvl), .thr_data(thr_data), .thr_coef(thr_coef),
        .thr_bias(thr_bias),
        .q_inflight(q_inflight), .q_staged(w_queue), .q_push(thr_push), .q_word(q_word),
        .q_room(q_room), .idle(feed_idle),
        .op_valid(op_valid), .op_first(op_first), .op_last(op_last), .op_data(op_data),
        .op_coef(op_coef), .op_bias(op_bias), .op_tag(op_tag)
    );

    dwt_mac #(
        .C_MACS(C_MACS),
        .C_DW(W),
        .C_CW(HW),
        .C_TW(TW)
    ) u_mac (
        .clk(FSL_Clk), .rst(FSL_Rst), .en(adv),
        .in_valid(op_valid), .in_first(op_first), .in_last(op_last),
        .in_data(op_data), .in_coef(op_coef), .in_bias(op_bias), .in_tag(op_tag),
        .out_valid(mac_valid), .out_acc(mac_acc), .out_tag(mac_tag),
        .busy(mac_busy)
    );

endmodule

`resetall
