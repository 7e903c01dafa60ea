// security -- the security-mode (OPC motion detection) chain as one synthesizable block:
//
//   D5M pins (fval_i, lval_i, data_i)
//     --> cam_rx --12-bit Bayer stream--> demosaic --{R, G, B}--> opc --> m_* (motion marks)
//   wr_* --> regmap (active bank, loaded at the first pixel entering opc) --> opc's K, bands
//
// The same cores, parameters and wiring as the bench top tb/security/tb_security.v (which has
// the harness's cam_rx in front and a tap monitor after the demosaicker); this top exists so
// that `make synth` / `make pnr` measure the chain as one netlist (tb/cores.py entry
// "security").
//
// Ports: the camera pins in; the register write port (wr_we_i, wr_addr_i, wr_data_i:
// rtl/regmap.v; addresses models/regmap.py TABLE, docs/registers.md: opc_k 0x18, opc_lo_r ..
// opc_hi_b 0x19..0x1E); opc's mark stream out (m_data 1: motion) and its per-frame slot
// count (count_valid_o, count_o); err_o, one sticky bit per stage: bit 0 cam_rx, bit 1
// demosaic, bit 2 opc.
//
// Parameters: WIDTH, HEIGHT (pixels); PATTERN, ALGO (rtl/demosaic.v); SLOT_W (rtl/opc.v);
// REG_WORDS, REG_DEFAULTS, REG_MASKS (rtl/regmap.v's N_WORDS, DEFAULTS, MASKS: the project's
// table from models.regmap.hdl_params; the zeros below are placeholders, not settings).
`default_nettype none
module security #(
    parameter integer WIDTH     = 1280,
    parameter integer HEIGHT    = 1024,
    parameter integer PATTERN   = 1,       // GRBG, the D5M
    parameter integer ALGO      = 1,       // linear (Yu 2011 Table 4.1)
    parameter integer SLOT_W    = 32,
    parameter integer REG_WORDS = 68,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter integer X_W       = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W       = (HEIGHT > 1) ? $clog2(HEIGHT) : 1,  // row counter width
    parameter integer COUNT_W   = $clog2((WIDTH / SLOT_W) * HEIGHT + 1)  // opc's slot count
) (
    input  wire               clk,
    input  wire               rst,
    input  wire               fval_i,
    input  wire               lval_i,
    input  wire [11:0]        data_i,
    input  wire               wr_we_i,
    input  wire [7:0]         wr_addr_i,
    input  wire [31:0]        wr_data_i,
    output wire               m_valid,
    output wire               m_sof,
    output wire               m_eol,
    output wire [X_W-1:0]     m_x,
    output wire [Y_W-1:0]     m_y,
    output wire               m_data,
    output wire               count_valid_o,
    output wire [COUNT_W-1:0] count_o,
    output wire [2:0]         err_o
);
    // cam_rx -> demosaic
    wire           b_valid, b_sof, b_eol;
    wire [11:0]    b_data;
    // demosaic -> opc
    wire           d_valid, d_sof, d_eol;
    wire [11:0]    d_r, d_g, d_b;
    // the register file's active bank; opc reads seven of its words
    /* verilator lint_off UNUSEDSIGNAL */
    wire [REG_WORDS*32-1:0] regs;
    wire [REG_WORDS*32-1:0] live;          // the live bank: no reader in this chain
    // the stages' own pixel coordinates: the next stage counts its own; not used, so
    // synthesis removes their counters
    wire [X_W-1:0] b_x, d_x;
    wire [Y_W-1:0] b_y, d_y;
    /* verilator lint_on UNUSEDSIGNAL */

    cam_rx #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(12)) u_cam_rx (
        .clk(clk), .rst(rst), .fval_i(fval_i), .lval_i(lval_i), .data_i(data_i),
        .m_valid(b_valid), .m_sof(b_sof), .m_eol(b_eol), .m_x(b_x), .m_y(b_y), .m_data(b_data),
        .err_o(err_o[0]));

    demosaic #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .DATA_W(12))
        u_demosaic (
        .clk(clk), .rst(rst), .s_valid(b_valid), .s_sof(b_sof), .s_eol(b_eol), .s_data(b_data),
        .m_valid(d_valid), .m_sof(d_sof), .m_eol(d_eol), .m_x(d_x), .m_y(d_y),
        .m_r(d_r), .m_g(d_g), .m_b(d_b), .err_o(err_o[1]));

    regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(REG_WORDS), .DEFAULTS(REG_DEFAULTS),
             .MASKS(REG_MASKS)) u_regmap (
        .clk(clk), .rst(rst), .wr_we_i(wr_we_i), .wr_addr_i(wr_addr_i), .wr_data_i(wr_data_i),
        .frame_i(d_valid & d_sof), .regs_o(regs), .live_o(live));

    // register fields (addresses: models/regmap.py TABLE, docs/registers.md)
    opc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .SLOT_W(SLOT_W), .X_W(X_W), .Y_W(Y_W),
          .COUNT_W(COUNT_W)) u_opc (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
        .s_data({d_r, d_g, d_b}),
        .k_i(regs[8'h18*32 +: 5]), .lo_r_i(regs[8'h19*32 +: 12]), .hi_r_i(regs[8'h1A*32 +: 12]),
        .lo_g_i(regs[8'h1B*32 +: 12]), .hi_g_i(regs[8'h1C*32 +: 12]),
        .lo_b_i(regs[8'h1D*32 +: 12]), .hi_b_i(regs[8'h1E*32 +: 12]),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_data(m_data), .count_valid_o(count_valid_o), .count_o(count_o), .err_o(err_o[2]));
endmodule
`resetall
