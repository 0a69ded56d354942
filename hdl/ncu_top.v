// The navigation computing unit as an EDK system wires it around a processor
// (docs/design.md §4.5): the 6x6 inverse (matinv6x6) and the wavelet de-noiser
// (dwt_db5_pipeline), each between two fsl_if links, and the buffered UART
// (opb_uart_buffered) on the OPB. The processor is outside: its FSL ports and the OPB
// are the ports of this module.
//
// Block diagram (one clock, one reset):
//
//   FSL0_M_* --> u_mi_in  --> matinv6x6        --> u_mi_out --> FSL0_S_*
//   FSL1_M_* --> u_dw_in  --> dwt_db5_pipeline --> u_dw_out --> FSL1_S_*
//   OPB_* / Sl_*  <-->  opb_uart_buffered  <-->  RX, TX, Interrupt
//
// Ports: Clk (FSL_Clk of the links and kernels, OPB_Clk of the UART); Rst, active high:
// SYS_Rst of the four links (the kernels take their link's registered FSL_Rst) and
// OPB_Rst of the UART. FSLn_M_* is the processor's master side (put: Data, Control,
// Write in, Full out), FSLn_S_* its slave side (get: Data, Control, Exists out, Read
// in), as MicroBlaze names them; link n = 0 carries matinv6x6's frames (§4.1), n = 1
// dwt_db5_pipeline's (§4.2). FSL_Overflow of each link (a write while full, sticky) is
// an output. OPB_* and Sl_* are the UART's OPB slave (register map §4.3), RX / TX its
// serial line and Interrupt its interrupt pulse.
//
// Parameters: C_FSL_DEPTH for the four links; C_MATINV_* are matinv6x6's parameters,
// C_DWT_* dwt_db5_pipeline's, C_UART_* opb_uart_buffered's, passed through with the
// cores' defaults (the cores check them). A simulation sets C_UART_BAUDRATE to
// C_UART_CLK_FREQ / 64, the fastest line the UART allows.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module ncu_top #(
    // words each of the four FSL links holds (fsl_if: 1..8192)
    parameter integer C_FSL_DEPTH            = 16,
    // matinv6x6: 0 no pivoting, 1 scaled partial pivoting
    parameter integer C_MATINV_PIVOT         = 0,
    // matinv6x6: multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_MATINV_LANES         = 1,
    // matinv6x6: multiplier pipeline depth
    parameter integer C_MATINV_MUL_LATENCY   = 7,
    // matinv6x6: adder pipeline depth
    parameter integer C_MATINV_ADD_LATENCY   = 6,
    // matinv6x6: 1 fp32_recip, 0 fp32_div
    parameter integer C_MATINV_RECIP         = 1,
    // matinv6x6: reciprocal bits per clock (1, 2 or 4)
    parameter integer C_MATINV_DIV_RADIX_BITS = 2,
    // matinv6x6: reciprocal latency (must match the radix, see matinv6x6)
    parameter integer C_MATINV_DIV_LATENCY   = 17,
    // matinv6x6: matrix memories, 0 automatic, 1 block RAM, 2 LUT RAM
    parameter integer C_MATINV_MEM_STYLE     = 1,
    // matinv6x6: register the memory read word (1) or not (0)
    parameter integer C_MATINV_READ_REG      = 1,
    // matinv6x6: register the multiplier operands (1) or not (0)
    parameter integer C_MATINV_OPERAND_REG   = 1,
    // matinv6x6: frame buffers (1 one frame at a time, 2 overlapped frames)
    parameter integer C_MATINV_FRAME_BUFFERS = 2,
    // dwt_db5_pipeline: samples per frame (10..1024)
    parameter integer C_DWT_WINDOW           = 75,
    // dwt_db5_pipeline: deepest decomposition (1..5)
    parameter integer C_DWT_MAX_LEVELS       = 5,
    // dwt_db5_pipeline: sample width in bits (8..24)
    parameter integer C_DWT_DATA_WIDTH       = 16,
    // dwt_db5_pipeline: fraction bits of the mode-3 coefficient words
    parameter integer C_DWT_COEF_FRAC        = (C_DWT_DATA_WIDTH <= 21) ? 6 :
                                               27 - C_DWT_DATA_WIDTH,
    // dwt_db5_pipeline: multiply-accumulate units (1, 2, 5 or 10)
    parameter integer C_DWT_MACS             = 10,
    // dwt_db5_pipeline: median, 0 bit-serial, 1 parallel
    parameter integer C_DWT_MEDIAN_STYLE     = 1,
    // opb_uart_buffered: first address of its range
    parameter [31:0]  C_UART_BASEADDR        = 32'h4060_0000,
    // opb_uart_buffered: last address of its range
    parameter [31:0]  C_UART_HIGHADDR        = 32'h4060_FFFF,
    // opb_uart_buffered: Clk frequency in Hz
    parameter integer C_UART_CLK_FREQ        = 50000000,
    // opb_uart_buffered: line rate in bit/s (at most C_UART_CLK_FREQ / 64)
    parameter integer C_UART_BAUDRATE        = 115200,
    // opb_uart_buffered: data bits per frame (5..8)
    parameter integer C_UART_DATA_BITS       = 8,
    // opb_uart_buffered: 1 a parity bit
    parameter integer C_UART_USE_PARITY      = 0,
    // opb_uart_buffered: 1 odd, 0 even parity
    parameter integer C_UART_ODD_PARITY      = 0,
    // opb_uart_buffered: TX FIFO bytes (power of two, 16..32768)
    parameter integer C_UART_TX_FIFO_DEPTH   = 256,
    // opb_uart_buffered: RX FIFO bytes (power of two, 16..32768)
    parameter integer C_UART_RX_FIFO_DEPTH   = 256
) (
    input  wire        Clk,
    input  wire        Rst,

    // processor -> matinv6x6 (the processor's FSL0 master side)
    input  wire [31:0] FSL0_M_Data,
    input  wire        FSL0_M_Control,
    input  wire        FSL0_M_Write,
    output wire        FSL0_M_Full,
    // matinv6x6 -> processor (the processor's FSL0 slave side)
    output wire [31:0] FSL0_S_Data,
    output wire        FSL0_S_Control,
    input  wire        FSL0_S_Read,
    output wire        FSL0_S_Exists,

    // processor -> dwt_db5_pipeline (FSL1 master side)
    input  wire [31:0] FSL1_M_Data,
    input  wire        FSL1_M_Control,
    input  wire        FSL1_M_Write,
    output wire        FSL1_M_Full,
    // dwt_db5_pipeline -> processor (FSL1 slave side)
    output wire [31:0] FSL1_S_Data,
    output wire        FSL1_S_Control,
    input  wire        FSL1_S_Read,
    output wire        FSL1_S_Exists,

    // sticky overflow of the links: [0] FSL0 in, [1] FSL0 out, [2] FSL1 in, [3] FSL1 out
    output wire [3:0]  FSL_Overflow,

    // OPB slave: the UART's registers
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

    // serial line and the UART's interrupt
    input  wire        RX,
    output wire        TX,
    output wire        Interrupt
);

    initial begin
        if (C_FSL_DEPTH < 2) begin
            $display("ncu_top: C_FSL_DEPTH = %0d, must be >= 2 (one word per clock)",
                     C_FSL_DEPTH);
            $finish;
        end
    end

    // ---------------------------------------------------------------- matinv6x6
    wire        mi_rst;
    wire [31:0] mi_s_data;
    wire        mi_s_control;
    wire        mi_s_read;
    wire        mi_s_exists;
    wire [31:0] mi_m_data;
    wire        mi_m_control;
    wire        mi_m_write;
    wire        mi_m_full;

    fsl_if #(
        .C_FSL_DEPTH (C_FSL_DEPTH)
    ) u_mi_in (
        .FSL_Clk         (Clk),
        .SYS_Rst         (Rst),
        .FSL_Rst         (mi_rst),
        .FSL_M_Clk       (1'b0),
        .FSL_M_Data      (FSL0_M_Data),
        .FSL_M_Control   (FSL0_M_Control),
        .FSL_M_Write     (FSL0_M_Write),
        .FSL_M_Full      (FSL0_M_Full),
        .FSL_S_Clk       (1'b0),
        .FSL_S_Data      (mi_s_data),
        .FSL_S_Control   (mi_s_control),
        .FSL_S_Read      (mi_s_read),
        .FSL_S_Exists    (mi_s_exists),
        .FSL_Full        (),
        .FSL_Has_Data    (),
        .FSL_Control_IRQ (),
        .FSL_Overflow    (FSL_Overflow[0])
    );

    matinv6x6 #(
        .C_PIVOT          (C_MATINV_PIVOT),
        .C_LANES          (C_MATINV_LANES),
        .C_MUL_LATENCY    (C_MATINV_MUL_LATENCY),
        .C_ADD_LATENCY    (C_MATINV_ADD_LATENCY),
        .C_RECIP          (C_MATINV_RECIP),
        .C_DIV_RADIX_BITS (C_MATINV_DIV_RADIX_BITS),
        .C_DIV_LATENCY    (C_MATINV_DIV_LATENCY),
        .C_MEM_STYLE      (C_MATINV_MEM_STYLE),
        .C_READ_REG       (C_MATINV_READ_REG),
        .C_OPERAND_REG    (C_MATINV_OPERAND_REG),
        .C_FRAME_BUFFERS  (C_MATINV_FRAME_BUFFERS)
    ) u_matinv (
        .FSL_Clk       (Clk),
        .FSL_Rst       (mi_rst),
        .FSL_S_Clk     (Clk),
        .FSL_S_Read    (mi_s_read),
        .FSL_S_Data    (mi_s_data),
        .FSL_S_Control (mi_s_control),
        .FSL_S_Exists  (mi_s_exists),
        .FSL_M_Clk     (Clk),
        .FSL_M_Write   (mi_m_write),
        .FSL_M_Data    (mi_m_data),
        .FSL_M_Control (mi_m_control),
        .FSL_M_Full    (mi_m_full)
    );

    fsl_if #(
        .C_FSL_DEPTH (C_FSL_DEPTH)
    ) u_mi_out (
        .FSL_Clk         (Clk),
        .SYS_Rst         (Rst),
        .FSL_Rst         (),
        .FSL_M_Clk       (1'b0),
        .FSL_M_Data      (mi_m_data),
        .FSL_M_Control   (mi_m_control),
        .FSL_M_Write     (mi_m_write),
        .FSL_M_Full      (mi_m_full),
        .FSL_S_Clk       (1'b0),
        .FSL_S_Data      (FSL0_S_Data),
        .FSL_S_Control   (FSL0_S_Control),
        .FSL_S_Read      (FSL0_S_Read),
        .FSL_S_Exists    (FSL0_S_Exists),
        .FSL_Full        (),
        .FSL_Has_Data    (),
        .FSL_Control_IRQ (),
        .FSL_Overflow    (FSL_Overflow[1])
    );

    // ---------------------------------------------------------------- dwt_db5_pipeline
    wire        dw_rst;
    wire [31:0] dw_s_data;
    wire        dw_s_control;
    wire        dw_s_read;
    wire        dw_s_exists;
    wire [31:0] dw_m_data;
    wire        dw_m_control;
    wire        dw_m_write;
    wire        dw_m_full;

    fsl_if #(
        .C_FSL_DEPTH (C_FSL_DEPTH)
    ) u_dw_in (
        .FSL_Clk         (Clk),
        .SYS_Rst         (Rst),
        .FSL_Rst         (dw_rst),
        .FSL_M_Clk       (1'b0),
        .FSL_M_Data      (FSL1_M_Data),
        .FSL_M_Control   (FSL1_M_Control),
        .FSL_M_Write     (FSL1_M_Write),
        .FSL_M_Full      (FSL1_M_Full),
        .FSL_S_Clk       (1'b0),
        .FSL_S_Data      (dw_s_data),
        .FSL_S_Control   (dw_s_control),
        .FSL_S_Read      (dw_s_read),
        .FSL_S_Exists    (dw_s_exists),
        .FSL_Full        (),
        .FSL_Has_Data    (),
        .FSL_Control_IRQ (),
        .FSL_Overflow    (FSL_Overflow[2])
    );

    dwt_db5_pipeline #(
        .C_WINDOW       (C_DWT_WINDOW),
        .C_MAX_LEVELS   (C_DWT_MAX_LEVELS),
        .C_DATA_WIDTH   (C_DWT_DATA_WIDTH),
        .C_COEF_FRAC    (C_DWT_COEF_FRAC),
        .C_MACS         (C_DWT_MACS),
        .C_MEDIAN_STYLE (C_DWT_MEDIAN_STYLE)
    ) u_dwt (
        .FSL_Clk       (Clk),
        .FSL_Rst       (dw_rst),
        .FSL_S_Clk     (Clk),
        .FSL_S_Read    (dw_s_read),
        .FSL_S_Data    (dw_s_data),
        .FSL_S_Control (dw_s_control),
        .FSL_S_Exists  (dw_s_exists),
        .FSL_M_Clk     (Clk),
        .FSL_M_Write   (dw_m_write),
        .FSL_M_Data    (dw_m_data),
        .FSL_M_Control (dw_m_control),
        .FSL_M_Full    (dw_m_full)
    );

    fsl_if #(
        .C_FSL_DEPTH (C_FSL_DEPTH)
    ) u_dw_out (
        .FSL_Clk         (Clk),
        .SYS_Rst         (Rst),
        .FSL_Rst         (),
        .FSL_M_Clk       (1'b0),
        .FSL_M_Data      (dw_m_data),
        .FSL_M_Control   (dw_m_control),
        .FSL_M_Write     (dw_m_write),
        .FSL_M_Full      (dw_m_full),
        .FSL_S_Clk       (1'b0),
        .FSL_S_Data      (FSL1_S_Data),
        .FSL_S_Control   (FSL1_S_Control),
        .FSL_S_Read      (FSL1_S_Read),
        .FSL_S_Exists    (FSL1_S_Exists),
        .FSL_Full        (),
        .FSL_Has_Data    (),
        .FSL_Control_IRQ (),
        .FSL_Overflow    (FSL_Overflow[3])
    );

    // ---------------------------------------------------------------- UART on the OPB
    opb_uart_buffered #(
        .C_BASEADDR      (C_UART_BASEADDR),
        .C_HIGHADDR      (C_UART_HIGHADDR),
        .C_CLK_FREQ      (C_UART_CLK_FREQ),
        .C_BAUDRATE      (C_UART_BAUDRATE),
        .C_DATA_BITS     (C_UART_DATA_BITS),
        .C_USE_PARITY    (C_UART_USE_PARITY),
        .C_ODD_PARITY    (C_UART_ODD_PARITY),
        .C_TX_FIFO_DEPTH (C_UART_TX_FIFO_DEPTH),
        .C_RX_FIFO_DEPTH (C_UART_RX_FIFO_DEPTH)
    ) u_uart (
        .OPB_Clk     (Clk),
        .OPB_Rst     (Rst),
        .OPB_ABus    (OPB_ABus),
        .OPB_BE      (OPB_BE),
        .OPB_DBus    (OPB_DBus),
        .OPB_RNW     (OPB_RNW),
        .OPB_select  (OPB_select),
        .OPB_seqAddr (OPB_seqAddr),
        .Sl_DBus     (Sl_DBus),
        .Sl_errAck   (Sl_errAck),
        .Sl_retry    (Sl_retry),
        .Sl_toutSup  (Sl_toutSup),
        .Sl_xferAck  (Sl_xferAck),
        .RX          (RX),
        .TX          (TX),
        .Interrupt   (Interrupt)
    );

endmodule

`resetall
