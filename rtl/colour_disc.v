// colour_disc -- green and blue marks by Yu's adaptive multi-threshold, one pixel per clock.
//
// docs/algorithms.md §3 (Yu 2011 section 4.3, eqs. 4.2-4.4): our reading, its [choice] marks;
// golden model models/colour_disc.py. Two copies of one test, green (X = G, other colour
// O = B) and blue (X = B, O = G), each with its own running boundary t, on the demosaicker's
// s_data = {R, G, B}:
//
//     n    = X[COLOUR_W-1 -: 2]                band: the two MSBs of X          [choice]
//     C    = max(R, O)  (R alone with green_skip_b_i / blue_skip_g_i = 1: O known low)
//     L    = C + g[n]                          COLOUR_W + 1 bits, no overflow
//     t_in = 0 at column 0 of every line, and always with mode_i = 0 (single threshold)
//     strong: X >= L          -> mark 1, t <= t*[n]               boundary re-armed
//     weak:   X + t_in > L    -> mark 1, t <= X + t_in - L        consumed by the deficit
//     else                    -> mark 0, t <= 0                   region dropped
//
//   [choice] the weak test compares with the same C as the strong one (eq. 4.2 compares G
//   with R and B; eqs. 4.3-4.4 are written for R, the case where blue is known to be low);
//   comparing with R only would mark any pixel with G > R + g[n] once t = 0, blue ones
//   included. [choice] the strong test is X >= L, where eq. 4.3 has X > L: they differ
//   only at X = L. A weak pixel leaves 0 < t < t_in, so t needs COLOUR_W bits.
//
//     s_data --> R, G, B --> band mux g[n], t*[n] --> C + g[n], X + t_in, compares
//                                    ^                          |
//                                    +------ t_q (per colour) <-+--> m_data {green, blue}
//
// Ports: the ubibot stream in (s_valid / s_sof / s_eol / s_data = {R, G, B}, 3 x COLOUR_W
// bits) and out (m_valid / m_sof / m_eol / m_x / m_y / m_data = {green, blue}: green in bit 1,
// blue in bit 0, the noise filter's order). err_o (sticky until rst): the input checks of
// stream_window, written out here (this core has no window): a line end (s_eol) not at
// column WIDTH-1 or a sample at WIDTH-1 without s_eol, a sample outside a frame, a new s_sof
// inside a frame. Samples outside a frame are dropped; the core resynchronises at s_sof.
// Columns and rows are counted from s_sof as the window counts them (m_x, m_y).
//
// Settings ports (runtime: driven by rtl/regmap.v, docs/registers.md, or tied to constants by
// a bench top; they must hold still during a frame of this core, which the regmap's active bank
// does: it changes only when a frame enters the chain, after this core's previous frame ended)
//   mode_i           0 single threshold (t always 0), 1 adaptive boundary
//   green_tol_i      g[n] of the green test, 4 x COLOUR_W bits, band n at [n*COLOUR_W +: COLOUR_W]
//   green_tstar_i    t*[n] of the green test, packed likewise
//   green_skip_b_i   1: the green test compares G with R only (the blue check disabled)
//   blue_tol_i, blue_tstar_i, blue_skip_g_i   the same for the blue test (1: B compared with R)
// Their defaults are models/regmap.py's (models/colour_disc.py DEFAULTS reads them).
//
// Parameters
//   WIDTH, HEIGHT    frame size in pixels
//   COLOUR_W         bits per colour (12)
//   X_W, Y_W         m_x / m_y widths (derived)
//
// Latency: 1. The pixel taken on clock c (s_valid high at that edge) sets m_* at that edge;
// the next core takes its mark on clock c + 1 (Yu 2011 Fig. 4.6: tGreen latched one pixel after
// the column that is green). Checked from the dump by tests/test_claims.py.
`default_nettype none
module colour_disc #(
    parameter integer              WIDTH        = 1280,  // pixels per line
    parameter integer              HEIGHT       = 1024,  // lines per frame
    parameter integer              COLOUR_W     = 12,    // bits per colour
    parameter integer              X_W = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter
    parameter integer              Y_W = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter
) (
    input  wire                  clk,
    input  wire                  rst,
    input  wire                  s_valid,
    input  wire                  s_sof,
    input  wire                  s_eol,
    input  wire [3*COLOUR_W-1:0] s_data,
    input  wire                  mode_i,
    input  wire [4*COLOUR_W-1:0] green_tol_i,
    input  wire [4*COLOUR_W-1:0] green_tstar_i,
    input  wire                  green_skip_b_i,
    input  wire [4*COLOUR_W-1:0] blue_tol_i,
    input  wire [4*COLOUR_W-1:0] blue_tstar_i,
    input  wire                  blue_skip_g_i,
    output reg                   m_valid,
    output reg                   m_sof,
    output reg                   m_eol,
    output reg  [X_W-1:0]        m_x,
    output reg  [Y_W-1:0]        m_y,
    output reg  [1:0]            m_data,
    output wire                  err_o
);
    localparam integer CW = COLOUR_W;
    localparam integer   XL     = WIDTH - 1;
    localparam integer   YL     = HEIGHT - 1;
    localparam [X_W-1:0] X_LAST = XL[X_W-1:0];
    localparam [Y_W-1:0] Y_LAST = YL[Y_W-1:0];

    generate
        if (COLOUR_W < 2) begin : g_bad_width
            colour_disc_colour_w_must_be_at_least_2 u_width_error ();
        end
    endgenerate

    // ---------------------------------------------------------------- input bookkeeping
    // As rtl/stream_window.v counts: position of the next sample, in a frame or not.
    reg  [X_W-1:0] in_x_q;
    reg  [Y_W-1:0] in_y_q;
    reg            in_frame_q;
    reg            err_q;
    wire           take    = s_valid & (s_sof | in_frame_q);
    wire [X_W-1:0] pos_x   = s_sof ? {X_W{1'b0}} : in_x_q;
    wire [Y_W-1:0] pos_y   = s_sof ? {Y_W{1'b0}} : in_y_q;
    wire           x_last  = (pos_x == X_LAST);
    wire           last_in = x_last && (pos_y == Y_LAST);
    wire           bol     = (pos_x == {X_W{1'b0}});      // first pixel of a line: t_in = 0

    always @(posedge clk) begin
        if (s_valid) begin
            if (!(s_sof | in_frame_q)) err_q <= 1'b1;        // sample outside a frame
            if (s_sof && in_frame_q) err_q <= 1'b1;          // frame cut short
            if (take && (s_eol != x_last)) err_q <= 1'b1;    // wrong line length
        end
        if (take) begin
            in_frame_q <= ~last_in;
            if (x_last) begin
                in_x_q <= {X_W{1'b0}};
                in_y_q <= pos_y + 1'b1;
            end else begin
                in_x_q <= pos_x + 1'b1;
                in_y_q <= pos_y;
            end
        end
        if (rst) begin
            in_x_q     <= {X_W{1'b0}};
            in_y_q     <= {Y_W{1'b0}};
            in_frame_q <= 1'b0;
            err_q      <= 1'b0;
        end
    end
    assign err_o = err_q;

    // ---------------------------------------------------------------- the two tests
    wire [CW-1:0] r = s_data[3*CW-1 -: CW];
    wire [CW-1:0] g = s_data[2*CW-1 -: CW];
    wire [CW-1:0] b = s_data[CW-1:0];
    wire [1:0]    mark;

    genvar c;
    generate
        for (c = 0; c < 2; c = c + 1) begin : g_test     // 0: green (m_data[1]), 1: blue
            wire [4*CW-1:0] tol_v   = (c == 0) ? green_tol_i : blue_tol_i;
            wire [4*CW-1:0] tstar_v = (c == 0) ? green_tstar_i : blue_tstar_i;
            wire            skip    = (c == 0) ? green_skip_b_i : blue_skip_g_i;
            wire [CW-1:0] x = (c == 0) ? g : b;           // the colour tested
            wire [CW-1:0] o = (c == 0) ? b : g;           // the other one besides red
            wire [1:0]    n = x[CW-1 -: 2];               // band
            reg  [CW-1:0] tol, tstar;
            always @(*) begin
                case (n)
                    2'd0:    begin tol = tol_v[0*CW +: CW]; tstar = tstar_v[0*CW +: CW]; end
                    2'd1:    begin tol = tol_v[1*CW +: CW]; tstar = tstar_v[1*CW +: CW]; end
                    2'd2:    begin tol = tol_v[2*CW +: CW]; tstar = tstar_v[2*CW +: CW]; end
                    default: begin tol = tol_v[3*CW +: CW]; tstar = tstar_v[3*CW +: CW]; end
                endcase
            end
            wire [CW-1:0] comp      = (skip || r >= o) ? r : o;
            wire [CW:0]   lim       = {1'b0, comp} + {1'b0, tol};
            reg  [CW-1:0] t_q;                            // the running boundary
            wire [CW-1:0] t_in      = (!mode_i || bol) ? {CW{1'b0}} : t_q;
            wire [CW:0]   xt        = {1'b0, x} + {1'b0, t_in};
            wire          is_strong = ({1'b0, x} >= lim);
            wire          is_weak   = (xt > lim);
            wire [CW-1:0] t_left    = xt[CW-1:0] - lim[CW-1:0];   // t_in - deficit if weak
            assign mark[1 - c] = is_strong | is_weak;
            always @(posedge clk) begin
                if (take) begin
                    if (!mode_i)        t_q <= {CW{1'b0}};
                    else if (is_strong) t_q <= tstar;
                    else if (is_weak)   t_q <= t_left;
                    else                t_q <= {CW{1'b0}};
                end
                if (rst) t_q <= {CW{1'b0}};
            end
        end
    endgenerate

    // ---------------------------------------------------------------- output registers
    always @(posedge clk) begin
        m_valid <= take;
        m_sof   <= take & s_sof;
        m_eol   <= take & x_last;
        if (take) begin
            m_x    <= pos_x;
            m_y    <= pos_y;
            m_data <= mark;
        end
        if (rst) begin
            m_valid <= 1'b0;
            m_sof   <= 1'b0;
            m_eol   <= 1'b0;
        end
    end
endmodule
`resetall
