"""Datasets and the closed loop through the Python module, against the C++ tool."""
import json
import subprocess

import numpy as np
import pytest

import beamguide

# metrics that depend on the machine, not on the simulation
MACHINE_KEYS = {"realtime_factor", "timing_s"}


def test_real_frames_as_numpy(source_dir):
    frames = beamguide.open_frames(source_dir / "data/samples/realdata/fokuspokus-real1")
    assert frames.info["kind"] == "images"
    images = [(img, rec) for img, rec in frames]
    assert len(images) == 25
    for img, rec in images:
        assert img.shape == (180, 260) and img.dtype == np.uint8
        assert rec["truth"] is None and rec["file"].endswith(".png")


def test_missing_source_is_an_input_error(tmp_path):
    with pytest.raises(beamguide.InputError, match="nothing"):
        beamguide.open_frames(tmp_path / "nothing")


def strip(metrics):
    return {k: v for k, v in metrics.items() if k not in MACHINE_KEYS}


def test_run_gives_the_tools_metrics_and_timeseries(cli, source_dir, tmp_path):
    scenario = source_dir / "sim/loop/scenarios/impulse_endpoint.yaml"
    sets = {"duration_s": 1.5, "seed": 17}
    subprocess.run([cli, "run", str(scenario), "--out", str(tmp_path / "cli"), "--no-plots", "--quiet"]
                   + sum((["--set", f"{k}={v}"] for k, v in sets.items()), []), check=True)
    tool = json.loads((tmp_path / "cli/metrics.json").read_text())
    r = beamguide.run(scenario, set=sets, out=tmp_path / "py")
    assert strip(r.metrics) == strip(tool)
    # the time series are the tool's columns, as numpy
    ts = r.timeseries
    assert ts["time_s"].shape[0] > 500 and ts["time_s"][-1] == pytest.approx(1.5, abs=2e-3)
    assert (tmp_path / "py/timeseries.csv").read_text() == (tmp_path / "cli/timeseries.csv").read_text()
    # physics, not only bytes: the impulse at 0.5 s decays under endpoint control
    # inside the paper's 0.12 mm band well before its 0.75 s
    peak = 1e3 * np.abs(ts["true_y_m"]).max()
    late = 1e3 * np.abs(ts["true_y_m"][ts["time_s"] > 1.25]).max()
    assert late < 0.12 < peak and r.metrics["settle_time_s"] < 0.75


def test_run_errors_name_the_key(source_dir):
    scenario = source_dir / "sim/loop/scenarios/impulse_endpoint.yaml"
    with pytest.raises(beamguide.ConfigError, match="no_such_key"):
        beamguide.run(scenario, set={"no_such_key": 1})
    with pytest.raises(beamguide.InputError):
        beamguide.run(source_dir / "no/such/scenario.yaml")
