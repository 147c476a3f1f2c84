"""beamguide from Python: spot detectors, the Cramer-Rao bound, the camera
renderer, datasets and the closed loop of Koren & Shoham (1987), on numpy arrays.

    import numpy as np, beamguide
    image, truth = beamguide.render(63.3, 64.8, seed=7)       # uint16 frame + its truth
    m = beamguide.detect(image, "gauss-mle")                  # dict: found, u_px, v_px, ...
    print(m["u_px"] - truth["u_px"], m["v_px"] - truth["v_px"])

    table = beamguide.bench({"mine": my_fn, "cog": "cog"}, dataset="benchmark-v1")  # bench's table

Errors are beamguide.ConfigError (a ValueError) and beamguide.InputError (an
OSError), carrying the one-line message the command-line tool prints.
"""
import csv
import io
import json

import numpy as np

from ._core import (ConfigError, Detector, Frames, InputError, __version__, crlb, detector_names,
                    render, revision)
from . import _core

__all__ = ["BenchTable", "ConfigError", "InputError", "Detector", "Frames", "RunResult", "bench", "crlb", "detect",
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


def bench(detectors, dataset, threads=2, exact_crlb=False):
    """Benchmarks detectors on a dataset with truth (e.g. `beamguide record
    --preset benchmark-v1`): the same table as `beamguide bench`.

    `detectors` maps names to either a built-in detector's name ("cog") or a
    function fn(image: numpy array) -> (found, u_px, v_px), or a dict with
    found, u_px, v_px and optionally cov_uu_px2, cov_uv_px2, cov_vv_px2,
    signal (Detector.detect's dict is one). Functions are called on every frame
    in the dataset's order; their us_per_frame is the time of one call from the
    C++ side (the frame's array view, the call, reading the answer).
    """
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
    raw = _core._bench(str(dataset), python, builtins, int(threads), bool(exact_crlb))
    return BenchTable(raw["markdown"], raw["csv"])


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


def run(scenario, set=None, out=None):  # noqa: A002 (named like the CLI's --set)
    """Runs a scenario file; `set` is a dict of --set overrides ({"controller.follower.kp_y_per_s": 15}).

    With `out`, the run folder (config.yaml, timeseries.csv, events.csv,
    metrics.json; no plots) is written there as well.
    """
    overrides = [_override(k, v) for k, v in (set or {}).items()]
    raw = _core._run_scenario(str(scenario), overrides, None if out is None else str(out))
    events = [dict(time_s=float(r["time_s"]), kind=r["kind"], detail=r["detail"])
              for r in csv.DictReader(io.StringIO(raw["events_csv"]))]
    return RunResult(json.loads(raw["metrics_json"]), _columns(raw["timeseries_csv"]), events)
