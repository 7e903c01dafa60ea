// track_core -- the tracking block: the three robots' tracker and the two followers' PPIR
// behind it, from the noise filter's {green, blue} marks to the per-frame records and the
// relative distances (docs/algorithms.md sections 6-8):
//
//   {green, blue} marks --> tracker (three robots) --> ppir_meas --> 2 x ppir
//                                                      (follower f = 0: robot 1, f = 1: robot 2)
//
// The one place this wiring is written: rtl/track.v (the tracking chain, settings as ports),
// rtl/chip.v (settings from its register map) and the tracker's bench top
// tb/tracker/tb_tracker.v instantiate it as their tracking block.
//
// Ports: the marks stream in (s_*: bit 1 green, bit 0 blue, rtl/tracker.v); the tracker's
// settings (dock_*, lock_thr_i, lost_min_i, win_k_i, win_min_i: rtl/tracker.v) and the PPIR's
// (ppir_n_i, ppir_tri_i, ppir_beta_i: rtl/ppir_meas.v, used as they are: a top that holds
// them for a frame does so itself); the tracker's pass-through marks (m_*), its per-frame
// records (res_*), its windows for an overlay (locked_o, region_*); the PPIR's starts
// (p_start_o, follower f at bit f) and results, follower f at bit f / [16f +: 16] (p_*);
// err_o the tracker's sticky flag.
// Parameters: WIDTH, HEIGHT (pixels); X_W, Y_W, CNT_W follow them (rtl/tracker.v).
// Latency: as the cores state (rtl/tracker.v, rtl/ppir_meas.v, rtl/ppir.v); rst resets all.
`default_nettype none
module track_core #(
    parameter integer WIDTH  = 1280,
    parameter integer HEIGHT = 1024,
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1,
    parameter integer CNT_W  = $clog2(WIDTH * HEIGHT + 1)
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 s_valid,
    input  wire                 s_sof,
    input  wire                 s_eol,
    input  wire [1:0]           s_data,
    input  wire [3*X_W-1:0]     dock_x0_i,
    input  wire [3*X_W-1:0]     dock_x1_i,
    input  wire [3*Y_W-1:0]     dock_y0_i,
    input  wire [3*Y_W-1:0]     dock_y1_i,
    input  wire [15:0]          lock_thr_i,
    input  wire [15:0]          lost_min_i,
    input  wire [7:0]           win_k_i,
    input  wire [7:0]           win_min_i,
    input  wire [2:0]           ppir_n_i,
    input  wire [1:0]           ppir_tri_i,
    input  wire [7:0]           ppir_beta_i,
    output wire                 m_valid,
    output wire                 m_sof,
    output wire                 m_eol,
    output wire [X_W-1:0]       m_x,
    output wire [Y_W-1:0]       m_y,
    output wire [1:0]           m_data,
    output wire                 res_valid_o,
    output wire                 res_ok_o,
    output wire [2:0]           res_locked_o,
    output wire [2:0]           res_lost_o,
    output wire [3*CNT_W-1:0]   res_count_o,
    output wire [3*X_W-1:0]     res_xmin_o,
    output wire [3*X_W-1:0]     res_xmax_o,
    output wire [3*Y_W-1:0]     res_ymin_o,
    output wire [3*Y_W-1:0]     res_ymax_o,
    output wire [3*X_W-1:0]     res_cx_o,
    output wire [3*Y_W-1:0]     res_cy_o,
    output wire [3*(X_W+1)-1:0] res_w_o,
    output wire [3*(Y_W+1)-1:0] res_l_o,
    output wire [3*X_W-1:0]     res_rx0_o,
    output wire [3*X_W-1:0]     res_rx1_o,
    output wire [3*Y_W-1:0]     res_ry0_o,
    output wire [3*Y_W-1:0]     res_ry1_o,
    output wire [2:0]           locked_o,
    output wire [3*X_W-1:0]     region_x0_o,
    output wire [3*X_W-1:0]     region_x1_o,
    output wire [3*Y_W-1:0]     region_y0_o,
    output wire [3*Y_W-1:0]     region_y1_o,
    output wire [1:0]           p_start_o,
    output wire [1:0]           p_ratio_valid_o,
    output wire [31:0]          p_rv_o,
    output wire [31:0]          p_rh_o,
    output wire [1:0]           p_dist_valid_o,
    output wire [31:0]          p_rs_o,
    output wire [31:0]          p_rc_o,
    output wire                 err_o
);
    localparam integer MW = 12;                   // PPIR measurement width

    // ---------------------------------------------------------------- tracker
    tracker #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_tracker (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .dock_x0_i(dock_x0_i), .dock_x1_i(dock_x1_i), .dock_y0_i(dock_y0_i),
        .dock_y1_i(dock_y1_i), .lock_thr_i(lock_thr_i), .lost_min_i(lost_min_i),
        .win_k_i(win_k_i), .win_min_i(win_min_i),
        .res_valid_o(res_valid_o), .res_ok_o(res_ok_o), .res_locked_o(res_locked_o),
        .res_lost_o(res_lost_o), .res_count_o(res_count_o), .res_xmin_o(res_xmin_o),
        .res_xmax_o(res_xmax_o), .res_ymin_o(res_ymin_o), .res_ymax_o(res_ymax_o),
        .res_cx_o(res_cx_o), .res_cy_o(res_cy_o), .res_w_o(res_w_o), .res_l_o(res_l_o),
        .res_rx0_o(res_rx0_o), .res_rx1_o(res_rx1_o), .res_ry0_o(res_ry0_o),
        .res_ry1_o(res_ry1_o), .locked_o(locked_o), .region_x0_o(region_x0_o),
        .region_x1_o(region_x1_o), .region_y0_o(region_y0_o), .region_y1_o(region_y1_o),
        .err_o(err_o));

    // ---------------------------------------------------------------- PPIR
    wire [2*MW-1:0] p_fw, p_fl, p_lw, p_ll, p_gd, p_gs;
    wire [2:0]      p_n;
    wire [1:0]      p_tri;
    wire [7:0]      p_beta;
    ppir_meas #(.X_W(X_W), .Y_W(Y_W), .MEAS_W(MW), .BETA_W(8)) u_meas (
        .clk(clk), .rst(rst), .res_valid_i(res_valid_o), .res_ok_i(res_ok_o),
        .res_locked_i(res_locked_o), .res_lost_i(res_lost_o), .res_xmin_i(res_xmin_o),
        .res_xmax_i(res_xmax_o), .res_ymin_i(res_ymin_o), .res_ymax_i(res_ymax_o),
        .res_w_i(res_w_o), .res_l_i(res_l_o), .ppir_n_i(ppir_n_i), .ppir_tri_i(ppir_tri_i),
        .ppir_beta_i(ppir_beta_i), .start_o(p_start_o), .fol_w_o(p_fw), .fol_l_o(p_fl),
        .lead_w_o(p_lw), .lead_l_o(p_ll), .gap_d_o(p_gd), .gap_s_o(p_gs), .n_o(p_n),
        .tri_o(p_tri), .beta_o(p_beta));
    genvar f;
    generate
        for (f = 0; f < 2; f = f + 1) begin : g_ppir
            ppir #(.MEAS_W(MW), .BETA_W(8), .RATIO_W(16), .SCALE(100)) u_ppir (
                .clk(clk), .rst(rst), .start_i(p_start_o[f]), .fol_w_i(p_fw[f*MW +: MW]),
                .fol_l_i(p_fl[f*MW +: MW]), .lead_w_i(p_lw[f*MW +: MW]),
                .lead_l_i(p_ll[f*MW +: MW]), .gap_d_i(p_gd[f*MW +: MW]),
                .gap_s_i(p_gs[f*MW +: MW]), .n_i(p_n), .triangle_i(p_tri[f]), .beta_i(p_beta),
                .ratio_valid_o(p_ratio_valid_o[f]), .rv_o(p_rv_o[16*f +: 16]),
                .rh_o(p_rh_o[16*f +: 16]), .dist_valid_o(p_dist_valid_o[f]),
                .rs_o(p_rs_o[16*f +: 16]), .rc_o(p_rc_o[16*f +: 16]));
        end
    endgenerate
endmodule
`resetall
