// frame_source -- replays frames as a D5M-style camera (fval / lval / data) or directly as a
// ubibot video stream (valid / sof / eol / x / y / data), loaded in bulk.
//
// Simulation-only harness piece shared by every video bench (instantiated by video_harness).
// Python (or the bare bench) writes one binary file (models/stream.py: write_source_file) and
// raises `start`; the source reads the file with $fread and plays every frame in it at one
// sample per clock, with the blanking, idle clocks and glitches the header describes. The file
// is big-endian, as $fread reads it:
//
//   16 header words of 32 bits:
//   word 0  magic 0x55424942 ("UBIB")     word 8  lead     clocks before the first frame
//   word 1  width                         word 9  mode     bit 0: 1 stream pins, 0 camera pins
//   word 2  height                        word 10 idle_thr stream mode: a sample is preceded by
//   word 3  frames in the file                             idle clocks when the draw's low 16
//   word 4  fv_pre   clocks before line 0                  bits are < idle_thr (0: never,
//   word 5  hblank   clocks between lines                  65536: always)
//   word 6  fv_post  clocks after the last line  word 11 idle_max idle run 1..idle_max clocks
//   word 7  vblank   clocks fval low after each  word 12 seed     xorshift32 state (0: 0x9E3779B9)
//                    frame                       word 13 glitch_frame (0xFFFFFFFF: no glitch)
//                                                word 14 glitch_row
//                                                word 15 glitch_cut: the last glitch_cut pixels
//                                                        of that line are not sent
//   then the pixels, frame by frame, raster order, ceil(DATA_W / 8) bytes each.
//
// Idle draw (stream mode, before every sample that is sent): s = xorshift32(s) (s ^= s << 13;
// s ^= s >> 17; s ^= s << 5); if s[15:0] < idle_thr, 1 + s[31:16] % idle_max idle clocks come
// before the sample. models/stream.py replays the same draws.
//
// A glitch keeps the timing: the cut pixels' clocks are blank (camera: lval low, fval high;
// stream: valid low), and in stream mode eol comes with the last pixel sent.
//
// A file that cannot be opened, a wrong magic, sizes that do not fit MAX_WORDS, or a pixel
// byte count other than the header promises raise `bad_file` and play nothing.
//
// Timing (clock numbers as counted by clk_gen's `cycle`, taken by the block downstream): the
// first clock of the first frame is `first_cycle` = (clock `start` is taken) + 1 + lead. In
// camera mode frame f starts at first_cycle + f * frame_period and pixel (r, c) of a frame
// starting at T is on the pins on clock T + fv_pre + r * (width + hblank) + c; stream mode adds
// the idle clocks drawn so far. models/stream.py computes both. `busy` is high from `start`
// until the last vblank clock has been played; `frames_done` counts frames played since start.
`timescale 1ns/1ps
`default_nettype none
module frame_source #(
    parameter integer DATA_W    = 12,           // bits per sample, 1..64
    parameter integer MAX_WORDS = 1310720 + 16  // capacity in words: 16 header + pixels
) (
    input  wire              clk,
    input  wire              start,          // rising edge: (re)load the file named by +frame=...
    input  wire [31:0]       cycle,
    // camera pins (mode 0)
    output reg               fval,
    output reg               lval,
    output reg  [DATA_W-1:0] data,
    // stream pins (mode 1)
    output reg               s_valid,
    output reg               s_sof,
    output reg               s_eol,
    output reg  [15:0]       s_x,
    output reg  [15:0]       s_y,
    output reg  [DATA_W-1:0] s_data,
    // status
    output reg               busy,
    output reg  [31:0]       first_cycle,
    output reg  [31:0]       frames_done,
    output reg               bad_file
);
    localparam integer HDR = 16;
    localparam integer NPIX = MAX_WORDS - HDR;
    localparam integer PIX_BYTES = (DATA_W + 7) / 8;
    generate
        if (DATA_W < 1 || DATA_W > 64) begin : g_bad_width
            frame_source_data_w_must_be_1_to_64 u_width_error ();
        end
    endgenerate
    reg [31:0] hdr [0:HDR-1];
    reg [DATA_W-1:0] mem [0:NPIX-1];
    reg [8*512-1:0] fname;
    integer fd, nread;
    reg start_d;
    integer w, h, nfr, fv_pre, hblank, fv_post, vblank, lead;
    integer stream, idle_thr, idle_max, g_frame, g_row, g_cut;
    integer f, r, c, cnt, base, idle_left;
