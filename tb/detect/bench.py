"""The detection-chain bench (tb/detect/tb_detect.v on the video-pipeline kit): one place that
names its top and model for the tests (tests/test_detect.py) and the benchmark
(scripts/bench_demosaic.py --chain detect)."""
from __future__ import annotations

from models.colour_disc import ColourDisc
from models.demosaic import Demosaic
from models.noise_filter import NoiseFilter
from models.pipeline import Chain
from tb.kit import BenchTop

# the front (demosaic -> colour_disc -> noise_filter, with its taps) is one bench module,
# tb/detect/detect_front.v, which tb/track/tb_track.v holds too
FRONT_FILES = ("detect/detect_front.v",)
TOP = BenchTop("detect", rtl=("demosaic", "colour_disc", "noise_filter", "stream_window"),
               cam_rx=True, taps=("demosaic", "colour_disc"), tb_files=FRONT_FILES)
TIMING = {"hblank": 32, "fv_pre": 8, "fv_post": 8}


def chain(mode: str = "adaptive") -> Chain:
    """camera -> cam_rx (the harness's) -> linear GRBG demosaic -> colour_disc -> noise filter."""
    return Chain(Demosaic("GRBG", "linear"), ColourDisc(mode=mode),
                 NoiseFilter(("green", "blue")))
