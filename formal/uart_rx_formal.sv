// Formal properties of hdl/uart/uart_rx.v against an arbitrary transmitter whose baud
// rate is off by up to the tolerance, read by Yosys' slang frontend.
//
// Time is counted in 16x ticks: the receiver acts only at ticks, so the proof gives it a
// tick every clock (the 2-clock synchroniser then delays every edge by the same 2 ticks,
// which moves no sample relative to the others). The transmitter model sends 8N1 frames
// with any data, a bit period of 16 * 256 / F_RATE ticks for a rate F_RATE (any
// constant in F_RATE_MIN..F_RATE_MAX, 256 = exact) and a falling start edge at any
// phase within a tick; its line position is f_pos = phase + k * F_RATE (4096 units a
// bit) k ticks after the start edge. Frames follow each other with at least F_GAP
// idle ticks, after an idle line of a whole frame time since reset (the receiver's
// arming rule). Properties:
//   - every frame is received once: valid exactly at the tick after the stop bit's vote
//     (16*9 + 9 + 2 ticks after the start edge, counting the synchroniser), with the
//     transmitted data, and no frame_err, brk or parity_err ever;
//   - busy exactly from the start bit's sample 0 to the stop bit's vote.
// At F_RATE_MAX = 268 (+4.69 %) the proof fails: with the start edge just after a tick,
// samples 8 and 9 of the last data bit fall into the stop bit.
// The invariants under "internal" tie the receiver's counters, samples and shift
// register to the model so that k-induction closes.

