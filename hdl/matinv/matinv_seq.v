// matinv6x6 sequencer: the Gauss-Jordan schedule (docs/design.md §4.1). Issues the row
// operations in their fixed order, step c = scale of row c, then elim of rows c+1, c+2,
// ..., c-1 (mod 6), one group of C_LANES columns per clock, starting each row op at the
// group that holds column c. Keeps the row scoreboard: per physical row, the number of
// steps written back (+1), which every unit waits on.
//
// Interface: a row op starts (ro_start) when its row has been written back by the
// previous step, a scale when the step's reciprocal is ready (or, with C_BYPASS, will be
// by the clock that takes it), an elim when the scaled pivot row is coming out of the
// multipliers (C_PRODUCT_FIRST: once the scale has issued, which reads the pivot row the
// elims multiply), and never in a clock the pivot search issues a score. Each issue clock
// (ro_issue) names the row (iss_phys), the group (iss_grp), whether it is a scale and
// whether it is the op's last group. step: the step of the next row op (6: all
// issued). rows: the scoreboard, 3 bits per physical row (0 not loaded, 1 loaded, c+2
// step c written back), from the input (in_*) and the write-back (wb_*).
//
// With two frame buffers the last step writes the output memory, which the transmitter
// must have taken for this frame first (out_free), and its write-backs do not count
// here (they may arrive after the next frame has started; matinv_handoff counts them).
//
// Parameters: C_LANES (1, 2, 3, 6), C_MUL_LATENCY and C_OPERAND_REG (together: the
// clocks from a scale's operands to its products, which an elim waits for), C_BYPASS
// (1: a scale may start before its reciprocal has left the divider, recip_due),
// C_FRAME_BUFFERS (1, 2), C_PRODUCT_FIRST (matinv6x6's: 0, 1).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_seq #(
    // multiply-subtract lanes (1, 2, 3 or 6)
    parameter integer C_LANES       = 1,
    // fp32_mul latency in clocks
    parameter integer C_MUL_LATENCY = 7,
    // 1: start a scale as its reciprocal arrives (2+ lanes), 0: once it is stored
    parameter integer C_BYPASS      = 0,
    // clocks from the operand selection to the multipliers (matinv_lanes' C_OPERAND_REG)
    parameter integer C_OPERAND_REG = 1,
    // frame buffers (matinv6x6's C_FRAME_BUFFERS)
    parameter integer C_FRAME_BUFFERS = 1,
    // 1: the elims multiply the pivot row before the reciprocal (matinv6x6's)
    parameter integer C_PRODUCT_FIRST = 0
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 kill,           // frame start: back to step 0
    input  wire                 frame_open,
    input  wire                 out_free,       // the last step may start

    // row ops issued
    input  wire                 score_issue,    // the pivot search takes this clock
    output wire                 ro_start,
    output wire                 ro_issue,
    output wire                 ro_active,      // a row op is half way through its groups
    output wire [2:0]           iss_phys,
    output wire [2:0]           iss_grp,        // group (3 bits: every index is)
    output wire                 iss_scale,
    output wire                 iss_last,
    output wire [2:0]           step,

    // readiness of the step's reciprocal (from matinv_pivinv)
    input  wire [2:0]           pivinv_for,     // step of the stored reciprocal (7: none)
    input  wire [5:0]           recip_due,      // bit s: step s's arrives in time (bypass)

    // logical row (position) -> physical row, 3 bits per position
    input  wire [17:0]          ptr,

    // scoreboard updates: input rows and write-back
    input  wire                 in_word,
    input  wire [2:0]           in_row,
    input  wire [2:0]           in_col,
    input  wire                 wb_valid,
    input  wire                 wb_last,        // the last group of its row op
    input  wire [2:0]           wb_phys,
    input  wire [2:0]           wb_step,
    output wire [17:0]          rows
);

    localparam integer G  = (C_LANES >= 1 && C_LANES <= 6) ? 6 / C_LANES : 1;
    localparam integer GW = (G > 1) ? $clog2(G) : 1;
    localparam [GW-1:0] GLAST = G[GW-1:0] - 1'b1;
    localparam [2:0] IDX_LAST = 3'd5;
    localparam [2:0] STEP_END = 3'd6;     // every row op issued
    localparam [2:0] ROW_LOADED = 3'd1;
    localparam [2:0] STEP_5 = 3'd5;
    // with two buffers the last step's write-backs are not counted
    localparam integer FB2 = (C_FRAME_BUFFERS == 2) ? 1 : 0;
    localparam integer PF_FB2 = (C_PRODUCT_FIRST != 0) ? FB2 : 0;
    // an elim may start this many clocks after its scale: its first operands meet the
    // scale's first products at the multiplier outputs (forwarded, matinv_lanes' FWD,
    // 2+ lanes), or one clock later, from the scaled-row buffer they were written into
    // (1 lane: the forwarding multiplexer would cost more LUTs than the one clock per
    // step it saves); with C_PRODUCT_FIRST the elims read the pivot row as the scale read it
    // (caught at its operand stage, which comes before theirs): no wait
    localparam [7:0] PROW_WAIT = (C_PRODUCT_FIRST != 0) ? 8'd0 :
                                 C_MUL_LATENCY[7:0] + C_OPERAND_REG[7:0] -
                                 ((C_LANES >= 2) ? 8'd1 : 8'd0);

    // column j -> its group, j / C_LANES (3 bits per column)
    localparam [17:0] GRP_TAB = (C_LANES == 1) ? {3'd5, 3'd4, 3'd3, 3'd2, 3'd1, 3'd0} :
                                (C_LANES == 2) ? {3'd2, 3'd2, 3'd1, 3'd1, 3'd0, 3'd0} :
                                (C_LANES == 3) ? {3'd1, 3'd1, 3'd1, 3'd0, 3'd0, 3'd0} :
                                                 18'd0;

    function [GW-1:0] grp_of(input [2:0] col);
        grp_of = GRP_TAB[3*col +: GW];
    endfunction

    function [GW-1:0] grp_next(input [GW-1:0] g);
        grp_next = (g == GLAST) ? {GW{1'b0}} : g + 1'b1;
    endfunction

    function sel1(input [5:0] vec, input [2:0] idx);
        case (idx)
            3'd0:    sel1 = vec[0];
            3'd1:    sel1 = vec[1];
            3'd2:    sel1 = vec[2];
            3'd3:    sel1 = vec[3];
            3'd4:    sel1 = vec[4];
            3'd5:    sel1 = vec[5];
            default: sel1 = 1'b0;
        endcase
    endfunction

    function [2:0] mod6_add(input [2:0] a, input [2:0] b);
        reg [3:0] s;
        begin
            s = {1'b0, a} + {1'b0, b};
            mod6_add = (s >= 4'd6) ? s[2:0] - 3'd6 : s[2:0];
        end
    endfunction

    // field `idx` of six 3-bit fields, as a case mux (a variable part-select would make
    // Yosys build a full-width shifter)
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

    reg  [17:0] rows_q, rows_d;         // the scoreboard

    // ---------------------------------------------------------------- issue
    reg  [2:0]    c_q, c_d;             // step of the next row op
    reg  [2:0]    k_q, k_d;             // row op within the step: 0 scale, 1..5 elim
    reg  [GW-1:0] gi_q, gi_d;           // next group of the running row op
    reg           active_q, active_d;
    reg  [2:0]    phys_q, phys_d;       // row of the running row op
    reg           scale_q, scale_d;     // the running row op is a scale
    reg  [7:0]    prow_wait_q, prow_wait_d;   // clocks until the scaled pivot row is out

    wire [2:0]    seq_phys  = sel3(ptr, mod6_add(c_q, k_q));
    wire [GW-1:0] g_first   = grp_of(c_q);
    wire          seq_scale = (k_q == 3'd0);

    wire row_ok   = sel3(rows_q, seq_phys) == c_q + 3'd1;
    wire scale_ok = (pivinv_for == c_q) || (C_BYPASS != 0 && sel1(recip_due, c_q));
    // C_PRODUCT_FIRST with two buffers: a step's reciprocal may still be in the divider
    // when its last row op issues, and the next frame starts then (which cancels it):
    // the frame's last row op waits for the last reciprocal (the result it writes is
    // sent last, so the wait costs the latency nothing)
    wire last_ok  = (PF_FB2 == 0) || c_q != STEP_5 || k_q != IDX_LAST ||
                    pivinv_for == STEP_5;
    wire ro_ready = (c_q != STEP_END) && row_ok && (c_q != STEP_5 || out_free) && last_ok &&
                    (seq_scale ? scale_ok : (prow_wait_q == 8'd0));

    assign ro_start  = !active_q && !score_issue && ro_ready && frame_open;
    assign ro_issue  = ro_start || active_q;
    assign ro_active = active_q;
    // what is issued: the running op's next group, else the next op's first group
    // (selected by active_q, not ro_start, so that the memory address does not wait
    // for the issue decision; it is only used when something issues)
    wire [GW-1:0] grp       = active_q ? gi_q : g_first;
    assign iss_grp   = {{(3-GW){1'b0}}, grp};
    assign iss_last  = (grp_next(grp) == g_first);
    assign iss_phys  = active_q ? phys_q : seq_phys;
    assign iss_scale = active_q ? scale_q : seq_scale;
    assign step      = c_q;

    always @* begin
        c_d         = c_q;
        k_d         = k_q;
        gi_d        = gi_q;
        active_d    = active_q;
        prow_wait_d = prow_wait_q;
        phys_d      = phys_q;
        scale_d     = scale_q;
        if (ro_issue) begin
            gi_d     = grp_next(grp);
            active_d = !iss_last;
            if (iss_last) begin
                k_d = (k_q == IDX_LAST) ? 3'd0 : k_q + 3'd1;
                if (k_q == IDX_LAST) begin
                    c_d = c_q + 3'd1;
                end
            end
        end
        if (ro_start && seq_scale) begin
            prow_wait_d = PROW_WAIT;
        end else if (prow_wait_q != 8'd0) begin
            prow_wait_d = prow_wait_q - 8'd1;
        end
        if (ro_start) begin
            phys_d  = seq_phys;
            scale_d = seq_scale;
        end
    end

    always @(posedge clk) begin
        if (rst || kill) begin
            c_q         <= 3'd0;
            k_q         <= 3'd0;
            gi_q        <= {GW{1'b0}};
            active_q    <= 1'b0;
            prow_wait_q <= 8'd0;
        end else begin
            c_q         <= c_d;
            k_q         <= k_d;
            gi_q        <= gi_d;
            active_q    <= active_d;
            prow_wait_q <= prow_wait_d;
        end
        phys_q  <= phys_d;
        scale_q <= scale_d;
    end

    // ---------------------------------------------------------------- scoreboard

    always @* begin : scoreboard
        integer i;
        rows_d = rows_q;
        for (i = 0; i < 6; i = i + 1) begin
            if (in_word && in_col == IDX_LAST && in_row == i[2:0]) begin
                rows_d[3*i +: 3] = ROW_LOADED;
            end
            if (wb_valid && wb_last && wb_phys == i[2:0] && (FB2 == 0 || wb_step != STEP_5)) begin
                rows_d[3*i +: 3] = wb_step + 3'd2;
            end
        end
    end

    always @(posedge clk) begin
        if (rst || kill) begin
            rows_q <= 18'd0;
        end else begin
            rows_q <= rows_d;
        end
    end

    assign rows = rows_q;

endmodule

`resetall
