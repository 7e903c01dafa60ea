// pixel_fifo -- a first-in first-out buffer of pixels with a registered read: it holds a
// stream's samples (e.g. the RGB of the pixels whose marks a core has not given yet) until
// the core downstream asks for them in the same order.
//
//   push: on a rising edge with s_valid = 1, s_data is stored (raster order)
//   pop:  on a rising edge with rd_i = 1, the oldest stored sample is read; it is on
//         rd_data_o from that edge on (registered read: one clock after rd_i), until the
//         next pop. A push and a pop may fall on the same clock.
//   err_o (sticky until rst): a push into a full buffer or a pop from an empty one
//
// Ports: clk, rst (synchronous: empties the buffer, clears err_o; the RAM is not cleared);
// s_valid, s_data (DATA_W); rd_i; rd_data_o (DATA_W); err_o.
// Parameters: DATA_W (bits per sample), DEPTH_W (log2 of the samples held, 1..20).
// Resources: one simple dual-port RAM of 2**DEPTH_W x DATA_W bits, two counters.
`default_nettype none
module pixel_fifo #(
    parameter integer DATA_W  = 36,   // bits per sample
    parameter integer DEPTH_W = 8     // log2 of the samples held
) (
    input  wire              clk,
    input  wire              rst,
    input  wire              s_valid,
    input  wire [DATA_W-1:0] s_data,
    input  wire              rd_i,
    output reg  [DATA_W-1:0] rd_data_o,
    output reg               err_o
);
    generate
        if (DEPTH_W < 1 || DEPTH_W > 20) begin : g_bad_depth
            pixel_fifo_depth_w_must_be_1_to_20 u_depth_error ();
        end
    endgenerate

    localparam [DEPTH_W:0] FULL = 1 << DEPTH_W;
    reg  [DATA_W-1:0]  mem_q [0:(1 << DEPTH_W)-1];
    reg  [DEPTH_W-1:0] wa_q, ra_q;
    reg  [DEPTH_W:0]   fill_q;           // samples held
    wire               push = s_valid & (fill_q != FULL);
    wire               pop  = rd_i & (fill_q != {(DEPTH_W + 1){1'b0}});

    always @(posedge clk) begin
        if (push) mem_q[wa_q] <= s_data;
    end
    always @(posedge clk) begin
        if (pop) rd_data_o <= mem_q[ra_q];
    end
    always @(posedge clk) begin
        if (push) wa_q <= wa_q + 1'b1;
        if (pop) ra_q <= ra_q + 1'b1;
        fill_q <= fill_q + {{DEPTH_W{1'b0}}, push} - {{DEPTH_W{1'b0}}, pop};
        if ((s_valid & ~push) | (rd_i & ~pop)) err_o <= 1'b1;
        if (rst) begin
            wa_q   <= {DEPTH_W{1'b0}};
            ra_q   <= {DEPTH_W{1'b0}};
            fill_q <= {(DEPTH_W + 1){1'b0}};
            err_o  <= 1'b0;
        end
    end
endmodule
`resetall
