"""beamguide from Python: spot detectors, the Cramer-Rao bound, the camera
renderer, datasets and the closed loop of Koren & Shoham (1987), on numpy arrays.

    import numpy as np, beamguide
    image, truth = beamguide.render(63.3, 64.8, seed=7)       # uint16 frame + its truth
    m = beamguide.detect(image, "gauss-mle")                  # dict: found, u_px, v_px, ...
    print(m["u_px"] - truth["u_px"], m["v_px"] - truth["v_px"])

    table = beamguide.bench({"mine": my_fn, "cog": "cog"}, dataset="benchmark-v1")  # bench's table
    table = beamguide.bench({"mine": my_fn, "cog": "cog"}, synthetic=True, out="results/mine")  # + plots
    r = beamguide.run("impulse_endpoint.yaml", detector=my_fn)   # the closed loop with my_fn in it

Errors are beamguide.ConfigError (a ValueError), beamguide.InputError (an
OSError) and beamguide.OutputError (an InputError), carrying the one-line
message the command-line tool prints; a Python detector that raises gives
beamguide.DetectorError (a RuntimeError naming the frame; __cause__ is its error).
"""
import csv
import io
import json
import os

import numpy as np

from ._core import (ConfigError, Detector, DetectorError, Frames, InputError, OutputError, __version__, crlb,
                    detector_names, render, revision)
from . import _core

__all__ = ["BenchTable", "ConfigError", "InputError", "OutputError", "Detector", "DetectorError", "Frames", "RunResult", "bench", "crlb", "detect",
           "detector_names", "open_frames", "render", "run", "timeseries_columns", "__version__", "revision"]


def detect(image, name="cog", params=None, camera=None, bit_depth=0):
    """Measures the spot with detector `name` (params: a dict of its keys).

    A 2-D array gives one measurement dict; a 3-D (frames, height, width)
    array gives a dict of numpy arrays, the frames measured in order with the
    detector's tracking carried from one to the next. For many calls, build a
    Detector once: it keeps its state and skips the factory.
    """
    detector = Detector(name, params, camera, bit_depth)
    array = np.asarray(image)
    if array.ndim == 3:
        return detector.detect_batch(array)
    return detector.detect(array)


class BenchTable:
    """The table of `beamguide bench`: markdown and csv text, and rows (a list of
    dicts: detector, condition, the condition's values, frames, bias_u_px, ...;
    numbers as floats, NaN where the tool leaves a cell empty)."""

    def __init__(self, markdown, csv_text):
        self.markdown = markdown
        self.csv = csv_text
        self.rows = []
        for row in csv.DictReader(io.StringIO(csv_text)):
            self.rows.append({k: (v if k in ("detector", "condition") else float(v) if v else float("nan"))
                              for k, v in row.items()})

    def __repr__(self):
        return self.markdown


def bench(detectors, dataset=None, synthetic=None, threads=0, seed=None, frames=None, detector_config=None,
          out=None, no_plots=False, skip_bad_frames=False, exact_crlb=False):
    """Benchmarks detectors as `beamguide bench` does, on a dataset with truth
    (e.g. `beamguide record --preset benchmark-v1`) or on a synthetic sweep
    rendered in memory: the same table, and with `out` the same folder
    (bench.md, bench.csv, bench.json, errors.csv, timings.csv and the plots of
    scripts/plot_bench.py, unless no_plots).

    Exactly one of `dataset` (a dataset folder, image folder or video) and
    `synthetic`: a sweep file's path, a dict of its keys (`record`'s scenario:
    seed, frames_per_condition, range_px, renderer, sweep) or True for the
    standard sweep. `seed` and `frames` (per condition) override the sweep's,
    as --seed and --frames do; the frames are bench's, byte for byte.
    The other keywords are bench's options of the same names (threads=0: one
    per core; detector_config: detector name -> dict of its keys, built-ins only).

    `detectors` maps names to either a built-in detector's name ("cog") or a
    function fn(image: numpy array) -> (found, u_px, v_px), or a dict with
    found, u_px, v_px and optionally cov_uu_px2, cov_uv_px2, cov_vv_px2,
    signal (Detector.detect's dict is one). Functions are called on every frame
    in order, on a read-only view of it; their us_per_frame is the time of one
    call from the C++ side (the frame's array view, the call, reading the
    answer). A function that raises: DetectorError naming it and the frame.
    """
    if (dataset is None) == (synthetic is None or synthetic is False):
        raise ConfigError("bench: give dataset or synthetic, exactly one")
    python, builtins = [], []
    for name, d in detectors.items():
        if isinstance(d, str):
            if d != name:
                raise ConfigError(f"bench: detectors[{name!r}] = {d!r}: a built-in keeps its own name")
            builtins.append(d)
        elif callable(d):
            python.append((name, d))
        else:
            raise ConfigError(f"bench: detectors[{name!r}] is neither a detector name nor a function")
    if not detectors:
        raise ConfigError("bench: detectors lists no detector")
    if frames is not None and int(frames) < 1:
        raise ConfigError(f"bench: frames must be >= 1, got {frames}")
    raw = _core._bench(None if dataset is None else str(dataset),
                       None if synthetic is None else synthetic if isinstance(synthetic, (bool, dict)) else str(synthetic),
                       python, builtins, int(threads), bool(exact_crlb), -1 if seed is None else int(seed),
                       0 if frames is None else int(frames), detector_config, bool(skip_bad_frames),
                       None if out is None else str(out))
    if out is not None and not no_plots:
        _plot("plot_bench.py", out)
    return BenchTable(raw["markdown"], raw["csv"])


