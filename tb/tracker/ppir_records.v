// ppir_records -- the two followers' PPIR results for tb/records.py (simulation only): one
// tb/hdl/stream_monitor.v per result strobe of rtl/track_core.v's PPIR outputs (follower f at
// bit f / [16f +: 16]): +ppir_f1_ratio=F {rv, rh}, +ppir_f1_dist=F {rs, rc}, +ppir_f2_ratio,
// +ppir_f2_dist. Used by tb/tracker/tb_tracker.v and tb/track/tb_track.v; scored by
// tb/tracker/bench.py.
`timescale 1ns/1ps
`default_nettype none
module ppir_records (
    input  wire                 clk,
    input  wire [31:0]          cycle,
    input  wire                 flush,
    input  wire [1:0]           ratio_valid,
    input  wire [31:0]          rv,
    input  wire [31:0]          rh,
    input  wire [1:0]           dist_valid,
    input  wire [31:0]          rs,
    input  wire [31:0]          rc
);
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f1_ratio=%s")) u_f1_ratio (
        .clk(clk), .cycle(cycle), .valid(ratio_valid[0]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({rv[15:0], rh[15:0]}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f1_dist=%s")) u_f1_dist (
        .clk(clk), .cycle(cycle), .valid(dist_valid[0]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({rs[15:0], rc[15:0]}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f2_ratio=%s")) u_f2_ratio (
        .clk(clk), .cycle(cycle), .valid(ratio_valid[1]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({rv[31:16], rh[31:16]}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f2_dist=%s")) u_f2_dist (
        .clk(clk), .cycle(cycle), .valid(dist_valid[1]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({rs[31:16], rc[31:16]}), .flush(flush), .count());
endmodule
`resetall
