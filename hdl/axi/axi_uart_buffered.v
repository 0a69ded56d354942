// AXI4-Lite UART with the register map and responses of Xilinx AXI UART Lite (PG142)
// plus the project's extension registers and deep FIFOs: the AXI face of uart_regs, the
// register block it shares with the OPB face opb_uart_buffered (same map, same
// semantics; see opb_uart_buffered.v and docs/uart_regs.md).
//
// Ports and parameters follow axi_uartlite (s_axi_*, interrupt, rx, tx;
// C_S_AXI_ACLK_FREQ_HZ, C_BAUDRATE, C_DATA_BITS, C_USE_PARITY, C_ODD_PARITY) with the
// FIFO depths added and C_S_AXI_ADDR_WIDTH at least 6 (the map is 64 bytes; UART Lite's
// 16 bytes hold only its four registers). Offsets 0x28..0x3C and everything above the
// map read 0 and ignore writes. Responses as UART Lite: SLVERR for a read of the empty
// RX FIFO (data 0) and for a write to the full TX FIFO (the byte is dropped, LINE
// TX_DROP is set), OKAY for everything else. A write whose WSTRB[0] is clear does not
// touch bits [7:0] (no push, no CTRL action, OKAY).
//
// Handshake: a write is taken when AWVALID and WVALID are both high (AWREADY = WREADY in
// that clock), a read when ARVALID is high; one access per clock, reads and writes
// alternate when both wait; each channel takes a new request once its response
// (BVALID / RVALID, registered, held until BREADY / RREADY) has been accepted. READY
// depends on VALID in the same clock (as the AXI rules allow), VALID never on READY.
// s_axi_aresetn is synchronous, active low. Interrupt: a one-clock pulse (axi_uartlite
// v2's edge interrupt), rules as opb_uart_buffered.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module axi_uart_buffered #(
    // s_axi_aclk frequency in Hz
    parameter integer C_S_AXI_ACLK_FREQ_HZ = 100000000,
    // baud rate in bit/s (C_S_AXI_ACLK_FREQ_HZ >= 64 x C_BAUDRATE)
    parameter integer C_BAUDRATE           = 115200,
    // data bits per frame, 5 to 8
    parameter integer C_DATA_BITS          = 8,
    // 1: a parity bit follows the data bits
    parameter integer C_USE_PARITY         = 0,
    // with C_USE_PARITY = 1: 1 odd parity, 0 even parity
    parameter integer C_ODD_PARITY         = 0,
    // TX FIFO bytes: a power of two, 16 to 32768
    parameter integer C_TX_FIFO_DEPTH      = 256,
    // RX FIFO bytes: a power of two, 16 to 32768
    parameter integer C_RX_FIFO_DEPTH      = 256,
    // AXI address bits seen by the core, 6 to 32
    parameter integer C_S_AXI_ADDR_WIDTH   = 6
) (
    input  wire                          s_axi_aclk,
    input  wire                          s_axi_aresetn,
    output wire                          interrupt,

    // AXI4-Lite slave: write address, write data, write response
    input  wire [C_S_AXI_ADDR_WIDTH-1:0] s_axi_awaddr,
    input  wire                          s_axi_awvalid,
    output wire                          s_axi_awready,
    input  wire [31:0]                   s_axi_wdata,
    input  wire [3:0]                    s_axi_wstrb,
    input  wire                          s_axi_wvalid,
    output wire                          s_axi_wready,
    output wire [1:0]                    s_axi_bresp,
    output wire                          s_axi_bvalid,
    input  wire                          s_axi_bready,

    // AXI4-Lite slave: read address, read data
    input  wire [C_S_AXI_ADDR_WIDTH-1:0] s_axi_araddr,
    input  wire                          s_axi_arvalid,
    output wire                          s_axi_arready,
    output wire [31:0]                   s_axi_rdata,
    output wire [1:0]                    s_axi_rresp,
    output wire                          s_axi_rvalid,
    input  wire                          s_axi_rready,

    // serial line
    input  wire                          rx,
    output wire                          tx
);

    // ---------------------------------------------------------------- parameters
    localparam integer AW = C_S_AXI_ADDR_WIDTH;
    localparam [1:0] RESP_OKAY   = 2'b00;
    localparam [1:0] RESP_SLVERR = 2'b10;

    initial begin
        if (C_S_AXI_ADDR_WIDTH < 6 || C_S_AXI_ADDR_WIDTH > 32) begin
            $display("axi_uart_buffered: C_S_AXI_ADDR_WIDTH = %0d, must be 6..32",
                     C_S_AXI_ADDR_WIDTH);
            $finish;
        end
        // the UART parameters: uart_regs
    end

    // ---------------------------------------------------------------- arbitration
    reg         bvalid_q;
    reg  [1:0]  bresp_q;
    reg         rvalid_q;
    reg  [1:0]  rresp_q;
    reg  [31:0] rdata_q;
    reg         rd_first_q;    // both waiting: the read goes first (alternates)

    wire rst    = !s_axi_aresetn;
    wire wr_req = s_axi_awvalid && s_axi_wvalid && !bvalid_q;
    wire rd_req = s_axi_arvalid && !rvalid_q;
    wire wr_go  = wr_req && !(rd_req && rd_first_q);
    wire rd_go  = rd_req && !wr_go;

    wire [AW-1:0] addr   = wr_go ? s_axi_awaddr : s_axi_araddr;
    wire          in_map = (addr >> 6) == {AW{1'b0}};
    wire [31:0]   rdata;
    wire          err;

    // ---------------------------------------------------------------- registers
    uart_regs #(
        .C_CLK_FREQ      (C_S_AXI_ACLK_FREQ_HZ),
        .C_BAUDRATE      (C_BAUDRATE),
        .C_DATA_BITS     (C_DATA_BITS),
        .C_USE_PARITY    (C_USE_PARITY),
        .C_ODD_PARITY    (C_ODD_PARITY),
        .C_TX_FIFO_DEPTH (C_TX_FIFO_DEPTH),
        .C_RX_FIFO_DEPTH (C_RX_FIFO_DEPTH)
    ) u_regs (
        .clk   (s_axi_aclk),
        .rst   (rst),
        .rd    (rd_go && in_map),
        .wr    (wr_go && in_map),
        .word  (addr[5:2]),
        .be    (wr_go ? s_axi_wstrb : 4'hF),
        .wdata (s_axi_wdata),
        .rdata (rdata),
        .err   (err),
        .rx    (rx),
        .tx    (tx),
        .irq   (interrupt)
    );

    // ---------------------------------------------------------------- responses
    always @(posedge s_axi_aclk) begin
        if (rst) begin
            bvalid_q   <= 1'b0;
            bresp_q    <= RESP_OKAY;
            rvalid_q   <= 1'b0;
            rresp_q    <= RESP_OKAY;
            rdata_q    <= 32'd0;
            rd_first_q <= 1'b0;
        end else begin
            if (wr_go) begin
                bvalid_q <= 1'b1;
                bresp_q  <= (in_map && err) ? RESP_SLVERR : RESP_OKAY;
            end else if (s_axi_bready) begin
                bvalid_q <= 1'b0;
            end
            if (rd_go) begin
                rvalid_q <= 1'b1;
                rresp_q  <= (in_map && err) ? RESP_SLVERR : RESP_OKAY;
                rdata_q  <= in_map ? rdata : 32'd0;
            end else if (s_axi_rready) begin
                rvalid_q <= 1'b0;
            end
            if (wr_go) begin
                rd_first_q <= 1'b1;
            end else if (rd_go) begin
                rd_first_q <= 1'b0;
            end
        end
    end

    // ---------------------------------------------------------------- outputs
    assign s_axi_awready = wr_go;
    assign s_axi_wready  = wr_go;
    assign s_axi_bvalid  = bvalid_q;
    assign s_axi_bresp   = bresp_q;
    assign s_axi_arready = rd_go;
    assign s_axi_rvalid  = rvalid_q;
    assign s_axi_rresp   = rresp_q;
    assign s_axi_rdata   = rdata_q;

    // address bits below the word (lowRISC idiom: unused_* is exempt from lint)
    wire unused_addr = ^{addr[1:0]};

endmodule

`resetall