`ifdef UBIBOT_VERILATOR_MAIN
    // Built for the project's Verilator main loop, the source has the main loop read its file
    // in one piece (tb/hdl/verilator_main.cpp: ubibot_src_*): the same header words and
    // samples $fread gives (big-endian, PIX_BYTES bytes a sample, masked to DATA_W bits),
    // without $fread's getc per byte; every check below is the same.
    import "DPI-C" function int ubibot_src_open(input string path);
    import "DPI-C" function int ubibot_src_header(input int i);
    import "DPI-C" function int ubibot_src_pixels(inout logic [DATA_W-1:0] m [],
                                                  input int data_w, input int count);
    integer fsize, k;
`endif
    reg [31:0] rng;
    reg drawn;
    // the per-clock fast path (see the always block): the sample index base + r * w + c kept
    // as a running pointer, and whether the current line can take the fast path (no glitch cut
    // on it and no idle draws: every clock of it sends the next pixel)
    reg [31:0] ptr;
    reg        fast_line;
    reg        plain;           // no idle draws in this file (camera mode, or idle_thr 0)
    reg        stream_q;        // the file plays the stream pins
    // phases
    localparam [2:0] IDLE = 3'd0, LEAD = 3'd1, PRE = 3'd2, LINE = 3'd3, HBL = 3'd4,
                     POST = 3'd5, VBL = 3'd6;
    reg [2:0] st;
    // outputs of the next clock, computed by emit
    reg v_fval, v_lval, v_valid, v_sof, v_eol;
    reg [DATA_W-1:0] v_data;

    initial begin
        fval = 1'b0; lval = 1'b0; data = {DATA_W{1'b0}};
        s_valid = 1'b0; s_sof = 1'b0; s_eol = 1'b0; s_x = 16'd0; s_y = 16'd0;
        s_data = {DATA_W{1'b0}};
        busy = 1'b0; st = IDLE; cnt = 0;
        start_d = 1'b0; first_cycle = 32'd0; frames_done = 32'd0; bad_file = 1'b0;
        if (!$value$plusargs("frame=%s", fname)) fname = "frame.bin";
    end

    // leave the finished phase (cnt == 0) for the next one; zero-length phases are skipped by
    // the caller's loop
    task next_phase;
        begin
            case (st)
                LEAD: begin st = PRE;  cnt = fv_pre; end
                PRE:  begin st = LINE; cnt = w; c = 0; fast_line = plain && !(f == g_frame && r == g_row); end
                LINE: begin
                          r = r + 1;
                          if (r >= h) begin st = POST; cnt = fv_post; end
                          else        begin st = HBL;  cnt = hblank;  end
                      end
                HBL:  begin st = LINE; cnt = w; c = 0; fast_line = plain && !(f == g_frame && r == g_row); end
                POST: begin st = VBL;  cnt = vblank; end
                VBL:  begin
                          f = f + 1; frames_done = frames_done + 1; base = base + w * h;
                          if (f >= nfr) st = IDLE;
                          else begin r = 0; st = PRE; cnt = fv_pre; end
                      end
                default: st = IDLE;
            endcase
        end
    endtask

    // one clock of output: what the pins show on the next clock; advances the state by one
    task emit;
        reg cut;
        begin
            v_fval = 1'b0; v_lval = 1'b0; v_valid = 1'b0; v_sof = 1'b0; v_eol = 1'b0;
            v_data = {DATA_W{1'b0}};
            while (st != IDLE && cnt == 0) next_phase;
            if (st != IDLE) begin
                v_fval = (st == PRE) || (st == LINE) || (st == HBL) || (st == POST);
                if (st == LINE) begin
                    cut = (f == g_frame) && (r == g_row) && (c >= w - g_cut);
                    if (!cut && stream != 0 && idle_thr != 0 && !drawn) begin
                        rng = rng ^ (rng << 13);
                        rng = rng ^ (rng >> 17);
                        rng = rng ^ (rng << 5);
                        drawn = 1'b1;
                        if (rng[15:0] < idle_thr) idle_left = 1 + rng[31:16] % idle_max;
                    end
                    if (!cut && idle_left > 0) begin
                        idle_left = idle_left - 1;        // an idle clock inside the line
                    end else begin
                        if (!cut) begin
                            v_lval  = 1'b1;
                            v_valid = 1'b1;
                            v_sof   = (r == 0) && (c == 0);
                            v_eol   = (c == w - 1) ||
                                      ((f == g_frame) && (r == g_row) && (c == w - 1 - g_cut));
                            v_data  = mem[ptr];
                        end
                        drawn = 1'b0;
                        s_x <= c[15:0];
                        s_y <= r[15:0];
                        c = c + 1;
                        cnt = cnt - 1;
                        ptr = ptr + 1;
                    end
                end else begin
                    cnt = cnt - 1;
                end
            end
            if (stream != 0) begin
                fval <= 1'b0; lval <= 1'b0; data <= {DATA_W{1'b0}};
                s_valid <= v_valid; s_sof <= v_sof; s_eol <= v_eol; s_data <= v_data;
            end else begin
                fval <= v_fval; lval <= v_lval; data <= v_data;
                s_valid <= 1'b0; s_sof <= 1'b0; s_eol <= 1'b0; s_data <= {DATA_W{1'b0}};
            end
            if (st == IDLE) busy <= 1'b0;
        end
    endtask

    always @(posedge clk) begin
        start_d <= start;
        if (start && !start_d) begin
            w = 0; h = 0; nfr = 0; nread = 0;
            hdr[0] = 32'd0;
`ifdef UBIBOT_VERILATOR_MAIN
            fsize = ubibot_src_open($sformatf("%0s", fname));   // bytes, or -1
            fd = (fsize >= 0) ? 1 : 0;
            if (fd != 0) begin
                nread = (fsize < 4 * HDR) ? fsize : 4 * HDR;
                for (k = 0; k < HDR; k = k + 1) hdr[k] = ubibot_src_header(k);
`else
            fd = $fopen(fname, "rb");
            if (fd != 0) begin
                nread = $fread(hdr, fd, 0, HDR);
`endif
                w = hdr[1]; h = hdr[2]; nfr = hdr[3]; fv_pre = hdr[4]; hblank = hdr[5];
                fv_post = hdr[6]; vblank = hdr[7]; lead = hdr[8]; stream = hdr[9] & 1;
                idle_thr = hdr[10]; idle_max = (hdr[11] == 0) ? 1 : hdr[11];
                rng = (hdr[12] == 0) ? 32'h9E3779B9 : hdr[12];
                g_frame = (hdr[13] == 32'hFFFFFFFF) ? -1 : hdr[13];
                g_row = hdr[14]; g_cut = hdr[15];
                // read the pixels only if the header is sane and they fit
                // (divisions, so that no product of header fields can overflow)
                if (nread == 4 * HDR && hdr[0] == 32'h55424942 && w >= 1 && h >= 1
                    && nfr >= 1 && w <= NPIX && h <= NPIX / w && nfr <= NPIX / (w * h)
                    && hdr[10] <= 32'd65536 && hdr[15] <= hdr[1] && w <= 65536 && h <= 65536) begin
`ifdef UBIBOT_VERILATOR_MAIN
                    // the sample bytes taken, or -1 with bytes after the last pixel
                    nread = ubibot_src_pixels(mem, DATA_W, nfr * w * h);
`else
                    nread = $fread(mem, fd, 0, nfr * w * h);
                    if ($fgetc(fd) != -1) nread = -1;   // bytes after the last pixel
`endif
                end else
                    nread = -1;
`ifndef UBIBOT_VERILATOR_MAIN
                $fclose(fd);
`endif
            end
            base = 0;
            frames_done = 0;
            if (fd == 0 || nread != PIX_BYTES * nfr * w * h) begin
                bad_file <= 1'b1;
                busy <= 1'b0;
                st = IDLE;
                $display("frame_source: cannot open, bad, truncated or too large file %0s",
                         fname);
            end else begin
                bad_file <= 1'b0;
                busy <= 1'b1;
                f = 0; r = 0; c = 0; idle_left = 0; drawn = 1'b0; ptr = 32'd0;
                plain = (stream == 0) || (idle_thr == 0);
                stream_q = (stream != 0);
                fast_line = 1'b0;
                first_cycle <= cycle + 1 + lead;
                st = LEAD; cnt = lead;
                emit;
            end
        end else if (st == LINE && cnt > 1 && fast_line) begin
            // the fast path, most clocks of a frame: a pixel of a line that is neither the last
            // of its line nor cut nor preceded by idle clocks; the same pins as emit gives them
            if (stream_q) begin
                s_valid <= 1'b1; s_sof <= 1'b0; s_eol <= 1'b0; s_data <= mem[ptr];
            end else begin
                fval <= 1'b1; lval <= 1'b1; data <= mem[ptr];
            end
            s_x <= c[15:0];
            s_y <= r[15:0];
            c = c + 1;
            cnt = cnt - 1;
            ptr = ptr + 1;
        end else if (st != IDLE) begin
            emit;
        end
    end
endmodule
`resetall
