// matinv6x6 pivot selection (docs/design.md §4.1). C_PIVOT = 0: the pivot of step c is
// m[c][c] as it is written (the first input word for step 0, the write-back of step c-1
// after). C_PIVOT = 1: scaled partial pivoting. During input, s_r = max_j |A[r][j]| per
// row, and q_r = 1/s_r is requested from the divider; before step c every position
// p >= c is scored |m[p][c]| * q_p (on lane 0) as soon as its row is written by step c-1
// (step 0: as soon as q_p is in), and in the clock after the last score comes out the
// best position is swapped with c in the row-pointer table (ptr) and the column map (colmap). Rows are
// never moved: ptr maps positions to stored rows, colmap output columns to stored ones.
//
// Interface: input words (in_*), the write-back (wb_*: column c+1 of every row is caught
// as a candidate), the scoreboard (rows), products leaving lane 0's multiplier (mo_*),
// the divider's q traffic (q_*), and ro_active: scores issue between row ops only. Out:
// ptr and colmap (3 bits per entry; the identity without pivoting), the scores issued
// (score_*), the q requests (q_want, q_row, q_x) and the pivots (pv_set_*; without
// pivoting and with 2+ lanes from registers, a clock after the word that makes them).
//
// Parameters: C_PIVOT (0 or 1), C_LANES (1, 2, 3, 6: to find column c+1 in a group).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_pivot #(
    // 0: the diagonal as it comes, 1: scaled partial pivoting
    parameter integer C_PIVOT = 1,
    // multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_LANES = 1
) (
    input  wire                  clk,
    input  wire                  rst,
    input  wire                  kill,

    // input words
    input  wire                  in_word,
    input  wire [2:0]            in_row,
    input  wire [2:0]            in_col,
    input  wire [31:0]           in_data,

    // write-back
    input  wire                  wb_valid,
    input  wire [2:0]            wb_phys,
    input  wire [2:0]            wb_grp,
    input  wire [2:0]            wb_step,
    input  wire [32*C_LANES-1:0] wb_data,

    // scoreboard, sequencer
    input  wire [17:0]           rows,
    input  wire                  ro_active,

    // scores: issued, and leaving lane 0's multiplier
    output wire                  score_issue,
    output wire [2:0]            score_pos,
    output wire [2:0]            score_step,
    output wire [31:0]           score_a,
    output wire [31:0]           score_b,
    input  wire                  mo_valid,
    input  wire                  mo_score,
    input  wire [2:0]            mo_pos,
    input  wire [31:0]           mo_res,

    // divider: q requests and results, pivots
    output wire                  q_want,
    output wire [2:0]            q_row,
    output wire [31:0]           q_x,
    input  wire                  q_taken,
    input  wire                  q_valid,
    input  wire [2:0]            q_res_row,
    input  wire [31:0]           div_res,
    output wire                  pv_set,
    output wire [2:0]            pv_set_step,
    output wire [31:0]           pv_set_val,

    // row pointers and column map
    output wire [17:0]           ptr,
    output wire [17:0]           colmap
);

    localparam integer L  = C_LANES;
    localparam integer G  = (C_LANES >= 1 && C_LANES <= 6) ? 6 / C_LANES : 1;
    localparam integer GW = (G > 1) ? $clog2(G) : 1;
    localparam integer LW = (L > 1) ? $clog2(L) : 1;
    localparam [2:0]  IDX_LAST = 3'd5;
    localparam [2:0]  ROW_EMPTY = 3'd0;
    localparam [17:0] IDENTITY = {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0};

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

    function [31:0] lane32(input [32*L-1:0] bus, input [LW-1:0] lane);
        integer i;
        begin
            lane32 = bus[31:0];
            for (i = 1; i < L; i = i + 1) begin
                if (lane == i[LW-1:0]) lane32 = bus[32*i +: 32];
            end
        end
    endfunction

    // field `idx` of six 3-bit fields, as a case mux
    function [2:0] sel3(input [17:0] vec, input [2:0] idx);
        case (idx)
            3'd0:    sel3 = vec[2:0];
            3'd1:    sel3 = vec[5:3];
            3'd2:    sel3 = vec[8:6];
            3'd3:    sel3 = vec[11:9];
            3'd4:    sel3 = vec[14:12];
            default: sel3 = vec[17:15];
        endcase
    endfunction

    function is_nan(input [30:0] mag);
        is_nan = (mag[30:23] == 8'hFF) && (mag[22:0] != 23'd0);
    endfunction

    // column c+1 of a row as step c writes it: the next step's candidates
    wire [2:0]  wb_next     = wb_step + 3'd1;
    wire        wb_colv     = wb_valid && wb_step != IDX_LAST &&
                              wb_grp[GW-1:0] == grp_of(wb_next);
    wire [31:0] wb_colv_val = lane32(wb_data, lane_of(wb_next));

    generate
        if (C_PIVOT != 0) begin : g_pivot
            // ---- small LUT RAMs, one write and one read port each:
            // colv: column c of each physical row for step c (the pivot candidates),
            //   written by the input (column 0) or by the write-back of step c-1, which
            //   never overlap here (step 0 waits for all q_r); read by the scores, and at
            //   the swap for the pivot value
            // s:    s_r = max_j |A[r][j]| per input row; q: q_r = 1/s_r
            (* ram_style = "distributed" *)
            reg  [31:0] colv_mem [0:7];
            (* ram_style = "distributed" *)
            reg  [30:0] s_mem [0:7];
            (* ram_style = "distributed" *)
            reg  [31:0] q_mem [0:7];
            wire [2:0]  colv_raddr;
            wire [31:0] colv_rd = colv_mem[colv_raddr];

            reg  [17:0] ptr_q, ptr_d;         // row pointers, column map
            reg  [17:0] colmap_q, colmap_d;
            reg  [30:0] smax_q, smax_d;       // max |A[r][j]| of the row so far
            wire [30:0] in_mag = in_data[30:0];
            wire [30:0] smax_n = (in_col == 3'd0 || in_mag > smax_q) ? in_mag : smax_q;

            always @(posedge clk) begin
                if (wb_colv) begin
                    colv_mem[wb_phys] <= wb_colv_val;
                end else if (in_word && in_col == 3'd0) begin
                    colv_mem[in_row] <= in_data;
                end
                if (in_word && in_col == IDX_LAST) begin
                    s_mem[in_row] <= smax_n;
                end
                if (q_valid) begin
                    q_mem[q_res_row] <= div_res;
                end
            end

            // ---- row scales and their reciprocals
            // The request and its operand leave registers (they feed the divider's
            // input stage): q_want_q says row qi_q was loaded a clock ago, q_x_q is
            // s_mem[qi_q] read a clock ago (s_r is written with the row's last word,
            // before the row counts as loaded).
            reg  [2:0]  qi_q, qi_d;           // next row whose q_r is requested
            reg  [2:0]  q_cnt_q, q_cnt_d;     // q_r received (in row order)
            reg         q_want_q, q_want_d;
            reg  [30:0] q_x_q, q_x_d;
            wire [30:0] s_rd = s_mem[qi_d];

            assign q_want = q_want_q;
            assign q_x    = {1'b0, q_x_q};
            assign q_row  = qi_q;

            always @* begin
                smax_d   = in_word ? smax_n : smax_q;
                qi_d     = q_taken ? qi_q + 3'd1 : qi_q;
                q_cnt_d  = q_valid ? q_cnt_q + 3'd1 : q_cnt_q;
                q_want_d = (qi_d != 3'd6) && sel3(rows, qi_d) != ROW_EMPTY;
                q_x_d    = s_rd;
            end

            always @(posedge clk) begin
                if (rst || kill) begin
                    qi_q     <= 3'd0;
                    q_cnt_q  <= 3'd0;
                    q_want_q <= 1'b0;
                end else begin
                    qi_q     <= qi_d;
                    q_cnt_q  <= q_cnt_d;
                    q_want_q <= q_want_d;
                end
                smax_q <= smax_d;
                q_x_q  <= q_x_d;
            end

            // ---- pivot of step c: argmax over p >= c of |m[p][c]| * q_p
            // S_SWAP: the clock after the last score, when the best is known from
            // registers (the comparison and the swap are not one combinational path)
            localparam [1:0] S_ISSUE = 2'd0, S_COLLECT = 2'd1, S_SWAP = 2'd2, S_DONE = 2'd3;
            reg  [1:0]  st_q, st_d;
            reg  [2:0]  step_q, step_d;       // step whose pivot is searched
            reg  [2:0]  p_q, p_d;             // next position to score
            reg  [30:0] best_key_q, best_key_d;
            reg         best_nan_q, best_nan_d;
            reg  [2:0]  best_pos_q, best_pos_d;
            // the stored row of position p, registered: ptr_q[p_q] (the LUT RAM
            // reads and the scoreboard check start from a register)
            reg  [2:0]  p_phys_q, p_phys_d;

            wire [2:0]  p_phys  = p_phys_q;
            wire        p_ready = (step_q == 3'd0) ? (q_cnt_q > p_q)
                                                   : (sel3(rows, p_phys) == step_q + 3'd1);

            assign score_issue = (st_q == S_ISSUE) && !ro_active && p_ready;
            assign score_pos   = p_q;
            assign score_step  = step_q;
            assign score_a     = colv_rd & 32'h7FFF_FFFF;    // |m[p][c]|
            assign score_b     = q_mem[p_phys];

            // scores are never negative; a NaN score ranks lowest (0 * Inf, or a NaN
            // entry: never a useful pivot). The first score, or a strictly larger one,
            // replaces the best (ties keep the lower row).
            wire        mo_sc   = mo_valid && mo_score;
            wire        new_nan = is_nan(mo_res[30:0]);
            wire        better  = (mo_pos == step_q) ||
                                  (!new_nan && (best_nan_q || mo_res[30:0] > best_key_q));
            wire        last    = mo_sc && mo_pos == IDX_LAST;

            always @* begin
                st_d       = st_q;
                step_d     = step_q;
                p_d        = p_q;
                best_key_d = best_key_q;
                best_nan_d = best_nan_q;
                best_pos_d = best_pos_q;
                case (st_q)
                    S_ISSUE: begin
                        if (score_issue) begin
                            p_d = p_q + 3'd1;
                            if (p_q == IDX_LAST) begin
                                st_d = S_COLLECT;
                            end
                        end
                    end
                    S_COLLECT: begin
                        if (last) begin
                            st_d = S_SWAP;
                        end
                    end
                    S_SWAP: begin
                        step_d = step_q + 3'd1;
                        p_d    = step_q + 3'd1;
                        st_d   = (step_q == IDX_LAST) ? S_DONE : S_ISSUE;
                    end
                    default: ;
                endcase
                if (mo_sc && better) begin
                    best_key_d = mo_res[30:0];
                    best_nan_d = new_nan;
                    best_pos_d = mo_pos;
                end
            end

            always @(posedge clk) begin
                if (rst || kill) begin
                    st_q   <= S_ISSUE;
                    step_q <= 3'd0;
                    p_q    <= 3'd0;
                end else begin
                    st_q   <= st_d;
                    step_q <= step_d;
                    p_q    <= p_d;
                end
                best_key_q <= best_key_d;
                best_nan_q <= best_nan_d;
                best_pos_q <= best_pos_d;
            end

            // ---- row pointers and column map: swaps move no data
            wire        swap = (st_q == S_SWAP);              // exchange sw_c and sw_p
            wire [2:0]  sw_c = step_q;
            wire [2:0]  sw_p = best_pos_q;

            always @* begin : pointers
                integer i;
                ptr_d    = ptr_q;
                colmap_d = colmap_q;
                if (swap && sw_p != sw_c) begin
                    for (i = 0; i < 6; i = i + 1) begin
                        if (sw_c == i[2:0]) ptr_d[3*i +: 3] = sel3(ptr_q, sw_p);
                        if (sw_p == i[2:0]) ptr_d[3*i +: 3] = sel3(ptr_q, sw_c);
                        // NR's column interchange: output column j is stored column
                        // colmap[j]
                        if (colmap_q[3*i +: 3] == sw_c) begin
                            colmap_d[3*i +: 3] = sw_p;
                        end else if (colmap_q[3*i +: 3] == sw_p) begin
                            colmap_d[3*i +: 3] = sw_c;
                        end
                    end
                end
            end

            always @* begin
                p_phys_d = sel3(ptr_d, p_d);
            end

            always @(posedge clk) begin
                if (rst || kill) begin
                    ptr_q    <= IDENTITY;
                    colmap_q <= IDENTITY;
                    p_phys_q <= 3'd0;
                end else begin
                    ptr_q    <= ptr_d;
                    colmap_q <= colmap_d;
                    p_phys_q <= p_phys_d;
                end
            end

            assign ptr         = ptr_q;
            assign colmap      = colmap_q;
            assign pv_set      = swap;
            assign pv_set_step = step_q;
            // the swap clock (no score issued then) reads the new pivot
            assign colv_raddr  = (st_q == S_SWAP) ? sel3(ptr_q, best_pos_q) : p_phys;
            assign pv_set_val  = colv_rd;
        end else begin : g_no_pivot
            // step 0: the first input word; step c+1: m[c+1][c+1] written back by step c
            wire wb_pivot = wb_colv && wb_phys == wb_next;

            assign ptr         = IDENTITY;
            assign colmap      = IDENTITY;
            assign q_want      = 1'b0;
            assign q_x         = 32'd0;
            assign q_row       = 3'd0;
            assign score_issue = 1'b0;
            assign score_pos   = 3'd0;
            assign score_step  = 3'd0;
            assign score_a     = 32'd0;
            assign score_b     = 32'd0;
            wire        pv_now  = (in_word && in_row == 3'd0 && in_col == 3'd0) || wb_pivot;
            wire [2:0]  pv_step = wb_pivot ? wb_next : 3'd0;
            wire [31:0] pv_val  = wb_pivot ? wb_colv_val : in_data;

            if (C_LANES >= 2) begin : g_pv_reg
                // 2+ lanes (the divider takes a pivot in the clock it is offered): the
                // pivot leaves a register, so that the write-back's lane selection is
                // not in front of the divider's multiples; one made in the clock before
                // a frame start is the old frame's and is dropped
                reg        pv_q;
                reg [2:0]  pv_step_q;
                reg [31:0] pv_val_q;

                always @(posedge clk) begin
                    if (rst) begin
                        pv_q <= 1'b0;
                    end else begin
                        pv_q <= pv_now;
                    end
                    pv_step_q <= pv_step;
                    pv_val_q  <= pv_val;
                end

                assign pv_set      = pv_q && !kill;
                assign pv_set_step = pv_step_q;
                assign pv_set_val  = pv_val_q;
            end else begin : g_pv_now
                assign pv_set      = pv_now;
                assign pv_set_step = pv_step;
                assign pv_set_val  = pv_val;
            end

            wire unused = ^{clk, rst, kill, rows, ro_active, mo_valid, mo_score, mo_pos,
                            mo_res, q_taken, q_valid, q_res_row, div_res};
        end
    endgenerate

    wire unused_grp = ^{wb_grp, mo_res[31]};

endmodule

`resetall
