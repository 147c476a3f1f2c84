#!/usr/bin/env python3
"""Plots of a `beamguide bench` run.

Usage: plot_bench.py BENCH_DIR   (reads bench.json, errors.csv, timings.csv and, for
                                  frames without truth, agreement_frames.csv there)

Writes into BENCH_DIR:
  rmse_vs_signal.png  RMSE (px) against signal (photo-electrons) per detector, one
                      panel per combination of the other condition values, with the
                      Cramer-Rao bound as a dashed black curve
  error_hist.png      histograms of the u and v errors (measured - true) per detector
  time_per_frame.png  distribution of the Detect() time per frame per detector
  agreement.png       frames without truth: each detector's per-frame distance to the
                      iso11146 centre over its D4sigma diameter, and in px, with the
                      detection rate and repeatability
"""
import csv
import json
import math
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def finite(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x)


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_rmse(results, out):
    with_signal = [r for r in results if finite(r["condition"].get("signal_e"))
                   and (finite(r.get("rmse_px")) or finite(r.get("crlb_px")))]
    if not with_signal:
        return False
    other_keys = sorted({k for r in with_signal for k in r["condition"] if k not in ("signal_e", "id")})
    # only the keys that vary name the panels
    other_keys = [k for k in other_keys if len({r["condition"].get(k) for r in with_signal}) > 1] or other_keys[:0]

    def panel_key(r):
        return tuple((k, r["condition"].get(k)) for k in other_keys)

    panels = sorted({panel_key(r) for r in with_signal}, key=lambda p: [str(v) for _, v in p])
    panels = panels[:9]
    n = len(panels)
    cols = min(3, n)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.0 * rows), squeeze=False)
    detectors = sorted({r["detector"] for r in with_signal})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, pk in enumerate(panels):
        ax = axes[i // cols][i % cols]
        rs = [r for r in with_signal if panel_key(r) == pk]
        for j, d in enumerate(detectors):
            pts = sorted((r["condition"]["signal_e"], r["rmse_px"]) for r in rs
                         if r["detector"] == d and finite(r.get("rmse_px")))
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=colours[j % len(colours)],
                        label=d, markersize=4, linewidth=1.2)
        bound = {}
        for r in rs:
            if finite(r.get("crlb_px")):
                bound[r["condition"]["signal_e"]] = r["crlb_px"]
        if bound:
            xs = sorted(bound)
            ax.plot(xs, [bound[x] for x in xs], "k--", linewidth=2.0, label="CRLB")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("signal (photo-electrons)")
        ax.set_ylabel("RMSE per axis (px)")
        ax.set_title(", ".join(f"{k}={v:g}" for k, v in pk if v is not None) or "all conditions", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        if i == 0:
            ax.legend(fontsize=7)
    for i in range(n, rows * cols):
        axes[i // cols][i % cols].axis("off")
    fig.suptitle("Spot-centre RMSE against signal, with the Cramer-Rao bound")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rmse_vs_signal.png"), dpi=110)
    plt.close(fig)
    return True


def plot_errors(rows, out):
    errs = defaultdict(lambda: ([], []))
    for row in rows:
        try:
            du, dv = float(row["err_u_px"]), float(row["err_v_px"])
        except (KeyError, ValueError):
            continue
        errs[row["detector"]][0].append(du)
        errs[row["detector"]][1].append(dv)
    if not errs:
        return False
    detectors = sorted(errs)
    n = len(detectors)
    cols = min(4, n)
    nrows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.4 * nrows), squeeze=False)
    # a common range: the 99th percentile of |error| over all detectors
    allv = sorted(abs(x) for d in detectors for x in errs[d][0] + errs[d][1])
    lim = allv[int(0.99 * (len(allv) - 1))] if allv else 1.0
    lim = max(lim, 1e-3)
    bins = [(-lim + 2 * lim * k / 60) for k in range(61)]
    for i, d in enumerate(detectors):
        ax = axes[i // cols][i % cols]
        du, dv = errs[d]
        ax.hist([min(max(x, -lim), lim) for x in du], bins=bins, alpha=0.6, label="u")
        ax.hist([min(max(x, -lim), lim) for x in dv], bins=bins, alpha=0.6, label="v")
        ax.set_title(f"{d} ({len(du)} frames)", fontsize=9)
        ax.set_xlabel("measured - true (px)")
        ax.grid(True, alpha=0.3)
        if i == 0:
            ax.legend(fontsize=7)
    for i in range(n, nrows * cols):
        axes[i // cols][i % cols].axis("off")
    fig.suptitle("Error histograms, all conditions (clipped at the 99th percentile)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_hist.png"), dpi=110)
    plt.close(fig)
    return True


def plot_times(rows, results, out):
    times = defaultdict(list)
    for row in rows:
        try:
            times[row["detector"]].append(float(row["us"]))
        except (KeyError, ValueError):
            continue
    if not times:
        for r in results:
            if finite(r.get("us_per_frame")):
                times[r["detector"]].append(r["us_per_frame"])
    if not times:
        return False
    detectors = sorted(times, key=lambda d: sorted(times[d])[len(times[d]) // 2])
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(detectors) + 2), 4.2))
    ax.boxplot([times[d] for d in detectors], labels=detectors, showfliers=False, whis=(5, 95))
    med = [sorted(times[d])[len(times[d]) // 2] for d in detectors]
    for i, m in enumerate(med):
        ax.annotate(f"{m:.3g}", (i + 1, m), textcoords="offset points", xytext=(14, 0), fontsize=7)
    ax.set_yscale("log")
    ax.set_ylabel("Detect() time per frame (us)")
    ax.set_title("Time per frame (box: quartiles, whiskers: 5-95 %)")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    plt.setp(ax.get_xticklabels(), rotation=20, ha="right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_per_frame.png"), dpi=110)
    plt.close(fig)
    return True


def plot_agreement(rows, without_truth, out):
    dist = defaultdict(lambda: ([], []))
    order = []
    for row in rows:
        d = row["detector"]
        if d not in order:
            order.append(d)
        try:
            px, rel = float(row["distance_px"]), float(row["distance_d4sigma"])
        except (KeyError, ValueError):
            continue
        dist[d][0].append(rel)
        dist[d][1].append(px)
    if not dist:
        return False
    reference = (without_truth or {}).get("reference", "iso11146")
    summary = {r["detector"]: r for r in (without_truth or {}).get("results", [])}
    detectors = [d for d in order if d in dist and d != reference]
    if not detectors:
        return False

    def label(d):
        r = summary.get(d)
        if not r:
            return d
        rep = "repeatable" if r.get("repeatable") else "NOT repeatable"
        return f"{d}\n{100 * r['detection_rate']:.0f} % found\n{rep}"

    fig, axes = plt.subplots(1, 2, figsize=(max(9.0, 1.5 * len(detectors) + 3), 4.6))
    for ax, k, unit in ((axes[0], 0, "distance / D4sigma of " + reference), (axes[1], 1, "distance (px)")):
        data = [dist[d][k] for d in detectors]
        floor = 1e-4 if k == 0 else 1e-3  # identical centres would vanish on the log axis
        data = [[max(x, floor) for x in v] for v in data]
        ax.boxplot(data, labels=[label(d) for d in detectors], showfliers=False, whis=(0, 100))
        for i, v in enumerate(data):
            xs = [i + 1 + 0.12 * ((j % 5) - 2) / 2 for j in range(len(v))]
            ax.plot(xs, v, "o", markersize=3, alpha=0.5, color="C0")
        ax.set_yscale("log")
        ax.set_ylabel(unit)
        ax.grid(True, axis="y", which="both", alpha=0.3)
        plt.setp(ax.get_xticklabels(), fontsize=7)
    axes[0].axhline(0.05, color="k", linestyle="--", linewidth=1.0, label="5 % of D4sigma")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"Frames without truth: distance to the {reference} centre per frame "
                 "(box: quartiles, whiskers: min-max)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "agreement.png"), dpi=110)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    with open(os.path.join(out, "bench.json")) as f:
        bench = json.load(f)
    results = bench["results"]
    made = []
    if plot_rmse(results, out):
        made.append("rmse_vs_signal.png")
    if plot_errors(read_csv(os.path.join(out, "errors.csv")), out):
        made.append("error_hist.png")
    if plot_times(read_csv(os.path.join(out, "timings.csv")), results, out):
        made.append("time_per_frame.png")
    if plot_agreement(read_csv(os.path.join(out, "agreement_frames.csv")), bench.get("without_truth"), out):
        made.append("agreement.png")
    print("plot_bench: wrote " + (", ".join(made) if made else "nothing (no data)"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
