// tb_chip -- the chip from the camera's pins (rtl/chip_top.v: cam_rx -> rtl/chip.v) on the
// video harness, the harness's camera pins straight into it (DUT_CAM 1: the harness takes
// chip_top's own cam_rx stream, read inside u_top, for its input monitor, and its flag). The harness records the overlay's picture (the chip's video output, 36-bit
// {R, G, B}) and drives the chip's register write port. Tap monitors (hierarchical: the
// chip's own streams) after demosaic (+tap_demosaic {R, G, B}), colour_disc
// (+tap_colour_disc {green, blue}), noise_filter (+tap_noise_filter) and the tracker's
// pass-through marks (+tap_tracker); record monitors of the tracker's per-frame results
// (tb/tracker/tracker_records.v: +trk_r0..2), of each PPIR (+ppir_f1_ratio {rv, rh},
// +ppir_f1_dist {rs, rc}, +ppir_f2_ratio, +ppir_f2_dist), of the formation controller's
// outputs (+formation, at its valid_o) and inputs (+fc_in, at its start_i, read at its
// ports) and of every change of each robot's IR pins (+ir_r0..2: {bb, ir}, a record on the clock after the edge that changes them, as
// tb/rc5_tx/tb_rc5_tx.v). The record monitors flush while `done` or `py_flush` is high
// (tb/chip/test_chip.py raises py_flush at the end of each frame's window).
// With SECURITY = 1 (OPC in the chip) a tap after opc (+tap_opc, its motion marks).
// err_i: the chip's err_o (bit 0 demosaic ... 6 rc5_tx, 7 opc); chip_top's cam_rx (its bit 8)
// above them.
// Parameters: the chip's (models/chip.py, tb/chip/bench.py); the zeros are placeholders.
`timescale 1ns/1ps
`default_nettype none
module tb_chip #(
    parameter integer WIDTH         = 64,
    parameter integer HEIGHT        = 48,
    parameter integer PATTERN       = 1,
    parameter integer ALGO          = 1,
    parameter integer DATA_W        = 2,     // the noise filter's marks (the chip's: 2)
    parameter integer SUPPORT       = 0,     // its mark support colours (the model's stage)
    parameter integer REG_WORDS     = 76,
    parameter [REG_WORDS*32-1:0] REG_DEFAULTS = 0,
    parameter [REG_WORDS*32-1:0] REG_MASKS    = 0,
    parameter integer CARRIER_CLKS  = 4,
    parameter integer MARK_CLKS     = 1,
    parameter integer HALF_BIT_CLKS = 16,
    parameter integer REPEAT_CLKS   = 1000,
    parameter integer SECURITY      = 0,
    parameter integer SLOT_W        = 32,
    parameter integer MAX_WORDS     = 64 * 48 * 4 + 16,
    parameter integer CAM_RX        = 1
);
    localparam integer X_W   = $clog2(WIDTH);
    localparam integer Y_W   = $clog2(HEIGHT);
    localparam integer CNT_W = $clog2(WIDTH * HEIGHT + 1);
    generate
        if (DATA_W != 2) begin : g_bad
            tb_chip_noise_filter_marks_are_two_bits u_err ();
        end
    endgenerate
    wire              clk, rst, done;
    wire [31:0]       cycle;
    wire              cam_fval, cam_lval;
    wire [11:0]       cam_data;
    wire [8:0]        err;
    wire              wr_we;
    wire [7:0]        wr_addr;
    wire [31:0]       wr_data;
    reg               py_flush /*verilator public_flat_rw*/ = 1'b0;
    wire              flush = done | py_flush;
    wire              m_valid, m_sof, m_eol;
    wire [X_W-1:0]    m_x;
    wire [Y_W-1:0]    m_y;
    wire [11:0]       m_r, m_g, m_b;
    wire [2:0]        ir, bb;
    wire              res_valid, res_ok;
    wire [2:0]        res_locked, res_lost;
    wire [3*CNT_W-1:0] res_count;
    wire [3*X_W-1:0]  res_xmin, res_xmax, res_cx, res_rx0, res_rx1;
    wire [3*Y_W-1:0]  res_ymin, res_ymax, res_cy, res_ry0, res_ry1;
    wire [3*(X_W+1)-1:0] res_w;
    wire [3*(Y_W+1)-1:0] res_l;
    wire [1:0]        p_rvalid, p_dvalid;
    wire [31:0]       p_rv, p_rh, p_rs, p_rc;

    video_harness #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .IN_W(12), .OUT_W(36),
                    .CAM_RX(CAM_RX), .MAX_WORDS(MAX_WORDS), .ERR_N(8), .DUT_CAM(1)) h (
        .clk(clk), .rst(rst), .cycle(cycle),
        .s_valid(), .s_sof(), .s_eol(), .s_x(), .s_y(), .s_data(),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x({{(16 - X_W){1'b0}}, m_x}),
        .m_y({{(16 - Y_W){1'b0}}, m_y}), .m_data({m_r, m_g, m_b}), .err_i(err[7:0]),
        .done_o(done),
        .cam_fval_o(cam_fval), .cam_lval_o(cam_lval), .cam_data_o(cam_data),
        .dut_rx_valid_i(u_top.b_valid), .dut_rx_sof_i(u_top.b_sof), .dut_rx_eol_i(u_top.b_eol),
        .dut_rx_x_i({{(16 - X_W){1'b0}}, u_top.b_x}), .dut_rx_y_i({{(16 - Y_W){1'b0}}, u_top.b_y}),
        .dut_rx_data_i(u_top.b_data), .dut_rx_err_i(err[8]),
        .wr_we_o(wr_we), .wr_addr_o(wr_addr), .wr_data_o(wr_data));

    chip_top #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO),
           .REG_WORDS(REG_WORDS), .REG_DEFAULTS(REG_DEFAULTS), .REG_MASKS(REG_MASKS),
           .CARRIER_CLKS(CARRIER_CLKS), .MARK_CLKS(MARK_CLKS), .HALF_BIT_CLKS(HALF_BIT_CLKS),
           .REPEAT_CLKS(REPEAT_CLKS), .SECURITY(SECURITY), .SLOT_W(SLOT_W),
           .SUPPORT(SUPPORT)) u_top (
        .clk(clk), .rst(rst), .fval_i(cam_fval), .lval_i(cam_lval), .data_i(cam_data),
        .wr_we_i(wr_we), .wr_addr_i(wr_addr), .wr_data_i(wr_data),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .ir_o(ir), .bb_o(bb),
        .res_valid_o(res_valid), .res_ok_o(res_ok), .res_locked_o(res_locked),
        .res_lost_o(res_lost), .res_count_o(res_count), .res_xmin_o(res_xmin),
        .res_xmax_o(res_xmax), .res_ymin_o(res_ymin), .res_ymax_o(res_ymax),
        .res_cx_o(res_cx), .res_cy_o(res_cy), .res_w_o(res_w), .res_l_o(res_l),
        .res_rx0_o(res_rx0), .res_rx1_o(res_rx1), .res_ry0_o(res_ry0), .res_ry1_o(res_ry1),
        .p_ratio_valid_o(p_rvalid), .p_rv_o(p_rv), .p_rh_o(p_rh), .p_dist_valid_o(p_dvalid),
        .p_rs_o(p_rs), .p_rc_o(p_rc), .err_o(err));

    // ---- the chip's streams (hierarchical references into u_chip)
    stream_monitor #(.DATA_W(36), .PLUSARG("tap_demosaic=%s")) u_tap_demosaic (
        .clk(clk), .cycle(cycle), .valid(u_top.u_chip.d_valid), .sof(u_top.u_chip.d_sof),
        .eol(u_top.u_chip.d_eol), .x({{(16 - X_W){1'b0}}, u_top.u_chip.d_x}),
        .y({{(16 - Y_W){1'b0}}, u_top.u_chip.d_y}), .data({u_top.u_chip.d_r, u_top.u_chip.d_g, u_top.u_chip.d_b}),
        .flush(done), .count());
    stream_monitor #(.DATA_W(2), .PLUSARG("tap_colour_disc=%s")) u_tap_colour_disc (
        .clk(clk), .cycle(cycle), .valid(u_top.u_chip.c_valid), .sof(u_top.u_chip.c_sof),
        .eol(u_top.u_chip.c_eol), .x({{(16 - X_W){1'b0}}, u_top.u_chip.c_x}),
        .y({{(16 - Y_W){1'b0}}, u_top.u_chip.c_y}), .data(u_top.u_chip.c_data), .flush(done), .count());
    stream_monitor #(.DATA_W(2), .PLUSARG("tap_noise_filter=%s")) u_tap_noise_filter (
        .clk(clk), .cycle(cycle), .valid(u_top.u_chip.n_valid), .sof(u_top.u_chip.n_sof),
        .eol(u_top.u_chip.n_eol), .x({{(16 - X_W){1'b0}}, u_top.u_chip.n_x}),
        .y({{(16 - Y_W){1'b0}}, u_top.u_chip.n_y}), .data(u_top.u_chip.n_data), .flush(done), .count());
    stream_monitor #(.DATA_W(2), .PLUSARG("tap_tracker=%s")) u_tap_tracker (
        .clk(clk), .cycle(cycle), .valid(u_top.u_chip.t_valid), .sof(u_top.u_chip.t_sof),
        .eol(u_top.u_chip.t_eol), .x({{(16 - X_W){1'b0}}, u_top.u_chip.t_x}),
        .y({{(16 - Y_W){1'b0}}, u_top.u_chip.t_y}), .data(u_top.u_chip.t_data), .flush(done), .count());

    generate
        if (SECURITY != 0) begin : g_tap_opc
            stream_monitor #(.DATA_W(1), .PLUSARG("tap_opc=%s")) u_tap_opc (
                .clk(clk), .cycle(cycle), .valid(u_top.u_chip.g_sec.o_valid),
                .sof(u_top.u_chip.g_sec.o_sof), .eol(u_top.u_chip.g_sec.o_eol),
                .x({{(16 - X_W){1'b0}}, u_top.u_chip.g_sec.o_x}),
                .y({{(16 - Y_W){1'b0}}, u_top.u_chip.g_sec.o_y}), .data(u_top.u_chip.g_sec.o_mark),
                .flush(done), .count());
        end
    endgenerate

    // ---- per-frame records
    tracker_records #(.X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_rec (
        .clk(clk), .cycle(cycle), .flush(flush), .res_valid(res_valid), .res_ok(res_ok),
        .res_locked(res_locked), .res_lost(res_lost), .res_count(res_count),
        .res_xmin(res_xmin), .res_xmax(res_xmax), .res_ymin(res_ymin), .res_ymax(res_ymax),
        .res_cx(res_cx), .res_cy(res_cy), .res_w(res_w), .res_l(res_l), .res_rx0(res_rx0),
        .res_rx1(res_rx1), .res_ry0(res_ry0), .res_ry1(res_ry1));
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f1_ratio=%s")) u_f1_ratio (
        .clk(clk), .cycle(cycle), .valid(p_rvalid[0]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({p_rv[15:0], p_rh[15:0]}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f1_dist=%s")) u_f1_dist (
        .clk(clk), .cycle(cycle), .valid(p_dvalid[0]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({p_rs[15:0], p_rc[15:0]}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f2_ratio=%s")) u_f2_ratio (
        .clk(clk), .cycle(cycle), .valid(p_rvalid[1]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({p_rv[31:16], p_rh[31:16]}), .flush(flush), .count());
    stream_monitor #(.DATA_W(32), .PLUSARG("ppir_f2_dist=%s")) u_f2_dist (
        .clk(clk), .cycle(cycle), .valid(p_dvalid[1]), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({p_rs[31:16], p_rc[31:16]}), .flush(flush), .count());

    // ---- the formation controller's outputs at valid_o (+formation=F), concatenated as
    // tb/formation/tb_formation.v does (tb/formation/test_formation.py SPEC): per robot r
    // {motion, speed, send, cmd, phase, stale, m, nx, ny}, then per follower {ran, arm,
    // state, b_ok, bx, by, ax, ay, level, h_ab, timer}
    wire [77:0]  fc_rob;
    wire [215:0] fc_fol;
    genvar g;
    generate
        for (g = 0; g < 3; g = g + 1) begin : g_fr
            assign fc_rob[77 - 26*g -: 26] = {u_top.u_chip.fc_motion[2*g +: 2], u_top.u_chip.fc_speed[3*g +: 3],
                                             u_top.u_chip.fc_send[g], u_top.u_chip.fc_cmd[4*g +: 4],
                                             u_top.u_chip.fc_phase[2*g +: 2], u_top.u_chip.fc_stale[g],
                                             u_top.u_chip.fc_hm[11*g +: 11], u_top.u_chip.fc_hnx[g],
                                             u_top.u_chip.fc_hny[g]};
        end
        for (g = 0; g < 2; g = g + 1) begin : g_ff
            assign fc_fol[215 - 108*g -: 108] = {u_top.u_chip.fc_ran[g], u_top.u_chip.fc_arm[g],
                                                u_top.u_chip.fc_sbs[2*g +: 2], u_top.u_chip.fc_bok[g],
                                                u_top.u_chip.fc_bx[18*g +: 18], u_top.u_chip.fc_by[18*g +: 18],
                                                u_top.u_chip.fc_ax[18*g +: 18], u_top.u_chip.fc_ay[18*g +: 18],
                                                u_top.u_chip.fc_level[3*g +: 3],
                                                u_top.u_chip.fc_hab[18*g +: 18],
                                                u_top.u_chip.fc_timer[10*g +: 10]};
        end
    endgenerate
    stream_monitor #(.DATA_W(294), .PLUSARG("formation=%s")) u_formation_rec (
        .clk(clk), .cycle(cycle), .valid(u_top.u_chip.fc_valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({fc_rob, fc_fol}), .flush(flush), .count());

    // ---- the formation controller's inputs at its start_i (+fc_in=F), read at u_formation's
    // ports (after rtl/chip.v's wiring; models/chip.py FC_IN_SPEC): ok, per robot r {locked,
    // lost, xmin, xmax, ymin, ymax, w, l}, per follower f {ppir_ok, rv, rh}, rv and rh
    // recorded as 0 when ppir_ok is 0 (no PPIR result that frame: the controller's model
    // takes none, the RTL holds the last)
    localparam integer FI_RW = 2 + 3 * X_W + 3 * Y_W + 2;
    wire [3*FI_RW-1:0] fi_rob;
    wire [65:0]        fi_fol;
    generate
        for (g = 0; g < 3; g = g + 1) begin : g_fi
            assign fi_rob[3*FI_RW - 1 - FI_RW*g -: FI_RW] = {
                u_top.u_chip.u_formation.locked_i[g], u_top.u_chip.u_formation.lost_i[g],
                u_top.u_chip.u_formation.xmin_i[g*X_W +: X_W],
                u_top.u_chip.u_formation.xmax_i[g*X_W +: X_W],
                u_top.u_chip.u_formation.ymin_i[g*Y_W +: Y_W],
                u_top.u_chip.u_formation.ymax_i[g*Y_W +: Y_W],
                u_top.u_chip.u_formation.w_i[g*(X_W+1) +: X_W+1],
                u_top.u_chip.u_formation.l_i[g*(Y_W+1) +: Y_W+1]};
        end
        for (g = 0; g < 2; g = g + 1) begin : g_fo
            wire ok = u_top.u_chip.u_formation.ppir_ok_i[g];
            assign fi_fol[65 - 33*g -: 33] = {ok,
                ok ? u_top.u_chip.u_formation.rv_i[16*g +: 16] : 16'd0,
                ok ? u_top.u_chip.u_formation.rh_i[16*g +: 16] : 16'd0};
        end
    endgenerate
    stream_monitor #(.DATA_W(1 + 3 * FI_RW + 66), .PLUSARG("fc_in=%s")) u_fc_in_rec (
        .clk(clk), .cycle(cycle), .valid(u_top.u_chip.u_formation.start_i), .sof(1'b0),
        .eol(1'b0), .x(16'd0), .y(16'd0), .data({u_top.u_chip.u_formation.ok_i, fi_rob, fi_fol}),
        .flush(flush), .count());

    // ---- the IR pins: a record per change of {bb, ir} of each robot
    genvar r;
    generate
        for (r = 0; r < 3; r = r + 1) begin : g_ir
            reg [1:0] prev_q = 2'b00;
            always @(posedge clk) prev_q <= {bb[r], ir[r]};
            wire changed = ({bb[r], ir[r]} != prev_q);
            stream_monitor #(.DATA_W(2), .PLUSARG(r == 0 ? "ir_r0=%s" : r == 1 ? "ir_r1=%s" :
                                                  "ir_r2=%s")) u_mon (
                .clk(clk), .cycle(cycle), .valid(changed), .sof(1'b0), .eol(1'b0),
                .x(16'd0), .y(16'd0), .data({bb[r], ir[r]}), .flush(flush), .count());
        end
    endgenerate
endmodule
`resetall
