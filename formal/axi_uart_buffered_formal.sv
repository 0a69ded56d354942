// Formal properties of hdl/axi/axi_uart_buffered.v's AXI4-Lite face, read by Yosys'
// slang frontend with axi_props.sv (axil_props: the master's rules assumed, the
// slave's asserted: responses held until accepted with their data unchanged, one
// response per request, none without one, nothing after a reset).
//
// Every input is free in every clock within the master's rules, rx too.

`default_nettype none

module axi_uart_buffered_formal (
    input wire        clk,
    input wire        aresetn,
    input wire [5:0]  awaddr,
    input wire        awvalid,
    input wire [31:0] wdata,
    input wire [3:0]  wstrb,
    input wire        wvalid,
    input wire        bready,
    input wire [5:0]  araddr,
    input wire        arvalid,
    input wire        rready,
    input wire        rx
);

    wire        awready;
    wire        wready;
    wire [1:0]  bresp;
    wire        bvalid;
    wire        arready;
    wire [31:0] rdata;
    wire [1:0]  rresp;
    wire        rvalid;
    wire        interrupt;
    wire        tx;

    axi_uart_buffered #(
        .C_S_AXI_ACLK_FREQ_HZ(1000000), .C_BAUDRATE(15625),
        .C_TX_FIFO_DEPTH(16), .C_RX_FIFO_DEPTH(16)
    ) dut (
        .s_axi_aclk(clk), .s_axi_aresetn(aresetn), .interrupt(interrupt),
        .s_axi_awaddr(awaddr), .s_axi_awvalid(awvalid), .s_axi_awready(awready),
        .s_axi_wdata(wdata), .s_axi_wstrb(wstrb), .s_axi_wvalid(wvalid),
        .s_axi_wready(wready), .s_axi_bresp(bresp), .s_axi_bvalid(bvalid),
        .s_axi_bready(bready),
        .s_axi_araddr(araddr), .s_axi_arvalid(arvalid), .s_axi_arready(arready),
        .s_axi_rdata(rdata), .s_axi_rresp(rresp), .s_axi_rvalid(rvalid),
        .s_axi_rready(rready),
        .rx(rx), .tx(tx));

    reg f_init = 1'b0;
    always @(*) if (!f_init) assume (!aresetn);
    always @(posedge clk) if (!aresetn) f_init <= 1'b1;

    axil_props #(.AW(6)) u_axil (
        .clk(clk), .rst(!aresetn), .f_init(f_init),
        .awaddr(awaddr), .awvalid(awvalid), .awready(awready),
        .wdata(wdata), .wstrb(wstrb), .wvalid(wvalid), .wready(wready),
        .bresp(bresp), .bvalid(bvalid), .bready(bready),
        .araddr(araddr), .arvalid(arvalid), .arready(arready),
        .rdata(rdata), .rresp(rresp), .rvalid(rvalid), .rready(rready));

    wire unused = ^{interrupt, tx};

    always @(*) if (f_init && aresetn) begin
        cover (bvalid && !bready);
        cover (rvalid && !rready && rresp == 2'b10);
        cover (awvalid && wvalid && arvalid && rready && bready && (awready || arready));
    end

endmodule
