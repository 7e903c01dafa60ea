// formation -- formation controller of three robots: initialization, maintenance, shapes,
// speed and re-planning (SPEC 10, Yu 2011 ch. 7; docs/formation.md).
//
// Purpose
//   Once per frame (start_i), from the tracker's three records (robot 0 leader, 1 right
//   follower, 2 left follower) and the two PPIR results, decides per robot the motion
//   (0 stop, 1 straight, 2 left arc, 3 right arc), the speed level (0..4: 5, 7, 10, 12, 15 cm/s)
//   and which models/rc5.py command to send now (cmd_o, send_o), and its phase (0 docking,
//   1 init, 2 ready, 3 maintain). models/formation.py is the bit-exact, clock-exact model; its
//   docstring and docs/formation.md give every rule. Sub-modules: formation_head (x3, headings),
//   sbala (x2, one per follower, extended model), formation_speed (x2), sbala_div (positions,
//   virtual leader points L'), sbala_hypot.
//
// Equations (plane in label units x100, leader at the origin, y up the image)
//   valid[r] = ok & locked[r] & ~lost[r];  B_f valid: ppir_ok[f] & valid[0] & valid[f]
//   B_f, per axis: boxes apart (gap > 0): ratio + 100 (rh on x, rv on y); overlapping:
//       100 |s_f - s_0| / (size_f + size_0), s = min + max; signs from the box centres
//   shape offsets (lat, lon) (S spacing, AC look-ahead): line R (S, 0) L (-S, 0); column
//       R (0, -S) L (0, -2S); wedge R (S, -AC) L (-S, -AC); square R (S, 0) L (0, -S);
//       diamond R (S, -S) L (0, -2S); shape codes 5..7 act as line
//   L'_f = (lon + (maintain ? AC : 0)) along the leader's direction (rounded as SBALA's D);
//       SBALA f: leader point L'_f, nR = |lat|, side = lat < 0, follower B_f, its heading,
//       extended, R0; A' = SBALA's A
//   speed (maintain): clamp(lead_speed + formation_speed level - 2, 0, 4); else lead_speed
//   phases / re-planning / sends: models/formation.py Formation._final; while enable_i is 0
//       nothing is sent (send_o 0) and the sent motion / speed are forgotten
//
// Ports
//   clk, rst               clock, synchronous active-high reset
//   start_i                the frame's inputs are valid (accepted when busy_o = 0)
//   ok_i, locked_i, lost_i, xmin_i, xmax_i, ymin_i, ymax_i, w_i, l_i
//                          the tracker's records, robot r at [r*W +: W] (rtl/tracker.v)
//   ppir_ok_i[f], rv_i, rh_i  PPIR result of follower f+1 ([f*RATIO_W +: RATIO_W]); ppir_ok 0:
//                          PPIR did not run this frame
//   enable_i .. lost_max_i the settings (registers fc_* of models/regmap.py), sampled with start_i
//   valid_o                one-clock pulse: the outputs below are this frame's
//   busy_o                 a frame is being computed
//   motion_o, speed_o, send_o, cmd_o, phase_o, stale_o, head_*_o   per robot r
//   ran_o, arm_o, sb_state_o, b_ok_o, bx_o, by_o, ax_o, ay_o, level_o, h_ab_o, timer_o
//                          per follower f (f = 0: robot 1): SBALA ran / was re-armed this
//                          frame, its state, B (and whether measured), A', speed level, |AB|,
//                          the re-planning timer (held when SBALA did not run)
//
// Parameters: X_W, Y_W the tracker's column / row widths; RATIO_W the PPIR's result width;
//   TOL_STEPS the two SBALA instances' alignment tolerance in 5-degree LUT steps (3: the heading
//   is measured every head_min, in which an R0 arc turns about 14 degrees; models/formation.py).
//
// Schedule (edge 0 samples start_i; models/formation.py K_*)
//   0 capture | 1 heading and position divisions start | 4 headings, B | 5 L' divisions start |
//   9 L' | 10 SBALA triggers (slope_ok, frame, arm) | 48 SBALA frame outputs | 49
//   formation_speed start | 51 outputs, valid_o.   Latency 51 clocks; next start from clock 52.
`resetall
`timescale 1ns/1ps
`default_nettype none
module formation #(
    parameter integer X_W     = 11,
    parameter integer Y_W     = 10,
    parameter integer RATIO_W = 16,
    parameter integer TOL_STEPS = 3
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 start_i,
    input  wire                 ok_i,
    input  wire [2:0]           locked_i,
    input  wire [2:0]           lost_i,
    input  wire [3*X_W-1:0]     xmin_i,
    input  wire [3*X_W-1:0]     xmax_i,
    input  wire [3*Y_W-1:0]     ymin_i,
    input  wire [3*Y_W-1:0]     ymax_i,
    input  wire [3*(X_W+1)-1:0] w_i,
    input  wire [3*(Y_W+1)-1:0] l_i,
    input  wire [1:0]           ppir_ok_i,
    input  wire [2*RATIO_W-1:0] rv_i,
    input  wire [2*RATIO_W-1:0] rh_i,
    input  wire                 enable_i,
    input  wire [2:0]           shape_i,
    input  wire [13:0]          spacing_i,
    input  wire [13:0]          ac_i,
    input  wire [13:0]          r0_i,
    input  wire [9:0]           t_reset_i,
    input  wire [2:0]           lead_speed_i,
    input  wire [7:0]           head_min_i,
    input  wire [10:0]          head0_m_i,
    input  wire                 head0_nx_i,
    input  wire                 head0_ny_i,
    input  wire [7:0]           start_gap_i,
    input  wire [3:0]           cmd_gap_i,
    input  wire [7:0]           lost_max_i,
    output reg                  valid_o,
    output wire                 busy_o,
    output reg  [5:0]           motion_o,
    output reg  [8:0]           speed_o,
    output reg  [2:0]           send_o,
    output reg  [11:0]          cmd_o,
    output reg  [5:0]           phase_o,
    output reg  [2:0]           stale_o,
    output wire [32:0]          head_m_o,
    output wire [2:0]           head_nx_o,
    output wire [2:0]           head_ny_o,
    output reg  [1:0]           ran_o,
    output reg  [1:0]           arm_o,
    output reg  [3:0]           sb_state_o,
    output reg  [1:0]           b_ok_o,
    output reg  [35:0]          bx_o,
    output reg  [35:0]          by_o,
    output reg  [35:0]          ax_o,
    output reg  [35:0]          ay_o,
    output reg  [5:0]           level_o,
    output reg  [35:0]          h_ab_o,
    output reg  [19:0]          timer_o
);
    localparam integer BPC    = 7;
    localparam [6:0]   K_DIV1 = 7'd1;
    localparam [6:0]   K_MEAS = 7'd4;
    localparam [6:0]   K_DIV2 = 7'd5;
    localparam [6:0]   K_LP   = 7'd9;
    localparam [6:0]   K_SB   = 7'd10;
    localparam [6:0]   K_SPD  = 7'd49;
    localparam [6:0]   K_OUT  = 7'd51;
    localparam [1:0]   PH_DOCK = 2'd0, PH_INIT = 2'd1, PH_READY = 2'd2, PH_MAINT = 2'd3;
    localparam [1:0]   ST_STOP = 2'd0, ST_ARC1 = 2'd1, ST_STRAIGHT = 2'd2;
    localparam [1:0]   CMD_STOP = 2'd0, CMD_STRAIGHT = 2'd1;

    // ------------------------------------------------------------------ sequencer
    reg  [6:0] cnt_q;
    assign busy_o = cnt_q != 7'd0;
    // Simulator speed (Icarus): every clocked block of this module is entered only when act is
    // high; with rst, start_i, busy_o and valid_o low (cnt_q = 0) none of them changes a
    // register, so idle, between frames, each costs the wake and one test.
    wire act = rst | start_i | busy_o | valid_o;
    wire cap    = start_i && (cnt_q == 7'd0);
    wire s_div1 = cnt_q == K_DIV1;
    wire s_meas = cnt_q == K_MEAS;
    wire s_div2 = cnt_q == K_DIV2;
    wire s_lp   = cnt_q == K_LP;
    wire s_sb   = cnt_q == K_SB;
    wire s_spd  = cnt_q == K_SPD;
    wire s_out  = cnt_q == K_OUT;

    // ------------------------------------------------------------------ capture
    reg                 c_ok;
    reg  [2:0]          c_locked, c_lost;
    reg  [3*X_W-1:0]    c_xmin, c_xmax;
    reg  [3*Y_W-1:0]    c_ymin, c_ymax;
    reg  [3*(X_W+1)-1:0] c_w;
    reg  [3*(Y_W+1)-1:0] c_l;
    reg  [1:0]          c_pok;
    reg  [2*RATIO_W-1:0] c_rv, c_rh;
    reg                 c_en;
    reg  [2:0]          c_shape, c_lspd;
    reg  [13:0]         c_sp, c_ac, c_r0;
    reg  [9:0]          c_trs;
    reg  [7:0]          c_hmin, c_gap, c_lmax;
    reg  [10:0]         c_h0m;
    reg                 c_h0nx, c_h0ny;
    reg  [3:0]          c_cgap;
    wire [2:0] valid = {3{c_ok}} & c_locked & ~c_lost;

    // ------------------------------------------------------------------ headings
    wire [10:0] hm [0:2];
    wire [2:0]  hnx, hny;
    genvar gr;
    generate
        for (gr = 0; gr < 3; gr = gr + 1) begin : g_head
            formation_head #(.X_W(X_W), .Y_W(Y_W), .BPC(BPC)) u_head (
                .clk(clk), .rst(rst), .go_i(s_div1), .upd_i(s_meas), .valid_i(valid[gr]),
                .xmin_i(c_xmin[gr*X_W +: X_W]), .xmax_i(c_xmax[gr*X_W +: X_W]),
                .ymin_i(c_ymin[gr*Y_W +: Y_W]), .ymax_i(c_ymax[gr*Y_W +: Y_W]),
                .w_i(c_w[gr*(X_W+1) +: X_W+1]), .l_i(c_l[gr*(Y_W+1) +: Y_W+1]),
                .head_min_i(c_hmin), .head0_m_i(c_h0m), .head0_nx_i(c_h0nx),
                .head0_ny_i(c_h0ny), .m_o(hm[gr]), .nx_o(hnx[gr]), .ny_o(hny[gr]));
            assign head_m_o[gr*11 +: 11] = hm[gr];
        end
    endgenerate
    assign head_nx_o = hnx;
    assign head_ny_o = hny;

    // leader direction: clamped slope and h8m = hyp(800, 8 M)
    wire [10:0] lm  = (hm[0] < 11'd5) ? 11'd5 : (hm[0] > 11'd2000) ? 11'd2000 : hm[0];
    wire [15:0] h8m_w;
    sbala_hypot #(.IN_W(15)) u_h8m (.x_i(15'd800), .y_i({1'b0, lm, 3'b000}), .h_o(h8m_w));

    // ------------------------------------------------------------------ phases etc. (state)
    reg  [5:0]  ph_q;                  // phase per robot
    reg  [1:0]  arm_next_q;
    reg  [19:0] timer_q;               // per follower
    reg  [23:0] miss_q;                // per robot
    reg         going_q;
    reg  [8:0]  go_cnt_q;
    reg  [5:0]  mo_q;                  // motion per robot
    reg  [8:0]  sp_q;                  // speed per robot
    reg  [11:0] hold_q;                // per robot, frames until the next send
    reg  [5:0]  sent_ok_q;             // per robot {speed, motion} sent at least once
    reg  [5:0]  sent_mo_q;
    reg  [8:0]  sent_sp_q;

    // ------------------------------------------------------------------ per follower
    wire [1:0]  bok_q, run_q, armed_q;
    wire [3:0]  pre_st_q, pre_cmd_q;
    wire [1:0]  sb_state [0:1];
    wire [1:0]  sb_cmd   [0:1];
    wire [17:0] sb_ab    [0:1];
    wire signed [17:0] sb_ax [0:1];
    wire signed [17:0] sb_ay [0:1];
    wire [2:0]  fs_level [0:1];
    wire signed [17:0] bx_q [0:1];
    wire signed [17:0] by_q [0:1];

    genvar gf;
    generate
        for (gf = 0; gf < 2; gf = gf + 1) begin : g_fol
            localparam integer R = gf + 1;
            // --- B from PPIR or the box centres
            wire [X_W-1:0] fxmin = c_xmin[R*X_W +: X_W], fxmax = c_xmax[R*X_W +: X_W];
            wire [X_W-1:0] lxmin = c_xmin[0 +: X_W],     lxmax = c_xmax[0 +: X_W];
            wire [Y_W-1:0] fymin = c_ymin[R*Y_W +: Y_W], fymax = c_ymax[R*Y_W +: Y_W];
            wire [Y_W-1:0] lymin = c_ymin[0 +: Y_W],     lymax = c_ymax[0 +: Y_W];
            wire [X_W:0]   fw = c_w[R*(X_W+1) +: X_W+1], lw = c_w[0 +: X_W+1];
            wire [Y_W:0]   fl = c_l[R*(Y_W+1) +: Y_W+1], ll = c_l[0 +: Y_W+1];
            wire gap_s = ({1'b0, fxmin} > {1'b0, lxmax} + 1'b1) || ({1'b0, lxmin} > {1'b0, fxmax} + 1'b1);
            wire gap_d = ({1'b0, fymin} > {1'b0, lymax} + 1'b1) || ({1'b0, lymin} > {1'b0, fymax} + 1'b1);
            wire [X_W:0] fsx = {1'b0, fxmin} + {1'b0, fxmax};
            wire [X_W:0] lsx = {1'b0, lxmin} + {1'b0, lxmax};
            wire [Y_W:0] fsy = {1'b0, fymin} + {1'b0, fymax};
            wire [Y_W:0] lsy = {1'b0, lymin} + {1'b0, lymax};
            wire         xneg = fsx < lsx;
            wire         yneg = fsy > lsy;
            wire [X_W:0] adx = xneg ? lsx - fsx : fsx - lsx;
            wire [Y_W:0] ady = (fsy >= lsy) ? fsy - lsy : lsy - fsy;
            wire signed [X_W+8:0] nxp = $signed({8'd0, adx}) * $signed({{(X_W+1){1'b0}}, 8'd100});
            wire signed [Y_W+8:0] nyp = $signed({8'd0, ady}) * $signed({{(Y_W+1){1'b0}}, 8'd100});
            wire [X_W+1:0] dxs = {1'b0, fw} + {1'b0, lw};
            wire [Y_W+1:0] dys = {1'b0, fl} + {1'b0, ll};
            /* verilator lint_off UNUSEDSIGNAL */
            wire signed [14:0] qx, qy;           // magnitudes (the numerators are positive)
            wire ovx, ovy, bsx, bsy;
            /* verilator lint_on UNUSEDSIGNAL */
            sbala_div #(.NUM_W(X_W + 9), .DEN_W(X_W + 2), .QUOT_W(14), .BPC(BPC)) u_dpx (
                .clk(clk), .rst(rst), .start_i(s_div1), .num_i(nxp), .den_i(dxs), .q_o(qx),
                .ovf_o(ovx), .busy_o(bsx));
            sbala_div #(.NUM_W(Y_W + 9), .DEN_W(Y_W + 2), .QUOT_W(14), .BPC(BPC)) u_dpy (
                .clk(clk), .rst(rst), .start_i(s_div1), .num_i(nyp), .den_i(dys), .q_o(qy),
                .ovf_o(ovy), .busy_o(bsy));
            reg gs_q, gd_q, xn_q, yn_q;
            wire [16:0] rh1 = {1'b0, c_rh[gf*RATIO_W +: RATIO_W]} + 17'd100;
            wire [16:0] rv1 = {1'b0, c_rv[gf*RATIO_W +: RATIO_W]} + 17'd100;
            wire [16:0] mx = gs_q ? rh1 : {3'd0, qx[13:0]};
            wire [16:0] my = gd_q ? rv1 : {3'd0, qy[13:0]};
            wire        b_ok = c_pok[gf] & valid[0] & valid[R];
            reg signed [17:0] bx_r, by_r;
            reg               bok_r;
            assign bx_q[gf]  = bx_r;
            assign by_q[gf]  = by_r;
            assign bok_q[gf] = bok_r;

            // --- the shape: lat, lon
            /* verilator lint_off UNUSEDSIGNAL */
            reg signed [15:0] lat;               // |lat| <= 16383: bit 14 is a sign copy
            /* verilator lint_on UNUSEDSIGNAL */
            reg signed [16:0] lon;
            wire signed [16:0] s1 = $signed({3'd0, c_sp});
            wire signed [16:0] a1 = $signed({3'd0, c_ac});
            always @* begin
                lat = 16'sd0;
                lon = 17'sd0;
                case (c_shape)
                    3'd1: begin lat = 16'sd0;                         lon = (gf == 0) ? -s1 : -(s1 <<< 1); end
                    3'd2: begin lat = (gf == 0) ? s1[15:0] : -s1[15:0]; lon = -a1; end
                    3'd3: begin lat = (gf == 0) ? s1[15:0] : 16'sd0;   lon = (gf == 0) ? 17'sd0 : -s1; end
                    3'd4: begin lat = (gf == 0) ? s1[15:0] : 16'sd0;   lon = (gf == 0) ? -s1 : -(s1 <<< 1); end
                    default: begin lat = (gf == 0) ? s1[15:0] : -s1[15:0]; lon = 17'sd0; end
                endcase
            end
            wire               maint = ph_q[R*2 +: 2] == PH_MAINT;
            wire signed [17:0] off = $signed({lon[16], lon}) + (maint ? $signed({4'd0, c_ac}) : 18'sd0);
            wire               oneg = off[17];
            wire [16:0]        oabs = oneg ? (~off[16:0] + 1'b1) : off[16:0];
            wire signed [31:0] nlx = $signed({15'd0, oabs}) * 32'sd800 + $signed({17'd0, h8m_w[15:1]});
            wire signed [31:0] nly = $signed({15'd0, oabs}) * $signed({18'd0, lm, 3'b000})
                                     + $signed({17'd0, h8m_w[15:1]});
            wire signed [16:0] qlx, qly;
            /* verilator lint_off UNUSEDSIGNAL */
            wire olx, oly, blx, bly;
            /* verilator lint_on UNUSEDSIGNAL */
            sbala_div #(.NUM_W(32), .DEN_W(16), .QUOT_W(16), .BPC(BPC)) u_dlx (
                .clk(clk), .rst(rst), .start_i(s_div2), .num_i(nlx), .den_i(h8m_w), .q_o(qlx),
                .ovf_o(olx), .busy_o(blx));
            sbala_div #(.NUM_W(32), .DEN_W(16), .QUOT_W(16), .BPC(BPC)) u_dly (
                .clk(clk), .rst(rst), .start_i(s_div2), .num_i(nly), .den_i(h8m_w), .q_o(qly),
                .ovf_o(oly), .busy_o(bly));
            reg xneg2_q, yneg2_q, side_q;
            reg [13:0] nr_q;
            reg signed [17:0] lpx_q, lpy_q;
            // --- SBALA
            // init (1) and maintain (3) are the phases with bit 0 set
            wire run = c_en && ph_q[R*2] && bok_q[gf];
            reg  run_r, armed_r;
            reg  [1:0] pre_st_r, pre_cmd_r;
            wire go  = s_sb && run_r;
            wire arm = go && arm_next_q[gf];
            // Simulator speed (Icarus): this follower's five clocked processes in one block,
            // entered only when act is high (Icarus wakes every always block on every edge);
            // with rst and busy_o low (cnt_q = 0) no step matches and the block changes nothing.
            always @(posedge clk) if (act) begin
                // B: the gap flags and signs (not reset)
                if (s_div1) begin
                    gs_q <= gap_s; gd_q <= gap_d; xn_q <= xneg; yn_q <= yneg;
                end
                // B (reset)
                if (rst) begin
                    bx_r  <= 18'sd0;
                    by_r  <= 18'sd0;
                    bok_r <= 1'b0;
                end else if (s_meas) begin
                    bok_r <= b_ok;
                    if (b_ok) begin
                        bx_r <= xn_q ? -$signed({1'b0, mx}) : $signed({1'b0, mx});
                        by_r <= yn_q ? -$signed({1'b0, my}) : $signed({1'b0, my});
                    end
                end
                // L' (not reset)
                if (s_div2) begin
                    xneg2_q <= hnx[0] ^ oneg;
                    yneg2_q <= hny[0] ^ oneg;
                    side_q  <= lat[15];
                    nr_q    <= lat[15] ? (~lat[13:0] + 1'b1) : lat[13:0];
                end
                if (s_lp) begin
                    lpx_q <= xneg2_q ? -$signed({1'b0, qlx}) : $signed({1'b0, qlx});
                    lpy_q <= yneg2_q ? -$signed({1'b0, qly}) : $signed({1'b0, qly});
                end
                // SBALA run flag (reset)
                if (rst) run_r <= 1'b0;
                else if (s_div2) run_r <= run;
                // SBALA trigger registers (not reset)
                if (s_sb) begin
                    armed_r   <= arm;
                    pre_st_r  <= arm ? ST_ARC1 : sb_state[gf];
                    pre_cmd_r <= sb_cmd[gf];
                end
            end
            assign run_q[gf]            = run_r;
            assign armed_q[gf]          = armed_r;
            assign pre_st_q[gf*2 +: 2]  = pre_st_r;
            assign pre_cmd_q[gf*2 +: 2] = pre_cmd_r;
            /* verilator lint_off UNUSEDSIGNAL */
            wire [10:0] u_mp;
            wire u_ar, u_ab, u_fi, u_t1, u_t2, u_al, u_fd, u_fb, u_bnx, u_bny;
            wire signed [17:0] u_cx, u_cy, u_dx, u_dy, u_fx, u_fy;
            wire [13:0] u_nr3;
            wire [19:0] u_bdl;
            wire [10:0] u_bdm;
            /* verilator lint_on UNUSEDSIGNAL */
            sbala #(.TOL_STEPS(TOL_STEPS)) u_sbala (
                .clk(clk), .rst(rst), .slope_ok_i(go), .lead_x_i(lpx_q), .lead_y_i(lpy_q),
                .lead_m_i({1'b0, hm[0]}), .lead_nx_i(hnx[0]), .lead_ny_i(hny[0]),
                .side_i(side_q), .nr_i(nr_q), .a_x_o(sb_ax[gf]), .a_y_o(sb_ay[gf]),
                .m_perp_o(u_mp), .a_ready_o(u_ar), .a_busy_o(u_ab),
                .frame_i(go), .fol_x_i(bx_q[gf]), .fol_y_i(by_q[gf]), .fol_m_i({1'b0, hm[R]}),
                .fol_nx_i(hnx[R]), .fol_ny_i(hny[R]), .extended_i(1'b1), .r0_i(c_r0),
                .arm_i(arm), .c_x_o(u_cx), .c_y_o(u_cy), .d_x_o(u_dx), .d_y_o(u_dy),
                .f_x_o(u_fx), .f_y_o(u_fy), .f_inf_o(u_fi), .nr3_o(u_nr3), .ab_len_o(sb_ab[gf]),
                .bd_len_o(u_bdl), .bd_m_o(u_bdm), .bd_nx_o(u_bnx), .bd_ny_o(u_bny),
                .turn1_o(u_t1), .turn2_o(u_t2), .aligned_o(u_al), .state_o(sb_state[gf]),
                .cmd_o(sb_cmd[gf]), .frame_done_o(u_fd), .frame_busy_o(u_fb));
            // --- speed level from A', B
            /* verilator lint_off UNUSEDSIGNAL */
            wire fs_v;
            /* verilator lint_on UNUSEDSIGNAL */
            formation_speed u_speed (
                .clk(clk), .rst(rst), .start_i(s_spd), .ax_i(sb_ax[gf]), .ay_i(sb_ay[gf]),
                .bx_i(bx_q[gf]), .by_i(by_q[gf]), .m_i(lm), .nx_i(hnx[0]), .ny_i(hny[0]),
                .ac_i(c_ac), .valid_o(fs_v), .level_o(fs_level[gf]));
        end
    endgenerate

    // ------------------------------------------------------------------ final stage
    reg  [5:0]  n_ph;
    reg  [1:0]  n_arm;
    reg  [19:0] n_timer;
    reg  [23:0] n_miss;
    reg  [2:0]  n_stale;
    reg         n_going;
    reg  [8:0]  n_go;
    reg  [5:0]  n_mo;
    reg  [8:0]  n_sp;
    reg  [11:0] n_hold;
    reg  [5:0]  n_sok;
    reg  [5:0]  n_smo;
    reg  [8:0]  n_ssp;
    reg  [2:0]  n_send;
    reg  [11:0] n_cmd;
    reg  [2:0]  meas;
    reg         all_valid, go_now, facing, entered;
    reg  [1:0]  p, s, c;
    reg  [9:0]  t;
    reg  [3:0]  hd;
    reg  signed [4:0] lv;
    integer i;
    always @* begin
        p = 2'd0; s = 2'd0; c = 2'd0; t = 10'd0; hd = 4'd0; lv = 5'sd0;
        facing = 1'b0; entered = 1'b0;
        meas = {bok_q[1], bok_q[0], valid[0]};
        n_miss = miss_q;
        n_stale = 3'b000;
        for (i = 0; i < 3; i = i + 1) begin
            n_miss[i*8 +: 8] = meas[i] ? 8'd0 : (miss_q[i*8 +: 8] == 8'd255) ? 8'd255
                                                : miss_q[i*8 +: 8] + 8'd1;
            n_stale[i] = n_miss[i*8 +: 8] > c_lmax;
        end
        n_timer = timer_q;
        n_arm = arm_next_q;
        for (i = 0; i < 2; i = i + 1) begin
            if (run_q[i]) begin
                n_timer[i*10 +: 10] = armed_q[i] ? 10'd1 : (timer_q[i*10 +: 10] == 10'd1023)
                                      ? 10'd1023 : timer_q[i*10 +: 10] + 10'd1;
                if (armed_q[i]) n_arm[i] = 1'b0;
            end
        end
        n_ph = ph_q;
        n_going = going_q;
        n_go = go_cnt_q;
        all_valid = &valid;
        go_now = 1'b0;
        if (!c_en) begin
            n_ph = {PH_DOCK, PH_DOCK, PH_DOCK};
            n_going = 1'b0;
            n_go = 9'd0;
        end else begin
            if (n_ph[1:0] == PH_DOCK && all_valid) n_ph[1:0] = PH_READY;
            if (n_ph[3:2] == PH_DOCK && all_valid) n_ph[3:2] = PH_INIT;
            if (n_ph[3:2] == PH_INIT && run_q[0] && sb_ab[0] < 18'd100) n_ph[3:2] = PH_READY;
            if (n_ph[5:4] == PH_DOCK && n_ph[3:2] == PH_READY) n_ph[5:4] = PH_INIT;
            if (n_ph[5:4] == PH_INIT && run_q[1] && sb_ab[1] < 18'd100) n_ph[5:4] = PH_READY;
            go_now = !going_q && n_ph[1:0] == PH_READY && n_ph[3:2] == PH_READY
                     && n_ph[5:4] == PH_READY;
            if (go_now) begin
                n_going = 1'b1;
                n_go = 9'd0;
            end else if (going_q) begin
                n_go = (go_cnt_q == 9'd511) ? 9'd511 : go_cnt_q + 9'd1;
            end
            if (n_going) begin
                if (n_ph[1:0] == PH_READY) n_ph[1:0] = PH_MAINT;
                if (n_ph[3:2] == PH_READY && n_go >= {1'b0, c_gap}) n_ph[3:2] = PH_MAINT;
                if (n_ph[5:4] == PH_READY && n_go >= {c_gap, 1'b0}) n_ph[5:4] = PH_MAINT;
            end
        end
        // motions and speeds
        n_mo = mo_q;
        n_sp = sp_q;
        for (i = 0; i < 3; i = i + 1) begin
            p = n_ph[i*2 +: 2];
            entered = p != ph_q[i*2 +: 2];
            if (p == PH_DOCK || p == PH_READY) begin
                n_mo[i*2 +: 2] = CMD_STOP;
                n_sp[i*3 +: 3] = c_lspd;
            end else if (n_stale[i]) begin
                n_mo[i*2 +: 2] = CMD_STOP;
            end else if (i == 0) begin
                n_mo[1:0] = CMD_STRAIGHT;
                n_sp[2:0] = c_lspd;
            end else if (run_q[i-1]) begin
                c = sb_cmd[i-1];
                if (p == PH_MAINT) begin
                    n_mo[i*2 +: 2] = (c == CMD_STOP) ? CMD_STRAIGHT : c;
                    lv = $signed({2'b00, c_lspd}) + $signed({2'b00, fs_level[i-1]}) - 5'sd2;
                    n_sp[i*3 +: 3] = lv[4] ? 3'd0 : (lv > 5'sd4) ? 3'd4 : lv[2:0];
                end else begin
                    n_mo[i*2 +: 2] = c;
                    n_sp[i*3 +: 3] = c_lspd;
                end
            end else if (entered) begin
                n_mo[i*2 +: 2] = (p == PH_MAINT) ? CMD_STRAIGHT : CMD_STOP;
                n_sp[i*3 +: 3] = c_lspd;
            end
        end
        // re-planning for the next frame
        for (i = 0; i < 2; i = i + 1) begin
            p = n_ph[(i+1)*2 +: 2];
            s = sb_state[i];
            c = pre_cmd_q[i*2 +: 2];
            t = n_timer[i*10 +: 10];
            facing = pre_st_q[i*2 +: 2] == ST_ARC1 && c[1] && s == ST_STRAIGHT;
            if (p != ph_q[(i+1)*2 +: 2])
                n_arm[i] = 1'b1;
            else if (run_q[i] && (p == PH_INIT || p == PH_MAINT)
                     && (facing || s == ST_STOP
                         || (t >= c_trs && (s == ST_ARC1 || s == ST_STRAIGHT))))
                n_arm[i] = 1'b1;
        end
        // commands
        n_hold = hold_q;
        n_sok = sent_ok_q;
        n_smo = sent_mo_q;
        n_ssp = sent_sp_q;
        n_send = 3'b000;
        n_cmd = 12'd0;
        for (i = 0; i < 3; i = i + 1) begin
            hd = (hold_q[i*4 +: 4] != 4'd0) ? hold_q[i*4 +: 4] - 4'd1 : 4'd0;
            n_hold[i*4 +: 4] = hd;
            n_cmd[i*4 +: 4] = {2'b00, n_mo[i*2 +: 2]};
            if (!c_en) begin
                n_sok[i*2 +: 2] = 2'b00;    // disabled: nothing sent; all sent afresh on enable
            end else if (hd == 4'd0) begin
                if (!sent_ok_q[i*2] || sent_mo_q[i*2 +: 2] != n_mo[i*2 +: 2]) begin
                    n_send[i] = 1'b1;
                    n_smo[i*2 +: 2] = n_mo[i*2 +: 2];
                    n_sok[i*2] = 1'b1;
                end else if (!sent_ok_q[i*2+1] || sent_sp_q[i*3 +: 3] != n_sp[i*3 +: 3]) begin
                    n_send[i] = 1'b1;
                    n_cmd[i*4 +: 4] = 4'd4 + {1'b0, n_sp[i*3 +: 3]};
                    n_ssp[i*3 +: 3] = n_sp[i*3 +: 3];
                    n_sok[i*2+1] = 1'b1;
                end
            end
            if (n_send[i]) n_hold[i*4 +: 4] = c_cgap;
        end
    end

    // Simulator speed (Icarus): the sequencer, the capture and the final stage in one
    // clocked block, entered only when act is high (see act above).
    always @(posedge clk) if (act) begin
        // sequencer (reset)
        if (rst)                         cnt_q <= 7'd0;
        else if (cnt_q == K_OUT)         cnt_q <= 7'd0;
        else if (cnt_q != 7'd0)          cnt_q <= cnt_q + 7'd1;
        else if (start_i)                cnt_q <= 7'd1;
        // capture (not reset)
        if (cap) begin
            c_ok <= ok_i; c_locked <= locked_i; c_lost <= lost_i;
            c_xmin <= xmin_i; c_xmax <= xmax_i; c_ymin <= ymin_i; c_ymax <= ymax_i;
            c_w <= w_i; c_l <= l_i; c_pok <= ppir_ok_i; c_rv <= rv_i; c_rh <= rh_i;
            c_en <= enable_i; c_shape <= shape_i; c_sp <= spacing_i; c_ac <= ac_i;
            c_r0 <= r0_i; c_trs <= t_reset_i; c_lspd <= lead_speed_i; c_hmin <= head_min_i;
            c_h0m <= head0_m_i; c_h0nx <= head0_nx_i; c_h0ny <= head0_ny_i;
            c_gap <= start_gap_i; c_cgap <= cmd_gap_i; c_lmax <= lost_max_i;
        end
        // final stage and outputs (reset)
        if (rst) begin
            valid_o    <= 1'b0;
            ph_q       <= 6'd0;
            arm_next_q <= 2'b11;
            timer_q    <= 20'd0;
            miss_q     <= 24'd0;
            going_q    <= 1'b0;
            go_cnt_q   <= 9'd0;
            mo_q       <= 6'd0;
            sp_q       <= {3{3'd2}};
            hold_q     <= 12'd0;
            sent_ok_q  <= 6'd0;
            sent_mo_q  <= 6'd0;
            sent_sp_q  <= 9'd0;
            motion_o   <= 6'd0;
            speed_o    <= 9'd0;
            send_o     <= 3'd0;
            cmd_o      <= 12'd0;
            phase_o    <= 6'd0;
            stale_o    <= 3'd0;
            ran_o      <= 2'd0;
            arm_o      <= 2'd0;
            sb_state_o <= 4'd0;
            b_ok_o     <= 2'd0;
            ax_o       <= 36'd0;
            ay_o       <= 36'd0;
            level_o    <= {2{3'd2}};
            h_ab_o     <= 36'd0;
            timer_o    <= 20'd0;
            bx_o       <= 36'd0;
            by_o       <= 36'd0;
        end else begin
            valid_o <= s_out;
            if (s_out) begin
                ph_q       <= n_ph;
                arm_next_q <= n_arm;
                timer_q    <= n_timer;
                miss_q     <= n_miss;
                going_q    <= n_going;
                go_cnt_q   <= n_go;
                mo_q       <= n_mo;
                sp_q       <= n_sp;
                hold_q     <= n_hold;
                sent_ok_q  <= n_sok;
                sent_mo_q  <= n_smo;
                sent_sp_q  <= n_ssp;
                motion_o   <= n_mo;
                speed_o    <= n_sp;
                send_o     <= n_send;
                cmd_o      <= n_cmd;
                phase_o    <= n_ph;
                stale_o    <= n_stale;
                ran_o      <= run_q;
                arm_o      <= armed_q & run_q;
                sb_state_o <= {sb_state[1], sb_state[0]};
                b_ok_o     <= bok_q;
                timer_o    <= n_timer;
                bx_o       <= {bx_q[1], bx_q[0]};
                by_o       <= {by_q[1], by_q[0]};
                if (run_q[0]) begin
                    ax_o[17:0] <= sb_ax[0]; ay_o[17:0] <= sb_ay[0];
                    level_o[2:0] <= fs_level[0]; h_ab_o[17:0] <= sb_ab[0];
                end
                if (run_q[1]) begin
                    ax_o[35:18] <= sb_ax[1]; ay_o[35:18] <= sb_ay[1];
                    level_o[5:3] <= fs_level[1]; h_ab_o[35:18] <= sb_ab[1];
                end
            end
        end
    end
endmodule
`resetall
