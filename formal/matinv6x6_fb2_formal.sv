// Formal properties of matinv6x6's framing with two frame buffers (C_FRAME_BUFFERS = 2,
// docs/design.md §4.1: the next frame is read into the input buffer while the previous
// one computes, and a frame's answer is sent from the output memory while the next one
// computes), at its FSL ports, with the binary32 units replaced by formal/abstract/
// (exact valid timing, free results and flags): the properties hold for any
// arithmetic. Read by Yosys' slang frontend; hierarchical references reach the frame
// receiver (matinv_frame_rx's writer and replay), the sequencer's step and scoreboard
// (matinv_seq), the hand-off (matinv_handoff) and the transmitter (matinv_frame_tx),
// for the inductive invariants.
//
// Every input is free in every clock: FSL_Rst (after the first reset: a reset in any
// state), FSL_S_Exists, FSL_S_Data, FSL_S_Control, FSL_M_Full. The wrapper models, from
// the ports only, what §4.1 says the core does with the words it reads:
//   f_open, f_cnt: a frame is being read, f_cnt of its 36 words are in (a control word
//     starts one, a control word in mid frame restarts it, data words outside a frame
//     are dropped);
//   f_n: complete input frames not yet answered (their status word not yet written),
//     oldest first with their discard counts f_dq0, f_dq1, f_dq2;
//   f_wd, f_stray: partial frames discarded since the previous complete frame (a
//     restart, or the first of a run of stray words), saturating at 255: the count a
//     frame completed now gets;
//   f_out: data words of the oldest frame's answer written so far.
// The bound: at most three complete frames are unanswered (the one being sent, the one
// computing, the one complete in the input buffer: the computing one may issue its last
// step only once the one being sent is answered, and the buffered one is taken only
// after that), and no word is read while three are.
// Properties (proved by k-induction):
//   - FSL_S_Read only while FSL_S_Exists; f_n <= 3; FSL_S_Read never while f_n = 3
//     (both buffers busy: no word read that could be lost);
//   - FSL_M_Write never while FSL_M_Full; only while a complete frame is unanswered;
//     its 36 data words (control 0), then exactly one status word (control 1), for the
//     oldest unanswered frame: one output frame of 37 words per complete input frame, in
//     input order;
//   - the status word: bits 15:8 = the oldest unanswered frame's modelled discard count
//     (the partial frames between the previous complete frame and it), bits 31:16 and
//     7:3 = 0;
//   - reset in any state: the next clock the core is idle (reads a waiting word, writes
//     nothing, and the model's empty state is its own).
// Covers (F_DEEP = 0): a complete frame unanswered (computing) while the next one is
// read, after a restart of that one. With F_DEEP = 1 (the frame2_reach task, whole
// frames) one reach target instead: a status word written while the next frame, read
// while this one computed, is complete and waiting; a trace violating reach_ovl is its
// witness.

