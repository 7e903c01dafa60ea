// tb_track -- the tracking chain rtl/track.v on the video harness: camera pins -> its own
// cam_rx -> demosaic -> colour_disc -> noise_filter (rtl/detect.v) -> rtl/track_core.v (tracker
// -> ppir_meas -> 2 x ppir) (DUT_CAM 1: the harness takes track's cam_rx stream, read inside u_dut, for its
// input monitor, and that cam_rx's flag). Tap monitors (read inside u_dut) after demosaic
// (+tap_demosaic), colour_disc (+tap_colour_disc) and noise_filter (+tap_noise_filter); the
// harness records the tracker's pass-through marks; the tracker's
// per-frame records (tb/tracker/tracker_records.v, +trk_r0..2) and each PPIR's ratio and
// distance records (tb/tracker/ppir_records.v: +ppir_f1_ratio, +ppir_f1_dist, +ppir_f2_ratio,
// +ppir_f2_dist: {rv, rh} and {rs, rc}) are scored by tb/tracker/bench.py against models/tracker.py.
// err_i: bit 0 demosaic, 1 colour_disc, 2 noise_filter, 3 tracker (track's err_o[4:1]);
// track's cam_rx (err_o[0]) above them.
// The settings come from the models (hdl_params); the zeros below are placeholders. py_rst
// (driven by tb/test_video.py for the case field reset_at) resets the tracker and the PPIRs
// mid-run (track's trk_rst_i) (in the vertical blanking: independent scenes in one run, tests/test_scenes.py).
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
    wire              clk, rst, done;
    wire [31:0]       cycle;
    wire              cam_fval, cam_lval;
    wire [11:0]       cam_data;
    wire [4:0]        err;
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
    wire [1:0]        p_rvalid, p_dvalid;
    wire [31:0]       p_rv, p_rh, p_rs, p_rc;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(2),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(4), .DUT_CAM(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(), .s_sof(), .s_eol(), .s_x(), .s_y(), .s_data(),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err[4:1]), .done_o(done),
        .cam_fval_o(cam_fval), .cam_lval_o(cam_lval), .cam_data_o(cam_data),
        .dut_rx_valid_i(u_dut.u_detect.b_valid), .dut_rx_sof_i(u_dut.u_detect.b_sof),
        .dut_rx_eol_i(u_dut.u_detect.b_eol),
        .dut_rx_x_i({{(16 - X_W){1'b0}}, u_dut.u_detect.b_x}),
        .dut_rx_y_i({{(16 - Y_W){1'b0}}, u_dut.u_detect.b_y}),
        .dut_rx_data_i(u_dut.u_detect.b_data), .dut_rx_err_i(err[0]),
        .wr_we_o(), .wr_addr_o(), .wr_data_o());

    track #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO)) u_dut (
        .clk(clk), .rst(rst), .trk_rst_i(py_rst), .fval_i(cam_fval), .lval_i(cam_lval),
        .data_i(cam_data), .mode_i(MODE != 0), .green_tol_i(GREEN_TOL),
        .green_tstar_i(GREEN_TSTAR), .green_skip_b_i(GREEN_SKIP_B != 0),
        .blue_tol_i(BLUE_TOL), .blue_tstar_i(BLUE_TSTAR), .blue_skip_g_i(BLUE_SKIP_G != 0),
        .dock_x0_i(DX0), .dock_x1_i(DX1), .dock_y0_i(DY0), .dock_y1_i(DY1),
        .lock_thr_i(LT), .lost_min_i(LM), .win_k_i(WK), .win_min_i(WM),
        .ppir_n_i(PN), .ppir_tri_i(PT), .ppir_beta_i(PB),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .res_valid_o(res_valid), .res_ok_o(res_ok), .res_locked_o(res_locked),
        .res_lost_o(res_lost), .res_count_o(res_count), .res_xmin_o(res_xmin),
        .res_xmax_o(res_xmax), .res_ymin_o(res_ymin), .res_ymax_o(res_ymax), .res_cx_o(res_cx),
        .res_cy_o(res_cy), .res_w_o(res_w), .res_l_o(res_l), .res_rx0_o(res_rx0),
        .res_rx1_o(res_rx1), .res_ry0_o(res_ry0), .res_ry1_o(res_ry1),
        .p_ratio_valid_o(p_rvalid), .p_rv_o(p_rv), .p_rh_o(p_rh), .p_dist_valid_o(p_dvalid),
        .p_rs_o(p_rs), .p_rc_o(p_rc), .err_o(err));

    // ---- tap monitors on the detection streams inside u_dut (hierarchical names)
    stream_monitor #(.DATA_W(36), .PLUSARG("tap_demosaic=%s")) u_tap_demosaic (
        .clk(clk), .cycle(cycle), .valid(u_dut.u_detect.d_valid), .sof(u_dut.u_detect.d_sof),
        .eol(u_dut.u_detect.d_eol), .x({{(16 - X_W){1'b0}}, u_dut.u_detect.d_x}),
        .y({{(16 - Y_W){1'b0}}, u_dut.u_detect.d_y}),
        .data({u_dut.u_detect.d_r, u_dut.u_detect.d_g, u_dut.u_detect.d_b}), .flush(done),
        .count());
    stream_monitor #(.DATA_W(DATA_W), .PLUSARG("tap_colour_disc=%s")) u_tap_colour_disc (
        .clk(clk), .cycle(cycle), .valid(u_dut.u_detect.c_valid), .sof(u_dut.u_detect.c_sof),
        .eol(u_dut.u_detect.c_eol), .x({{(16 - X_W){1'b0}}, u_dut.u_detect.c_x}),
        .y({{(16 - Y_W){1'b0}}, u_dut.u_detect.c_y}), .data(u_dut.u_detect.c_data),
        .flush(done), .count());
    stream_monitor #(.DATA_W(DATA_W), .PLUSARG("tap_noise_filter=%s")) u_tap_noise_filter (
        .clk(clk), .cycle(cycle), .valid(u_dut.n_valid), .sof(u_dut.n_sof), .eol(u_dut.n_eol),
        .x({{(16 - X_W){1'b0}}, u_dut.n_x}), .y({{(16 - Y_W){1'b0}}, u_dut.n_y}),
        .data(u_dut.n_data), .flush(done), .count());

    // ---- per-frame records: the tracker's, and each PPIR's ratio and distance
    tracker_records #(.X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_rec (
        .clk(clk), .cycle(cycle), .flush(done), .res_valid(res_valid), .res_ok(res_ok),
        .res_locked(res_locked), .res_lost(res_lost), .res_count(res_count),
        .res_xmin(res_xmin), .res_xmax(res_xmax), .res_ymin(res_ymin), .res_ymax(res_ymax),
        .res_cx(res_cx), .res_cy(res_cy), .res_w(res_w), .res_l(res_l), .res_rx0(res_rx0),
        .res_rx1(res_rx1), .res_ry0(res_ry0), .res_ry1(res_ry1));
    ppir_records u_ppir_rec (
        .clk(clk), .cycle(cycle), .flush(done), .ratio_valid(p_rvalid), .rv(p_rv), .rh(p_rh),
        .dist_valid(p_dvalid), .rs(p_rs), .rc(p_rc));
endmodule
`resetall
