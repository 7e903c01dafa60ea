// core_chip -- the C++-driven speed bound of the longest chain, the whole chip from the
// camera's pins (scripts/bench_demosaic.py --core --chain chip): rtl/chip_top.v (cam_rx ->
// demosaic -> colour_disc -> noise_filter -> tracker -> ppir_meas + 2 ppir -> formation ->
// 3 rc5_tx, overlay, regmap) as tb/chip/tb_chip.v holds it, with the ports of
// core_demosaic.v: m_*: the overlay's picture (m_data {R, G, B}); err[0]: any of the chip's
// flags (err_o[7:0]), err[1]: chip_top's cam_rx (err_o[8]). Besides (core_main.cpp built with
// -DCORE_RECORDS): the tracker's per-frame record, r_valid at res_valid_o and r_data =
// {ok, cx of robots 2..0, cy of robots 2..0} (64 bits at 1280x1024). The register write port
// is tied off: the chip runs on its reset image (the register map's defaults at the frame
// size), as the bare bench does. No harness, no monitors, no taps.
`timescale 1ns/1ps
`default_nettype none
module core_chip #(
    parameter integer WIDTH         = 1280,
    parameter integer HEIGHT        = 1024,
    parameter integer PATTERN       = 1,
    parameter integer ALGO          = 1,
    parameter integer SUPPORT       = 1,
    parameter integer REG_WORDS     = 76,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter integer CARRIER_CLKS  = 2139,
    parameter integer MARK_CLKS     = 713,
    parameter integer HALF_BIT_CLKS = 68453,
    parameter integer REPEAT_CLKS   = 8760906,
    parameter integer SECURITY      = 0,
    parameter integer SLOT_W        = 32
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        fval,
    input  wire        lval,
    input  wire [11:0] data,
    output wire        m_valid,
    output wire        m_sof,
    output wire        m_eol,
    output wire [15:0] m_x,
    output wire [15:0] m_y,
    output wire [35:0] m_data,
    output wire [1:0]  err,
    output wire        r_valid,
    output wire [63:0] r_data
);
    localparam integer X_W   = $clog2(WIDTH);
    localparam integer Y_W   = $clog2(HEIGHT);
    generate
        if (1 + 3 * X_W + 3 * Y_W > 64) begin : g_bad
            core_chip_record_wider_than_64_bits u_err ();
        end
    endgenerate
    wire [X_W-1:0]       x;
    wire [Y_W-1:0]       y;
    wire [11:0]          r, g, b;
    wire [8:0]           chip_err;
    wire                 res_ok;
    wire [3*X_W-1:0]     res_cx;
    wire [3*Y_W-1:0]     res_cy;
    chip_top #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO),
               .REG_WORDS(REG_WORDS), .REG_DEFAULTS(REG_DEFAULTS), .REG_MASKS(REG_MASKS),
               .CARRIER_CLKS(CARRIER_CLKS), .MARK_CLKS(MARK_CLKS),
               .HALF_BIT_CLKS(HALF_BIT_CLKS), .REPEAT_CLKS(REPEAT_CLKS),
               .SECURITY(SECURITY), .SLOT_W(SLOT_W), .SUPPORT(SUPPORT)) u_top (
        .clk(clk), .rst(rst), .fval_i(fval), .lval_i(lval), .data_i(data),
        .wr_we_i(1'b0), .wr_addr_i(8'd0), .wr_data_i(32'd0),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(x), .m_y(y),
        .m_r(r), .m_g(g), .m_b(b), .ir_o(), .bb_o(),
        .res_valid_o(r_valid), .res_ok_o(res_ok), .res_locked_o(), .res_lost_o(),
        .res_count_o(), .res_xmin_o(), .res_xmax_o(), .res_ymin_o(), .res_ymax_o(),
        .res_cx_o(res_cx), .res_cy_o(res_cy), .res_w_o(), .res_l_o(),
        .res_rx0_o(), .res_rx1_o(), .res_ry0_o(), .res_ry1_o(),
        .p_ratio_valid_o(), .p_rv_o(), .p_rh_o(), .p_dist_valid_o(), .p_rs_o(), .p_rc_o(),
        .err_o(chip_err));
    assign err[0] = |chip_err[7:0];
    assign err[1] = chip_err[8];
    assign m_x = {{(16 - X_W){1'b0}}, x};
    assign m_y = {{(16 - Y_W){1'b0}}, y};
    assign m_data = {r, g, b};
    assign r_data = {res_ok, res_cx, res_cy};   // zero-extended below 1280x1024
endmodule
`resetall
