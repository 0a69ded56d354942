// Synchronous first-word-fall-through FIFO of C_DEPTH words (a power of two): the
// project's one FIFO (the UART's TX and RX buffers, the DWT's output queue).
//
// Timing:
//   - a word written at edge k (wr_en=1, full=0) is counted from edge k (count, full);
//     it is on dout with exists=1 from edge k+1 when the FIFO was empty, else as soon
//     as the words in front of it have been read;
//   - a read at edge k (rd_en=1, exists=1) pops the head word; the next word is on
//     dout from edge k (no bubble between reads);
//   - a write while full and a read while empty are ignored;
//   - rst (synchronous) empties the FIFO at the next edge.
// So exists lags count by one clock after a write into an empty FIFO: count says how
// many words the FIFO holds, exists whether the head word can be read now.
//
// Storage: a RAM (ram_sdp) with a synchronous read port feeding the head register
// (the RAM's own output register), so Yosys maps it to block RAM (RAMB16) or to LUT
// RAM plus flip-flops. The RAM never holds C_DEPTH words at once (the head register holds one
// whenever the RAM is not empty for more than one clock), so write and read
// addresses differ whenever both ports are active: no read-during-write case.
// C_MEM_STYLE 0 picks LUT RAM up to 32 words and block RAM above, as fsl_if
// (docs/design.md §3.3; the areas: `make area`).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module fifo_fwft #(
    // word width in bits
    parameter integer C_WIDTH     = 8,
    // words the FIFO holds: a power of two, 2 to 32768
    parameter integer C_DEPTH     = 16,
    // storage: 0 automatic (LUT RAM up to 32 words, block RAM above), 1 block RAM,
    // 2 LUT RAM (ram_sdp's C_MEM_STYLE)
    parameter integer C_MEM_STYLE = 0
) (
    input  wire                         clk,
    input  wire                         rst,

    // write side
    input  wire                         wr_en,
    input  wire [C_WIDTH-1:0]           din,
    output wire                         full,

    // read side (first word fall through)
    input  wire                         rd_en,
    output wire [C_WIDTH-1:0]           dout,
    output wire                         exists,

    // words held, 0 to C_DEPTH
    output wire [$clog2(C_DEPTH+1)-1:0] count
);

    // ---------------------------------------------------------------- parameters
    localparam integer AW = $clog2(C_DEPTH);
    localparam integer CW = $clog2(C_DEPTH + 1);
    localparam [CW-1:0] DEPTH = C_DEPTH[CW-1:0];

    initial begin
        if (C_DEPTH < 2 || C_DEPTH > 32768 || (1 << AW) != C_DEPTH) begin
            $display("fifo_fwft: C_DEPTH = %0d, must be a power of two, 2..32768", C_DEPTH);
            $finish;
        end
        if (C_WIDTH < 1) begin
            $display("fifo_fwft: C_WIDTH = %0d, must be >= 1", C_WIDTH);
            $finish;
        end
    end

    // ---------------------------------------------------------------- control
    reg  [AW-1:0]      wr_ptr_q;
    reg  [AW-1:0]      rd_ptr_q;     // next RAM word to move into the head register
    reg  [CW-1:0]      count_q;      // RAM words + head word
    reg                head_valid_q;
    wire [C_WIDTH-1:0] head_q;     // the RAM's read register

    wire do_wr   = wr_en && (count_q != DEPTH);
    wire do_rd   = rd_en && head_valid_q;
    // the RAM holds fewer than C_DEPTH words (see above), so equal pointers mean empty
    wire ram_has = (wr_ptr_q != rd_ptr_q);
    wire load    = ram_has && (!head_valid_q || do_rd);

    always @(posedge clk) begin
        if (rst) begin
            wr_ptr_q     <= {AW{1'b0}};
            rd_ptr_q     <= {AW{1'b0}};
            count_q      <= {CW{1'b0}};
            head_valid_q <= 1'b0;
        end else begin
            if (do_wr) begin
                wr_ptr_q <= wr_ptr_q + {{(AW-1){1'b0}}, 1'b1};
            end
            if (load) begin
                rd_ptr_q <= rd_ptr_q + {{(AW-1){1'b0}}, 1'b1};
            end
            count_q      <= count_q + {{(CW-1){1'b0}}, do_wr} - {{(CW-1){1'b0}}, do_rd};
            head_valid_q <= load || (head_valid_q && !do_rd);
        end
    end

    // ---------------------------------------------------------------- storage
    ram_sdp #(.C_WIDTH(C_WIDTH), .C_DEPTH(C_DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) u_mem (
        .clk(clk),
        .wr_en(do_wr), .wr_addr(wr_ptr_q), .wr_data(din),
        .rd_en(load), .rd_addr(rd_ptr_q), .rd_data(head_q));

    // ---------------------------------------------------------------- outputs
    assign full   = (count_q == DEPTH);
    assign exists = head_valid_q;
    assign dout   = head_q;
    assign count  = count_q;

endmodule

`resetall
