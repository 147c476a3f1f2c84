"""beamguide.bench: Python detectors scored beside built-ins, the table `beamguide bench` gives."""
import subprocess

import pytest

import beamguide

SWEEP = """seed: 7
frames_per_condition: 10
range_px: 6
renderer: {camera: {width_px: 48, height_px: 40}, read_noise_e: 4}
sweep: {spot_sigma_px: [1.5], signal_e: [400, 4000], background_e_per_px: [10], read_noise_e: [4]}
"""
TIMINGS = ("us_per_frame", "us_per_frame_median")


@pytest.fixture(scope="module")
def dataset(cli, tmp_path_factory):
    folder = tmp_path_factory.mktemp("bench")
    (folder / "sweep.yaml").write_text(SWEEP)
    subprocess.run([cli, "record", "--scenario", str(folder / "sweep.yaml"), "--out", str(folder / "ds"),
                    "--format", "raw"], check=True, capture_output=True)
    return folder / "ds"


def cog_as_the_bench_builds_it(dataset):
    info = beamguide.open_frames(dataset).info
    params = {"gain_e_per_adu": info["gain_e_per_adu"], "offset_adu": info["black_level_adu"],
              "read_noise_e": info["read_noise_e"]}
    return beamguide.Detector("cog", params, {"width_px": 48, "height_px": 40}, info["bit_depth"])


def without(row, keys):
    return {k: v for k, v in row.items() if k not in keys and k != "detector"}


def test_a_python_detector_scores_as_the_builtin_it_wraps(dataset, cli, tmp_path):
    det = cog_as_the_bench_builds_it(dataset)
    table = beamguide.bench({"mine": det.detect, "cog": "cog"}, dataset=dataset)
    mine = [r for r in table.rows if r["detector"] == "mine"]
    cog = [r for r in table.rows if r["detector"] == "cog"]
    assert len(mine) == len(cog) == 2
    # NaN != NaN: compare the text of the numbers
    assert [repr(without(r, TIMINGS)) for r in mine] == [repr(without(r, TIMINGS)) for r in cog]
    assert all(r["us_per_frame"] > 0 for r in mine)
    # and the tool's own table for cog, cell for cell but the timings
    subprocess.run([cli, "bench", "--dataset", str(dataset), "--detectors", "cog", "--no-plots", "--quiet",
                    "--out", str(tmp_path / "tool")], check=True, capture_output=True)
    tool = beamguide.BenchTable("", (tmp_path / "tool/bench.csv").read_text())
    assert [repr(without(r, TIMINGS)) for r in tool.rows] == [repr(without(r, TIMINGS)) for r in cog]
    assert "| mine | c000 |" in table.markdown


def test_a_tuple_answer_counts_and_a_never_finding_detector_scores_zero(dataset):
    table = beamguide.bench({"never": lambda image: (False, 0.0, 0.0),
                             "centre": lambda image: (True, 23.5, 19.5)}, dataset=dataset)
    never = [r for r in table.rows if r["detector"] == "never"]
    assert [r["detection_rate"] for r in never] == [0.0, 0.0]
    assert all(r["frames"] == 10 for r in table.rows)
    # the image centre is within 3 px of only some of the true centres (+-6 px): the rest are false detections
    centre = [r for r in table.rows if r["detector"] == "centre"]
    assert sum(r["false_detections"] for r in centre) > 0


def test_bad_detectors_and_answers_are_config_errors(dataset):
    with pytest.raises(beamguide.ConfigError, match="keeps its own name"):
        beamguide.bench({"mine": "cog"}, dataset=dataset)
    with pytest.raises(beamguide.ConfigError, match="neither"):
        beamguide.bench({"mine": 3}, dataset=dataset)
    with pytest.raises(beamguide.ConfigError, match="detector 'bad' on frame 0: expected"):
        beamguide.bench({"bad": lambda image: 1.0}, dataset=dataset)
    with pytest.raises(beamguide.ConfigError, match="non-finite"):
        beamguide.bench({"bad": lambda image: (True, float("nan"), 1.0)}, dataset=dataset)
    with pytest.raises(beamguide.ConfigError, match="no 'v_px'"):
        beamguide.bench({"bad": lambda image: {"found": True, "u_px": 1.0}}, dataset=dataset)
    with pytest.raises(beamguide.ConfigError):
        beamguide.bench({"cogx": "cogx"}, dataset=dataset)


def test_an_exception_in_the_detector_reaches_the_caller(dataset):
    def broken(image):
        raise RuntimeError("my detector broke")

    with pytest.raises(RuntimeError, match="my detector broke"):
        beamguide.bench({"broken": broken}, dataset=dataset)
