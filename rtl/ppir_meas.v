// ppir_meas -- PPIR measurements of the two followers relative to the leader, from the
// tracker's three boxes (algorithms §5 and §8, Yu 2011 5.2), at the end of the frame.
//
// Purpose
//   rtl/tracker.v reports per robot a box (xmin..xmax, ymin..ymax), width w = x' and length
//   l = y'. Robot 0 is the leader, robots 1 and 2 the followers. For follower f this core
//   drives one rtl/ppir.v instance (port group f) with
//       fol_w = x0' = w[f],  fol_l = y0' = l[f],  lead_w = x1' = w[0],  lead_l = y1' = l[0]
//       gap_d = d' = max(0, ymin[f] - ymax[0] - 1, ymin[0] - ymax[f] - 1)  rows between the boxes
//       gap_s = s' = max(0, xmin[f] - xmax[0] - 1, xmin[0] - xmax[f] - 1)  columns between them
//   with the label edges the chain loses given back (models/tracker.py EDGE_W, EDGE_L): the
//   noise filter's three-row AND takes a row off each end of every label (L_ADD = 2) and the
//   colour discrimination about half a column off each side (W_ADD = 1), so the PPIR gets
//       fol_w + W_ADD, fol_l + L_ADD, lead_w + W_ADD, lead_l + L_ADD,
//       gap_d = max(0, d' - L_ADD), gap_s = max(0, s' - W_ADD)
//   and pulses start f when the frame was well formed (res_ok) and both the leader and the
//   follower are locked and not lost; no pulse otherwise (PPIR gives no result that frame).
//   n, triangle and beta are settings (ppir_n_i, ppir_tri_i[f], ppir_beta_i) passed through.
//
// Ports
//   res_*                 the tracker's results (see rtl/tracker.v), sampled when res_valid_i
//   start_o[f]            one clock, one clock after res_valid_i (the PPIR's start_i)
//   fol_w_o, fol_l_o, lead_w_o, lead_l_o, gap_d_o, gap_s_o   [2*MEAS_W-1:0], follower f at
//                         [f*MEAS_W +: MEAS_W] (f = 0: robot 1, f = 1: robot 2); held
//   n_o, tri_o, beta_o    the settings, to both instances
//
// Parameters: X_W, Y_W the tracker's column / row widths; CNT_W its count width (unused
// here but part of its results); MEAS_W the PPIR's measurement width (X_W + 1 and Y_W + 1 must
// fit); W_ADD, L_ADD the edge corrections above (0..3).
// Latency: res_valid_i sampled on clock e -> start_o and the measurements written on edge e,
// taken by the PPIR on e + 1 (its t). With the tracker: the frame's closing sample on clock
// c, res_valid on c+3 (as a monitor sees it), the PPIR's t = c + 3, ratios on its t + 8.
// Reset: synchronous, active high, clears start_o only.
`default_nettype none
module ppir_meas #(
    parameter integer X_W    = 11,    // tracker column width
    parameter integer Y_W    = 10,    // tracker row width
    parameter integer MEAS_W = 12,    // PPIR measurement width (pixels)
    parameter integer BETA_W = 8,     // PPIR beta width
    parameter integer W_ADD  = 1,     // columns given back to every label width (and gap)
    parameter integer L_ADD  = 2      // rows given back to every label length (and gap)
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 res_valid_i,
    input  wire                 res_ok_i,
    input  wire [2:0]           res_locked_i,
    input  wire [2:0]           res_lost_i,
    input  wire [3*X_W-1:0]     res_xmin_i,
    input  wire [3*X_W-1:0]     res_xmax_i,
    input  wire [3*Y_W-1:0]     res_ymin_i,
    input  wire [3*Y_W-1:0]     res_ymax_i,
    input  wire [3*(X_W+1)-1:0] res_w_i,
    input  wire [3*(Y_W+1)-1:0] res_l_i,
    input  wire [2:0]           ppir_n_i,
    input  wire [1:0]           ppir_tri_i,
    input  wire [BETA_W-1:0]    ppir_beta_i,
    output reg  [1:0]           start_o,
    output reg  [2*MEAS_W-1:0]  fol_w_o,
    output reg  [2*MEAS_W-1:0]  fol_l_o,
    output reg  [2*MEAS_W-1:0]  lead_w_o,
    output reg  [2*MEAS_W-1:0]  lead_l_o,
    output reg  [2*MEAS_W-1:0]  gap_d_o,
    output reg  [2*MEAS_W-1:0]  gap_s_o,
    output wire [2:0]           n_o,
    output wire [1:0]           tri_o,
    output wire [BETA_W-1:0]    beta_o
);
    generate
        if (X_W + 1 > MEAS_W || Y_W + 1 > MEAS_W || X_W < 2 || Y_W < 2 || W_ADD < 0
            || W_ADD > 3 || L_ADD < 0 || L_ADD > 3) begin : g_bad_width
            ppir_meas_box_wider_than_measurement u_bad ();
        end
    endgenerate

    assign n_o    = ppir_n_i;
    assign tri_o  = ppir_tri_i;
    assign beta_o = ppir_beta_i;

    wire ok0 = res_locked_i[0] & ~res_lost_i[0];
    wire [MEAS_W-1:0] lx0 = {{(MEAS_W-X_W){1'b0}}, res_xmin_i[0 +: X_W]};
    wire [MEAS_W-1:0] lx1 = {{(MEAS_W-X_W){1'b0}}, res_xmax_i[0 +: X_W]};
    wire [MEAS_W-1:0] ly0 = {{(MEAS_W-Y_W){1'b0}}, res_ymin_i[0 +: Y_W]};
    wire [MEAS_W-1:0] ly1 = {{(MEAS_W-Y_W){1'b0}}, res_ymax_i[0 +: Y_W]};

    localparam [MEAS_W-1:0] WA = W_ADD[MEAS_W-1:0];
    localparam [MEAS_W-1:0] LA = L_ADD[MEAS_W-1:0];

    // x' + W_ADD and y' + L_ADD, zero-extended to MEAS_W (X_W + 1 may equal MEAS_W: no
    // zero-width pad; w <= WIDTH <= 2**X_W, so w + 3 still fits X_W + 1 bits)
    wire [3*MEAS_W-1:0] w_raw, l_raw, w_ext, l_ext;
    genvar f, q;
    generate
        for (q = 0; q < 3; q = q + 1) begin : g_ext
            if (MEAS_W > X_W + 1) begin : g_wpad
                assign w_raw[q*MEAS_W +: MEAS_W] = {{(MEAS_W-X_W-1){1'b0}}, res_w_i[q*(X_W+1) +: X_W+1]};
            end else begin : g_wfit
                assign w_raw[q*MEAS_W +: MEAS_W] = res_w_i[q*(X_W+1) +: X_W+1];
            end
            if (MEAS_W > Y_W + 1) begin : g_lpad
                assign l_raw[q*MEAS_W +: MEAS_W] = {{(MEAS_W-Y_W-1){1'b0}}, res_l_i[q*(Y_W+1) +: Y_W+1]};
            end else begin : g_lfit
                assign l_raw[q*MEAS_W +: MEAS_W] = res_l_i[q*(Y_W+1) +: Y_W+1];
            end
            assign w_ext[q*MEAS_W +: MEAS_W] = w_raw[q*MEAS_W +: MEAS_W] + WA;
            assign l_ext[q*MEAS_W +: MEAS_W] = l_raw[q*MEAS_W +: MEAS_W] + LA;
        end
    endgenerate

    generate
        for (f = 0; f < 2; f = f + 1) begin : g_fol
            wire [MEAS_W-1:0] fx0 = {{(MEAS_W-X_W){1'b0}}, res_xmin_i[(f+1)*X_W +: X_W]};
            wire [MEAS_W-1:0] fx1 = {{(MEAS_W-X_W){1'b0}}, res_xmax_i[(f+1)*X_W +: X_W]};
            wire [MEAS_W-1:0] fy0 = {{(MEAS_W-Y_W){1'b0}}, res_ymin_i[(f+1)*Y_W +: Y_W]};
            wire [MEAS_W-1:0] fy1 = {{(MEAS_W-Y_W){1'b0}}, res_ymax_i[(f+1)*Y_W +: Y_W]};
            // gap between [a0, a1] and [b0, b1]: b0 - a1 - 1 if b0 > a1 + 1, etc., else 0
            wire [MEAS_W-1:0] dy0 = (fy0 > ly1 + 1'b1) ? fy0 - ly1 - 1'b1 :
                                    (ly0 > fy1 + 1'b1) ? ly0 - fy1 - 1'b1 : {MEAS_W{1'b0}};
            wire [MEAS_W-1:0] dx0 = (fx0 > lx1 + 1'b1) ? fx0 - lx1 - 1'b1 :
                                    (lx0 > fx1 + 1'b1) ? lx0 - fx1 - 1'b1 : {MEAS_W{1'b0}};
            wire [MEAS_W-1:0] dy = (dy0 > LA) ? dy0 - LA : {MEAS_W{1'b0}};
            wire [MEAS_W-1:0] dx = (dx0 > WA) ? dx0 - WA : {MEAS_W{1'b0}};
            always @(posedge clk) begin
                if (rst) start_o[f] <= 1'b0;
                else start_o[f] <= res_valid_i & res_ok_i & ok0 &
                                   res_locked_i[f+1] & ~res_lost_i[f+1];
                if (res_valid_i) begin
                    fol_w_o[f*MEAS_W +: MEAS_W]  <= w_ext[(f+1)*MEAS_W +: MEAS_W];
                    fol_l_o[f*MEAS_W +: MEAS_W]  <= l_ext[(f+1)*MEAS_W +: MEAS_W];
                    lead_w_o[f*MEAS_W +: MEAS_W] <= w_ext[0 +: MEAS_W];
                    lead_l_o[f*MEAS_W +: MEAS_W] <= l_ext[0 +: MEAS_W];
                    gap_d_o[f*MEAS_W +: MEAS_W]  <= dy;
                    gap_s_o[f*MEAS_W +: MEAS_W]  <= dx;
                end
            end
        end
    endgenerate
endmodule
`resetall
