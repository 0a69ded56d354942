// Formal properties of matinv6x6's framing (docs/design.md §4.1), at its FSL ports, with
// the binary32 units replaced by formal/abstract/ (exact valid timing, free results and
// flags): the properties hold for any arithmetic. Read by Yosys' slang frontend;
// hierarchical references reach the frame receiver and transmitter (matinv_frame_rx,
// matinv_frame_tx) and the step the transmitter waits on, for the inductive invariants.
//
// Every input is free in every clock: FSL_Rst (after the first reset: a reset in any
// state), FSL_S_Exists, FSL_S_Data, FSL_S_Control, FSL_M_Full. The wrapper models, from
// the ports only, what §4.1 says the core does with the words it reads:
//   f_open, f_cnt: a frame is being read, f_cnt of its 36 words are in (a control word
//     starts one, a control word in mid frame restarts it, data words outside a frame
//     are dropped);
//   f_pend: a frame is complete (36 words) and its answer not yet sent;
//   f_out: data words of the answer written so far;
//   f_disc, f_stray: discarded partial frames since the last status word (a restart, or
//     the first of a run of stray words), saturating at 255.
// Properties (F_LIVE = 0, proved by k-induction):
//   - FSL_S_Read only while FSL_S_Exists; never while a complete frame is unanswered
//     (a new frame is read after the status word);
//   - FSL_M_Write never while FSL_M_Full; only for a complete frame; its 36 data words
//     (control 0), then exactly one status word (control 1), nothing more: one output
//     frame of 37 words per input frame;
//   - the status word: bits 15:8 = the modelled discard count, bits 31:16 and 7:3 = 0;
//   - reset in any state: the next clock the core is idle (reads a waiting word, writes
//     nothing, and the model's empty state is its own).
// With F_LIVE = 1 (a bounded check, not induction): a complete frame is answered within
// F_BOUND clocks with FSL_M_Full = 0 (the answer's progress depends on the pipeline,
// which this proof deliberately does not constrain).
// Covers (F_DEEP = 0): a restart and a stray run counted. With F_DEEP = 1 (the
// frame_reach task, a whole frame deep) one reach target instead: a status word written
// that reports a truncated frame (a nonzero discard count), after a write held off by
// FSL_M_Full; a trace violating reach_frame is its witness.

