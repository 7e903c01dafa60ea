// tb_tracker -- bench top of rtl/tracker.v on the video harness, inside the tracking block
// rtl/track_core.v (tracker -> ppir_meas -> 2 x ppir): the source feeds {green, blue} marks
// straight to the tracker (CAM_RX 0: the noise filter's output stream, any timing, malformed
// frames included); the harness records the tracker's pass-through marks,
// tb/tracker/tracker_records.v its per-frame records (+trk_r0..2), tb/tracker/ppir_records.v
// the two followers' PPIR results behind it (+ppir_f1_ratio ...). Scored by
// tests/test_tracker.py (tb.kit + tb/records.py). The settings come from models/tracker.py
// (Tracker.hdl_params); the zeros below are placeholders, not settings. py_rst (driven by
// tb/test_video.py for the case field reset_at) resets the tracker mid-run.
`timescale 1ns/1ps
`default_nettype none
module tb_tracker #(
    parameter integer WIDTH     = 16,
    parameter integer HEIGHT    = 8,
    parameter [47:0] DOCK_X0   = 0,
    parameter [47:0] DOCK_X1   = 0,
    parameter [47:0] DOCK_Y0   = 0,
    parameter [47:0] DOCK_Y1   = 0,
    parameter integer LOCK_THR  = 0,
    parameter integer LOST_MIN  = 0,
    parameter integer WIN_K     = 0,
    parameter integer WIN_MIN   = 0,
    parameter integer PPIR_N    = 0,
    parameter integer PPIR_TRI  = 0,
    parameter integer PPIR_BETA = 0,
    parameter integer MAX_WORDS = 16 * 8 * 4 + 16,
    parameter integer CAM_RX    = 0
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
    wire              clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err, done;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [1:0]        s_data, m_data;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;
    wire              res_valid, res_ok;
    wire [2:0]        res_locked, res_lost;
    wire [3*CNT_W-1:0] res_count;
    wire [3*X_W-1:0]  res_xmin, res_xmax, res_cx, res_rx0, res_rx1;
    wire [3*Y_W-1:0]  res_ymin, res_ymax, res_cy, res_ry0, res_ry1;
    wire [3*(X_W+1)-1:0] res_w;
    wire [3*(Y_W+1)-1:0] res_l;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(2), .OUT_W(2),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o(done));

    // the tracking block rtl/track_core.v: the tracker (dut.u_tracker) and the two PPIRs
    wire [1:0]        p_rvalid, p_dvalid;
    wire [31:0]       p_rv, p_rh, p_rs, p_rc;
    track_core #(.WIDTH(WIDTH), .HEIGHT(HEIGHT)) dut (
        .clk(clk), .rst(rst | py_rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .dock_x0_i(DX0), .dock_x1_i(DX1), .dock_y0_i(DY0), .dock_y1_i(DY1),
        .lock_thr_i(LT), .lost_min_i(LM), .win_k_i(WK), .win_min_i(WM),
        .ppir_n_i(PN), .ppir_tri_i(PT), .ppir_beta_i(PB),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .res_valid_o(res_valid), .res_ok_o(res_ok), .res_locked_o(res_locked),
        .res_lost_o(res_lost), .res_count_o(res_count), .res_xmin_o(res_xmin),
        .res_xmax_o(res_xmax), .res_ymin_o(res_ymin), .res_ymax_o(res_ymax), .res_cx_o(res_cx),
        .res_cy_o(res_cy), .res_w_o(res_w), .res_l_o(res_l), .res_rx0_o(res_rx0),
        .res_rx1_o(res_rx1), .res_ry0_o(res_ry0), .res_ry1_o(res_ry1),
        .locked_o(), .region_x0_o(), .region_x1_o(), .region_y0_o(), .region_y1_o(),
        .p_start_o(), .p_ratio_valid_o(p_rvalid), .p_rv_o(p_rv), .p_rh_o(p_rh),
        .p_dist_valid_o(p_dvalid), .p_rs_o(p_rs), .p_rc_o(p_rc), .err_o(err));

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
