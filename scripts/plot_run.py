#!/usr/bin/env python3
"""Plots of one beamguide run folder (timeseries.csv -> PNG files in the folder).

error.png: true beam offset along the flexible axis (y) and along link 2 (x)
against time, with the 0.12 mm settling band; speed_ref.png: the joint speed
references (the paper's Figs. 6 and 9 show joint 2's). Both shade the phases
of a loss (lost, predicting, heading to target, searching, reacquiring, safe
stop). path.png, when the beam was lost: the beam, the tip and the recovery
law's reference on the work plane.
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from timeseries import read_timeseries  # noqa: E402  (scripts/timeseries.py)


# the phases of a loss (events.csv has each switch), one shade each
PHASE_COLORS = {
    "lost": "0.75",
    "predicting": "#cfe3f7",
    "heading_to_target": "#fde2c4",
    "searching": "#f7cfd8",
    "reacquiring": "#d5efd0",
    "safe_stop": "0.6",
}



def finish(fig, ax, folder, name, legend="upper right"):
    """Legend, grid and layout of a run figure; written into the run folder."""
    ax.legend(loc=legend)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(Path(folder) / name, dpi=110)
    plt.close(fig)

def shade_modes(ax, c):
    """A coloured background for every phase in which the beam was not tracked."""
    t, mode = c["time_s"], c["mode"]
    start, current, seen = None, None, set()
    for i, m in enumerate(list(mode) + ["tracking"]):
        if m != current:
            if current in PHASE_COLORS and start is not None:
                end = t[min(i, len(t) - 1)]
                label = None if current in seen else current.replace("_", " ")
                ax.axvspan(start, end, color=PHASE_COLORS[current], zorder=0, label=label)
                seen.add(current)
            start, current = (t[i] if i < len(t) else None), m


def main(folder):
    c = read_timeseries(folder)
    if not c:
        print(f"plot_run: {folder}/timeseries.csv is empty", file=sys.stderr)
        return 1
    t = c["time_s"]
    fig, ax = plt.subplots(figsize=(8, 4.2))
    shade_modes(ax, c)
    ax.plot(t, c["true_y_mm"], lw=1.0, label="flexible axis (y)")
    ax.plot(t, c["true_x_mm"], lw=1.0, label="along link 2 (x)")
    for b in (0.12, -0.12):
        ax.axhline(b, color="k", ls=":", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("tip error (mm)")
    ax.set_title(f"{Path(folder).name}: beam offset on the detector (shaded: beam not tracked)")
    finish(fig, ax, folder, "error.png", legend="upper right")

    fig, ax = plt.subplots(figsize=(8, 3.6))
    shade_modes(ax, c)
    ax.plot(t, c["qd2_motion_rad_s"], lw=1.0, label="joint 2 (no dither)")
    ax.plot(t, c["qd1_motion_rad_s"], lw=1.0, label="joint 1 (no dither)", alpha=0.7)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed reference (rad/s)")
    ax.set_title(f"{Path(folder).name}: joint speed references")
    finish(fig, ax, folder, "speed_ref.png", legend="upper right")

    if "ref_x_m" in c and any(m in PHASE_COLORS for m in c["mode"]):
        fig, ax = plt.subplots(figsize=(6, 6))
        mm = lambda k: [1e3 * x for x in c[k]]  # noqa: E731
        ax.plot(mm("beam_x_m"), mm("beam_y_m"), lw=1.0, label="beam")
        ax.plot(mm("tip_x_m"), mm("tip_y_m"), lw=1.0, label="tip")
        ax.plot(mm("ref_x_m"), mm("ref_y_m"), lw=0.8, ls="--", label="recovery reference")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        ax.set_title(f"{Path(folder).name}: on the work plane")
        finish(fig, ax, folder, "path.png", legend="best")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_run.py RUN_FOLDER", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