`default_nettype none

module uart_rx_formal #(
    // line position units a tick at the transmitter's rate; 256 = the exact baud rate
    parameter integer F_RATE_MIN = 241,    // -5.86 %
    parameter integer F_RATE_MAX = 267,    // +4.30 % (268, +4.69 %, fails: below)
    // idle ticks between the end of a stop bit and the next start bit
    parameter integer F_GAP      = 16,
    // 1: the deep reach targets below (the n81_reach_* tasks)
    parameter integer F_DEEP     = 0
) (
    input wire       clk,
    input wire       rst,
    input wire       f_go,       // the transmitter starts a frame when allowed
    input wire [7:0] f_din,      // its data
    input wire [7:0] f_phase_in  // its start edge within the tick (below F_RATE)
);

    localparam integer FB = 10;                 // 8N1
    localparam integer ARM = 16 * FB;           // idle ticks the receiver needs
    // ticks since the start edge (the line is low from k = 1): the receiver's sample 0
    // is at k = 3 (synchroniser), sample j at k = 3 + j, bit b's vote at j = 16*b + 9
    localparam [7:0]   K_DECIDE = 8'd156;       // 3 + 16*9 + 9: the stop bit's vote
    localparam [7:0]   K_VALID  = 8'd157;
    localparam [7:0]   K_DONE   = 8'd200;       // saturation: past the slowest stop bit

    wire [7:0] data;
    wire       valid;
    wire       parity_err;
    wire       frame_err;
    wire       brk;
    wire       busy;
    wire       line;

    reg        f_line = 1'b1;

    uart_rx #(.C_DATA_BITS(8), .C_USE_PARITY(0), .C_ODD_PARITY(0)) dut (
        .clk(clk), .rst(rst), .tick(1'b1), .rx(f_line),
        .data(data), .valid(valid), .parity_err(parity_err), .frame_err(frame_err),
        .brk(brk), .busy(busy), .line(line));

    // ------------------------------------------------------------------ transmitter
    reg  [8:0]  f_rate;                 // any constant in range
    reg         f_init = 1'b0;
    reg         f_rst_past = 1'b0;
    reg  [8:0]  f_up = 9'd0;            // ticks since reset, saturating at ARM + 2
    reg         f_first = 1'b1;         // no frame since reset
    reg         f_tx = 1'b0;            // the transmitter is inside a frame
    reg  [7:0]  f_k = K_DONE;           // ticks since the start edge, saturating
    reg  [15:0] f_pos = 16'd0;
    reg  [7:0]  f_phase = 8'd0;
    reg  [7:0]  f_data = 8'd0;
    reg  [4:0]  f_idle = 5'd0;          // idle ticks since the stop bit, saturating
    reg  [1:0]  f_frames = 2'd0;        // frames received: cover

    wire [9:0]  frame = {1'b1, f_data, 1'b0};
    wire [15:0] pos_next = f_pos + {7'd0, f_rate};
    wire        tx_end = pos_next >= 16'd40960;          // FB * 4096
    wire        may_start = !f_tx && f_k == K_DONE &&
                            (f_first ? f_up == ARM + 2 : f_idle >= F_GAP);
    wire        start = may_start && f_go;

    always @(*) begin
        if (!f_init) assume (rst);
        else assume (!rst);
        assume (f_rate >= F_RATE_MIN && f_rate <= F_RATE_MAX);
        if (start) assume ({1'b0, f_phase_in} < f_rate);
    end

    always @(posedge clk) begin
        f_rate     <= f_rate;
        f_init     <= 1'b1;
        f_rst_past <= rst;
        if (rst) begin
            f_up    <= 9'd0;
            f_first <= 1'b1;
            f_tx    <= 1'b0;
            f_k     <= K_DONE;
            f_idle  <= 5'd0;
            f_line  <= 1'b1;
        end else begin
            if (f_up != ARM + 2) f_up <= f_up + 9'd1;
            if (f_k != K_DONE) f_k <= f_k + 8'd1;
            if (valid && f_frames != 2'd3) f_frames <= f_frames + 2'd1;
            if (start) begin
                f_first <= 1'b0;
                f_tx    <= 1'b1;
                f_k     <= 8'd1;
                f_pos   <= {8'd0, f_phase_in} + {7'd0, f_rate};
                f_phase <= f_phase_in;
                f_data  <= f_din;
                f_line  <= 1'b0;
            end else if (f_tx) begin
                if (tx_end) begin
                    f_tx   <= 1'b0;
                    f_idle <= 5'd0;
                    f_line <= 1'b1;
                end else begin
                    f_pos  <= pos_next;
                    f_line <= frame[pos_next[15:12]];
                end
            end else if (f_idle != 5'd31) begin
                f_idle <= f_idle + 5'd1;
            end
        end
    end

    // ------------------------------------------------------------------ interface
    always @(*) if (f_init && !f_rst_past) begin
        assert (!frame_err && !brk && !parity_err);
        assert (valid == (f_k == K_VALID));
        if (valid) assert (data == f_data);
        assert (busy == (f_k >= 8'd4 && f_k <= K_DECIDE));
    end

    // ------------------------------------------------------------------ internal
    // the line the receiver sampled at its sample j (the model's tick j)
    function line_at(input [7:0] j);
        reg [15:0] p;
        begin
            p = {8'd0, f_phase} + {8'd0, j} * {7'd0, f_rate};
            line_at = (p >= 16'd40960) ? 1'b1 : frame[p[15:12]];
        end
    endfunction

    wire [7:0] j  = f_k - 8'd3;                     // receiver ticks since sample 0
    wire [3:0] nb = dut.bit_q;                      // bits voted so far
    wire [3:0] nd = (nb == 4'd0) ? 4'd0 : (nb > 4'd9) ? 4'd8 : nb - 4'd1;   // data bits
    wire [7:0] base = {j[7:4], 4'd0};

    always @(*) if (f_init) begin
        assert (f_k >= 8'd1 && f_k <= K_DONE && f_up <= ARM + 2);
        assert (!dut.rearm_q && !dut.par_err_q);
        if (f_tx) begin
            assert (f_pos == {8'd0, f_phase} + {8'd0, f_k} * {7'd0, f_rate});
            assert (f_pos < 16'd40960);
            assert (f_line == frame[f_pos[15:12]]);
            assert (f_k != K_DONE);
        end else begin
            assert (f_line);
            if (f_k != K_DONE) assert ({8'd0, f_phase} + {8'd0, f_k} * {7'd0, f_rate} >= 16'd40960);
        end
        if (f_first) begin
            assert (!f_tx && f_k == K_DONE);
            assert (dut.idle_q == ((f_up >= ARM) ? ARM : f_up));
        end else begin
            assert (dut.idle_q == ARM);
        end
        // synchroniser: the line one and two ticks ago
        if (f_k == K_DONE) begin
            assert (dut.meta_q && dut.sync_q);
        end else begin
            assert (dut.meta_q == ((f_k == 8'd1) ? 1'b1 : line_at(f_k - 8'd1)));
            assert (dut.sync_q == ((f_k <= 8'd2) ? 1'b1 : line_at(f_k - 8'd2)));
        end
        if (f_k >= 8'd4 && f_k <= K_DECIDE) begin
            assert (dut.sub_q == j[3:0]);
            assert (nb == ((j + 8'd6) >> 4));
            if (j[3:0] >= 4'd8) assert (dut.s7_q == line_at(base + 8'd8));
            if (j[3:0] >= 4'd9) assert (dut.s8_q == line_at(base + 8'd9));
            // the data bits voted so far are the transmitted ones
            assert ((dut.shift_q >> (4'd8 - nd)) == (f_data & ((9'd1 << nd) - 9'd1)));
        end else begin
            assert (!dut.busy_q);
        end
        if (!f_first && f_k > K_DECIDE) assert (dut.shift_q == f_data);
    end

    // ------------------------------------------------------------------ covers
    // (not in the reset clock or the one after it: the receiver's state is free before
    // its first reset, which made a valid there reachable in step 1)
    always @(*) if (f_init && !rst && !f_rst_past) begin
        cover (valid && f_rate == F_RATE_MIN);
        cover (valid && f_rate == F_RATE_MAX);
        cover (f_frames == 2'd1 && start);           // a second frame after the first
    end

    // ------------------------------------------------------------------ deep reach
    // F_DEEP = 1 (the n81_reach_* tasks, expect fail; each keeps one of these and
    // removes every other assertion): a trace violating one is the witness of a frame
    // received at the slowest / fastest rate, then a second frame started
    always @(*) if (f_init && !rst && !f_rst_past) begin
        if (F_DEEP != 0) begin
            reach_slow: assert (!(f_frames == 2'd1 && start && f_rate == F_RATE_MIN[8:0]));
            reach_fast: assert (!(f_frames == 2'd1 && start && f_rate == F_RATE_MAX[8:0]));
        end
    end

endmodule
