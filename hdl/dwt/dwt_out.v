// Output stage of dwt_db5_pipeline: the words of a frame (reconstructed samples,
// mode-3 coefficient words, the status word; formats in docs/design.md §4.2) into a
// 16-word first-word-fall-through FIFO (fifo_fwft) that drives the FSL master side,
// and the core's advance signal (FSL back-pressure: when the FIFO holds 15 words of the
// frame every register of the core holds; adv is a register, formed from the FIFO's
// next count).
// - A final sample is the MAC result rounded once to an integer, (acc + 2^22) >>> 23,
//   saturated to C_DATA_WIDTH bits (y_sat reports it for the status word).
// - A mode-3 word is the coefficient rounded half up to C_COEF_FRAC fraction bits,
//   (v + 2^(5-C)) >>> (6-C), sign-extended to 32 bits.
// Interface: pushes (status, sample, dump word; at most one per cycle, in that order
// of precedence); the FSL master side; adv.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_out #(
    // sample width D in bits
    parameter integer C_DATA_WIDTH = 16,
    // fraction bits of the mode-3 coefficient words
    parameter integer C_COEF_FRAC  = 6,
    // memory style of the FIFO (ram_sdp's C_MEM_STYLE)
    parameter integer C_MEM_STYLE  = 0
) (
    input  wire                     clk,
    input  wire                     rst,
    output wire                     adv,

    // status word
    input  wire                     st_push,
    input  wire [31:0]              st_word,

    // final sample: a MAC result
    input  wire                     y_valid,
    input  wire [C_DATA_WIDTH+28:0] y_acc,
    output wire                     y_sat,

    // mode-3 word: a coefficient from the RAM
    input  wire                     d_valid,
    input  wire [C_DATA_WIDTH+10:0] d_word,

    // FSL master side
    output wire                     m_write,
    output wire [31:0]              m_data,
    output wire                     m_control,
    input  wire                     m_full
);

    // ---------------------------------------------------------------- parameters
    localparam integer D  = C_DATA_WIDTH;
    localparam integer F  = 6;                      // fraction bits of internal words
    localparam integer W  = D + 11;                 // internal word
    localparam integer HF = 17;                     // fraction bits of the filter taps
    localparam integer XW = D + 5 + C_COEF_FRAC;    // mode-3 word before sign extension
    localparam integer DEPTH = 16;
    localparam [4:0]   STALL = 5'd15;               // words of the frame that stop the core

    initial begin
        if (C_COEF_FRAC < 0 || C_COEF_FRAC > F || XW > 32) begin
            $display("dwt_out: C_COEF_FRAC = %0d, must be 0..%0d", C_COEF_FRAC, F);
            $finish;
        end
    end

    // ---------------------------------------------------------------- final samples
    wire [D+4:0] y_int = y_acc[HF+F +: D+5];
    wire         y_hi  = !y_int[D+4] && (y_int[D+3:D-1] != 5'b00000);
    wire         y_lo  = y_int[D+4] && (y_int[D+3:D-1] != 5'b11111);
    wire [D-1:0] y_out = y_hi ? {1'b0, {(D-1){1'b1}}} :
                         y_lo ? {1'b1, {(D-1){1'b0}}} : y_int[D-1:0];

    assign y_sat = y_valid && (y_hi || y_lo);

    // ---------------------------------------------------------------- mode-3 words
    wire [XW-1:0] d_x;
    wire [31:0]   d_out;
    generate
        if (C_COEF_FRAC < F) begin : g_dump_round
            wire [W-1:0] d_r = d_word + ({{(W-1){1'b0}}, 1'b1} << (F - C_COEF_FRAC - 1));
            assign d_x = d_r[W-1:F-C_COEF_FRAC];
            wire unused_round = ^d_r[F-C_COEF_FRAC-1:0];
        end else begin : g_dump_full
            assign d_x = d_word;
        end
        if (XW < 32) begin : g_dump_sext
            assign d_out = {{(32-XW){d_x[XW-1]}}, d_x};
        end else begin : g_dump_full32
            assign d_out = d_x;
        end
    endgenerate

    // ---------------------------------------------------------------- FIFO
    reg         push;
    reg  [32:0] push_word;              // {control, data}
    wire [32:0] head;
    wire        exists;
    wire [4:0]  count;
    wire        full;                   // never reached: adv stops pushes at 15

    always @* begin
        push      = 1'b1;
        push_word = {1'b1, st_word};
        if (st_push) begin
            push_word = {1'b1, st_word};
        end else if (y_valid) begin
            push_word = {1'b0, {(32-D){y_out[D-1]}}, y_out};
        end else if (d_valid) begin
            push_word = {1'b0, d_out};
        end else begin
            push = 1'b0;
        end
    end

    fifo_fwft #(
        .C_WIDTH(33),
        .C_DEPTH(DEPTH),
        .C_MEM_STYLE(C_MEM_STYLE)
    ) u_fifo (
        .clk(clk),
        .rst(rst),
        .wr_en(adv_q && push),
        .din(push_word),
        .full(full),
        .rd_en(!m_full),
        .dout(head),
        .exists(exists),
        .count(count)
    );

    // adv = (count < STALL), registered: formed from the count the FIFO will hold after
    // this edge (no push beyond STALL: the FIFO is never full, every push is taken)
    reg         adv_q;
    wire [4:0]  count_next = count + {4'd0, adv_q && push} - {4'd0, exists && !m_full};

    always @(posedge clk) begin
        if (rst) begin
            adv_q <= 1'b1;
        end else begin
            adv_q <= (count_next < STALL);
        end
    end

    assign adv       = adv_q;
    assign m_write   = exists && !m_full;
    assign m_data    = head[31:0];
    assign m_control = head[32];

    // the fraction below the rounding point
    wire unused_bits = ^{y_acc[HF+F-1:0], y_acc[D+28:HF+F+D+5], full};

endmodule

`resetall
