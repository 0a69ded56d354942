// matinv6x6 frame receiver: the FSL slave side. Reads the 36 words of an input frame
// (docs/design.md §4.1) into their row and column, restarts on a control word in mid
// frame, drops words outside a frame and counts discarded partial frames.
// C_FRAME_BUFFERS = 1: the words go straight to the other units, and the link is held
// while a frame is computed and sent. C_FRAME_BUFFERS = 2: the words go into an input
// buffer (one frame, ram_sdp) from which they are replayed to the other units, so the
// next frame is read while the current one computes: the replay takes a frame when the
// current one has issued every row op and either the buffered frame is complete or the
// current one's last results are written (a frame still arriving can restart, and a
// restart kills the work started on it: nothing of another frame may be in flight then).
//
// Interface: s_read is FSL_S_Read. The words reach the other units from registers:
// when in_word = 1, in_data is matrix element (in_row, in_col) of the frame being
// computed; in_start = 1 (its first word) starts it and clears every unit's state of
// the previous one ("kill"). frame_open: a frame is being read (replayed) or computed;
// frame_run: all 36 words are in, the result is being computed (and, with one buffer,
// sent, until status_sent). discards: partial frames discarded before the frame
// (saturating): with one buffer since the last status word, with two the count
// that belongs to the frame being computed. eng_done (the sequencer issued every row op)
// and tail (the previous frame's results are in flight) are used with two buffers.
//
// Parameters: C_FRAME_BUFFERS (1 or 2), C_MEM_STYLE (the input buffer's, ram_sdp's).

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_frame_rx #(
    // 1: no input buffer (the link waits for the status word); 2: an input buffer
    parameter integer C_FRAME_BUFFERS = 1,
    // the input buffer's ram_sdp C_MEM_STYLE: 0 automatic, 1 block RAM, 2 LUT RAM
    parameter integer C_MEM_STYLE     = 1
) (
    input  wire        clk,
    input  wire        rst,

    // FSL slave side
    input  wire        s_exists,
    input  wire        s_control,
    input  wire [31:0] s_data,
    output wire        s_read,

    // the word read in the previous clock, registered
    output wire        in_start,
    output wire        in_word,
    output wire [2:0]  in_row,
    output wire [2:0]  in_col,
    output wire [31:0] in_data,

    // frame state
    input  wire        status_sent,
    input  wire        eng_done,
    input  wire        tail,
    output wire        frame_open,
    output wire        frame_run,
    output wire [7:0]  discards
);

    localparam [2:0] IDX_LAST = 3'd5;     // last row / column index

    initial begin
        if (C_FRAME_BUFFERS != 1 && C_FRAME_BUFFERS != 2) begin
            $display("matinv_frame_rx: C_FRAME_BUFFERS = %0d, must be 1 or 2", C_FRAME_BUFFERS);
            $finish;
        end
    end

    generate
        if (C_FRAME_BUFFERS == 1) begin : g_direct
            localparam [1:0] F_IDLE = 2'd0;       // waiting for a frame start
            localparam [1:0] F_LOAD = 2'd1;       // reading the 36 input words
            localparam [1:0] F_RUN  = 2'd2;       // computing and sending

            reg  [1:0] fstate_q, fstate_d;
            reg  [2:0] row_q, row_d;              // position of the next word of the frame
            reg  [2:0] col_q, col_d;
            reg        stray_q, stray_d;          // dropping words outside a frame (counted once)
            reg  [7:0] discards_q, discards_d;

            assign s_read = s_exists && (fstate_q != F_RUN);

            wire       rd_start = s_read && s_control;
            wire       rd_word  = s_read && (s_control || fstate_q == F_LOAD);
            wire [2:0] rd_row   = rd_start ? 3'd0 : row_q;
            wire [2:0] rd_col   = rd_start ? 3'd0 : col_q;
            wire       rd_last  = rd_word && rd_row == IDX_LAST && rd_col == IDX_LAST;
            wire       in_stray = s_read && !s_control && fstate_q == F_IDLE;
            wire       discard  = (rd_start && fstate_q == F_LOAD) || (in_stray && !stray_q);

            // the word goes to the other units a clock after its read: the frame start
            // (kill, which resets nearly every register of the core) leaves a flip-flop
            reg        in_start_q, in_word_q;
            reg  [2:0] in_row_q, in_col_q;
            reg [31:0] in_data_q;

            always @(posedge clk) begin
                if (rst) begin
                    in_start_q <= 1'b0;
                    in_word_q  <= 1'b0;
                end else begin
                    in_start_q <= rd_start;
                    in_word_q  <= rd_word;
                end
                in_row_q  <= rd_row;
                in_col_q  <= rd_col;
                in_data_q <= s_data;
            end

            assign in_start = in_start_q;
            assign in_word  = in_word_q;
            assign in_row   = in_row_q;
            assign in_col   = in_col_q;
            assign in_data  = in_data_q;

            always @* begin
                fstate_d   = fstate_q;
                row_d      = row_q;
                col_d      = col_q;
                stray_d    = stray_q;
                discards_d = discards_q;
                if (rd_word) begin
                    col_d = (rd_col == IDX_LAST) ? 3'd0 : rd_col + 3'd1;
                    row_d = (rd_col == IDX_LAST) ? rd_row + 3'd1 : rd_row;
                end
                if (rd_start) begin
                    fstate_d = F_LOAD;
                end
                if (rd_last) begin
                    fstate_d = F_RUN;
                end
                if (status_sent) begin
                    fstate_d = F_IDLE;
                end
                if (in_stray) begin
                    stray_d = 1'b1;
                end else if (rd_start) begin
                    stray_d = 1'b0;
                end
                if (status_sent) begin
                    discards_d = 8'd0;
                end else if (discard && discards_q != 8'hFF) begin
                    discards_d = discards_q + 8'd1;
                end
            end

            always @(posedge clk) begin
                if (rst) begin
                    fstate_q   <= F_IDLE;
                    row_q      <= 3'd0;
                    col_q      <= 3'd0;
                    stray_q    <= 1'b0;
                    discards_q <= 8'd0;
                end else begin
                    fstate_q   <= fstate_d;
                    row_q      <= row_d;
                    col_q      <= col_d;
                    stray_q    <= stray_d;
                    discards_q <= discards_d;
                end
            end

            assign frame_open = (fstate_q != F_IDLE);
            assign frame_run  = (fstate_q == F_RUN);
            assign discards   = discards_q;

            wire unused = ^{eng_done, tail};
        end else begin : g_buffered
            // ---- writer: FSL words into the input buffer, at {row, column}
            localparam [1:0] W_IDLE = 2'd0;     // no frame in the buffer
            localparam [1:0] W_LOAD = 2'd1;     // a frame arriving
            localparam [1:0] W_FULL = 2'd2;     // a complete frame, not yet all replayed
            localparam [1:0] E_IDLE = 2'd0;     // no frame taken since reset
            localparam [1:0] E_LOAD = 2'd1;     // replaying the buffered frame
            localparam [1:0] E_RUN  = 2'd2;     // all 36 words replayed: computing
            localparam [5:0] POS_LAST = {IDX_LAST, IDX_LAST};

            reg  [1:0] ws_q, ws_d;
            reg  [5:0] wpos_q, wpos_d;          // {row, col} of the next word; {6, 0}: full
            reg        stray_q, stray_d;
            reg  [7:0] wdisc_q, wdisc_d;        // discards since the last complete frame
            reg  [7:0] bdisc_q, bdisc_d;        // ... of the frame in the buffer
            reg        taken_q, taken_d;        // the buffered frame is being replayed
            reg  [1:0] es_q, es_d;
            reg  [5:0] rpos_q, rpos_d;          // {row, col} of the next word to replay
            reg  [7:0] edisc_q, edisc_d;        // discards of the frame being computed

            // a position's successor in row-major order ({5, 5} -> {6, 0})
            function [5:0] pos_next(input [5:0] pos);
                pos_next = (pos[2:0] == IDX_LAST) ? {pos[5:3] + 3'd1, 3'd0} : pos + 6'd1;
            endfunction

            assign s_read = s_exists && (ws_q != W_FULL);

            wire       w_start = s_read && s_control;
            wire       w_word  = s_read && (s_control || ws_q == W_LOAD);
            wire [5:0] w_pos   = w_start ? 6'd0 : wpos_q;
            wire       w_last  = w_word && w_pos == POS_LAST;
            wire       w_stray = s_read && !s_control && ws_q == W_IDLE;
            wire       discard = (w_start && ws_q == W_LOAD) || (w_stray && !stray_q);

            // ---- replay: a frame is taken when the previous one has issued every row
            // op (eng_done) and either this one is complete or nothing of the previous
            // one is in flight (a frame still arriving may restart, and the restart
            // clears the pipelines), or at once when the frame being replayed restarted
            wire       avail    = (ws_q != W_IDLE) && !taken_q;
            wire       can_take = (es_q == E_IDLE) || (es_q == E_LOAD && !taken_q) ||
                                  (es_q == E_RUN && eng_done && (ws_q == W_FULL || !tail));
            wire       take     = avail && can_take;
            wire       r_rd     = take || (es_q == E_LOAD && taken_q && rpos_q < wpos_q);
            wire [5:0] r_pos    = take ? 6'd0 : rpos_q;
            wire       r_done   = taken_q && rpos_q == {3'd6, 3'd0};
            wire [31:0] r_data;

            // a read never meets a write of its address whose word is used: the replay
            // reads written words only, and a word read as a restart writes word 0 is
            // replayed again after the restart's kill
            ram_sdp #(.C_WIDTH(32), .C_DEPTH(64), .C_MEM_STYLE(C_MEM_STYLE),
                      .C_RW_CHECK(0)) u_buf (
                .clk(clk),
                .wr_en(w_word), .wr_addr(w_pos), .wr_data(s_data),
                .rd_en(1'b1), .rd_addr(r_pos), .rd_data(r_data));

            // the replayed word reaches the other units from a register behind the
            // memory's read (nothing but wires after a block RAM's output); its start,
            // position and valid travel beside it through the two stages
            reg        rd_start_q, rd_word_q;
            reg  [5:0] rd_pos_q;
            reg        in_start_q, in_word_q;
            reg  [2:0] in_row_q, in_col_q;
            reg [31:0] in_data_q;

            always @(posedge clk) begin
                if (rst) begin
                    rd_start_q <= 1'b0;
                    rd_word_q  <= 1'b0;
                    in_start_q <= 1'b0;
                    in_word_q  <= 1'b0;
                end else begin
                    rd_start_q <= take;
                    rd_word_q  <= r_rd;
                    in_start_q <= rd_start_q;
                    in_word_q  <= rd_word_q;
                end
                rd_pos_q  <= r_pos;
                in_row_q  <= rd_pos_q[5:3];
                in_col_q  <= rd_pos_q[2:0];
                in_data_q <= r_data;
            end

            assign in_start = in_start_q;
            assign in_word  = in_word_q;
            assign in_row   = in_row_q;
            assign in_col   = in_col_q;
            assign in_data  = in_data_q;

            always @* begin
                ws_d    = ws_q;
                wpos_d  = wpos_q;
                stray_d = stray_q;
                wdisc_d = wdisc_q;
                bdisc_d = bdisc_q;
                taken_d = taken_q;
                es_d    = es_q;
                rpos_d  = rpos_q;
                edisc_d = edisc_q;
                // writer
                if (w_word) begin
                    wpos_d = pos_next(w_pos);
                end
                if (w_start) begin
                    ws_d = W_LOAD;
                end
                if (w_last) begin
                    ws_d = W_FULL;
                end
                if (ws_q == W_FULL && r_done) begin
                    ws_d = W_IDLE;
                end
                if (w_stray) begin
                    stray_d = 1'b1;
                end else if (w_start) begin
                    stray_d = 1'b0;
                end
                if (w_last) begin
                    bdisc_d = wdisc_q;
                    wdisc_d = 8'd0;
                end else if (discard && wdisc_q != 8'hFF) begin
                    wdisc_d = wdisc_q + 8'd1;
                end
                // replay
                if (take) begin
                    es_d = E_LOAD;
                end
                if (r_rd) begin
                    rpos_d = pos_next(r_pos);
                    if (r_pos == POS_LAST) begin
                        es_d    = E_RUN;
                        edisc_d = bdisc_q;
                    end
                end
                if (w_start) begin
                    taken_d = 1'b0;
                end else if (take) begin
                    taken_d = 1'b1;
                end
            end

            always @(posedge clk) begin
                if (rst) begin
                    ws_q    <= W_IDLE;
                    wpos_q  <= 6'd0;
                    stray_q <= 1'b0;
                    wdisc_q <= 8'd0;
                    bdisc_q <= 8'd0;
                    taken_q <= 1'b0;
                    es_q    <= E_IDLE;
                    rpos_q  <= 6'd0;
                    edisc_q <= 8'd0;
                end else begin
                    ws_q    <= ws_d;
                    wpos_q  <= wpos_d;
                    stray_q <= stray_d;
                    wdisc_q <= wdisc_d;
                    bdisc_q <= bdisc_d;
                    taken_q <= taken_d;
                    es_q    <= es_d;
                    rpos_q  <= rpos_d;
                    edisc_q <= edisc_d;
                end
            end

            assign frame_open = (es_q != E_IDLE);
            assign frame_run  = (es_q == E_RUN);
            assign discards   = edisc_q;

            wire unused = ^{status_sent};
        end
    endgenerate

endmodule

`resetall
