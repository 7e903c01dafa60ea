// tb_security -- rtl/security.v (the security-mode chain: camera pins -> its own cam_rx ->
// demosaic -> regmap -> opc) on the video harness, the harness's camera pins straight into it
// (DUT_CAM 1: the harness takes the chain's own cam_rx stream, read inside u_dut, for its
// input monitor, and that cam_rx's error flag). A tap monitor after demosaic ({R, G, B},
// +tap_demosaic, read inside u_dut); the harness records opc's per-pixel motion marks. OPC's
// K and bands come from rtl/regmap.v's active bank (models/regmap.py opc_k, opc_lo_r ..
// opc_hi_b), which loads at the first pixel entering opc.
// err_i: bit 0 demosaic, bit 1 opc (security's err_o[2:1]); cam_rx's (err_o[0]) above them.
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
    localparam integer X_W = (WIDTH  > 1) ? $clog2(WIDTH)  : 1;
    localparam integer Y_W = (HEIGHT > 1) ? $clog2(HEIGHT) : 1;
    wire              clk, rst, done;
    wire [31:0]       cycle;
    wire [2:0]        err;
    wire              wr_we;
    wire [7:0]        wr_addr;
    wire [31:0]       wr_data;
    wire              cam_fval, cam_lval;
    wire [11:0]       cam_data;
    // opc -> harness
    wire              m_valid, m_sof, m_eol, m_data;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(1),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(2), .DUT_CAM(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(), .s_sof(), .s_eol(), .s_x(), .s_y(), .s_data(),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data(m_data), .err_i(err[2:1]), .done_o(done),
        .cam_fval_o(cam_fval), .cam_lval_o(cam_lval), .cam_data_o(cam_data),
        .dut_rx_valid_i(u_dut.b_valid), .dut_rx_sof_i(u_dut.b_sof), .dut_rx_eol_i(u_dut.b_eol),
        .dut_rx_x_i({{(16 - X_W){1'b0}}, u_dut.b_x}), .dut_rx_y_i({{(16 - Y_W){1'b0}}, u_dut.b_y}),
        .dut_rx_data_i(u_dut.b_data), .dut_rx_err_i(err[0]),
        .wr_we_o(wr_we), .wr_addr_o(wr_addr), .wr_data_o(wr_data));

    security #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .SLOT_W(SLOT_W),
               .REG_WORDS(REG_WORDS), .REG_DEFAULTS(REG_DEFAULTS), .REG_MASKS(REG_MASKS))
        u_dut (
        .clk(clk), .rst(rst), .fval_i(cam_fval), .lval_i(cam_lval), .data_i(cam_data),
        .wr_we_i(wr_we), .wr_addr_i(wr_addr), .wr_data_i(wr_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y), .m_data(m_data),
        .count_valid_o(), .count_o(), .err_o(err));

    stream_monitor #(.DATA_W(36), .PLUSARG("tap_demosaic=%s")) u_tap_demosaic (
        .clk(clk), .cycle(cycle), .valid(u_dut.d_valid), .sof(u_dut.d_sof), .eol(u_dut.d_eol),
        .x({{(16 - X_W){1'b0}}, u_dut.d_x}), .y({{(16 - Y_W){1'b0}}, u_dut.d_y}),
        .data({u_dut.d_r, u_dut.d_g, u_dut.d_b}), .flush(done), .count());
endmodule
`resetall
