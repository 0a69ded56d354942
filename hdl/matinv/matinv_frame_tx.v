// matinv6x6 frame transmitter: the FSL master side. Sends the 36 words of the inverse
// row-major, then the status word (docs/design.md §4.1). Rows leave in order as soon as
// the last step has written them; output row i is stored row ptr[i] and output column j
// stored column colmap[j] (pivoting unscrambles here). The words are read from memory 0
// one per clock into a pipeline (memory read, read register, lane selection) that ends
// in a 4-word queue whose head drives the link: a read is issued only while the queue
// has room for every word in flight, so nothing depends on m_full combinationally and
// the link still gets a word every clock it is not full.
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
    // output queue: the two words in flight and a word per clock leaving need 4
    localparam integer QD = 4;
    localparam integer QW = 2;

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

    // ---- issue: one read of memory 0 per clock, in output order, while the row is
    // final and the output queue has room for every word in flight. Nothing on this
    // side depends on m_full: a word is read two clocks before it is queued.
    reg  [2:0]    i_q, i_d;            // word (i, j) is the next to read
    reg  [2:0]    j_q, j_d;
    reg           st_q, st_d;          // the 36 words are read: the status word is next
    reg           done_q, done_d;      // the status word is queued or in flight
    // the two stages in flight: memory read, read register
    reg           v1_q, v1_d;
    reg           s1_q, s1_d;          // the status word
    reg  [LW-1:0] l1_q, l1_d;          // its lane
    reg           v2_q, v2_d;
    reg           s2_q, s2_d;
    reg  [LW-1:0] l2_q, l2_d;
    reg  [32*L-1:0] rd0_q;             // memory 0's word, registered
    // ---- the output queue: QD words, the head drives the link. Its words are LUT RAM
    // (a write port and the head's asynchronous read): a 4:1 multiplexer of registers
    // costs the Spartan-3 mapping twice the LUTs of RAM16X1D
    (* ram_style = "distributed" *)
    reg  [31:0]   qd_q [0:QD-1];
    reg  [QD-1:0] qc_q;                // control bit of each entry
    reg  [QW-1:0] wp_q, wp_d;
    reg  [QW-1:0] rp_q, rp_d;
    reg  [QW:0]   cnt_q, cnt_d;

    wire [2:0] rd_phys = sel3(ptr, i_q);
    wire [2:0] rd_col  = sel3(colmap, j_q);
    wire       room    = ({1'b0, cnt_q} + {{(QW+1){1'b0}}, v1_q} + {{(QW+1){1'b0}}, v2_q}) <
                         QD[QW+1:0];
    wire       issue   = out_on && room && !done_q &&
                         (st_q || sel3(rows, rd_phys) == ROW_DONE);
    wire       push    = v2_q;
    wire       pop     = m_write;
    wire [31:0] word   = s2_q ? status : lane32(rd0_q, l2_q);

    assign out_on      = frame_run && (step == STEP_5 || step == STEP_END);
    assign out_phys    = rd_phys;
    assign out_grp     = {{(3-GW){1'b0}}, grp_of(rd_col)};
    assign m_write     = (cnt_q != {(QW+1){1'b0}}) && !m_full;
    assign m_data      = qd_q[rp_q];
    assign m_control   = qc_q[rp_q];
    assign status_sent = m_write && m_control;

    always @* begin
        i_d    = i_q;
        j_d    = j_q;
        st_d   = st_q;
        done_d = done_q;
        if (issue) begin
            if (st_q) begin
                done_d = 1'b1;
            end else if (j_q == IDX_LAST) begin
                j_d  = 3'd0;
                i_d  = i_q + 3'd1;
                st_d = (i_q == IDX_LAST);
            end else begin
                j_d = j_q + 3'd1;
            end
        end
        v1_d  = issue;
        s1_d  = st_q;
        l1_d  = lane_of(rd_col);
        v2_d  = v1_q;
        s2_d  = s1_q;
        l2_d  = l1_q;
        wp_d  = push ? wp_q + {{(QW-1){1'b0}}, 1'b1} : wp_q;
        rp_d  = pop ? rp_q + {{(QW-1){1'b0}}, 1'b1} : rp_q;
        cnt_d = cnt_q + {{QW{1'b0}}, push} - {{QW{1'b0}}, pop};
    end

    always @(posedge clk) begin
        if (rst || !out_on) begin
            i_q    <= 3'd0;
            j_q    <= 3'd0;
            st_q   <= 1'b0;
            done_q <= 1'b0;
            v1_q   <= 1'b0;
            v2_q   <= 1'b0;
            wp_q   <= {QW{1'b0}};
            rp_q   <= {QW{1'b0}};
            cnt_q  <= {(QW+1){1'b0}};
        end else begin
            i_q    <= i_d;
            j_q    <= j_d;
            st_q   <= st_d;
            done_q <= done_d;
            v1_q   <= v1_d;
            v2_q   <= v2_d;
            wp_q   <= wp_d;
            rp_q   <= rp_d;
            cnt_q  <= cnt_d;
        end
        s1_q  <= s1_d;
        l1_q  <= l1_d;
        s2_q  <= s2_d;
        l2_q  <= l2_d;
        rd0_q <= rd0;
    end

    always @(posedge clk) begin
        if (push) begin
            qd_q[wp_q] <= word;
            qc_q[wp_q] <= s2_q;
        end
    end

endmodule

`resetall
