// tracker_records -- the tracker's per-frame records for tb/records.py (simulation only):
// one tb/hdl/stream_monitor.v per robot, valid = res_valid, data = the robot's fields,
// most significant first, as models/tracker.py record_spec lists them:
//   {ok, locked, lost, count, xmin, xmax, ymin, ymax, cx, cy, w, l, rx0, rx1, ry0, ry1}
// files +trk_r0=F, +trk_r1=F, +trk_r2=F. Used by tb/tracker/tb_tracker.v and
// tb/track/tb_track.v.
`timescale 1ns/1ps
`default_nettype none
module tracker_records #(
    parameter integer X_W   = 6,
    parameter integer Y_W   = 6,
    parameter integer CNT_W = 12
) (
    input  wire                 clk,
    input  wire [31:0]          cycle,
    input  wire                 flush,
    input  wire                 res_valid,
    input  wire                 res_ok,
    input  wire [2:0]           res_locked,
    input  wire [2:0]           res_lost,
    input  wire [3*CNT_W-1:0]   res_count,
    input  wire [3*X_W-1:0]     res_xmin,
    input  wire [3*X_W-1:0]     res_xmax,
    input  wire [3*Y_W-1:0]     res_ymin,
    input  wire [3*Y_W-1:0]     res_ymax,
    input  wire [3*X_W-1:0]     res_cx,
    input  wire [3*Y_W-1:0]     res_cy,
    input  wire [3*(X_W+1)-1:0] res_w,
    input  wire [3*(Y_W+1)-1:0] res_l,
    input  wire [3*X_W-1:0]     res_rx0,
    input  wire [3*X_W-1:0]     res_rx1,
    input  wire [3*Y_W-1:0]     res_ry0,
    input  wire [3*Y_W-1:0]     res_ry1
);
    localparam integer RW = 3 + CNT_W + 6 * X_W + 6 * Y_W + 2;   // record bits
    wire [RW-1:0] rec [0:2];
    genvar r;
    generate
        for (r = 0; r < 3; r = r + 1) begin : g_rec
            assign rec[r] = {res_ok, res_locked[r], res_lost[r], res_count[r*CNT_W +: CNT_W],
                             res_xmin[r*X_W +: X_W], res_xmax[r*X_W +: X_W],
                             res_ymin[r*Y_W +: Y_W], res_ymax[r*Y_W +: Y_W],
                             res_cx[r*X_W +: X_W], res_cy[r*Y_W +: Y_W],
                             res_w[r*(X_W+1) +: X_W+1], res_l[r*(Y_W+1) +: Y_W+1],
                             res_rx0[r*X_W +: X_W], res_rx1[r*X_W +: X_W],
                             res_ry0[r*Y_W +: Y_W], res_ry1[r*Y_W +: Y_W]};
        end
    endgenerate
    stream_monitor #(.DATA_W(RW), .PLUSARG("trk_r0=%s")) u_r0 (
        .clk(clk), .cycle(cycle), .valid(res_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data(rec[0]), .flush(flush), .count());
    stream_monitor #(.DATA_W(RW), .PLUSARG("trk_r1=%s")) u_r1 (
        .clk(clk), .cycle(cycle), .valid(res_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data(rec[1]), .flush(flush), .count());
    stream_monitor #(.DATA_W(RW), .PLUSARG("trk_r2=%s")) u_r2 (
        .clk(clk), .cycle(cycle), .valid(res_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data(rec[2]), .flush(flush), .count());
endmodule
`resetall
