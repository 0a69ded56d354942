// Formal properties of hdl/axi/axis_fsl_bridge.v (both framing modes), read by Yosys'
// slang frontend with axi_props.sv.
//
// Every input is free in every clock; the slave stream's master follows the AXI4-Stream
// rules (assumed, axis_props with F_DUT = 0), the kernel side (fsl_s_read, fsl_m_*) is
// free, so a kernel write while fsl_m_full is allowed and must be dropped. Properties:
//   - input: TREADY is the kernel's read, FSL_S_Exists is TVALID, the data pass
//     unchanged (each stream transfer is exactly one FSL read: none lost or repeated);
//     control = TLAST (C_FRAMING = 0) or = "first word after TLAST or reset" (1);
//   - output: the master stream follows the AXI4-Stream rules (axis_props, F_DUT = 1);
//     the buffer's occupancy f_count = accepted writes - transfers, fsl_m_full = (f_count
//     = 2), TVALID = (f_count != 0): no word lost while not full, a write while full
//     dropped, nothing sent that was not written;
//   - order and integrity: two words written in sequence (A picked by the solver with
//     f_pick, B the next accepted write) leave in sequence with their data and control
//     unchanged (TDATA / TLAST), each once;
//   - the clock after a reset: empty, not full, the next input word a frame start.

`default_nettype none

module axis_fsl_bridge_formal #(
    parameter integer C_FRAMING = 0
) (
    input wire        clk,
    input wire        rst,
    input wire [31:0] s_tdata,
    input wire        s_tlast,
    input wire        s_tvalid,
    input wire        fsl_s_read,
    input wire [31:0] fsl_m_data,
    input wire        fsl_m_control,
    input wire        fsl_m_write,
    input wire        m_tready,
    input wire        f_pick
);

    wire        s_tready;
    wire [31:0] fsl_s_data;
    wire        fsl_s_control;
    wire        fsl_s_exists;
    wire        fsl_m_full;
    wire [31:0] m_tdata;
    wire        m_tlast;
    wire        m_tvalid;

    axis_fsl_bridge #(.C_FRAMING(C_FRAMING)) dut (
        .clk(clk), .rst(rst),
        .s_axis_tdata(s_tdata), .s_axis_tlast(s_tlast), .s_axis_tvalid(s_tvalid),
        .s_axis_tready(s_tready),
        .fsl_s_data(fsl_s_data), .fsl_s_control(fsl_s_control),
        .fsl_s_exists(fsl_s_exists), .fsl_s_read(fsl_s_read),
        .fsl_m_data(fsl_m_data), .fsl_m_control(fsl_m_control),
        .fsl_m_write(fsl_m_write), .fsl_m_full(fsl_m_full),
        .m_axis_tdata(m_tdata), .m_axis_tlast(m_tlast), .m_axis_tvalid(m_tvalid),
        .m_axis_tready(m_tready));

    reg f_init = 1'b0;
    always @(*) if (!f_init) assume (rst);

    wire s_xfer;
    wire m_xfer;
    axis_props #(.F_DUT(0)) u_s (
        .clk(clk), .rst(rst), .f_init(f_init), .tvalid(s_tvalid), .tready(s_tready),
        .tdata(s_tdata), .tlast(s_tlast), .xfer(s_xfer));
    axis_props #(.F_DUT(1)) u_m (
        .clk(clk), .rst(rst), .f_init(f_init), .tvalid(m_tvalid), .tready(m_tready),
        .tdata(m_tdata), .tlast(m_tlast), .xfer(m_xfer));

    // ------------------------------------------------------------------ model
    wire wr = fsl_m_write && !fsl_m_full;

    reg        f_rst_past = 1'b0;
    reg        f_first = 1'b1;
    reg  [1:0] f_count = 2'd0;
    reg        f_a_in = 1'b0;
    reg        f_b_in = 1'b0;
    reg        f_b_next = 1'b0;
    reg        f_a_pos = 1'b0;
    reg        f_b_pos = 1'b0;
    reg [32:0] f_a = 33'd0;
    reg [32:0] f_b = 33'd0;
    reg        f_a_seen = 1'b0;
    reg        f_ab_seen = 1'b0;

    wire [1:0] count_after = f_count - {1'b0, m_xfer};

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init   <= 1'b1;
            f_first  <= 1'b1;
            f_count  <= 2'd0;
            f_a_in   <= 1'b0;
            f_b_in   <= 1'b0;
            f_b_next <= 1'b0;
        end else begin
            if (s_xfer) f_first <= s_tlast;
            f_count <= f_count + {1'b0, wr} - {1'b0, m_xfer};
            if (f_a_in && m_xfer) begin
                if (!f_a_pos) begin
                    f_a_in   <= 1'b0;
                    f_a_seen <= 1'b1;
                end else begin
                    f_a_pos <= 1'b0;
                end
            end
            if (f_b_in && m_xfer) begin
                if (!f_b_pos) begin
                    f_b_in <= 1'b0;
                    if (f_a_seen) f_ab_seen <= 1'b1;
                end else begin
                    f_b_pos <= 1'b0;
                end
            end
            if (wr) begin
                f_b_next <= 1'b0;
                if (f_b_next) begin
                    f_b_in  <= 1'b1;
                    f_b     <= {fsl_m_control, fsl_m_data};
                    f_b_pos <= count_after[0];
                end else if (f_pick && !f_a_in && !f_b_in) begin
                    f_a_in   <= 1'b1;
                    f_a      <= {fsl_m_control, fsl_m_data};
                    f_a_pos  <= count_after[0];
                    f_b_next <= 1'b1;
                    f_a_seen <= 1'b0;
                end
            end
        end
    end

    // ------------------------------------------------------------------ properties
    always @(*) if (f_init && !rst) begin
        assert (s_tready == fsl_s_read);
        assert (fsl_s_exists == s_tvalid && fsl_s_data == s_tdata);
        if (C_FRAMING == 0) assert (fsl_s_control == s_tlast);
        else assert (fsl_s_control == f_first);
        assert (f_count <= 2'd2);
        assert (fsl_m_full == (f_count == 2'd2));
        assert (m_tvalid == (f_count != 2'd0));
        if (f_a_in && !f_a_pos) assert (m_tvalid && {m_tlast, m_tdata} == f_a);
        if (f_b_in && !f_b_pos) assert (m_tvalid && {m_tlast, m_tdata} == f_b);
        // B is one word behind A
        if (f_a_in && f_b_in) assert (f_b_pos && !f_a_pos);
        if (f_a_in) assert (f_a_pos < f_count);
        if (f_b_in) assert (f_b_pos < f_count);
        if (f_b_next) assert (!f_b_in && f_count == (f_a_in ? {1'b0, f_a_pos} + 2'd1 : 2'd0));
        if (f_b_in && f_b_pos) assert (f_a_in);
        if (f_rst_past) assert (!m_tvalid && !fsl_m_full && fsl_s_control == (C_FRAMING != 0 ? 1'b1 : s_tlast));
    end

    // ------------------------------------------------------------------ invariants
    always @(*) if (f_init && !rst) begin
        assert (dut.count_q == f_count);
        if (f_a_in) assert ((f_a_pos ? dut.buf1_q : dut.buf0_q) == f_a);
        if (f_b_in) assert ((f_b_pos ? dut.buf1_q : dut.buf0_q) == f_b);
        if (C_FRAMING != 0) assert (dut.first_q == f_first);
    end

    always @(*) if (f_init && !rst) begin
        cover (fsl_m_full && m_tvalid && !m_tready);
        cover (f_ab_seen);
        cover (fsl_m_write && fsl_m_full);
    end

endmodule
