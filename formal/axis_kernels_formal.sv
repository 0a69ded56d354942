// Formal properties of the AXI4-Stream faces of the kernels (hdl/axi/axis_matinv6x6.v,
// hdl/axi/axis_dwt_db5_pipeline.v), read by Yosys' slang frontend with axi_props.sv and
// the kernels' RTL with formal/abstract/ in place of their arithmetic.
//
// Every input is free in every clock; the slave stream's master follows the AXI4-Stream
// rules (assumed). Properties: the master stream follows them (TVALID held, TDATA /
// TLAST unchanged until TREADY; TVALID low after a reset), for any behaviour of the
// kernel behind the bridge; aresetn in any state empties the face. The words' passage
// through the bridge is axis_fsl_bridge's proof, the kernels' framing their own.

`default_nettype none

module axis_matinv6x6_formal #(
    parameter integer C_FRAMING = 1
) (
    input wire        clk,
    input wire        aresetn,
    input wire [31:0] s_tdata,
    input wire        s_tlast,
    input wire        s_tvalid,
    input wire        m_tready
);

    wire        s_tready;
    wire [31:0] m_tdata;
    wire        m_tlast;
    wire        m_tvalid;

    axis_matinv6x6 #(
        .C_FRAMING(C_FRAMING), .C_LANES(6), .C_MUL_LATENCY(1), .C_ADD_LATENCY(1),
        .C_DIV_RADIX_BITS(4), .C_DIV_LATENCY(9), .C_MEM_STYLE(2)
    ) dut (
        .aclk(clk), .aresetn(aresetn),
        .s_axis_tdata(s_tdata), .s_axis_tlast(s_tlast), .s_axis_tvalid(s_tvalid),
        .s_axis_tready(s_tready),
        .m_axis_tdata(m_tdata), .m_axis_tlast(m_tlast), .m_axis_tvalid(m_tvalid),
        .m_axis_tready(m_tready));

    reg f_init = 1'b0;
    always @(*) if (!f_init) assume (!aresetn);
    always @(posedge clk) if (!aresetn) f_init <= 1'b1;

    wire s_xfer;
    wire m_xfer;
    axis_props #(.F_DUT(0)) u_s (
        .clk(clk), .rst(!aresetn), .f_init(f_init), .tvalid(s_tvalid), .tready(s_tready),
        .tdata(s_tdata), .tlast(s_tlast), .xfer(s_xfer));
    axis_props #(.F_DUT(1)) u_m (
        .clk(clk), .rst(!aresetn), .f_init(f_init), .tvalid(m_tvalid), .tready(m_tready),
        .tdata(m_tdata), .tlast(m_tlast), .xfer(m_xfer));

    // the bridge's occupancy bound (proven in axis_fsl_bridge.sby), for the induction
    always @(*) if (f_init && aresetn) assert (dut.u_bridge.count_q <= 2'd2);

    // no cover task: matinv6x6's first output word is a whole frame deep (the stream
    // rules are exercised by axis_fsl_bridge's covers and the DWT face's)
    wire unused_xfer = s_xfer ^ m_xfer;

endmodule


module axis_dwt_db5_pipeline_formal #(
    parameter integer C_FRAMING = 1
) (
    input wire        clk,
    input wire        aresetn,
    input wire [31:0] s_tdata,
    input wire        s_tlast,
    input wire        s_tvalid,
    input wire        m_tready
);

    wire        s_tready;
    wire [31:0] m_tdata;
    wire        m_tlast;
    wire        m_tvalid;

    axis_dwt_db5_pipeline #(
        .C_FRAMING(C_FRAMING), .C_WINDOW(10), .C_MAX_LEVELS(1), .C_DATA_WIDTH(8),
        .C_MACS(10), .C_MEDIAN_STYLE(1), .C_MEM_STYLE(2)
    ) dut (
        .aclk(clk), .aresetn(aresetn),
        .s_axis_tdata(s_tdata), .s_axis_tlast(s_tlast), .s_axis_tvalid(s_tvalid),
        .s_axis_tready(s_tready),
        .m_axis_tdata(m_tdata), .m_axis_tlast(m_tlast), .m_axis_tvalid(m_tvalid),
        .m_axis_tready(m_tready));

    reg f_init = 1'b0;
    always @(*) if (!f_init) assume (!aresetn);
    always @(posedge clk) if (!aresetn) f_init <= 1'b1;

    wire s_xfer;
    wire m_xfer;
    axis_props #(.F_DUT(0)) u_s (
        .clk(clk), .rst(!aresetn), .f_init(f_init), .tvalid(s_tvalid), .tready(s_tready),
        .tdata(s_tdata), .tlast(s_tlast), .xfer(s_xfer));
    axis_props #(.F_DUT(1)) u_m (
        .clk(clk), .rst(!aresetn), .f_init(f_init), .tvalid(m_tvalid), .tready(m_tready),
        .tdata(m_tdata), .tlast(m_tlast), .xfer(m_xfer));

    always @(*) if (f_init && aresetn) assert (dut.u_bridge.count_q <= 2'd2);

    // a bad header's frame is answered at once (its status word): the shortest output
    always @(*) if (f_init && aresetn) begin
        cover (m_xfer && m_tlast);
        cover (m_tvalid && !m_tready);
    end

endmodule
