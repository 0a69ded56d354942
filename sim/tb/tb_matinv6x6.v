// Testbench wrapper: fsl_if (input link) -> matinv6x6 -> fsl_if (output link), with
// probes of the kernel-side handshakes for exact cycle counting.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tb_matinv6x6 #(
    // kernel parameters, passed through (see hdl/matinv6x6.v)
    parameter integer C_PIVOT = 0,
    parameter integer C_LANES = 1,
    parameter integer C_MUL_LATENCY = 7,
    parameter integer C_ADD_LATENCY = 6,
    parameter integer C_RECIP = 1,
    parameter integer C_DIV_RADIX_BITS = 2,
    parameter integer C_DIV_LATENCY = 17,
    parameter integer C_MEM_STYLE = 1,
    parameter integer C_READ_REG = 1,
    parameter integer C_OPERAND_REG = 1,
    parameter integer C_FRAME_BUFFERS = 2,
    parameter integer C_PRODUCT_FIRST = 0,
    // depth of both links
    parameter integer C_FSL_DEPTH = 16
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

    // kernel-side probes
    output wire        k_rst,
    output wire        k_s_read,
    output wire        k_s_exists,
    output wire        k_m_write,
    output wire        k_m_full,
    output wire        in_overflow,
    output wire        out_overflow
);

    wire        fsl_rst;
    wire [31:0] s_data;
    wire        s_control;
    wire        s_exists;
    wire        s_read;
    wire [31:0] m_data;
    wire        m_control;
    wire        m_write;
    wire        m_full;
    wire        out_rst;

    fsl_if #(
        .C_FSL_DEPTH(C_FSL_DEPTH)
    ) u_in_link (
        .FSL_Clk(clk),
        .SYS_Rst(rst),
        .FSL_Rst(fsl_rst),
        .FSL_M_Clk(1'b0),
        .FSL_M_Data(in_data),
        .FSL_M_Control(in_control),
        .FSL_M_Write(in_write),
        .FSL_M_Full(in_full),
        .FSL_S_Clk(1'b0),
        .FSL_S_Data(s_data),
        .FSL_S_Control(s_control),
        .FSL_S_Read(s_read),
        .FSL_S_Exists(s_exists),
        .FSL_Full(),
        .FSL_Has_Data(),
        .FSL_Control_IRQ(),
        .FSL_Overflow(in_overflow)
    );

    matinv6x6 #(
        .C_PIVOT(C_PIVOT),
        .C_LANES(C_LANES),
        .C_MUL_LATENCY(C_MUL_LATENCY),
        .C_ADD_LATENCY(C_ADD_LATENCY),
        .C_RECIP(C_RECIP),
        .C_DIV_RADIX_BITS(C_DIV_RADIX_BITS),
        .C_DIV_LATENCY(C_DIV_LATENCY),
        .C_MEM_STYLE(C_MEM_STYLE),
        .C_READ_REG(C_READ_REG),
        .C_OPERAND_REG(C_OPERAND_REG),
        .C_FRAME_BUFFERS(C_FRAME_BUFFERS),
        .C_PRODUCT_FIRST(C_PRODUCT_FIRST)
    ) u_kernel (
        .FSL_Clk(clk),
        .FSL_Rst(fsl_rst),
        .FSL_S_Clk(clk),
        .FSL_S_Read(s_read),
        .FSL_S_Data(s_data),
        .FSL_S_Control(s_control),
        .FSL_S_Exists(s_exists),
        .FSL_M_Clk(clk),
        .FSL_M_Write(m_write),
        .FSL_M_Data(m_data),
        .FSL_M_Control(m_control),
        .FSL_M_Full(m_full)
    );

    fsl_if #(
        .C_FSL_DEPTH(C_FSL_DEPTH)
    ) u_out_link (
        .FSL_Clk(clk),
        .SYS_Rst(rst),
        .FSL_Rst(out_rst),
        .FSL_M_Clk(1'b0),
        .FSL_M_Data(m_data),
        .FSL_M_Control(m_control),
        .FSL_M_Write(m_write),
        .FSL_M_Full(m_full),
        .FSL_S_Clk(1'b0),
        .FSL_S_Data(out_data),
        .FSL_S_Control(out_control),
        .FSL_S_Read(out_read),
        .FSL_S_Exists(out_exists),
        .FSL_Full(),
        .FSL_Has_Data(),
        .FSL_Control_IRQ(),
        .FSL_Overflow(out_overflow)
    );

    assign k_rst      = fsl_rst;
    assign k_s_read   = s_read;
    assign k_s_exists = s_exists;
    assign k_m_write  = m_write;
    assign k_m_full   = m_full;

    wire unused_rst = out_rst;

endmodule

`resetall
