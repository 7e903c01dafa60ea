"""An X or Z value that reaches a stream monitor on Icarus is flagged in its record (flag bit
2) and tb/capture.py refuses the file at that sample ("X or Z"), on the path the benches use
(the project's VPI module, tb/hdl/icarus_vpi.c, -DUBIBOT_ICARUS_VPI): both the 12-bit monitor
and a 100-bit one (a record monitor's width), X and Z on the data, on y and on sof. The files
are also compared byte for byte with the records computed here from what Python drove (X and
Z written as 0, as $fwrite "%u" writes them), which holds a stray eol (flag bit 3) too.
Verilator is two-state: no X reaches it."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from tb.capture import CaptureError, read_capture, record_bytes
from tb.runner import TB, hdl, run, selected_simulators
from tb.selftest.test_monitor_x import SAMPLES

SOURCES = hdl("clk_gen", "stream_monitor") + [TB / "selftest" / "tb_monitor_x.v"]


def _bits(v) -> tuple[int, bool]:
    """(value with X / Z bits as 0, whether any bit was X or Z)."""
    if isinstance(v, str):
        return int("".join(c if c in "01" else "0" for c in v), 2), any(c not in "01" for c in v)
    return v, False


def expected(clocks: list[int], data_i: int, bits: int) -> tuple[bytes, list[int]]:
    """The monitor's file, and the numbers of its records with flag bit 2."""
    nb = record_bytes(bits)
    dp = nb * 8 - 72
    out, flagged, k = b"", [], 0
    for smp, c in zip(SAMPLES, clocks):
        if smp is None:
            continue
        (v, _), (s, xs), (e, xe), (x, xx), (y, xy) = (_bits(f) for f in smp[:5])
        d, xd = _bits(smp[data_i])
        if v:
            flags = 0
        elif s or e:
            flags = 8                              # stray: sof / eol without valid
        else:
            continue
        bad = xs or xe or xx or xy or xd
        flags |= s | (e << 1) | (int(bad) << 2)
        if bad:
            flagged.append(k)
        k += 1
        rec = (c << (dp + 40)) | (flags << (dp + 32)) | (y << (dp + 16)) | (x << dp) | d
        out += rec.to_bytes(nb, "little")
    return out, flagged


@pytest.mark.skipif("icarus" not in selected_simulators(), reason="Icarus only (SIM)")
def test_x_or_z_reaching_a_monitor_is_flagged_on_icarus(tmp_path):
    rdir = run("icarus", "tb_monitor_x", SOURCES, "tb.selftest.test_monitor_x", name="monitor_x",
               plusargs=["+mon_a=mon_a.bin", "+mon_b=mon_b.bin"])
    clocks = json.loads((Path(rdir) / "driven.json").read_text())
    for f, data_i, bits, first in (("mon_a.bin", 5, 12, 2), ("mon_b.bin", 6, 100, 3)):
        want, flagged = expected(clocks, data_i, bits)
        got = (Path(rdir) / f).read_bytes()
        assert flagged[0] == first and len(flagged) == 3, flagged
        assert got == want, f"{f}: {len(got)} bytes, expected {len(want)}"
        # the reader refuses a stray record before it looks for X: the file up to that record
        # (flag bit 3, the SAMPLES' eol without valid) has the X error, the whole file the other
        nb = record_bytes(bits)
        stray = next(k for k in range(len(got) // nb) if got[k * nb + nb - 5] & 8)
        head = tmp_path / f
        head.write_bytes(got[:stray * nb])
        with pytest.raises(CaptureError, match=rf"sample {first} \(clock \d+\) has X or Z"):
            read_capture(head, bits)
        with pytest.raises(CaptureError, match=r"eol high while valid is low"):
            read_capture(Path(rdir) / f, bits)


def test_vpi_module_is_rebuilt_when_its_source_changes(tmp_path, monkeypatch):
    """Built once per source (the file is named by the source's digest), again after a change."""
    import tb.icarus_vpi as iv
    first = iv.vpi_module(tmp_path)
    stamp = first.stat().st_mtime_ns
    assert iv.vpi_module(tmp_path) == first and first.stat().st_mtime_ns == stamp
    changed = tmp_path / "icarus_vpi.c"
    changed.write_text(iv.SOURCE.read_text() + "/* changed */\n")
    monkeypatch.setattr(iv, "SOURCE", changed)
    second = iv.vpi_module(tmp_path)
    assert second != first and second.exists() and second.parent == first.parent


def test_vpi_module_without_its_builder_says_how_to_install(tmp_path, monkeypatch):
    import shutil
    import tb.icarus_vpi as iv
    from tb.runner import SimulatorMissing
    which = shutil.which
    monkeypatch.setattr(iv.shutil, "which",
                        lambda name: None if name == "iverilog-vpi" else which(name))
    with pytest.raises(SimulatorMissing, match="iverilog-vpi.*apt-get install iverilog"):
        iv.vpi_module(tmp_path)
