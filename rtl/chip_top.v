// chip_top -- the chip from the camera's pins: rtl/cam_rx.v in front of rtl/chip.v, the
// block that `make synth` / `make pnr` report as the chip (so its resources count the capture,
// as Yu 2011 Table 8.1's "capture / demosaic / VGA" row does) and that tb/chip simulates.
//
//   D5M pins (fval_i, lval_i, data_i) --> cam_rx --12-bit Bayer stream (b_*)--> chip
//
// Ports: the camera pins in (rtl/cam_rx.v); every other port is rtl/chip.v's; err_o is the
// chip's err_o (bits 7..0, rtl/chip.v) with cam_rx's sticky flag above them (bit 8).
// Parameters: rtl/chip.v's (the zeros are placeholders, not settings; SUPPORT as in chip.v).
// Latency: the chip's, plus cam_rx's 2 clocks (CAM_RX_LATENCY, models/stream.py).
`default_nettype none
module chip_top #(
    parameter integer WIDTH         = 1280,
    parameter integer HEIGHT        = 1024,
    parameter integer PATTERN       = 1,
    parameter integer ALGO          = 1,
    parameter integer REG_WORDS     = 76,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter integer CARRIER_CLKS  = 2139,
    parameter integer MARK_CLKS     = 713,
    parameter integer HALF_BIT_CLKS = 68453,
    parameter integer REPEAT_CLKS   = 8760906,
    parameter integer FIFO_W        = $clog2(3 * WIDTH + 64),
    parameter integer SECURITY      = 0,
    parameter integer SLOT_W        = 32,
    parameter integer SUPPORT       = 1,        // rtl/chip.v SUPPORT (rule A on blue)
    parameter integer X_W           = $clog2(WIDTH),
    parameter integer Y_W           = $clog2(HEIGHT),
    parameter integer CNT_W         = $clog2(WIDTH * HEIGHT + 1)
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 fval_i,
    input  wire                 lval_i,
    input  wire [11:0]          data_i,
    input  wire                 wr_we_i,
    input  wire [7:0]           wr_addr_i,
    input  wire [31:0]          wr_data_i,
    output wire                 m_valid,
    output wire                 m_sof,
    output wire                 m_eol,
    output wire [X_W-1:0]       m_x,
    output wire [Y_W-1:0]       m_y,
    output wire [11:0]          m_r,
    output wire [11:0]          m_g,
    output wire [11:0]          m_b,
    output wire [2:0]           ir_o,
    output wire [2:0]           bb_o,
    output wire                 res_valid_o,
    output wire                 res_ok_o,
    output wire [2:0]           res_locked_o,
    output wire [2:0]           res_lost_o,
    output wire [3*CNT_W-1:0]   res_count_o,
    output wire [3*X_W-1:0]     res_xmin_o,
    output wire [3*X_W-1:0]     res_xmax_o,
    output wire [3*Y_W-1:0]     res_ymin_o,
    output wire [3*Y_W-1:0]     res_ymax_o,
    output wire [3*X_W-1:0]     res_cx_o,
    output wire [3*Y_W-1:0]     res_cy_o,
    output wire [3*(X_W+1)-1:0] res_w_o,
    output wire [3*(Y_W+1)-1:0] res_l_o,
    output wire [3*X_W-1:0]     res_rx0_o,
    output wire [3*X_W-1:0]     res_rx1_o,
    output wire [3*Y_W-1:0]     res_ry0_o,
    output wire [3*Y_W-1:0]     res_ry1_o,
    output wire [1:0]           p_ratio_valid_o,
    output wire [31:0]          p_rv_o,
    output wire [31:0]          p_rh_o,
    output wire [1:0]           p_dist_valid_o,
    output wire [31:0]          p_rs_o,
    output wire [31:0]          p_rc_o,
    output wire [8:0]           err_o
);
    // cam_rx -> chip
    wire           b_valid, b_sof, b_eol;
    wire [11:0]    b_data;
    /* verilator lint_off UNUSEDSIGNAL */  // the chip's cores count columns and rows themselves
    wire [X_W-1:0] b_x;
    wire [Y_W-1:0] b_y;
    /* verilator lint_on UNUSEDSIGNAL */

    cam_rx #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(12)) u_cam_rx (
        .clk(clk), .rst(rst), .fval_i(fval_i), .lval_i(lval_i), .data_i(data_i),
        .m_valid(b_valid), .m_sof(b_sof), .m_eol(b_eol), .m_x(b_x), .m_y(b_y), .m_data(b_data),
        .err_o(err_o[8]));

    chip #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO),
           .REG_WORDS(REG_WORDS), .REG_DEFAULTS(REG_DEFAULTS), .REG_MASKS(REG_MASKS),
           .CARRIER_CLKS(CARRIER_CLKS), .MARK_CLKS(MARK_CLKS), .HALF_BIT_CLKS(HALF_BIT_CLKS),
           .REPEAT_CLKS(REPEAT_CLKS), .FIFO_W(FIFO_W), .SECURITY(SECURITY), .SLOT_W(SLOT_W),
           .SUPPORT(SUPPORT), .X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_chip (
        .clk(clk), .rst(rst), .s_valid(b_valid), .s_sof(b_sof), .s_eol(b_eol), .s_data(b_data),
        .wr_we_i(wr_we_i), .wr_addr_i(wr_addr_i), .wr_data_i(wr_data_i),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .ir_o(ir_o), .bb_o(bb_o),
        .res_valid_o(res_valid_o), .res_ok_o(res_ok_o), .res_locked_o(res_locked_o),
        .res_lost_o(res_lost_o), .res_count_o(res_count_o), .res_xmin_o(res_xmin_o),
        .res_xmax_o(res_xmax_o), .res_ymin_o(res_ymin_o), .res_ymax_o(res_ymax_o),
        .res_cx_o(res_cx_o), .res_cy_o(res_cy_o), .res_w_o(res_w_o), .res_l_o(res_l_o),
        .res_rx0_o(res_rx0_o), .res_rx1_o(res_rx1_o), .res_ry0_o(res_ry0_o),
        .res_ry1_o(res_ry1_o), .p_ratio_valid_o(p_ratio_valid_o), .p_rv_o(p_rv_o),
        .p_rh_o(p_rh_o), .p_dist_valid_o(p_dist_valid_o), .p_rs_o(p_rs_o), .p_rc_o(p_rc_o),
        .err_o(err_o[7:0]));
endmodule
`resetall
