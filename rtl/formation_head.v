// formation_head -- one robot's heading from its label's frame-to-frame displacement
// (formation controller, SPEC 9-10, Yu 2011 6.4; models/formation.py Formation._headings).
//
// Purpose
//   Keeps a reference centre (twice the box centre, half pixels) and the robot's heading in
//   SBALA's slope form (nx: dx < 0, ny: dy < 0 in the plane whose y points up the image,
//   m = |slope| x100 clamped to 5..2000). While the robot has not moved, head0 is used.
//
// Equations (every frame the robot is valid; w, l its label width and length in pixels)
//   sx = xmin + xmax, sy = ymin + ymax;  dx = sx - rsx, dy = sy - rsy
//   X = dx l, Y = -dy w              (the displacement in labels, times 2 w l)
//   moved: 100 hyp(|X|, |Y|) >= head_min * 2 w l   (hyp: rtl/sbala_hypot.v)
//   first valid frame: ref <= (sx, sy); else if moved: heading <= (X < 0, Y < 0,
//   ovf ? 2000 : clamp(100 |Y| / |X|)) (rtl/sbala_div.v, QUOT_W 11: models/sbala.py slope_of),
//   ref <= (sx, sy)
//
// Ports
//   clk, rst            clock, synchronous active-high reset (ref_ok, h_ok)
//   go_i                the edge that starts the division (inputs valid: K_DIV1)
//   upd_i               the edge that updates the state (K_MEAS = K_DIV1 + ITER + 1)
//   valid_i             the robot's record is valid this frame (held from go_i to upd_i)
//   xmin_i .. l_i       its record (held from go_i to upd_i)
//   head_min_i          setting, label x100
//   head0_*             setting: the heading before the robot has moved
//   m_o, nx_o, ny_o     the heading in use (measured, or head0)
// Parameters: X_W, Y_W the tracker's column and row widths; BPC quotient bits per clock.
// Latency: go_i on edge g -> state and outputs written by edge g + ceil(11 / BPC) + 1.
// Pipeline (for the clock: the moved test was one 44 ns path): the division starts on edge g
//   from |X|, |Y| (two subtractions and one multiplication deep); the moved test is
//   registered over g (|X|, |Y|), g + 1 (hyp, head_min 2 w l) and g + 2 (the comparison), so
//   it needs ceil(11 / BPC) >= 2; the state update on g + ceil(11 / BPC) + 1 is unchanged.
`resetall
`timescale 1ns/1ps
`default_nettype none
module formation_head #(
    parameter integer X_W = 11,
    parameter integer Y_W = 10,
    parameter integer BPC = 7
) (
    input  wire           clk,
    input  wire           rst,
    input  wire           go_i,
    input  wire           upd_i,
    input  wire           valid_i,
    input  wire [X_W-1:0] xmin_i,
    input  wire [X_W-1:0] xmax_i,
    input  wire [Y_W-1:0] ymin_i,
    input  wire [Y_W-1:0] ymax_i,
    input  wire [X_W:0]   w_i,
    input  wire [Y_W:0]   l_i,
    input  wire [7:0]     head_min_i,
    input  wire [10:0]    head0_m_i,
    input  wire           head0_nx_i,
    input  wire           head0_ny_i,
    output wire [10:0]    m_o,
    output wire           nx_o,
    output wire           ny_o
);
    localparam integer P_W  = X_W + Y_W + 4;       // signed X, Y
    localparam integer C_W  = X_W + Y_W + 12;      // comparison width
    localparam integer ITER = (11 + BPC - 1) / BPC; // the division's clocks
    // the moved test takes three edges after go_i (g, g+1, g+2) and is read on upd_i's edge
    // g + ITER + 1: it needs ITER >= 2 (BPC <= 10)
    generate
        if (ITER < 2) begin : g_bad_bpc
            formation_head_needs_bpc_le_10 u_param_error ();
        end
    endgenerate

    reg              ref_ok_q, h_ok_q;
    reg  [X_W:0]     rsx_q;
    reg  [Y_W:0]     rsy_q;
    reg  [10:0]      m_q;
    reg              nx_q, ny_q;

    // |X| = |dx| l and |Y| = |dy| w, magnitudes straight away (X < 0: dx < 0 and l > 0;
    // Y = -dy w < 0: dy > 0 and w > 0)
    wire [X_W:0]     sx = {1'b0, xmin_i} + {1'b0, xmax_i};
    wire [Y_W:0]     sy = {1'b0, ymin_i} + {1'b0, ymax_i};
    wire [X_W:0]     adx = (sx >= rsx_q) ? sx - rsx_q : rsx_q - sx;
    wire [Y_W:0]     ady = (sy >= rsy_q) ? sy - rsy_q : rsy_q - sy;
    wire             xneg = (sx < rsx_q) && (l_i != {(Y_W+1){1'b0}});
    wire             yneg = (sy > rsy_q) && (w_i != {(X_W+1){1'b0}});
    wire [X_W+Y_W+1:0] axp = adx * l_i;          // < 2**(X_W+Y_W+2)
    wire [X_W+Y_W+1:0] ayp = ady * w_i;
    wire [P_W-2:0]   ax = {1'b0, axp};
    wire [P_W-2:0]   ay = {1'b0, ayp};

    // 100 |Y| / |X|, started on go_i's edge (the numerator's sign bit is 0)
    wire [P_W+5:0]   ay100 = ay * 7'd100;
    /* verilator lint_off UNUSEDSIGNAL */
    wire signed [11:0] q;                        // bit 11: the sign (the numerator is >= 0)
    wire               ovf;
    wire               busy;
    /* verilator lint_on UNUSEDSIGNAL */
    sbala_div #(.NUM_W(P_W + 7), .DEN_W(P_W - 1), .QUOT_W(11), .BPC(BPC)) u_div (
        .clk(clk), .rst(rst), .start_i(go_i), .num_i($signed({1'b0, ay100})), .den_i(ax),
        .q_o(q), .ovf_o(ovf), .busy_o(busy));

    // moved: 100 hyp(|X|, |Y|) >= head_min * 2 w l, pipelined over edges g .. g+2:
    //   g: |X|, |Y|, the signs;  g+1: hyp, the right-hand side;  g+2: the comparison
    reg              go1_q, go2_q;
    reg  [P_W-2:0]   ax_q, ay_q;
    reg  [P_W-1:0]   h_q;
    reg  [C_W-1:0]   rhs_q;
    reg              moved_q, xneg_q, yneg_q;
    wire [P_W-1:0]   h;
    sbala_hypot #(.IN_W(P_W - 1)) u_h (.x_i(ax_q), .y_i(ay_q), .h_o(h));
    wire [C_W-1:0]   lhs = {{(C_W-P_W){1'b0}}, h_q} * 7'd100;
    wire [C_W-1:0]   rhs = {{(C_W-8){1'b0}}, head_min_i} * {{(C_W-X_W-1){1'b0}}, w_i}
                           * {{(C_W-Y_W-1){1'b0}}, l_i} << 1;
    always @(posedge clk) begin
        if (rst) begin
            go1_q <= 1'b0;
            go2_q <= 1'b0;
        end else begin
            go1_q <= go_i;
            go2_q <= go1_q;
        end
    end
    always @(posedge clk) begin
        if (go_i) begin
            ax_q   <= ax;
            ay_q   <= ay;
            xneg_q <= xneg;
            yneg_q <= yneg;
        end
        if (go1_q) begin
            h_q   <= h;
            rhs_q <= rhs;
        end
        if (go2_q) moved_q <= lhs >= rhs_q;
    end

    wire [10:0] qm = q[10:0];
    wire [10:0] m_new = ovf ? 11'd2000 : (qm < 11'd5) ? 11'd5 : (qm > 11'd2000) ? 11'd2000 : qm;

    always @(posedge clk) begin
        if (rst) begin
            ref_ok_q <= 1'b0;
            h_ok_q   <= 1'b0;
            rsx_q    <= {(X_W+1){1'b0}};
            rsy_q    <= {(Y_W+1){1'b0}};
            m_q      <= 11'd2000;
            nx_q     <= 1'b0;
            ny_q     <= 1'b0;
        end else if (upd_i && valid_i) begin
            if (!ref_ok_q) begin
                ref_ok_q <= 1'b1;
                rsx_q    <= sx;
                rsy_q    <= sy;
            end else if (moved_q) begin
                h_ok_q <= 1'b1;
                m_q    <= m_new;
                nx_q   <= xneg_q;
                ny_q   <= yneg_q;
                rsx_q  <= sx;
                rsy_q  <= sy;
            end
        end
    end

    assign m_o  = h_ok_q ? m_q  : head0_m_i;
    assign nx_o = h_ok_q ? nx_q : head0_nx_i;
    assign ny_o = h_ok_q ? ny_q : head0_ny_i;
endmodule
`resetall
