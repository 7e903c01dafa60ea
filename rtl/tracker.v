// tracker -- docking, tracking window and label measurements of three robots (algorithms §5,
// Yu 2011 4.5, 4.8), one pixel per clock.
//
// Purpose
//   Takes the noise filter's marks {green, blue} and, per frame and per robot r = 0, 1, 2,
//   measures the blue marks inside the robot's search region: the docking rectangle r while
//   the robot is not locked, its window of interest once it is. Robot 0 is the leader, 1 and 2
//   the followers (rtl/ppir_meas.v). The marks pass through one clock later (m_*), with the
//   tracker's own column / row counters as m_x / m_y, for the overlay.
//
// Equations (per robot, over the blue marks (x, y) inside the region, inclusive bounds)
//   count  = number of marks;  xmin, xmax, ymin, ymax their extremes (all 0 when count = 0)
//   cx = (xmin + xmax) >> 1,  cy = (ymin + ymax) >> 1          (floor)
//   w  = xmax - xmin + 1,     l  = ymax - ymin + 1             (x', y'; 0 when count = 0)
//   not locked:  count > lock_thr_i  -> locked, the window centred on (cx, cy)
//   locked:      count < lost_min_i  -> lost: the window kept where it was
//                otherwise           -> not lost, the window re-centred on (cx, cy)
//   window (for the next frame): half sides
//       hx = max(win_min_i, (((w + EDGE_W) * win_k_i) >> 4) + 1),
//       hy = max(win_min_i, (((l + EDGE_L) * win_k_i) >> 4) + 1)
//   with the label edges the chain loses given back (the noise filter's three-row AND takes
//   a row off each end: EDGE_L = 2; the colour discrimination about half a column off each
//   side: EDGE_W = 1; rtl/ppir_meas.v gives the PPIR the same), so the window is the label
//   size the rule intends; the records' w, l are the boxes as measured.
//       x0 = max(0, cx - hx), x1 = min(WIDTH-1, cx + hx), y0 = max(0, cy - hy), y1 = min(HEIGHT-1, cy + hy)
//   win_k_i is the half side in 1/16 label: > 16 * (extra + 1/2), extra = (label speed / label
//   length) * (2 / frame rate) (Yu 2011 4.10, 4.11); models/tracker.py win_k() computes it.
//   A locked robot stays locked (lost or not) until rst.
//
// Frames and malformed input (the tracker counts columns and rows itself from s_sof / s_eol)
//   A frame opens at s_sof, or at any sample while no frame is open (an orphan: the frame is
//   malformed). It closes at the end of its row HEIGHT-1 (normal close), or when an s_sof
//   arrives while it is open (abort: the frame was short). A line ends at s_eol or at column
//   WIDTH-1, whichever comes first. A frame is malformed (res_ok_o = 0) if it was aborted, was
//   opened by an orphan, or had a line end not at column WIDTH-1 (an s_eol early, or none at
//   WIDTH-1). A malformed frame's record is emitted with res_ok_o = 0 and changes nothing:
//   locks, lost flags and windows stay as the last good frame left them. A frame longer than
//   HEIGHT lines is a good frame of HEIGHT lines followed by orphans (a malformed frame,
//   flagged at its own close). err_o (sticky until rst) rises with any malformed sample.
//   rst (synchronous) clears every lock, window and open frame: the next frame starts as after
//   power-up.
//
// Ports
//   s_valid, s_sof, s_eol, s_data {green, blue}     the noise filter's stream
//   m_valid, m_sof, m_eol, m_x, m_y, m_data         the same stream, 1 clock later
//   settings (registers of rtl/regmap.v in the chip): taken on the sample that opens a frame
//   (s_valid and s_sof, or an orphan) and held for that frame, its end-of-frame decisions
//   and next window included, so a change in mid-frame applies from the next frame:
//     dock_x0_i, dock_x1_i  [3*X_W-1:0]  docking rectangle r columns at [r*X_W +: X_W]
//     dock_y0_i, dock_y1_i  [3*Y_W-1:0]  its rows (inclusive bounds)
//     lock_thr_i, lost_min_i [THR_W-1:0] lock when count > lock_thr; lost when count < lost_min
//     win_k_i   [7:0]                    window half side in 1/16 label
//     win_min_i [7:0]                    smallest half side (pixels)
//   results (held until the next frame's; res_valid_o one clock):
//     res_valid_o, res_ok_o              a frame closed; it was well formed
//     res_locked_o[r], res_lost_o[r]     state after this frame
//     res_count_o, res_xmin_o, res_xmax_o, res_ymin_o, res_ymax_o, res_cx_o, res_cy_o,
//     res_w_o [3*(X_W+1)], res_l_o [3*(Y_W+1)]     per robot, packed as the docking rectangles
//     res_rx0_o, res_rx1_o, res_ry0_o, res_ry1_o   the region searched in this frame (an
//          aborted frame: a robot not locked shows the docking rectangle of the frame the
//          aborting s_sof opens, the region being snapshot one clock after it)
//   locked_o[r], region_x0_o, region_x1_o, region_y0_o, region_y1_o   the state now: the
//          region robot r searches in the current frame (docking rectangle or window),
//          packed as the docking rectangles; changes on edge c+3 after a good frame (overlay)
//   err_o  sticky: a malformed sample (see above)
//
// Parameters
//   WIDTH, HEIGHT   frame size in pixels (the defaults of the settings: models/tracker.py)
//   X_W, Y_W        column / row widths (derived);  CNT_W = clog2(WIDTH*HEIGHT+1) (derived)
//   THR_W           bits of the lock / lost thresholds (the register field, 16)
//
// Pipeline (clock c: the rising edge that takes the frame's closing sample, or the s_sof
// that aborts it)
//   c     A: column / row, frame open / close, malformed checks registered
//   c+1   B: the sample counted into the three regions; the frame's sums snapshot
//   c+2   E: results written, res_valid_o = 1 (a monitor records them on clock c+3)
//   c+3   W: locks, lost flags and windows written for the next frame
//   A frame's first sample must come at least 3 clocks after the previous frame's closing
//   sample (the noise filter upstream leaves a whole line). RESULT_LATENCY = 2.
// Reset: synchronous, active high: state, windows and valids; the accumulators are datapath.
`default_nettype none
module tracker #(
    parameter integer WIDTH  = 1280,   // pixels per line
    parameter integer HEIGHT = 1024,   // lines per frame
    parameter integer X_W    = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,   // column width
    parameter integer Y_W    = (HEIGHT > 1) ? $clog2(HEIGHT) : 1,   // row width
    parameter integer CNT_W  = $clog2(WIDTH * HEIGHT + 1),         // mark count width
    parameter integer THR_W  = 16,                                 // threshold width
    parameter integer EDGE_W = 1,      // columns given back to w in the window rule (0..3)
    parameter integer EDGE_L = 2       // rows given back to l in the window rule (0..3)
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire                 s_valid,
    input  wire                 s_sof,
    input  wire                 s_eol,
    input  wire [1:0]           s_data,
    output reg                  m_valid,
    output reg                  m_sof,
    output reg                  m_eol,
    output reg  [X_W-1:0]       m_x,
    output reg  [Y_W-1:0]       m_y,
    output reg  [1:0]           m_data,
    // settings
    input  wire [3*X_W-1:0]     dock_x0_i,
    input  wire [3*X_W-1:0]     dock_x1_i,
    input  wire [3*Y_W-1:0]     dock_y0_i,
    input  wire [3*Y_W-1:0]     dock_y1_i,
    input  wire [THR_W-1:0]     lock_thr_i,
    input  wire [THR_W-1:0]     lost_min_i,
    input  wire [7:0]           win_k_i,
    input  wire [7:0]           win_min_i,
    // results
    output reg                  res_valid_o,
    output reg                  res_ok_o,
    output reg  [2:0]           res_locked_o,
    output reg  [2:0]           res_lost_o,
    output reg  [3*CNT_W-1:0]   res_count_o,
    output reg  [3*X_W-1:0]     res_xmin_o,
    output reg  [3*X_W-1:0]     res_xmax_o,
    output reg  [3*Y_W-1:0]     res_ymin_o,
    output reg  [3*Y_W-1:0]     res_ymax_o,
    output reg  [3*X_W-1:0]     res_cx_o,
    output reg  [3*Y_W-1:0]     res_cy_o,
    output reg  [3*(X_W+1)-1:0] res_w_o,
    output reg  [3*(Y_W+1)-1:0] res_l_o,
    output reg  [3*X_W-1:0]     res_rx0_o,
    output reg  [3*X_W-1:0]     res_rx1_o,
    output reg  [3*Y_W-1:0]     res_ry0_o,
    output reg  [3*Y_W-1:0]     res_ry1_o,
    // the regions being searched now (for the overlay: docking rectangle or window)
    output wire [2:0]           locked_o,
    output wire [3*X_W-1:0]     region_x0_o,
    output wire [3*X_W-1:0]     region_x1_o,
    output wire [3*Y_W-1:0]     region_y0_o,
    output wire [3*Y_W-1:0]     region_y1_o,
    output reg                  err_o
);
    localparam integer   XL     = WIDTH - 1;
    localparam integer   YL     = HEIGHT - 1;
    localparam [X_W-1:0] X_LAST = XL[X_W-1:0];
    localparam [Y_W-1:0] Y_LAST = YL[Y_W-1:0];
    localparam integer   AW     = 24;            // window arithmetic (signed, wide enough)
    localparam [AW-1:0]  EW     = EDGE_W[AW-1:0];
    localparam [AW-1:0]  EL     = EDGE_L[AW-1:0];
    localparam integer   TW     = 40;            // count vs threshold compare

    generate
        if (WIDTH < 2 || HEIGHT < 2 || X_W > 16 || Y_W > 16 || THR_W > 32) begin : g_bad_size
            tracker_frame_size_out_of_range u_bad ();
        end
    endgenerate

    // ---------------------------------------------------------------- A: counters, checks
    reg           open_q, bad_q;
    reg [X_W-1:0] x_q;
    reg [Y_W-1:0] y_q;
    wire           first    = s_sof | ~open_q;            // this sample opens a frame
    wire [X_W-1:0] px       = first ? {X_W{1'b0}} : x_q;
    wire [Y_W-1:0] py       = first ? {Y_W{1'b0}} : y_q;
    wire           at_end_x = (px == X_LAST);
    wire           line_end = s_eol | at_end_x;
    wire           err_s    = (s_eol != at_end_x) | (~s_sof & ~open_q);
    wire           close    = line_end & (py == Y_LAST);
    wire           abort    = s_sof & open_q;
    wire           bad_now  = (first ? 1'b0 : bad_q) | err_s;

    reg           a_valid, a_first, a_blue, a_close, a_abort, a_ok;
    reg [X_W-1:0] a_x;
    reg [Y_W-1:0] a_y;
    always @(posedge clk) begin
        if (rst) begin
            open_q  <= 1'b0;
            bad_q   <= 1'b0;
            x_q     <= {X_W{1'b0}};
            y_q     <= {Y_W{1'b0}};
            a_valid <= 1'b0;
            a_close <= 1'b0;
            a_abort <= 1'b0;
            err_o   <= 1'b0;
            m_valid <= 1'b0;
        end else begin
            a_valid <= s_valid;
            a_close <= s_valid & close;
            a_abort <= s_valid & abort;
            m_valid <= s_valid;
            if (s_valid) begin
                open_q <= ~close;
                bad_q  <= bad_now;
                x_q    <= line_end ? {X_W{1'b0}} : px + 1'b1;
                y_q    <= line_end ? py + 1'b1 : py;
                err_o  <= err_o | err_s | abort;
            end
        end
        a_first <= first;
        a_blue  <= s_data[0];
        a_ok    <= ~bad_now;
        a_x     <= px;
        a_y     <= py;
        m_sof   <= s_sof;
        m_eol   <= s_eol;
        m_x     <= px;
        m_y     <= py;
        m_data  <= s_data;
    end

    // ---------------------------------------------------------------- settings of the frame
    // taken by the sample that opens a frame, held until the next one opens
    reg [3*X_W-1:0] dock_x0_q, dock_x1_q;
    reg [3*Y_W-1:0] dock_y0_q, dock_y1_q;
    reg [THR_W-1:0] lock_thr_q, lost_min_q;
    reg [7:0]       win_k_q, win_min_q;
    always @(posedge clk) begin
        if (s_valid & first) begin
            dock_x0_q  <= dock_x0_i;
            dock_x1_q  <= dock_x1_i;
            dock_y0_q  <= dock_y0_i;
            dock_y1_q  <= dock_y1_i;
            lock_thr_q <= lock_thr_i;
            lost_min_q <= lost_min_i;
            win_k_q    <= win_k_i;
            win_min_q  <= win_min_i;
        end
    end

    // ---------------------------------------------------------------- per robot: B, E, W
    reg            b_valid, b_ok;        // B: a frame's sums in snap_*
    reg            e_valid;              // E: results written (= res_valid_o)
    reg  [2:0]     e_upd;                // E: re-centre robot r's window at W
    always @(posedge clk) begin
        if (rst) begin
            b_valid     <= 1'b0;
            e_valid     <= 1'b0;
            res_valid_o <= 1'b0;
        end else begin
            b_valid     <= a_close | a_abort;
            e_valid     <= b_valid;
            res_valid_o <= b_valid;
        end
        b_ok <= a_close & a_ok;           // an aborted frame is malformed
        if (b_valid) res_ok_o <= b_ok;
    end

    genvar r;
    generate
        for (r = 0; r < 3; r = r + 1) begin : g_robot
            reg              locked_q, lost_q;
            reg  [X_W-1:0]   wx0_q, wx1_q;
            reg  [Y_W-1:0]   wy0_q, wy1_q;
            // the region searched: the docking rectangle until locked, then the window
            wire [X_W-1:0]   rx0 = locked_q ? wx0_q : dock_x0_q[r*X_W +: X_W];
            wire [X_W-1:0]   rx1 = locked_q ? wx1_q : dock_x1_q[r*X_W +: X_W];
            wire [Y_W-1:0]   ry0 = locked_q ? wy0_q : dock_y0_q[r*Y_W +: Y_W];
            wire [Y_W-1:0]   ry1 = locked_q ? wy1_q : dock_y1_q[r*Y_W +: Y_W];
            assign locked_o[r] = locked_q;
            assign region_x0_o[r*X_W +: X_W] = rx0;
            assign region_x1_o[r*X_W +: X_W] = rx1;
            assign region_y0_o[r*Y_W +: Y_W] = ry0;
            assign region_y1_o[r*Y_W +: Y_W] = ry1;
            wire             hit = a_valid & a_blue & (a_x >= rx0) & (a_x <= rx1) &
                                   (a_y >= ry0) & (a_y <= ry1);
            // B: accumulate (a frame's first sample restarts the sums)
            reg  [CNT_W-1:0] cnt_q;
            reg  [X_W-1:0]   xmin_q, xmax_q;
            reg  [Y_W-1:0]   ymin_q, ymax_q;
            wire [CNT_W-1:0] cnt_o  = a_first ? {CNT_W{1'b0}} : cnt_q;
            wire [X_W-1:0]   xmin_o = a_first ? {X_W{1'b1}} : xmin_q;
            wire [X_W-1:0]   xmax_o = a_first ? {X_W{1'b0}} : xmax_q;
            wire [Y_W-1:0]   ymin_o = a_first ? {Y_W{1'b1}} : ymin_q;
            wire [Y_W-1:0]   ymax_o = a_first ? {Y_W{1'b0}} : ymax_q;
            wire [CNT_W-1:0] cnt_d  = cnt_o + {{(CNT_W-1){1'b0}}, hit};
            wire [X_W-1:0]   xmin_d = (hit && a_x < xmin_o) ? a_x : xmin_o;
            wire [X_W-1:0]   xmax_d = (hit && a_x > xmax_o) ? a_x : xmax_o;
            wire [Y_W-1:0]   ymin_d = (hit && a_y < ymin_o) ? a_y : ymin_o;
            wire [Y_W-1:0]   ymax_d = (hit && a_y > ymax_o) ? a_y : ymax_o;
            reg  [CNT_W-1:0] sc_q;
            reg  [X_W-1:0]   sx0_q, sx1_q, sr_x0, sr_x1;
            reg  [Y_W-1:0]   sy0_q, sy1_q, sr_y0, sr_y1;
            always @(posedge clk) begin
                if (a_valid) begin
                    cnt_q  <= cnt_d;
                    xmin_q <= xmin_d;
                    xmax_q <= xmax_d;
                    ymin_q <= ymin_d;
                    ymax_q <= ymax_d;
                end
                if (a_close | a_abort) begin        // the closing frame's sums
                    sc_q  <= a_abort ? cnt_q  : cnt_d;
                    sx0_q <= a_abort ? xmin_q : xmin_d;
                    sx1_q <= a_abort ? xmax_q : xmax_d;
                    sy0_q <= a_abort ? ymin_q : ymin_d;
                    sy1_q <= a_abort ? ymax_q : ymax_d;
                    sr_x0 <= rx0;
                    sr_x1 <= rx1;
                    sr_y0 <= ry0;
                    sr_y1 <= ry1;
                end
            end
            // E: results and decisions
            wire             none  = (sc_q == {CNT_W{1'b0}});
            wire [X_W-1:0]   bx0   = none ? {X_W{1'b0}} : sx0_q;
            wire [X_W-1:0]   bx1   = none ? {X_W{1'b0}} : sx1_q;
            wire [Y_W-1:0]   by0   = none ? {Y_W{1'b0}} : sy0_q;
            wire [Y_W-1:0]   by1   = none ? {Y_W{1'b0}} : sy1_q;
            /* verilator lint_off UNUSEDSIGNAL */  // bit 0 dropped: the centre is the floor
            wire [X_W:0]     xsum  = {1'b0, bx0} + {1'b0, bx1};
            wire [Y_W:0]     ysum  = {1'b0, by0} + {1'b0, by1};
            /* verilator lint_on UNUSEDSIGNAL */
            wire [X_W:0]     bw    = none ? {(X_W+1){1'b0}} : {1'b0, bx1} - {1'b0, bx0} + 1'b1;
            wire [Y_W:0]     bl    = none ? {(Y_W+1){1'b0}} : {1'b0, by1} - {1'b0, by0} + 1'b1;
            wire [TW-1:0]    sc_t  = {{(TW-CNT_W){1'b0}}, sc_q};
            wire [TW-1:0]    lock_t = {{(TW-THR_W){1'b0}}, lock_thr_q};
            wire [TW-1:0]    lost_t = {{(TW-THR_W){1'b0}}, lost_min_q};
            wire             lock_now = ~locked_q & (sc_t > lock_t);
            wire             lost_now = locked_q & (sc_t < lost_t);
            always @(posedge clk) begin
                if (rst) begin
                    e_upd[r] <= 1'b0;
                end else if (b_valid) begin
                    e_upd[r] <= b_ok & (lock_now | (locked_q & ~lost_now));
                end
                if (b_valid) begin
                    res_locked_o[r] <= b_ok ? (locked_q | lock_now) : locked_q;
                    res_lost_o[r]   <= b_ok ? lost_now : lost_q;
                    res_count_o[r*CNT_W +: CNT_W] <= sc_q;
                    res_xmin_o[r*X_W +: X_W] <= bx0;
                    res_xmax_o[r*X_W +: X_W] <= bx1;
                    res_ymin_o[r*Y_W +: Y_W] <= by0;
                    res_ymax_o[r*Y_W +: Y_W] <= by1;
                    res_cx_o[r*X_W +: X_W]   <= xsum[X_W:1];
                    res_cy_o[r*Y_W +: Y_W]   <= ysum[Y_W:1];
                    res_w_o[r*(X_W+1) +: X_W+1] <= bw;
                    res_l_o[r*(Y_W+1) +: Y_W+1] <= bl;
                    res_rx0_o[r*X_W +: X_W]  <= sr_x0;
                    res_rx1_o[r*X_W +: X_W]  <= sr_x1;
                    res_ry0_o[r*Y_W +: Y_W]  <= sr_y0;
                    res_ry1_o[r*Y_W +: Y_W]  <= sr_y1;
                end
            end
            // W: the window for the next frame, from the results just written
            wire [AW-1:0] ew  = {{(AW-X_W-1){1'b0}}, res_w_o[r*(X_W+1) +: X_W+1]} + EW;
            wire [AW-1:0] el  = {{(AW-Y_W-1){1'b0}}, res_l_o[r*(Y_W+1) +: Y_W+1]} + EL;
            wire [AW-1:0] k   = {{(AW-8){1'b0}}, win_k_q};
            wire [AW-1:0] hmn = {{(AW-8){1'b0}}, win_min_q};
            /* verilator lint_off UNUSEDSIGNAL */  // >> 4 and the clamped bounds' high bits
            wire [AW-1:0] wk  = ew * k;
            wire [AW-1:0] lk  = el * k;
            wire [AW-1:0] hx0 = {4'd0, wk[AW-1:4]} + 1'b1;
            wire [AW-1:0] hy0 = {4'd0, lk[AW-1:4]} + 1'b1;
            wire [AW-1:0] hx  = (hx0 < hmn) ? hmn : hx0;
            wire [AW-1:0] hy  = (hy0 < hmn) ? hmn : hy0;
            wire [AW-1:0] ecx = {{(AW-X_W){1'b0}}, res_cx_o[r*X_W +: X_W]};
            wire [AW-1:0] ecy = {{(AW-Y_W){1'b0}}, res_cy_o[r*Y_W +: Y_W]};
            wire [AW-1:0] xl  = (hx > ecx) ? {AW{1'b0}} : ecx - hx;
            wire [AW-1:0] yl  = (hy > ecy) ? {AW{1'b0}} : ecy - hy;
            wire [AW-1:0] xh  = ecx + hx;
            wire [AW-1:0] yh  = ecy + hy;
            wire [AW-1:0] xlast = {{(AW-X_W){1'b0}}, X_LAST};
            wire [AW-1:0] ylast = {{(AW-Y_W){1'b0}}, Y_LAST};
            wire [AW-1:0] xr  = (xh > xlast) ? xlast : xh;
            wire [AW-1:0] yr  = (yh > ylast) ? ylast : yh;
            /* verilator lint_on UNUSEDSIGNAL */
            always @(posedge clk) begin
                if (rst) begin
                    locked_q <= 1'b0;
                    lost_q   <= 1'b0;
                    wx0_q    <= {X_W{1'b0}};
                    wx1_q    <= {X_W{1'b0}};
                    wy0_q    <= {Y_W{1'b0}};
                    wy1_q    <= {Y_W{1'b0}};
                end else if (e_valid) begin
                    locked_q <= res_locked_o[r];
                    lost_q   <= res_lost_o[r];
                    if (e_upd[r]) begin
                        wx0_q <= xl[X_W-1:0];
                        wx1_q <= xr[X_W-1:0];
                        wy0_q <= yl[Y_W-1:0];
                        wy1_q <= yr[Y_W-1:0];
                    end
                end
            end
        end
    endgenerate
endmodule
`resetall
