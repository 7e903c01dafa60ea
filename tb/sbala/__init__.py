"""cocotb bench of rtl/sbala.v."""
