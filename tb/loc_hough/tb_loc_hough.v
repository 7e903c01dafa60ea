// tb_loc_hough -- the localization chain (Ghorbel 2012, 2013; docs/algorithms.md section 13.7)
// on the video harness: 36-bit {R, G, B} from the source's stream pins (CAM_RX 0) ->
// rtl/loc_hough.v (grayscale -> sobel -> threshold -> [erosion] -> hough_circle (hough_acc,
// hough_peak)): the synthesized chain top itself, not a copy of its wiring.
// ERODE 1: tracking mode, the robot image (with erosion); ERODE 0: reference mode, the
// landmark image (no erosion: Ghorbel 2012 erodes the robot image only; the threshold's
// stream goes straight to the Hough stage). Tap monitors after every stage but the last
// (+tap_<stage>), the harness records {peak, votes}, a further monitor the peak records
// {x, y, votes} (+peaks_out=FILE). err_i: bit 0 sobel, 1 erosion (0 without it), 2 hough_acc,
// 3 hough_peak. Python side: tb/hough_circle/bench.py REF (ERODE 0) and TRACK (ERODE 1),
// tests/test_loc_hough.py via tb.kit.
`timescale 1ns/1ps
`default_nettype none
module tb_loc_hough #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 48,
    parameter integer GREY_W    = 8,
    parameter integer MODE      = 0,
    parameter integer VALUE_W   = 11,       // the thresholded value: sobel's m_mag
    parameter integer THRESH    = 128,
    parameter integer RADIUS    = 4,
    parameter integer VOTE_W    = 5,
    parameter integer NMS_R     = 2,
    parameter integer VMIN      = 10,
    parameter integer ERODE     = 1,        // 1: tracking mode (erosion), 0: reference mode
    parameter integer MAX_WORDS = 64 * 48 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer IN_W = 12;
    localparam integer GW   = GREY_W + 3;
    localparam integer X_W  = $clog2(WIDTH);
    localparam integer Y_W  = $clog2(HEIGHT);
    generate
        if (VALUE_W != GW) begin : g_bad_value_w
            tb_loc_front_value_w_must_be_grey_w_plus_3 u_value_w_error ();
        end
    endgenerate

    wire              clk, rst, s_valid, s_sof, s_eol, done;
    wire [3:0]        err;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [3*IN_W-1:0] s_data;
    // rtl/loc_hough.v -> harness (the accumulator's votes and the peaks)
    wire              v_valid, v_sof, v_eol, m_valid, m_sof, m_eol, m_peak, p_valid;
    wire [X_W-1:0]    v_x, m_x;
    wire [Y_W-1:0]    v_y, m_y;
    wire [VOTE_W-1:0] v_votes, m_votes;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(3 * IN_W), .OUT_W(1 + VOTE_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(4)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data({m_peak, m_votes}), .err_i(err), .done_o(done));

    // the chain itself: rtl/loc_hough.v, the module make synth / make pnr measure
    loc_hough #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .GREY_W(GREY_W), .MODE(MODE), .THRESH(THRESH),
                .RADIUS(RADIUS), .VOTE_W(VOTE_W), .NMS_R(NMS_R), .VMIN(VMIN), .ERODE(ERODE),
                .X_W(X_W), .Y_W(Y_W)) u_loc (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_x(s_x[X_W-1:0]), .s_y(s_y[Y_W-1:0]), .s_data(s_data),
        .v_valid_o(v_valid), .v_sof_o(v_sof), .v_eol_o(v_eol), .v_x_o(v_x), .v_y_o(v_y),
        .v_votes_o(v_votes), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x),
        .m_y(m_y), .m_peak(m_peak), .m_votes(m_votes), .p_valid_o(p_valid), .err_o(err));

    // tap monitors on the stage streams inside u_loc and its front (read by hierarchical name)
    stream_monitor #(.DATA_W(GREY_W), .PLUSARG("tap_grayscale=%s")) u_tap_gray (
        .clk(clk), .cycle(cycle), .valid(u_loc.u_front.a_valid), .sof(u_loc.u_front.a_sof), .eol(u_loc.u_front.a_eol),
        .x({{(16 - X_W){1'b0}}, u_loc.u_front.a_x}), .y({{(16 - Y_W){1'b0}}, u_loc.u_front.a_y}),
        .data(u_loc.u_front.a_data), .flush(done), .count());
    stream_monitor #(.DATA_W(3 * GW), .PLUSARG("tap_sobel=%s")) u_tap_sobel (
        .clk(clk), .cycle(cycle), .valid(u_loc.u_front.b_valid), .sof(u_loc.u_front.b_sof), .eol(u_loc.u_front.b_eol),
        .x({{(16 - X_W){1'b0}}, u_loc.u_front.b_x}), .y({{(16 - Y_W){1'b0}}, u_loc.u_front.b_y}),
        .data({u_loc.u_front.b_gx, u_loc.u_front.b_gy, u_loc.u_front.b_mag}), .flush(done), .count());
    stream_monitor #(.DATA_W(1), .PLUSARG("tap_threshold=%s")) u_tap_thresh (
        .clk(clk), .cycle(cycle), .valid(u_loc.u_front.c_valid), .sof(u_loc.u_front.c_sof), .eol(u_loc.u_front.c_eol),
        .x({{(16 - X_W){1'b0}}, u_loc.u_front.c_x}), .y({{(16 - Y_W){1'b0}}, u_loc.u_front.c_y}),
        .data(u_loc.u_front.c_data), .flush(done), .count());
    generate
        if (ERODE != 0) begin : g_erode
            stream_monitor #(.DATA_W(1), .PLUSARG("tap_erosion=%s")) u_tap_erode (
                .clk(clk), .cycle(cycle), .valid(u_loc.e_valid), .sof(u_loc.e_sof),
                .eol(u_loc.e_eol), .x({{(16 - X_W){1'b0}}, u_loc.e_x}),
                .y({{(16 - Y_W){1'b0}}, u_loc.e_y}), .data(u_loc.e_data), .flush(done),
                .count());
        end
    endgenerate
    stream_monitor #(.DATA_W(VOTE_W), .PLUSARG("tap_hough_acc=%s")) u_tap_acc (
        .clk(clk), .cycle(cycle), .valid(v_valid), .sof(v_sof), .eol(v_eol),
        .x({{(16 - X_W){1'b0}}, v_x}), .y({{(16 - Y_W){1'b0}}, v_y}), .data(v_votes),
        .flush(done), .count());
    stream_monitor #(.DATA_W(X_W + Y_W + VOTE_W), .PLUSARG("peaks_out=%s")) u_peaks (
        .clk(clk), .cycle(cycle), .valid(p_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({m_x, m_y, m_votes}), .flush(done), .count());
endmodule
`resetall
