// Formal properties of dwt_db5_pipeline's framing (docs/design.md §4.2), with the MAC
// array replaced by formal/abstract/dwt_mac.v (exact valid, tag and busy timing, a free
// sum): the properties hold for any data. Read by Yosys' slang frontend; hierarchical
// references reach the frame state machine (dwt_frame), the idle flags it waits on and
// the write side of the output FIFO (dwt_out's fifo_fwft).
//
// Every input is free in every clock: FSL_Rst (after the first reset: a reset in any
// state), FSL_S_Exists, FSL_S_Data, FSL_S_Control, FSL_M_Full. The words of a frame are
// checked where they enter the output FIFO (push = its wr_en, din = {control, data}):
// fifo_fwft's own proof (formal/fifo_fwft.sby: no loss, no duplication, order and
// integrity) carries them unchanged to FSL_M_*. The wrapper models, from the input
// ports only, what §4.2 says (issue 13: the next frame is read while the previous one
// is answered):
//   f_n: unanswered frames, oldest first (f_*0, f_*1: tag, bad, f_exp data words its
//     output frame has, closed = all C_WINDOW samples read); the newest is open while
//     it is not closed (f_cnt samples in); a truncated frame stays open until its
//     status word, which answers the oldest; f_push: data words pushed for the oldest.
// Properties (F_LIVE = 0, k-induction):
//   - FSL_S_Read only while FSL_S_Exists; a header read only when no frame is open
//     and at most one is unanswered; FSL_M_Write never while FSL_M_Full;
//   - data words pushed only for the oldest unanswered frame, with a good header;
//   - one status word per frame, in order: tag = the oldest's, bit 17 = bad header,
//     bit 18 = the frame was not complete (a control word came before its C_WINDOW-th
//     sample), bits 31:19, 7:0 = 0; none without an unanswered frame;
//   - reset in any state: the next clock the core is idle (reads a waiting word, pushes
//     and writes nothing).
// With F_LIVE = 1 (a bounded check): also the output length (data only for a complete
// frame, f_push < f_exp at every data push, f_push = f_exp at its status word) and the
// oldest complete frame answered within F_BOUND clocks with FSL_M_Full = 0. These
// depend on the read, feed and MAC pipelines, which this proof deliberately does not
// constrain, so they are checked to a bound.
// Covers (F_DEEP = 1): an output frame completed, a truncated frame reported, the output
// link full with a word waiting, a header read while another frame is unanswered;
// (F_DEEP = 0) a truncated frame's status word, a bad header's frame consumed and
// answered, the output link full with a word waiting. With F_REACH = 1 (the frame_reach
// task) one reach target instead: a good header's output frame completed, a truncated
// frame reported, the output link full with a word waiting; a trace violating
// reach_frame is its witness.

