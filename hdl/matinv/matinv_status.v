// matinv6x6 status: the frame's sticky flags and the status word that ends every output
// frame (docs/design.md §4.1: singular, invalid, overflow, discarded partial frames).
// singular: a +-0 pivot went to the divider; invalid: a NaN in the input or an invalid
// operation (the units' invalid flag); overflow: an operation on finite operands rounded
// to +-Inf (the units' overflow flag; 1/0 is a zero pivot, not an overflow).
//
// Interface: the flags of every result as it leaves its unit (multipliers: mo_*, adders:
// wb_*, divider: res_*), zero_pivot, the input words (in_*), and kill: a frame start
// clears the flags (its own first word may already be a NaN or a zero pivot). status is
// the status word, with discards (matinv_frame_rx) in its count field. The units' flags
// reach the sticky bits a clock late (registered OR); a frame start's clock has no
// results (every valid is 0 then), and the status word leaves long after the last.
//
// Parameters: C_LANES (1, 2, 3, 6).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_status #(
    // multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_LANES = 1
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 kill,

    // what raises the flags
    input  wire                 in_word,
    input  wire [31:0]          in_data,
    input  wire                 zero_pivot,
    input  wire                 res_valid,     // divider
    input  wire [4:0]           res_flags,
    input  wire                 mo_valid,      // multipliers (a score on lane 0 only)
    input  wire                 mo_score,
    input  wire [5*C_LANES-1:0] mul_flags,
    input  wire                 wb_valid,      // adders
    input  wire [5*C_LANES-1:0] add_flags,

    // the status word
    input  wire [7:0]           discards,
    output wire [31:0]          status
);

    localparam integer L = C_LANES;

    // hdl/fp flags {invalid, divide-by-zero, overflow, underflow, inexact}: bit offsets
    localparam integer FL_INVALID  = 4;
    localparam integer FL_OVERFLOW = 2;
    localparam integer FLW         = 5;

    // status word: bit offsets
    localparam integer ST_SINGULAR = 0;
    localparam integer ST_INVALID  = 1;
    localparam integer ST_OVERFLOW = 2;
    localparam integer ST_DISCARDS = 8;       // 8 bits

    function is_nan(input [30:0] mag);
        is_nan = (mag[30:23] == 8'hFF) && (mag[22:0] != 23'd0);
    endfunction

    reg op_inv;                   // an operation raised invalid / overflow this clock
    reg op_ovf;
    reg op_inv_q;                 // ... registered: the OR over all units is one stage
    reg op_ovf_q;

    always @* begin : gather
        integer f;
        op_inv = res_valid && res_flags[FL_INVALID];
        op_ovf = res_valid && res_flags[FL_OVERFLOW];
        for (f = 0; f < L; f = f + 1) begin
            if (mo_valid && (!mo_score || f == 0)) begin
                op_inv = op_inv || mul_flags[FLW*f + FL_INVALID];
                op_ovf = op_ovf || mul_flags[FLW*f + FL_OVERFLOW];
            end
            if (wb_valid) begin
                op_inv = op_inv || add_flags[FLW*f + FL_INVALID];
                op_ovf = op_ovf || add_flags[FLW*f + FL_OVERFLOW];
            end
        end
    end

    wire in_nan = in_word && is_nan(in_data[30:0]);

    reg sing_q, sing_d;
    reg inv_q, inv_d;
    reg ovf_q, ovf_d;

    always @* begin
        if (kill) begin
            sing_d = zero_pivot;        // the new frame's first word (no pivoting)
            inv_d  = in_nan;
            ovf_d  = 1'b0;
        end else begin
            sing_d = sing_q || zero_pivot;
            inv_d  = inv_q || in_nan || op_inv_q;
            ovf_d  = ovf_q || op_ovf_q;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            op_inv_q <= 1'b0;
            op_ovf_q <= 1'b0;
            sing_q   <= 1'b0;
            inv_q    <= 1'b0;
            ovf_q    <= 1'b0;
        end else begin
            op_inv_q <= op_inv;
            op_ovf_q <= op_ovf;
            sing_q   <= sing_d;
            inv_q    <= inv_d;
            ovf_q    <= ovf_d;
        end
    end

    reg [31:0] status_w;

    always @* begin
        status_w                    = 32'd0;
        status_w[ST_SINGULAR]       = sing_q;
        status_w[ST_INVALID]        = inv_q;
        status_w[ST_OVERFLOW]       = ovf_q;
        status_w[ST_DISCARDS +: 8]  = discards;
    end

    assign status = status_w;

    wire unused = ^{res_flags, mul_flags, add_flags, in_data[31]};

endmodule

`resetall
