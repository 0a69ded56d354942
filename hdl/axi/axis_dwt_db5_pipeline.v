// dwt_db5_pipeline with AXI4-Stream ports: the FSL kernel behind axis_fsl_bridge (no
// second copy of the core). Frames as dwt_db5_pipeline (in: the header word, then
// C_WINDOW samples; out: C_WINDOW samples or the coefficients, then the status word, or
// the status word alone for a bad header), framed by C_FRAMING: 0 MicroBlaze stream
// ports (TLAST = the FSL control bit: on the header and on the status word), 1 packets
// (TLAST on the last sample of every input frame and on the status word). Handshake and
// buffering: axis_fsl_bridge. aresetn is synchronous, active low; the other parameters
// are dwt_db5_pipeline's, passed through.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module axis_dwt_db5_pipeline #(
    // 0: TLAST = FSL control bit per word (MicroBlaze); 1: TLAST ends each frame
    parameter integer C_FRAMING      = 1,
    // dwt_db5_pipeline: samples per frame, 10..1024
    parameter integer C_WINDOW       = 75,
    // dwt_db5_pipeline: deepest decomposition, 1..5
    parameter integer C_MAX_LEVELS   = 5,
    // dwt_db5_pipeline: sample width in bits, 8..24
    parameter integer C_DATA_WIDTH   = 16,
    // dwt_db5_pipeline: fraction bits of the mode-3 coefficient words
    parameter integer C_COEF_FRAC    = (C_DATA_WIDTH <= 21) ? 6 : 27 - C_DATA_WIDTH,
    // dwt_db5_pipeline: multiply-accumulate units, 1, 2, 5 or 10
    parameter integer C_MACS         = 10,
    // dwt_db5_pipeline: median, 0 bit-serial, 1 parallel
    parameter integer C_MEDIAN_STYLE = 1,
    // dwt_db5_pipeline: internal memories, 0 automatic, 1 block RAM, 2 LUT RAM
    parameter integer C_MEM_STYLE    = 0
) (
    input  wire        aclk,
    input  wire        aresetn,

    // input stream: header and window
    input  wire [31:0] s_axis_tdata,
    input  wire        s_axis_tlast,
    input  wire        s_axis_tvalid,
    output wire        s_axis_tready,

    // output stream: samples or coefficients, then the status word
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

    dwt_db5_pipeline #(
        .C_WINDOW       (C_WINDOW),
        .C_MAX_LEVELS   (C_MAX_LEVELS),
        .C_DATA_WIDTH   (C_DATA_WIDTH),
        .C_COEF_FRAC    (C_COEF_FRAC),
        .C_MACS         (C_MACS),
        .C_MEDIAN_STYLE (C_MEDIAN_STYLE),
        .C_MEM_STYLE    (C_MEM_STYLE)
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
