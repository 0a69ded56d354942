// UART 16x baud tick: a one-clock pulse at 16 x C_BAUDRATE on average, exactly.
//
// A phase accumulator (fractional-N divider) adds INC = 16*C_BAUDRATE/G each clock and
// ticks when it passes M = C_CLK_FREQ/G (G = gcd of the two), so the mean tick rate is
// exactly 16*C_BAUDRATE for any integer clock and baud rate: no baud-rate error. The
// ticks are C_CLK_FREQ/(16*C_BAUDRATE) clocks apart rounded down or up (e.g. 27 or 28
// at 50 MHz / 115200), so a bit edge is at most one clock from its ideal time. UART
// Lite's integer divider instead runs 0.47% fast at 50 MHz / 115200 (27 clocks).
// At least 4 clocks per tick are required (C_CLK_FREQ >= 64*C_BAUDRATE): the one-clock
// jitter then stays below 1/64 of a bit.
// 50 MHz / 115200: G = 3200, INC = 576, M = 15625 (15-bit sum, 14-bit accumulator).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_baud_gen #(
    // clock frequency in Hz
    parameter integer C_CLK_FREQ = 50000000,
    // baud rate in bit/s; ticks come at 16 times this rate
    parameter integer C_BAUDRATE = 115200
) (
    input  wire clk,
    input  wire rst,
    // one-clock pulse, 16 per bit time
    output wire tick
);

    // ---------------------------------------------------------------- parameters
    // greatest common divisor (Euclid; 48 steps cover any pair of 31-bit integers)
    function integer gcd(input integer a, input integer b);
        integer x, y, r, i;
        begin
            x = a;
            y = b;
            for (i = 0; i < 48; i = i + 1) begin
                if (y != 0) begin
                    r = x % y;
                    x = y;
                    y = r;
                end
            end
            gcd = x;
        end
    endfunction

    localparam integer G   = gcd(C_CLK_FREQ, 16 * C_BAUDRATE);
    localparam integer M   = C_CLK_FREQ / G;
    localparam integer INC = (16 * C_BAUDRATE) / G;
    // the sum acc + INC stays below M + INC <= 2*M
    localparam integer W   = $clog2(2 * M);
    localparam [W-1:0] MOD = M[W-1:0];
    localparam [W-1:0] STEP = INC[W-1:0];

    initial begin
        if (C_BAUDRATE < 1 || C_CLK_FREQ < 1) begin
            $display("uart_baud_gen: C_CLK_FREQ = %0d, C_BAUDRATE = %0d must be positive",
                     C_CLK_FREQ, C_BAUDRATE);
            $finish;
        end
        if (C_BAUDRATE > 33554431 || C_CLK_FREQ / 64 < C_BAUDRATE) begin
            $display("uart_baud_gen: C_CLK_FREQ / C_BAUDRATE = %0d / %0d is below 64 (4 clocks per 16x sample)",
                     C_CLK_FREQ, C_BAUDRATE);
            $finish;
        end
    end

    // ---------------------------------------------------------------- accumulator
    reg  [W-1:0] acc_q;
    reg          tick_q;

    wire [W-1:0] sum  = acc_q + STEP;
    wire         wrap = (sum >= MOD);

    always @(posedge clk) begin
        if (rst) begin
            acc_q  <= {W{1'b0}};
            tick_q <= 1'b0;
        end else begin
            acc_q  <= wrap ? sum - MOD : sum;
            tick_q <= wrap;
        end
    end

    assign tick = tick_q;

endmodule

`resetall
