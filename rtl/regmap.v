// regmap -- the runtime register file: a write port, a live bank and a frame-synchronous
// active (shadow) bank that drives the cores' settings ports.
//
// The register table, its addresses, field widths and defaults are models/regmap.py (TABLE),
// documented in docs/registers.md (generated from it); the bench passes DEFAULTS and MASKS
// from that table (models.regmap.hdl_defaults / hdl_masks), so the zeros below are
// placeholders, not settings.
//
//   write:  on a rising edge with wr_we_i = 1 and wr_addr_i < N_WORDS:
//               live[wr_addr_i] <= wr_data_i & MASKS[wr_addr_i]
//           (addresses >= N_WORDS are ignored; bits outside a register's field dropped)
//   frame:  on a rising edge with frame_i = 1:   active <= live   (the live bank before that
//           edge's write: a write on the frame clock itself lands in the next frame)
//   reset:  live <= DEFAULTS, active <= DEFAULTS
//   regs_o = active, word a at [a*DATA_W +: DATA_W]; live_o = live (the bank as written:
//   for a core that samples its settings on its own first pixel and holds them for its
//   frame, e.g. rtl/overlay.v in tb/overlay, and for a later read port)
//
//     wr_* --> live[N_WORDS] --(frame_i)--> active[N_WORDS] --> regs_o --> cores' ports
//
// Ports: clk, rst; wr_we_i, wr_addr_i (ADDR_W), wr_data_i (DATA_W); frame_i (the first
// pixel of a frame entering the chain, s_valid & s_sof); regs_o, live_o (N_WORDS x DATA_W).
// Parameters: ADDR_W, DATA_W (bits), N_WORDS (words held, <= 2**ADDR_W), DEFAULTS, MASKS
// (N_WORDS x DATA_W each). Latency: a write on clock c is in the live bank after edge c; it
// reaches regs_o at the first frame_i edge after c.
`default_nettype none
module regmap #(
    parameter integer                  ADDR_W   = 8,   // word address bits
    parameter integer                  DATA_W   = 32,  // bits per register
    parameter integer                  N_WORDS  = 4,   // registers held: addresses 0..N-1
    parameter [N_WORDS*DATA_W-1:0]     DEFAULTS = 0,   // reset image (models/regmap.py)
    parameter [N_WORDS*DATA_W-1:0]     MASKS    = 0    // implemented bits per register
) (
    input  wire                        clk,
    input  wire                        rst,
    input  wire                        wr_we_i,
    input  wire [ADDR_W-1:0]           wr_addr_i,
    input  wire [DATA_W-1:0]           wr_data_i,
    input  wire                        frame_i,
    output wire [N_WORDS*DATA_W-1:0]   regs_o,
    output wire [N_WORDS*DATA_W-1:0]   live_o
);
    generate
        if (N_WORDS < 1 || N_WORDS > (1 << ADDR_W)) begin : g_bad_words
            regmap_n_words_must_fit_the_address_space u_words_error ();
        end
    endgenerate

    // Simulator speed (Icarus): the banks are two vectors written by ONE clocked block that
    // does work only on a clock that can change them (a write, the frame load, reset). One
    // always block per word (N_WORDS of them, 76 in the chip) each woken on every edge cost
    // Icarus ~280k instructions a clock in the chip (scripts/icarus_clock_cost.py). The
    // logic is the per-word one: word a's write enable we[a], its masked data, the frame copy.
    reg  [N_WORDS*DATA_W-1:0] live_q;
    reg  [N_WORDS*DATA_W-1:0] active_q;
    wire [N_WORDS-1:0]        we;
    genvar a;
    generate
        for (a = 0; a < N_WORDS; a = a + 1) begin : g_word
            localparam [ADDR_W-1:0] ADDR = a;
            assign we[a] = wr_we_i && wr_addr_i == ADDR;
        end
    endgenerate
    integer i;
    always @(posedge clk) begin
        if (rst) begin
            live_q   <= DEFAULTS;
            active_q <= DEFAULTS;
        end else begin
            if (wr_we_i)
                for (i = 0; i < N_WORDS; i = i + 1)
                    if (we[i])
                        live_q[i*DATA_W +: DATA_W] <= wr_data_i & MASKS[i*DATA_W +: DATA_W];
            if (frame_i)
                active_q <= live_q;
        end
    end
    assign regs_o = active_q;
    assign live_o = live_q;
endmodule
`resetall