`default_nettype none

module matinv6x6_formal #(
    parameter integer C_PIVOT       = 0,
    parameter integer C_LANES       = 6,
    parameter integer C_MUL_LATENCY = 1,
    parameter integer C_ADD_LATENCY = 1,
    parameter integer C_RECIP       = 1,
    parameter integer C_DIV_RADIX_BITS = 4,
    parameter integer C_DIV_LATENCY = 9,
    parameter integer C_MEM_STYLE   = 2,
    // one frame at a time: the model below reads no word while a frame is unanswered
    // (C_FRAME_BUFFERS = 2 reads the next frame meanwhile: matinv6x6_fb2_formal.sv)
    parameter integer C_FRAME_BUFFERS = 1,
    parameter integer F_LIVE        = 0,
    parameter integer F_BOUND       = 200,
    // 1: the input data are 0 (the reach task: a witness needs no particular data, and
    // constant data make the data path constant)
    parameter integer F_ZERO_DATA   = 0,
    // 1: the reach target of a whole frame (see below)
    parameter integer F_DEEP        = 0
) (
    input wire        clk,
    input wire        rst,
    input wire        s_exists,
    input wire [31:0] s_data,
    input wire        s_control,
    input wire        m_full
);

    wire        s_read;
    // deep tasks (F_ZERO_DATA = 1): the core reads constant 0 data, so its memories and
    // data registers hold constants that the .sby's opt removes (the solver sees only
    // the control); the assumption below states the same for the other tasks' reading
    wire [31:0] s_data_dut = (F_ZERO_DATA != 0) ? 32'd0 : s_data;
    wire        m_write;
    wire [31:0] m_data;
    wire        m_control;

    matinv6x6 #(
        .C_PIVOT(C_PIVOT), .C_LANES(C_LANES),
        .C_MUL_LATENCY(C_MUL_LATENCY), .C_ADD_LATENCY(C_ADD_LATENCY),
        .C_RECIP(C_RECIP), .C_DIV_RADIX_BITS(C_DIV_RADIX_BITS),
        .C_DIV_LATENCY(C_DIV_LATENCY), .C_MEM_STYLE(C_MEM_STYLE),
        .C_FRAME_BUFFERS(C_FRAME_BUFFERS)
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
    reg        f_pend = 1'b0;
    reg  [5:0] f_out = 6'd0;
    reg  [7:0] f_disc = 8'd0;
    reg        f_stray = 1'b0;
    reg  [8:0] f_wait = 9'd0;
    reg        f_done = 1'b0;           // covers
    reg        f_trunc_rep = 1'b0;
    reg        f_held = 1'b0;

    wire f_start = rd && s_control;
    wire f_word  = rd && !s_control && f_open;
    wire f_drop  = rd && !s_control && !f_open;
    wire f_disc_ev = (f_start && f_open) || (f_drop && !f_stray);

    always @(*) if (!f_init) assume (rst);
    always @(*) if (F_ZERO_DATA != 0) assume (s_data == 32'd0);

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init  <= 1'b1;
            f_open  <= 1'b0;
            f_cnt   <= 6'd0;
            f_pend  <= 1'b0;
            f_out   <= 6'd0;
            f_disc  <= 8'd0;
            f_stray <= 1'b0;
            f_wait  <= 9'd0;
        end else begin
            if (f_start) begin
                f_open <= 1'b1;
                f_cnt  <= 6'd1;
            end else if (f_word) begin
                f_cnt <= f_cnt + 6'd1;
                if (f_cnt == LAST_WORD) begin
                    f_open <= 1'b0;
                    f_pend <= 1'b1;
                end
            end
            if (f_drop) begin
                f_stray <= 1'b1;
            end else if (f_start) begin
                f_stray <= 1'b0;
            end
            if (st_wr) begin
                f_pend <= 1'b0;
                f_out  <= 6'd0;
                f_disc <= 8'd0;
            end else begin
                if (wr) f_out <= f_out + 6'd1;
                if (f_disc_ev && f_disc != 8'hFF) f_disc <= f_disc + 8'd1;
            end
            if (st_wr || !f_pend) begin
                f_wait <= 9'd0;
            end else if (!m_full && f_wait != 9'h1FF) begin
                f_wait <= f_wait + 9'd1;
            end
        end
        if (f_init && !rst) begin
            if (st_wr) f_done <= 1'b1;
            if (st_wr && m_data[15:8] != 8'd0) f_trunc_rep <= 1'b1;
            if (m_full && dut.u_tx.cnt_q != 3'd0) begin
                f_held <= 1'b1;
            end
        end
    end

    // ------------------------------------------------------------------ ports
    always @(*) if (f_init) begin
        if (s_read) assert (s_exists);
        if (f_pend) assert (!s_read);
        if (m_write) assert (!m_full);
        if (wr) assert (f_pend);
        if (wr) assert (m_control == (f_out == N_DATA));
        if (st_wr) begin
            assert (m_data[15:8] == f_disc);
            assert (m_data[31:16] == 16'd0 && m_data[7:3] == 5'd0);
        end
        assert (f_out <= N_DATA);
        if (!f_pend) assert (f_out == 6'd0);
        if (f_open) assert (f_cnt >= 6'd1 && f_cnt <= LAST_WORD);
        assert (!(f_open && f_pend));
        // the clock after a reset: idle
        if (f_rst_past) begin
            assert (s_read == s_exists);
            assert (!m_write);
        end
        // the frame_live bound (labelled: the deep task keeps only live_* assertions)
        if (F_LIVE != 0) begin
            live_wait: assert (f_wait <= F_BOUND[8:0]);
        end
    end

    // ------------------------------------------------------------------ invariants
    // the receiver's state is the model's, the transmitter's position is f_out
    wire [1:0] rx_state = dut.u_rx.g_direct.fstate_q;
    wire [5:0] rx_pos   = 6'd6 * {3'd0, dut.u_rx.g_direct.row_q} + {3'd0, dut.u_rx.g_direct.col_q};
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
        integer k;
        reg [1:0] a;
        f_qok = 1'b1;
        for (k = 0; k < 4; k = k + 1) begin
            a = dut.u_tx.rp_q + k[1:0];
            if (k < dut.u_tx.cnt_q) begin
                if (dut.u_tx.qc_q[a] != (f_out + k[5:0] == N_DATA)) f_qok = 1'b0;
                if (dut.u_tx.qc_q[a] && (dut.u_tx.qd_q[a][15:8] != f_disc ||
                    dut.u_tx.qd_q[a][31:16] != 16'd0 || dut.u_tx.qd_q[a][7:3] != 5'd0)) begin
                    f_qok = 1'b0;
                end
            end
        end
    end
    always @(*) if (f_init) begin
        assert (rx_state != 2'd3);
        assert ((rx_state == 2'd1) == f_open);
        assert ((rx_state == 2'd2) == f_pend);
        if (f_open) assert (rx_pos == f_cnt && dut.u_rx.g_direct.col_q <= 3'd5);
        assert (dut.u_rx.g_direct.discards_q == f_disc);
        assert (dut.u_rx.g_direct.stray_q == f_stray);
        assert (dut.u_tx.step <= 3'd6);
        assert (dut.u_tx.j_q <= 3'd5);
        assert (dut.u_tx.st_q == (dut.u_tx.i_q == 3'd6));
        if (dut.u_tx.i_q == 3'd6) assert (dut.u_tx.j_q == 3'd0);
        if (dut.u_tx.done_q) assert (dut.u_tx.st_q);
        assert (dut.u_tx.cnt_q <= 3'd4);
        assert (tx_fly <= 6'd4);
        assert (dut.u_tx.wp_q == dut.u_tx.rp_q + dut.u_tx.cnt_q[1:0]);
        if (dut.u_tx.out_on) begin
            assert (tx_iss == f_out + tx_fly);
            assert (f_qok);
            if (dut.u_tx.v2_q) assert (dut.u_tx.s2_q == (tx_w2 == N_DATA));
            if (dut.u_tx.v1_q) assert (dut.u_tx.s1_q == (tx_w1 == N_DATA));
        end else begin
            assert (f_out == 6'd0);
        end
        if (!dut.u_tx.out_on) begin
            assert (dut.u_tx.cnt_q == 3'd0 && !dut.u_tx.v1_q && !dut.u_tx.v2_q);
        end
        if (f_pend && !dut.u_tx.out_on) begin
            assert (tx_pos == 6'd0 && !dut.u_tx.st_q && !dut.u_tx.done_q);
        end
    end

    // ------------------------------------------------------------------ covers
    // F_DEEP = 0: the covers of the input side, reached in a few clocks (a restart
    // counted, a stray run counted once)
    always @(*) if (f_init && !rst) begin
        if (F_DEEP == 0) begin
            cover (f_open && f_disc == 8'd2 && !f_stray);
            cover (f_open && f_cnt == 6'd3 && f_disc == 8'd1);
        end
    end

    // ------------------------------------------------------------------ deep reach
    // F_DEEP = 1 (the frame_reach task, expect fail): a trace violating reach_frame is
    // the witness of a whole frame: a status word written (f_done) that reports a
    // truncated frame (f_trunc_rep: discard count nonzero), after an output word was
    // held off by FSL_M_Full (f_held). The .sby removes every other assertion.
    always @(*) if (f_init && !rst) begin
        if (F_DEEP != 0) begin
            reach_frame: assert (!(f_done && f_trunc_rep && f_held));
        end
    end

endmodule
