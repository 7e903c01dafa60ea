// tb_loc_front -- the front of the localization pipeline (Ghorbel 2012, 2013; docs/algorithms.md
// section 13) on the video harness: 36-bit {R, G, B} from the source's stream pins (CAM_RX 0)
// -> rtl/loc_front.v (grayscale -> sobel -> threshold (of sobel's magnitude) -> erosion, 5x5
// diamond: the synthesized chain top itself, not a copy of its wiring), with a tap monitor
// after each stage but the last (on the streams inside it, by hierarchical name) (+tap_grayscale, +tap_sobel, +tap_threshold; the
// harness records the erosion's output). The threshold tap is the edge map of a reference
// image, the erosion output that of a robot image (Ghorbel 2012 C.4). err_i bit 0 is sobel's
// window flag, bit 1 erosion's (the pixel cores have none). Python side:
// tests/test_loc_front.py via tb.kit.
`timescale 1ns/1ps
`default_nettype none
module tb_loc_front #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 48,
    parameter integer GREY_W    = 8,
    parameter integer MODE      = 0,
    parameter integer VALUE_W   = 11,       // the thresholded value: sobel's m_mag
    parameter integer THRESH    = 128,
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
    wire [1:0]        err;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [3*IN_W-1:0] s_data;
    // rtl/loc_front.v (the erosion's output) -> harness
    wire              m_valid, m_sof, m_eol, m_data;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(3 * IN_W), .OUT_W(1),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(2)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o(done));

    // the chain itself: rtl/loc_front.v, the module make synth / make pnr measure
    loc_front #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .GREY_W(GREY_W), .MODE(MODE), .THRESH(THRESH),
                .X_W(X_W), .Y_W(Y_W)) u_loc (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_x(s_x[X_W-1:0]), .s_y(s_y[Y_W-1:0]), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .err_o(err));

    // tap monitors on the stage streams inside u_loc (read by hierarchical name)
    stream_monitor #(.DATA_W(GREY_W), .PLUSARG("tap_grayscale=%s")) u_tap_gray (
        .clk(clk), .cycle(cycle), .valid(u_loc.a_valid), .sof(u_loc.a_sof), .eol(u_loc.a_eol),
        .x({{(16 - X_W){1'b0}}, u_loc.a_x}), .y({{(16 - Y_W){1'b0}}, u_loc.a_y}),
        .data(u_loc.a_data), .flush(done), .count());
    stream_monitor #(.DATA_W(3 * GW), .PLUSARG("tap_sobel=%s")) u_tap_sobel (
        .clk(clk), .cycle(cycle), .valid(u_loc.b_valid), .sof(u_loc.b_sof), .eol(u_loc.b_eol),
        .x({{(16 - X_W){1'b0}}, u_loc.b_x}), .y({{(16 - Y_W){1'b0}}, u_loc.b_y}),
        .data({u_loc.b_gx, u_loc.b_gy, u_loc.b_mag}), .flush(done), .count());
    stream_monitor #(.DATA_W(1), .PLUSARG("tap_threshold=%s")) u_tap_thresh (
        .clk(clk), .cycle(cycle), .valid(u_loc.c_valid), .sof(u_loc.c_sof), .eol(u_loc.c_eol),
        .x({{(16 - X_W){1'b0}}, u_loc.c_x}), .y({{(16 - Y_W){1'b0}}, u_loc.c_y}),
        .data(u_loc.c_data), .flush(done), .count());
endmodule
`resetall
