"""Reading a run folder's timeseries.csv for the plotting scripts.

The file is in SI units (its columns are declared once, in
sim/loop/timeseries.cc). Columns come back as lists (numbers as floats,
`mode` and `meas_status` as text), plus millimetre views of the offsets for
the figures (`true_y_mm` from `true_y_m`, ...), which exist only here.
"""
import csv
from pathlib import Path

TEXT_COLUMNS = ("mode", "meas_status")
MM_VIEWS = ("true_x_m", "true_y_m", "meas_x_m", "meas_y_m", "deflection_m")


def read_timeseries(folder):
    """Columns of FOLDER/timeseries.csv; {} when it holds no rows."""
    with open(Path(folder) / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    c = {k: [r[k] if k in TEXT_COLUMNS else float(r[k]) for r in rows] for k in rows[0]}
    for name in MM_VIEWS:
        if name in c:
            c[name[:-2] + "_mm"] = [1e3 * x for x in c[name]]
    return c