`default_nettype none

module matinv6x6_fb2_formal #(
    parameter integer C_PIVOT          = 0,
    parameter integer C_LANES          = 6,
    parameter integer C_MUL_LATENCY    = 1,
    parameter integer C_ADD_LATENCY    = 1,
    parameter integer C_RECIP          = 1,
    parameter integer C_DIV_RADIX_BITS = 4,
    parameter integer C_DIV_LATENCY    = 9,
    parameter integer C_MEM_STYLE      = 2,
    // 1: the input data are 0 (the reach task: a witness needs no particular data, and
    // constant data make the data path constant)
    parameter integer F_ZERO_DATA      = 0,
    // 1: the reach target of a whole answer (see below) instead of the covers,
    // searched with the inputs narrowed (a witness under them is a witness): no reset
    // after the first, the input link never empty, the output link never full
    parameter integer F_DEEP           = 0
) (
    input wire        clk,
    input wire        rst,
    input wire        s_exists,
    input wire [31:0] s_data,
    input wire        s_control,
    input wire        m_full
);

    wire        s_read;
    // the reach task (F_ZERO_DATA = 1): the core reads constant 0 data, so its memories
    // and data registers hold constants that the .sby's opt removes
    wire [31:0] s_data_dut = (F_ZERO_DATA != 0) ? 32'd0 : s_data;
    wire        m_write;
    wire [31:0] m_data;
    wire        m_control;

    matinv6x6 #(
        .C_PIVOT(C_PIVOT), .C_LANES(C_LANES),
        .C_MUL_LATENCY(C_MUL_LATENCY), .C_ADD_LATENCY(C_ADD_LATENCY),
        .C_RECIP(C_RECIP), .C_DIV_RADIX_BITS(C_DIV_RADIX_BITS),
        .C_DIV_LATENCY(C_DIV_LATENCY), .C_MEM_STYLE(C_MEM_STYLE),
        .C_FRAME_BUFFERS(2)
    ) dut (
        .FSL_Clk(clk), .FSL_Rst(rst),
        .FSL_S_Clk(1'b0), .FSL_S_Read(s_read), .FSL_S_Data(s_data_dut),
        .FSL_S_Control(s_control), .FSL_S_Exists(s_exists),
        .FSL_M_Clk(1'b0), .FSL_M_Write(m_write), .FSL_M_Data(m_data),
        .FSL_M_Control(m_control), .FSL_M_Full(m_full));

    // ------------------------------------------------------------------ model
    localparam [5:0] LAST_WORD = 6'd35;
    localparam [5:0] N_DATA    = 6'd36;

    wire rd    = s_read && s_exists;
    wire wr    = m_write && !m_full;
    wire st_wr = wr && m_control;

    reg        f_init = 1'b0;
    reg        f_rst_past = 1'b0;
    reg        f_open = 1'b0;
    reg  [5:0] f_cnt = 6'd0;
    reg  [1:0] f_n = 2'd0;
    reg  [7:0] f_dq0 = 8'd0;
    reg  [7:0] f_dq1 = 8'd0;
    reg  [7:0] f_dq2 = 8'd0;
    reg  [7:0] f_wd = 8'd0;
    reg        f_stray = 1'b0;
    reg  [5:0] f_out = 6'd0;
    reg        f_rs = 1'b0;             // cover: a restart while a frame is unanswered
    reg        f_ov = 1'b0;             // reach: a status word with the next frame waiting

    wire f_start   = rd && s_control;
    wire f_word    = rd && !s_control && f_open;
    wire f_drop    = rd && !s_control && !f_open;
    wire f_disc_ev = (f_start && f_open) || (f_drop && !f_stray);
    wire f_compl   = f_word && f_cnt == LAST_WORD;
    // the queue after this clock's status word (pop), then the completed frame (push)
    wire [1:0] f_n_pop = st_wr ? f_n - 2'd1 : f_n;

    always @(*) if (!f_init) assume (rst);
    always @(*) if (F_ZERO_DATA != 0) assume (s_data == 32'd0);
    always @(*) if (F_DEEP != 0 && f_init) assume (!rst && s_exists && !m_full);

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init    <= 1'b1;
            f_open    <= 1'b0;
            f_cnt     <= 6'd0;
            f_n       <= 2'd0;
            f_wd      <= 8'd0;
            f_stray   <= 1'b0;
            f_out     <= 6'd0;
        end else begin
            if (f_start) begin
                f_open <= 1'b1;
                f_cnt  <= 6'd1;
            end else if (f_word) begin
                f_cnt <= f_cnt + 6'd1;
                if (f_cnt == LAST_WORD) begin
                    f_open <= 1'b0;
                end
            end
            if (f_drop) begin
                f_stray <= 1'b1;
            end else if (f_start) begin
                f_stray <= 1'b0;
            end
            if (f_compl) begin
                f_wd <= 8'd0;
            end else if (f_disc_ev && f_wd != 8'hFF) begin
                f_wd <= f_wd + 8'd1;
            end
            // the unanswered frames' discard counts, oldest first
            if (st_wr) begin
                f_dq0 <= f_dq1;
                f_dq1 <= f_dq2;
            end
            if (f_compl) begin
                if (f_n_pop == 2'd0) f_dq0 <= f_wd;
                if (f_n_pop == 2'd1) f_dq1 <= f_wd;
                if (f_n_pop == 2'd2) f_dq2 <= f_wd;
            end
            f_n <= f_n_pop + {1'b0, f_compl};
            if (st_wr) begin
                f_out <= 6'd0;
            end else if (wr) begin
                f_out <= f_out + 6'd1;
            end
            if (f_init && f_start && f_open && f_n != 2'd0) f_rs <= 1'b1;
            if (f_init && st_wr && f_n == 2'd2) f_ov <= 1'b1;
        end
    end

    // ------------------------------------------------------------------ ports
    always @(*) if (f_init) begin
        if (s_read) assert (s_exists);
        assert (f_n <= 2'd3);
        if (f_n == 2'd3) assert (!s_read);
        if (m_write) assert (!m_full);
        if (wr) assert (f_n != 2'd0);
        if (wr) assert (m_control == (f_out == N_DATA));
        if (st_wr) begin
            assert (m_data[15:8] == f_dq0);
            assert (m_data[31:16] == 16'd0 && m_data[7:3] == 5'd0);
        end
        assert (f_out <= N_DATA);
        if (f_n == 2'd0) assert (f_out == 6'd0);
        if (f_open) assert (f_cnt >= 6'd1 && f_cnt <= LAST_WORD);
        // the clock after a reset: idle
        if (f_rst_past) begin
            assert (s_read == s_exists);
            assert (!m_write);
        end
    end

    // ------------------------------------------------------------------ invariants
    // the receiver: writer (ws: idle, loading, full), replay (es: idle, loading, running)
    localparam [1:0] W_IDLE = 2'd0;
    localparam [1:0] W_LOAD = 2'd1;
    localparam [1:0] W_FULL = 2'd2;
    localparam [1:0] E_IDLE = 2'd0;
    localparam [1:0] E_LOAD = 2'd1;
    localparam [1:0] E_RUN  = 2'd2;
    localparam [5:0] POS_END = {3'd6, 3'd0};
    localparam [5:0] POS_LAST = {3'd5, 3'd5};
    wire [1:0] ws      = dut.u_rx.g_buffered.ws_q;
    wire [1:0] es      = dut.u_rx.g_buffered.es_q;
    wire [5:0] wpos    = dut.u_rx.g_buffered.wpos_q;
    wire [5:0] rpos    = dut.u_rx.g_buffered.rpos_q;
    wire       taken   = dut.u_rx.g_buffered.taken_q;
    wire [7:0] bdisc   = dut.u_rx.g_buffered.bdisc_q;
    wire [7:0] edisc   = dut.u_rx.g_buffered.edisc_q;
    wire       rd_st   = dut.u_rx.g_buffered.rd_start_q;
    wire       rd_wd   = dut.u_rx.g_buffered.rd_word_q;
    wire [5:0] rd_pos  = dut.u_rx.g_buffered.rd_pos_q;
    wire       in_st   = dut.u_rx.g_buffered.in_start_q;
    wire       in_wd   = dut.u_rx.g_buffered.in_word_q;
    wire [5:0] in_pos  = {dut.u_rx.g_buffered.in_row_q, dut.u_rx.g_buffered.in_col_q};
    // linear word index of a {row, column} position
    function [5:0] lin(input [5:0] pos);
        lin = 6'd6 * {3'd0, pos[5:3]} + {3'd0, pos[2:0]};
    endfunction
    // a frame start (kill) is on its way through the replay's two stages: the
    // sequencer and the hand-off still hold the previous frame's state
    wire       kp      = rd_st || in_st;
    // the sequencer and the hand-off
    wire [2:0] c       = dut.u_seq.c_q;
    wire [2:0] k       = dut.u_seq.k_q;
    wire       act     = dut.u_seq.active_q;
    wire [2:0] row5    = dut.u_seq.rows_q[17:15];
    wire       busy    = dut.g_handoff.u_handoff.busy_q;
    wire       claimed = dut.g_handoff.u_handoff.claimed_q;
    wire [7:0] tdisc   = dut.g_handoff.u_handoff.disc_q;

    // where the unanswered complete frames are: T the transmitter's (hand-off busy),
    // S the sequencer's (complete: all replayed, or being replayed from a full buffer;
    // not yet handed off: unclaimed, or a newer frame's start on its way), B complete
    // in the input buffer and not yet taken
    wire       s_cpl   = (es == E_RUN) || (es == E_LOAD && taken && ws == W_FULL);
    wire       f_t     = busy;
    wire       f_s     = s_cpl && (kp || !claimed);
    wire       f_b     = (ws == W_FULL) && !taken;
    wire [7:0] v_s     = (es == E_RUN) ? edisc : bdisc;
    wire [1:0] f_where = {1'b0, f_t} + {1'b0, f_s} + {1'b0, f_b};

    always @(*) if (f_init) begin
        // writer
        assert (ws != 2'd3 && es != 2'd3);
        assert ((ws == W_LOAD) == f_open);
        if (f_open) assert (lin(wpos) == f_cnt && wpos[2:0] <= 3'd5);
        if (ws == W_FULL) assert (wpos == POS_END);
        assert (dut.u_rx.g_buffered.stray_q == f_stray);
        assert (dut.u_rx.g_buffered.wdisc_q == f_wd);
        // replay
        if (es == E_IDLE) begin
            assert (!taken && !busy && !claimed && c == 3'd0 && !rd_wd && !in_wd);
        end
        if (es == E_LOAD && !taken) assert (ws == W_LOAD);
        if (taken && ws == W_IDLE) assert (es == E_RUN);
        if (taken && ws == W_LOAD) assert (es == E_LOAD);
        if (es == E_RUN) assert (rpos == POS_END);
        if (es == E_LOAD) assert (rpos[2:0] <= 3'd5 && rpos[5:3] <= 3'd5);
        if (es == E_LOAD && taken) begin
            if (ws == W_LOAD) assert (lin(rpos) <= lin(wpos));
        end
        if (rd_wd) assert (rd_pos[2:0] <= 3'd5 && rd_pos[5:3] <= 3'd5);
        if (rd_st) assert (rd_wd && rd_pos == 6'd0);
        // the replay's stages hold consecutive words, the next one at rpos
        if (rd_wd) assert (lin(rpos) == lin(rd_pos) + 6'd1);
        if (in_wd && rd_wd && !rd_st) assert (lin(rd_pos) == lin(in_pos) + 6'd1);
        if (in_wd && !rd_wd) assert (lin(rpos) == lin(in_pos) + 6'd1);
        if (in_wd) assert (in_pos[2:0] <= 3'd5 && in_pos[5:3] <= 3'd5);
        if (in_st) assert (in_wd && in_pos == 6'd0);
        // the last word on its way: the frame is replayed, its step 0 not yet issued
        if (rd_wd && rd_pos == POS_LAST) begin
            assert (es == E_RUN && c == 3'd0 && !kp && row5 != 3'd1);
        end
        if (in_wd && in_pos == POS_LAST) begin
            assert (es == E_RUN && c == 3'd0 && !kp && row5 != 3'd1);
        end
        // the sequencer works past step 0 only on a replayed frame
        if (!kp && es != E_RUN) assert (c == 3'd0 && row5 != 3'd1);
        if (kp) assert (c == 3'd0 || c == 3'd6);
        assert (c <= 3'd6 && k <= 3'd5);
        if (c == 3'd6 || (c == 3'd5 && (k != 3'd0 || act))) assert (claimed);
        if (c == 3'd6) assert (k == 3'd0 && !act);
        if (claimed && !kp) assert (es == E_RUN);
        // the frames' places and their discard counts, oldest first
        assert (f_where == f_n);
        case ({f_t, f_s, f_b})
            3'b100: assert (f_dq0 == tdisc);
            3'b010: assert (f_dq0 == v_s);
            3'b001: assert (f_dq0 == bdisc);
            3'b110: assert (f_dq0 == tdisc && f_dq1 == v_s);
            3'b101: assert (f_dq0 == tdisc && f_dq1 == bdisc);
            3'b011: assert (f_dq0 == v_s && f_dq1 == bdisc);
            3'b111: assert (f_dq0 == tdisc && f_dq1 == v_s && f_dq2 == bdisc);
            default: ;
        endcase
    end

    // the lanes' tag pipeline (read stage, operand register, multiplier, adder): every
    // op in flight was issued at a step 0 .. 5, so that no write-back sets a row's
    // score to 1 (loaded: only the replayed words do). Tags {kind, phys, grp, step,
    // last, pos}, 13 bits with 6 lanes (one group), the step at bits 6:4; the
    // multiplier's two stages (C_OPERAND_REG + C_MUL_LATENCY)
    localparam integer L_TW = 13;
    localparam integer L_MS = 1 + C_MUL_LATENCY;
    wire [L_MS-1:0]      mul_v = dut.u_lanes.u_mul_valid.g_shift.stage_q;
    wire [L_TW*L_MS-1:0] mul_t = dut.u_lanes.u_mul_tag.g_shift.stage_q;
    always @(*) if (f_init) begin : lanes_ok
        integer q;
        if (dut.u_lanes.s1_valid_q) assert (dut.u_lanes.s1_step_q <= 3'd5);
        if (dut.u_lanes.op_valid) assert (dut.u_lanes.op_step <= 3'd5);
        for (q = 0; q < L_MS; q = q + 1) begin
            if (mul_v[q]) assert (mul_t[L_TW*q + 4 +: 3] <= 3'd5);
        end
        if (dut.u_lanes.at_valid) assert (dut.wb_step <= 3'd5);
    end

    // the transmitter (out_on = the hand-off busy): its position is f_out
    wire [5:0] tx_pos   = 6'd6 * {3'd0, dut.u_tx.i_q} + {3'd0, dut.u_tx.j_q};
    // the transmitter reads ahead: words f_out .. f_out + cnt - 1 are queued (the head
    // first), then the read register's word (v2), then the memory read's (v1); word 36
    // is the status word. tx_iss: words read so far.
    wire [5:0] tx_iss   = tx_pos + {5'd0, dut.u_tx.done_q};
    wire [5:0] tx_fly   = {3'd0, dut.u_tx.cnt_q} + {5'd0, dut.u_tx.v2_q} + {5'd0, dut.u_tx.v1_q};
    wire [5:0] tx_w2    = f_out + {3'd0, dut.u_tx.cnt_q};
    wire [5:0] tx_w1    = tx_w2 + {5'd0, dut.u_tx.v2_q};
    reg        f_qok;
    always @(*) begin : queue_ok
        integer q;
        reg [1:0] a;
        f_qok = 1'b1;
        for (q = 0; q < 4; q = q + 1) begin
            a = dut.u_tx.rp_q + q[1:0];
            if (q < dut.u_tx.cnt_q) begin
                if (dut.u_tx.qc_q[a] != (f_out + q[5:0] == N_DATA)) f_qok = 1'b0;
                if (dut.u_tx.qc_q[a] && (dut.u_tx.qd_q[a][15:8] != f_dq0 ||
                    dut.u_tx.qd_q[a][31:16] != 16'd0 || dut.u_tx.qd_q[a][7:3] != 5'd0)) begin
                    f_qok = 1'b0;
                end
            end
        end
    end
    always @(*) if (f_init) begin
        assert (dut.u_tx.out_on == busy);
        assert (dut.u_tx.j_q <= 3'd5);
        assert (dut.u_tx.st_q == (dut.u_tx.i_q == 3'd6));
        if (dut.u_tx.i_q == 3'd6) assert (dut.u_tx.j_q == 3'd0);
        if (dut.u_tx.done_q) assert (dut.u_tx.st_q);
        assert (dut.u_tx.cnt_q <= 3'd4);
        assert (tx_fly <= 6'd4);
        assert (dut.u_tx.wp_q == dut.u_tx.rp_q + dut.u_tx.cnt_q[1:0]);
        if (busy) begin
            assert (tx_iss == f_out + tx_fly);
            assert (f_qok);
            if (dut.u_tx.v2_q) assert (dut.u_tx.s2_q == (tx_w2 == N_DATA));
            if (dut.u_tx.v1_q) assert (dut.u_tx.s1_q == (tx_w1 == N_DATA));
        end else begin
            assert (f_out == 6'd0);
            assert (dut.u_tx.cnt_q == 3'd0 && !dut.u_tx.v1_q && !dut.u_tx.v2_q);
        end
    end

    // ------------------------------------------------------------------ covers
    always @(*) if (f_init && !rst) begin
        // F_DEEP = 0: a complete frame unanswered (computing) and the next one being
        // read, after a restart of it (a control word in mid frame)
        if (F_DEEP == 0) begin
            cover (f_n == 2'd1 && f_open && f_cnt == 6'd2 && f_rs);
        end
    end

    // ------------------------------------------------------------------ deep reach
    // F_DEEP = 1 (the frame2_reach task, expect fail): a trace violating reach_ovl is
    // the witness of overlapped frames answered: a status word written (f_ov) while the
    // next frame, read while this one computed, is complete and waiting. The .sby
    // removes every other assertion.
    always @(*) if (f_init && !rst) begin
        if (F_DEEP != 0) begin
            reach_ovl: assert (!f_ov);
        end
    end

endmodule
