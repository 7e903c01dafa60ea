// tb_security -- the security-mode chain as the chip feeds it: camera -> cam_rx (the harness's)
// -> demosaic -> opc, on the video harness. A tap monitor after demosaic ({R, G, B},
// +tap_demosaic); the harness records opc's per-pixel motion marks. OPC's K and bands come from
// rtl/regmap.v's active bank (models/regmap.py opc_k, opc_lo_r .. opc_hi_b), which loads at
// the first pixel entering opc (d_valid & d_sof), as in tb/opc/tb_opc.v.
// err_i: bit 0 demosaic, bit 1 opc (cam_rx above them).
// Python side: tb/test_video.py via tb.kit (tests/test_opc.py: the security chain tests).
`timescale 1ns/1ps
`default_nettype none
module tb_security #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 32,
    parameter integer PATTERN   = 1,
    parameter integer ALGO      = 1,
    parameter integer SLOT_W    = 32,
    parameter integer REG_WORDS = 68,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter integer MAX_WORDS = 64 * 32 * 4 + 16,
    parameter integer CAM_RX    = 1
);
    localparam integer X_W = $clog2(WIDTH);
    localparam integer Y_W = $clog2(HEIGHT);
    wire              clk, rst, s_valid, s_sof, s_eol, done;
    wire [31:0]       cycle;
    wire [15:0]       s_x, s_y;
    wire [11:0]       s_data;
    wire [1:0]        err;
    wire              wr_we;
    wire [7:0]        wr_addr;
    wire [31:0]       wr_data;
    wire [REG_WORDS*32-1:0] regs;
    // demosaic -> opc
    wire              d_valid, d_sof, d_eol;
    wire [X_W-1:0]    d_x;
    wire [Y_W-1:0]    d_y;
    wire [11:0]       d_r, d_g, d_b;
    // opc -> harness
    wire              m_valid, m_sof, m_eol, m_data;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(1),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(2)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_x(s_x), .s_y(s_y), .s_data(s_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err), .done_o(done),
        .wr_we_o(wr_we), .wr_addr_o(wr_addr), .wr_data_o(wr_data));

    demosaic #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(12), .PATTERN(PATTERN), .ALGO(ALGO))
        u_demosaic (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .m_valid(d_valid), .m_sof(d_sof), .m_eol(d_eol), .m_x(d_x), .m_y(d_y),
        .m_r(d_r), .m_g(d_g), .m_b(d_b), .err_o(err[0]));
    stream_monitor #(.DATA_W(36), .PLUSARG("tap_demosaic=%s")) u_tap_demosaic (
        .clk(clk), .cycle(cycle), .valid(d_valid), .sof(d_sof), .eol(d_eol),
        .x({{(16 - X_W){1'b0}}, d_x}), .y({{(16 - Y_W){1'b0}}, d_y}), .data({d_r, d_g, d_b}),
        .flush(done), .count());

    regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(REG_WORDS), .DEFAULTS(REG_DEFAULTS),
             .MASKS(REG_MASKS)) u_regmap (
        .clk(clk), .rst(rst), .wr_we_i(wr_we), .wr_addr_i(wr_addr), .wr_data_i(wr_data),
        .frame_i(d_valid & d_sof), .regs_o(regs), .live_o());

    // register fields (addresses: models/regmap.py TABLE, docs/registers.md)
    opc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .SLOT_W(SLOT_W)) u_opc (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
        .s_data({d_r, d_g, d_b}),
        .k_i(regs[8'h18*32 +: 5]), .lo_r_i(regs[8'h19*32 +: 12]), .hi_r_i(regs[8'h1A*32 +: 12]),
        .lo_g_i(regs[8'h1B*32 +: 12]), .hi_g_i(regs[8'h1C*32 +: 12]),
        .lo_b_i(regs[8'h1D*32 +: 12]), .hi_b_i(regs[8'h1E*32 +: 12]),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .count_valid_o(), .count_o(), .err_o(err[1]));
endmodule
`resetall
