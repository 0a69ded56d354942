// Formal properties of the OPB v2.0 slave face of hdl/opb_uart_buffered.v, read by
// Yosys' slang frontend. Only the core's ports are named (no internal signal), so the
// properties hold for any split of the core behind the same ports.
//
// Every input (OPB_Rst, the OPB master's signals, RX) is free in every clock: no
// assumption about the master at all. Properties (DESIGN.md section 3.2):
//   - Sl_errAck, Sl_retry, Sl_toutSup are always 0;
//   - Sl_DBus is 0 outside the acknowledge clock, and 0 in the acknowledge of a write;
//     a read drives only the byte lanes its OPB_BE enabled;
//   - Sl_xferAck is a one-clock pulse: never in two clocks in a row;
//   - it answers exactly the transfers in C_BASEADDR..C_HIGHADDR: Sl_xferAck comes in
//     the clock after a clock with OPB_select, an address in the range and no
//     acknowledge (the first clock of a transfer) and in no other clock; so a transfer
//     is acknowledged once, in its second clock (within the 15 the OPB allows), and an
//     address outside the range is never answered;
//   - no acknowledge in the clock after OPB_Rst.

`default_nettype none

module opb_uart_buffered_formal #(
    parameter [31:0] C_BASEADDR      = 32'h4060_0000,
    parameter [31:0] C_HIGHADDR      = 32'h4060_FFFF,
    parameter integer C_TX_FIFO_DEPTH = 16,
    parameter integer C_RX_FIFO_DEPTH = 16
) (
    input wire        OPB_Clk,
    input wire        OPB_Rst,
    input wire [31:0] OPB_ABus,
    input wire [3:0]  OPB_BE,
    input wire [31:0] OPB_DBus,
    input wire        OPB_RNW,
    input wire        OPB_select,
    input wire        OPB_seqAddr,
    input wire        RX
);

    wire [31:0] Sl_DBus;
    wire        Sl_errAck;
    wire        Sl_retry;
    wire        Sl_toutSup;
    wire        Sl_xferAck;
    wire        TX;
    wire        Interrupt;

    opb_uart_buffered #(
        .C_BASEADDR      (C_BASEADDR),
        .C_HIGHADDR      (C_HIGHADDR),
        .C_TX_FIFO_DEPTH (C_TX_FIFO_DEPTH),
        .C_RX_FIFO_DEPTH (C_RX_FIFO_DEPTH)
    ) dut (
        .OPB_Clk (OPB_Clk), .OPB_Rst (OPB_Rst),
        .OPB_ABus (OPB_ABus), .OPB_BE (OPB_BE), .OPB_DBus (OPB_DBus), .OPB_RNW (OPB_RNW),
        .OPB_select (OPB_select), .OPB_seqAddr (OPB_seqAddr),
        .Sl_DBus (Sl_DBus), .Sl_errAck (Sl_errAck), .Sl_retry (Sl_retry),
        .Sl_toutSup (Sl_toutSup), .Sl_xferAck (Sl_xferAck),
        .RX (RX), .TX (TX), .Interrupt (Interrupt));

    wire        in_range = (OPB_ABus >= C_BASEADDR) && (OPB_ABus <= C_HIGHADDR);
    wire [31:0] lanes = {{8{OPB_BE[3]}}, {8{OPB_BE[2]}}, {8{OPB_BE[1]}}, {8{OPB_BE[0]}}};

    reg        f_init = 1'b0;
    reg        f_rst_past = 1'b0;
    reg        f_first_past = 1'b0;   // last clock was the first clock of a transfer to us
    reg        f_ack_past = 1'b0;
    reg        f_rnw_past = 1'b0;
    reg [31:0] f_lanes_past = 32'd0;
    reg [1:0]  f_acks = 2'd0;         // acknowledges since reset (saturating): cover

    always @(*) if (!f_init) assume (OPB_Rst);

    always @(posedge OPB_Clk) begin
        f_init       <= f_init || OPB_Rst;
        f_rst_past   <= OPB_Rst;
        f_first_past <= OPB_select && in_range && !Sl_xferAck && !OPB_Rst;
        f_ack_past   <= Sl_xferAck;
        f_rnw_past   <= OPB_RNW;
        f_lanes_past <= lanes;
        if (OPB_Rst) f_acks <= 2'd0;
        else if (Sl_xferAck && f_acks != 2'd3) f_acks <= f_acks + 2'd1;
    end

    always @(*) if (f_init) begin
        assert (!Sl_errAck && !Sl_retry && !Sl_toutSup);
        if (!Sl_xferAck) assert (Sl_DBus == 32'd0);
        if (Sl_xferAck && !f_rnw_past) assert (Sl_DBus == 32'd0);
        if (Sl_xferAck) assert ((Sl_DBus & ~f_lanes_past) == 32'd0);
        if (f_ack_past) assert (!Sl_xferAck);
        assert (Sl_xferAck == f_first_past);
        if (f_rst_past) assert (!Sl_xferAck);
    end

    always @(posedge OPB_Clk) begin
        cover (f_init && Sl_xferAck && f_rnw_past && Sl_DBus != 32'd0);   // a read with data
        cover (f_init && Sl_xferAck && !f_rnw_past);                      // a write
        cover (f_init && f_acks == 2'd1 && Sl_xferAck && f_ack_past == 1'b0 && OPB_select); // held on
        cover (f_init && OPB_select && !in_range && OPB_ABus[31:16] == 16'h4061); // just above
    end

endmodule
