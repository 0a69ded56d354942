// Formal properties of hdl/fsl_if.v (read by Yosys' slang frontend; hierarchical
// references reach the link's internal state for the inductive invariants).
//
// Every input (SYS_Rst, write, read, data, control) is free in every clock. The wrapper
// keeps a model of the link: the occupancy f_count, the sticky overflow f_ovf and two
// tracked words A and B, written in sequence (A at a write the solver picks with
// f_pick, B at the next accepted write), each with the number of words ahead of it.
// Properties (asserted in every reachable state):
//   - power-on reset: FSL_Rst for the first 16 clocks, then SYS_Rst registered;
//     the clock after FSL_Rst the link is empty, not full, overflow clear;
//   - occupancy: FSL_S_Exists / FSL_Has_Data = (f_count != 0), FSL_Full =
//     (f_count == C_FSL_DEPTH), FSL_M_Full = FSL_Full or FSL_Rst, where f_count counts
//     every write with FSL_M_Full = 0 and every read with FSL_S_Exists = 1 (no loss
//     while not full, a write while full dropped);
//   - FSL_Overflow = "a write arrived while FSL_Full since the last reset" (sticky);
//   - order and integrity: when A (B) has no word ahead of it, it is the head word
//     (data and control unchanged); B is one behind A; so two words written in sequence
//     leave in sequence, unchanged, each once (no duplication);
//   - FSL_Control_IRQ = head control and Exists.
// The invariants under "internal" tie the link's pointers, counters and memory words to
// the model so that k-induction closes; they are not part of the interface contract.

