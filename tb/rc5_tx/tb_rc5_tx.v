// tb_rc5_tx -- bench top for rtl/rc5_tx.v: HDL clock, the DUT and two record monitors; Python
// drives send/cmd/hold only on the clocks of its stimulus events (tb/rc5_tx/test_rc5_tx.py).
//
// +mon_edges=FILE records every change of {bb_o, ir_o} (one record per change: the new value),
// +mon_frames=FILE every frame start with its word (frame_o, word_o); both are scored by
// tb/records.py against models/rc5.py. Python raises `mon_flush` at the end.
`timescale 1ns/1ps
`default_nettype none
module tb_rc5_tx #(
    parameter integer CARRIER_CLKS  = 8,
    parameter integer MARK_CLKS     = 3,
    parameter integer HALF_BIT_CLKS = 256,
    parameter integer REPEAT_CLKS   = 15840
);
    wire clk /*verilator public_flat_rw*/;
    wire rst /*verilator public_flat_rw*/;
    wire [31:0] cycle /*verilator public_flat_rw*/;
    clk_gen u_clk (.clk(clk), .rst(rst), .cycle(cycle));

    reg        send      /*verilator public_flat_rw*/ = 1'b0;
    reg  [3:0] cmd       /*verilator public_flat_rw*/ = 4'd0;
    reg        hold      /*verilator public_flat_rw*/ = 1'b0;
    reg        mon_flush /*verilator public_flat_rw*/ = 1'b0;
    wire        ir, bb, frame;
    /* verilator lint_off UNUSEDSIGNAL */
    wire        busy;
    /* verilator lint_on UNUSEDSIGNAL */
    wire        err /*verilator public_flat_rw*/;
    wire [13:0] word;

    rc5_tx #(.CARRIER_CLKS(CARRIER_CLKS), .MARK_CLKS(MARK_CLKS),
             .HALF_BIT_CLKS(HALF_BIT_CLKS), .REPEAT_CLKS(REPEAT_CLKS)) dut (
        .clk(clk), .rst(rst), .send_i(send), .cmd_i(cmd), .hold_i(hold),
        .ir_o(ir), .bb_o(bb), .frame_o(frame), .word_o(word), .busy_o(busy), .err_o(err));

    // a record per change of the pins: valid when {bb, ir} differs from the previous clock's
    reg [1:0] prev_q = 2'b00;
    always @(posedge clk) prev_q <= {bb, ir};
    wire changed = ({bb, ir} != prev_q);

    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0] edge_count, frame_count;
    /* verilator lint_on UNUSEDSIGNAL */
    stream_monitor #(.DATA_W(2), .PLUSARG("mon_edges=%s")) u_mon_edges (
        .clk(clk), .cycle(cycle), .valid(changed), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data({bb, ir}), .flush(mon_flush), .count(edge_count));
    stream_monitor #(.DATA_W(14), .PLUSARG("mon_frames=%s")) u_mon_frames (
        .clk(clk), .cycle(cycle), .valid(frame), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data(word), .flush(mon_flush), .count(frame_count));

`ifndef VERILATOR
    initial if ($test$plusargs("waves")) begin
        $dumpfile("dump.fst");
        $dumpvars(0, tb_rc5_tx);
    end
`endif
endmodule
`resetall