def _plot(script, folder):
    """Runs share/beamguide/scripts/<script> on `folder` with this interpreter,
    as the tool does (a missing script or matplotlib is a warning)."""
    import subprocess
    import sys
    import warnings
    path = os.path.join(_core._share_dir(), "scripts", script)
    if not _core._share_dir() or not os.path.exists(path):
        warnings.warn(f"beamguide: plots skipped ({path} missing)")
        return False
    done = subprocess.run([sys.executable, path, str(folder)], capture_output=True, text=True)
    if done.returncode != 0:
        warnings.warn(f"beamguide: {script} failed: {done.stderr.strip().splitlines()[-1:] or ''}")
        return False
    return True


def open_frames(path, skip_bad_frames=False):
    """A dataset, image folder / glob, single image or video as an iterator of (image, record)."""
    return Frames(str(path), skip_bad_frames)


class RunResult:
    """One closed-loop run: metrics (dict, as metrics.json), timeseries (column
    name -> numpy array, the columns of timeseries.csv) and events (list of dicts)."""

    def __init__(self, metrics, timeseries, events):
        self.metrics = metrics
        self.timeseries = timeseries
        self.events = events

    def __repr__(self):
        return "RunResult(%d samples, %d events, metrics: %s)" % (
            len(next(iter(self.timeseries.values()), [])), len(self.events), ", ".join(sorted(self.metrics)))


def timeseries_columns():
    """The time-series columns as the library declares them: a list of dicts
    with name, unit (SI; "" for a flag or a name), description and numeric."""
    return [dict(name=n, unit=u, description=d, numeric=num) for n, u, d, num in _core._timeseries_columns()]


def _columns(text):
    numeric = {c["name"]: c["numeric"] for c in timeseries_columns()}
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out = {}
    for k, name in enumerate(header):
        cells = [r[k] for r in body]
        out[name] = np.array([float(c) for c in cells], dtype=float) if numeric[name] else np.array(cells)
    return out


def _override(key, value):
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, float):
        text = repr(value)
    elif isinstance(value, (list, tuple)):
        text = "[" + ", ".join(_override("", v)[1:] for v in value) + "]"
    else:
        text = str(value)
    return key + "=" + text


def run(scenario, set=None, out=None, detector=None):  # noqa: A002 (named like the CLI's --set)
    """Runs a scenario file; `set` is a dict of --set overrides ({"controller.follower.kp_y_per_s": 15}).

    With `out`, the run folder (config.yaml, timeseries.csv, events.csv,
    metrics.json; no plots) is written there as well; the folder is checked
    before the run and written after it, so a failed run leaves it as it was.

    `detector`, a function fn(image) -> (found, u_px, v_px) or a dict (as for
    bench), is the camera's detector instead of the scenario's: it is called on
    every frame, in the loop's order, with a read-only view of the camera's
    buffer (copy it to keep it: the next frame is rendered into it). The
    outputs name it "python:<its __name__>". A function that raises stops the
    run with DetectorError naming the frame and its time; an answer that is
    not one is a ConfigError.
    """
    overrides = [_override(k, v) for k, v in (set or {}).items()]
    if detector is not None and not callable(detector):
        raise ConfigError("run: detector must be a function fn(image) -> (found, u_px, v_px)")
    name = getattr(detector, "__name__", type(detector).__name__) if detector is not None else ""
    raw = _core._run_scenario(str(scenario), overrides, None if out is None else str(out), detector, name)
    events = [dict(time_s=float(r["time_s"]), kind=r["kind"], detail=r["detail"])
              for r in csv.DictReader(io.StringIO(raw["events_csv"]))]
    return RunResult(json.loads(raw["metrics_json"]), _columns(raw["timeseries_csv"]), events)
