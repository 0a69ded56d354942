// Formal properties of hdl/uart/uart_tx.v, read by Yosys' slang frontend.
//
// Every input (rst, tick, data, valid) is free in every clock: ticks may come in any
// pattern. The wrapper rebuilds the expected frame of every word taken (start 0, data
// LSB first, the parity computed here, stop 1) and counts the ticks since it was taken.
// Properties:
//   - frame shape: while a frame is out, tx is bit n/16 of the expected frame, n the
//     ticks since the take (so every bit lasts exactly 16 ticks, and changes only at a
//     tick); tx is 1 outside frames; busy exactly while a frame is out;
//   - handshake: take only at a tick with valid, and only when idle or at the last tick
//     of the stop bit; a waiting word is taken at the first such tick (frames follow
//     each other with no idle bit);
//   - the clock after rst: tx 1, not busy.

`default_nettype none

module uart_tx_formal #(
    parameter integer C_DATA_BITS  = 8,
    parameter integer C_USE_PARITY = 0,
    parameter integer C_ODD_PARITY = 0,
    // 1 (cover task only): a tick every clock, a word always waiting, no reset after
    // the first, so that the solver reaches a whole frame (16*FB steps) quickly; the
    // proofs leave every input free
    parameter integer F_COVER_ENV = 0
) (
    input wire                   clk,
    input wire                   rst,
    input wire                   tick,
    input wire [C_DATA_BITS-1:0] data,
    input wire                   valid
);

    localparam integer PB = (C_USE_PARITY != 0) ? 1 : 0;
    localparam integer FB = C_DATA_BITS + PB + 2;
    localparam [7:0]   LAST = 16 * FB - 1;        // last tick of the stop bit

    wire take;
    wire tx;
    wire busy;

    uart_tx #(
        .C_DATA_BITS(C_DATA_BITS), .C_USE_PARITY(C_USE_PARITY), .C_ODD_PARITY(C_ODD_PARITY)
    ) dut (
        .clk(clk), .rst(rst), .tick(tick),
        .data(data), .valid(valid), .take(take), .tx(tx), .busy(busy));

    // the expected frame of a word, bit 0 first on the line
    function [FB-1:0] frame_of(input [C_DATA_BITS-1:0] d);
        reg par;
        begin
            par = (^d) ^ (C_ODD_PARITY != 0);
            if (PB != 0) frame_of = {1'b1, par, d, 1'b0};
            else frame_of = {1'b1, d, 1'b0};
        end
    endfunction

    reg          f_init = 1'b0;
    reg          f_rst_past = 1'b0;
    reg          f_busy = 1'b0;
    reg [7:0]    f_n = 8'd0;                       // ticks since the take
    reg [FB-1:0] f_frame = {FB{1'b1}};
    reg          f_two = 1'b0;                     // a frame followed another: cover

    wire f_last = f_busy && f_n == LAST;
    wire f_may  = tick && (!f_busy || f_last);     // where a take is allowed

    always @(*) if (!f_init) assume (rst);
    always @(*) if (F_COVER_ENV != 0 && f_init) assume (tick && valid && !rst);

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init <= 1'b1;
            f_busy <= 1'b0;
        end else if (take) begin
            f_busy  <= 1'b1;
            f_n     <= 8'd0;
            f_frame <= frame_of(data);
            f_two   <= f_busy;
        end else if (f_busy && tick) begin
            if (f_last) f_busy <= 1'b0;
            f_n <= f_n + 8'd1;
        end
    end

    wire [3:0] f_bit = f_n[7:4];

    always @(*) if (f_init) begin
        if (f_rst_past) assert (tx && !busy);
        assert (busy == f_busy);
        if (f_busy) assert (tx == f_frame[f_bit]);
        else assert (tx);
        if (take) assert (valid && f_may);
        if (valid && f_may) assert (take);
        // internal: the shifter and counters follow the model
        if (f_busy) begin
            assert (f_n <= LAST);
            assert (dut.sub_q == f_n[3:0]);
            assert (dut.bit_q == f_bit);
            assert (dut.shift_q == ((f_frame >> f_bit) | ~({FB{1'b1}} >> f_bit)));
        end else begin
            assert (dut.shift_q == {FB{1'b1}});
        end
    end

    always @(posedge clk) begin
        cover (f_init && f_last && tick);             // a frame completed
        cover (f_init && f_two && f_n == 8'd1);       // back-to-back frames
    end

endmodule
