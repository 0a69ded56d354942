// UART transmitter: start bit, C_DATA_BITS data bits LSB first, optional parity bit,
// one stop bit; every bit lasts 16 ticks of the 16x baud tick.
//
// The word comes from a first-word-fall-through source (the TX FIFO): it is taken
// (take = 1 for one clock, at a tick) when the transmitter is idle, or at the last
// tick of a stop bit, so frames follow each other with no idle bit in between while
// words are waiting. The line is a flip-flop output (no glitches) and idles at 1;
// reset returns it to 1 at once, even in mid-frame.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_tx #(
    // data bits per frame, 5 to 8
    parameter integer C_DATA_BITS  = 8,
    // 1: a parity bit follows the data bits
    parameter integer C_USE_PARITY = 0,
    // with C_USE_PARITY = 1: 1 odd parity, 0 even parity
    parameter integer C_ODD_PARITY = 0
) (
    input  wire                   clk,
    input  wire                   rst,
    // 16x baud tick
    input  wire                   tick,

    // word source (first word fall through)
    input  wire [C_DATA_BITS-1:0] data,
    input  wire                   valid,
    output wire                   take,

    // serial output
    output wire                   tx,
    // a frame is on the line
    output wire                   busy
);

    // ---------------------------------------------------------------- parameters
    localparam integer PB = (C_USE_PARITY != 0) ? 1 : 0;
    localparam integer FB = C_DATA_BITS + PB + 2;            // bits per frame
    localparam [3:0]   LAST_BIT = FB[3:0] - 4'd1;

    initial begin
        if (C_DATA_BITS < 5 || C_DATA_BITS > 8) begin
            $display("uart_tx: C_DATA_BITS = %0d, must be 5..8", C_DATA_BITS);
            $finish;
        end
        if (C_USE_PARITY < 0 || C_USE_PARITY > 1 || C_ODD_PARITY < 0 || C_ODD_PARITY > 1) begin
            $display("uart_tx: C_USE_PARITY and C_ODD_PARITY must be 0 or 1");
            $finish;
        end
    end

    // ---------------------------------------------------------------- frame
    // the frame as it goes out, LSB first: stop, [parity], data, start
    wire [FB-1:0] frame;

    generate
        if (PB != 0) begin : g_parity
            wire parity = (C_ODD_PARITY != 0) ? ~^data : ^data;
            assign frame = {1'b1, parity, data, 1'b0};
        end else begin : g_no_parity
            assign frame = {1'b1, data, 1'b0};
        end
    endgenerate

    // ---------------------------------------------------------------- shifter
    reg  [FB-1:0] shift_q;     // bit 0 is on the line; all ones when idle
    reg  [3:0]    sub_q;       // ticks into the current bit, 0..15
    reg  [3:0]    bit_q;       // bit of the frame on the line, 0..FB-1
    reg           busy_q;

    wire bit_end   = tick && (sub_q == 4'd15);
    wire frame_end = busy_q && bit_end && (bit_q == LAST_BIT);
    wire load      = valid && tick && (!busy_q || frame_end);

    always @(posedge clk) begin
        if (rst) begin
            shift_q <= {FB{1'b1}};
            sub_q   <= 4'd0;
            bit_q   <= 4'd0;
            busy_q  <= 1'b0;
        end else if (load) begin
            shift_q <= frame;
            sub_q   <= 4'd0;
            bit_q   <= 4'd0;
            busy_q  <= 1'b1;
        end else if (busy_q && tick) begin
            // ones shift in behind the frame: after the stop bit the line stays 1
            sub_q <= sub_q + 4'd1;
            if (bit_end) begin
                shift_q <= {1'b1, shift_q[FB-1:1]};
                bit_q   <= bit_q + 4'd1;
            end
            if (frame_end) begin
                busy_q <= 1'b0;
            end
        end
    end

    assign take = load;
    assign tx   = shift_q[0];
    assign busy = busy_q;

endmodule

`resetall
