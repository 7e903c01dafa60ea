// tb_overlay -- bench top of rtl/overlay.v on the video harness: the source feeds 39-bit
// {R, G, B, motion, green, blue} samples straight to the overlay (CAM_RX 0). OV_REGS 0: the
// enables and the six rectangles are the top's parameters OV_EN, OV_RECTS. OV_REGS 1: the
// enables and docking areas come from rtl/regmap.v's *live* bank (written by the harness's
// write port, changing at once, even in mid-frame), the windows from OV_WINS: the overlay's
// own sampling at its first pixel is what keeps a frame whole. (models/overlay.py
// Overlay.hdl_params; the zeros below are placeholders.) Python side: tb/test_video.py.
`timescale 1ns/1ps
`default_nettype none
module tb_overlay #(
    parameter integer  WIDTH     = 32,
    parameter integer  HEIGHT    = 24,
    parameter integer  OV_EN     = 0,
    parameter [383:0]  OV_RECTS  = 0,
    parameter integer  OV_REGS   = 0,
    parameter [191:0]  OV_WINS   = 0,
    parameter integer  REG_WORDS = 68,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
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
    wire [8:0]     en;
    wire [383:0]   rects;
    wire           wr_we;
    wire [7:0]     wr_addr;
    wire [31:0]    wr_data;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(39), .OUT_W(36), .CAM_RX(CAM_RX),
                    .MAX_WORDS(MAX_WORDS), .ERR_N(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data({m_r, m_g, m_b}), .err_i(err), .done_o(),
        .wr_we_o(wr_we), .wr_addr_o(wr_addr), .wr_data_o(wr_data));

    generate
        if (OV_REGS != 0) begin : g_regs
            wire [REG_WORDS*32-1:0] live;
            regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(REG_WORDS), .DEFAULTS(REG_DEFAULTS),
                     .MASKS(REG_MASKS)) u_regmap (
                .clk(clk), .rst(rst), .wr_we_i(wr_we), .wr_addr_i(wr_addr),
                .wr_data_i(wr_data), .frame_i(1'b0), .regs_o(), .live_o(live));
            // addresses: models/regmap.py (ov_enable 0x20, dock<k>_p0/p1 0x30..0x35)
            assign en    = live[8'h20*32 +: 9];
            assign rects = {OV_WINS, live[8'h30*32 +: 6*32]};
        end else begin : g_params
            assign en    = OV_EN;
            assign rects = OV_RECTS;
        end
    endgenerate

    overlay #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) dut (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol),
        .s_data(s_data[38:3]), .s_mark(s_data[2:0]), .en_i(en), .rect_i(rects),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .err_o(err));
endmodule
`resetall
