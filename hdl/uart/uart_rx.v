// UART receiver: 2-flip-flop synchroniser, 16x oversampling, start-bit validation,
// majority vote of three samples in the middle of every bit, parity, framing error and
// break detection.
//
// Bit timing: the first tick that sees the synchronised line low (while armed, below)
// is sample 0 of the start bit; every bit is 16 ticks long and its value is the majority
// of samples 7, 8 and 9. A start bit whose vote is 1 is a glitch and is ignored: the
// line must stay low for more than half a bit (samples 7 and 8 at least) to start a
// frame. The frame ends at the vote of the stop bit (sample 9 of it); if that sample
// is already 0 it is sample 0 of the next start bit, so a continuous stream from a fast
// sender keeps its timing. Tolerance of the sender's baud rate: for 8N1 the range
// that formal/uart_rx.sby proves for any data and start phase (frames one bit time
// apart or more), -5.86 % to +4.30 % (its F_RATE_MIN, F_RATE_MAX, in 1/256 steps; a
// sender 4.69 % fast fails: the votes of the last data bit land in the stop bit).
// 7E1 and 7O1 frames have the same bit count and vote points; 11-bit frames drift one
// bit longer and have less margin (not proven). The bench tests +-3 % and +-4 %.
//
// Result of a frame, one clock pulse at the stop bit's vote:
//   - stop bit 1: valid (data on data_q); parity_err with it when the parity bit is
//     wrong (the word is still delivered, as UART Lite does);
//   - stop bit 0: frame_err, no data; brk as well when every sample of the frame was 0
//     (a break: the line held low for a whole frame). After a framing error the
//     receiver waits for the line to return to 1 before it looks for a start bit, so a
//     break of any length is reported once, not as a stream of zero bytes.
// Arming: after reset the line must have been 1 for a whole frame time (16*FB ticks)
// before a start bit is accepted, so the rest of a frame that was on the line during
// reset is never taken for data; a continuous stream with no idle time is joined at
// its first idle gap of a frame. After a framing error one tick of 1 re-arms.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_rx #(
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
    // serial input, asynchronous
    input  wire                   rx,

    // one-clock pulses at the end of a frame (see above)
    output wire [C_DATA_BITS-1:0] data,
    output wire                   valid,
    output wire                   parity_err,
    output wire                   frame_err,
    output wire                   brk,

    // inside a frame (from the start bit to the vote of the stop bit)
    output wire                   busy,
    // the synchronised line level
    output wire                   line
);

    // ---------------------------------------------------------------- parameters
    localparam integer PB = (C_USE_PARITY != 0) ? 1 : 0;
    localparam integer FB = C_DATA_BITS + PB + 2;            // bits per frame
    localparam [3:0]   STOP_BIT = FB[3:0] - 4'd1;
    localparam [3:0]   PAR_BIT  = C_DATA_BITS[3:0] + 4'd1;   // with parity only
    localparam integer ARM_TICKS = 16 * FB;                  // idle ticks to arm
    localparam integer IW = $clog2(ARM_TICKS + 1);
    localparam [IW-1:0] ARMED = ARM_TICKS[IW-1:0];

    initial begin
        if (C_DATA_BITS < 5 || C_DATA_BITS > 8) begin
            $display("uart_rx: C_DATA_BITS = %0d, must be 5..8", C_DATA_BITS);
            $finish;
        end
        if (C_USE_PARITY < 0 || C_USE_PARITY > 1 || C_ODD_PARITY < 0 || C_ODD_PARITY > 1) begin
            $display("uart_rx: C_USE_PARITY and C_ODD_PARITY must be 0 or 1");
            $finish;
        end
    end

    // ---------------------------------------------------------------- synchroniser
    reg meta_q;
    reg sync_q;

    always @(posedge clk) begin
        if (rst) begin
            meta_q <= 1'b1;
            sync_q <= 1'b1;
        end else begin
            meta_q <= rx;
            sync_q <= meta_q;
        end
    end

    // ---------------------------------------------------------------- frame
    reg  [IW-1:0]          idle_q;     // consecutive ticks of 1, saturating at ARMED
    reg                    rearm_q;    // after a framing error: one tick of 1 arms
    reg                    busy_q;
    reg  [3:0]             sub_q;      // sample number of this tick in the current bit
    reg  [3:0]             bit_q;      // 0 start, 1..C_DATA_BITS data, [parity], stop
    reg                    s7_q;
    reg                    s8_q;
    reg  [C_DATA_BITS-1:0] shift_q;    // data bits, LSB first: shifted in at the top
    reg                    par_err_q;  // parity bit wrong (with parity only)
    reg                    zeros_q;    // every vote of this frame so far was 0
    reg                    valid_q;
    reg                    perr_q;
    reg                    ferr_q;
    reg                    brk_q;

    wire armed = (idle_q == ARMED);
    wire vote  = (s7_q && s8_q) || (s7_q && sync_q) || (s8_q && sync_q);
    wire decide = busy_q && tick && (sub_q == 4'd9);
    wire exp_parity = (C_ODD_PARITY != 0) ? ~^shift_q : ^shift_q;

    always @(posedge clk) begin
        if (rst) begin
            idle_q    <= {IW{1'b0}};
            rearm_q   <= 1'b0;
            busy_q    <= 1'b0;
            sub_q     <= 4'd0;
            bit_q     <= 4'd0;
            s7_q      <= 1'b1;
            s8_q      <= 1'b1;
            shift_q   <= {C_DATA_BITS{1'b0}};
            par_err_q <= 1'b0;
            zeros_q   <= 1'b0;
            valid_q   <= 1'b0;
            perr_q    <= 1'b0;
            ferr_q    <= 1'b0;
            brk_q     <= 1'b0;
        end else begin
            valid_q <= 1'b0;
            perr_q  <= 1'b0;
            ferr_q  <= 1'b0;
            brk_q   <= 1'b0;
            if (!busy_q) begin
                if (tick) begin
                    if (sync_q) begin
                        if (rearm_q) begin
                            idle_q  <= ARMED;
                            rearm_q <= 1'b0;
                        end else if (!armed) begin
                            idle_q <= idle_q + {{(IW-1){1'b0}}, 1'b1};
                        end
                    end else if (armed) begin
                        // sample 0 of a start bit: the next tick is sample 1
                        busy_q    <= 1'b1;
                        sub_q     <= 4'd1;
                        bit_q     <= 4'd0;
                        par_err_q <= 1'b0;
                        zeros_q   <= 1'b1;
                    end else if (!rearm_q) begin
                        idle_q <= {IW{1'b0}};
                    end
                end
            end else if (tick) begin
                sub_q <= sub_q + 4'd1;
                if (sub_q == 4'd7) begin
                    s7_q <= sync_q;
                end
                if (sub_q == 4'd8) begin
                    s8_q <= sync_q;
                end
                if (decide) begin
                    bit_q   <= bit_q + 4'd1;
                    zeros_q <= zeros_q && !vote;
                    if (bit_q == 4'd0) begin
                        if (vote) begin
                            busy_q <= 1'b0;          // glitch: still armed
                        end
                    end else if (bit_q == STOP_BIT) begin
                        busy_q <= 1'b0;
                        if (vote) begin
                            valid_q <= 1'b1;
                            perr_q  <= par_err_q;
                            if (!sync_q) begin
                                // samples 7 and 8 were 1, this one is 0: the next start
                                // bit has begun (a fast sender), this is its sample 0
                                busy_q    <= 1'b1;
                                sub_q     <= 4'd1;
                                bit_q     <= 4'd0;
                                par_err_q <= 1'b0;
                                zeros_q   <= 1'b1;
                            end
                        end else begin
                            ferr_q  <= 1'b1;
                            brk_q   <= zeros_q;
                            idle_q  <= {IW{1'b0}};
                            rearm_q <= 1'b1;
                        end
                    end else if (PB != 0 && bit_q == PAR_BIT) begin
                        par_err_q <= (vote != exp_parity);
                    end else begin
                        shift_q <= {vote, shift_q[C_DATA_BITS-1:1]};
                    end
                end
            end
        end
    end

    assign data       = shift_q;
    assign valid      = valid_q;
    assign parity_err = perr_q;
    assign frame_err  = ferr_q;
    assign brk        = brk_q;
    assign busy       = busy_q;
    assign line       = sync_q;

endmodule

`resetall
