// chip -- the ubibot chip top: from the camera's stream to the robots' infrared pins and the
// monitor picture (docs/algorithms.md sections 2-8 and 11; Yu 2011 chapters 3-5).
//
// Purpose
//   One pixel per clock from rtl/cam_rx.v (the camera receiver in front of the chip):
//     demosaic -> colour_disc (green, blue) -> noise_filter -> rtl/track_core.v: tracker
//       (three robots) -> ppir_meas -> 2 x ppir (the followers' distances to the leader)
//       -> formation (rtl/formation.v) -> 3 x rc5_tx (one IR pin per robot, modulated and
//          baseband)
//   and the overlay branch: the demosaicked RGB waits in rtl/pixel_fifo.v beside
//   colour_disc and the noise filter's rows (pushed as a pixel enters colour_disc, popped as
//   its marks enter the tracker; the registered read meets the tracker's marks one clock
//   later), then rtl/overlay.v paints the tracker's marks, the docking areas and the
//   windows of the locked robots (the tracker's regions, taken at the overlay's first pixel).
//   rtl/regmap.v holds every runtime setting (models/regmap.py, docs/registers.md); its
//   active bank loads on the first pixel of a frame entering the chip (s_valid & s_sof).
//   Cores whose frame is still running then (the tracker, the overlay) take their settings
//   on their own first pixel; the PPIR settings are taken here on the tracker's first pixel.
//
// Formation and IR
//   rtl/formation.v runs once per frame from the tracker's records and the PPIR ratios
//   (start sampled 14 clocks after the tracker's closing sample; its outputs 51 clocks later,
//   models/formation.py) with the fc_* registers; its send_o / cmd_o drive the transmitters.
//   The host may drive a robot instead: register ir_cmd<r> = {host, cmd[3:0]}; while host is
//   set, robot r's rc5_tx gets cmd on the clock after each frame's first pixel (clock e when
//   the active bank loads: send_i on e + 1) and the controller's commands to it are dropped.
//
// Ports
//   clk, rst                          clock, synchronous active-high reset
//   s_valid, s_sof, s_eol, s_data     cam_rx's stream (12-bit Bayer samples)
//   wr_we_i, wr_addr_i, wr_data_i     register write port (rtl/regmap.v)
//   m_valid, m_sof, m_eol, m_x, m_y, m_r, m_g, m_b   the monitor picture (overlay), 12-bit RGB
//   ir_o[r], bb_o[r]                  robot r's IR pin (carrier-modulated) and baseband line
//   res_* (tracker), p_*_valid_o ... (PPIR)   per-frame results, for a host
//   err_o                             sticky flags: bit 0 demosaic, 1 colour_disc,
//                                     2 noise_filter, 3 tracker, 4 RGB FIFO, 5 overlay,
//                                     6 rc5_tx, 7 opc or its marks FIFO (SECURITY)
//
// Parameters
//   WIDTH, HEIGHT (pixels), PATTERN, ALGO (demosaic), REG_WORDS, REG_DEFAULTS, REG_MASKS
//   (from models/regmap.py: hdl_params at the frame size), CARRIER_CLKS, MARK_CLKS,
//   HALF_BIT_CLKS, REPEAT_CLKS (rc5_tx, models/rc5.py Timing), FIFO_W (log2 of the RGB
//   FIFO's depth: enough for the pixels between colour_disc's input and the overlay's),
//   SECURITY (1: OPC security mode, rtl/opc.v on the demosaicked RGB with its K and bands
//   from the register map, its motion marks in the overlay; ov_enable bit 2 shows them),
//   SLOT_W (OPC's slot), SUPPORT (the noise filter's mark support colours, {green, blue}:
//   1 = rule A on blue, the chip's; models/chip.py SUPPORT).
// Latency: the overlay's pixel is the tracker's input + 2 clocks; the tracker's records and
// the PPIR's as rtl/tracker.v and rtl/ppir_meas.v state.
`default_nettype none
module chip #(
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
    parameter integer SECURITY      = 0,        // 1: OPC security mode (motion marks)
    parameter integer SLOT_W        = 32,       // OPC's slot (pixels)
    parameter integer SUPPORT       = 1,        // the noise filter's mark support colours
    parameter integer X_W           = $clog2(WIDTH),
    parameter integer Y_W           = $clog2(HEIGHT),
    parameter integer CNT_W         = $clog2(WIDTH * HEIGHT + 1)
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 s_valid,
    input  wire                 s_sof,
    input  wire                 s_eol,
    input  wire [11:0]          s_data,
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
    output wire [1:0]           p_ratio_valid_o,   // follower f at bit f
    output wire [31:0]          p_rv_o,            // follower f at [16f +: 16]
    output wire [31:0]          p_rh_o,
    output wire [1:0]           p_dist_valid_o,
    output wire [31:0]          p_rs_o,
    output wire [31:0]          p_rc_o,
    output wire [7:0]           err_o
);
    wire [REG_WORDS*32-1:0] regs;
    /* verilator lint_off UNUSEDSIGNAL */
    wire [REG_WORDS*32-1:0] live;     // the live bank (no read port)
    wire [REG_WORDS*32-1:0] regs_u = regs;   // fields of no register
    /* verilator lint_on UNUSEDSIGNAL */
    `define REG(a) regs[(a)*32 +: 32]
    `define RF(a, lo, w) regs[(a)*32 + (lo) +: (w)]

    regmap #(.ADDR_W(8), .DATA_W(32), .N_WORDS(REG_WORDS), .DEFAULTS(REG_DEFAULTS),
             .MASKS(REG_MASKS)) u_regmap (
        .clk(clk), .rst(rst), .wr_we_i(wr_we_i), .wr_addr_i(wr_addr_i), .wr_data_i(wr_data_i),
        .frame_i(s_valid & s_sof), .regs_o(regs), .live_o(live));

    // ---------------------------------------------------------------- demosaic
    wire              d_valid, d_sof, d_eol;
    /* verilator lint_off UNUSEDSIGNAL */  // the cores count columns and rows themselves
    wire [X_W-1:0]    d_x;
    wire [Y_W-1:0]    d_y;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [11:0]       d_r, d_g, d_b;
    demosaic #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .PATTERN(PATTERN), .ALGO(ALGO), .DATA_W(12))
        u_demosaic (
        .clk(clk), .rst(rst), .s_valid(s_valid), .s_sof(s_sof), .s_eol(s_eol), .s_data(s_data),
        .m_valid(d_valid), .m_sof(d_sof), .m_eol(d_eol), .m_x(d_x), .m_y(d_y),
        .m_r(d_r), .m_g(d_g), .m_b(d_b), .err_o(err_o[0]));

    // ---------------------------------------------------------------- colour_disc
    wire              c_valid, c_sof, c_eol;
    /* verilator lint_off UNUSEDSIGNAL */  // the cores count columns and rows themselves
    wire [X_W-1:0]    c_x;
    wire [Y_W-1:0]    c_y;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [1:0]        c_data;
    colour_disc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) u_colour_disc (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
        .s_data({d_r, d_g, d_b}),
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
        .m_data(c_data), .err_o(err_o[1]));

    // ---------------------------------------------------------------- noise_filter
    wire              n_valid, n_sof, n_eol;
    /* verilator lint_off UNUSEDSIGNAL */  // the cores count columns and rows themselves
    wire [X_W-1:0]    n_x;
    wire [Y_W-1:0]    n_y;
    /* verilator lint_on UNUSEDSIGNAL */
    wire [1:0]        n_data;
    // the blue marks with the mark support rule (rule A: a blue mark counts only beside
    // another; docs/chip.md), the green ones (the overlay only) as filtered
    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(2), .SUPPORT(SUPPORT[1:0])) u_noise_filter (
        .clk(clk), .rst(rst), .s_valid(c_valid), .s_sof(c_sof), .s_eol(c_eol), .s_data(c_data),
        .m_valid(n_valid), .m_sof(n_sof), .m_eol(n_eol), .m_x(n_x), .m_y(n_y),
        .m_data(n_data), .err_o(err_o[2]));

    // ---------------------------------------------------------------- tracking block
    // tracker -> ppir_meas -> 2 x ppir (rtl/track_core.v); the PPIR's settings taken on the
    // tracker's first pixel of a frame (held for that frame)
    wire              t_valid, t_sof, t_eol;
    wire [X_W-1:0]    t_x;
    wire [Y_W-1:0]    t_y;
    wire [1:0]        t_data;
    wire [2:0]        locked;
    wire [3*X_W-1:0]  reg_x0, reg_x1;
    wire [3*Y_W-1:0]  reg_y0, reg_y1;
    reg [2:0] ppir_n_q;
    reg [1:0] ppir_tri_q;
    reg [7:0] ppir_beta_q;
    always @(posedge clk) begin
        if (n_valid & n_sof) begin
            ppir_n_q    <= `RF(8'h3A, 0, 3);
            ppir_tri_q  <= `RF(8'h3B, 0, 2);
            ppir_beta_q <= `RF(8'h3C, 0, 8);
        end
    end
    wire [1:0]      p_start;
    track_core #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .X_W(X_W), .Y_W(Y_W), .CNT_W(CNT_W)) u_core (
        .clk(clk), .rst(rst), .s_valid(n_valid), .s_sof(n_sof), .s_eol(n_eol), .s_data(n_data),
        .dock_x0_i({`RF(8'h34, 0, X_W), `RF(8'h32, 0, X_W), `RF(8'h30, 0, X_W)}),
        .dock_x1_i({`RF(8'h35, 0, X_W), `RF(8'h33, 0, X_W), `RF(8'h31, 0, X_W)}),
        .dock_y0_i({`RF(8'h34, 16, Y_W), `RF(8'h32, 16, Y_W), `RF(8'h30, 16, Y_W)}),
        .dock_y1_i({`RF(8'h35, 16, Y_W), `RF(8'h33, 16, Y_W), `RF(8'h31, 16, Y_W)}),
        .lock_thr_i(`RF(8'h36, 0, 16)), .lost_min_i(`RF(8'h37, 0, 16)),
        .win_k_i(`RF(8'h38, 0, 8)), .win_min_i(`RF(8'h39, 0, 8)),
        .ppir_n_i(ppir_n_q), .ppir_tri_i(ppir_tri_q), .ppir_beta_i(ppir_beta_q),
        .m_valid(t_valid), .m_sof(t_sof), .m_eol(t_eol), .m_x(t_x), .m_y(t_y), .m_data(t_data),
        .res_valid_o(res_valid_o), .res_ok_o(res_ok_o), .res_locked_o(res_locked_o),
        .res_lost_o(res_lost_o), .res_count_o(res_count_o), .res_xmin_o(res_xmin_o),
        .res_xmax_o(res_xmax_o), .res_ymin_o(res_ymin_o), .res_ymax_o(res_ymax_o),
        .res_cx_o(res_cx_o), .res_cy_o(res_cy_o), .res_w_o(res_w_o), .res_l_o(res_l_o),
        .res_rx0_o(res_rx0_o), .res_rx1_o(res_rx1_o), .res_ry0_o(res_ry0_o),
        .res_ry1_o(res_ry1_o), .locked_o(locked), .region_x0_o(reg_x0),
        .region_x1_o(reg_x1), .region_y0_o(reg_y0), .region_y1_o(reg_y1),
        .p_start_o(p_start), .p_ratio_valid_o(p_ratio_valid_o), .p_rv_o(p_rv_o),
        .p_rh_o(p_rh_o), .p_dist_valid_o(p_dist_valid_o), .p_rs_o(p_rs_o), .p_rc_o(p_rc_o),
        .err_o(err_o[3]));

    // ---------------------------------------------------------------- formation controller
    // started once per frame when the tracker's records and both PPIR ratios are final: the
    // tracker's close on clock c, its results written on edge c + 2 (res_valid_o), the PPIR's
    // ratios on edge c + 12; start_i sampled by edge c + 14 (FC_START_DELAY in models/chip.py)
    reg  [10:0]    fs_q;                      // res_valid_o delayed
    reg  [1:0]     pok_q;                     // PPIR f ran for this frame
    reg  [31:0]    prv_q, prh_q;              // its ratios, follower f at [16f +: 16]
    always @(posedge clk) begin
        fs_q <= rst ? 11'd0 : {fs_q[9:0], res_valid_o};
        if (rst | res_valid_o) pok_q <= 2'b00;
        else                   pok_q <= pok_q | p_start;
        if (p_ratio_valid_o[0]) begin
            prv_q[15:0] <= p_rv_o[15:0];
            prh_q[15:0] <= p_rh_o[15:0];
        end
        if (p_ratio_valid_o[1]) begin
            prv_q[31:16] <= p_rv_o[31:16];
            prh_q[31:16] <= p_rh_o[31:16];
        end
    end
    wire        fc_valid;
    wire [2:0]  fc_send;
    wire [11:0] fc_cmd;
    /* verilator lint_off UNUSEDSIGNAL */     // status outputs (the bench records them)
    wire        fc_busy;
    wire [5:0]  fc_motion, fc_phase, fc_level;
    wire [8:0]  fc_speed;
    wire [2:0]  fc_stale, fc_hnx, fc_hny;
    wire [32:0] fc_hm;
    wire [1:0]  fc_ran, fc_arm, fc_bok;
    wire [3:0]  fc_sbs;
    wire [35:0] fc_bx, fc_by, fc_ax, fc_ay, fc_hab;
    wire [19:0] fc_timer;
    /* verilator lint_on UNUSEDSIGNAL */
    formation #(.X_W(X_W), .Y_W(Y_W), .RATIO_W(16)) u_formation (
        .clk(clk), .rst(rst), .start_i(fs_q[10]), .ok_i(res_ok_o), .locked_i(res_locked_o),
        .lost_i(res_lost_o), .xmin_i(res_xmin_o), .xmax_i(res_xmax_o), .ymin_i(res_ymin_o),
        .ymax_i(res_ymax_o), .w_i(res_w_o), .l_i(res_l_o), .ppir_ok_i(pok_q), .rv_i(prv_q),
        .rh_i(prh_q), .enable_i(`RF(8'h43, 0, 1)), .shape_i(`RF(8'h40, 0, 3)),
        .spacing_i(`RF(8'h41, 0, 14)), .ac_i(`RF(8'h44, 0, 14)), .r0_i(`RF(8'h45, 0, 14)),
        .t_reset_i(`RF(8'h42, 0, 10)), .lead_speed_i(`RF(8'h46, 0, 3)),
        .head_min_i(`RF(8'h47, 0, 8)), .head0_m_i(`RF(8'h48, 0, 11)),
        .head0_nx_i(`RF(8'h48, 11, 1)), .head0_ny_i(`RF(8'h48, 12, 1)),
        .start_gap_i(`RF(8'h49, 0, 8)), .cmd_gap_i(`RF(8'h4A, 0, 4)),
        .lost_max_i(`RF(8'h4B, 0, 8)), .valid_o(fc_valid), .busy_o(fc_busy),
        .motion_o(fc_motion), .speed_o(fc_speed), .send_o(fc_send), .cmd_o(fc_cmd),
        .phase_o(fc_phase), .stale_o(fc_stale), .head_m_o(fc_hm), .head_nx_o(fc_hnx),
        .head_ny_o(fc_hny), .ran_o(fc_ran), .arm_o(fc_arm), .sb_state_o(fc_sbs),
        .b_ok_o(fc_bok), .bx_o(fc_bx), .by_o(fc_by), .ax_o(fc_ax), .ay_o(fc_ay),
        .level_o(fc_level), .h_ab_o(fc_hab), .timer_o(fc_timer));

    // ---------------------------------------------------------------- IR transmitters
    // robot r: the formation controller's commands (send_o at valid_o), unless the host
    // drives it: ir_cmd<r> at 0x3D + r = {host, cmd}; while host is set the transmitter takes
    // cmd on the clock after each frame's first pixel and the controller's commands to that
    // robot are dropped
    reg go_q;
    always @(posedge clk) go_q <= ~rst & s_valid & s_sof;
    wire [2:0] rc5_err;
    genvar r;
    generate
        for (r = 0; r < 3; r = r + 1) begin : g_ir
            /* verilator lint_off UNUSEDSIGNAL */
            wire [31:0] cmd_w = `REG(8'h3D + r);
            wire        frame_w, busy_w;
            wire [13:0] word_w;
            /* verilator lint_on UNUSEDSIGNAL */
            wire        host = cmd_w[4];
            wire        send = host ? go_q : (fc_valid & fc_send[r]);
            wire [3:0]  cmd  = host ? cmd_w[3:0] : fc_cmd[4*r +: 4];
            rc5_tx #(.CARRIER_CLKS(CARRIER_CLKS), .MARK_CLKS(MARK_CLKS),
                     .HALF_BIT_CLKS(HALF_BIT_CLKS), .REPEAT_CLKS(REPEAT_CLKS)) u_tx (
                .clk(clk), .rst(rst), .send_i(send), .cmd_i(cmd),
                .hold_i(1'b0), .ir_o(ir_o[r]), .bb_o(bb_o[r]), .frame_o(frame_w),
                .word_o(word_w), .busy_o(busy_w), .err_o(rc5_err[r]));
        end
    endgenerate
    assign err_o[6] = |rc5_err;

    // ---------------------------------------------------------------- overlay branch
    // the overlay takes a pixel's colour and marks on one beat: the RGB waits in a FIFO from
    // colour_disc's input; without OPC the pixel goes on when its marks leave the tracker (the
    // FIFO's registered read meets them one clock later); with OPC (SECURITY = 1) when its
    // motion mark leaves OPC, about a line and a slot after the pixel, the tracker's marks
    // waiting in a second FIFO (OPC's mark of a pixel always comes after the tracker's)
    wire [35:0] rgb;
    wire        ov_valid, ov_sof, ov_eol;
    wire [2:0]  ov_mark;
    wire        rgb_pop;
    pixel_fifo #(.DATA_W(36), .DEPTH_W(FIFO_W)) u_rgb (
        .clk(clk), .rst(rst), .s_valid(d_valid), .s_data({d_r, d_g, d_b}), .rd_i(rgb_pop),
        .rd_data_o(rgb), .err_o(err_o[4]));
    generate
        if (SECURITY != 0) begin : g_sec
            wire           o_valid, o_sof, o_eol, o_mark, o_err, mk_err;
            /* verilator lint_off UNUSEDSIGNAL */
            wire [X_W-1:0] o_x;
            wire [Y_W-1:0] o_y;
            wire           o_cv;                 // OPC's count of marked slots (no host port)
            wire [$clog2((WIDTH / SLOT_W) * HEIGHT + 1)-1:0] o_cnt;
            wire           t_sof_u = t_sof;      // OPC's own frame bounds go on
            wire           t_eol_u = t_eol;
            /* verilator lint_on UNUSEDSIGNAL */
            wire [1:0]     mk;
            reg            v_q, sof_q, eol_q, mark_q;
            opc #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .SLOT_W(SLOT_W)) u_opc (
                .clk(clk), .rst(rst), .s_valid(d_valid), .s_sof(d_sof), .s_eol(d_eol),
                .s_data({d_r, d_g, d_b}), .k_i(`RF(8'h18, 0, 5)),
                .lo_r_i(`RF(8'h19, 0, 12)), .hi_r_i(`RF(8'h1A, 0, 12)),
                .lo_g_i(`RF(8'h1B, 0, 12)), .hi_g_i(`RF(8'h1C, 0, 12)),
                .lo_b_i(`RF(8'h1D, 0, 12)), .hi_b_i(`RF(8'h1E, 0, 12)),
                .m_valid(o_valid), .m_sof(o_sof), .m_eol(o_eol), .m_x(o_x), .m_y(o_y),
                .m_data(o_mark), .count_valid_o(o_cv), .count_o(o_cnt), .err_o(o_err));
            pixel_fifo #(.DATA_W(2), .DEPTH_W(FIFO_W)) u_marks (
                .clk(clk), .rst(rst), .s_valid(t_valid), .s_data(t_data), .rd_i(o_valid),
                .rd_data_o(mk), .err_o(mk_err));
            always @(posedge clk) begin
                v_q    <= ~rst & o_valid;
                sof_q  <= o_sof;
                eol_q  <= o_eol;
                mark_q <= o_mark;
            end
            assign rgb_pop  = o_valid;
            assign ov_valid = v_q;
            assign ov_sof   = sof_q;
            assign ov_eol   = eol_q;
            assign ov_mark  = {mark_q, mk};
            assign err_o[7] = o_err | mk_err;
        end else begin : g_plain
            assign rgb_pop  = n_valid;
            assign ov_valid = t_valid;
            assign ov_sof   = t_sof;
            assign ov_eol   = t_eol;
            assign ov_mark  = {1'b0, t_data};
            assign err_o[7] = 1'b0;
        end
    endgenerate
    // window k: the tracker's region while robot k is locked, else none (x0 > x1)
    wire [191:0] wins;
    generate
        for (r = 0; r < 3; r = r + 1) begin : g_win
            wire [15:0] wx0 = {{(16 - X_W){1'b0}}, reg_x0[r*X_W +: X_W]};
            wire [15:0] wx1 = {{(16 - X_W){1'b0}}, reg_x1[r*X_W +: X_W]};
            wire [15:0] wy0 = {{(16 - Y_W){1'b0}}, reg_y0[r*Y_W +: Y_W]};
            wire [15:0] wy1 = {{(16 - Y_W){1'b0}}, reg_y1[r*Y_W +: Y_W]};
            assign wins[64*r +: 64] = locked[r] ? {wy1, wx1, wy0, wx0} : 64'h0000_0000_0001_0001;
        end
    endgenerate
    /* verilator lint_off UNUSEDSIGNAL */
    wire [X_W-1:0] t_x_u = t_x;   // the overlay counts its own columns and rows
    wire [Y_W-1:0] t_y_u = t_y;
    /* verilator lint_on UNUSEDSIGNAL */
    overlay #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .COLOUR_W(12)) u_overlay (
        .clk(clk), .rst(rst), .s_valid(ov_valid), .s_sof(ov_sof), .s_eol(ov_eol),
        .s_data(rgb), .s_mark(ov_mark), .en_i(`RF(8'h20, 0, 9)),
        .rect_i({wins, `REG(8'h35), `REG(8'h34), `REG(8'h33), `REG(8'h32), `REG(8'h31),
                 `REG(8'h30)}),
        .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x), .m_y(m_y),
        .m_r(m_r), .m_g(m_g), .m_b(m_b), .err_o(err_o[5]));
    `undef REG
    `undef RF
endmodule
`resetall
