// matinv6x6 status: the frame's sticky flags and the status word that ends every output
// frame (docs/design.md §4.1: singular, invalid, overflow, discarded partial frames).
// singular: a +-0 pivot went to the divider; invalid: a NaN in the input or an invalid
// operation (the units' invalid flag); overflow: an operation on finite operands rounded
// to +-Inf (the units' overflow flag; 1/0 is a zero pivot, not an overflow).
//
// Interface: the flags of every result as it leaves its unit (multipliers: mo_*, adders:
// wb_*, divider: res_*), zero_pivot, the input words (in_*), and kill: a frame start
// clears the flags (its own first word may already be a NaN or a zero pivot). status is
// the status word, with discards in its count field. The units' flags reach the sticky
// bits a clock late (registered OR); a frame start's clock has no results (every valid
// is 0 then), and the status word leaves long after the last.
// With two frame buffers a frame may start while the transmitter's frame (tx_owns: it
// is the one computed so far) still has results in flight: at that start its flags
// move to a second set, which the multipliers' and adders' flags join while tail (its
// results in flight, the new frame issues nothing meanwhile); the divider, the input
// and the zero pivots belong to the new frame. status is the moved set until
// status_sent.
//
// Parameters: C_LANES (1, 2, 3, 6), C_FRAME_BUFFERS (1, 2).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_status #(
    // multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_LANES         = 1,
    // frame buffers (matinv6x6's C_FRAME_BUFFERS): 2 keeps a second set of flags
    parameter integer C_FRAME_BUFFERS = 1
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
    input  wire                 tx_owns,
    input  wire                 tail,
    input  wire                 status_sent,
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

    localparam integer FB2 = (C_FRAME_BUFFERS == 2) ? 1 : 0;

    reg op_inv;                   // an operation raised invalid / overflow this clock
    reg op_ovf;
    reg op_inv_q;                 // ... registered: the OR over all units is one stage
    reg op_ovf_q;
    reg opm_inv;                  // two buffers: the multiplies' and adds' alone
    reg opm_ovf;
    reg opm_inv_q;
    reg opm_ovf_q;
    reg opd_inv_q;                // ... and the divider's alone
    reg opd_ovf_q;

    always @* begin : gather
        integer f;
        opm_inv = 1'b0;
        opm_ovf = 1'b0;
        for (f = 0; f < L; f = f + 1) begin
            if (mo_valid && (!mo_score || f == 0)) begin
                opm_inv = opm_inv || mul_flags[FLW*f + FL_INVALID];
                opm_ovf = opm_ovf || mul_flags[FLW*f + FL_OVERFLOW];
            end
            if (wb_valid) begin
                opm_inv = opm_inv || add_flags[FLW*f + FL_INVALID];
                opm_ovf = opm_ovf || add_flags[FLW*f + FL_OVERFLOW];
            end
        end
        op_inv = (res_valid && res_flags[FL_INVALID]) || opm_inv;
        op_ovf = (res_valid && res_flags[FL_OVERFLOW]) || opm_ovf;
    end

    wire in_nan = in_word && is_nan(in_data[30:0]);

    // two buffers: the moved set and where the multiply / add flags go
    reg  tail_q;                  // tail a clock ago: the flags registered now are its
    reg  moved_q, moved_d;
    reg  msing_q, msing_d;
    reg  minv_q, minv_d;
    reg  movf_q, movf_d;
    wire move   = (FB2 != 0) && kill && tx_owns && !status_sent;
    wire moved  = (FB2 != 0) && moved_q;
    wire to_old = moved && tail_q;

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
            inv_d  = inv_q || in_nan || (to_old ? opd_inv_q : op_inv_q);
            ovf_d  = ovf_q || (to_old ? opd_ovf_q : op_ovf_q);
        end
        moved_d = moved_q;
        msing_d = msing_q;
        minv_d  = minv_q;
        movf_d  = movf_q;
        if (move) begin
            moved_d = 1'b1;
            msing_d = sing_q;
            minv_d  = inv_q || op_inv_q;
            movf_d  = ovf_q || op_ovf_q;
        end else if (to_old) begin
            minv_d  = minv_q || opm_inv_q;
            movf_d  = movf_q || opm_ovf_q;
        end
        if (status_sent) begin
            moved_d = 1'b0;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            op_inv_q  <= 1'b0;
            op_ovf_q  <= 1'b0;
            opm_inv_q <= 1'b0;
            opm_ovf_q <= 1'b0;
            opd_inv_q <= 1'b0;
            opd_ovf_q <= 1'b0;
            sing_q    <= 1'b0;
            inv_q     <= 1'b0;
            ovf_q     <= 1'b0;
            tail_q    <= 1'b0;
            moved_q   <= 1'b0;
        end else begin
            op_inv_q  <= op_inv;
            op_ovf_q  <= op_ovf;
            opm_inv_q <= opm_inv;
            opm_ovf_q <= opm_ovf;
            opd_inv_q <= res_valid && res_flags[FL_INVALID];
            opd_ovf_q <= res_valid && res_flags[FL_OVERFLOW];
            sing_q    <= sing_d;
            inv_q     <= inv_d;
            ovf_q     <= ovf_d;
            tail_q    <= tail;
            moved_q   <= moved_d;
        end
        msing_q <= msing_d;
        minv_q  <= minv_d;
        movf_q  <= movf_d;
    end

    reg [31:0] status_w;

    always @* begin
        status_w                    = 32'd0;
        status_w[ST_SINGULAR]       = moved ? msing_q : sing_q;
        status_w[ST_INVALID]        = moved ? minv_q : inv_q;
        status_w[ST_OVERFLOW]       = moved ? movf_q : ovf_q;
        status_w[ST_DISCARDS +: 8]  = discards;
    end

    assign status = status_w;

    wire unused = ^{res_flags, mul_flags, add_flags, in_data[31]};

endmodule

`resetall
