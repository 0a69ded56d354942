// Bench wrapper: fsl_if (input link) -> dwt_db5_pipeline -> fsl_if (output link), with
// the kernel-side handshakes brought out for exact cycle counting.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_dwt #(
    parameter integer C_WINDOW       = 75,
    parameter integer C_MAX_LEVELS   = 5,
    parameter integer C_DATA_WIDTH   = 16,
    parameter integer C_COEF_FRAC    = (C_DATA_WIDTH <= 21) ? 6 : 27 - C_DATA_WIDTH,
    parameter integer C_MACS         = 10,
    parameter integer C_MEDIAN_STYLE = 1,
    // depth of both links
    parameter integer C_FSL_DEPTH    = 16
) (
    input  wire        clk,
    input  wire        rst,

    // testbench -> input link
    input  wire [31:0] in_data,
    input  wire        in_control,
    input  wire        in_write,
    output wire        in_full,

    // output link -> testbench
    output wire [31:0] out_data,
    output wire        out_control,
    input  wire        out_read,
    output wire        out_exists,

    // kernel side: a word accepted from the input link / written to the output link
    output wire        k_s_read,
    output wire        k_m_write,
    output wire        k_rst,
    // a write into a full link (must never happen)
    output wire        out_overflow
);

    wire [31:0] s_data;
    wire        s_control, s_exists, s_read;
    wire [31:0] m_data;
    wire        m_control, m_write, m_full;
    wire        rst_k;

    fsl_if #(.C_FSL_DEPTH(C_FSL_DEPTH)) u_in (
        .FSL_Clk(clk), .SYS_Rst(rst), .FSL_Rst(rst_k),
        .FSL_M_Clk(clk), .FSL_M_Data(in_data), .FSL_M_Control(in_control),
        .FSL_M_Write(in_write), .FSL_M_Full(in_full),
        .FSL_S_Clk(clk), .FSL_S_Data(s_data), .FSL_S_Control(s_control),
        .FSL_S_Read(s_read), .FSL_S_Exists(s_exists),
        .FSL_Full(), .FSL_Has_Data(), .FSL_Control_IRQ(), .FSL_Overflow()
    );

    dwt_db5_pipeline #(
        .C_WINDOW(C_WINDOW),
        .C_MAX_LEVELS(C_MAX_LEVELS),
        .C_DATA_WIDTH(C_DATA_WIDTH),
        .C_COEF_FRAC(C_COEF_FRAC),
        .C_MACS(C_MACS),
        .C_MEDIAN_STYLE(C_MEDIAN_STYLE)
    ) dut (
        .FSL_Clk(clk), .FSL_Rst(rst_k),
        .FSL_S_Clk(clk), .FSL_S_Read(s_read), .FSL_S_Data(s_data),
        .FSL_S_Control(s_control), .FSL_S_Exists(s_exists),
        .FSL_M_Clk(clk), .FSL_M_Write(m_write), .FSL_M_Data(m_data),
        .FSL_M_Control(m_control), .FSL_M_Full(m_full)
    );

    fsl_if #(.C_FSL_DEPTH(C_FSL_DEPTH)) u_out (
        .FSL_Clk(clk), .SYS_Rst(rst), .FSL_Rst(),
        .FSL_M_Clk(clk), .FSL_M_Data(m_data), .FSL_M_Control(m_control),
        .FSL_M_Write(m_write), .FSL_M_Full(m_full),
        .FSL_S_Clk(clk), .FSL_S_Data(out_data), .FSL_S_Control(out_control),
        .FSL_S_Read(out_read), .FSL_S_Exists(out_exists),
        .FSL_Full(), .FSL_Has_Data(), .FSL_Control_IRQ(), .FSL_Overflow(out_overflow)
    );

    assign k_s_read  = s_read && s_exists;
    assign k_m_write = m_write && !m_full;
    assign k_rst     = rst_k;

endmodule

`resetall
