"""cocotb bench of rtl/ppir.v (see test_ppir.py)."""
