// tb_track -- the tracking chain on the video harness: camera -> cam_rx (in the harness) ->
// demosaic -> colour_disc -> noise_filter (tb/detect/detect_front.v, shared with tb_detect)
// -> tracker -> ppir_meas -> 2 x ppir. Tap monitors
// after demosaic (+tap_demosaic), colour_disc (+tap_colour_disc) and noise_filter
// (+tap_noise_filter); the harness records the tracker's pass-through marks; the tracker's
// per-frame records (tb/tracker/tracker_records.v, +trk_r0..2) and each PPIR's ratio and
// distance records (+ppir_f1_ratio, +ppir_f1_dist, +ppir_f2_ratio, +ppir_f2_dist: {rv, rh}
// and {rs, rc}) are scored by tb/tracker/bench.py against models/tracker.py.
// err_i: bit 0 demosaic, 1 colour_disc, 2 noise_filter, 3 tracker (cam_rx above them).
// The settings come from the models (hdl_params); the zeros below are placeholders. py_rst
// (driven by tb/test_video.py for the case field reset_at) resets the tracker and the PPIRs
// mid-run (in the vertical blanking: independent scenes in one run, tests/test_scenes.py).
`timescale 1ns/1ps
`default_nettype none
module tb_track #(
    parameter integer  WIDTH        = 64,
    parameter integer  HEIGHT       = 48,
    parameter integer  PATTERN      = 1,
    parameter integer  ALGO         = 1,
    parameter integer  MODE         = 0,
    parameter [47:0]   GREEN_TOL    = 0,
    parameter [47:0]   GREEN_TSTAR  = 0,
    parameter integer  GREEN_SKIP_B = 0,
    parameter [47:0]   BLUE_TOL     = 0,
    parameter [47:0]   BLUE_TSTAR   = 0,
    parameter integer  BLUE_SKIP_G  = 0,
    parameter integer  DATA_W       = 2,
    parameter [47:0] DOCK_X0      = 0,
    parameter [47:0] DOCK_X1      = 0,
    parameter [47:0] DOCK_Y0      = 0,
    parameter [47:0] DOCK_Y1      = 0,
    parameter integer  LOCK_THR     = 0,
    parameter integer  LOST_MIN     = 0,
    parameter integer  WIN_K        = 0,
    parameter integer  WIN_MIN      = 0,
    parameter integer  PPIR_N       = 0,
    parameter integer  PPIR_TRI     = 0,
    parameter integer  PPIR_BETA    = 0,
    parameter integer  MAX_WORDS    = 64 * 48 * 4 + 16,
    parameter integer  CAM_RX       = 1
);
    localparam integer X_W   = $clog2(WIDTH);
    localparam integer Y_W   = $clog2(HEIGHT);
    localparam integer CNT_W = $clog2(WIDTH * HEIGHT + 1);
    localparam [3*X_W-1:0] DX0 = DOCK_X0[3*X_W-1:0];
    localparam [3*X_W-1:0] DX1 = DOCK_X1[3*X_W-1:0];
    localparam [3*Y_W-1:0] DY0 = DOCK_Y0[3*Y_W-1:0];
    localparam [3*Y_W-1:0] DY1 = DOCK_Y1[3*Y_W-1:0];
    localparam [15:0]       LT  = LOCK_THR;
    localparam [15:0]       LM  = LOST_MIN;
    localparam [7:0]       WK  = WIN_K;
    localparam [7:0]       WM  = WIN_MIN;
    localparam [2:0]       PN  = PPIR_N;
    localparam [1:0]       PT  = PPIR_TRI;
    localparam [7:0]       PB  = PPIR_BETA;
    reg               py_rst /*verilator public_flat_rw*/ = 1'b0;  // case field reset_at
    wire              clk, rst, s_valid, s_sof, s_eol, done;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [11:0]       s_data;
    wire [3:0]        err;
    wire              n_valid, n_sof, n_eol;
    wire [X_W-1:0]    n_x;
    wire [Y_W-1:0]    n_y;
    wire [DATA_W-1:0] n_data;
    wire              m_valid, m_sof, m_eol;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;
    wire [1:0]        m_data;
    wire              res_valid, res_ok;
    wire [2:0]        res_locked, res_lost;
    wire [3*CNT_W-1:0] res_count;
    wire [3*X_W-1:0]  res_xmin, res_xmax, res_cx, res_rx0, res_rx1;
    wire [3*Y_W-1:0]  res_ymin, res_ymax, res_cy, res_ry0, res_ry1;
    wire [3*(X_W+1)-1:0] res_w;
    wire [3*(Y_W+1)-1:0] res_l;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(2),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(4)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o(done));

    detect_front #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .MODE(MODE),
                   .GREEN_TOL(GREEN_TOL), .GREEN_TSTAR(GREEN_TSTAR), .GREEN_SKIP_B(GREEN_SKIP_B),
                   .BLUE_TOL(BLUE_TOL), .BLUE_TSTAR(BLUE_TSTAR), .BLUE_SKIP_G(BLUE_SKIP_G),
                   .DATA_W(DATA_W)) u_front (
        .clk(clk), .rst(rst), .cycle(cycle), .done(done), .s_valid(s_valid), .s_sof(s_sof),
        .s_eol(s_eol), .s_data(s_data), .m_valid(n_valid), .m_sof(n_sof), .m_eol(n_eol),
        .m_x(n_x), .m_y(n_y), .m_data(n_data), .err_o(err[2:0]));
    stream_monitor #(.DATA_W(DATA_W), .PLUSARG("tap_noise_filter=%s")) u_tap_noise_filter (
        .clk(clk), .cycle(cycle), .valid(n_valid), .sof(n_sof), .eol(n_eol),
        .x({{(16 - X_W){1'b0}}, n_x}), .y({{(16 - Y_W){1'b0}}, n_y}), .data(n_data),
        .flush(done), .count());

    tracker #(.WIDTH(WIDTH), .HEIGHT(HEIGHT)) u_tracker (
        .clk(clk), .rst(rst | py_rst), .s_valid(n_valid), .s_sof(n_sof), .s_eol(n_eol),
        .s_data(n_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .dock_x0_i(DX0), .dock_x1_i(DX1), .dock_y0_i(DY0), .dock_y1_i(DY1),
        .lock_thr_i(LT), .lost_min_i(LM), .win_k_i(WK), .win_min_i(WM),
        .res_valid_o(res_valid), .res_ok_o(res_ok), .res_locked_o(res_locked),
        .res_lost_o(res_lost), .res_count_o(res_count), .res_xmin_o(res_xmin),
        .res_xmax_o(res_xmax), .res_ymin_o(res_ymin), .res_ymax_o(res_ymax), .res_cx_o(res_cx),
        .res_cy_o(res_cy), .res_w_o(res_w), .res_l_o(res_l), .res_rx0_o(res_rx0),
        .res_rx1_o(res_rx1), .res_ry0_o(res_ry0), .res_ry1_o(res_ry1), .err_o(err[3]));
    tracker_records #(.X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_rec (
        .clk(clk), .cycle(cycle), .flush(done), .res_valid(res_valid), .res_ok(res_ok),
        .res_locked(res_locked), .res_lost(res_lost), .res_count(res_count),
        .res_xmin(res_xmin), .res_xmax(res_xmax), .res_ymin(res_ymin), .res_ymax(res_ymax),
        .res_cx(res_cx), .res_cy(res_cy), .res_w(res_w), .res_l(res_l), .res_rx0(res_rx0),
        .res_rx1(res_rx1), .res_ry0(res_ry0), .res_ry1(res_ry1));

    ppir_pair #(.X_W(X_W), .Y_W(Y_W)) u_ppir (
        .clk(clk), .rst(rst | py_rst), .cycle(cycle), .flush(done), .res_valid(res_valid),
        .res_ok(res_ok), .res_locked(res_locked), .res_lost(res_lost), .res_xmin(res_xmin),
        .res_xmax(res_xmax), .res_ymin(res_ymin), .res_ymax(res_ymax), .res_w(res_w),
        .res_l(res_l), .ppir_n(PN), .ppir_tri(PT), .ppir_beta(PB));
endmodule
`resetall
