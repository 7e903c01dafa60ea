// ppir_pair -- the PPIR of the two followers behind the tracker (simulation bench piece):
// rtl/ppir_meas.v and two rtl/ppir.v instances, with one tb/hdl/stream_monitor.v per result
// strobe: +ppir_f1_ratio=F {rv, rh}, +ppir_f1_dist=F {rs, rc}, +ppir_f2_ratio, +ppir_f2_dist.
// Used by tb/tracker/tb_tracker.v (tb/track/tb_track.v has them in rtl/track.v); scored by
// tb/tracker/bench.py.
`timescale 1ns/1ps
`default_nettype none
module ppir_pair #(
    parameter integer X_W = 6,
    parameter integer Y_W = 6
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire [31:0]          cycle,
    input  wire                 flush,
    input  wire                 res_valid,
    input  wire                 res_ok,
    input  wire [2:0]           res_locked,
    input  wire [2:0]           res_lost,
    input  wire [3*X_W-1:0]     res_xmin,
    input  wire [3*X_W-1:0]     res_xmax,
    input  wire [3*Y_W-1:0]     res_ymin,
    input  wire [3*Y_W-1:0]     res_ymax,
    input  wire [3*(X_W+1)-1:0] res_w,
    input  wire [3*(Y_W+1)-1:0] res_l,
    input  wire [2:0]           ppir_n,
    input  wire [1:0]           ppir_tri,
    input  wire [7:0]           ppir_beta
);
    localparam integer MW = 12;                       // PPIR measurement width
    wire [1:0]      p_start;
    wire [2*MW-1:0] p_fw, p_fl, p_lw, p_ll, p_gd, p_gs;
    wire [2:0]      p_n;
    wire [1:0]      p_tri;
    wire [7:0]      p_beta;
    ppir_meas #(.X_W(X_W), .Y_W(Y_W), .MEAS_W(MW), .BETA_W(8)) u_meas (
        .clk(clk), .rst(rst), .res_valid_i(res_valid), .res_ok_i(res_ok),
        .res_locked_i(res_locked), .res_lost_i(res_lost), .res_xmin_i(res_xmin),
        .res_xmax_i(res_xmax), .res_ymin_i(res_ymin), .res_ymax_i(res_ymax), .res_w_i(res_w),
        .res_l_i(res_l), .ppir_n_i(ppir_n), .ppir_tri_i(ppir_tri), .ppir_beta_i(ppir_beta), .start_o(p_start),
        .fol_w_o(p_fw), .fol_l_o(p_fl), .lead_w_o(p_lw), .lead_l_o(p_ll), .gap_d_o(p_gd),
        .gap_s_o(p_gs), .n_o(p_n), .tri_o(p_tri), .beta_o(p_beta));
    genvar f;
    generate
        for (f = 0; f < 2; f = f + 1) begin : g_ppir
            wire        rvalid, dvalid;
            wire [15:0] rv, rh, rs, rc;
            ppir #(.MEAS_W(MW), .BETA_W(8), .RATIO_W(16), .SCALE(100)) u_ppir (
                .clk(clk), .rst(rst), .start_i(p_start[f]), .fol_w_i(p_fw[f*MW +: MW]),
                .fol_l_i(p_fl[f*MW +: MW]), .lead_w_i(p_lw[f*MW +: MW]),
                .lead_l_i(p_ll[f*MW +: MW]), .gap_d_i(p_gd[f*MW +: MW]),
                .gap_s_i(p_gs[f*MW +: MW]), .n_i(p_n), .triangle_i(p_tri[f]), .beta_i(p_beta),
                .ratio_valid_o(rvalid), .rv_o(rv), .rh_o(rh), .dist_valid_o(dvalid), .rs_o(rs),
                .rc_o(rc));
        end
    endgenerate
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f1_ratio=%s")) u_f1_ratio (
        .clk(clk), .cycle(cycle), .valid(g_ppir[0].rvalid), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data({g_ppir[0].rv, g_ppir[0].rh}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f1_dist=%s")) u_f1_dist (
        .clk(clk), .cycle(cycle), .valid(g_ppir[0].dvalid), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data({g_ppir[0].rs, g_ppir[0].rc}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f2_ratio=%s")) u_f2_ratio (
        .clk(clk), .cycle(cycle), .valid(g_ppir[1].rvalid), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data({g_ppir[1].rv, g_ppir[1].rh}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f2_dist=%s")) u_f2_dist (
        .clk(clk), .cycle(cycle), .valid(g_ppir[1].dvalid), .sof(1'b0), .eol(1'b0),
        .x(16'd0), .y(16'd0), .data({g_ppir[1].rs, g_ppir[1].rc}), .flush(flush), .count());
endmodule
`resetall
