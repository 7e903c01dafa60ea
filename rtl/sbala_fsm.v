// sbala_fsm -- SBALA manoeuvre state machine arc_1 -> straight -> arc_2 -> stop (algorithms §9, Yu 2011 6.4).
//
// Evaluated once per frame (upd_i, one clock after the frame's turn rules are registered):
//   arc_1:    aligned (heading within TOL_STEPS x 5 deg of BD)  -> straight; else turn1
//   straight: |BD| <= |AD| + TOL_LEN (point E reached)         -> arc_2, latch turn2
//   arc_2:    |AB| < STOP_DIST or |AB| above its minimum        -> stop; else turn2, or
//             straight once the heading is within tolerance of the leader's direction
//             (aligned2_i: the robot's arcs have the fixed radius R0); after an overshoot
//             (reaction delay) it turns back by the heading -> AD rule (turn_ad_i). turn2_i
//             (Table 6.3) gives the turn on entering arc_2.
//   stop:     stays until arm_i (re-arm: arc_1).
// arm_i has priority over upd_i. cmd_o: 0 stop, 1 straight, 2 left, 3 right.
// state_o: 0 stop, 1 arc_1, 2 straight, 3 arc_2. Reset: stop.
`timescale 1ns/1ps
`default_nettype none
module sbala_fsm #(
    parameter integer TOL_LEN   = 25,    // ||BD| - |AD|| tolerance for E (x100 label)
    parameter integer STOP_DIST = 100    // stop below this |AB| (x100 label)
) (
    input  wire        clk,
    input  wire        rst,
    input  wire        arm_i,
    input  wire        upd_i,
    input  wire        aligned_i,
    input  wire        aligned2_i,
    input  wire        turn1_i,
    input  wire        turn2_i,
    input  wire        turn_ad_i,
    input  wire [19:0] bd_len_i,
    input  wire [13:0] nr3_i,
    input  wire [17:0] ab_len_i,
    output reg  [1:0]  state_o,
    output reg  [1:0]  cmd_o
);
    localparam [1:0] ST_STOP = 2'd0, ST_ARC1 = 2'd1, ST_STRAIGHT = 2'd2, ST_ARC2 = 2'd3;
    localparam [1:0] CMD_STOP = 2'd0, CMD_STRAIGHT = 2'd1, CMD_LEFT = 2'd2, CMD_RIGHT = 2'd3;

    reg [17:0] ab_min_q;
    wire [20:0] e_lim = {7'd0, nr3_i} + TOL_LEN[20:0];

    // Simulator speed (Icarus): entered only when act is high (Icarus wakes every always block
    // on every edge; two of these units idle in the chip between frames): one test instead of
    // three while rst, arm_i and upd_i are low, when the block changes nothing.
    wire act = rst | arm_i | upd_i;
    always @(posedge clk) if (act) begin
        if (rst) begin
            state_o  <= ST_STOP;
            cmd_o    <= CMD_STOP;
            ab_min_q <= {18{1'b1}};
        end else if (arm_i) begin
            state_o  <= ST_ARC1;
            ab_min_q <= {18{1'b1}};
        end else if (upd_i) begin
            case (state_o)
                ST_ARC1: begin
                    if (aligned_i) begin
                        state_o <= ST_STRAIGHT;
                        cmd_o   <= CMD_STRAIGHT;
                    end else begin
                        cmd_o   <= turn1_i ? CMD_LEFT : CMD_RIGHT;
                    end
                end
                ST_STRAIGHT: begin
                    if ({1'b0, bd_len_i} <= e_lim) begin
                        state_o  <= ST_ARC2;
                        cmd_o    <= turn2_i ? CMD_LEFT : CMD_RIGHT;
                        ab_min_q <= ab_len_i;
                    end else begin
                        cmd_o    <= CMD_STRAIGHT;
                    end
                end
                ST_ARC2: begin
                    if (ab_len_i < STOP_DIST[17:0] || ab_len_i > ab_min_q) begin
                        state_o <= ST_STOP;
                        cmd_o   <= CMD_STOP;
                    end else begin
                        ab_min_q <= ab_len_i;
                        cmd_o    <= aligned2_i ? CMD_STRAIGHT : (turn_ad_i ? CMD_LEFT : CMD_RIGHT);
                    end
                end
                default: cmd_o <= CMD_STOP;
            endcase
        end
    end
endmodule
`resetall
