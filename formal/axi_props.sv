// AXI property modules shared by the proofs of the AXI faces (hdl/axi), read by Yosys'
// slang frontend next to each face's wrapper.
//
// axis_props: one AXI4-Stream port. F_DUT = 1: the design drives TVALID / TDATA / TLAST
// (a master port: the rules are asserted); 0: the environment does (a slave port: the
// rules are assumed). Rules: once TVALID is high without TREADY, TVALID stays high and
// TDATA / TLAST stay unchanged until the transfer; TVALID is low in the clock after a
// reset. xfer counts the port's transfers (for the wrappers' models).
//
// axil_props: an AXI4-Lite slave port. The master's rules are assumed (AWVALID, WVALID,
// ARVALID held until their READY with AWADDR, WDATA / WSTRB, ARADDR unchanged; all low
// in the clock after a reset); the slave's asserted: BVALID held until BREADY with
// BRESP unchanged, RVALID held until RREADY with RDATA / RRESP unchanged, both low in
// the clock after a reset; one response per request: with at most one request
// outstanding per direction (the faces' design), a write response is pending exactly
// while an accepted write address and write data have not been answered (their counts
// agree), a read response exactly while an accepted read address has not.

`default_nettype none

module axis_props #(
    parameter integer F_DUT = 1,
    parameter integer W     = 32
) (
    input  wire         clk,
    input  wire         rst,
    input  wire         f_init,
    input  wire         tvalid,
    input  wire         tready,
    input  wire [W-1:0] tdata,
    input  wire         tlast,
    output wire         xfer
);

    reg         f_rst_past = 1'b0;
    reg         f_wait = 1'b0;          // last clock: TVALID without TREADY
    reg [W-1:0] f_data = {W{1'b0}};
    reg         f_last = 1'b0;

    assign xfer = tvalid && tready;

    always @(posedge clk) begin
        f_rst_past <= rst;
        f_wait     <= !rst && tvalid && !tready;
        f_data     <= tdata;
        f_last     <= tlast;
    end

    always @(*) if (f_init && !rst) begin
        if (F_DUT != 0) begin
            if (f_wait) assert (tvalid && tdata == f_data && tlast == f_last);
            if (f_rst_past) assert (!tvalid);
        end else begin
            if (f_wait) assume (tvalid && tdata == f_data && tlast == f_last);
            if (f_rst_past) assume (!tvalid);
        end
    end

endmodule


module axil_props #(
    parameter integer AW = 6
) (
    input wire          clk,
    input wire          rst,
    input wire          f_init,
    input wire [AW-1:0] awaddr,
    input wire          awvalid,
    input wire          awready,
    input wire [31:0]   wdata,
    input wire [3:0]    wstrb,
    input wire          wvalid,
    input wire          wready,
    input wire [1:0]    bresp,
    input wire          bvalid,
    input wire          bready,
    input wire [AW-1:0] araddr,
    input wire          arvalid,
    input wire          arready,
    input wire [31:0]   rdata,
    input wire [1:0]    rresp,
    input wire          rvalid,
    input wire          rready
);

    reg          f_rst_past = 1'b0;
    reg          f_aw_wait = 1'b0;
    reg          f_w_wait = 1'b0;
    reg          f_ar_wait = 1'b0;
    reg          f_b_wait = 1'b0;
    reg          f_r_wait = 1'b0;
    reg [AW-1:0] f_awaddr = {AW{1'b0}};
    reg [31:0]   f_wdata = 32'd0;
    reg [3:0]    f_wstrb = 4'd0;
    reg [AW-1:0] f_araddr = {AW{1'b0}};
    reg [1:0]    f_bresp = 2'd0;
    reg [31:0]   f_rdata = 32'd0;
    reg [1:0]    f_rresp = 2'd0;
    // requests accepted and not yet answered, per channel
    reg [1:0]    f_aw_out = 2'd0;
    reg [1:0]    f_w_out = 2'd0;
    reg [1:0]    f_ar_out = 2'd0;

    wire aw_x = awvalid && awready;
    wire w_x  = wvalid && wready;
    wire b_x  = bvalid && bready;
    wire ar_x = arvalid && arready;
    wire r_x  = rvalid && rready;

    always @(posedge clk) begin
        f_rst_past <= rst;
        f_aw_wait  <= !rst && awvalid && !awready;
        f_w_wait   <= !rst && wvalid && !wready;
        f_ar_wait  <= !rst && arvalid && !arready;
        f_b_wait   <= !rst && bvalid && !bready;
        f_r_wait   <= !rst && rvalid && !rready;
        f_awaddr   <= awaddr;
        f_wdata    <= wdata;
        f_wstrb    <= wstrb;
        f_araddr   <= araddr;
        f_bresp    <= bresp;
        f_rdata    <= rdata;
        f_rresp    <= rresp;
        if (rst) begin
            f_aw_out <= 2'd0;
            f_w_out  <= 2'd0;
            f_ar_out <= 2'd0;
        end else begin
            f_aw_out <= f_aw_out + {1'b0, aw_x} - {1'b0, b_x};
            f_w_out  <= f_w_out + {1'b0, w_x} - {1'b0, b_x};
            f_ar_out <= f_ar_out + {1'b0, ar_x} - {1'b0, r_x};
        end
    end

    always @(*) if (f_init && !rst) begin
        // the master
        if (f_aw_wait) assume (awvalid && awaddr == f_awaddr);
        if (f_w_wait) assume (wvalid && wdata == f_wdata && wstrb == f_wstrb);
        if (f_ar_wait) assume (arvalid && araddr == f_araddr);
        if (f_rst_past) assume (!awvalid && !wvalid && !arvalid);
        // the slave
        if (f_b_wait) assert (bvalid && bresp == f_bresp);
        if (f_r_wait) assert (rvalid && rdata == f_rdata && rresp == f_rresp);
        if (f_rst_past) assert (!bvalid && !rvalid);
        assert (f_aw_out <= 2'd1 && f_w_out <= 2'd1 && f_ar_out <= 2'd1);
        assert (f_aw_out == f_w_out);
        assert (bvalid == (f_aw_out == 2'd1));
        assert (rvalid == (f_ar_out == 2'd1));
    end

endmodule
