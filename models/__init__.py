"""ubibot golden models: bit-exact numpy models of the RTL cores, the scene renderer and the
robot/room simulator. No cocotb import anywhere in this package."""
