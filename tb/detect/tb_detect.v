// tb_detect -- the detection chain on the video harness: camera -> cam_rx (in the harness)
// -> demosaic -> colour_disc -> noise_filter (tb/detect/detect_front.v, shared with tb_track),
// with tap monitors after demosaic ({R, G, B}, +tap_demosaic) and after colour_disc ({green,
// blue}, +tap_colour_disc). Scored per stage by
// tb/test_video.py against Chain(Demosaic, ColourDisc, NoiseFilter) (tests/test_detect.py).
// err_i: bit 0 demosaic, bit 1 colour_disc, bit 2 noise_filter (cam_rx above them). The
// colour_disc settings come from models/colour_disc.py as this top's parameters, tied to the
// core's settings ports; the zeros below are placeholders.
`timescale 1ns/1ps
`default_nettype none
module tb_detect #(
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
    parameter integer  DATA_W       = 2,     // noise filter: mark bits (green, blue)
    parameter integer  MAX_WORDS    = 64 * 48 * 4 + 16,
    parameter integer  CAM_RX       = 1
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire              clk, rst, s_valid, s_sof, s_eol, done;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [11:0]       s_data;
    wire [2:0]        err;
    // noise_filter -> harness
    wire              m_valid, m_sof, m_eol;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;
    wire [DATA_W-1:0] m_data;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(DATA_W),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(3)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o(done));

    detect_front #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .MODE(MODE),
                   .GREEN_TOL(GREEN_TOL), .GREEN_TSTAR(GREEN_TSTAR), .GREEN_SKIP_B(GREEN_SKIP_B),
                   .BLUE_TOL(BLUE_TOL), .BLUE_TSTAR(BLUE_TSTAR), .BLUE_SKIP_G(BLUE_SKIP_G),
                   .DATA_W(DATA_W)) u_front (
        .clk(clk), .rst(rst), .cycle(cycle), .done(done), .s_valid(s_valid), .s_sof(s_sof),
        .s_eol(s_eol), .s_data(s_data), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol),
        .m_x(m_x), .m_y(m_y), .m_data(m_data), .err_o(err));
endmodule
`resetall
