// OPB UART with the register map of Xilinx UART Lite (opb_uartlite / axi_uartlite) and
// deep, configurable TX and RX FIFOs, so the XUartLite driver (and Linux's uartlite
// driver) work unchanged while a whole navigation record fits the TX FIFO at once.
//
// Structure: this file is the OPB v2.0 slave, the registers and the interrupt; the
// FIFOs are fifo_fwft (LUT RAM up to 32 words, block RAM above), the serial engines
// uart_tx and uart_rx, both timed by uart_baud_gen (exact 16x baud tick).
//
// Register map (offsets from C_BASEADDR; every register is in bits [7:0] of the 32-bit
// word as the XUartLite driver accesses it, i.e. byte lane OPB_BE[0] = DBus[7:0]):
//   0x00 RX FIFO   R   data in bits [C_DATA_BITS-1:0]; a read pops the byte. A read of
//                      the empty FIFO returns 0 and changes nothing (UART Lite returns
//                      a stale byte there and axi_uartlite flags SLVERR; no OPB error
//                      is raised here, so a polling driver never takes an exception).
//   0x04 TX FIFO   W   pushes bits [C_DATA_BITS-1:0]; a write while full is dropped (as
//                      UART Lite) and sets LINE.TX_DROP.
//   0x08 STAT      R   0x01 RX valid, 0x02 RX full, 0x04 TX empty, 0x08 TX full,
//                      0x10 interrupt enabled, 0x20 overrun, 0x40 frame error,
//                      0x80 parity error. Bits 5-7 are sticky and cleared by the read
//                      (an error arriving in the read's own clock is kept for the next).
//   0x0C CTRL      W   0x01 reset TX FIFO, 0x02 reset RX FIFO (both act once: they
//                      empty the FIFO at the write and read back nowhere), 0x10 enable
//                      interrupt (kept until the next CTRL write, as UART Lite).
//   Extensions (not in UART Lite):
//   0x10 RX_OCC    R   bytes in the RX FIFO, 0..C_RX_FIFO_DEPTH
//   0x14 TX_OCC    R   bytes in the TX FIFO, 0..C_TX_FIFO_DEPTH (the byte being shifted
//                      out is no longer counted, as UART Lite's TX empty)
//   0x18 RX_THR    RW  bits [15:0]: RX threshold T; 0 (reset) turns it off
//   0x1C IRQ_CFG   RW  0x01 mask the RX-data interrupt, 0x02 mask the TX-empty interrupt
//                      (reset 0: UART Lite behaviour)
//   0x20 INFO      R   [3:0] log2 TX depth, [7:4] log2 RX depth, [11:8] C_DATA_BITS,
//                      [12] C_USE_PARITY, [13] C_ODD_PARITY, [31:24] 0x01 (version; a
//                      plain UART Lite has no register here)
//   0x24 LINE      R   0x01 break received (sticky), 0x02 TX write dropped (sticky),
//                      0x04 transmitter busy, 0x08 receiver inside a frame, 0x10 RX line
//                      level; bits 0-1 are cleared by the read
//   Any other offset inside C_BASEADDR..C_HIGHADDR: acknowledged, reads 0, writes ignored.
//   Byte lanes: a write changes only the bytes whose OPB_BE bit is set, and a read with
//   side effects (RX pop, STAT / LINE clear) only acts when OPB_BE[0] is set; read data
//   is driven on the enabled lanes only.
//
// Interrupt: a one-clock pulse (as axi_uartlite v2, and as the rising-edge sensitivity
// EDK gives UART Lite's interrupt) while CTRL 0x10 is set, when
//   - the RX FIFO becomes non-empty, or is read and still holds data (unless masked);
//   - the TX FIFO becomes empty after a write to it (unless masked);
//   - the RX occupancy reaches RX_THR (T != 0), i.e. RX_OCC >= T becomes true.
// With a deep FIFO a driver masks the RX-data interrupt and sets T to take one
// interrupt per T bytes.
//
// OPB: Sl_xferAck comes one clock after the first clock of OPB_select (the slave
// registers the request), for every register, so every transfer takes 2 clocks and
// Sl_toutSup is never needed; UART Lite acknowledges after 3. Addresses outside
// C_BASEADDR..C_HIGHADDR are not acknowledged. All slave outputs are 0 except in the
// acknowledge clock; Sl_errAck, Sl_retry, Sl_toutSup are always 0. OPB_seqAddr is
// accepted and ignored (every transfer is acknowledged on its own).
//
// Serial line: 1 start bit, C_DATA_BITS data bits LSB first, optional parity, 1 stop
// bit; back-to-back frames while the TX FIFO has data; on the RX side a 2-FF
// synchroniser, 16x oversampling, start-bit validation (glitches under half a bit are
// ignored), 3-sample majority vote, framing error (stop bit 0: byte not stored), parity
// error (byte stored, flag set), overrun (byte arriving with the RX FIFO full is lost,
// stored bytes kept), break (line low for a frame: frame error + LINE break, reported
// once, no byte stored). See uart_rx.v. Baud rate: exact on average (uart_baud_gen.v);
// C_CLK_FREQ must be at least 64 x C_BAUDRATE.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module opb_uart_buffered #(
    // first address of the core: aligned to the size of the range
    parameter [31:0] C_BASEADDR      = 32'h4060_0000,
    // last address of the core: the range is a power of two of at least 64 bytes
    parameter [31:0] C_HIGHADDR      = 32'h4060_FFFF,
    // OPB_Clk frequency in Hz
    parameter integer C_CLK_FREQ     = 50000000,
    // baud rate in bit/s (C_CLK_FREQ >= 64 x C_BAUDRATE)
    parameter integer C_BAUDRATE     = 115200,
    // data bits per frame, 5 to 8
    parameter integer C_DATA_BITS    = 8,
    // 1: a parity bit follows the data bits
    parameter integer C_USE_PARITY   = 0,
    // with C_USE_PARITY = 1: 1 odd parity, 0 even parity
    parameter integer C_ODD_PARITY   = 0,
    // TX FIFO bytes: a power of two, 16 to 32768
    parameter integer C_TX_FIFO_DEPTH = 256,
    // RX FIFO bytes: a power of two, 16 to 32768
    parameter integer C_RX_FIFO_DEPTH = 256
) (
    input  wire        OPB_Clk,
    input  wire        OPB_Rst,

    // OPB slave
    input  wire [31:0] OPB_ABus,
    input  wire [3:0]  OPB_BE,
    input  wire [31:0] OPB_DBus,
    input  wire        OPB_RNW,
    input  wire        OPB_select,
    input  wire        OPB_seqAddr,
    output wire [31:0] Sl_DBus,
    output wire        Sl_errAck,
    output wire        Sl_retry,
    output wire        Sl_toutSup,
    output wire        Sl_xferAck,

    // serial line and interrupt
    input  wire        RX,
    output wire        TX,
    output wire        Interrupt
);

    // ---------------------------------------------------------------- parameters
    localparam [32:0] SIZE     = {1'b0, C_HIGHADDR} - {1'b0, C_BASEADDR} + 33'd1;
    localparam [31:0] OFF_MASK = SIZE[31:0] - 32'd1;        // offset bits in the range
    localparam [31:0] HI_MASK  = ~OFF_MASK;                   // bits compared with base
    localparam [31:0] MAP_MASK = OFF_MASK & ~32'h0000_003F;   // offsets above the map
    localparam [31:0] BASE_HI  = C_BASEADDR & HI_MASK;

    localparam integer TXCW = $clog2(C_TX_FIFO_DEPTH + 1);
    localparam integer RXCW = $clog2(C_RX_FIFO_DEPTH + 1);
    localparam integer TXLOG = $clog2(C_TX_FIFO_DEPTH);
    localparam integer RXLOG = $clog2(C_RX_FIFO_DEPTH);
    localparam integer DB = C_DATA_BITS;

    // word offsets (OPB_ABus[5:2])
    localparam [3:0] REG_RX     = 4'd0;
    localparam [3:0] REG_TX     = 4'd1;
    localparam [3:0] REG_STAT   = 4'd2;
    localparam [3:0] REG_CTRL   = 4'd3;
    localparam [3:0] REG_RXOCC  = 4'd4;
    localparam [3:0] REG_TXOCC  = 4'd5;
    localparam [3:0] REG_RXTHR  = 4'd6;
    localparam [3:0] REG_IRQCFG = 4'd7;
    localparam [3:0] REG_INFO   = 4'd8;
    localparam [3:0] REG_LINE   = 4'd9;

    localparam [7:0] VERSION = 8'h01;
    localparam [31:0] INFO = {VERSION, 10'd0, C_ODD_PARITY[0], C_USE_PARITY[0],
                              C_DATA_BITS[3:0], RXLOG[3:0], TXLOG[3:0]};

    initial begin
        if (C_HIGHADDR < C_BASEADDR || (SIZE & (SIZE - 33'd1)) != 33'd0 || SIZE < 33'd64
                || SIZE > 33'h1_0000_0000 - 33'd1 || (C_BASEADDR & OFF_MASK) != 32'd0) begin
            $display("opb_uart_buffered: C_BASEADDR..C_HIGHADDR = 0x%08x..0x%08x must be an aligned power-of-two range of at least 64 bytes",
                     C_BASEADDR, C_HIGHADDR);
            $finish;
        end
        if (C_TX_FIFO_DEPTH < 16 || C_TX_FIFO_DEPTH > 32768
                || (1 << TXLOG) != C_TX_FIFO_DEPTH) begin
            $display("opb_uart_buffered: C_TX_FIFO_DEPTH = %0d, must be a power of two, 16..32768",
                     C_TX_FIFO_DEPTH);
            $finish;
        end
        if (C_RX_FIFO_DEPTH < 16 || C_RX_FIFO_DEPTH > 32768
                || (1 << RXLOG) != C_RX_FIFO_DEPTH) begin
            $display("opb_uart_buffered: C_RX_FIFO_DEPTH = %0d, must be a power of two, 16..32768",
                     C_RX_FIFO_DEPTH);
            $finish;
        end
        // C_DATA_BITS, C_USE_PARITY, C_ODD_PARITY: uart_tx / uart_rx;
        // C_CLK_FREQ / C_BAUDRATE: uart_baud_gen
    end

    // ---------------------------------------------------------------- OPB decode
    reg         ack_q;
    reg  [31:0] dbus_q;

    wire [3:0]  word   = OPB_ABus[5:2];
    wire        hit    = OPB_select && ((OPB_ABus & HI_MASK) == BASE_HI);
    wire        in_map = ((OPB_ABus & MAP_MASK) == 32'd0);
    // the clock after the request is the acknowledge clock of the same transfer
    wire        start  = hit && !ack_q;
    wire        rd     = start && OPB_RNW;
    wire        wr     = start && !OPB_RNW;
    wire [31:0] lanes  = {{8{OPB_BE[3]}}, {8{OPB_BE[2]}}, {8{OPB_BE[1]}}, {8{OPB_BE[0]}}};

    wire rd0 = rd && in_map && OPB_BE[0];
    wire wr0 = wr && in_map && OPB_BE[0];
    wire wr1 = wr && in_map && OPB_BE[1];

    wire rx_read   = rd0 && (word == REG_RX);
    wire stat_read = rd0 && (word == REG_STAT);
    wire line_read = rd0 && (word == REG_LINE);
    wire tx_write  = wr0 && (word == REG_TX);
    wire ctrl_wr   = wr0 && (word == REG_CTRL);
    wire thr_wr0   = wr0 && (word == REG_RXTHR);
    wire thr_wr1   = wr1 && (word == REG_RXTHR);
    wire cfg_wr    = wr0 && (word == REG_IRQCFG);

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
    wire tx_fifo_rst = OPB_Rst || (ctrl_wr && OPB_DBus[0]);
    wire rx_fifo_rst = OPB_Rst || (ctrl_wr && OPB_DBus[1]);

    uart_baud_gen #(
        .C_CLK_FREQ (C_CLK_FREQ),
        .C_BAUDRATE (C_BAUDRATE)
    ) u_baud (
        .clk  (OPB_Clk),
        .rst  (OPB_Rst),
        .tick (tick)
    );

    fifo_fwft #(
        .C_WIDTH (DB),
        .C_DEPTH (C_TX_FIFO_DEPTH)
    ) u_tx_fifo (
        .clk    (OPB_Clk),
        .rst    (tx_fifo_rst),
        .wr_en  (tx_write),
        .din    (OPB_DBus[DB-1:0]),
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
        .clk   (OPB_Clk),
        .rst   (OPB_Rst),
        .tick  (tick),
        .data  (tx_head),
        .valid (tx_exists),
        .take  (tx_take),
        .tx    (TX),
        .busy  (tx_busy)
    );

    uart_rx #(
        .C_DATA_BITS  (C_DATA_BITS),
        .C_USE_PARITY (C_USE_PARITY),
        .C_ODD_PARITY (C_ODD_PARITY)
    ) u_rx (
        .clk        (OPB_Clk),
        .rst        (OPB_Rst),
        .tick       (tick),
        .rx         (RX),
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
        .clk    (OPB_Clk),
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

    always @(posedge OPB_Clk) begin
        if (OPB_Rst) begin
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
                ie_q <= OPB_DBus[4];
            end
            // sticky: a new event wins over the clearing read in the same clock
            overrun_q <= (overrun_q && !stat_read) || (rx_valid && rx_full);
            frame_q   <= (frame_q && !stat_read) || rx_ferr;
            parity_q  <= (parity_q && !stat_read) || rx_perr;
            brk_q     <= (brk_q && !line_read) || rx_brk;
            tx_drop_q <= (tx_drop_q && !line_read) || (tx_write && tx_full);
            if (thr_wr0) begin
                rx_thr_q[7:0] <= OPB_DBus[7:0];
            end
            if (thr_wr1) begin
                rx_thr_q[15:8] <= OPB_DBus[15:8];
            end
            if (cfg_wr) begin
                irq_mask_q <= OPB_DBus[1:0];
            end
        end
    end

    wire        tx_empty = (tx_count == {TXCW{1'b0}});
    wire [7:0]  stat = {parity_q, frame_q, overrun_q, ie_q, tx_full, tx_empty, rx_full,
                        rx_exists};
    wire [31:0] line = {27'd0, rx_line, rx_busy, tx_busy, tx_drop_q, brk_q};

    // ---------------------------------------------------------------- read data
    reg [31:0] rdata;

    always @* begin
        rdata = 32'd0;
        if (in_map) begin
            case (word)
                REG_RX:     rdata = rx_exists ? {{(32-DB){1'b0}}, rx_head} : 32'd0;
                REG_STAT:   rdata = {24'd0, stat};
                REG_RXOCC:  rdata = {{(32-RXCW){1'b0}}, rx_count};
                REG_TXOCC:  rdata = {{(32-TXCW){1'b0}}, tx_count};
                REG_RXTHR:  rdata = {16'd0, rx_thr_q};
                REG_IRQCFG: rdata = {30'd0, irq_mask_q};
                REG_INFO:   rdata = INFO;
                REG_LINE:   rdata = line;
                default:    rdata = 32'd0;
            endcase
        end
    end

    always @(posedge OPB_Clk) begin
        if (OPB_Rst) begin
            ack_q  <= 1'b0;
            dbus_q <= 32'd0;
        end else begin
            ack_q  <= start;
            dbus_q <= rd ? (rdata & lanes) : 32'd0;
        end
    end

    // ---------------------------------------------------------------- interrupt
    reg  rx_pre_q;    // RX valid seen last clock (cleared by an RX read, as axi_uartlite)
    reg  tx_pre_q;    // TX empty seen last clock (cleared by a TX write)
    reg  thr_pre_q;
    reg  irq_q;

    wire thr_hit = (rx_thr_q != 16'd0) && ({{(17-RXCW){1'b0}}, rx_count} >= {1'b0, rx_thr_q});

    always @(posedge OPB_Clk) begin
        if (OPB_Rst) begin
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

    // ---------------------------------------------------------------- outputs
    assign Sl_DBus    = dbus_q;
    assign Sl_xferAck = ack_q;
    assign Sl_errAck  = 1'b0;
    assign Sl_retry   = 1'b0;
    assign Sl_toutSup = 1'b0;
    assign Interrupt  = irq_q;

    // inputs the map does not use (lowRISC idiom: unused_* is exempt from lint)
    wire unused_inputs = ^{OPB_seqAddr, OPB_ABus[1:0], OPB_DBus[31:16]};

endmodule

`resetall
