// AXI4-Stream to FSL adapter, both directions, for wrapping an FSL kernel (matinv6x6,
// dwt_db5_pipeline) in AXI4-Stream ports: the slave stream feeds the kernel's FSL slave
// port, the kernel's FSL master port feeds the master stream.
//
// Framing (C_FRAMING): 0 MicroBlaze stream ports: TLAST carries the FSL control bit of
// every word, both ways (as cput / cget and MicroBlaze's M_AXIS / S_AXIS ports do);
// 1 packets: TLAST marks the last word of every input frame, and the first word after
// one (or after reset) goes to the kernel with control = 1. On the output both modes are
// the same: the kernels' frames end with their only control word (the status word), so
// TLAST = control marks the last word of every output frame.
//
// Handshake: in, TVALID is FSL_S_Exists and TREADY is the kernel's FSL_S_Read (which
// may depend on TVALID, as AXI4-Stream allows). Out, a two-word buffer registers the
// kernel's writes: FSL_M_Full is that buffer's registered full flag, so the kernel
// never waits on TREADY combinationally, TVALID never depends on TREADY, and a word
// stays on TDATA / TLAST until it is taken; full rate when TREADY stays high.
// rst is synchronous, active high.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module axis_fsl_bridge #(
    // 0: TLAST = FSL control bit per word (MicroBlaze); 1: TLAST ends each frame
    parameter integer C_FRAMING = 0
) (
    input  wire        clk,
    input  wire        rst,

    // AXI4-Stream slave (input frames)
    input  wire [31:0] s_axis_tdata,
    input  wire        s_axis_tlast,
    input  wire        s_axis_tvalid,
    output wire        s_axis_tready,

    // to the kernel's FSL slave port
    output wire [31:0] fsl_s_data,
    output wire        fsl_s_control,
    output wire        fsl_s_exists,
    input  wire        fsl_s_read,

    // from the kernel's FSL master port
    input  wire [31:0] fsl_m_data,
    input  wire        fsl_m_control,
    input  wire        fsl_m_write,
    output wire        fsl_m_full,

    // AXI4-Stream master (output frames)
    output wire [31:0] m_axis_tdata,
    output wire        m_axis_tlast,
    output wire        m_axis_tvalid,
    input  wire        m_axis_tready
);

    initial begin
        if (C_FRAMING != 0 && C_FRAMING != 1) begin
            $display("axis_fsl_bridge: C_FRAMING = %0d, must be 0 or 1", C_FRAMING);
            $finish;
        end
    end

    // ---------------------------------------------------------------- input
    reg  first_q;         // packet framing: the next word starts a frame

    wire s_take = s_axis_tvalid && fsl_s_read;

    always @(posedge clk) begin
        if (rst) begin
            first_q <= 1'b1;
        end else if (s_take) begin
            first_q <= s_axis_tlast;
        end
    end

    assign fsl_s_data    = s_axis_tdata;
    assign fsl_s_control = (C_FRAMING == 1) ? first_q : s_axis_tlast;
    assign fsl_s_exists  = s_axis_tvalid;
    assign s_axis_tready = fsl_s_read;

    // ---------------------------------------------------------------- output buffer
    reg  [32:0] buf0_q, buf0_d;    // {last, data}: the word on the master stream
    reg  [32:0] buf1_q, buf1_d;    // the word behind it
    reg  [1:0]  count_q, count_d;

    wire push = fsl_m_write && (count_q != 2'd2);
    wire pop  = m_axis_tready && (count_q != 2'd0);

    always @* begin
        buf0_d  = buf0_q;
        buf1_d  = buf1_q;
        count_d = count_q;
        if (pop) begin
            buf0_d = buf1_q;
        end
        if (push) begin
            if (count_q == 2'd0 || (count_q == 2'd1 && pop)) begin
                buf0_d = {fsl_m_control, fsl_m_data};
            end else begin
                buf1_d = {fsl_m_control, fsl_m_data};
            end
        end
        count_d = count_q + {1'b0, push} - {1'b0, pop};
    end

    always @(posedge clk) begin
        if (rst) begin
            buf0_q  <= 33'd0;
            buf1_q  <= 33'd0;
            count_q <= 2'd0;
        end else begin
            buf0_q  <= buf0_d;
            buf1_q  <= buf1_d;
            count_q <= count_d;
        end
    end

    assign fsl_m_full    = (count_q == 2'd2);
    assign m_axis_tvalid = (count_q != 2'd0);
    assign m_axis_tdata  = buf0_q[31:0];
    assign m_axis_tlast  = buf0_q[32];

endmodule

`resetall
