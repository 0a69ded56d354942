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
// truncated); pass starts (one cycle each, with the level in start_lvl; all registers)
// and the frame's level, level count and mode; the parts' idle flags (and the MAC
// array's busy flag of the next cycle); the status word for the output FIFO. Every register advances only when adv = 1.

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
    output wire                    ana_start,
    output wire                    syn_start,
    output wire                    dump_start,
    output wire                    med_start,
    output wire                    thr_issue,
    output wire [2:0]              start_lvl,
    output wire [2:0]              lvl,
    output wire [2:0]              levels,
    output wire [1:0]              mode,

    // the parts
    input  wire                    pass_done,    // reader, feed and MAC array idle
    input  wire                    rd_idle,      // the reader is idle (the dump is out)
    input  wire                    med_busy,
    input  wire                    mac_busy,
    input  wire                    mac_busy_next, // mac_busy of the next cycle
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
    // a pass has drained: pass_done registered (off the path from the MAC array's
    // busy flag to the next pass' set-up; one cycle per pass), not in the cycle after a
    // start (the register still holds the idle of the start cycle)
    reg             pass_q, start_q;

    // The pass starts and the level they start, as a function of the registers (and
    // the MAC array's busy flag) they depend on: evaluated on the registers for the
    // machine's own transitions, and on the values the registers load (mac_busy_next:
    // the MAC array's busy flag of the next cycle) for the start outputs, which are
    // registers of their own, formed one clock earlier (each start fans out to the
    // set-up of a part: no logic in front of that fan-out). Returns {ana_start,
    // syn_start, dump_start, med_start, thr_issue, the level after this cycle}.
    //  - a good frame is taken one cycle after its header at the earliest, so that the
    //    frame's mode and levels (copied in S_STATUS and S_IDLE, one cycle before) are
    //    in place when its first pass starts; a lone frame's level-1 analysis waits for
    //    samples 0..7 anyway;
    //  - the level-1 analysis also needs its frame closed (it is: its last reads are of
    //    the last sample, but this does not rely on it); a frame truncated during it
    //    goes to its status word once that pass has drained.
    localparam integer P_ANA = 7, P_SYN = 6, P_DUMP = 5, P_MED = 4, P_THR = 3;

    function [7:0] plan(input [3:0] st, input [2:0] lv, input [2:0] lvs, input [1:0] md,
                        input pass, input started, input [1:0] rx, input hold,
                        input rbad, input rtrunc, input mbusy);
        reg pass_ok, ana_ok, good, thr;
        begin
            pass_ok = pass && !started;
            ana_ok  = pass_ok && !((lv == 3'd1) && (rx != R_HELD));
            good    = hold && ((rx == R_RECV) || (rx == R_HELD && !rbad && !rtrunc));
            thr     = (md == MODE_SOFT) || (md == MODE_HARD);
            plan    = {5'b00000, lv};
            case (st)
                S_IDLE: begin
                    // the samples may still be arriving: the reader waits for each
                    if (good) begin
                        plan = {5'b10000, 3'd1};
                    end
                end
                S_ANA: begin
                    if (ana_ok && !((lv == 3'd1) && rtrunc)) begin
                        if (thr) begin
                            plan[P_MED] = 1'b1;
                        end else if (lv != lvs) begin
                            plan = {5'b10000, lv + 3'd1};
                        end else if (md == MODE_COEF) begin
                            plan[P_DUMP] = 1'b1;
                        end else begin
                            plan[P_SYN] = 1'b1;
                        end
                    end
                end
                S_THR: begin
                    // T_lvl enters the MAC array while the next pass fills its window
                    // (no MAC work for 10 words); the synthesis needs T_J written first
                    plan[P_THR] = 1'b1;
                    if (lv != lvs) begin
                        plan = {5'b10001, lv + 3'd1};
                    end
                end
                S_THRW: begin
                    if (!mbusy) begin
                        plan[P_SYN] = 1'b1;
                    end
                end
                S_SYN: begin
                    if (pass_ok && (lv != 3'd1)) begin
                        plan = {5'b01000, lv - 3'd1};
                    end
                end
                default: begin
                    plan = {5'b00000, lv};
                end
            endcase
        end
    endfunction

    wire [7:0] now = plan(state_q, lvl_q, levels_q, mode_q, pass_q, start_q, rx_q, rx_hold_q,
                          rx_bad_q, rx_trunc_q, mac_busy);
    wire       ana_go  = now[P_ANA];
    wire       syn_go  = now[P_SYN];
    wire       dump_go = now[P_DUMP];
    wire       med_go  = now[P_MED];
    wire       thr_go  = now[P_THR];
    wire       rx_fail = (rx_q == R_HELD) && (rx_bad_q || rx_trunc_q);
    // the level-1 analysis has drained: the input buffer is free
    wire       a1_done = (state_q == S_ANA) && pass_q && !start_q && (lvl_q == 3'd1) &&
                         (rx_q == R_HELD);

    always @* begin
        state_d    = state_q;
        lvl_d      = now[2:0];
        levels_d   = levels_q;
        mode_d     = mode_q;
        tag_d      = tag_q;
        bad_d      = bad_q;
        trunc_d    = trunc_q;
        sat_d      = sat_q;
        rx_free    = 1'b0;
        // the frame's mode and levels follow the receiver's header between frames (in
        // place before the frame's first pass starts, see plan)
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
                if (ana_go) begin
                    state_d = S_ANA;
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
                end else if (med_go) begin
                    state_d = S_MEDW;
                end else if (dump_go) begin
                    state_d = S_DUMP;
                end else if (syn_go) begin
                    state_d = S_SYN;
                end
            end
            S_MEDW: begin
                if (!med_busy) begin
                    state_d = S_THR;
                end
            end
            S_THR: begin
                state_d = ana_go ? S_ANA : S_THRW;
            end
            S_THRW: begin
                if (syn_go) begin
                    state_d = S_SYN;
                end
            end
            S_SYN: begin
                if (pass_q && !start_q && (lvl_q == 3'd1)) begin
                    state_d = S_STATUS;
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

    // the start outputs: plan of the next cycle, from the values the registers load
    wire       start_any = ana_go || syn_go || dump_go || med_go || thr_go;
    wire [7:0] next = plan(state_d, lvl_d, levels_d, mode_d, pass_done, start_any, rx_d,
                           rx_q != R_IDLE, rx_bad_d, rx_trunc_d, mac_busy_next);
    reg  [7:0] next_q;

    always @(posedge clk) begin
        if (rst) begin
            pass_q  <= 1'b0;
            start_q <= 1'b0;
            next_q  <= 8'd0;
        end else if (adv) begin
            pass_q  <= pass_done;
            start_q <= start_any;
            next_q  <= next;
        end
    end

    assign ana_start  = next_q[P_ANA];
    assign syn_start  = next_q[P_SYN];
    assign dump_start = next_q[P_DUMP];
    assign med_start  = next_q[P_MED];
    assign thr_issue  = next_q[P_THR];
    assign start_lvl  = next_q[2:0];
    assign st_push    = (state_q == S_STATUS);
    assign s_read     = read_word && adv;
    assign smp_cnt    = cnt_q;
    assign smp_all    = (rx_q == R_HELD);
    assign lvl        = lvl_q;
    assign levels     = levels_q;
    assign mode       = mode_q;

endmodule

`resetall
