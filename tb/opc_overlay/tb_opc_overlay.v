// tb_opc_overlay -- the security-mode monitor chain on the video harness: the source feeds
// 36-bit {R, G, B} (the demosaicker's output format, CAM_RX 0) to rtl/opc.v; the motion marks
// go to rtl/overlay.v (s_mark = {motion, green 0, blue 0}), which paints them white over the
// picture. OPC gives the mark of a pixel about a line and a slot after the pixel (the noise
// filter needs the line below; docs/opc.md "Schedule and latency"), not after a fixed delay,
// so the RGB waits in rtl/pixel_fifo.v: pushed as the pixels enter, popped as their marks
// leave opc (the same raster order), read one clock later; the marks are delayed by that
// clock to meet it. rtl/regmap.v drives opc's K and bands and the overlay's enables and
// docking areas (models/regmap.py; the bank loads at the first pixel entering opc); the
// tracking windows are the top's parameter OV_WINS. The tap after the first stage records
// {R, G, B, motion, 0, 0} as the overlay takes it (+tap_opc). err_i: bit 0 opc or the FIFO
// (overflow, underflow), bit 1 overlay.
// Model: Chain(OpcTee(...), Overlay(regs=True)) (models/opc.py, models/overlay.py).
`timescale 1ns/1ps
`default_nettype none
module tb_opc_overlay #(
    parameter integer WIDTH     = 64,
    parameter integer HEIGHT    = 8,
    parameter integer SLOT_W    = 32,
    parameter integer REG_WORDS = 68,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter [191:0]  OV_WINS   = 0,
    parameter integer  OV_REGS   = 1,   // the overlay's settings: register map (always)
    parameter integer  MAX_WORDS = 64 * 8 * 4 + 16,
    parameter integer  CAM_RX    = 0
);
    localparam integer X_W     = $clog2(WIDTH);
    localparam integer Y_W     = $clog2(HEIGHT);
    localparam integer FIFO_W  = $clog2(2 * WIDTH + SLOT_W + 16);   // a line, a slot, margin
    wire               clk, rst, s_valid, s_sof, s_eol, done;
    wire [31:0]        cycle;
    wire [15:0]        s_x, s_y;
    wire [35:0]        s_data;
    wire [1:0]         err;
    wire               wr_we;
    wire [7:0]         wr_addr;
    wire [31:0]        wr_data;
    wire [REG_WORDS*32-1:0] regs;
    // opc -> (one clock, the FIFO's read) -> overlay
    wire               o_valid, o_sof, o_eol, o_mark, o_err, f_err;
    wire [X_W-1:0]     o_x;
    wire [Y_W-1:0]     o_y;
    wire [35:0]        rgb;
    reg                k_valid_q, k_sof_q, k_eol_q, k_mark_q;
    reg  [X_W-1:0]     k_x_q;
    reg  [Y_W-1:0]     k_y_q;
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
    opc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .SLOT_W(SLOT_W)) u_opc (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .k_i(regs[8'h18*32 +: 5]), .lo_r_i(regs[8'h19*32 +: 12]), .hi_r_i(regs[8'h1A*32 +: 12]),
        .lo_g_i(regs[8'h1B*32 +: 12]), .hi_g_i(regs[8'h1C*32 +: 12]),
        .lo_b_i(regs[8'h1D*32 +: 12]), .hi_b_i(regs[8'h1E*32 +: 12]), .m_valid(o_valid),
        .m_sof(o_sof), .m_eol(o_eol), .m_x(o_x), .m_y(o_y), .m_data(o_mark),
        .count_valid_o(), .count_o(), .err_o(o_err));

    pixel_fifo #(.DATA_W(36), .DEPTH_W(FIFO_W)) u_rgb (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_data(s_data), .rd_i(o_valid),
        .rd_data_o(rgb), .err_o(f_err));
    always @(posedge clk) begin
        k_valid_q <= o_valid;
        k_sof_q   <= o_sof;
        k_eol_q   <= o_eol;
        k_x_q     <= o_x;
        k_y_q     <= o_y;
        k_mark_q  <= o_mark;
        if (rst) k_valid_q <= 1'b0;
    end
    assign err[0] = o_err | f_err;
    stream_monitor #(.DATA_W(39), .PLUSARG("tap_opc=%s")) u_tap_opc (
        .clk(clk), .cycle(cycle), .valid(k_valid_q), .sof(k_sof_q), .eol(k_eol_q),
        .x({{(16 - X_W){1'b0}}, k_x_q}), .y({{(16 - Y_W){1'b0}}, k_y_q}),
        .data({rgb, k_mark_q, 2'b00}), .flush(done), .count());

    overlay #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) u_overlay (
        .clk(clk), .rst(rst), .s_valid(k_valid_q), .s_sof(k_sof_q), .s_eol(k_eol_q),
        .s_data(rgb), .s_mark({k_mark_q, 2'b00}), .en_i(regs[8'h20*32 +: 9]),
        .rect_i({OV_WINS, `REG(8'h35), `REG(8'h34), `REG(8'h33), `REG(8'h32), `REG(8'h31),
                 `REG(8'h30)}),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .err_o(err[1]));
    `undef REG
endmodule
`resetall
