// frame_source -- replays frames as a D5M-style camera (fval / lval / data), loaded in bulk.
//
// Simulation-only harness piece shared by every video bench. Python (or the bare testbench)
// writes one binary file (see models/stream.py: write_source_file) and raises `start`; the
// source reads the file with $fread and plays every frame in it at one pixel per clock, with
// the blanking the header gives. The file is big-endian, as $fread reads it:
//
//   9 header words of 32 bits:
//   word 0  magic 0x55424942 ("UBIB")     word 5  hblank   clocks lval low between lines
//   word 1  width                         word 6  fv_post  clocks fval high after the last line
//   word 2  height                        word 7  vblank   clocks fval low after each frame
//   word 3  frames in the file            word 8  lead     clocks before the first frame
//   word 4  fv_pre   clocks fval high before the first line
//   then the pixels, frame by frame, raster order, ceil(DW / 8) bytes each.
//
// A file that cannot be opened, a wrong magic, sizes that do not fit MAX_WORDS, or fewer
// pixel bytes than the header promises raise `bad_file` and play nothing.
//
// Timing (clock numbers as counted by clk_gen's `cycle`, taken by the block downstream): the
// first clock of the first frame's fval is `first_cycle` = (clock `start` is taken) + 1 + lead;
// frame f starts at first_cycle + f * frame_period, and pixel (r, c) of a frame starting at T
// is presented on clock T + fv_pre + r * (width + hblank) + c. models/stream.py computes it.
// `busy` is high from `start` until the last vblank clock has been played; `frames_done`
// counts frames played since the last start.
`timescale 1ns/1ps
module frame_source #(
    parameter integer DW        = 12,          // bits per sample
    parameter integer MAX_WORDS = 1310720 + 16 // capacity in words: 9 header + pixels
) (
    input  wire          clk,
    input  wire          start,          // rising edge: (re)load the file named by +frame=...
    input  wire [31:0]   cycle,
    output reg           fval,
    output reg           lval,
    output reg  [DW-1:0] data,
    output reg           busy,
    output reg  [31:0]   first_cycle,
    output reg  [31:0]   frames_done,
    output reg           bad_file
);
    localparam integer HDR = 9;
    localparam integer NPIX = MAX_WORDS - HDR;
    localparam integer PIX_BYTES = (DW + 7) / 8;
    reg [31:0] hdr [0:HDR-1];
    reg [DW-1:0] mem [0:NPIX-1];
    reg [8*512-1:0] fname;
    integer fd, nread;
    reg start_d;
    integer w, h, nfr, fv_pre, hblank, fv_post, vblank, lead;
    integer f, r, c, cnt, base;
    // phases
    localparam [2:0] IDLE = 3'd0, LEAD = 3'd1, PRE = 3'd2, LINE = 3'd3, HBL = 3'd4,
                     POST = 3'd5, VBL = 3'd6;
    reg [2:0] st;

    initial begin
        fval = 1'b0; lval = 1'b0; data = {DW{1'b0}}; busy = 1'b0; st = IDLE;
        start_d = 1'b0; first_cycle = 32'd0; frames_done = 32'd0; bad_file = 1'b0;
        if (!$value$plusargs("frame=%s", fname)) fname = "frame.bin";
    end

    // enter the next phase whose length is not zero, starting from phase `from`
    task next_phase;
        input [2:0] from;
        reg [2:0] p;
        reg done_ph;
        begin
            p = from;
            done_ph = 1'b0;
            while (!done_ph) begin
                case (p)
                    PRE:  if (fv_pre  > 0) begin cnt = fv_pre;  done_ph = 1'b1; end else p = LINE;
                    LINE: begin cnt = w; done_ph = 1'b1; end
                    HBL:  if (hblank  > 0) begin cnt = hblank;  done_ph = 1'b1; end else p = LINE;
                    POST: if (fv_post > 0) begin cnt = fv_post; done_ph = 1'b1; end else p = VBL;
                    VBL:  if (vblank  > 0) begin cnt = vblank;  done_ph = 1'b1; end
                          else begin
                              f = f + 1; frames_done = frames_done + 1; base = base + w * h;
                              if (f >= nfr) begin p = IDLE; done_ph = 1'b1; end
                              else begin r = 0; p = PRE; end
                          end
                    default: begin p = IDLE; done_ph = 1'b1; end
                endcase
            end
            st = p;
        end
    endtask

    // drive the outputs for the current phase (called after each phase step)
    task drive;
        begin
            fval <= (st == PRE) || (st == LINE) || (st == HBL) || (st == POST);
            lval <= (st == LINE);
            if (st == LINE) data <= mem[base + r * w + (w - cnt)];
        end
    endtask

    always @(posedge clk) begin
        start_d <= start;
        if (start && !start_d) begin
            w = 0; h = 0; nfr = 0; nread = 0;
            hdr[0] = 32'd0;
            fd = $fopen(fname, "rb");
            if (fd != 0) begin
                nread = $fread(hdr, fd, 0, HDR);
                w = hdr[1]; h = hdr[2]; nfr = hdr[3]; fv_pre = hdr[4]; hblank = hdr[5];
                fv_post = hdr[6]; vblank = hdr[7]; lead = hdr[8];
                // read the pixels only if the header is sane and they fit
                // (divisions, so that no product of header fields can overflow)
                if (nread == 4 * HDR && hdr[0] == 32'h55424942 && w >= 1 && h >= 1
                    && nfr >= 1 && w <= NPIX && h <= NPIX / w && nfr <= NPIX / (w * h)) begin
                    nread = $fread(mem, fd, 0, nfr * w * h);
                    if ($fgetc(fd) != -1) nread = -1;   // bytes after the last pixel
                end else
                    nread = -1;
                $fclose(fd);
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
                f = 0; r = 0;
                first_cycle <= cycle + 1 + lead;
                if (lead > 0) begin st = LEAD; cnt = lead; end
                else next_phase(PRE);
                drive;
            end
        end else if (st != IDLE) begin
            cnt = cnt - 1;
            if (cnt == 0) begin
                case (st)
                    LEAD: next_phase(PRE);
                    PRE:  next_phase(LINE);
                    LINE: begin
                              r = r + 1;
                              if (r >= h) next_phase(POST); else next_phase(HBL);
                          end
                    HBL:  next_phase(LINE);
                    POST: next_phase(VBL);
                    VBL:  begin
                              f = f + 1; frames_done = frames_done + 1; base = base + w * h;
                              if (f >= nfr) st = IDLE;
                              else begin r = 0; next_phase(PRE); end
                          end
                    default: st = IDLE;
                endcase
            end
            drive;
            if (st == IDLE) busy <= 1'b0;
        end
    end
endmodule
