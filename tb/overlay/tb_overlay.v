// tb_overlay -- bench top of rtl/overlay.v on the video harness: the source feeds 39-bit
// {R, G, B, motion, green, blue} samples straight to the overlay (CAM_RX 0); the enables and
// the six rectangles are the top's parameters (models/overlay.py Overlay.hdl_params; the
// zeros below are placeholders). Python side: tb/test_video.py via tb.kit.
`timescale 1ns/1ps
`default_nettype none
module tb_overlay #(
    parameter integer  WIDTH     = 32,
    parameter integer  HEIGHT    = 24,
    parameter integer  OV_EN     = 0,
    parameter [383:0]  OV_RECTS  = 0,
    parameter integer  MAX_WORDS = 32 * 24 * 4 + 16,
    parameter integer  CAM_RX    = 0
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire           clk, rst, s_valid, s_sof, s_eol, m_valid, m_sof, m_eol, err;
    wire [31:0]    cycle;
    wire [15:0]    s_x, s_y;
    wire [38:0]    s_data;
    wire [11:0]    m_r, m_g, m_b;
    wire [X_W-1:0] m_x;
    wire [Y_W-1:0] m_y;
    wire [8:0]     en = OV_EN;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(39), .OUT_W(36), .CAM_RX(CAM_RX),
                    .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data({m_r, m_g, m_b}), .err_i(err), .done_o(),
        .wr_we_o(), .wr_addr_o(), .wr_data_o());

    overlay #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data[38:3]), .s_mark(s_data[2:0]), .en_i(en), .rect_i(OV_RECTS),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .err_o(err));
endmodule
`resetall
