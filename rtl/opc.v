// opc -- one-page-comparison (OPC) motion detection, one pixel per clock (Yu 2011, 4.6).
//
// Purpose (docs/algorithms.md section 7, docs/opc.md)
//   Detects moving objects by comparing each frame with the previous one, keeping of the
//   previous frame only one page of 5-bit slot values in on-chip RAM:
//     1. threshold-band counter: per colour c of {R, G, B}, a pixel counts 1 when
//        lo_c_i <= c <= hi_c_i; the ones of each run of SLOT_W pixels of a row (a "slot") are
//        summed and saturated to 5 bits: v_c(y, s) = min(31, sum), s = x / SLOT_W;
//     2. one page: v(y, s) (15 bits: {R, G, B} 5 bits each) is read from the page RAM at
//        address y * (WIDTH / SLOT_W) + s and the new value is written over it, same pass;
//     3. weighted comparison per colour (new n, old o):
//            event_c = (n[4:3] != o[4:3]) | (n != o & |n - o| >= K)
//        (a change of the two high bits always counts, a change confined to the three low
//        bits only if it is at least K); a slot moves when event_R & event_G & event_B and
//        the page is valid (the first-frame rule below);
//     4. the slot's result is replayed over its SLOT_W pixels (e(y, x) = moving(y, x / SLOT_W))
//        and filtered by rtl/noise_filter.v (Yu eq. 4.8): a mark survives only if the same
//        slot moves on three consecutive lines, centre-aligned, rows outside the frame unmoved:
//            m_data(y, x) = e(y-1, x) & e(y, x) & e(y+1, x)
//     5. count_o: the number of slots marked in the output frame (marks at slot starts),
//        given once per frame with count_valid_o.
//
//        s_data {R,G,B} --> band bits --> slot sums --new--+--> page RAM (write, same slot)
//                                                          |        | (registered read)
//                                                          +--> compare (R & G & B & ok)
//                                      --> slot replay (SLOT_W clocks) --> noise_filter --> m_*
//                                                                                   --> count_o
//
// First frame after reset (and after an input error): the page holds no valid previous frame
// (page_ok_q low). Such a frame is compared with nothing: every e is 0, so it gives no marks
// and a count of 0, and it only writes the page. page_ok_q is set by the last sample of a
// complete, error-free frame; the frame after it is compared.
// Malformed input (sticky err_o, as stream_window): a sample outside a frame, a new s_sof
// inside a frame (the previous frame cut short), a line end not at column WIDTH-1 (or a
// sample at WIDTH-1 without s_eol). Each clears page_ok_q; from the error to the next s_sof
// the input is ignored (nothing more is written to the page, no slot is replayed), so the
// page holds the malformed frame's slots up to the error and older ones after it; the next
// good frame is a first frame (no marks: no motion storm), the one after it is compared.
// A reset inside a frame is the same for the page (page_ok_q cleared, the RAM not); the rest
// of that frame then arrives without its s_sof: samples outside a frame (err_o), ignored.
// The slot replay of a frame cut short ends early; the noise filter flags the next frame's
// start inside its frame (its err is or-ed into err_o) and resynchronises there. A frame cut
// short gives no count.
//
// Ports
//   clk, rst          clock; synchronous active-high reset (control registers; the page RAM
//                     is not cleared -- page_ok_q makes its content irrelevant)
//   s_valid, s_sof, s_eol, s_data   the demosaicker's stream, s_data = {R, G, B} 12 bits each
//   k_i               runtime setting K, the minimum low-bit change, 0..31 (0: any change
//                     counts); register map opc_k
//   lo_r_i, hi_r_i, lo_g_i, hi_g_i, lo_b_i, hi_b_i   runtime threshold bands, 12-bit,
//                     inclusive; register map opc_lo_<c>, opc_hi_<c>
//                     The settings come from rtl/regmap.v's active bank (models/regmap.py),
//                     which changes only on the clock a frame's first pixel enters the chain.
//                     The core registers its input, so the bands are used one clock after
//                     each sample is presented, K one clock after each slot's last sample
//                     is registered (t(last) + 2): they must hold from one clock after a
//                     frame's first sample to two clocks after its last, which the map
//                     guarantees when the frame enters the chain at (or before) this core's
//                     first sample: a register write applies from the next frame, whole.
//   m_valid, m_sof, m_eol, m_x, m_y, m_data   per-pixel motion marks (1 bit), raster order,
//                     aligned to the pixel (m_x, m_y) they mark
//   count_valid_o, count_o   one clock per frame: the frame's count of marked slots
//   err_o             sticky until rst: the input checks above, or the noise filter's
//
// Parameters (K and the bands are runtime inputs; their defaults are the register map's,
// models/regmap.py, and the slot width's models/opc.py DEFAULTS)
//   WIDTH, HEIGHT     frame size in pixels; WIDTH a multiple of SLOT_W
//   SLOT_W            pixels per slot (Y: 32), 1..1024
//   X_W, Y_W, COUNT_W derived widths
//   Bad parameters stop elaboration: opc_width_must_be_a_multiple_of_slot_w,
//   opc_slot_w_must_be_1_to_1024.
//
// Schedule and latency (t(n): the clock input sample n of the frame, raster order, was
// presented on s_*; the input register hands it on, so the core takes it on t(n) + 1)
//   A slot's last sample (x = SLOT_W*s + SLOT_W-1) is taken on clock A = t(n) + 1: its sums are
//   registered and the page is read (registered read); on A + 1 the old value is compared
//   and the new one written over it (the next slot's read comes at the earliest on A + 1, at
//   another address) and the slot replay starts: its pixel i (0..SLOT_W-1) is taken by the
//   noise filter on clock te = A + 2 + i = t(n) + 3 + i (models.opc.replay_clocks). Replays never overlap:
//   the next slot ends at least SLOT_W clocks later. The mark of pixel k leaves on
//   models.noise_filter.output_clocks(te): te(k + WIDTH) + 2, i.e. for a pixel above the last
//   row t(end of the slot below it) + 5 + (x mod SLOT_W); the last row in the filter's flush.
//   count_o is taken one clock after the frame's last mark.
//   Vertical blanking: the noise filter's, WIDTH + 1 clocks from a frame's last sample to the
//   next frame's first (models.opc.min_vblank).
//
// Resources: the page, one simple dual-port RAM of (WIDTH/SLOT_W)*HEIGHT words x 15 bits with
// a registered read (1280x1024, SLOT_W 32: 40,960 x 15 = 614,400 bits, Y's "614 Kbits"; two
// full 12-bit RGB frames would be 2 x 1280 x 1024 x 36 = 94,371,840 bits), plus the noise
// filter's line RAM of WIDTH x 2 bits (2,560 at 1280), counters and compares.
`default_nettype none
module opc #(
    parameter integer WIDTH   = 1280,  // pixels per line
    parameter integer HEIGHT  = 1024,  // lines per frame
    parameter integer SLOT_W  = 32,    // pixels per slot
    parameter integer X_W     = (WIDTH  > 1) ? $clog2(WIDTH)  : 1,  // column counter width
    parameter integer Y_W     = (HEIGHT > 1) ? $clog2(HEIGHT) : 1,  // row counter width
    parameter integer COUNT_W = $clog2((WIDTH / SLOT_W) * HEIGHT + 1)  // slot count width
) (
    input  wire               clk,
    input  wire               rst,
    input  wire               s_valid,
    input  wire               s_sof,
    input  wire               s_eol,
    input  wire [35:0]        s_data,
    input  wire [4:0]         k_i,
    input  wire [11:0]        lo_r_i,
    input  wire [11:0]        hi_r_i,
    input  wire [11:0]        lo_g_i,
    input  wire [11:0]        hi_g_i,
    input  wire [11:0]        lo_b_i,
    input  wire [11:0]        hi_b_i,
    output wire               m_valid,
    output wire               m_sof,
    output wire               m_eol,
    output wire [X_W-1:0]     m_x,
    output wire [Y_W-1:0]     m_y,
    output wire               m_data,
    output reg                count_valid_o,
    output reg  [COUNT_W-1:0] count_o,
    output wire               err_o
);
    localparam integer SLOTS = WIDTH / SLOT_W;             // slots per line
    localparam integer DEPTH = SLOTS * HEIGHT;             // page words
    localparam integer A_W   = (DEPTH > 1) ? $clog2(DEPTH) : 1;
    localparam integer C_W   = ($clog2(SLOT_W + 1) > 6) ? $clog2(SLOT_W + 1) : 6;  // slot sum
    localparam integer P_W   = (SLOT_W > 1) ? $clog2(SLOT_W) : 1;   // pixel-in-slot width
    localparam integer XL    = WIDTH - 1;
    localparam integer YL    = HEIGHT - 1;
    localparam integer SL    = SLOT_W - 1;
    localparam [X_W-1:0] X_LAST = XL[X_W-1:0];
    localparam [Y_W-1:0] Y_LAST = YL[Y_W-1:0];
    localparam [P_W-1:0] P_LAST = SL[P_W-1:0];
    localparam [X_W-1:0] X_SL   = SL[X_W-1:0];

    // ---------------------------------------------------------------- elaboration checks
    generate
        if (SLOT_W < 1 || SLOT_W > 1024) begin : g_bad_slot
            opc_slot_w_must_be_1_to_1024 u_slot_error ();
        end
        if (SLOT_W >= 1 && (WIDTH % SLOT_W) != 0) begin : g_bad_width
            opc_width_must_be_a_multiple_of_slot_w u_width_error ();
        end
    endgenerate

    // ---------------------------------------------------------------- input register
    // The stream and the reset enter through one register stage, so that everything below
    // (the band compare of a frame's first pixel included) runs one clock after the register
    // map switched its active bank on that pixel's clock: a frame is seen with one setting.
    reg            i_valid_q, i_sof_q, i_eol_q, rst_q;
    reg  [35:0]    i_data_q;
    always @(posedge clk) begin
        i_valid_q <= s_valid;
        i_sof_q   <= s_sof;
        i_eol_q   <= s_eol;
        i_data_q  <= s_data;
        rst_q     <= rst;
    end

    // ---------------------------------------------------------------- input bookkeeping
    reg  [X_W-1:0] in_x_q;       // expected column of the next input sample
    reg  [Y_W-1:0] in_y_q;       // expected row of the next input sample
    reg  [P_W-1:0] in_p_q;       // expected pixel-in-slot of the next input sample
    reg  [A_W-1:0] addr_q;       // page address of the slot being summed
    reg            in_frame_q;   // inside a frame (between i_sof_q and its last sample)
    reg            bad_q;        // this frame had an input error: ignore it until i_sof_q
    reg            page_ok_q;    // the page holds a complete, error-free previous frame
    reg            err_q;
    wire           take   = i_valid_q & (i_sof_q | in_frame_q);
    wire [X_W-1:0] pos_x  = i_sof_q ? {X_W{1'b0}} : in_x_q;
    wire [Y_W-1:0] pos_y  = i_sof_q ? {Y_W{1'b0}} : in_y_q;
    wire [P_W-1:0] pos_p  = i_sof_q ? {P_W{1'b0}} : in_p_q;
    wire [A_W-1:0] pos_a  = i_sof_q ? {A_W{1'b0}} : addr_q;
    wire           last_in  = (pos_x == X_LAST) && (pos_y == Y_LAST);
    wire           e_out  = i_valid_q & ~(i_sof_q | in_frame_q);          // sample outside a frame
    wire           e_cut  = i_valid_q & i_sof_q & in_frame_q;             // frame cut short
    wire           e_len  = take & (i_eol_q != (pos_x == X_LAST));      // wrong line length
    wire           bad_d  = (i_sof_q ? 1'b0 : bad_q) | e_len;
    wire           use_in = take & ~bad_d;                            // a sample to sum
    wire           slot_end = use_in & (pos_p == P_LAST);

    always @(posedge clk) begin
        if (e_out | e_cut | e_len) err_q <= 1'b1;
        if (take) begin
            in_frame_q <= ~last_in;
            bad_q      <= bad_d;
            in_p_q     <= (pos_p == P_LAST) ? {P_W{1'b0}} : pos_p + 1'b1;
            if (pos_x == X_LAST) begin
                in_x_q <= {X_W{1'b0}};
                in_y_q <= pos_y + 1'b1;
            end else begin
                in_x_q <= pos_x + 1'b1;
                in_y_q <= pos_y;
            end
        end
        if (take) addr_q <= slot_end ? pos_a + 1'b1 : pos_a;   // from 0 at i_sof_q
        if (use_in && last_in) page_ok_q <= 1'b1;       // a complete, error-free frame
        if (e_out | e_cut | e_len) page_ok_q <= 1'b0;
        if (rst_q) begin
            in_x_q     <= {X_W{1'b0}};
            in_y_q     <= {Y_W{1'b0}};
            in_p_q     <= {P_W{1'b0}};
            addr_q     <= {A_W{1'b0}};
            in_frame_q <= 1'b0;
            bad_q      <= 1'b0;
            page_ok_q  <= 1'b0;
            err_q      <= 1'b0;
        end
    end

    // ---------------------------------------------------------------- threshold-band counter
    wire [11:0] r = i_data_q[35:24];
    wire [11:0] g = i_data_q[23:12];
    wire [11:0] b = i_data_q[11:0];
    // the bands as the register map's active bank gives them on this (registered) clock
    wire        in_r = (r >= lo_r_i) && (r <= hi_r_i);
    wire        in_g = (g >= lo_g_i) && (g <= hi_g_i);
    wire        in_b = (b >= lo_b_i) && (b <= hi_b_i);
    reg  [C_W-1:0] acc_r_q, acc_g_q, acc_b_q;         // ones so far in the slot
    wire           first_px = (pos_p == {P_W{1'b0}});
    wire [C_W-1:0] sum_r = (first_px ? {C_W{1'b0}} : acc_r_q) + {{(C_W-1){1'b0}}, in_r};
    wire [C_W-1:0] sum_g = (first_px ? {C_W{1'b0}} : acc_g_q) + {{(C_W-1){1'b0}}, in_g};
    wire [C_W-1:0] sum_b = (first_px ? {C_W{1'b0}} : acc_b_q) + {{(C_W-1){1'b0}}, in_b};

    function [4:0] sat5;
        input [C_W-1:0] v;
        sat5 = (v[C_W-1:5] != {(C_W-5){1'b0}}) ? 5'd31 : v[4:0];
    endfunction

    always @(posedge clk) begin
        if (use_in) begin
            acc_r_q <= sum_r;
            acc_g_q <= sum_g;
            acc_b_q <= sum_b;
        end
    end

    // ---------------------------------------------------------------- the page
    // One simple dual-port RAM, registered read: read at the slot's last sample (clock A),
    // the new value written over it on A + 1.
    reg  [14:0]    page_mem [0:DEPTH-1];
    reg  [14:0]    old_q;        // the previous frame's value of the slot (read on A)
    reg  [14:0]    new_q;        // this frame's value of the slot
    reg  [A_W-1:0] wa_q;
    reg            go_q;         // a slot ended on the last clock
    reg            ok_q;         // ... and the page was valid for it
    reg  [X_W-1:0] x0_q;         // its first column
    reg  [Y_W-1:0] sy_q;         // its row

    always @(posedge clk) begin
        if (slot_end) old_q <= page_mem[pos_a];
    end
    always @(posedge clk) begin
        if (go_q) page_mem[wa_q] <= new_q;
    end
    always @(posedge clk) begin
        go_q <= slot_end;
        if (slot_end) begin
            new_q <= {sat5(sum_r), sat5(sum_g), sat5(sum_b)};
            wa_q  <= pos_a;
            ok_q  <= page_ok_q;
            x0_q  <= pos_x - X_SL;
            sy_q  <= pos_y;
        end
        if (rst_q) go_q <= 1'b0;
    end

    // ---------------------------------------------------------------- weighted comparison
    // K is k_i as it is on each slot's comparison clock (A + 1); the register map changes it
    // only on the clock a frame's first pixel enters the chain, so one frame sees one K.
    wire [2:0] ev;               // event of colour B (bit 0), G, R
    genvar gc;
    generate
        for (gc = 0; gc < 3; gc = gc + 1) begin : g_cmp
            wire [4:0] n = new_q[5*gc +: 5];
            wire [4:0] o = old_q[5*gc +: 5];
            wire [4:0] d = (n > o) ? n - o : o - n;
            wire       low = (n != o) & (d >= k_i);   // K = 0: any change
            assign ev[gc] = (n[4:3] != o[4:3]) | low;
        end
    endgenerate
    wire moving = ok_q & (&ev);

    // ---------------------------------------------------------------- slot replay
    reg            e_valid_q;
    reg  [X_W-1:0] e_x_q;
    reg  [Y_W-1:0] e_y_q;
    reg            e_data_q;
    reg  [P_W-1:0] e_left_q;     // replay samples still to come after this one
    always @(posedge clk) begin
        if (go_q) begin
            e_valid_q <= 1'b1;
            e_x_q     <= x0_q;
            e_y_q     <= sy_q;
            e_data_q  <= moving;
            e_left_q  <= P_LAST;
        end else if (e_left_q != {P_W{1'b0}}) begin
            e_valid_q <= 1'b1;
            e_x_q     <= e_x_q + 1'b1;
            e_left_q  <= e_left_q - 1'b1;
        end else begin
            e_valid_q <= 1'b0;
        end
        if (rst_q) begin
            e_valid_q <= 1'b0;
            e_left_q  <= {P_W{1'b0}};
        end
    end
    wire e_sof = e_valid_q & (e_x_q == {X_W{1'b0}}) & (e_y_q == {Y_W{1'b0}});
    wire e_eol = e_valid_q & (e_x_q == X_LAST);

    // ---------------------------------------------------------------- three-line noise filter
    wire nf_err;
    noise_filter #(.WIDTH(WIDTH), .HEIGHT(HEIGHT), .DATA_W(1), .X_W(X_W), .Y_W(Y_W)) u_nf (
        .clk(clk), .rst(rst_q), .s_valid(e_valid_q), .s_sof(e_sof), .s_eol(e_eol),
        .s_data(e_data_q), .m_valid(m_valid), .m_sof(m_sof), .m_eol(m_eol), .m_x(m_x),
        .m_y(m_y), .m_data(m_data), .err_o(nf_err));
    assign err_o = err_q | nf_err;

    // ---------------------------------------------------------------- per-frame count
    reg  [P_W-1:0]     o_p_q;    // pixel-in-slot of the next mark
    reg  [COUNT_W-1:0] cnt_q;
    wire [P_W-1:0]     o_pos   = (m_x == {X_W{1'b0}}) ? {P_W{1'b0}} : o_p_q;
    wire               inc     = m_data & (o_pos == {P_W{1'b0}});   // a marked slot starts
    wire [COUNT_W-1:0] cnt_d   = (m_sof ? {COUNT_W{1'b0}} : cnt_q) + {{(COUNT_W-1){1'b0}}, inc};
    always @(posedge clk) begin
        count_valid_o <= 1'b0;
        if (m_valid) begin
            o_p_q <= (o_pos == P_LAST) ? {P_W{1'b0}} : o_pos + 1'b1;
            cnt_q <= cnt_d;
            if (m_eol && m_y == Y_LAST) begin
                count_o       <= cnt_d;
                count_valid_o <= 1'b1;
            end
        end
        if (rst_q) begin
            o_p_q         <= {P_W{1'b0}};
            cnt_q         <= {COUNT_W{1'b0}};
            count_o       <= {COUNT_W{1'b0}};
            count_valid_o <= 1'b0;
        end
    end
endmodule
`resetall
