// sbala -- SBALA slope-based arc-line-arc steering core, one follower (algorithms §9 and 10; Yu 2011 ch. 6, 7.1).
//
// Purpose: once per frame, from the leader's centre L and slope m and the follower's centre B
// and heading slope, compute the pursued point A, the foot C, the aiming point D, the second
// arc centre F, the BD bearing, the first/second arc turn rules, and step the manoeuvre FSM
// (arc_1 -> straight -> arc_2 -> stop). Units: PPIR label units x100 (4 labels = 400).
//
// Number formats
//   coordinates: signed COORD 18 bits (+-131071); every coordinate result saturates to it.
//   slopes: magnitude x100, 11 bits, clamped to 5..2000 (tan 2.86 .. 87.13 deg), with the
//   quadrant flags nx (dx < 0) and ny (dy < 0); the signed slope is negative when nx != ny.
//   lengths nR, R0, AD: unsigned 14 bits. Divisions truncate toward zero (sbala_div) and
//   saturate; square roots are the shift-add root h(a,b) = max(a, a - a/8 + b/2) (sbala_hypot).
//
// Equations (s = sign of m; M = |m|, M' = |m'|, all integers)
//   A (Yu 2011 6.10-6.12):  M' = clamp(10000 / M); h8 = h(800, 8M') (root of 100^2+M'^2, 3 fraction
//       bits); |x1-x0| = (nR*800 + h8/2) / h8, |y1-y0| = (nR*8M' + h8/2) / h8; signs: A to the
//       right of the leader's direction (side_i = 0) or its left (side_i = 1):
//       x negative iff ny ^ side, y negative iff ~nx ^ side.
//   C (Yu 2011 6.13):  x3f = 16 (s*100 (y2-y1) + M x1 + M' x2) / (M + M')   (4 fraction bits)
//       x3 = (x3f + 8) >>> 4,  y3 = y1 + s M (x3f - 16 x1) / 1600.
//   D (Yu 2011 6.14 basic / 7.1 extended): nR3 = h(|x3-x1|, |y3-y1|) >> 2, or R0 when extended_i;
//       |x4-x1| = (nR3*800 + h8m/2) / h8m, |y4-y1| = (nR3*8M + h8m/2) / h8m, h8m = h(800, 8M),
//       signs towards C.
//   F (Yu 2011 6.15-6.16): circle through E (= B this frame) and A tangent to the leader line at A:
//       n = (100, -s M'), e = B - A (saturated to 17 bits), dot = n.e, q = |e|^2,
//       x6 = x1 + sgn(dot) 50 q / |dot|,  y6 = y1 - s sgn(dot) M' q / (2|dot|); f_inf_o on
//       overflow (|dot| ~ 0: B on the leader line, straight SSS case).
//   BD: m_BD = clamp(100 |y4-y2| / |x4-x2|) (2000 when dx = 0), |BD| = h(.), |AB| = h(e).
//   Turn rules: sbala_turn1 (Table 6.2, heading -> BD), sbala_turn2 (Table 6.3, BD -> leader
//       direction); alignment by the 5-degree LUT (sbala_lut), |angle difference| <= TOL_STEPS,
//       of the heading with BD (aligned_o, ends arc_1) and with the leader (ends arc_2 turning).
//
// Ports
//   clk, rst                  clock, synchronous active-high reset (control only)
//   slope_ok_i + lead_*       leader trigger: centre, slope (12-bit, clamped here), flags,
//                             side, nR. Accepted when a_busy_o = 0.
//   a_x_o, a_y_o, m_perp_o    point A and M' (valid from the a_ready_o pulse on)
//   frame_i + fol_*           last-row trigger: follower centre, heading slope and flags,
//                             extended_i, r0_i. Accepted when frame_busy_o = 0; the sequencer
//                             waits while A is being computed, then latches A.
//   c_*, d_*, f_*, bd_*, ...  per-frame results, valid at the frame_done_o pulse
//   arm_i                     (re-)arm the FSM into arc_1 (priority over the frame update)
//   state_o, cmd_o            FSM state (0 stop, 1 arc_1, 2 straight, 3 arc_2) and the robot
//                             command (0 stop, 1 straight, 2 left arc, 3 right arc)
//
// Latency and schedule (edge 0 = the edge that samples the trigger)
//   A: 0 capture + start 10000/M (6 bits/clk) | 1 h8m | 2 div | 3 M' | 4 h8 | 5 start x/y
//      divisions (7 bits/clk) | 6,7 div | 8 A registered, a_ready_o.        => A on edge 8.
//   frame (IT = ceil(20 / FDIV_BPC) clocks per frame division; k = 1 is the first edge at which
//   A is idle): 1 latch A, C numerator, e | 2 start x3 division; |e|^2, dot, |AB| | 3 start F
//   divisions | 3+IT+1 F | 2+IT+1 x3f | +1 x3, y3 numerator | +1 start y3 division | +IT+1 y3 |
//   +1 AD | +1 start D divisions | +IT+1 D | +1 BD | +1 start BD slope division, |BD| |
//   +IT+1 m_BD | +1 turn rules, alignment | +1 FSM update, frame_done_o.
//   FDIV_BPC = 5 (IT = 4): done 30 edges after k = 1; with the leader trigger on the same edge
//   as the last-row trigger, all points are ready 38 clocks after it (budget 70). FDIV_BPC = 2
//   (IT = 10) gives 62 clocks for the same case.
`timescale 1ns/1ps
`default_nettype none
module sbala #(
    parameter integer FDIV_BPC  = 5,     // quotient bits per clock of the frame dividers
    parameter integer TOL_STEPS = 1,     // alignment tolerance in 5-degree LUT steps
    parameter integer TOL_LEN   = 25,    // ||BD| - |AD|| tolerance for point E (x100 label)
    parameter integer STOP_DIST = 100    // stop when |AB| is below this (x100 label)
) (
    input  wire               clk,
    input  wire               rst,
    // leader / point A
    input  wire               slope_ok_i,
    input  wire signed [17:0] lead_x_i,
    input  wire signed [17:0] lead_y_i,
    input  wire        [11:0] lead_m_i,
    input  wire               lead_nx_i,
    input  wire               lead_ny_i,
    input  wire               side_i,
    input  wire        [13:0] nr_i,
    output reg  signed [17:0] a_x_o,
    output reg  signed [17:0] a_y_o,
    output reg         [10:0] m_perp_o,
    output reg                a_ready_o,
    output wire               a_busy_o,
    // follower / per frame
    input  wire               frame_i,
    input  wire signed [17:0] fol_x_i,
    input  wire signed [17:0] fol_y_i,
    input  wire        [11:0] fol_m_i,
    input  wire               fol_nx_i,
    input  wire               fol_ny_i,
    input  wire               extended_i,
    input  wire        [13:0] r0_i,
    input  wire               arm_i,
    output reg  signed [17:0] c_x_o,
    output reg  signed [17:0] c_y_o,
    output reg  signed [17:0] d_x_o,
    output reg  signed [17:0] d_y_o,
    output reg  signed [17:0] f_x_o,
    output reg  signed [17:0] f_y_o,
    output reg                f_inf_o,
    output reg         [13:0] nr3_o,
    output reg         [17:0] ab_len_o,
    output reg         [19:0] bd_len_o,
    output reg         [10:0] bd_m_o,
    output reg                bd_nx_o,
    output reg                bd_ny_o,
    output reg                turn1_o,
    output reg                turn2_o,
    output reg                aligned_o,
    output wire        [1:0]  state_o,
    output wire        [1:0]  cmd_o,
    output reg                frame_done_o,
    output wire               frame_busy_o
);
    // ------------------------------------------------------------------ schedule
    localparam integer IT     = (20 + FDIV_BPC - 1) / FDIV_BPC;
    localparam integer K_CAP  = 1;
    localparam integer K_DC   = 2;
    localparam integer K_DF   = 3;
    localparam integer K_X3F  = K_DC + IT + 1;
    localparam integer K_X3   = K_X3F + 1;
    localparam integer K_DY3  = K_X3 + 1;
    localparam integer K_F    = K_DF + IT + 1;
    localparam integer K_Y3   = K_DY3 + IT + 1;
    localparam integer K_NR3  = K_Y3 + 1;
    localparam integer K_DD   = K_NR3 + 1;
    localparam integer K_D    = K_DD + IT + 1;
    localparam integer K_BD   = K_D + 1;
    localparam integer K_DBD  = K_BD + 1;
    localparam integer K_MBD  = K_DBD + IT + 1;
    localparam integer K_TURN = K_MBD + 1;
    localparam integer K_DONE = K_TURN + 1;
    localparam [6:0]   TOL_A  = TOL_STEPS[6:0];

    generate
        if (K_DONE > 127 || FDIV_BPC < 1) begin : g_bad_params
            sbala_fdiv_bpc_out_of_range u_param_error ();   // no such module: stops elaboration
        end
    endgenerate

    function [10:0] clamp_m;
        input [11:0] m;
        begin
            if (m < 12'd5)         clamp_m = 11'd5;
            else if (m > 12'd2000) clamp_m = 11'd2000;
            else                   clamp_m = m[10:0];
        end
    endfunction

    function signed [17:0] sat18;
        input signed [23:0] v;
        begin
            if (v > 24'sd131071)       sat18 = 18'sd131071;
            else if (v < -24'sd131072) sat18 = -18'sd131072;
            else                       sat18 = v[17:0];
        end
    endfunction

    function signed [16:0] sat17;
        input signed [18:0] v;
        begin
            if (v > 19'sd65535)       sat17 = 17'sd65535;
            else if (v < -19'sd65536) sat17 = -17'sd65536;
            else                      sat17 = v[16:0];
        end
    endfunction

    // ------------------------------------------------------------------ point A
    reg  [3:0]         a_cnt;
    wire               a_start = slope_ok_i && (a_cnt == 4'd0);
    assign a_busy_o = a_cnt != 4'd0;

    reg  signed [17:0] l_x0, l_y0;
    reg         [13:0] l_nr;
    reg                l_nx, l_ny, l_side;
    reg         [10:0] l_m, l_mp;
    reg         [14:0] l_h8m, l_h8p;
    // values published with A (used by the frame part)
    reg         [10:0] a_m;
    reg         [14:0] a_h8m;
    reg                a_nx, a_ny;

    /* verilator lint_off UNUSEDSIGNAL */
    wire signed [12:0] dm_q;
    /* verilator lint_on UNUSEDSIGNAL */
    /* verilator lint_off UNUSEDSIGNAL */
    wire               dm_ovf, dm_busy, dax_ovf, dax_busy, day_ovf, day_busy;
    /* verilator lint_on UNUSEDSIGNAL */
    sbala_div #(.NUM_W(15), .DEN_W(11), .QUOT_W(12), .BPC(6)) u_div_m (
        .clk(clk), .rst(rst), .start_i(a_start), .num_i(15'sd10000),
        .den_i(clamp_m(lead_m_i)), .q_o(dm_q), .ovf_o(dm_ovf), .busy_o(dm_busy));

    /* verilator lint_off UNUSEDSIGNAL */
    wire [15:0] h8m_w, h8p_w;
    /* verilator lint_on UNUSEDSIGNAL */
    sbala_hypot #(.IN_W(15)) u_h8m (.x_i(15'd800), .y_i({1'b0, l_m, 3'b000}),  .h_o(h8m_w));
    sbala_hypot #(.IN_W(15)) u_h8p (.x_i(15'd800), .y_i({1'b0, l_mp, 3'b000}), .h_o(h8p_w));

    wire               a_div_start = a_cnt == 4'd5;
    wire        [28:0] ax_u = {15'd0, l_nr} * 29'd800 + {15'd0, l_h8p[14:1]};
    wire        [28:0] ay_u = {15'd0, l_nr} * {15'd0, l_mp, 3'b000} + {15'd0, l_h8p[14:1]};
    wire signed [29:0] ax_num = {1'b0, ax_u};
    wire signed [29:0] ay_num = {1'b0, ay_u};
    wire signed [14:0] ax_q, ay_q;
    sbala_div #(.NUM_W(30), .DEN_W(15), .QUOT_W(14), .BPC(7)) u_div_ax (
        .clk(clk), .rst(rst), .start_i(a_div_start), .num_i(ax_num), .den_i(l_h8p),
        .q_o(ax_q), .ovf_o(dax_ovf), .busy_o(dax_busy));
    sbala_div #(.NUM_W(30), .DEN_W(15), .QUOT_W(14), .BPC(7)) u_div_ay (
        .clk(clk), .rst(rst), .start_i(a_div_start), .num_i(ay_num), .den_i(l_h8p),
        .q_o(ay_q), .ovf_o(day_ovf), .busy_o(day_busy));

    wire ax_neg = l_ny ^ l_side;
    wire ay_neg = ~l_nx ^ l_side;

    // ------------------------------------------------------------------ frame sequencer
    reg  [6:0]         f_cnt;
    assign frame_busy_o = f_cnt != 7'd0;
    wire               f_go = (f_cnt == K_CAP[6:0]) && !a_busy_o && !slope_ok_i;

    reg  signed [17:0] f_x2, f_y2;
    reg         [10:0] f_hm;
    reg                f_hnx, f_hny, f_ext;
    reg         [13:0] f_r0;

    // A values latched for this frame
    reg  signed [17:0] k_x1, k_y1;
    reg         [10:0] k_m, k_mp;
    reg         [14:0] k_h8m;
    reg                k_nx, k_ny, k_s;

    reg  signed [31:0] nx3_q;
    reg         [11:0] den_c_q;
    reg  signed [16:0] ex_q, ey_q;
    reg         [33:0] qe_q;
    reg  signed [29:0] dot_q;
    reg  signed [20:0] x3f_q;
    reg  signed [34:0] dy3n_q;
    reg                dnx_q, dny_q;
    reg  signed [18:0] bdx_q, bdy_q;

    // --- dividers: div0 (x3, y3, D x), div1 (D y, BD slope), div2/div3 (F)
    wire s_dc  = f_cnt == K_DC[6:0];
    wire s_dy3 = f_cnt == K_DY3[6:0];
    wire s_dd  = f_cnt == K_DD[6:0];
    wire s_dbd = f_cnt == K_DBD[6:0];
    wire s_df  = f_cnt == K_DF[6:0];

    wire        [23:0] dx_num = {10'd0, nr3_o} * 24'd800 + {10'd0, k_h8m[14:1]};
    wire        [28:0] dy_num = {15'd0, nr3_o} * {15'd0, k_m, 3'b000} + {15'd0, k_h8m[14:1]};
    wire signed [18:0] bdy_abs_s = bdy_q[18] ? -bdy_q : bdy_q;
    wire signed [18:0] bdx_abs_s = bdx_q[18] ? -bdx_q : bdx_q;
    wire        [18:0] bdy_abs = bdy_abs_s;
    wire        [18:0] bdx_abs = bdx_abs_s;
    wire        [25:0] bdy100  = {7'd0, bdy_abs} * 26'd100;

    reg  signed [45:0] d0_num, d1_num;
    reg         [29:0] d0_den, d1_den;
    always @* begin
        if (s_dc) begin
            d0_num = {{10{nx3_q[31]}}, nx3_q, 4'b0000};
            d0_den = {18'd0, den_c_q};
        end else if (s_dy3) begin
            d0_num = {{11{dy3n_q[34]}}, dy3n_q};
            d0_den = 30'd1600;
        end else begin
            d0_num = {22'd0, dx_num};
            d0_den = {15'd0, k_h8m};
        end
        if (s_dd) begin
            d1_num = {17'd0, dy_num};
            d1_den = {15'd0, k_h8m};
        end else begin
            d1_num = {20'd0, bdy100};
            d1_den = {11'd0, bdx_abs};
        end
    end

    wire signed [20:0] q0, q1, q2, q3;
    /* verilator lint_off UNUSEDSIGNAL */
    wire               o0, b0, b1, b2, b3;
    /* verilator lint_on UNUSEDSIGNAL */
    wire               o1, o2, o3;
    sbala_div #(.NUM_W(46), .DEN_W(30), .QUOT_W(20), .BPC(FDIV_BPC)) u_div0 (
        .clk(clk), .rst(rst), .start_i(s_dc | s_dy3 | s_dd), .num_i(d0_num), .den_i(d0_den),
        .q_o(q0), .ovf_o(o0), .busy_o(b0));
    sbala_div #(.NUM_W(46), .DEN_W(30), .QUOT_W(20), .BPC(FDIV_BPC)) u_div1 (
        .clk(clk), .rst(rst), .start_i(s_dd | s_dbd), .num_i(d1_num), .den_i(d1_den),
        .q_o(q1), .ovf_o(o1), .busy_o(b1));

    wire        [28:0] dot_abs_w = dot_q[29] ? (~dot_q[28:0] + 1'b1) : dot_q[28:0];
    wire        [39:0] fx_num = {6'd0, qe_q} * 40'd50;
    wire        [44:0] fy_num = {11'd0, qe_q} * {34'd0, k_mp};
    sbala_div #(.NUM_W(46), .DEN_W(30), .QUOT_W(20), .BPC(FDIV_BPC)) u_div2 (
        .clk(clk), .rst(rst), .start_i(s_df), .num_i({6'd0, fx_num}),
        .den_i({1'b0, dot_abs_w}), .q_o(q2), .ovf_o(o2), .busy_o(b2));
    sbala_div #(.NUM_W(46), .DEN_W(30), .QUOT_W(20), .BPC(FDIV_BPC)) u_div3 (
        .clk(clk), .rst(rst), .start_i(s_df), .num_i({1'b0, fy_num}),
        .den_i({dot_abs_w, 1'b0}), .q_o(q3), .ovf_o(o3), .busy_o(b3));

    // --- combinational helpers
    wire signed [18:0] ddx = {f_x2[17], f_x2} - {a_x_o[17], a_x_o};
    wire signed [18:0] ddy = {f_y2[17], f_y2} - {a_y_o[17], a_y_o};
    wire signed [25:0] t_dy100 = ddy * 26'sd100;
    wire signed [31:0] t_mx1 = $signed({1'b0, a_m}) * a_x_o;
    wire signed [31:0] t_mpx2 = $signed({1'b0, m_perp_o}) * f_x2;
    wire               a_s = a_nx ^ a_ny;
    wire signed [31:0] t_dy100_e = {{6{t_dy100[25]}}, t_dy100};
    wire signed [31:0] nx3_w = (a_s ? -t_dy100_e : t_dy100_e) + t_mx1 + t_mpx2;
    wire signed [33:0] ex2 = ex_q * ex_q;
    wire signed [33:0] ey2 = ey_q * ey_q;
    wire signed [29:0] ey_mp = ey_q * $signed({1'b0, k_mp});
    wire signed [29:0] ex100 = ex_q * 30'sd100;
    wire signed [29:0] dot_w = k_s ? ex100 + ey_mp : ex100 - ey_mp;

    wire        [16:0] ex_abs = ex_q[16] ? (~ex_q + 1'b1) : ex_q;
    wire        [16:0] ey_abs = ey_q[16] ? (~ey_q + 1'b1) : ey_q;
    wire        [17:0] hab_w;
    sbala_hypot #(.IN_W(17)) u_hab (.x_i(ex_abs), .y_i(ey_abs), .h_o(hab_w));

    wire signed [18:0] acx = {c_x_o[17], c_x_o} - {k_x1[17], k_x1};
    wire signed [18:0] acy = {c_y_o[17], c_y_o} - {k_y1[17], k_y1};
    wire        [18:0] acx_abs = acx[18] ? (~acx + 1'b1) : acx;
    wire        [18:0] acy_abs = acy[18] ? (~acy + 1'b1) : acy;
    wire        [19:0] hac_w;
    sbala_hypot #(.IN_W(19)) u_hac (.x_i(acx_abs), .y_i(acy_abs), .h_o(hac_w));
    wire        [19:0] hbd_w;
    sbala_hypot #(.IN_W(19)) u_hbd (.x_i(bdx_abs), .y_i(bdy_abs), .h_o(hbd_w));

    wire signed [22:0] x3_rel = {{2{x3f_q[20]}}, x3f_q} - {{1{k_x1[17]}}, k_x1, 4'b0000};
    wire signed [34:0] dy3_prod = x3_rel * $signed({1'b0, k_m});

    wire               t1_w, t2_w;
    sbala_turn1 u_turn1 (.h_nx_i(f_hnx), .h_ny_i(f_hny), .h_m_i(f_hm),
                         .bd_nx_i(bd_nx_o), .bd_ny_i(bd_ny_o), .bd_m_i(bd_m_o), .left_o(t1_w));
    sbala_turn2 u_turn2 (.bd_nx_i(bd_nx_o), .bd_ny_i(bd_ny_o), .bd_m_i(bd_m_o),
                         .ad_nx_i(k_nx), .ad_ny_i(k_ny), .ad_m_i(k_m), .left_o(t2_w));
    wire        [6:0]  ang_h, ang_bd;
    sbala_lut u_lut_h  (.m_i(f_hm),   .nx_i(f_hnx),   .ny_i(f_hny),   .ang_o(ang_h));
    sbala_lut u_lut_bd (.m_i(bd_m_o), .nx_i(bd_nx_o), .ny_i(bd_ny_o), .ang_o(ang_bd));
    wire        [6:0]  ang_d0 = (ang_h >= ang_bd) ? ang_h - ang_bd : ang_bd - ang_h;
    wire        [6:0]  ang_d  = (ang_d0 > 7'd36) ? 7'd72 - ang_d0 : ang_d0;
    wire               tad_w;
    reg                turn_ad_q;
    sbala_turn1 u_turn_ad (.h_nx_i(f_hnx), .h_ny_i(f_hny), .h_m_i(f_hm),
                           .bd_nx_i(k_nx), .bd_ny_i(k_ny), .bd_m_i(k_m), .left_o(tad_w));
    wire        [6:0]  ang_ad;
    sbala_lut u_lut_ad (.m_i(k_m),    .nx_i(k_nx),    .ny_i(k_ny),    .ang_o(ang_ad));
    wire        [6:0]  ang_e0 = (ang_h >= ang_ad) ? ang_h - ang_ad : ang_ad - ang_h;
    wire        [6:0]  ang_e  = (ang_e0 > 7'd36) ? 7'd72 - ang_e0 : ang_e0;
    reg                aligned2_q;

    wire        [19:0] hac_s = hac_w >> 2;
    wire signed [23:0] x1_e = {{6{k_x1[17]}}, k_x1};
    wire signed [23:0] y1_e = {{6{k_y1[17]}}, k_y1};
    wire signed [23:0] q0_e = {{3{q0[20]}}, q0};
    wire signed [23:0] q1_e = {{3{q1[20]}}, q1};
    wire signed [23:0] q2_e = {{3{q2[20]}}, q2};
    wire signed [23:0] q3_e = {{3{q3[20]}}, q3};
    // one bit wider than x3f_q: the divider's saturated maximum + 8 must not wrap negative
    wire signed [21:0] x3_rnd = ($signed({x3f_q[20], x3f_q}) + 22'sd8) >>> 4;

    // Simulator speed (Icarus): the six clocked processes of this unit in one block, entered
    // only when act is high (Icarus wakes every always block on every edge; two of these
    // units idle in the chip between frames). With rst, the triggers, the busy flags and the
    // two ready / done pulses low the block changes nothing (a_cnt = f_cnt = 0: no step
    // matches). Each register is written as in its own process, in the order below.
    wire act = rst | slope_ok_i | a_busy_o | a_ready_o | frame_i | frame_busy_o | frame_done_o;
    always @(posedge clk) if (act) begin
        // point A: sequencer (a_cnt reset), a_ready_o
        if (rst) begin
            a_cnt     <= 4'd0;
            a_ready_o <= 1'b0;
        end else begin
            a_ready_o <= a_cnt == 4'd8;
            if (a_cnt == 4'd8)      a_cnt <= 4'd0;
            else if (a_cnt != 4'd0) a_cnt <= a_cnt + 4'd1;
            else if (slope_ok_i)    a_cnt <= 4'd1;
        end
        // point A: A and the values published with it (reset)
        if (rst) begin
            a_x_o    <= 18'sd0;
            a_y_o    <= 18'sd0;
            m_perp_o <= 11'd0;
            a_m      <= 11'd5;
            a_h8m    <= 15'd800;
            a_nx     <= 1'b0;
            a_ny     <= 1'b0;
        end else if (a_cnt == 4'd8) begin
            a_x_o    <= sat18(ax_neg ? {{6{l_x0[17]}}, l_x0} - {{9{ax_q[14]}}, ax_q}
                                     : {{6{l_x0[17]}}, l_x0} + {{9{ax_q[14]}}, ax_q});
            a_y_o    <= sat18(ay_neg ? {{6{l_y0[17]}}, l_y0} - {{9{ay_q[14]}}, ay_q}
                                     : {{6{l_y0[17]}}, l_y0} + {{9{ay_q[14]}}, ay_q});
            m_perp_o <= l_mp;
            a_m      <= l_m;
            a_h8m    <= l_h8m;
            a_nx     <= l_nx;
            a_ny     <= l_ny;
        end
        // point A: the leader's inputs and the intermediate slopes (not reset)
        if (a_start) begin
            l_x0   <= lead_x_i;
            l_y0   <= lead_y_i;
            l_nr   <= nr_i;
            l_nx   <= lead_nx_i;
            l_ny   <= lead_ny_i;
            l_side <= side_i;
            l_m    <= clamp_m(lead_m_i);
        end
        if (a_cnt == 4'd1) l_h8m <= h8m_w[14:0];
        if (a_cnt == 4'd3) l_mp  <= clamp_m(dm_q[11:0]);
        if (a_cnt == 4'd4) l_h8p <= h8p_w[14:0];
        // frame sequencer (f_cnt reset), frame_done_o
        if (rst) begin
            f_cnt        <= 7'd0;
            frame_done_o <= 1'b0;
        end else begin
            frame_done_o <= f_cnt == K_DONE[6:0];
            if (f_cnt == 7'd0) begin
                if (frame_i) f_cnt <= 7'd1;
            end else if (f_cnt == K_CAP[6:0]) begin
                if (f_go) f_cnt <= 7'd2;
            end else if (f_cnt == K_DONE[6:0]) begin
                f_cnt <= 7'd0;
            end else begin
                f_cnt <= f_cnt + 7'd1;
            end
        end
        // frame: the follower's inputs (not reset)
        if (f_cnt == 7'd0 && frame_i) begin
            f_x2  <= fol_x_i;
            f_y2  <= fol_y_i;
            f_hm  <= clamp_m(fol_m_i);
            f_hnx <= fol_nx_i;
            f_hny <= fol_ny_i;
            f_ext <= extended_i;
            f_r0  <= r0_i;
        end
        // frame: the datapath registers (not reset)
        if (f_go) begin
            k_x1    <= a_x_o;
            k_y1    <= a_y_o;
            k_m     <= a_m;
            k_mp    <= m_perp_o;
            k_h8m   <= a_h8m;
            k_nx    <= a_nx;
            k_ny    <= a_ny;
            k_s     <= a_s;
            nx3_q   <= nx3_w;
            den_c_q <= {1'b0, a_m} + {1'b0, m_perp_o};
            ex_q    <= sat17(ddx);
            ey_q    <= sat17(ddy);
        end
        if (s_dc) begin
            qe_q     <= $unsigned(ex2) + $unsigned(ey2);
            dot_q    <= dot_w;
            ab_len_o <= hab_w;
        end
        if (f_cnt == K_X3F[6:0]) x3f_q <= q0;
        if (f_cnt == K_X3[6:0]) begin
            c_x_o  <= sat18({{2{x3_rnd[21]}}, x3_rnd});
            dy3n_q <= k_s ? -dy3_prod : dy3_prod;
        end
        if (f_cnt == K_F[6:0]) begin
            f_x_o   <= sat18(dot_q[29] ? x1_e - q2_e : x1_e + q2_e);
            f_y_o   <= sat18((k_s ^ dot_q[29]) ? y1_e + q3_e : y1_e - q3_e);
            f_inf_o <= o2 | o3;
        end
        if (f_cnt == K_Y3[6:0]) c_y_o <= sat18(y1_e + q0_e);
        if (f_cnt == K_NR3[6:0]) begin
            nr3_o <= f_ext ? f_r0 : ((hac_s > 20'd16383) ? 14'd16383 : hac_s[13:0]);
            dnx_q <= c_x_o < k_x1;
            dny_q <= c_y_o < k_y1;
        end
        if (f_cnt == K_D[6:0]) begin
            d_x_o <= sat18(dnx_q ? x1_e - q0_e : x1_e + q0_e);
            d_y_o <= sat18(dny_q ? y1_e - q1_e : y1_e + q1_e);
        end
        if (f_cnt == K_BD[6:0]) begin
            bdx_q <= {d_x_o[17], d_x_o} - {f_x2[17], f_x2};
            bdy_q <= {d_y_o[17], d_y_o} - {f_y2[17], f_y2};
        end
        if (s_dbd) bd_len_o <= hbd_w;
        if (f_cnt == K_MBD[6:0]) begin
            bd_m_o  <= o1 ? 11'd2000 : clamp_m((q1 > 21'sd4095) ? 12'd4095 : q1[11:0]);
            bd_nx_o <= bdx_q[18];
            bd_ny_o <= bdy_q[18];
        end
        if (f_cnt == K_TURN[6:0]) begin
            turn1_o   <= t1_w;
            turn2_o   <= t2_w;
            aligned_o <= ang_d <= TOL_A;
            aligned2_q <= ang_e <= TOL_A;
            turn_ad_q  <= tad_w;
        end
    end

    sbala_fsm #(.TOL_LEN(TOL_LEN), .STOP_DIST(STOP_DIST)) u_fsm (
        .clk(clk), .rst(rst), .arm_i(arm_i), .upd_i(f_cnt == K_DONE[6:0]),
        .aligned_i(aligned_o), .aligned2_i(aligned2_q), .turn1_i(turn1_o), .turn2_i(turn2_o), .turn_ad_i(turn_ad_q), .bd_len_i(bd_len_o),
        .nr3_i(nr3_o), .ab_len_i(ab_len_o), .state_o(state_o), .cmd_o(cmd_o));
endmodule
`resetall
