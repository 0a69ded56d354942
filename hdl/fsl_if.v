// FSL link: a first-word-fall-through FIFO with the ports and cycle timing of Xilinx
// fsl_v20 in synchronous mode (C_ASYNC_CLKS = 0); docs/design.md §3.1 and §4.4.
//
// Timing (every flag is a register, as in fsl_v20's SRL FIFO):
//   - a word written at edge k (FSL_M_Write=1, FSL_M_Full=0) is on FSL_S_Data /
//     FSL_S_Control with FSL_S_Exists=1 from edge k on (readable in the next cycle);
//   - a read at edge k (FSL_S_Read=1, FSL_S_Exists=1) pops the head word;
//   - FSL_M_Full is 1 from the edge where the link holds C_FSL_DEPTH words, and
//     during reset; FSL_Full is the same without the reset term (as fsl_v20).
//   - a write while full is dropped and sets the sticky FSL_Overflow (not in
//     fsl_v20, which drops it silently); a read while empty is ignored.
//   - one word per clock in and out at the same time, for C_FSL_DEPTH >= 2. With
//     C_FSL_DEPTH = 1 the link is full while it holds its word, so it moves one word
//     every two clocks, exactly like fsl_v20's single-register link.
// Reset, as fsl_v20: SYS_Rst (polarity C_EXT_RESET_HIGH) is registered into FSL_Rst,
// which clears the link at the next edge; FSL_Rst is also held for 16 clocks after
// configuration (fsl_v20 uses an SRL16 for this power-on reset).
// Storage: C_IMPL_STYLE = 0 keeps up to 32 words in LUT RAM (async read, the head
// word is read combinationally) and block RAM above that (past 32 words LUT RAM costs
// more than a block RAM and its queue: `make area`); 1 forces block RAM.
// Block RAM reads take a clock, so that variant keeps the two oldest words in a
// register queue and refills it from the RAM one read ahead.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fsl_if #(
    // polarity of SYS_Rst: 1 active high, 0 active low
    parameter integer C_EXT_RESET_HIGH = 1,
    // 0: asynchronous clocks are not supported; kept for fsl_v20 compatibility
    parameter integer C_ASYNC_CLKS     = 0,
    // storage: 0 automatic (LUT RAM up to 32 words, block RAM above), 1 block RAM
    parameter integer C_IMPL_STYLE     = 0,
    // 1: carry FSL_M_Control with each word; 0: FSL_S_Control is always 0
    parameter integer C_USE_CONTROL    = 1,
    // data word width in bits
    parameter integer C_FSL_DWIDTH     = 32,
    // words the link holds, 1 to 8192 (fsl_v20's range)
    parameter integer C_FSL_DEPTH      = 16
) (
    input  wire                    FSL_Clk,
    input  wire                    SYS_Rst,
    output wire                    FSL_Rst,

    // master (write) side
    input  wire                    FSL_M_Clk,
    input  wire [C_FSL_DWIDTH-1:0] FSL_M_Data,
    input  wire                    FSL_M_Control,
    input  wire                    FSL_M_Write,
    output wire                    FSL_M_Full,

    // slave (read) side
    input  wire                    FSL_S_Clk,
    output wire [C_FSL_DWIDTH-1:0] FSL_S_Data,
    output wire                    FSL_S_Control,
    input  wire                    FSL_S_Read,
    output wire                    FSL_S_Exists,

    // status
    output wire                    FSL_Full,
    output wire                    FSL_Has_Data,
    output wire                    FSL_Control_IRQ,
    // sticky: a write arrived while the link was full (the word was dropped)
    output wire                    FSL_Overflow
);

    // ---------------------------------------------------------------- parameters
    localparam integer USE_BRAM = (C_IMPL_STYLE != 0 || C_FSL_DEPTH > 32) ? 1 : 0;
    // block RAM variant: two words live in the register queue, the rest in the RAM
    localparam integer RAM_WORDS = (USE_BRAM != 0) ? C_FSL_DEPTH - 2 : C_FSL_DEPTH;
    localparam integer AW = (RAM_WORDS > 1) ? $clog2(RAM_WORDS) : 1;
    localparam integer CW = $clog2(C_FSL_DEPTH + 1);
    localparam integer WW = C_FSL_DWIDTH + 1;  // stored word: {control, data}
    localparam [AW-1:0] LAST_ADDR = RAM_WORDS[AW-1:0] - 1'b1;
    localparam [CW-1:0] DEPTH = C_FSL_DEPTH[CW-1:0];

    initial begin
        if (C_FSL_DEPTH < 1 || C_FSL_DEPTH > 8192) begin
            $display("fsl_if: C_FSL_DEPTH = %0d, must be 1..8192", C_FSL_DEPTH);
            $finish;
        end
        if (C_IMPL_STYLE != 0 && C_FSL_DEPTH < 4) begin
            $display("fsl_if: C_IMPL_STYLE = 1 (block RAM) needs C_FSL_DEPTH >= 4");
            $finish;
        end
        if (C_ASYNC_CLKS != 0) begin
            $display("fsl_if: only synchronous mode (C_ASYNC_CLKS = 0) is implemented");
            $finish;
        end
        if (C_FSL_DWIDTH < 1) begin
            $display("fsl_if: C_FSL_DWIDTH = %0d, must be >= 1", C_FSL_DWIDTH);
            $finish;
        end
    end

    // ---------------------------------------------------------------- reset
    // Power-on reset: configuration values, no reset input (fsl_v20's SRL16).
    reg [3:0] por_cnt_q = 4'd15;
    reg       rst_q     = 1'b1;
    wire      sys_rst   = (C_EXT_RESET_HIGH != 0) ? SYS_Rst : !SYS_Rst;

    always @(posedge FSL_Clk) begin
        if (por_cnt_q != 4'd0) begin
            por_cnt_q <= por_cnt_q - 4'd1;
        end
        rst_q <= sys_rst || (por_cnt_q != 4'd0);
    end

    // ---------------------------------------------------------------- occupancy
    reg  [CW-1:0] count_q;
    reg           full_q;
    reg           exists_q;
    reg           overflow_q;

    wire          wr_en = FSL_M_Write && !full_q && !rst_q;
    wire          rd_en = FSL_S_Read && exists_q;
    wire [CW-1:0] count_d = count_q + {{(CW-1){1'b0}}, wr_en} - {{(CW-1){1'b0}}, rd_en};

    always @(posedge FSL_Clk) begin
        if (rst_q) begin
            count_q    <= {CW{1'b0}};
            full_q     <= 1'b0;
            exists_q   <= 1'b0;
            overflow_q <= 1'b0;
        end else begin
            count_q    <= count_d;
            full_q     <= (count_d == DEPTH);
            exists_q   <= (count_d != {CW{1'b0}});
            overflow_q <= overflow_q || (FSL_M_Write && full_q);
        end
    end

    wire [WW-1:0] din = {(C_USE_CONTROL != 0) && FSL_M_Control, FSL_M_Data};
    wire [WW-1:0] head;

    function [AW-1:0] next_addr(input [AW-1:0] a);
        next_addr = (a == LAST_ADDR) ? {AW{1'b0}} : a + {{(AW-1){1'b0}}, 1'b1};
    endfunction

    // ---------------------------------------------------------------- storage
    generate
        if (USE_BRAM == 0) begin : g_lutram
            // circular buffer, asynchronous read: the head word is mem[rd_addr_q]
            (* ram_style = "distributed" *)
            reg [WW-1:0] mem [0:RAM_WORDS-1];
            reg [AW-1:0] wr_addr_q;
            reg [AW-1:0] rd_addr_q;

            always @(posedge FSL_Clk) begin
                if (wr_en) begin
                    mem[wr_addr_q] <= din;
                end
            end

            always @(posedge FSL_Clk) begin
                if (rst_q) begin
                    wr_addr_q <= {AW{1'b0}};
                    rd_addr_q <= {AW{1'b0}};
                end else begin
                    if (wr_en) wr_addr_q <= next_addr(wr_addr_q);
                    if (rd_en) rd_addr_q <= next_addr(rd_addr_q);
                end
            end

            assign head = mem[rd_addr_q];
        end else begin : g_bram
            // Register queue q0 (head), q1 in front of a synchronous-read RAM.
            // Invariant: while the RAM holds words, queue + in-flight read = 2, so the
            // head is valid whenever the link is not empty. A new word goes straight
            // to the queue only when the RAM is empty and the queue has room after
            // this edge's pop and refill; otherwise it goes to the RAM (order kept).
            (* ram_style = "block" *)
            reg [WW-1:0] mem [0:RAM_WORDS-1];
            reg [WW-1:0] ram_dout_q;
            reg [AW-1:0] wr_addr_q;
            reg [AW-1:0] rd_addr_q;
            reg [CW-1:0] ram_cnt_q;   // words in the RAM not yet read out
            reg          inflight_q;  // a RAM read issued last edge: ram_dout_q valid
            reg [WW-1:0] q0_q;
            reg [WW-1:0] q1_q;
            reg [1:0]    q_cnt_q;

            // queue control, computed once for all data bits: each register either
            // holds or loads one of (q1 | in-flight RAM word | incoming word)
            reg [1:0] n_kept;      // queue words left after the pop
            reg       to_queue;    // the incoming word bypasses the RAM
            reg       issue;       // RAM read this edge
            reg       q0_load, q1_load;
            reg [1:0] q0_sel;      // 0: q1, 1: RAM word, 2: incoming word
            reg       q1_sel;      // 0: RAM word, 1: incoming word
            reg [1:0] q_cnt_d;

            always @* begin
                n_kept   = q_cnt_q - {1'b0, rd_en};
                issue    = (ram_cnt_q != {CW{1'b0}}) &&
                           ({1'b0, n_kept} + {2'b00, inflight_q} < 3'd2);
                to_queue = wr_en && (ram_cnt_q == {CW{1'b0}}) &&
                           ({1'b0, n_kept} + {2'b00, inflight_q} < 3'd2);
                // pop, then append the in-flight RAM word, then the incoming word
                q0_load = 1'b0;
                q0_sel  = 2'd0;
                q1_load = 1'b0;
                q1_sel  = 1'b0;
                case (n_kept)
                    2'd0: begin
                        q0_load = inflight_q || to_queue;
                        q0_sel  = inflight_q ? 2'd1 : 2'd2;
                        q1_load = inflight_q && to_queue;
                        q1_sel  = 1'b1;
                    end
                    2'd1: begin
                        q0_load = rd_en;              // q1 moves to the head
                        q0_sel  = 2'd0;
                        q1_load = inflight_q || to_queue;
                        q1_sel  = !inflight_q;
                    end
                    default: ;
                endcase
                q_cnt_d = n_kept + {1'b0, inflight_q || to_queue} +
                          {1'b0, inflight_q && to_queue};
            end

            always @(posedge FSL_Clk) begin
                if (wr_en && !to_queue) begin
                    mem[wr_addr_q] <= din;
                end
                if (issue) begin
                    ram_dout_q <= mem[rd_addr_q];
                end
            end

            always @(posedge FSL_Clk) begin
                if (rst_q) begin
                    wr_addr_q  <= {AW{1'b0}};
                    rd_addr_q  <= {AW{1'b0}};
                    ram_cnt_q  <= {CW{1'b0}};
                    inflight_q <= 1'b0;
                    q_cnt_q    <= 2'd0;
                end else begin
                    if (wr_en && !to_queue) wr_addr_q <= next_addr(wr_addr_q);
                    if (issue) rd_addr_q <= next_addr(rd_addr_q);
                    ram_cnt_q  <= ram_cnt_q + {{(CW-1){1'b0}}, wr_en && !to_queue}
                                            - {{(CW-1){1'b0}}, issue};
                    inflight_q <= issue;
                    q_cnt_q    <= q_cnt_d;
                end
            end

            // queue data registers: no reset needed (q_cnt_q says what is valid)
            always @(posedge FSL_Clk) begin
                if (q0_load) begin
                    case (q0_sel)
                        2'd0:    q0_q <= q1_q;
                        2'd1:    q0_q <= ram_dout_q;
                        default: q0_q <= din;
                    endcase
                end
                if (q1_load) begin
                    q1_q <= q1_sel ? din : ram_dout_q;
                end
            end

            assign head = q0_q;
        end
    endgenerate

    // ---------------------------------------------------------------- outputs
    assign FSL_Rst         = rst_q;
    assign FSL_M_Full      = full_q || rst_q;
    assign FSL_Full        = full_q;
    assign FSL_S_Exists    = exists_q;
    assign FSL_Has_Data    = exists_q;
    assign FSL_S_Data      = head[C_FSL_DWIDTH-1:0];
    assign FSL_S_Control   = head[C_FSL_DWIDTH];
    assign FSL_Control_IRQ = head[C_FSL_DWIDTH] && exists_q;
    assign FSL_Overflow    = overflow_q;

endmodule

`resetall
