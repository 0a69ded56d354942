// Sample reader of dwt_db5_pipeline: the read port of the core's RAM. It streams the
// words of one pass: analysis of level j, the level-(j-1) approximation x_ext[m] for
// m = -8 .. 2 L_j - 1, folded half-sample symmetrically (pywt mode 'symmetric'), into
// the feed's queue; synthesis of level j, cA_j[i] and cD_j[i] alternately (cD marked
// for thresholding); the coefficient dump, the regions cA_J, cD_J, ..., cD_1, to the
// output FIFO; and, between passes, the serial median's reads of cD_j[idx]. The
// analysis of level 1 reads the window from the input buffer (rd_win) while the frame
// is still arriving: a read of sample i waits until smp_cnt > i (or smp_all).
//
// Interface: pass starts with their level (start_lvl; the dump uses levels); the
// samples in the input buffer (smp_cnt, smp_all); q_room:
// the feed's queue can take the word read now; the RAM address (the RAM reads at every
// enabled edge; a word leaves its output register two enabled edges after its
// address); q_inflight: a word for the queue is between the two; w_*: what the RAM's
// output register holds (a word for the queue, to be thresholded or not, for the dump,
// for the median); idle. Parameters: the RAM map (dwt_db5_pipeline.v) as tables of 8
// entries indexed by level: C_LENS (L_j), C_DBASES (cD_j), C_ABASES (the approximation
// of level j, j = 0: the window). Every register advances only when adv = 1.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module dwt_reader #(
    // RAM address width
    parameter integer          C_RA     = 8,
    // median index width
    parameter integer          C_MW     = 6,
    // RAM map: per level j = 0..7, C_RA bits each (0 beyond C_MAX_LEVELS); the defaults
    // are the map of N = 75, J <= 5
    parameter [8*C_RA-1:0]     C_LENS   = {16'd0, 8'd11, 8'd13, 8'd17, 8'd25, 8'd42, 8'd75},
    parameter [8*C_RA-1:0]     C_DBASES = {16'd0, 8'd172, 8'd159, 8'd142, 8'd117, 8'd75, 8'd0},
    parameter [8*C_RA-1:0]     C_ABASES = {16'd0, 8'd183, 8'd0, 8'd183, 8'd0, 8'd183, 8'd0}
) (
    input  wire            clk,
    input  wire            rst,
    input  wire            adv,

    // pass starts
    input  wire            ana_start,
    input  wire            syn_start,
    input  wire            dump_start,
    input  wire            med_start,
    input  wire [2:0]      start_lvl,   // level of the analysis / synthesis being started
    input  wire [2:0]      lvl,         // level of the median
    input  wire [2:0]      levels,      // levels of the frame (the dump)

    // the window in the input buffer: samples written so far, or all there will be
    input  wire [C_RA-1:0] smp_cnt,
    input  wire            smp_all,

    // flow
    input  wire            q_room,
    input  wire            med_rd_req,
    input  wire [C_MW-1:0] med_rd_idx,

    // RAM read port and what its output register holds
    output reg  [C_RA-1:0] rd_addr,
    output wire            rd_win,      // the read is of the window (the input buffer)
    output wire            q_inflight,  // a word for the queue is in the RAM
    output wire            w_queue,     // a word for the feed's queue ...
    output wire            w_thr,       // ... to be thresholded (cD of a synthesis)
    output wire            w_dump,      // a word for the output FIFO
    output wire            w_med,       // a value for the serial median
    output wire            idle
);

    // ---------------------------------------------------------------- parameters
    localparam integer IW = C_RA;        // lengths and indices
    localparam integer NW = IW + 2;      // counters (up to 2 L + 8, and -8)
    localparam [NW-1:0] EIGHT = 8;
    localparam [C_RA-1:0] SEVEN = 7;

    localparam [1:0] R_NONE = 2'd0, R_ANA = 2'd1, R_SYN = 2'd2, R_DUMP = 2'd3;
    localparam [1:0] RK_QUEUE = 2'd0, RK_QTHR = 2'd1, RK_DUMP = 2'd2, RK_MED = 2'd3;

    initial begin
        if (C_MW > C_RA) begin
            $display("dwt_reader: C_MW = %0d, must be <= C_RA = %0d", C_MW, C_RA);
            $finish;
        end
    end

    // per-level tables of the pass set-up, formed at elaboration (so no adder follows
    // the level, which the frame machine decides in the same cycle): entry j of the
    // analysis of level j (2 L_j + 8 reads, the length and base of level j - 1) and of
    // the synthesis of level j (2 ceil(L_(j-1) / 2) + 8 reads)
    function [8*NW-1:0] tab_left(input [8*IW-1:0] lens, input integer syn);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                if (syn != 0) begin
                    tab_left[k*NW +: NW] = {1'b0, (lens[((k+7)%8)*IW +: IW] + 1'b1) >> 1, 1'b0} +
                                           EIGHT;
                end else begin
                    tab_left[k*NW +: NW] = {1'b0, lens[k*IW +: IW], 1'b0} + EIGHT;
                end
            end
        end
    endfunction

    function [8*C_RA-1:0] tab_prev(input [8*C_RA-1:0] t);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                tab_prev[k*C_RA +: C_RA] = t[((k+7)%8)*C_RA +: C_RA];
            end
        end
    endfunction

    localparam [8*NW-1:0]   LEFT_ANA = tab_left(C_LENS, 0);
    localparam [8*NW-1:0]   LEFT_SYN = tab_left(C_LENS, 1);
    // analysis of level j: the first address (x_ext[-8] = x[7]) and L_(j-1) - 1
    function [8*C_RA-1:0] tab_plus(input [8*C_RA-1:0] t, input [C_RA-1:0] add);
        integer k;
        begin
            for (k = 0; k < 8; k = k + 1) begin
                tab_plus[k*C_RA +: C_RA] = t[k*C_RA +: C_RA] + add;
            end
        end
    endfunction

    localparam [8*IW-1:0]   LAST_M1  = tab_plus(tab_prev(C_LENS), {C_RA{1'b1}});
    localparam [8*C_RA-1:0] AFIRST   = tab_plus(tab_prev(C_ABASES), SEVEN);

    function [IW-1:0] len_of(input [2:0] j);
        len_of = C_LENS[j*IW +: IW];
    endfunction

    function [C_RA-1:0] dbase_of(input [2:0] j);
        dbase_of = C_DBASES[j*C_RA +: C_RA];
    endfunction

    function [C_RA-1:0] abase_of(input [2:0] j);
        abase_of = C_ABASES[j*C_RA +: C_RA];
    endfunction

    // ---------------------------------------------------------------- registers
    reg  [1:0]      mode_q, mode_d;
    reg             win_q, win_d;       // the analysis of level 1: reads the window
    reg  [NW-1:0]   left_q, left_d;     // reads still to issue in this region
    reg  [NW-1:0]   m_q, m_d;           // position (signed in the analysis)
    reg             sel_q, sel_d;       // synthesis: the next read is cD
    reg  [C_RA-1:0] ra_q, ra_d;         // address of the next read (cA in a synthesis)
    reg  [C_RA-1:0] rad_q, rad_d;       // synthesis: address of the next cD read
    reg             up_q, up_d;         // analysis: the fold goes up
    reg  [C_RA-1:0] based_q, based_d;   // cD base (median)
    reg  [IW-1:0]   last_q, last_d;     // analysis: L_(j-1) - 1, the last index
    reg  [2:0]      dlvl_q, dlvl_d;     // dump: level of the region
    reg             dca_q, dca_d;       // dump: the region is cA_J
    reg             rv_q;               // the RAM holds a word read for ...
    reg  [1:0]      rk_q;               // ... this kind
    reg             rv2_q;              // the RAM's output register holds a word ...
    reg  [1:0]      rk2_q;              // ... of this kind
    reg             issue;
    reg  [1:0]      kind;

    // ---------------------------------------------------------------- symmetric extension
    // x_ext[m] = x[-1-m] (m < 0), x[m], x[2L-1-m] (m >= L), L = L_(j-1) >= 9 (so one
    // fold at each end): from m = -8 the address goes down to x[0], stays (m = -1 to 0),
    // goes up to x[L-1], stays (m = L-1 to L) and goes down; kept in ra_q, so no adder
    // is in front of the RAM
    wire fold_lo = (m_q == {NW{1'b1}});                        // m = -1
    wire fold_hi = (m_q == {{(NW-IW){1'b0}}, last_q});         // m = L - 1

    // ---------------------------------------------------------------- next state

    always @* begin
        mode_d  = mode_q;
        win_d   = win_q;
        left_d  = left_q;
        m_d     = m_q;
        sel_d   = sel_q;
        ra_d    = ra_q;
        rad_d   = rad_q;
        up_d    = up_q;
        based_d = based_q;
        last_d  = last_q;
        dlvl_d  = dlvl_q;
        dca_d   = dca_q;
        issue   = 1'b0;
        rd_addr = ra_q;
        kind    = RK_QUEUE;
        case (mode_q)
            R_ANA: begin
                // a sample is read only after it was written (at an earlier edge)
                issue = q_room && (!win_q || smp_all || ra_q < smp_cnt);
            end
            R_SYN: begin
                issue   = q_room;
                rd_addr = sel_q ? rad_q : ra_q;
                kind    = sel_q ? RK_QTHR : RK_QUEUE;
            end
            R_DUMP: begin
                issue = 1'b1;
                kind  = RK_DUMP;
            end
            default: begin
                issue   = med_rd_req;
                rd_addr = based_q + {{(C_RA-C_MW){1'b0}}, med_rd_idx};
                kind    = RK_MED;
            end
        endcase
        if (issue && mode_q != R_NONE) begin
            left_d = left_q - 1'b1;
            m_d    = m_q + 1'b1;
            if (mode_q == R_SYN) begin
                sel_d = !sel_q;
                if (sel_q) begin
                    rad_d = rad_q + 1'b1;
                end else begin
                    ra_d = ra_q + 1'b1;
                end
            end else if (mode_q == R_ANA) begin
                if (fold_lo) begin
                    up_d = 1'b1;
                end else if (fold_hi) begin
                    up_d = 1'b0;
                end else if (up_q) begin
                    ra_d = ra_q + 1'b1;
                end else begin
                    ra_d = ra_q - 1'b1;
                end
            end else begin
                ra_d = ra_q + 1'b1;
            end
            if (left_q == {{(NW-1){1'b0}}, 1'b1}) begin
                mode_d = R_NONE;
                if (mode_q == R_DUMP) begin
                    // next region: cA_J -> cD_J -> cD_(J-1) -> ... -> cD_1
                    if (dca_q) begin
                        mode_d = R_DUMP;
                        dca_d  = 1'b0;
                        ra_d   = dbase_of(dlvl_q);
                        left_d = {2'b00, len_of(dlvl_q)};
                    end else if (dlvl_q != 3'd1) begin
                        mode_d = R_DUMP;
                        dlvl_d = dlvl_q - 1'b1;
                        ra_d   = dbase_of(dlvl_q - 1'b1);
                        left_d = {2'b00, len_of(dlvl_q - 1'b1)};
                    end
                end
            end
        end
        // pass set-up (the frame machine starts one pass at a time)
        if (ana_start) begin
            // level start_lvl from the approximation of level start_lvl - 1
            mode_d = R_ANA;
            win_d  = (start_lvl == 3'd1);
            left_d = LEFT_ANA[start_lvl*NW +: NW];
            m_d    = -{{(NW-4){1'b0}}, 4'd8};
            ra_d   = AFIRST[start_lvl*C_RA +: C_RA];
            up_d   = 1'b0;
            last_d = LAST_M1[start_lvl*IW +: IW];
        end
        if (syn_start) begin
            // (ceil(L_(j-1) / 2) + 4) pairs cA_j[i], cD_j[i]
            mode_d  = R_SYN;
            left_d  = LEFT_SYN[start_lvl*NW +: NW];
            sel_d   = 1'b0;
            ra_d    = abase_of(start_lvl);
            rad_d   = dbase_of(start_lvl);
        end
        if (dump_start) begin
            mode_d = R_DUMP;
            left_d = {2'b00, len_of(levels)};
            ra_d   = abase_of(levels);
            dlvl_d = levels;
            dca_d  = 1'b1;
        end
        if (med_start) begin
            based_d = dbase_of(lvl);
        end
    end

    always @(posedge clk) begin
        if (adv) begin
            left_q  <= left_d;
            m_q     <= m_d;
            sel_q   <= sel_d;
            ra_q    <= ra_d;
            rad_q   <= rad_d;
            up_q    <= up_d;
            based_q <= based_d;
            last_q  <= last_d;
            dlvl_q  <= dlvl_d;
            dca_q   <= dca_d;
            rk_q    <= kind;
            rk2_q   <= rk_q;
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            mode_q      <= R_NONE;
            win_q       <= 1'b0;
            rv_q        <= 1'b0;
            rv2_q       <= 1'b0;
        end else if (adv) begin
            mode_q      <= mode_d;
            win_q       <= win_d;
            rv_q        <= issue;
            rv2_q       <= rv_q;
        end
    end

    assign rd_win     = win_q && (mode_q == R_ANA);
    assign q_inflight = rv_q && (rk_q == RK_QUEUE || rk_q == RK_QTHR);
    assign w_queue    = rv2_q && (rk2_q == RK_QUEUE || rk2_q == RK_QTHR);
    assign w_thr      = (rk2_q == RK_QTHR);
    assign w_dump     = rv2_q && (rk2_q == RK_DUMP);
    assign w_med      = rv2_q && (rk2_q == RK_MED);
    assign idle       = (mode_q == R_NONE) && !rv_q && !rv2_q;

endmodule

`resetall
