// matinv6x6 with AXI4-Stream ports: the FSL kernel behind axis_fsl_bridge (no second
// copy of the core). Frames as matinv6x6 (in: 36 binary32 words A[0][0]..A[5][5]
// row-major; out: the 36 words of inv(A), then the status word), framed by C_FRAMING:
// 0 MicroBlaze stream ports (TLAST = the FSL control bit: on the first input word and on
// the status word), 1 packets (TLAST on the 36th input word and on the status word).
// Handshake and buffering: axis_fsl_bridge. aresetn is synchronous, active low; the
// other parameters are matinv6x6's, passed through.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module axis_matinv6x6 #(
    // 0: TLAST = FSL control bit per word (MicroBlaze); 1: TLAST ends each frame
    parameter integer C_FRAMING        = 1,
    // matinv6x6: 0 no pivoting, 1 scaled partial pivoting
    parameter integer C_PIVOT          = 0,
    // matinv6x6: multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_LANES          = 1,
    // matinv6x6: fp32_mul pipeline depth
    parameter integer C_MUL_LATENCY    = 7,
    // matinv6x6: fp32_addsub pipeline depth
    parameter integer C_ADD_LATENCY    = 6,
    // matinv6x6: 1 fp32_recip, 0 fp32_div
    parameter integer C_RECIP          = 1,
    // matinv6x6: quotient bits per clock (1, 2 or 4)
    parameter integer C_DIV_RADIX_BITS = 2,
    // matinv6x6: reciprocal latency
    parameter integer C_DIV_LATENCY    = 17,
    // matinv6x6: 0 automatic, 1 block RAM, 2 LUT RAM
    parameter integer C_MEM_STYLE      = 1,
    // matinv6x6: register the memory read word (1) or not (0)
    parameter integer C_READ_REG       = 1,
    // matinv6x6: register the multiplier operands (1) or not (0)
    parameter integer C_OPERAND_REG    = 1,
    // matinv6x6: frame buffers (1: one frame at a time, 2: the next one read and
    // started while one computes and is sent)
    parameter integer C_FRAME_BUFFERS  = 2,
    // matinv6x6: 1 the elim's product before the reciprocal (no pivoting, 2+ lanes)
    parameter integer C_PRODUCT_FIRST  = 0
) (
    input  wire        aclk,
    input  wire        aresetn,

    // input stream: the matrix
    input  wire [31:0] s_axis_tdata,
    input  wire        s_axis_tlast,
    input  wire        s_axis_tvalid,
    output wire        s_axis_tready,

    // output stream: the inverse, then the status word
    output wire [31:0] m_axis_tdata,
    output wire        m_axis_tlast,
    output wire        m_axis_tvalid,
    input  wire        m_axis_tready
);

    wire        rst = !aresetn;
    wire [31:0] s_data;
    wire        s_control;
    wire        s_exists;
    wire        s_read;
    wire [31:0] m_data;
    wire        m_control;
    wire        m_write;
    wire        m_full;

    axis_fsl_bridge #(
        .C_FRAMING (C_FRAMING)
    ) u_bridge (
        .clk           (aclk),
        .rst           (rst),
        .s_axis_tdata  (s_axis_tdata),
        .s_axis_tlast  (s_axis_tlast),
        .s_axis_tvalid (s_axis_tvalid),
        .s_axis_tready (s_axis_tready),
        .fsl_s_data    (s_data),
        .fsl_s_control (s_control),
        .fsl_s_exists  (s_exists),
        .fsl_s_read    (s_read),
        .fsl_m_data    (m_data),
        .fsl_m_control (m_control),
        .fsl_m_write   (m_write),
        .fsl_m_full    (m_full),
        .m_axis_tdata  (m_axis_tdata),
        .m_axis_tlast  (m_axis_tlast),
        .m_axis_tvalid (m_axis_tvalid),
        .m_axis_tready (m_axis_tready)
    );

    matinv6x6 #(
        .C_PIVOT          (C_PIVOT),
        .C_LANES          (C_LANES),
        .C_MUL_LATENCY    (C_MUL_LATENCY),
        .C_ADD_LATENCY    (C_ADD_LATENCY),
        .C_RECIP          (C_RECIP),
        .C_DIV_RADIX_BITS (C_DIV_RADIX_BITS),
        .C_DIV_LATENCY    (C_DIV_LATENCY),
        .C_MEM_STYLE      (C_MEM_STYLE),
        .C_READ_REG       (C_READ_REG),
        .C_OPERAND_REG    (C_OPERAND_REG),
        .C_FRAME_BUFFERS  (C_FRAME_BUFFERS),
        .C_PRODUCT_FIRST  (C_PRODUCT_FIRST)
    ) u_core (
        .FSL_Clk       (aclk),
        .FSL_Rst       (rst),
        .FSL_S_Clk     (1'b0),
        .FSL_S_Read    (s_read),
        .FSL_S_Data    (s_data),
        .FSL_S_Control (s_control),
        .FSL_S_Exists  (s_exists),
        .FSL_M_Clk     (1'b0),
        .FSL_M_Write   (m_write),
        .FSL_M_Data    (m_data),
        .FSL_M_Control (m_control),
        .FSL_M_Full    (m_full)
    );

endmodule

`resetall
