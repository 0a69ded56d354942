// Formal properties of hdl/common/ram_sdp.v, read by Yosys' slang frontend.
//
// Every input is free in every clock. One tracked address f_addr (any constant: a
// register that holds its unconstrained initial value) and the last word written there.
// Properties:
//   - a read of f_addr returns the word last written there, and a read at the edge of a
//     write to the same address returns the old word (read-first);
//   - rd_data holds while rd_en is 0.

`default_nettype none

module ram_sdp_formal #(
    parameter integer C_WIDTH     = 8,
    parameter integer C_DEPTH     = 4,
    parameter integer C_MEM_STYLE = 0
) (
    input wire                       clk,
    input wire                       wr_en,
    input wire [$clog2(C_DEPTH)-1:0] wr_addr,
    input wire [C_WIDTH-1:0]         wr_data,
    input wire                       rd_en,
    input wire [$clog2(C_DEPTH)-1:0] rd_addr
);

    localparam integer AW = $clog2(C_DEPTH);

    wire [C_WIDTH-1:0] rd_data;

    ram_sdp #(.C_WIDTH(C_WIDTH), .C_DEPTH(C_DEPTH), .C_MEM_STYLE(C_MEM_STYLE)) dut (
        .clk(clk),
        .wr_en(wr_en), .wr_addr(wr_addr), .wr_data(wr_data),
        .rd_en(rd_en), .rd_addr(rd_addr), .rd_data(rd_data));

    reg [AW-1:0]      f_addr;                 // any constant
    reg               f_known = 1'b0;         // f_addr has been written
    reg [C_WIDTH-1:0] f_data = {C_WIDTH{1'b0}};
    reg               f_chk = 1'b0;           // rd_data must be f_exp
    reg [C_WIDTH-1:0] f_exp = {C_WIDTH{1'b0}};
    reg               f_hold = 1'b0;          // no read last edge: rd_data unchanged
    reg [C_WIDTH-1:0] f_last = {C_WIDTH{1'b0}};
    reg               f_rfw = 1'b0;           // a read-during-write of f_addr: cover

    always @(posedge clk) begin
        f_addr <= f_addr;
        if (wr_en && wr_addr == f_addr) begin
            f_known <= 1'b1;
            f_data  <= wr_data;
        end
        f_chk  <= rd_en && rd_addr == f_addr && f_known;
        f_exp  <= f_data;
        f_rfw  <= rd_en && rd_addr == f_addr && f_known && wr_en && wr_addr == f_addr &&
                  wr_data != f_data;
        f_hold <= !rd_en;
        f_last <= rd_data;
    end

    always @(*) begin
        if (f_chk) assert (rd_data == f_exp);
        if (f_hold) assert (rd_data == f_last);
        // internal: the tracked word is in the array
        if (f_known) assert (dut.mem[f_addr] == f_data);
    end

    always @(posedge clk) begin
        cover (f_chk);
        cover (f_rfw);                        // the old word read while a new one lands
    end

endmodule
