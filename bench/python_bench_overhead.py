#!/usr/bin/env python3
"""Per-call cost of a Python detector in beamguide.bench against the built-in it wraps.

Usage: beamguide record --preset benchmark-v1 --out DATASET
       PYTHONPATH=build/release/python python3 bench/python_bench_overhead.py DATASET
bench calls every Python detector back from C++ on every frame and times each
call (the frame's array view, the call, reading the answer). "noop" answers
without looking at the frame: its time is the bare cost of a call back into
Python. "py-cog" is the C++ cog behind beamguide.Detector.detect: its time
minus the built-in cog's is what wrapping a detector in Python adds.
Figures are medians over the conditions' per-frame medians, best of 5 runs.
"""
import statistics
import sys

import beamguide


def median_us(table, name):
    return statistics.median(r["us_per_frame_median"] for r in table.rows if r["detector"] == name)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    dataset = sys.argv[1]
    info = beamguide.open_frames(dataset).info
    params = {"gain_e_per_adu": info["gain_e_per_adu"], "offset_adu": info["black_level_adu"],
              "read_noise_e": info["read_noise_e"]}
    camera = {"width_px": info["width_px"], "height_px": info["height_px"]}
    best = {}
    for _ in range(5):
        cog = beamguide.Detector("cog", params, camera, info["bit_depth"])
        table = beamguide.bench({"noop": lambda image: (False, 0.0, 0.0), "py-cog": cog.detect, "cog": "cog"},
                                dataset=dataset, threads=1)
        for name in ("noop", "py-cog", "cog"):
            best[name] = min(best.get(name, float("inf")), median_us(table, name))
    print(f"{info['frames']} frames of {info['width_px']}x{info['height_px']} from {dataset}")
    print("| detector | µs/frame (median) |")
    print("|---|---|")
    for name in ("noop", "py-cog", "cog"):
        print(f"| {name} | {best[name]:.2f} |")
    print(f"\ncall back into Python (noop): {best['noop']:.2f} µs; py-cog - cog: {best['py-cog'] - best['cog']:.2f} µs")


if __name__ == "__main__":
    main()
