// overlay -- the monitor picture: demosaicked RGB with the marks painted saturated and six
// rectangles outlined (three docking areas, three tracking windows), one pixel per clock.
//
// docs/algorithms.md §6 (Yu 2011 3.1, 4.5, 4.7); golden model models/overlay.py. For the pixel
// at column x, row y (counted from s_sof) with colour {R, G, B} and marks {motion, green, blue}:
//
//     on(k)   = en[3+k] & x0k <= x <= x1k & y0k <= y <= y1k
//               & (x == x0k | x == x1k | y == y0k | y == y1k)        rectangle k's outline
//     out     = white  (F, F, F)  if on(3) | on(4) | on(5)           tracking windows
//               yellow (F, F, 0)  else if on(0) | on(1) | on(2)      docking areas   [choice]
//               white             else if motion & en[2]             OPC motion marks
//               blue   (0, 0, F)  else if blue & en[1]
//               green  (0, F, 0)  else if green & en[0]
//               {R, G, B}         otherwise                     (F = 2**COLOUR_W - 1)
//
//   A rectangle is drawn as cv2.rectangle(img, (x0, y0), (x1, y1), colour, thickness=1) draws
//   it when x0 <= x1 and y0 <= y1 (one-pixel lines on the inclusive corners, clipped to the
//   frame); with x0 > x1 or y0 > y1 nothing is drawn [choice] (cv2 would swap the corners).
//
//     s_data, s_mark --> paint mux --> m_r, m_g, m_b (registered)
//     x, y counters  --> 6 x (4 compares) --> on(k)
//     en_i, rect_i   --(sampled at s_sof)--> en_q, rect_q
//
// Ports: the ubibot stream in (s_valid / s_sof / s_eol / s_data = {R, G, B}, 3 x COLOUR_W bits)
// plus s_mark = {motion, green, blue} on the same beat (the marks of that pixel); out m_valid /
// m_sof / m_eol / m_x / m_y / m_r / m_g / m_b. err_o (sticky until rst): a line end not at
// column WIDTH-1 or a sample at WIDTH-1 without s_eol, a sample outside a frame, a new s_sof
// inside a frame (colour_disc's input checks); samples outside a frame are dropped.
// Settings ports, sampled on the frame's first pixel (s_valid & s_sof: that pixel already
// uses the new values) and held for the whole frame, so a change in mid-frame shows from the
// next frame (the tracker moves its windows at the end of a frame, the register map its
// docking areas at the start of one):
//   en_i   [8:0]  bit 0 green marks, 1 blue marks, 2 motion marks, 3..5 docking areas 0..2,
//                 6..8 windows 0..2 (models/regmap.py ov_enable)
//   rect_i [383:0] rectangle k (0..2 docking areas, 3..5 windows) at [64k +: 64] =
//                 {y1, x1, y0, x0}, 16 bits each, inclusive corners, in pixels
//
// Parameters: WIDTH, HEIGHT (pixels), COLOUR_W (bits per colour), X_W, Y_W (derived).
// Latency: 1. The pixel taken on clock c is on m_* after that edge (taken next on c + 1).
`default_nettype none
module overlay #(
    parameter integer WIDTH    = 1280,  // pixels per line
    parameter integer HEIGHT   = 1024,  // lines per frame
    parameter integer COLOUR_W = 12,    // bits per colour
    parameter integer X_W = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter
    parameter integer Y_W = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter
) (
    input  wire                  clk,
    input  wire                  rst,
    input  wire                  s_valid,
    input  wire                  s_sof,
    input  wire                  s_eol,
    input  wire [3*COLOUR_W-1:0] s_data,
    input  wire [2:0]            s_mark,
    input  wire [8:0]            en_i,
    input  wire [383:0]          rect_i,
    output reg                   m_valid,
    output reg                   m_sof,
    output reg                   m_eol,
    output reg  [X_W-1:0]        m_x,
    output reg  [Y_W-1:0]        m_y,
    output reg  [COLOUR_W-1:0]   m_r,
    output reg  [COLOUR_W-1:0]   m_g,
    output reg  [COLOUR_W-1:0]   m_b,
    output wire                  err_o
);
    localparam integer   CW     = COLOUR_W;
    localparam integer   XL     = WIDTH - 1;
    localparam integer   YL     = HEIGHT - 1;
    localparam [X_W-1:0] X_LAST = XL[X_W-1:0];
    localparam [Y_W-1:0] Y_LAST = YL[Y_W-1:0];
    localparam [CW-1:0]  FULL   = {CW{1'b1}};

    generate
        if (X_W > 15 || Y_W > 15) begin : g_bad_size
            overlay_frame_must_be_under_32768_pixels_a_side u_size_error ();
        end
    endgenerate

    // ---------------------------------------------------------------- input bookkeeping
    reg  [X_W-1:0] in_x_q;
    reg  [Y_W-1:0] in_y_q;
    reg            in_frame_q;
    reg            err_q;
    wire           take    = s_valid & (s_sof | in_frame_q);
    wire [X_W-1:0] pos_x   = s_sof ? {X_W{1'b0}} : in_x_q;
    wire [Y_W-1:0] pos_y   = s_sof ? {Y_W{1'b0}} : in_y_q;
    wire           x_last  = (pos_x == X_LAST);
    wire           last_in = x_last && (pos_y == Y_LAST);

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

    // ---------------------------------------------------------------- settings, per frame
    reg  [8:0]   en_q;
    reg  [383:0] rect_q;
    wire         first = take & s_sof;
    wire [8:0]   en    = first ? en_i   : en_q;
    wire [383:0] rect  = first ? rect_i : rect_q;
    always @(posedge clk) begin
        if (first) begin
            en_q   <= en_i;
            rect_q <= rect_i;
        end
        if (rst) begin
            en_q   <= 9'd0;
            rect_q <= 384'd0;
        end
    end

    // ---------------------------------------------------------------- outlines
    wire [15:0] px = {{(16 - X_W){1'b0}}, pos_x};
    wire [15:0] py = {{(16 - Y_W){1'b0}}, pos_y};
    wire [5:0]  on;
    genvar k;
    generate
        for (k = 0; k < 6; k = k + 1) begin : g_rect
            wire [15:0] x0 = rect[64*k      +: 16];
            wire [15:0] y0 = rect[64*k + 16 +: 16];
            wire [15:0] x1 = rect[64*k + 32 +: 16];
            wire [15:0] y1 = rect[64*k + 48 +: 16];
            wire in_box = (px >= x0) && (px <= x1) && (py >= y0) && (py <= y1);
            wire on_edge = (px == x0) || (px == x1) || (py == y0) || (py == y1);
            assign on[k] = en[3 + k] & in_box & on_edge;
        end
    endgenerate

    // ---------------------------------------------------------------- paint
    wire [CW-1:0] r = s_data[3*CW-1 -: CW];
    wire [CW-1:0] g = s_data[2*CW-1 -: CW];
    wire [CW-1:0] b = s_data[CW-1:0];
    reg  [CW-1:0] pr, pg, pb;
    always @(*) begin
        if (|on[5:3])                     begin pr = FULL; pg = FULL; pb = FULL; end
        else if (|on[2:0])                begin pr = FULL; pg = FULL; pb = {CW{1'b0}}; end
        else if (s_mark[2] & en[2])       begin pr = FULL; pg = FULL; pb = FULL; end
        else if (s_mark[0] & en[1])       begin pr = {CW{1'b0}}; pg = {CW{1'b0}}; pb = FULL; end
        else if (s_mark[1] & en[0])       begin pr = {CW{1'b0}}; pg = FULL; pb = {CW{1'b0}}; end
        else                              begin pr = r; pg = g; pb = b; end
    end

    // ---------------------------------------------------------------- output registers
    always @(posedge clk) begin
        m_valid <= take;
        m_sof   <= take & s_sof;
        m_eol   <= take & x_last;
        if (take) begin
            m_x <= pos_x;
            m_y <= pos_y;
            m_r <= pr;
            m_g <= pg;
            m_b <= pb;
        end
        if (rst) begin
            m_valid <= 1'b0;
            m_sof   <= 1'b0;
            m_eol   <= 1'b0;
        end
    end
endmodule
`resetall
