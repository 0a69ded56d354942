// The register block of the buffered UART, shared by its bus faces (opb_uart_buffered,
// axi_uart_buffered): the UART Lite register map plus the project's extension
// registers, the TX and RX FIFOs, the serial engines and the interrupt.
//
// A face turns its bus into register accesses: `rd` / `wr` for one clock per access,
// inside the 64-byte map, with the word offset `word` (address bits [5:2]), the byte
// enables `be` and the write data `wdata`. `rdata` is the read data of `word` in the
// same clock (before byte-lane masking); `err` marks the access that UART Lite answers
// with a bus error (SLVERR on AXI): a read of the empty RX FIFO or a write to the full
// TX FIFO (the byte is dropped). Register semantics, side effects and the interrupt
// rules are those documented in opb_uart_buffered.v; sticky flags are cleared by a read
// with be[0] set, and a new event wins over the clearing read in the same clock.
//
// Parameters: C_CLK_FREQ (Hz) and C_BAUDRATE (bit/s), C_CLK_FREQ >= 64 x C_BAUDRATE;
// C_DATA_BITS 5..8, C_USE_PARITY, C_ODD_PARITY; C_TX_FIFO_DEPTH / C_RX_FIFO_DEPTH, powers
// of two, 16..32768.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module uart_regs #(
    // clock frequency in Hz
    parameter integer C_CLK_FREQ      = 50000000,
    // baud rate in bit/s (C_CLK_FREQ >= 64 x C_BAUDRATE)
    parameter integer C_BAUDRATE      = 115200,
    // data bits per frame, 5 to 8
    parameter integer C_DATA_BITS     = 8,
    // 1: a parity bit follows the data bits
    parameter integer C_USE_PARITY    = 0,
    // with C_USE_PARITY = 1: 1 odd parity, 0 even parity
    parameter integer C_ODD_PARITY    = 0,
    // TX FIFO bytes: a power of two, 16 to 32768
    parameter integer C_TX_FIFO_DEPTH = 256,
    // RX FIFO bytes: a power of two, 16 to 32768
    parameter integer C_RX_FIFO_DEPTH = 256
) (
    input  wire        clk,
    input  wire        rst,

    // register access from the bus face (one clock per access, inside the map)
    input  wire        rd,
    input  wire        wr,
    input  wire [3:0]  word,
    input  wire [3:0]  be,
    input  wire [31:0] wdata,
    output reg  [31:0] rdata,
    output wire        err,

    // serial line and interrupt
    input  wire        rx,
    output wire        tx,
    output wire        irq
);

    // ---------------------------------------------------------------- parameters
    localparam integer TXCW  = $clog2(C_TX_FIFO_DEPTH + 1);
    localparam integer RXCW  = $clog2(C_RX_FIFO_DEPTH + 1);
    localparam integer TXLOG = $clog2(C_TX_FIFO_DEPTH);
    localparam integer RXLOG = $clog2(C_RX_FIFO_DEPTH);
    localparam integer DB    = C_DATA_BITS;

    // word offsets (address bits [5:2]), named as in the register description
    // uart_regs.rdl (sw/tests/test_uart_rdl.py checks them against it)
    localparam [3:0] REG_RX_FIFO = 4'd0;
    localparam [3:0] REG_TX_FIFO = 4'd1;
    localparam [3:0] REG_STAT    = 4'd2;
    localparam [3:0] REG_CTRL    = 4'd3;
    localparam [3:0] REG_RX_OCC  = 4'd4;
    localparam [3:0] REG_TX_OCC  = 4'd5;
    localparam [3:0] REG_RX_THR  = 4'd6;
    localparam [3:0] REG_IRQ_CFG = 4'd7;
    localparam [3:0] REG_INFO    = 4'd8;
    localparam [3:0] REG_LINE    = 4'd9;

    localparam [7:0]  VERSION = 8'h01;
    localparam [31:0] INFO = {VERSION, 10'd0, C_ODD_PARITY[0], C_USE_PARITY[0],
                              C_DATA_BITS[3:0], RXLOG[3:0], TXLOG[3:0]};

    initial begin
        if (C_TX_FIFO_DEPTH < 16 || C_TX_FIFO_DEPTH > 32768
                || (1 << TXLOG) != C_TX_FIFO_DEPTH) begin
            $display("uart_regs: C_TX_FIFO_DEPTH = %0d, must be a power of two, 16..32768",
                     C_TX_FIFO_DEPTH);
            $finish;
        end
        if (C_RX_FIFO_DEPTH < 16 || C_RX_FIFO_DEPTH > 32768
                || (1 << RXLOG) != C_RX_FIFO_DEPTH) begin
            $display("uart_regs: C_RX_FIFO_DEPTH = %0d, must be a power of two, 16..32768",
                     C_RX_FIFO_DEPTH);
            $finish;
        end
        // C_DATA_BITS, C_USE_PARITY, C_ODD_PARITY: uart_tx / uart_rx;
        // C_CLK_FREQ / C_BAUDRATE: uart_baud_gen
    end

    // ---------------------------------------------------------------- access decode
    wire rd0 = rd && be[0];
    wire wr0 = wr && be[0];
    wire wr1 = wr && be[1];

    wire rx_read   = rd0 && (word == REG_RX_FIFO);
    wire stat_read = rd0 && (word == REG_STAT);
    wire line_read = rd0 && (word == REG_LINE);
    wire tx_write  = wr0 && (word == REG_TX_FIFO);
    wire ctrl_wr   = wr0 && (word == REG_CTRL);
    wire thr_wr0   = wr0 && (word == REG_RX_THR);
    wire thr_wr1   = wr1 && (word == REG_RX_THR);
    wire cfg_wr    = wr0 && (word == REG_IRQ_CFG);

    // ---------------------------------------------------------------- engines
    wire            tick;
    wire [DB-1:0]   tx_head;
    wire            tx_exists;
    wire            tx_full;
    wire [TXCW-1:0] tx_count;
    wire            tx_take;
    wire            tx_busy;
    wire [DB-1:0]   rx_data;
    wire            rx_valid;
    wire            rx_perr;
    wire            rx_ferr;
    wire            rx_brk;
    wire            rx_busy;
    wire            rx_line;
    wire [DB-1:0]   rx_head;
    wire            rx_exists;
    wire            rx_full;
    wire [RXCW-1:0] rx_count;

    // CTRL FIFO resets act at the edge of the write itself
    wire tx_fifo_rst = rst || (ctrl_wr && wdata[0]);
    wire rx_fifo_rst = rst || (ctrl_wr && wdata[1]);

    uart_baud_gen #(
        .C_CLK_FREQ (C_CLK_FREQ),
        .C_BAUDRATE (C_BAUDRATE)
    ) u_baud (
        .clk  (clk),
        .rst  (rst),
        .tick (tick)
    );

    fifo_fwft #(
        .C_WIDTH (DB),
        .C_DEPTH (C_TX_FIFO_DEPTH)
    ) u_tx_fifo (
        .clk    (clk),
        .rst    (tx_fifo_rst),
        .wr_en  (tx_write),
        .din    (wdata[DB-1:0]),
        .full   (tx_full),
        .rd_en  (tx_take),
        .dout   (tx_head),
        .exists (tx_exists),
        .count  (tx_count)
    );

    uart_tx #(
        .C_DATA_BITS  (C_DATA_BITS),
        .C_USE_PARITY (C_USE_PARITY),
        .C_ODD_PARITY (C_ODD_PARITY)
    ) u_tx (
        .clk   (clk),
        .rst   (rst),
        .tick  (tick),
        .data  (tx_head),
        .valid (tx_exists),
        .take  (tx_take),
        .tx    (tx),
        .busy  (tx_busy)
    );

    uart_rx #(
        .C_DATA_BITS  (C_DATA_BITS),
        .C_USE_PARITY (C_USE_PARITY),
        .C_ODD_PARITY (C_ODD_PARITY)
    ) u_rx (
        .clk        (clk),
        .rst        (rst),
        .tick       (tick),
        .rx         (rx),
        .data       (rx_data),
        .valid      (rx_valid),
        .parity_err (rx_perr),
        .frame_err  (rx_ferr),
        .brk        (rx_brk),
        .busy       (rx_busy),
        .line       (rx_line)
    );

    fifo_fwft #(
        .C_WIDTH (DB),
        .C_DEPTH (C_RX_FIFO_DEPTH)
    ) u_rx_fifo (
        .clk    (clk),
        .rst    (rx_fifo_rst),
        .wr_en  (rx_valid),
        .din    (rx_data),
        .full   (rx_full),
        .rd_en  (rx_read),
        .dout   (rx_head),
        .exists (rx_exists),
        .count  (rx_count)
    );

    // ---------------------------------------------------------------- registers
    reg        ie_q;          // CTRL 0x10
    reg        overrun_q;
    reg        frame_q;
    reg        parity_q;
    reg        brk_q;
    reg        tx_drop_q;
    reg [15:0] rx_thr_q;
    reg [1:0]  irq_mask_q;    // IRQ_CFG: [0] RX data, [1] TX empty

    always @(posedge clk) begin
        if (rst) begin
            ie_q       <= 1'b0;
            overrun_q  <= 1'b0;
            frame_q    <= 1'b0;
            parity_q   <= 1'b0;
            brk_q      <= 1'b0;
            tx_drop_q  <= 1'b0;
            rx_thr_q   <= 16'd0;
            irq_mask_q <= 2'b00;
        end else begin
            if (ctrl_wr) begin
                ie_q <= wdata[4];
            end
            // sticky: a new event wins over the clearing read in the same clock
            overrun_q <= (overrun_q && !stat_read) || (rx_valid && rx_full);
            frame_q   <= (frame_q && !stat_read) || rx_ferr;
            parity_q  <= (parity_q && !stat_read) || rx_perr;
            brk_q     <= (brk_q && !line_read) || rx_brk;
            tx_drop_q <= (tx_drop_q && !line_read) || (tx_write && tx_full);
            if (thr_wr0) begin
                rx_thr_q[7:0] <= wdata[7:0];
            end
            if (thr_wr1) begin
                rx_thr_q[15:8] <= wdata[15:8];
            end
            if (cfg_wr) begin
                irq_mask_q <= wdata[1:0];
            end
        end
    end

    wire        tx_empty = (tx_count == {TXCW{1'b0}});
    wire [7:0]  stat = {parity_q, frame_q, overrun_q, ie_q, tx_full, tx_empty, rx_full,
                        rx_exists};
    wire [31:0] line = {27'd0, rx_line, rx_busy, tx_busy, tx_drop_q, brk_q};

    assign err = (rx_read && !rx_exists) || (tx_write && tx_full);

    // ---------------------------------------------------------------- read data
    always @* begin
        case (word)
            REG_RX_FIFO: rdata = rx_exists ? {{(32-DB){1'b0}}, rx_head} : 32'd0;
            REG_STAT:    rdata = {24'd0, stat};
            REG_RX_OCC:  rdata = {{(32-RXCW){1'b0}}, rx_count};
            REG_TX_OCC:  rdata = {{(32-TXCW){1'b0}}, tx_count};
            REG_RX_THR:  rdata = {16'd0, rx_thr_q};
            REG_IRQ_CFG: rdata = {30'd0, irq_mask_q};
            REG_INFO:    rdata = INFO;
            REG_LINE:    rdata = line;
            default:     rdata = 32'd0;
        endcase
    end

    // ---------------------------------------------------------------- interrupt
    reg  rx_pre_q;    // RX valid seen last clock (cleared by an RX read, as axi_uartlite)
    reg  tx_pre_q;    // TX empty seen last clock (cleared by a TX write)
    reg  thr_pre_q;
    reg  irq_q;

    wire thr_hit = (rx_thr_q != 16'd0) && ({{(17-RXCW){1'b0}}, rx_count} >= {1'b0, rx_thr_q});

    always @(posedge clk) begin
        if (rst) begin
            rx_pre_q  <= 1'b0;
            tx_pre_q  <= 1'b0;
            thr_pre_q <= 1'b0;
            irq_q     <= 1'b0;
        end else begin
            rx_pre_q  <= rx_exists && !rx_read;
            tx_pre_q  <= tx_empty && !tx_write;
            thr_pre_q <= thr_hit;
            irq_q     <= ie_q && ((rx_exists && !rx_pre_q && !irq_mask_q[0]) ||
                                  (tx_empty && !tx_pre_q && !irq_mask_q[1]) ||
                                  (thr_hit && !thr_pre_q));
        end
    end

    assign irq = irq_q;

    // bits the map does not use (lowRISC idiom: unused_* is exempt from lint)
    wire unused_inputs = ^{be[3:2], wdata[31:16]};

endmodule

`resetall
