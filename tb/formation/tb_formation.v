// tb_formation -- bench top for rtl/formation.v: clk_gen, the DUT and one record monitor
// (+mon_out=FILE: every output at valid_o, in the order of the concatenation below, the
// fields of tb/formation/test_formation.py SPEC); Python drives the inputs and start once per
// frame (tb/formation/test_formation.py) and raises `mon_flush` at the end. `rst_py` adds a
// reset pulse of Python's own to clk_gen's.
`timescale 1ns/1ps
`default_nettype none
module tb_formation #(
    parameter integer X_W = 8,
    parameter integer Y_W = 7
);
    wire clk /*verilator public_flat_rw*/;
    wire rst /*verilator public_flat_rw*/;
    wire [31:0] cycle /*verilator public_flat_rw*/;
    clk_gen u_clk (.clk(clk), .rst(rst), .cycle(cycle));

    reg                 rst_py    /*verilator public_flat_rw*/ = 1'b0;
    reg                 start     /*verilator public_flat_rw*/ = 1'b0;
    reg                 ok        /*verilator public_flat_rw*/ = 1'b0;
    reg  [2:0]          locked    /*verilator public_flat_rw*/ = 3'd0;
    reg  [2:0]          lost      /*verilator public_flat_rw*/ = 3'd0;
    reg  [3*X_W-1:0]    xmin      /*verilator public_flat_rw*/ = 0;
    reg  [3*X_W-1:0]    xmax      /*verilator public_flat_rw*/ = 0;
    reg  [3*Y_W-1:0]    ymin      /*verilator public_flat_rw*/ = 0;
    reg  [3*Y_W-1:0]    ymax      /*verilator public_flat_rw*/ = 0;
    reg  [3*(X_W+1)-1:0] w        /*verilator public_flat_rw*/ = 0;
    reg  [3*(Y_W+1)-1:0] l        /*verilator public_flat_rw*/ = 0;
    reg  [1:0]          ppir_ok   /*verilator public_flat_rw*/ = 2'd0;
    reg  [31:0]         rv        /*verilator public_flat_rw*/ = 32'd0;
    reg  [31:0]         rh        /*verilator public_flat_rw*/ = 32'd0;
    reg                 enable    /*verilator public_flat_rw*/ = 1'b0;
    reg  [2:0]          shape     /*verilator public_flat_rw*/ = 3'd0;
    reg  [13:0]         spacing   /*verilator public_flat_rw*/ = 14'd400;
    reg  [13:0]         ac        /*verilator public_flat_rw*/ = 14'd800;
    reg  [13:0]         r0        /*verilator public_flat_rw*/ = 14'd200;
    reg  [9:0]          t_reset   /*verilator public_flat_rw*/ = 10'd17;
    reg  [2:0]          lead_speed /*verilator public_flat_rw*/ = 3'd2;
    reg  [7:0]          head_min  /*verilator public_flat_rw*/ = 8'd50;
    reg  [10:0]         head0_m   /*verilator public_flat_rw*/ = 11'd2000;
    reg                 head0_nx  /*verilator public_flat_rw*/ = 1'b0;
    reg                 head0_ny  /*verilator public_flat_rw*/ = 1'b0;
    reg  [7:0]          start_gap /*verilator public_flat_rw*/ = 8'd17;
    reg  [3:0]          cmd_gap   /*verilator public_flat_rw*/ = 4'd4;
    reg  [7:0]          lost_max  /*verilator public_flat_rw*/ = 8'd17;
    reg                 mon_flush /*verilator public_flat_rw*/ = 1'b0;

    wire        valid, busy;
    wire [5:0]  motion, phase;
    wire [8:0]  speed;
    wire [2:0]  send, stale, hnx, hny;
    wire [11:0] cmd;
    wire [32:0] hm;
    wire [1:0]  ran, arm, b_ok;
    wire [3:0]  sb_state;
    wire [35:0] bx, by, ax, ay, h_ab;
    wire [5:0]  level;
    wire [19:0] timer;

    formation #(.X_W(X_W), .Y_W(Y_W)) dut (
        .clk(clk), .rst(rst | rst_py), .start_i(start), .ok_i(ok), .locked_i(locked),
        .lost_i(lost), .xmin_i(xmin), .xmax_i(xmax), .ymin_i(ymin), .ymax_i(ymax), .w_i(w),
        .l_i(l), .ppir_ok_i(ppir_ok), .rv_i(rv), .rh_i(rh), .enable_i(enable),
        .shape_i(shape), .spacing_i(spacing), .ac_i(ac), .r0_i(r0), .t_reset_i(t_reset),
        .lead_speed_i(lead_speed), .head_min_i(head_min), .head0_m_i(head0_m),
        .head0_nx_i(head0_nx), .head0_ny_i(head0_ny), .start_gap_i(start_gap),
        .cmd_gap_i(cmd_gap), .lost_max_i(lost_max), .valid_o(valid), .busy_o(busy),
        .motion_o(motion), .speed_o(speed), .send_o(send), .cmd_o(cmd), .phase_o(phase),
        .stale_o(stale), .head_m_o(hm), .head_nx_o(hnx), .head_ny_o(hny), .ran_o(ran),
        .arm_o(arm), .sb_state_o(sb_state), .b_ok_o(b_ok), .bx_o(bx), .by_o(by), .ax_o(ax),
        .ay_o(ay), .level_o(level), .h_ab_o(h_ab), .timer_o(timer));

    // per robot r {motion, speed, send, cmd, phase, stale, m, nx, ny} (26 bits), robots 0..2,
    // then per follower f {ran, arm, state, b_ok, bx, by, ax, ay, level, h_ab, timer}
    // (108 bits), followers 0..1
    wire [77:0] rob_w;
    wire [215:0] fol_w;
    genvar g;
    generate
        for (g = 0; g < 3; g = g + 1) begin : g_r
            assign rob_w[77 - 26*g -: 26] = {motion[2*g +: 2], speed[3*g +: 3], send[g],
                                            cmd[4*g +: 4], phase[2*g +: 2], stale[g],
                                            hm[11*g +: 11], hnx[g], hny[g]};
        end
        for (g = 0; g < 2; g = g + 1) begin : g_f
            assign fol_w[215 - 108*g -: 108] = {ran[g], arm[g], sb_state[2*g +: 2], b_ok[g],
                                               bx[18*g +: 18], by[18*g +: 18], ax[18*g +: 18],
                                               ay[18*g +: 18], level[3*g +: 3],
                                               h_ab[18*g +: 18], timer[10*g +: 10]};
        end
    endgenerate

    /* verilator lint_off UNUSEDSIGNAL */
    wire [31:0] count;
    wire        busy_unused = busy;
    /* verilator lint_on UNUSEDSIGNAL */
    stream_monitor #(.DATA_W(294), .PLUSARG("mon_out=%s")) u_mon (
        .clk(clk), .cycle(cycle), .valid(valid), .sof(1'b0), .eol(1'b0), .x(16'd0),
        .y(16'd0), .data({rob_w, fol_w}), .flush(mon_flush), .count(count));
endmodule
`resetall
