// cam_rx -- D5M-style camera capture: fval / lval / data in, ubibot video stream out.
//
// SPEC section 1. The sensor presents one pixel per clock while both `fval` (frame valid)
// and `lval` (line valid) are high. This block derives the column and row counters (Y's
// iX_cont / iY_cont) and the stream flags every ubibot video core takes:
//
//   m_valid  a pixel is on m_data this clock
//   m_sof    start of frame: first pixel of a frame (x = 0, y = 0)
//   m_eol    end of line: last pixel of a line (known one clock late, hence the register stage)
//   m_x/m_y  column and row of the pixel
//
// Checks: a line whose length is not WIDTH, or a frame whose line count is not HEIGHT, sets
// the sticky `err` flag (cleared by reset). Counting restarts at every rising edge of fval, so
// the stream resynchronises on the next frame.
//
// Parameters
//   WIDTH, HEIGHT  active frame size in pixels (>= 2 each)
//   DW             sample width (12 for the D5M)
//
// Latency: a camera sample taken by this block on clock t appears on the m_* outputs, and is
// taken by the next core, on clock t + 2 (input register, then output register). Constant
// CAM_RX_LATENCY = 2 in models/stream.py.
//
//     fval/lval/data --> [d1 regs] --> eol = lval_d1 & ~lval --> [m_* regs] --> next core
`default_nettype none
module cam_rx #(
    parameter integer WIDTH  = 1280,  // active pixels per line
    parameter integer HEIGHT = 1024,  // active lines per frame
    parameter integer DW     = 12,    // bits per sample
    parameter integer XW     = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer YW     = (HEIGHT > 1) ? $clog2(HEIGHT) : 1   // row counter width
) (
    input  wire          clk,
    input  wire          rst,
    // camera side
    input  wire          fval,
    input  wire          lval,
    input  wire [DW-1:0] data,
    // stream side
    output reg           m_valid,
    output reg           m_sof,
    output reg           m_eol,
    output reg  [XW-1:0] m_x,
    output reg  [YW-1:0] m_y,
    output reg  [DW-1:0] m_data,
    output reg           err
);
    // elaboration-time check: a frame needs at least two lines of two pixels
    generate
        if (WIDTH < 2 || HEIGHT < 2) begin : g_bad_size
            cam_rx_frame_size_must_be_at_least_2x2 u_size_error ();
        end
    endgenerate

    localparam integer  XL     = WIDTH - 1;
    localparam [XW-1:0] X_LAST = XL[XW-1:0];
    localparam [YW:0]   Y_END  = HEIGHT[YW:0];
    reg          fval_d1, lval_d1;
    reg [DW-1:0] data_d1;
    reg [XW-1:0] x_q;          // column of the pixel held in data_d1
    reg [YW:0]   y_q;          // row of the line in progress (one spare bit: over-long frames)
    reg          first_q;      // next pixel is the first of the frame

    wire pix_d1   = fval_d1 & lval_d1;
    wire line_end = pix_d1 & ~(lval & fval);
    wire frame_rise = fval & ~fval_d1;

    always @(posedge clk) begin
        fval_d1 <= fval;
        lval_d1 <= lval;
        data_d1 <= data;
        if (rst) begin
            fval_d1 <= 1'b0;
            lval_d1 <= 1'b0;
        end
    end

    always @(posedge clk) begin
        m_valid <= pix_d1;
        m_sof   <= pix_d1 & first_q;
        m_eol   <= line_end;
        m_x     <= x_q;
        m_y     <= y_q[YW-1:0];
        m_data  <= data_d1;
        if (pix_d1) begin
            first_q <= 1'b0;
            x_q     <= x_q + 1'b1;
            if (line_end) begin
                x_q <= {XW{1'b0}};
                y_q <= y_q + 1'b1;
                if (x_q != X_LAST) err <= 1'b1;                  // short or long line
            end
            if (y_q >= Y_END) err <= 1'b1;                         // too many lines
        end
        if (frame_rise) begin
            if (!first_q && y_q != Y_END) err <= 1'b1;             // previous frame cut short
            first_q <= 1'b1;
            x_q     <= {XW{1'b0}};
            y_q     <= {(YW+1){1'b0}};
        end
        if (rst) begin
            m_valid <= 1'b0;
            m_sof   <= 1'b0;
            m_eol   <= 1'b0;
            first_q <= 1'b1;
            x_q     <= {XW{1'b0}};
            y_q     <= {(YW+1){1'b0}};
            err     <= 1'b0;
        end
    end
endmodule
`resetall
