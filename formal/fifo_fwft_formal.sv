// Formal properties of hdl/common/fifo_fwft.v (and of the ram_sdp inside it), read by
// Yosys' slang frontend; hierarchical references reach the internal state for the
// inductive invariants.
//
// Every input (rst, wr_en, rd_en, din) is free in every clock. The wrapper models the
// occupancy f_count (every write while not full, every read while exists), the one-clock
// lag of exists after a write into an empty FIFO, and two tracked words A and B written
// in sequence (A at a write the solver picks with f_pick, B at the next accepted write).
// Properties:
//   - count = f_count, full = (count == C_DEPTH): no loss while not full, a write while
//     full dropped, a read while empty ignored;
//   - exists = (count != 0) except in the clock after a write into an empty FIFO;
//   - the clock after rst: empty, not full, count 0;
//   - order and integrity: when A (B) has no word ahead of it and exists, dout is A (B);
//     B is one behind A, so two words written in sequence leave in sequence, unchanged,
//     each once.

`default_nettype none

module fifo_fwft_formal #(
    parameter integer C_WIDTH     = 8,
    parameter integer C_DEPTH     = 16,
    parameter integer C_MEM_STYLE = 0
) (
    input wire               clk,
    input wire               rst,
    input wire               wr_en,
    input wire [C_WIDTH-1:0] din,
    input wire               rd_en,
    // the solver picks tracked word A with this at an accepted write
    input wire               f_pick
);

    localparam integer AW = $clog2(C_DEPTH);
    localparam integer CW = $clog2(C_DEPTH + 1);
    localparam [CW-1:0] DEPTH = C_DEPTH[CW-1:0];

    wire               full;
    wire [C_WIDTH-1:0] dout;
    wire               exists;
    wire [CW-1:0]      count;

    fifo_fwft #(.C_WIDTH(C_WIDTH), .C_DEPTH(C_DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) dut (
        .clk(clk), .rst(rst),
        .wr_en(wr_en), .din(din), .full(full),
        .rd_en(rd_en), .dout(dout), .exists(exists), .count(count));

    // ------------------------------------------------------------------ model
    wire wr = wr_en && !full;
    wire rd = rd_en && exists;

    reg           f_init = 1'b0;            // the first reset has been seen
    reg           f_rst_past = 1'b0;
    reg  [CW-1:0] f_count = {CW{1'b0}};
    reg           f_lag = 1'b0;             // a write into an empty FIFO last clock
    reg           f_a_in = 1'b0;
    reg           f_b_in = 1'b0;
    reg           f_b_next = 1'b0;
    reg  [CW-1:0] f_a_pos = {CW{1'b0}};
    reg  [CW-1:0] f_b_pos = {CW{1'b0}};
    reg  [C_WIDTH-1:0] f_a = {C_WIDTH{1'b0}};
    reg  [C_WIDTH-1:0] f_b = {C_WIDTH{1'b0}};
    reg           f_a_seen = 1'b0;
    reg           f_ab_seen = 1'b0;

    wire [CW-1:0] count_after_rd = f_count - {{(CW-1){1'b0}}, rd};

    // the FIFO's state is undefined until its first reset
    always @(*) if (!f_init) assume (rst);

    always @(posedge clk) begin
        f_rst_past <= rst;
        if (rst) begin
            f_init   <= 1'b1;
            f_count  <= {CW{1'b0}};
            f_lag    <= 1'b0;
            f_a_in   <= 1'b0;
            f_b_in   <= 1'b0;
            f_b_next <= 1'b0;
        end else begin
            f_count <= f_count + {{(CW-1){1'b0}}, wr} - {{(CW-1){1'b0}}, rd};
            f_lag   <= wr && (count_after_rd == {CW{1'b0}});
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
    always @(*) if (f_init) begin
        if (f_rst_past) assert (!exists && !full && count == {CW{1'b0}});
        assert (count == f_count);
        assert (full == (f_count == DEPTH));
        assert (exists == (f_count != {CW{1'b0}} && !f_lag));
        if (f_a_in) begin
            assert (f_a_pos < f_count);
            if (f_a_pos == {CW{1'b0}} && exists) assert (dout == f_a);
        end
        if (f_b_in) begin
            assert (f_b_pos < f_count);
            if (f_b_pos == {CW{1'b0}} && exists) assert (dout == f_b);
            if (f_a_in) assert (f_b_pos == f_a_pos + 1'b1);
        end
        if (f_b_next) assert (!f_b_in);
        if (f_b_next && f_a_in) assert (f_a_pos == f_count - 1'b1);
    end

    // ------------------------------------------------------------------ internal
    wire          hv = dut.head_valid_q;
    wire [AW-1:0] rp = dut.rd_ptr_q;
    // the word p places from the head: the head register, then the RAM
    function [C_WIDTH-1:0] word_at(input [CW-1:0] p);
        reg [CW-1:0] k;
        begin
            k = p - {{(CW-1){1'b0}}, hv};
            if (hv && p == {CW{1'b0}}) word_at = dut.u_mem.rd_data;
            else word_at = dut.u_mem.mem[rp + k[AW-1:0]];
        end
    endfunction

    always @(*) if (f_init) begin
        assert (dut.count_q <= DEPTH);
        // RAM words = count - head word; fewer than C_DEPTH, so pointers never alias
        assert ({1'b0, dut.wr_ptr_q - rp} == f_count - {{(CW-1){1'b0}}, hv});
        if (!hv) assert (f_count <= {{(CW-1){1'b0}}, 1'b1});
        assert (f_lag == (!hv && f_count != {CW{1'b0}}));
        if (f_a_in) assert (word_at(f_a_pos) == f_a);
        if (f_b_in) assert (word_at(f_b_pos) == f_b);
    end

    // ------------------------------------------------------------------ covers
    always @(posedge clk) begin
        cover (f_init && full);
        cover (f_init && full && wr_en);                 // a write dropped
        cover (f_ab_seen);                               // A then B read out
        cover (f_ab_seen && full);
        cover (f_init && wr && rd && count == DEPTH - 1'b1);
        cover (f_init && !rst && f_lag);                 // exists lagging count
        cover (f_init && rst && exists);                 // reset while holding words
    end

endmodule
