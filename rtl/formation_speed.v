// formation_speed -- five-level speed controller of a follower (algorithms §10, Yu 2011 7.3).
//
// Purpose
//   From the follower B, its virtual destination A' and the leader's direction, picks one of
//   the five speed buttons: the error is the projection of B->A' onto the leader's direction
//   minus the look-ahead AC (positive: the follower lags).
//
// Equations (label units x100; models/formation_speed.py is the bit-exact model)
//   u    = (nx ? -100 : 100, ny ? -m : m)               SBALA's direction (m = |slope| x100)
//   dot  = (ax - bx) u_x + (ay - by) u_y
//   h8   = hyp(800, 8 m)                                 rtl/sbala_hypot.v, 3 fraction bits
//   e    = 8 dot / h8 - ac, never divided: 8 dot is compared with (ac + k) h8, k = +-NEAR, +-FAR
//   level_o = 4 if e > FAR, 3 if e > NEAR, 2 if e >= -NEAR, 1 if e >= -FAR, else 0
//   (speeds 15, 12, 10, 7, 5 cm/s: the command index of models/rc5.py is 4 + level_o)
//
// Parameters
//   COORD_W    signed coordinate width (bits)
//   SLOPE_W    slope magnitude width (bits)
//   LEN_W      look-ahead width (bits, unsigned)
//   NEAR_X100  dead band half width, label x100 (50: 0.5 label)
//   FAR_X100   second threshold, label x100 (150: 1.5 labels)
//
// Ports
//   clk, rst         clock, synchronous active-high reset of the valid pipeline
//   start_i          the inputs are sampled on this clock
//   ax_i, ay_i       A' (signed), bx_i, by_i the follower (signed)
//   m_i, nx_i, ny_i  leader direction; ac_i look-ahead AC
//   valid_o          pulse: level_o holds the level of the inputs sampled one clock earlier
//   level_o          0..4
//
// Schedule (one start per clock)
//   edge t   : start_i sampled; stage 1 registers 8 dot, h8 and ac
//   edge t+1 : the four products (ac + k) h8 and comparisons; level_o, valid_o written
//   Latency: inputs sampled by edge t give level_o written by edge t + 1 (a monitor records
//   it on clock t + 2).
`resetall
`timescale 1ns/1ps
`default_nettype none
module formation_speed #(
    parameter integer COORD_W   = 18,   // signed coordinate width
    parameter integer SLOPE_W   = 11,   // slope magnitude width
    parameter integer LEN_W     = 14,   // look-ahead width
    parameter integer NEAR_X100 = 50,   // 0.5 label
    parameter integer FAR_X100  = 150   // 1.5 labels
) (
    input  wire                      clk,
    input  wire                      rst,
    input  wire                      start_i,
    input  wire signed [COORD_W-1:0] ax_i,
    input  wire signed [COORD_W-1:0] ay_i,
    input  wire signed [COORD_W-1:0] bx_i,
    input  wire signed [COORD_W-1:0] by_i,
    input  wire        [SLOPE_W-1:0] m_i,
    input  wire                      nx_i,
    input  wire                      ny_i,
    input  wire        [LEN_W-1:0]   ac_i,
    output reg                       valid_o,
    output reg         [2:0]         level_o
);
    localparam integer P_W = COORD_W + SLOPE_W + 7;     // 8 dot: a difference (COORD_W+1) times
                                                        // a direction (SLOPE_W+2), summed, x8
    localparam integer H_W = SLOPE_W + 4;               // h8 (8 m < 2^(SLOPE_W+3); hyp adds 1)
    localparam integer T_W = LEN_W + 2;                 // ac + k, signed (k below 2^LEN_W)
    localparam integer C_W = T_W + H_W + 1;             // (ac + k) h8
    localparam integer W   = (P_W > C_W) ? P_W : C_W;   // comparison width

    generate
        if (NEAR_X100 < 0 || FAR_X100 < NEAR_X100 || FAR_X100 >= (1 << LEN_W) || SLOPE_W < 7)
        begin : g_bad_thresholds
            formation_speed_thresholds_must_be_ordered u_bad ();
        end
    endgenerate

    // ---- stage 1: 8 dot, h8
    localparam signed [P_W-1:0] HUNDRED      = {{(P_W-7){1'b0}}, 7'd100};
    localparam        [SLOPE_W+2:0] H_UNIT_8 = {{(SLOPE_W-7){1'b0}}, 10'd800};      // |(100, 0)| with three fraction bits
    wire signed [P_W-1:0] axe = {{(P_W-COORD_W){ax_i[COORD_W-1]}}, ax_i};
    wire signed [P_W-1:0] aye = {{(P_W-COORD_W){ay_i[COORD_W-1]}}, ay_i};
    wire signed [P_W-1:0] bxe = {{(P_W-COORD_W){bx_i[COORD_W-1]}}, bx_i};
    wire signed [P_W-1:0] bye = {{(P_W-COORD_W){by_i[COORD_W-1]}}, by_i};
    wire signed [P_W-1:0] dx  = axe - bxe;
    wire signed [P_W-1:0] dy  = aye - bye;
    wire signed [P_W-1:0] m_s = {{(P_W-SLOPE_W){1'b0}}, m_i};
    wire signed [P_W-1:0] ux  = nx_i ? -HUNDRED : HUNDRED;
    wire signed [P_W-1:0] uy  = ny_i ? -m_s : m_s;
    wire signed [P_W-1:0] dot8 = (dx * ux + dy * uy) <<< 3;
    wire [H_W-1:0] h8_w;
    sbala_hypot #(.IN_W(SLOPE_W + 3)) u_h8 (.x_i(H_UNIT_8), .y_i({m_i, 3'b000}), .h_o(h8_w));

    reg                   vld_q;
    reg signed [P_W-1:0]  dot8_q;
    reg        [H_W-1:0]  h8_q;
    reg        [LEN_W-1:0] ac_q;
    // ---- stage 2: compare with (ac + k) h8
    wire signed [W-1:0] d8  = {{(W-P_W){dot8_q[P_W-1]}}, dot8_q};
    wire signed [W-1:0] h8s = {{(W-H_W){1'b0}}, h8_q};
    wire signed [W-1:0] acs = {{(W-LEN_W){1'b0}}, ac_q};
    localparam signed [W-1:0] K_FAR  = {{(W-LEN_W){1'b0}}, FAR_X100[LEN_W-1:0]};
    localparam signed [W-1:0] K_NEAR = {{(W-LEN_W){1'b0}}, NEAR_X100[LEN_W-1:0]};
    wire signed [W-1:0] t_far_p  = (acs + K_FAR)  * h8s;
    wire signed [W-1:0] t_near_p = (acs + K_NEAR) * h8s;
    wire signed [W-1:0] t_near_m = (acs - K_NEAR) * h8s;
    wire signed [W-1:0] t_far_m  = (acs - K_FAR)  * h8s;
    // Simulator speed (Icarus): both stages' registers in one clocked block (Icarus wakes
    // every always block on every edge; the chip has two of these units): stage 1 (vld_q,
    // dot8_q, h8_q, ac_q) and stage 2 (valid_o, level_o), each register as in its stage.
    always @(posedge clk) begin
        if (rst) vld_q <= 1'b0;
        else     vld_q <= start_i;
        dot8_q <= dot8;
        h8_q   <= h8_w;
        ac_q   <= ac_i;
        if (rst) valid_o <= 1'b0;
        else     valid_o <= vld_q;
        if      (d8 >  t_far_p)  level_o <= 3'd4;
        else if (d8 >  t_near_p) level_o <= 3'd3;
        else if (d8 >= t_near_m) level_o <= 3'd2;
        else if (d8 >= t_far_m)  level_o <= 3'd1;
        else                     level_o <= 3'd0;
    end
endmodule
`resetall
