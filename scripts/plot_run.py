#!/usr/bin/env python3
"""Plots of one beamguide run folder (timeseries.csv -> PNG files in the folder).

error.png: true beam offset along the flexible axis (y) and along link 2 (x)
against time, with the 0.12 mm settling band; speed_ref.png: the joint speed
references (the paper's Figs. 6 and 9 show joint 2's).
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from timeseries import read_timeseries  # noqa: E402  (scripts/timeseries.py)


def shade_modes(ax, c):
    """Grey background wherever the controller was not tracking the beam."""
    t, mode = c["time_s"], c["mode"]
    start = None
    for i, m in enumerate(mode):
        off = m not in ("tracking", "joint")
        if off and start is None:
            start = t[i]
        if (not off or i == len(mode) - 1) and start is not None:
            ax.axvspan(start, t[i], color="0.9", zorder=0)
            start = None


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
    ax.set_title(f"{Path(folder).name}: beam offset on the detector (grey: beam not tracked)")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(Path(folder) / "error.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 3.6))
    shade_modes(ax, c)
    ax.plot(t, c["qd2_motion_rad_s"], lw=1.0, label="joint 2 (no dither)")
    ax.plot(t, c["qd1_motion_rad_s"], lw=1.0, label="joint 1 (no dither)", alpha=0.7)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed reference (rad/s)")
    ax.set_title(f"{Path(folder).name}: joint speed references")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(Path(folder) / "speed_ref.png", dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: plot_run.py RUN_FOLDER", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
