// matinv6x6 matrix memories: two ping-pong memories (step c reads memory c mod 2 and
// writes the other; the input goes to memory 0, the result ends in memory 0), each of
// C_LANES banks of 6 x 6 / C_LANES words on hdl/common/ram_sdp (one write port, one
// registered read port). Bank k holds the columns j with j mod C_LANES = k; a word's
// address is {row, group}, group = j / C_LANES.
//
// Interface: writes from the input (in_*, one word per clock into its bank) and from the
// write-back (wb_*, a whole group into memory !wb_step[0]); the two never meet (step 1
// starts after step 0 has read every row). Reads: the row ops' group (iss_*) from both
// memories; memory 0's port belongs to the output (out_*) while out_on. rd0 / rd1 are
// the words of the address of the previous clock; rdo is the output's (memory 0's).
// With two frame buffers (C_FRAME_BUFFERS = 2) a third memory of the same banks, the
// output memory, takes the last step's write-back instead of memory 0 and has its read
// port for the output alone (rdo): the next frame's input and steps may then use
// memories 0 and 1 while this one's result is sent.
//
// Parameters: C_LANES (1, 2, 3, 6), C_MEM_STYLE (ram_sdp's: 0 automatic, 1 block RAM,
// 2 LUT RAM), C_FRAME_BUFFERS (1, 2).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_banks #(
    // multiply-subtract lanes = banks per memory (1, 2, 3 or 6)
    parameter integer C_LANES     = 1,
    // ram_sdp's C_MEM_STYLE: 0 automatic (by depth), 1 block RAM, 2 LUT RAM
    parameter integer C_MEM_STYLE = 1,
    // frame buffers (matinv6x6's C_FRAME_BUFFERS): 2 adds the output memory
    parameter integer C_FRAME_BUFFERS = 1
) (
    input  wire                  clk,

    // input words
    input  wire                  in_word,
    input  wire [2:0]            in_row,
    input  wire [2:0]            in_col,
    input  wire [31:0]           in_data,

    // write-back of a group
    input  wire                  wb_valid,
    input  wire [2:0]            wb_phys,
    input  wire [2:0]            wb_grp,
    input  wire [2:0]            wb_step,
    input  wire [32*C_LANES-1:0] wb_data,

    // reads: row ops (both memories), output (memory 0)
    input  wire [2:0]            iss_phys,
    input  wire [2:0]            iss_grp,
    input  wire                  out_on,
    input  wire [2:0]            out_phys,
    input  wire [2:0]            out_grp,
    output wire [32*C_LANES-1:0] rd0,
    output wire [32*C_LANES-1:0] rd1,
    output wire [32*C_LANES-1:0] rdo
);

    localparam integer L     = C_LANES;
    localparam integer G     = (C_LANES >= 1 && C_LANES <= 6) ? 6 / C_LANES : 1;
    localparam integer GW    = (G > 1) ? $clog2(G) : 1;
    localparam integer LW    = (L > 1) ? $clog2(L) : 1;
    localparam integer AW    = 3 + GW;                  // {row, group}
    localparam integer DEPTH = 1 << AW;

    // column j -> its group and its lane (3 bits per column)
    localparam [17:0] GRP_TAB  = (C_LANES == 1) ? {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0} :
                                 (C_LANES == 2) ? {3'd2, 3'd2, 3'd1, 3'd1, 3'd0, 3'd0} :
                                 (C_LANES == 3) ? {3'd1, 3'd1, 3'd1, 3'd0, 3'd0, 3'd0} :
                                                  18'd0;
    localparam [17:0] LANE_TAB = (C_LANES == 1) ? 18'd0 :
                                 (C_LANES == 2) ? {3'd1, 3'd0, 3'd1, 3'd0, 3'd1, 3'd0} :
                                 (C_LANES == 3) ? {3'd2, 3'd1, 3'd0, 3'd2, 3'd1, 3'd0} :
                                                  {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0};

    function [GW-1:0] grp_of(input [2:0] col);
        grp_of = GRP_TAB[3*col +: GW];
    endfunction

    function [LW-1:0] lane_of(input [2:0] col);
        lane_of = LANE_TAB[3*col +: LW];
    endfunction

    wire [AW-1:0] wb_addr  = {wb_phys, wb_grp[GW-1:0]};
    wire [AW-1:0] in_addr  = {in_row, grp_of(in_col)};
    wire [AW-1:0] iss_addr = {iss_phys, iss_grp[GW-1:0]};
    wire [AW-1:0] out_addr = {out_phys, out_grp[GW-1:0]};
    wire [L-1:0]  in_we;

    localparam integer FB2 = (C_FRAME_BUFFERS == 2) ? 1 : 0;
    localparam [2:0] STEP_5 = 3'd5;

    // step c writes memory !c[0]; memory 0 also takes the input; with two buffers the
    // last step writes the output memory
    wire            wb_out   = (FB2 != 0) && wb_valid && wb_step == STEP_5;
    wire            wb_m0    = wb_valid && wb_step[0] && !wb_out;
    wire [L-1:0]    m0_we    = wb_m0 ? {L{1'b1}} : in_we;
    wire [AW-1:0]   m0_waddr = wb_m0 ? wb_addr : in_addr;
    wire [32*L-1:0] m0_wdata = wb_m0 ? wb_data : {L{in_data}};
    wire [AW-1:0]   m0_raddr = (out_on && FB2 == 0) ? out_addr : iss_addr;
    wire            m1_we    = wb_valid && !wb_step[0];

    genvar gk;
    generate
        for (gk = 0; gk < L; gk = gk + 1) begin : g_bank
            assign in_we[gk] = in_word && lane_of(in_col) == gk;

            ram_sdp #(.C_WIDTH(32), .C_DEPTH(DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) u_mem0 (
                .clk(clk),
                .wr_en(m0_we[gk]), .wr_addr(m0_waddr), .wr_data(m0_wdata[32*gk +: 32]),
                .rd_en(1'b1), .rd_addr(m0_raddr), .rd_data(rd0[32*gk +: 32]));
            ram_sdp #(.C_WIDTH(32), .C_DEPTH(DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) u_mem1 (
                .clk(clk),
                .wr_en(m1_we), .wr_addr(wb_addr), .wr_data(wb_data[32*gk +: 32]),
                .rd_en(1'b1), .rd_addr(iss_addr), .rd_data(rd1[32*gk +: 32]));
        end
        if (FB2 != 0) begin : g_out
            for (gk = 0; gk < L; gk = gk + 1) begin : g_bank
                ram_sdp #(.C_WIDTH(32), .C_DEPTH(DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) u_memo (
                    .clk(clk),
                    .wr_en(wb_out), .wr_addr(wb_addr), .wr_data(wb_data[32*gk +: 32]),
                    .rd_en(1'b1), .rd_addr(out_addr), .rd_data(rdo[32*gk +: 32]));
            end
        end else begin : g_no_out
            assign rdo = rd0;
        end
    endgenerate

    wire unused = ^{wb_grp, iss_grp, out_grp, wb_step[2:1], out_on};

endmodule

`resetall