`default_nettype none

module dwt_db5_pipeline_formal #(
    parameter integer C_WINDOW       = 10,
    parameter integer C_MAX_LEVELS   = 1,
    parameter integer C_DATA_WIDTH   = 8,
    parameter integer C_MACS         = 10,
    parameter integer C_MEDIAN_STYLE = 1,
    parameter integer C_MEM_STYLE    = 2,
    parameter integer F_LIVE         = 0,
    parameter integer F_BOUND        = 200,
    // 1: the input data are 0 except the header's fields (the deep tasks)
    parameter integer F_ZERO_DATA    = 0,
    // 1: the covers of whole frames (frame_deep_cover)
    parameter integer F_DEEP         = 0,
    // 1: the reach target of whole frames (frame_reach, see below)
    parameter integer F_REACH        = 0
) (
    input wire        clk,
    input wire        rst,
    input wire        s_exists,
    input wire [31:0] s_data,
    input wire        s_control,
    input wire        m_full
);

    wire        s_read;
    // deep tasks (F_ZERO_DATA = 1): the core reads constant 0 samples (headers stay
    // free), so its sample memories and data registers hold constants that the .sby's
    // opt removes; the assumption below states the same for the model's reading
    wire [31:0] s_data_dut = (F_ZERO_DATA != 0 && !s_control) ? 32'd0 : s_data;
    wire        m_write;
    wire [31:0] m_data;
    wire        m_control;

    dwt_db5_pipeline #(
        .C_WINDOW(C_WINDOW), .C_MAX_LEVELS(C_MAX_LEVELS), .C_DATA_WIDTH(C_DATA_WIDTH),
        .C_MACS(C_MACS), .C_MEDIAN_STYLE(C_MEDIAN_STYLE), .C_MEM_STYLE(C_MEM_STYLE)
    ) dut (
        .FSL_Clk(clk), .FSL_Rst(rst),
        .FSL_S_Clk(1'b0), .FSL_S_Read(s_read), .FSL_S_Data(s_data_dut),
        .FSL_S_Control(s_control), .FSL_S_Exists(s_exists),
        .FSL_M_Clk(1'b0), .FSL_M_Write(m_write), .FSL_M_Data(m_data),
        .FSL_M_Control(m_control), .FSL_M_Full(m_full));

    // ------------------------------------------------------------------ model
    // output length of mode 3: [cA_J, cD_J, ..., cD_1], L_j = floor((L_{j-1} + 9) / 2)
    function integer coef_words(input integer levels);
        integer j, len, sum;
        begin
            len = C_WINDOW;
            sum = 0;
            for (j = 1; j <= 5; j = j + 1) begin
                if (j <= levels) begin
                    len = (len + 9) / 2;
                    sum = sum + len;
                end
            end
            coef_words = sum + len;
        end
    endfunction

    localparam [10:0] N_WIN = C_WINDOW[10:0];

    wire        push     = dut.u_out.u_fifo.wr_en;
    wire [32:0] din      = dut.u_out.u_fifo.din;
    wire        push_dat = push && !din[32];
    wire        push_st  = push && din[32];

    wire [2:0] h_levels = s_data[2:0];
    wire [1:0] h_mode   = s_data[5:4];
    wire       h_bad    = (h_levels == 3'd0) || (h_levels > C_MAX_LEVELS[2:0]) ||
                          s_data[3] || (s_data[7:6] != 2'b00);
    reg  [10:0] h_exp;
    always @(*) begin
        h_exp = N_WIN;
        if (h_bad) begin
            h_exp = 11'd0;
        end else if (h_mode == 2'd3) begin
            h_exp = coef_words(1);
            if (h_levels == 3'd2) h_exp = coef_words(2);
            if (h_levels == 3'd3) h_exp = coef_words(3);
            if (h_levels == 3'd4) h_exp = coef_words(4);
            if (h_levels == 3'd5) h_exp = coef_words(5);
        end
    end

    reg         f_init = 1'b0;
    reg         f_rst_past = 1'b0;
    // unanswered frames, oldest first (at most two: the one being computed and the next)
    reg  [1:0]  f_n = 2'd0;
    reg         f_cl0 = 1'b0, f_cl1 = 1'b0;      // closed: all C_WINDOW samples read
    reg         f_bad0 = 1'b0, f_bad1 = 1'b0;
    reg  [7:0]  f_tag0 = 8'd0, f_tag1 = 8'd0;
    reg  [10:0] f_exp0 = 11'd0, f_exp1 = 11'd0;
    reg  [10:0] f_cnt = 11'd0;                   // samples of the newest frame
    reg  [10:0] f_push = 11'd0;                  // data words of the oldest pushed
    reg  [9:0]  f_wait = 10'd0;
    reg         f_done = 1'b0;
    reg         f_trunc_rep = 1'b0;
    reg         f_bad_rep = 1'b0;
    reg         f_held = 1'b0;
    reg         f_two = 1'b0;

    wire rd     = s_read;
    wire f_hdr  = rd && s_control;
    // the newest frame is open (reading samples); a truncated frame stays open in the
    // model until its status word (the truncated bit says so)
    wire f_open = (f_n != 2'd0) && !((f_n == 2'd1) ? f_cl0 : f_cl1);
    // the oldest frame's status word answers it
    wire f_pop  = push_st && (f_n != 2'd0);
    // a sample of the open frame (not of a truncated one being answered: a stray word)
    wire f_smp  = rd && !s_control && f_open && !(f_pop && f_n == 2'd1);
    wire [1:0] f_n_left = f_n - {1'b0, f_pop};

    always @(*) if (!f_init) assume (rst);
    always @(*) if (F_ZERO_DATA != 0) assume (s_control || s_data == 32'd0);

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init <= 1'b1;
            f_n    <= 2'd0;
            f_cnt  <= 11'd0;
            f_push <= 11'd0;
            f_wait <= 10'd0;
        end else begin
            // the oldest answered, then the newest's samples or a new header
            if (f_pop) begin
                f_cl0  <= f_cl1;
                f_bad0 <= f_bad1;
                f_tag0 <= f_tag1;
                f_exp0 <= f_exp1;
                f_push <= 11'd0;
            end else if (push_dat) begin
                f_push <= f_push + 11'd1;
            end
            if (f_smp && f_cnt == N_WIN - 11'd1) begin
                if (f_n == 2'd1 || (f_pop && f_n == 2'd2)) f_cl0 <= 1'b1;
                else f_cl1 <= 1'b1;
            end
            if (f_smp) f_cnt <= f_cnt + 11'd1;
            if (f_hdr) begin
                f_cnt <= 11'd0;
                if (f_n_left == 2'd0) begin
                    f_cl0  <= 1'b0;
                    f_bad0 <= h_bad;
                    f_tag0 <= s_data[15:8];
                    f_exp0 <= h_exp;
                end else begin
                    f_cl1  <= 1'b0;
                    f_bad1 <= h_bad;
                    f_tag1 <= s_data[15:8];
                    f_exp1 <= h_exp;
                end
            end
            f_n <= f_n_left + {1'b0, f_hdr};
            // a complete frame (the oldest) is answered within F_BOUND clocks
            if (f_pop || !(f_n != 2'd0 && f_cl0)) begin
                f_wait <= 10'd0;
            end else if (!m_full && f_wait != 10'h3FF) begin
                f_wait <= f_wait + 10'd1;
            end
        end
        if (f_init && !rst) begin
            if (push_st && f_cl0) f_done <= 1'b1;
            if (push_st && din[18]) f_trunc_rep <= 1'b1;
            if (push_st && din[17] && f_cl0) f_bad_rep <= 1'b1;
            if (m_full && dut.u_out.exists) f_held <= 1'b1;
            if (f_hdr && f_n_left == 2'd1) f_two <= 1'b1;
        end
    end

    // ------------------------------------------------------------------ properties
    always @(*) if (f_init) begin
        if (s_read) assert (s_exists);
        if (m_write) assert (!m_full);
        if (f_hdr) assert (!(f_open && !f_pop) && f_n_left <= 2'd1);
        if (push_dat) assert (f_n != 2'd0 && !f_bad0);
        if (push_st) begin
            assert (f_n != 2'd0);
            assert (din[15:8] == f_tag0 && din[17] == f_bad0);
            assert (din[31:19] == 13'd0 && din[7:0] == 8'd0);
            assert (din[18] == !f_cl0);
        end
        if (f_open) assert (f_cnt < N_WIN);
        if (f_rst_past) begin
            assert (s_read == s_exists);
            assert (!m_write && !push);
        end
        if (F_LIVE != 0) begin
            if (push_dat) assert (f_cl0 && f_push < f_exp0);
            if (push_st && f_cl0) assert (f_push == f_exp0);
            assert (f_wait <= F_BOUND[9:0]);
        end
    end

    // ------------------------------------------------------------------ invariants
    // the receiver holds the newest frame, the compute machine the oldest (the same
    // frame during its level-1 analysis); between frames the passes are idle
    localparam [1:0] R_IDLE = 2'd0, R_RECV = 2'd1, R_DISCARD = 2'd2, R_HELD = 2'd3;
    localparam [3:0] S_IDLE = 4'd0, S_ANA = 4'd3, S_DUMP = 4'd9, S_STATUS = 4'd10;
    wire [1:0] rx   = dut.u_frame.rx_q;
    wire [3:0] fsm  = dut.u_frame.state_q;
    wire       a1   = (fsm == S_ANA) && (dut.u_frame.lvl_q == 3'd1);
    wire       own  = (fsm != S_IDLE) && !a1;        // the compute machine's own frame
    wire       rx_on = (rx != R_IDLE);
    wire       between = (fsm == S_IDLE || fsm == S_STATUS);
    // the receiver's frame in the model
    wire       m_cl  = own ? f_cl1 : f_cl0;
    wire       m_bad = own ? f_bad1 : f_bad0;
    wire [7:0] m_tag = own ? f_tag1 : f_tag0;
    always @(*) if (f_init) begin
        assert (fsm <= 4'd10 && fsm != 4'd1 && fsm != 4'd2 && fsm != 4'd4);
        assert (f_n == {1'b0, rx_on} + {1'b0, own});
        if (rx_on) begin
            assert (dut.u_frame.rx_bad_q == m_bad && dut.u_frame.rx_tag_q == m_tag);
            assert ((rx == R_HELD && !dut.u_frame.rx_trunc_q) == m_cl);
            assert ((rx == R_DISCARD) == (m_bad && !m_cl && rx != R_HELD));
            if (!m_cl) assert (dut.u_frame.cnt_q == f_cnt);
            if (rx != R_HELD) assert (!dut.u_frame.rx_trunc_q);
            if (!m_bad) begin
                assert (dut.u_frame.rx_levels_q != 3'd0);
                assert (dut.u_frame.rx_levels_q <= C_MAX_LEVELS[2:0]);
            end
            // the frame's fields are copied the cycle before it is taken
            if (fsm == S_IDLE && dut.u_frame.rx_hold_q) begin
                assert (dut.u_frame.levels_q == dut.u_frame.rx_levels_q);
            end
            if (rx == R_HELD && !dut.u_frame.rx_trunc_q) assert (dut.u_frame.cnt_q == N_WIN);
        end
        if (a1) begin
            assert (rx_on && !dut.u_frame.rx_bad_q);
            assert (dut.u_frame.tag_q == f_tag0 && !dut.u_frame.bad_q);
        end
        if (own) begin
            assert (dut.u_frame.tag_q == f_tag0 && dut.u_frame.bad_q == f_bad0);
            if (fsm == S_STATUS) assert (dut.u_frame.trunc_q == !f_cl0);
            else assert (f_cl0 && !f_bad0);
        end
        if (between) begin
            assert (dut.rd_idle && dut.feed_idle && !dut.mac_busy);
        end
        // the registered pass end: the pipeline is still idle (nothing started since)
        if ((fsm == S_ANA || fsm == 4'd8) && dut.u_frame.pass_q && !dut.u_frame.start_q) begin
            assert (dut.rd_idle && dut.feed_idle && !dut.mac_busy);
        end
        if (!between) assert (!dut.u_frame.bad_q && !dut.u_frame.trunc_q);
        // the analyses count levels 1 .. J (no wrap back to level 1)
        if (fsm == S_ANA || fsm == 4'd5 || fsm == 4'd6 || fsm == 4'd7) begin
            assert (dut.u_frame.lvl_q != 3'd0 && dut.u_frame.lvl_q <= dut.u_frame.levels_q);
            assert (dut.u_frame.levels_q <= C_MAX_LEVELS[2:0]);
        end
        if (fsm == S_DUMP) assert (dut.feed_idle && !dut.mac_busy);
    end

    // ------------------------------------------------------------------ covers
    always @(*) if (f_init && !rst) begin
        if (F_DEEP != 0) begin
            cover (f_done);
            cover (f_trunc_rep && f_done);
            cover (f_held && f_done);
            cover (f_two && f_done);
        end else begin
            cover (f_trunc_rep);
            cover (f_bad_rep);
            cover (f_held);
        end
    end

    // ------------------------------------------------------------------ deep reach
    // F_REACH = 1 (the frame_reach task, expect fail): a trace violating reach_frame is
    // the witness of whole frames: an output frame of a good header completed
    // (f_good_done: a complete good frame's status word, not truncated, after all its
    // f_exp0 data words: what a hung or misreporting core cannot fake), a truncated frame
    // reported (f_trunc_rep) and the output link full with a word waiting (f_held).
    // The .sby removes every other assertion.
    // The search is narrowed (a witness under narrower inputs is still one): no reset
    // after the first, the input link never empty, every header 0x31 (tag 0, mode 3:
    // the coefficients, 1 level: the shortest answer).
    reg f_good_done = 1'b0;
    always @(*) if (F_REACH != 0 && f_init) begin
        assume (!rst && s_exists);
        if (s_control) assume (s_data == 32'h31);
    end
    always @(posedge clk) begin
        if (f_init && !rst && push_st && f_n != 2'd0 && f_cl0 && !f_bad0 && !din[18] &&
            f_push == f_exp0) begin
            f_good_done <= 1'b1;
        end
    end
    always @(*) if (f_init && !rst) begin
        if (F_REACH != 0) begin
            reach_frame: assert (!(f_good_done && f_trunc_rep && f_held));
        end
    end

endmodule
