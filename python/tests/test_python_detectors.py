"""Python detectors in beamguide.bench over a synthetic sweep and in the closed loop (beamguide.run)."""
import json
import subprocess

import numpy as np
import pytest

import beamguide

SWEEP = {"seed": 7, "frames_per_condition": 12, "range_px": 6,
         "renderer": {"camera": {"width_px": 48, "height_px": 40}, "read_noise_e": 4},
         "sweep": {"spot_sigma_px": [1.5], "signal_e": [2000, 20000], "background_e_per_px": [10], "read_noise_e": [4]}}
SWEEP_YAML = """seed: 7
frames_per_condition: 12
range_px: 6
renderer: {camera: {width_px: 48, height_px: 40}, read_noise_e: 4}
sweep: {spot_sigma_px: [1.5], signal_e: [2000, 20000], background_e_per_px: [10], read_noise_e: [4]}
"""
TIMINGS = ("us_per_frame", "us_per_frame_median")


def centroid(image, half=6):
    """Centre of gravity in a window around the brightest pixel, the frame's median as background."""
    img = np.asarray(image, dtype=np.float64)
    background = np.median(img)
    v0, u0 = np.unravel_index(np.argmax(img), img.shape)
    if img[v0, u0] - background < 50:
        return (False, 0.0, 0.0)
    v1, v2 = max(v0 - half, 0), min(v0 + half + 1, img.shape[0])
    u1, u2 = max(u0 - half, 0), min(u0 + half + 1, img.shape[1])
    w = np.clip(img[v1:v2, u1:u2] - background, 0.0, None)
    s = w.sum()
    return (True, float(u1 + (w.sum(axis=0) @ np.arange(u2 - u1)) / s),
            float(v1 + (w.sum(axis=1) @ np.arange(v2 - v1)) / s))


def cells(rows, name):
    # NaN != NaN: compare the text of the numbers, without the timings
    return [repr({k: v for k, v in r.items() if k not in TIMINGS and k != "detector"})
            for r in rows if r["detector"] == name]


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweep") / "sweep.yaml"
    path.write_text(SWEEP_YAML)
    return path


def test_synthetic_bench_gives_the_tools_table_for_the_builtins(cli, sweep_file, tmp_path):
    table = beamguide.bench({"mine": centroid, "cog": "cog", "gauss-mle": "gauss-mle"}, synthetic=sweep_file,
                            seed=3, frames=8)
    subprocess.run([cli, "bench", "--synthetic", str(sweep_file), "--seed", "3", "--frames", "8",
                    "--detectors", "cog,gauss-mle", "--no-plots", "--quiet", "--out", str(tmp_path / "tool")],
                   check=True, capture_output=True)
    tool = beamguide.BenchTable("", (tmp_path / "tool/bench.csv").read_text())
    for name in ("cog", "gauss-mle"):
        assert len(cells(table.rows, name)) == 2
        assert cells(table.rows, name) == cells(tool.rows, name)
    assert [r["frames"] for r in table.rows if r["detector"] == "mine"] == [8.0, 8.0]
    # a dict of the sweep's keys is the same sweep as its file
    again = beamguide.bench({"cog": "cog"}, synthetic=SWEEP, seed=3, frames=8)
    assert cells(again.rows, "cog") == cells(tool.rows, "cog")
    # another seed, other frames
    other = beamguide.bench({"cog": "cog"}, synthetic=SWEEP, seed=4, frames=8)
    assert cells(other.rows, "cog") != cells(tool.rows, "cog")


def test_a_python_detector_sees_the_frames_the_builtins_see(sweep_file):
    # the built-in cog behind a Python function, configured as bench configures its cog
    _, sensor = beamguide.render(24.0, 20.0, params=SWEEP["renderer"])
    params = {"gain_e_per_adu": sensor["gain_e_per_adu"], "offset_adu": sensor["black_level_adu"], "read_noise_e": 4.0}
    det = beamguide.Detector("cog", params, {"width_px": 48, "height_px": 40}, sensor["bit_depth"])
    last = []

    def wrapped(image):
        if len(last) % 12 == 0:  # bench starts each condition (12 frames) with a fresh detector
            det.reset()
        last.append(image.flags.writeable)
        return det.detect(image)

    table = beamguide.bench({"py-cog": wrapped, "cog": "cog"}, synthetic=sweep_file)
    assert cells(table.rows, "py-cog") == cells(table.rows, "cog")
    assert len(last) == 24 and not any(last)  # every frame, each a read-only view


def test_a_python_detectors_rmse_is_near_the_bound_and_a_broken_one_fails_it():
    def broken(image):  # the centroid half a pixel off in u
        found, u, v = centroid(image)
        return (found, u + 0.5, v)

    table = beamguide.bench({"mine": centroid, "broken": broken}, synthetic=SWEEP)
    bright = {r["detector"]: r for r in table.rows if r["signal_e"] == 20000}
    # 20000 e-: the bound is 0.006 px; a windowed centroid reaches a few hundredths of a pixel
    assert bright["mine"]["detection_rate"] == 1.0
    assert bright["mine"]["rmse_px"] < 0.1
    assert bright["broken"]["rmse_px"] > 0.3
    assert abs(bright["broken"]["bias_u_px"] - bright["mine"]["bias_u_px"] - 0.5) < 1e-9