`default_nettype none

module fsl_if_formal #(
    parameter integer C_EXT_RESET_HIGH = 1,
    parameter integer C_IMPL_STYLE     = 0,
    parameter integer C_USE_CONTROL    = 1,
    parameter integer C_FSL_DWIDTH     = 8,
    parameter integer C_FSL_DEPTH      = 16
) (
    input wire                    clk,
    input wire                    SYS_Rst,
    input wire [C_FSL_DWIDTH-1:0] M_Data,
    input wire                    M_Control,
    input wire                    M_Write,
    input wire                    S_Read,
    // the solver picks tracked word A with this at an accepted write
    input wire                    f_pick
);

    localparam integer WW = C_FSL_DWIDTH + 1;
    localparam integer CW = $clog2(C_FSL_DEPTH + 1);
    localparam integer USE_BRAM = (C_IMPL_STYLE != 0 || C_FSL_DEPTH > 32) ? 1 : 0;
    localparam integer N = (USE_BRAM != 0) ? C_FSL_DEPTH - 2 : C_FSL_DEPTH;  // RAM words
    localparam integer AW = (N > 1) ? $clog2(N) : 1;

    wire                    FSL_Rst;
    wire                    M_Full;
    wire [C_FSL_DWIDTH-1:0] S_Data;
    wire                    S_Control;
    wire                    S_Exists;
    wire                    Full;
    wire                    Has_Data;
    wire                    Control_IRQ;
    wire                    Overflow;

    fsl_if #(
        .C_EXT_RESET_HIGH (C_EXT_RESET_HIGH),
        .C_ASYNC_CLKS     (0),
        .C_IMPL_STYLE     (C_IMPL_STYLE),
        .C_USE_CONTROL    (C_USE_CONTROL),
        .C_FSL_DWIDTH     (C_FSL_DWIDTH),
        .C_FSL_DEPTH      (C_FSL_DEPTH)
    ) dut (
        .FSL_Clk (clk), .SYS_Rst (SYS_Rst), .FSL_Rst (FSL_Rst),
        .FSL_M_Clk (clk), .FSL_M_Data (M_Data), .FSL_M_Control (M_Control),
        .FSL_M_Write (M_Write), .FSL_M_Full (M_Full),
        .FSL_S_Clk (clk), .FSL_S_Data (S_Data), .FSL_S_Control (S_Control),
        .FSL_S_Read (S_Read), .FSL_S_Exists (S_Exists),
        .FSL_Full (Full), .FSL_Has_Data (Has_Data), .FSL_Control_IRQ (Control_IRQ),
        .FSL_Overflow (Overflow));

    // ------------------------------------------------------------------ model
    wire          sys_rst = (C_EXT_RESET_HIGH != 0) ? SYS_Rst : !SYS_Rst;
    wire          wr = M_Write && !M_Full;       // the protocol's accepted write
    wire          rd = S_Read && S_Exists;       // the protocol's accepted read
    wire [WW-1:0] din = {(C_USE_CONTROL != 0) && M_Control, M_Data};
    wire [WW-1:0] head = {S_Control, S_Data};

    reg  [4:0]    f_cycles = 5'd0;               // clocks since configuration, saturating
    reg           f_rst_past = 1'b1;             // FSL_Rst in the clock before
    reg           f_sys_past = 1'b0;             // sys_rst in the clock before
    reg  [CW-1:0] f_count = {CW{1'b0}};
    reg           f_ovf = 1'b0;
    reg           f_a_in = 1'b0;
    reg           f_b_in = 1'b0;
    reg  [CW-1:0] f_a_pos = {CW{1'b0}};          // words ahead of A
    reg  [CW-1:0] f_b_pos = {CW{1'b0}};
    reg  [WW-1:0] f_a = {WW{1'b0}};
    reg  [WW-1:0] f_b = {WW{1'b0}};
    reg           f_a_seen = 1'b0;               // A has been read: cover
    reg           f_ab_seen = 1'b0;              // A then B read: cover
    reg           f_b_next = 1'b0;               // the next accepted write is B

    // the link's state is defined from the first edge on (the power-on reset clears it)
    wire          f_valid = (f_cycles != 5'd0);
    wire [CW-1:0] count_after_rd = f_count - {{(CW-1){1'b0}}, rd};

    always @(posedge clk) begin
        if (f_cycles != 5'd16) f_cycles <= f_cycles + 5'd1;
        f_rst_past <= FSL_Rst;
        f_sys_past <= sys_rst;
        if (FSL_Rst) begin
            f_count  <= {CW{1'b0}};
            f_ovf    <= 1'b0;
            f_a_in   <= 1'b0;
            f_b_in   <= 1'b0;
            f_b_next <= 1'b0;
        end else begin
            f_count <= f_count + {{(CW-1){1'b0}}, wr} - {{(CW-1){1'b0}}, rd};
            f_ovf   <= f_ovf || (M_Write && Full);
            // tracked words move one place up on every read
            if (f_a_in && rd) begin
                if (f_a_pos == {CW{1'b0}}) begin
                    f_a_in   <= 1'b0;
                    f_a_seen <= 1'b1;
                end else begin
                    f_a_pos <= f_a_pos - 1'b1;
                end
            end
            if (f_b_in && rd) begin
                if (f_b_pos == {CW{1'b0}}) begin
                    f_b_in <= 1'b0;
                    if (f_a_seen) f_ab_seen <= 1'b1;
                end else begin
                    f_b_pos <= f_b_pos - 1'b1;
                end
            end
            if (wr) begin
                f_b_next <= 1'b0;
                if (f_b_next) begin
                    f_b_in  <= 1'b1;
                    f_b     <= din;
                    f_b_pos <= count_after_rd;
                end else if (f_pick && !f_a_in && !f_b_in) begin
                    f_a_in   <= 1'b1;
                    f_a      <= din;
                    f_a_pos  <= count_after_rd;
                    f_b_next <= 1'b1;
                    f_a_seen <= 1'b0;
                end
            end
        end
    end

    // ------------------------------------------------------------------ interface
    always @(*) begin
        // power-on reset: 16 clocks from configuration, whatever SYS_Rst does
        if (f_cycles < 5'd16) assert (FSL_Rst);
        if (f_cycles == 5'd16) assert (FSL_Rst == f_sys_past);
    end

    always @(*) begin
        if (f_valid) begin
        // the clock after a reset clock: empty, not full, no overflow
        if (f_rst_past) begin
            assert (!S_Exists && !Full && !Overflow);
        end
        assert (M_Full == (Full || FSL_Rst));
        assert (Full == (f_count == C_FSL_DEPTH[CW-1:0]));
        assert (S_Exists == (f_count != {CW{1'b0}}));
        assert (Has_Data == S_Exists);
        assert (Overflow == f_ovf);
        assert (Control_IRQ == (S_Control && S_Exists));
        if (C_USE_CONTROL == 0) assert (!S_Control);
        // order and integrity
        if (f_a_in) begin
            assert (f_a_pos < f_count);
            if (f_a_pos == {CW{1'b0}}) assert (head == f_a);
        end
        if (f_b_in) begin
            assert (f_b_pos < f_count);
            if (f_b_pos == {CW{1'b0}}) assert (head == f_b);
            if (f_a_in) assert (f_b_pos == f_a_pos + 1'b1);
            assert (!f_b_next);
        end
        if (f_b_next) assert (!f_b_in);
        // A is the last word written until B follows it
        if (f_b_next && f_a_in) assert (f_a_pos == f_count - 1'b1);
        end
    end

    // ------------------------------------------------------------------ internal
    // modular address arithmetic of the circular buffer
    function [AW-1:0] addr_plus(input [AW-1:0] a, input [CW:0] k);
        reg [CW+AW:0] s;
        begin
            // a < N and k <= N: one subtraction is enough
            s = {{(CW+1){1'b0}}, a} + {{AW{1'b0}}, k};
            if (s >= N) s = s - N;
            addr_plus = s[AW-1:0];
        end
    endfunction

    always @(*) begin
        if (f_valid) begin
            assert (dut.count_q == f_count);
            assert (dut.overflow_q == f_ovf);
            assert (f_count <= C_FSL_DEPTH[CW-1:0]);
        end
        assert (f_cycles <= 5'd16);
        if (f_cycles < 5'd16) begin
            assert (dut.por_cnt_q == 5'd15 - f_cycles);
        end else begin
            assert (dut.por_cnt_q == 4'd0);
        end
    end

    generate
        if (USE_BRAM == 0) begin : g_lut
            function [WW-1:0] word_at(input [CW-1:0] p);
                word_at = dut.g_lutram.mem[addr_plus(dut.g_lutram.rd_addr_q, {1'b0, p})];
            endfunction
            always @(*) if (f_valid) begin
                assert (dut.g_lutram.rd_addr_q < N);
                assert (dut.g_lutram.wr_addr_q ==
                        addr_plus(dut.g_lutram.rd_addr_q, {1'b0, f_count}));
                if (f_a_in) assert (word_at(f_a_pos) == f_a);
                if (f_b_in) assert (word_at(f_b_pos) == f_b);
            end
        end else begin : g_bram
            wire [CW-1:0] ram_cnt  = dut.g_bram.ram_cnt_q;
            wire [1:0]    q_cnt    = dut.g_bram.q_cnt_q;
            wire          inflight = dut.g_bram.inflight_q;
            // the word p places from the head: queue, in-flight read, then the RAM
            function [WW-1:0] word_at(input [CW-1:0] p);
                if (p == {CW{1'b0}} && q_cnt != 2'd0)
                    word_at = dut.g_bram.q0_q;
                else if (p == {{(CW-1){1'b0}}, 1'b1} && q_cnt == 2'd2)
                    word_at = dut.g_bram.q1_q;
                else if (inflight && p == {{(CW-2){1'b0}}, q_cnt})
                    word_at = dut.g_bram.ram_dout_q;
                else
                    word_at = dut.g_bram.mem[addr_plus(dut.g_bram.rd_addr_q,
                        {1'b0, p} - {{(CW-1){1'b0}}, q_cnt} - {{CW{1'b0}}, inflight})];
            endfunction
            always @(*) if (f_valid) begin
                assert (dut.g_bram.rd_addr_q < N);
                assert (dut.g_bram.wr_addr_q ==
                        addr_plus(dut.g_bram.rd_addr_q, {1'b0, ram_cnt}));
                assert ({{(CW-2){1'b0}}, q_cnt} + {{(CW-1){1'b0}}, inflight} + ram_cnt
                        == f_count);
                assert (q_cnt <= 2'd2);
                assert ({1'b0, q_cnt} + {2'b00, inflight} <= 3'd2);
                assert (ram_cnt <= N);
                if (ram_cnt != {CW{1'b0}}) assert ({1'b0, q_cnt} + {2'b00, inflight} == 3'd2);
                if (f_count != {CW{1'b0}}) assert (q_cnt != 2'd0);
                if (f_a_in) assert (word_at(f_a_pos) == f_a);
                if (f_b_in) assert (word_at(f_b_pos) == f_b);
            end
        end
    endgenerate

    // ------------------------------------------------------------------ covers
    always @(posedge clk) begin
        cover (f_cycles == 5'd16 && Full);               // the link full
        cover (f_cycles == 5'd16 && Overflow);           // a write while full
        cover (f_ab_seen);                               // A then B read out
        cover (f_ab_seen && f_count == C_FSL_DEPTH[CW-1:0]);
        cover (FSL_Rst && f_cycles == 5'd16 && S_Exists); // SYS_Rst while holding words
        cover (M_Write && rd && Full);      // a write dropped while a read frees a place
    end

    generate
        if (C_FSL_DEPTH >= 2) begin : g_cover_flow
            // in and out in the same clock with the link nearly full
            always @(posedge clk) cover (wr && rd && f_count == C_FSL_DEPTH[CW-1:0] - 1'b1);
        end
    endgenerate

endmodule
