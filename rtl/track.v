// track -- the tracking chain as one synthesizable block, from the camera's pins to the two
// followers' PPIR results:
//
//   D5M pins --> rtl/detect.v (cam_rx -> demosaic -> colour_disc -> noise_filter)
//     --> rtl/track_core.v (tracker, three robots --> ppir_meas --> 2 x ppir; follower
//         f = 0: robot 1)
//
// The block the bench top tb/track/tb_track.v simulates (tb/tracker/bench.py TRACK) and
// `make synth` / `make pnr` measure (tb/cores.py entry "track"); the chip (rtl/chip.v) holds
// the same track_core with its settings from its register map.
//
// Ports: the camera pins; the colour_disc settings (rtl/colour_disc.v), the tracker's
// (rtl/tracker.v), the PPIR's (rtl/ppir_meas.v: n, triangle, beta); trk_rst_i resets the
// tracker and the PPIRs alone (the camera path keeps running: a restart of the tracking,
// used between independent scenes, tests/test_scenes.py); the tracker's pass-through marks
// (m_*), its per-frame records (res_*) and the PPIR results per follower f at bit f /
// [16f +: 16] (p_*); err_o sticky flags: bit 0 cam_rx, 1 demosaic, 2 colour_disc,
// 3 noise_filter, 4 tracker.
// Parameters: WIDTH, HEIGHT (pixels), PATTERN, ALGO (rtl/demosaic.v).
// Latency: as the cores state (rtl/track_core.v).
`default_nettype none
module track #(
    parameter integer WIDTH   = 1280,
    parameter integer HEIGHT  = 1024,
    parameter integer PATTERN = 1,
    parameter integer ALGO    = 1,
    parameter integer X_W     = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,
    parameter integer Y_W     = (HEIGHT > 1) ? $clog2(HEIGHT) : 1,
    parameter integer CNT_W   = $clog2(WIDTH * HEIGHT + 1)
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 trk_rst_i,
    input  wire                 fval_i,
    input  wire                 lval_i,
    input  wire [11:0]          data_i,
    input  wire                 mode_i,
    input  wire [47:0]          green_tol_i,
    input  wire [47:0]          green_tstar_i,
    input  wire                 green_skip_b_i,
    input  wire [47:0]          blue_tol_i,
    input  wire [47:0]          blue_tstar_i,
    input  wire                 blue_skip_g_i,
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
    output wire [1:0]           p_ratio_valid_o,
    output wire [31:0]          p_rv_o,
    output wire [31:0]          p_rh_o,
    output wire [1:0]           p_dist_valid_o,
    output wire [31:0]          p_rs_o,
    output wire [31:0]          p_rc_o,
    output wire [4:0]           err_o
);
    wire           t_rst = rst | trk_rst_i;

    // ---------------------------------------------------------------- detection
    wire           n_valid, n_sof, n_eol;
    /* verilator lint_off UNUSEDSIGNAL */  // the tracker counts columns and rows itself
    wire [X_W-1:0] n_x;
    wire [Y_W-1:0] n_y;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [1:0]     n_data;
    detect #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO)) u_detect (
        .clk(clk), .rst(rst), .fval_i(fval_i), .lval_i(lval_i), .data_i(data_i),
        .mode_i(mode_i), .green_tol_i(green_tol_i), .green_tstar_i(green_tstar_i),
        .green_skip_b_i(green_skip_b_i), .blue_tol_i(blue_tol_i), .blue_tstar_i(blue_tstar_i),
        .blue_skip_g_i(blue_skip_g_i), .m_valid(n_valid), .m_sof(n_sof), .m_eol(n_eol),
        .m_x(n_x), .m_y(n_y), .m_data(n_data), .err_o(err_o[3:0]));

    // ---------------------------------------------------------------- tracking block
    /* verilator lint_off UNUSEDSIGNAL */  // the overlay's view of the windows: no overlay here
    wire [2:0]     t_locked;
    wire [3*X_W-1:0] t_rx0, t_rx1;
    wire [3*Y_W-1:0] t_ry0, t_ry1;
    wire [1:0]     t_start;
    /* verilator lint_on UNUSEDSIGNAL */
    track_core #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_core (
        .clk(clk), .rst(t_rst), .s_valid(n_valid), .s_sof(n_sof), .s_eol(n_eol),
        .s_data(n_data),
        .dock_x0_i(dock_x0_i), .dock_x1_i(dock_x1_i), .dock_y0_i(dock_y0_i),
        .dock_y1_i(dock_y1_i), .lock_thr_i(lock_thr_i), .lost_min_i(lost_min_i),
        .win_k_i(win_k_i), .win_min_i(win_min_i), .ppir_n_i(ppir_n_i), .ppir_tri_i(ppir_tri_i),
        .ppir_beta_i(ppir_beta_i),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .res_valid_o(res_valid_o), .res_ok_o(res_ok_o), .res_locked_o(res_locked_o),
        .res_lost_o(res_lost_o), .res_count_o(res_count_o), .res_xmin_o(res_xmin_o),
        .res_xmax_o(res_xmax_o), .res_ymin_o(res_ymin_o), .res_ymax_o(res_ymax_o),
        .res_cx_o(res_cx_o), .res_cy_o(res_cy_o), .res_w_o(res_w_o), .res_l_o(res_l_o),
        .res_rx0_o(res_rx0_o), .res_rx1_o(res_rx1_o), .res_ry0_o(res_ry0_o),
        .res_ry1_o(res_ry1_o), .locked_o(t_locked), .region_x0_o(t_rx0),
        .region_x1_o(t_rx1), .region_y0_o(t_ry0), .region_y1_o(t_ry1),
        .p_start_o(t_start), .p_ratio_valid_o(p_ratio_valid_o), .p_rv_o(p_rv_o),
        .p_rh_o(p_rh_o), .p_dist_valid_o(p_dist_valid_o), .p_rs_o(p_rs_o), .p_rc_o(p_rc_o),
        .err_o(err_o[4]));
endmodule
`resetall