def test_bench_out_writes_the_tools_files_and_plots(tmp_path):
    out = tmp_path / "bench"
    table = beamguide.bench({"mine": centroid, "cog": "cog"}, synthetic=SWEEP, out=out)
    for name in ("bench.md", "bench.csv", "bench.json", "errors.csv", "timings.csv",
                 "rmse_vs_signal.png", "error_hist.png", "time_per_frame.png"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "bench.csv").read_text() == table.csv
    meta = json.loads((out / "bench.json").read_text())
    assert meta["detectors"] == ["mine", "cog"] and meta["frames"] == 24
    assert meta["source"] == "synthetic synthetic sweep (seed 7)"
    assert len((out / "errors.csv").read_text().splitlines()) == 1 + 2 * 24  # every frame of both found


def test_bench_needs_exactly_one_source(sweep_file):
    with pytest.raises(beamguide.ConfigError, match="exactly one"):
        beamguide.bench({"cog": "cog"})
    with pytest.raises(beamguide.ConfigError, match="exactly one"):
        beamguide.bench({"cog": "cog"}, dataset="x", synthetic=sweep_file)
    with pytest.raises(beamguide.ConfigError, match="'colour'"):
        beamguide.bench({"cog": "cog"}, synthetic=dict(SWEEP, colour="red"))
    with pytest.raises(beamguide.ConfigError, match="'cogx' is not a detector name"):
        beamguide.bench({"cog": "cog"}, synthetic=SWEEP, detector_config={"cogx": {}})


@pytest.fixture(scope="module")
def impulse(source_dir):
    return source_dir / "sim/loop/scenarios/impulse_endpoint.yaml"


@pytest.fixture(scope="module")
def builtin_cog_run(impulse):
    return beamguide.run(impulse)


def test_a_numpy_centroid_in_the_loop_settles_as_the_builtin_cog(impulse, builtin_cog_run, tmp_path):
    r = beamguide.run(impulse, detector=centroid, out=tmp_path / "run")
    cog = builtin_cog_run.metrics
    # measured: cog settles in 0.2456 s with 0.0024 mm final error; the centroid in 0.2456 s, 0.0024 mm
    assert cog["detector"] == "cog" and r.metrics["detector"] == "python:centroid"
    assert abs(cog["settle_time_s"] - 0.2456) < 0.005
    assert abs(r.metrics["settle_time_s"] - cog["settle_time_s"]) < 0.01
    assert r.metrics["final_error_mm"] < 0.01 and cog["final_error_mm"] < 0.01
    assert r.metrics["frames"] == cog["frames"] == 3750
    assert r.metrics["realtime_factor"] > 0
    assert set(r.timeseries) == set(builtin_cog_run.timeseries)
    assert json.loads((tmp_path / "run/metrics.json").read_text())["detector"] == "python:centroid"
    for name in ("config.yaml", "timeseries.csv", "events.csv"):
        assert (tmp_path / "run" / name).stat().st_size > 0


def test_a_detector_that_raises_stops_the_run_naming_the_frame(impulse, tmp_path):
    calls = []

    def broken(image):
        calls.append(1)
        if len(calls) == 4:
            raise RuntimeError("my detector broke")
        return centroid(image)

    out = tmp_path / "run"
    out.mkdir()
    (out / "notes.txt").write_text("kept")
    with pytest.raises(beamguide.DetectorError,
                       match=r"detector 'broken' on frame 3 \(t = 0\.00\d+ s\): RuntimeError: my detector broke") as e:
        beamguide.run(impulse, detector=broken, out=out)
    assert isinstance(e.value.__cause__, RuntimeError)
    assert len(calls) == 4
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]  # nothing half-written, nothing removed
    assert (out / "notes.txt").read_text() == "kept"


def test_a_garbage_answer_is_a_config_error_naming_the_frame(impulse):
    with pytest.raises(beamguide.ConfigError, match=r"detector 'garbage' on frame 0 \(t = .* s\): expected \(found, u_px, v_px\)"):
        beamguide.run(impulse, detector=_named("garbage", lambda image: "here"), set={"duration_s": 0.05})
    with pytest.raises(beamguide.ConfigError, match="on frame 0 .*unreadable answer"):
        beamguide.run(impulse, detector=_named("words", lambda image: {"found": True, "u_px": "left", "v_px": 1.0}),
                      set={"duration_s": 0.05})
    with pytest.raises(beamguide.ConfigError, match="non-finite"):
        beamguide.run(impulse, detector=lambda image: (True, float("nan"), 0.0), set={"duration_s": 0.05})
    with pytest.raises(beamguide.ConfigError, match="must be a function"):
        beamguide.run(impulse, detector=3)


def test_a_python_detector_needs_a_camera(source_dir):
    with pytest.raises(beamguide.ConfigError, match="needs sensor.type camera, not psd"):
        beamguide.run(source_dir / "sim/loop/scenarios/impulse_endpoint_psd.yaml", detector=centroid)


def test_a_detector_that_raises_in_bench_names_the_frame():
    def broken(image):
        raise ValueError("no")

    with pytest.raises(beamguide.DetectorError, match=r"detector 'broken' on frame 0: ValueError: no"):
        beamguide.bench({"broken": broken}, synthetic=SWEEP)


def _named(name, fn):
    fn.__name__ = name
    return fn
