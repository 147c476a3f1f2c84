"""Reading a run folder's timeseries.csv for the plotting scripts.

Columns come back as lists (numbers as floats, `mode` and `meas_status` as
text), plus the derived `qd1_motion_rad_s` and `qd2_motion_rad_s`: the joint
speed references without the zero-mean stiction dither, i.e. the motion the controller asked
for (the paper's Figs. 6, 9 and 10 show that).
"""
import csv
from pathlib import Path

TEXT_COLUMNS = ("mode", "meas_status")


def read_timeseries(folder):
    """Columns of FOLDER/timeseries.csv; {} when it holds no rows."""
    with open(Path(folder) / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    c = {k: [r[k] if k in TEXT_COLUMNS else float(r[k]) for r in rows] for k in rows[0]}
    for j in ("qd1", "qd2"):
        dither = c.get(j + "_dither_rad_s", [0.0] * len(rows))
        c[j + "_motion_rad_s"] = [q - d for q, d in zip(c[j + "_ref_rad_s"], dither)]
    return c
