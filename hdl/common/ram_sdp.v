// Simple dual-port RAM: one write port, one registered read port, one clock. The one
// description of such a memory in hdl/, so block RAM or LUT RAM is chosen by a
// parameter instead of by copies that differ only in an attribute.
//
// Read: rd_data <= mem[rd_addr] at every edge with rd_en (read-first: a read of the
// address written at the same edge returns the old word). With C_RW_CHECK = 0 the
// caller never uses a word read at the edge that writes its address (the word is
// then undefined in the hardware, the old one in simulation), so synthesis adds no
// collision logic around a block RAM (Yosys attribute no_rw_check). Inferred by Yosys as RAMB16
// (block RAM) or as RAM16X1D LUT RAM plus an output register on xc3s.
//
// C_MEM_STYLE is the project's one memory-style parameter (docs/design.md §3): every
// core with internal memories passes it down to here unchanged.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module ram_sdp #(
    // word width in bits
    parameter integer C_WIDTH     = 32,
    // words
    parameter integer C_DEPTH     = 64,
    // 0 automatic (LUT RAM up to 32 words, block RAM above), 1 block RAM, 2 LUT RAM
    parameter integer C_MEM_STYLE = 0,
    // 1: a read of the address written at the same edge returns the old word;
    // 0: the caller does not use such a read (no collision logic)
    parameter integer C_RW_CHECK  = 1
) (
    input  wire                       clk,

    // write port
    input  wire                       wr_en,
    input  wire [$clog2(C_DEPTH)-1:0] wr_addr,
    input  wire [C_WIDTH-1:0]         wr_data,

    // read port (registered)
    input  wire                       rd_en,
    input  wire [$clog2(C_DEPTH)-1:0] rd_addr,
    output reg  [C_WIDTH-1:0]         rd_data
);

    // Yosys' no_rw_check: 1 builds no collision logic (C_RW_CHECK = 0)
    localparam integer NO_RW_CHECK = (C_RW_CHECK == 0) ? 1 : 0;
    localparam RAM_STYLE = (C_MEM_STYLE == 1 || (C_MEM_STYLE == 0 && C_DEPTH > 32))
                           ? "block" : "distributed";

    initial begin
        if (C_DEPTH < 2 || C_WIDTH < 1) begin
            $display("ram_sdp: C_DEPTH = %0d (>= 2), C_WIDTH = %0d (>= 1)", C_DEPTH, C_WIDTH);
            $finish;
        end
        if (C_MEM_STYLE < 0 || C_MEM_STYLE > 2) begin
            $display("ram_sdp: C_MEM_STYLE = %0d, must be 0, 1 or 2", C_MEM_STYLE);
            $finish;
        end
        if (C_RW_CHECK != 0 && C_RW_CHECK != 1) begin
            $display("ram_sdp: C_RW_CHECK = %0d, must be 0 or 1", C_RW_CHECK);
            $finish;
        end
    end

    (* ram_style = RAM_STYLE, no_rw_check = NO_RW_CHECK *)
    reg [C_WIDTH-1:0] mem [0:C_DEPTH-1];

    always @(posedge clk) begin
        if (wr_en) begin
            mem[wr_addr] <= wr_data;
        end
        if (rd_en) begin
            rd_data <= mem[rd_addr];
        end
    end

endmodule

`resetall
