// Frame state machine of dwt_db5_pipeline: the FSL framing (header, C_WINDOW samples,
// status word, bad headers, truncated frames, data words outside a frame; frame format
// in docs/design.md §4.2) and the sequence of passes of one frame (analysis of levels
// 1..J, each followed by its median and T_j in the threshold modes, then the synthesis
// of levels J..1 or the coefficient dump). Two machines: the receiver takes a header
// and writes the frame's samples, saturated to C_DATA_WIDTH bits, into the input buffer
// at 0..C_WINDOW-1; the compute machine starts the analysis of level 1 as soon as the
// receiver holds a good header (the reader's reads of sample i wait until sample i is
// written, smp_cnt) and gives the buffer back at the end of that pass, so the receiver
// takes the next frame while this one's later passes run. Frames are answered in order:
// a bad or truncated frame's status word is pushed by the compute machine once the
// frames before it are answered (a frame truncated during its level-1 analysis: once
// that pass has drained; smp_all releases its reads).
//
// Interface: the FSL slave side (s_read is already qualified with adv); the sample
// write port and how many samples are in (smp_cnt; smp_all: all, or the frame was
// truncated); pass starts (one cycle each, with the level in start_lvl) and the frame's
// level, level count and mode; the parts' idle flags; the status word for the output
// FIFO. Every register advances only when adv = 1.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_frame #(
    // samples per frame
    parameter integer C_WINDOW     = 75,
    // deepest decomposition a header may ask for
    parameter integer C_MAX_LEVELS = 5,
    // sample width D in bits
    parameter integer C_DATA_WIDTH = 16,
    // sample index width (the RAM address width)
    parameter integer C_IW         = 8
) (
    input  wire                    clk,
    input  wire                    rst,
    input  wire                    adv,

    // FSL slave side
    input  wire                    s_exists,
    input  wire                    s_control,
    input  wire [31:0]             s_data,
    output wire                    s_read,

    // samples into the input buffer
    output reg                     smp_we,
    output wire [C_DATA_WIDTH-1:0] smp_word,
    output wire [C_IW-1:0]         smp_cnt,      // samples written so far: the address
    output wire                    smp_all,      // no more will come for this frame

    // passes: starts, the level being started, the frame's fields
    output reg                     ana_start,
    output reg                     syn_start,
    output reg                     dump_start,
    output reg                     med_start,
    output reg                     thr_issue,
    output wire [2:0]              start_lvl,
    output wire [2:0]              lvl,
    output wire [2:0]              levels,
    output wire [1:0]              mode,

    // the parts
    input  wire                    pass_done,    // reader, feed and MAC array idle
    input  wire                    rd_idle,      // the reader is idle (the dump is out)
    input  wire                    med_busy,
    input  wire                    mac_busy,
    input  wire                    out_sat,      // an output sample saturated

    // status word
    output wire                    st_push,
    output reg  [31:0]             st_word
);

    // ---------------------------------------------------------------- parameters
    localparam integer D = C_DATA_WIDTH;

    // header fields and status bits (docs/design.md §4.2)
    localparam integer HDR_LEVELS = 0;           // [2:0] levels J
    localparam integer HDR_LVL_RSV = 3;          // reserved, must be 0
    localparam integer HDR_MODE = 4;             // [5:4] mode
    localparam integer HDR_MODE_RSV = 6;         // [7:6] reserved, must be 0
    localparam integer HDR_TAG = 8;              // [15:8] channel tag
    localparam integer ST_TAG = 8;               // [15:8] the header's tag
    localparam integer ST_SAT = 16;              // a sample saturated
    localparam integer ST_BAD = 17;              // bad header
    localparam integer ST_TRUNC = 18;            // truncated frame

    localparam [1:0] MODE_SOFT = 2'd0, MODE_HARD = 2'd1, MODE_COEF = 2'd3;

    // receiver
    localparam [1:0] R_IDLE    = 2'd0,   // waiting for a header (data words dropped)
                     R_RECV    = 2'd1,   // samples into the input buffer
                     R_DISCARD = 2'd2,   // samples of a bad frame, dropped
                     R_HELD    = 2'd3;   // frame closed, until the compute machine frees it

    // compute machine
    localparam [3:0] S_IDLE    = 4'd0,   // waiting for a frame from the receiver
                     S_ANA     = 4'd3,   // analysis of level lvl
                     S_MEDW    = 4'd5,   // median of |cD_lvl|
                     S_THR     = 4'd6,   // T_lvl through the MAC array: issue
                     S_THRW    = 4'd7,   // T_J: wait before the synthesis
                     S_SYN     = 4'd8,   // reconstruction of level lvl - 1
                     S_DUMP    = 4'd9,   // mode 3: coefficients out
                     S_STATUS  = 4'd10;  // the status word leaves

    localparam integer    LASTI = C_WINDOW - 1;
    localparam [C_IW-1:0] LAST  = LASTI[C_IW-1:0];

    initial begin
        if (C_IW < $clog2(C_WINDOW + 1)) begin
            $display("dwt_frame: C_IW = %0d, must be >= $clog2(C_WINDOW + 1)", C_IW);
            $finish;
        end
    end

    // ---------------------------------------------------------------- input samples
    // a 32-bit word saturated to D bits
    wire signed [31:0] in_s   = $signed(s_data);
    wire               in_hi  = in_s > $signed((32'sd1 <<< (D - 1)) - 32'sd1);
    wire               in_lo  = in_s < -$signed(32'sd1 <<< (D - 1));

    assign smp_word = in_hi ? {1'b0, {(D-1){1'b1}}} :
                      in_lo ? {1'b1, {(D-1){1'b0}}} : s_data[D-1:0];

    // header fields
    wire [2:0] hdr_levels = s_data[HDR_LEVELS +: 3];
    wire [1:0] hdr_mode   = s_data[HDR_MODE +: 2];
    wire [7:0] hdr_tag    = s_data[HDR_TAG +: 8];
    wire       hdr_bad    = (hdr_levels == 3'd0) || (hdr_levels > C_MAX_LEVELS[2:0]) ||
                            s_data[HDR_LVL_RSV] || (s_data[HDR_MODE_RSV +: 2] != 2'b00);

    // ---------------------------------------------------------------- receiver
    reg  [1:0]      rx_q, rx_d;
    reg  [2:0]      rx_levels_q, rx_levels_d;
    reg  [1:0]      rx_mode_q, rx_mode_d;
    reg  [7:0]      rx_tag_q, rx_tag_d;
    reg             rx_bad_q, rx_bad_d;
    reg             rx_trunc_q, rx_trunc_d;
    reg             rx_sat_q, rx_sat_d;
    reg  [C_IW-1:0] cnt_q, cnt_d;
    reg             read_word;
    reg             rx_free;            // the compute machine frees the held frame
    reg             rx_hold_q;          // the receiver held a frame in the last cycle

    always @* begin
        rx_d        = rx_q;
        rx_levels_d = rx_levels_q;
        rx_mode_d   = rx_mode_q;
        rx_tag_d    = rx_tag_q;
        rx_bad_d    = rx_bad_q;
        rx_trunc_d  = rx_trunc_q;
        rx_sat_d    = rx_sat_q;
        cnt_d       = cnt_q;
        read_word   = 1'b0;
        smp_we      = 1'b0;
        case (rx_q)
            R_IDLE: begin
                if (s_exists) begin
                    read_word = 1'b1;
                    if (s_control) begin
                        rx_levels_d = hdr_levels;
                        rx_mode_d   = hdr_mode;
                        rx_tag_d    = hdr_tag;
                        rx_bad_d    = hdr_bad;
                        rx_trunc_d  = 1'b0;
                        rx_sat_d    = 1'b0;
                        cnt_d       = {C_IW{1'b0}};
                        rx_d        = hdr_bad ? R_DISCARD : R_RECV;
                    end
                end
            end
            R_RECV, R_DISCARD: begin
                if (s_exists) begin
                    if (s_control) begin
                        // truncated frame: reported in order, the control word is the
                        // next header (read once the frame is freed)
                        rx_trunc_d = 1'b1;
                        rx_d       = R_HELD;
                    end else begin
                        read_word = 1'b1;
                        smp_we    = (rx_q == R_RECV);
                        rx_sat_d  = rx_sat_q || ((in_hi || in_lo) && rx_q == R_RECV);
                        cnt_d     = cnt_q + 1'b1;
                        if (cnt_q == LAST) begin
                            rx_d = R_HELD;
                        end
                    end
                end
            end
            default: begin
                if (rx_free) begin
                    rx_d = R_IDLE;
                end
            end
        endcase
    end

    always @(posedge clk) begin
        if (rst) begin
            rx_q        <= R_IDLE;
            rx_levels_q <= 3'd0;
            rx_mode_q   <= MODE_SOFT;
            rx_tag_q    <= 8'd0;
            rx_bad_q    <= 1'b0;
            rx_trunc_q  <= 1'b0;
            rx_sat_q    <= 1'b0;
            cnt_q       <= {C_IW{1'b0}};
            rx_hold_q   <= 1'b0;
        end else if (adv) begin
            rx_hold_q   <= (rx_q != R_IDLE);
            rx_q        <= rx_d;
            rx_levels_q <= rx_levels_d;
            rx_mode_q   <= rx_mode_d;
            rx_tag_q    <= rx_tag_d;
            rx_bad_q    <= rx_bad_d;
            rx_trunc_q  <= rx_trunc_d;
            rx_sat_q    <= rx_sat_d;
            cnt_q       <= cnt_d;
        end
    end

    // ---------------------------------------------------------------- compute machine
    reg  [3:0]      state_q, state_d;
    reg  [2:0]      lvl_q, lvl_d;
    reg  [2:0]      levels_q, levels_d;
    reg  [1:0]      mode_q, mode_d;
    reg  [7:0]      tag_q, tag_d;
    reg             bad_q, bad_d;
    reg             trunc_q, trunc_d;
    reg             sat_q, sat_d;

    wire thresholds = (mode_q == MODE_SOFT) || (mode_q == MODE_HARD);
    // a good frame is taken one cycle after its header at the earliest, so that the
    // frame's mode and levels (copied in S_STATUS and S_IDLE, one cycle before) are in
    // place when its first pass starts; a lone frame's level-1 analysis waits for
    // samples 0..7 anyway
    wire rx_good    = rx_hold_q &&
                      ((rx_q == R_RECV) || (rx_q == R_HELD && !rx_bad_q && !rx_trunc_q));
    wire rx_fail    = (rx_q == R_HELD) && (rx_bad_q || rx_trunc_q);
    // a pass has drained: pass_done registered (off the path from the MAC array's
    // busy flag to the next pass' set-up; one cycle per pass), not in the cycle after a
    // start (the register still holds the idle of the start cycle); the level-1
    // analysis also needs its frame closed (it is: its last reads are of the last
    // sample, but this does not rely on it)
    reg  pass_q, start_q;
    wire pass_ok    = pass_q && !start_q;
    wire ana_ok     = pass_ok && !((lvl_q == 3'd1) && (rx_q != R_HELD));
    // the level-1 analysis has drained: the input buffer is free
    wire a1_done    = (state_q == S_ANA) && ana_ok && (lvl_q == 3'd1);

    always @* begin
        state_d    = state_q;
        lvl_d      = lvl_q;
        levels_d   = levels_q;
        mode_d     = mode_q;
        tag_d      = tag_q;
        bad_d      = bad_q;
        trunc_d    = trunc_q;
        sat_d      = sat_q;
        ana_start  = 1'b0;
        syn_start  = 1'b0;
        dump_start = 1'b0;
        med_start  = 1'b0;
        thr_issue  = 1'b0;
        rx_free    = 1'b0;
        // the frame's mode and levels follow the receiver's header between frames (in
        // place before the frame's first pass starts, see rx_good)
        if (state_q == S_IDLE || state_q == S_STATUS) begin
            levels_d = rx_levels_q;
            mode_d   = rx_mode_q;
        end
        case (state_q)
            S_IDLE: begin
                tag_d   = rx_tag_q;
                bad_d   = rx_bad_q;
                trunc_d = rx_trunc_q;
                sat_d   = rx_sat_q;
                if (rx_good) begin
                    // the samples may still be arriving: the reader waits for each
                    lvl_d     = 3'd1;
                    ana_start = 1'b1;
                    state_d   = S_ANA;
                end else if (rx_fail) begin
                    rx_free = 1'b1;
                    state_d = S_STATUS;
                end
            end
            S_ANA: begin
                if (a1_done) begin
                    rx_free = 1'b1;
                    sat_d   = sat_q || rx_sat_q;
                    trunc_d = rx_trunc_q;
                end
                if (a1_done && rx_trunc_q) begin
                    state_d = S_STATUS;
                end else if (ana_ok) begin
                    if (thresholds) begin
                        med_start = 1'b1;
                        state_d   = S_MEDW;
                    end else if (lvl_q != levels_q) begin
                        lvl_d     = lvl_q + 1'b1;
                        ana_start = 1'b1;
                    end else if (mode_q == MODE_COEF) begin
                        dump_start = 1'b1;
                        state_d    = S_DUMP;
                    end else begin
                        syn_start = 1'b1;
                        state_d   = S_SYN;
                    end
                end
            end
            S_MEDW: begin
                if (!med_busy) begin
                    state_d = S_THR;
                end
            end
            S_THR: begin
                // T_lvl enters the MAC array while the next pass fills its window (no
                // MAC work for 10 words); the synthesis needs T_J written first
                thr_issue = 1'b1;
                if (lvl_q != levels_q) begin
                    lvl_d     = lvl_q + 1'b1;
                    ana_start = 1'b1;
                    state_d   = S_ANA;
                end else begin
                    state_d = S_THRW;
                end
            end
            S_THRW: begin
                if (!mac_busy) begin
                    syn_start = 1'b1;
                    state_d   = S_SYN;
                end
            end
            S_SYN: begin
                if (pass_ok) begin
                    if (lvl_q != 3'd1) begin
                        lvl_d     = lvl_q - 1'b1;
                        syn_start = 1'b1;
                    end else begin
                        state_d = S_STATUS;
                    end
                end
            end
            S_DUMP: begin
                if (rd_idle) begin
                    state_d = S_STATUS;
                end
            end
            S_STATUS: begin
                state_d = S_IDLE;
            end
            default: begin
                state_d = S_IDLE;
            end
        endcase
        if (out_sat) begin
            sat_d = 1'b1;
        end
        st_word = 32'd0;
        st_word[ST_TAG +: 8] = tag_q;
        st_word[ST_SAT]      = sat_q;
        st_word[ST_BAD]      = bad_q;
        st_word[ST_TRUNC]    = trunc_q;
    end

    always @(posedge clk) begin
        if (rst) begin
            state_q  <= S_IDLE;
            lvl_q    <= 3'd0;
            levels_q <= 3'd0;
            mode_q   <= MODE_SOFT;
            tag_q    <= 8'd0;
            bad_q    <= 1'b0;
            trunc_q  <= 1'b0;
            sat_q    <= 1'b0;
        end else if (adv) begin
            state_q  <= state_d;
            lvl_q    <= lvl_d;
            levels_q <= levels_d;
            mode_q   <= mode_d;
            tag_q    <= tag_d;
            bad_q    <= bad_d;
            trunc_q  <= trunc_d;
            sat_q    <= sat_d;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            pass_q  <= 1'b0;
            start_q <= 1'b0;
        end else if (adv) begin
            pass_q  <= pass_done;
            start_q <= ana_start || syn_start || dump_start || med_start || thr_issue;
        end
    end

    assign st_push   = (state_q == S_STATUS);
    assign s_read    = read_word && adv;
    assign start_lvl = lvl_d;
    assign smp_cnt   = cnt_q;
    assign smp_all   = (rx_q == R_HELD);
    assign lvl       = lvl_q;
    assign levels    = levels_q;
    assign mode      = mode_q;

endmodule

`resetall
