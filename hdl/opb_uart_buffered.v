// OPB UART with the register map of Xilinx UART Lite (opb_uartlite / axi_uartlite) and
// deep, configurable TX and RX FIFOs, so the XUartLite driver (and Linux's uartlite
// driver) work unchanged while a whole navigation record fits the TX FIFO at once.
//
// Structure: this file is the OPB v2.0 slave face (address decode, acknowledge, read
// data register); the registers, the interrupt, the FIFOs (fifo_fwft: LUT RAM up to 32
// words, block RAM above) and the serial engines (uart_tx, uart_rx, timed by
// uart_baud_gen's exact 16x baud tick) are uart_regs, shared with the AXI4-Lite face
// axi_uart_buffered.
//
// Register map (described once in hdl/uart/uart_regs.rdl, docs/uart_regs.md; offsets
// from C_BASEADDR; every register is in bits [7:0] of the 32-bit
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

    initial begin
        if (C_HIGHADDR < C_BASEADDR || (SIZE & (SIZE - 33'd1)) != 33'd0 || SIZE < 33'd64
                || SIZE > 33'h1_0000_0000 - 33'd1 || (C_BASEADDR & OFF_MASK) != 32'd0) begin
            $display("opb_uart_buffered: C_BASEADDR..C_HIGHADDR = 0x%08x..0x%08x must be an aligned power-of-two range of at least 64 bytes",
                     C_BASEADDR, C_HIGHADDR);
            $finish;
        end
        // the UART parameters: uart_regs
    end

    // ---------------------------------------------------------------- OPB decode
    reg         ack_q;
    reg  [31:0] dbus_q;

    wire        hit    = OPB_select && ((OPB_ABus & HI_MASK) == BASE_HI);
    wire        in_map = ((OPB_ABus & MAP_MASK) == 32'd0);
    // the clock after the request is the acknowledge clock of the same transfer
    wire        start  = hit && !ack_q;
    wire        rd     = start && OPB_RNW;
    wire        wr     = start && !OPB_RNW;
    wire [31:0] lanes  = {{8{OPB_BE[3]}}, {8{OPB_BE[2]}}, {8{OPB_BE[1]}}, {8{OPB_BE[0]}}};
    wire [31:0] rdata;
    wire        err;      // UART Lite's bus-error cases: no OPB error (see the header)

    // ---------------------------------------------------------------- registers
    uart_regs #(
        .C_CLK_FREQ      (C_CLK_FREQ),
        .C_BAUDRATE      (C_BAUDRATE),
        .C_DATA_BITS     (C_DATA_BITS),
        .C_USE_PARITY    (C_USE_PARITY),
        .C_ODD_PARITY    (C_ODD_PARITY),
        .C_TX_FIFO_DEPTH (C_TX_FIFO_DEPTH),
        .C_RX_FIFO_DEPTH (C_RX_FIFO_DEPTH)
    ) u_regs (
        .clk   (OPB_Clk),
        .rst   (OPB_Rst),
        .rd    (rd && in_map),
        .wr    (wr && in_map),
        .word  (OPB_ABus[5:2]),
        .be    (OPB_BE),
        .wdata (OPB_DBus),
        .rdata (rdata),
        .err   (err),
        .rx    (RX),
        .tx    (TX),
        .irq   (Interrupt)
    );

    // ---------------------------------------------------------------- acknowledge
    always @(posedge OPB_Clk) begin
        if (OPB_Rst) begin
            ack_q  <= 1'b0;
            dbus_q <= 32'd0;
        end else begin
            ack_q  <= start;
            dbus_q <= (rd && in_map) ? (rdata & lanes) : 32'd0;
        end
    end

    // ---------------------------------------------------------------- outputs
    assign Sl_DBus    = dbus_q;
    assign Sl_xferAck = ack_q;
    assign Sl_errAck  = 1'b0;
    assign Sl_retry   = 1'b0;
    assign Sl_toutSup = 1'b0;

    // inputs the map does not use (lowRISC idiom: unused_* is exempt from lint)
    wire unused_inputs = ^{OPB_seqAddr, OPB_ABus[1:0], err};

endmodule

`resetall
