// tb_monitor -- the monitor branch with its settings from the register map, on the video
// harness: source (36-bit {R, G, B}, stream pins) -> colour_disc -> overlay, with rtl/regmap.v
// driving colour_disc's settings, the overlay's enables and the docking areas; the harness's
// write port (wr_*_o) writes the regmap from Python between frames (or in mid-frame, at a
// scheduled clock). The regmap's active bank loads at the first pixel entering the chain
// (s_valid & s_sof). {R, G, B} is delayed one register (colour_disc's latency) to meet its
// marks; the tap after colour_disc records {R, G, B, 0, green, blue} (+tap_colour_disc). The
// tracking windows are the top's parameter OV_WINS (a tracker drives them later).
// Model: Chain(MarkTee(regs=True), Overlay(regs=True)) (models/overlay.py), configured per
// frame from the register image (tests/test_monitor.py). err_i: bit 0 colour_disc, bit 1
// overlay. Register addresses and defaults: models/regmap.py (REG_DEFAULTS, REG_MASKS).
`timescale 1ns/1ps
`default_nettype none
module tb_monitor #(
    parameter integer        WIDTH        = 32,
    parameter integer        HEIGHT       = 24,
    parameter integer        REG_WORDS    = 68,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter [191:0]        OV_WINS      = 0,
    parameter integer        OV_REGS      = 1,   // the overlay's settings: register map (always)
    parameter integer        MAX_WORDS    = 32 * 24 * 4 + 16,
    parameter integer        CAM_RX       = 0
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire               clk, rst, s_valid, s_sof, s_eol, done;
    wire [31:0]        cycle;
    wire [15:0]        s_x, s_y;
    wire [35:0]        s_data;
    wire [1:0]         err;
    wire               wr_we;
    wire [7:0]         wr_addr;
    wire [31:0]        wr_data;
    wire [REG_WORDS*32-1:0] regs;
    // colour_disc -> overlay
    wire               c_valid, c_sof, c_eol;
    wire [X_W-1:0]     c_x;
    wire [Y_W-1:0]     c_y;
    wire [1:0]         c_marks;
    reg  [35:0]        rgb_q;
    // overlay -> harness
    wire               m_valid, m_sof, m_eol;
    wire [X_W-1:0]     m_x;
    wire [Y_W-1:0]     m_y;
    wire [11:0]        m_r, m_g, m_b;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(36), .OUT_W(36), .CAM_RX(CAM_RX),
                    .MAX_WORDS(MAX_WORDS), .ERR_N(2)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data({m_r, m_g, m_b}), .err_i(err), .done_o(done),
        .wr_we_o(wr_we), .wr_addr_o(wr_addr), .wr_data_o(wr_data));

    regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(REG_WORDS), .DEFAULTS(REG_DEFAULTS),
             .MASKS(REG_MASKS)) u_regmap (
        .clk(clk), .rst(rst), .wr_we_i(wr_we), .wr_addr_i(wr_addr), .wr_data_i(wr_data),
        .frame_i(s_valid & s_sof), .regs_o(regs), .live_o());

    // register fields (addresses: models/regmap.py TABLE, docs/registers.md)
    `define REG(a) regs[(a)*32 +: 32]
    colour_disc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) u_colour_disc (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .mode_i(regs[0*32]),
        .green_tol_i({regs[7*32 +: 12], regs[6*32 +: 12], regs[5*32 +: 12], regs[4*32 +: 12]}),
        .green_tstar_i({regs[11*32 +: 12], regs[10*32 +: 12], regs[9*32 +: 12],
                        regs[8*32 +: 12]}),
        .green_skip_b_i(regs[1*32]),
        .blue_tol_i({regs[15*32 +: 12], regs[14*32 +: 12], regs[13*32 +: 12],
                     regs[12*32 +: 12]}),
        .blue_tstar_i({regs[19*32 +: 12], regs[18*32 +: 12], regs[17*32 +: 12],
                       regs[16*32 +: 12]}),
        .blue_skip_g_i(regs[2*32]),
        .m_valid(c_valid), .m_sof(c_sof), .m_eol(c_eol), .m_x(c_x), .m_y(c_y),
        .m_data(c_marks), .err_o(err[0]));
    always @(posedge clk) if (s_valid) rgb_q <= s_data;     // meets colour_disc's marks
    stream_monitor #(.DATA_W(39), .PLUSARG("tap_colour_disc=%s")) u_tap_colour_disc (
        .clk(clk), .cycle(cycle), .valid(c_valid), .sof(c_sof), .eol(c_eol),
        .x({{(16 - X_W){1'b0}}, c_x}), .y({{(16 - Y_W){1'b0}}, c_y}),
        .data({rgb_q, 1'b0, c_marks}), .flush(done), .count());

    overlay #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) u_overlay (
        .clk(clk), .rst(rst), .s_valid(c_valid), .s_sof(c_sof), .s_eol(c_eol), .s_data(rgb_q),
        .s_mark({1'b0, c_marks}), .en_i(regs[8'h20*32 +: 9]),
        .rect_i({OV_WINS, `REG(8'h35), `REG(8'h34), `REG(8'h33), `REG(8'h32), `REG(8'h31),
                 `REG(8'h30)}),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .err_o(err[1]));
    `undef REG
endmodule
`resetall
