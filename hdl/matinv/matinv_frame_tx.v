// matinv6x6 frame transmitter: the FSL master side. Sends the 36 words of the inverse
// row-major, then the status word (docs/design.md §4.1). Rows leave in order as soon as
// the last step has written them; output row i is stored row ptr[i] and output column j
// stored column colmap[j] (pivoting unscrambles here). The word read from memory 0 is
// the one being sent, or the next one when this one goes now, so the link gets a word
// every clock it is not full.
//
// Interface: out_on (memory 0's read port is the output's: the frame is running and
// step 4, the last row-op reader of memory 0, has issued) drives the read address
// (out_phys, out_grp); rd0 is memory 0's registered read. rows: the scoreboard (a row
// is final at 7, step 5 written). m_* are the FSL master signals; status_sent: the
// status word is written this clock.
//
// Parameters: C_LANES (1, 2, 3, 6).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_frame_tx #(
    // multiply-subtract lanes = banks per memory (1, 2, 3 or 6)
    parameter integer C_LANES = 1
) (
    input  wire                  clk,
    input  wire                  rst,

    // when
    input  wire                  frame_run,
    input  wire [2:0]            step,          // matinv_seq's next step
    input  wire [17:0]           rows,

    // what: memory 0, the maps, the status word
    output wire                  out_on,
    output wire [2:0]            out_phys,
    output wire [2:0]            out_grp,
    input  wire [32*C_LANES-1:0] rd0,
    input  wire [17:0]           ptr,
    input  wire [17:0]           colmap,
    input  wire [31:0]           status,

    // FSL master side
    input  wire                  m_full,
    output wire                  m_write,
    output wire [31:0]           m_data,
    output wire                  m_control,
    output wire                  status_sent
);

    localparam integer L  = C_LANES;
    localparam integer G  = (C_LANES >= 1 && C_LANES <= 6) ? 6 / C_LANES : 1;
    localparam integer GW = (G > 1) ? $clog2(G) : 1;
    localparam integer LW = (L > 1) ? $clog2(L) : 1;
    localparam [2:0] IDX_LAST = 3'd5;
    localparam [2:0] ROW_DONE = 3'd7;         // step 5 written back
    localparam [2:0] STEP_5   = 3'd5;
    localparam [2:0] STEP_END = 3'd6;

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

    reg  [2:0]    i_q, i_d;            // word (i, j) is the next to send
    reg  [2:0]    j_q, j_d;
    reg           st_q, st_d;          // sending the status word
    reg           rd_ok_q, rd_ok_d;    // the read data is word (i, j), final
    reg  [LW-1:0] rd_lane_q, rd_lane_d;

    wire       take    = m_write && !st_q;
    wire       at_end  = take && i_q == IDX_LAST && j_q == IDX_LAST;
    wire [2:0] on_i    = (take && j_q == IDX_LAST) ? i_q + 3'd1 : i_q;
    wire [2:0] on_j    = take ? ((j_q == IDX_LAST) ? 3'd0 : j_q + 3'd1) : j_q;
    wire [2:0] on_phys = sel3(ptr, (on_i == 3'd6) ? IDX_LAST : on_i);
    wire [2:0] on_col  = sel3(colmap, on_j);

    assign out_on      = frame_run && (step == STEP_5 || step == STEP_END);
    assign out_phys    = on_phys;
    assign out_grp     = {{(3-GW){1'b0}}, grp_of(on_col)};
    assign status_sent = m_write && st_q;
    assign m_write     = out_on && !m_full && (st_q || rd_ok_q);
    assign m_control   = st_q;
    assign m_data      = st_q ? status : lane32(rd0, rd_lane_q);

    always @* begin
        i_d       = on_i;
        j_d       = on_j;
        st_d      = st_q || at_end;
        rd_ok_d   = !st_q && !at_end && sel3(rows, on_phys) == ROW_DONE;
        rd_lane_d = lane_of(on_col);
    end

    always @(posedge clk) begin
        if (rst || !out_on) begin
            i_q     <= 3'd0;
            j_q     <= 3'd0;
            st_q    <= 1'b0;
            rd_ok_q <= 1'b0;
        end else begin
            i_q     <= i_d;
            j_q     <= j_d;
            st_q    <= st_d;
            rd_ok_q <= rd_ok_d;
        end
        rd_lane_q <= rd_lane_d;
    end

endmodule

`resetall
