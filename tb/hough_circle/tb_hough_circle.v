// tb_hough_circle -- rtl/hough_circle.v on the video harness: 1-bit edge maps from the
// source's stream pins (CAM_RX 0) -> hough_acc -> hough_peak. A tap monitor records the votes
// between the two cores (+tap_hough_acc), the harness records {peak, votes}, and a third
// monitor the peak records {x, y, votes} (+peaks_out=FILE; one record per peak, scored by
// tb.records.check_records in tests/test_hough_circle.py). err_i bit 0 is hough_acc's, bit 1
// hough_peak's. Python side: tests/test_hough_circle.py via tb.kit.
`timescale 1ns/1ps
`default_nettype none
module tb_hough_circle #(
    parameter integer WIDTH     = 32,
    parameter integer HEIGHT    = 12,
    parameter integer RADIUS    = 3,
    parameter integer VOTE_W    = 5,
    parameter integer NMS_R     = 1,
    parameter integer VMIN      = 8,
    parameter integer MAX_WORDS = 32 * 12 * 4 + 16,
    parameter integer CAM_RX    = 0
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);

    wire              clk, rst, s_valid, s_sof, s_eol, done;
    wire [1:0]        err;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire              s_data;
    wire              v_valid, v_sof, v_eol, m_valid, m_sof, m_eol, m_peak, p_valid;
    wire [X_W-1:0]    v_x, m_x;
    wire [Y_W-1:0]    v_y, m_y;
    wire [VOTE_W-1:0] v_votes, m_votes;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(1), .OUT_W(1 + VOTE_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(2)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data({m_peak, m_votes}), .err_i(err),
        .done_o(done));

    hough_circle #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .RADIUS(RADIUS), .VOTE_W(VOTE_W),
                   .NMS_R(NMS_R), .VMIN(VMIN)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .v_valid_o(v_valid), .v_sof_o(v_sof), .v_eol_o(v_eol), .v_x_o(v_x), .v_y_o(v_y),
        .v_votes_o(v_votes), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x),
        .m_y(m_y), .m_peak(m_peak), .m_votes(m_votes), .p_valid_o(p_valid), .err_o(err));
    stream_monitor #(.DATA_W(VOTE_W), .PLUSARG("tap_hough_acc=%s")) u_tap_acc (
        .clk(clk), .cycle(cycle), .valid(v_valid), .sof(v_sof), .eol(v_eol),
        .x({{(16 - X_W){1'b0}}, v_x}), .y({{(16 - Y_W){1'b0}}, v_y}), .data(v_votes),
        .flush(done), .count());
    stream_monitor #(.DATA_W(X_W + Y_W + VOTE_W), .PLUSARG("peaks_out=%s")) u_peaks (
        .clk(clk), .cycle(cycle), .valid(p_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({m_x, m_y, m_votes}), .flush(done), .count());
endmodule
`resetall
