// matinv6x6 hand-off of a frame from the sequencer to the transmitter, with two frame
// buffers (C_FRAME_BUFFERS = 2, docs/design.md §4.1): the transmitter takes the frame
// when the sequencer reaches its last step (arm), keeps the frame's row pointers,
// column map and discard count from then on, and marks each row final as the last
// step writes it (into the output memory), so that the next frame may start while
// this one's last results are in flight and while it is being sent.
//
// Interface: the sequencer's step and kill (a frame start), the write-back (wb_*), the
// maps (ptr, colmap: final once the last step is reached) and the frame's discards.
// To the transmitter: tx_run (it has a frame, until status_sent), tx_rows (the
// scoreboard it waits on: 7 = final), tx_ptr, tx_colmap, tx_disc. To the sequencer:
// out_free (the last step may write the output memory: the transmitter has this
// frame). tail: the transmitter's frame still has results in flight; hold: ... and the
// sequencer has a newer frame, which must issue nothing until they are written (their
// flags go to the older frame's status, matinv_status). tx_owns: the transmitter's
// frame is the sequencer's.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module matinv_handoff (
    input  wire        clk,
    input  wire        rst,
    input  wire        kill,

    // the sequencer and the write-back
    input  wire [2:0]  step,
    input  wire        wb_valid,
    input  wire        wb_last,
    input  wire [2:0]  wb_step,
    input  wire [2:0]  wb_phys,
    input  wire [17:0] ptr,
    input  wire [17:0] colmap,
    input  wire [7:0]  disc,

    // to the transmitter
    input  wire        status_sent,
    output wire        tx_run,
    output wire [17:0] tx_rows,
    output wire [17:0] tx_ptr,
    output wire [17:0] tx_colmap,
    output wire [7:0]  tx_disc,

    // to the sequencer and the status
    output wire        out_free,
    output wire        tail,
    output wire        hold,
    output wire        tx_owns
);

    localparam [2:0] STEP_5   = 3'd5;
    localparam [2:0] ROW_DONE = 3'd7;

    reg        busy_q, busy_d;          // the transmitter has a frame
    reg        claimed_q, claimed_d;    // ... and it is the sequencer's
    reg  [5:0] fin_q, fin_d;            // rows written by the last step
    reg [17:0] ptr_q, ptr_d;
    reg [17:0] colmap_q, colmap_d;
    reg  [7:0] disc_q, disc_d;

    wire arm = !busy_q && !claimed_q && step == STEP_5 && !kill;

    always @* begin : next
        integer i;
        busy_d    = busy_q;
        claimed_d = claimed_q;
        fin_d     = fin_q;
        ptr_d     = ptr_q;
        colmap_d  = colmap_q;
        disc_d    = disc_q;
        if (status_sent) begin
            busy_d = 1'b0;
        end
        if (kill) begin
            claimed_d = 1'b0;
        end
        if (arm) begin
            busy_d    = 1'b1;
            claimed_d = 1'b1;
            fin_d     = 6'd0;
            ptr_d     = ptr;
            colmap_d  = colmap;
            disc_d    = disc;
        end
        for (i = 0; i < 6; i = i + 1) begin
            if (wb_valid && wb_last && wb_step == STEP_5 && wb_phys == i[2:0]) begin
                fin_d[i] = 1'b1;
            end
        end
    end

    always @(posedge clk) begin
        if (rst) begin
            busy_q    <= 1'b0;
            claimed_q <= 1'b0;
            fin_q     <= 6'd0;
        end else begin
            busy_q    <= busy_d;
            claimed_q <= claimed_d;
            fin_q     <= fin_d;
        end
        ptr_q    <= ptr_d;
        colmap_q <= colmap_d;
        disc_q   <= disc_d;
    end

    genvar gr;
    generate
        for (gr = 0; gr < 6; gr = gr + 1) begin : g_row
            assign tx_rows[3*gr +: 3] = fin_q[gr] ? ROW_DONE : 3'd0;
        end
    endgenerate

    assign tx_run    = busy_q;
    assign tx_ptr    = ptr_q;
    assign tx_colmap = colmap_q;
    assign tx_disc   = disc_q;
    assign out_free  = claimed_q || arm;
    assign tail      = busy_q && !(&fin_q);
    assign hold      = tail && !claimed_q;
    assign tx_owns   = busy_q && claimed_q;

endmodule

`resetall
