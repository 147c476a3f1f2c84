#!/usr/bin/env python3
"""Real-time factor of the closed loop with a Python detector in it.

Usage: PYTHONPATH=build/release/python python3 bench/python_loop_rtf.py [SCENARIO]
       (default: sim/loop/scenarios/impulse_endpoint.yaml)
Runs the scenario three ways: the built-in cog in C++, a Python function that
calls the built-in cog (beamguide.Detector.detect: the cost of the call back
into Python, with the GIL, per frame) and a centre of gravity written in numpy
(a window around the brightest pixel, the frame's median as background).
Prints the real-time factor (simulated s per wall s, as `beamguide run`
prints it), the detect time per frame from metrics.json, the settle time and
the final error. Best real-time factor of 3 runs each.
"""
import pathlib
import sys

import numpy as np

import beamguide


def centroid(image, half=6):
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


def wrapped_cog(scenario):
    """The built-in cog as the loop configures it (the camera's gain, black level, read noise)."""
    import yaml  # Debian's python3-yaml
    config = yaml.safe_load(open(scenario_config(scenario)))
    c = config["sensor"]["camera"]
    params = {"gain_e_per_adu": c["gain_e_per_adu"], "offset_adu": c["black_level_adu"],
              "read_noise_e": c["read_noise_e"]}
    det = beamguide.Detector("cog", params, c["camera"], c["bit_depth"])

    def py_cog(image):
        return det.detect(image)
    return py_cog


def scenario_config(scenario):
    out = pathlib.Path("/tmp") / "python_loop_rtf_config"
    beamguide.run(scenario, set={"duration_s": 0.0008}, out=out)
    return out / "config.yaml"


def main():
    here = pathlib.Path(__file__).resolve().parents[1]
    scenario = sys.argv[1] if len(sys.argv) > 1 else str(here / "sim/loop/scenarios/impulse_endpoint.yaml")
    ways = [("cog (C++)", None), ("cog called from Python", wrapped_cog(scenario)), ("numpy centroid", centroid)]
    print(f"{scenario}\n")
    print("| detector | real-time factor | detect us/frame | settle time s | final error mm |")
    print("|---|---|---|---|---|")
    for label, fn in ways:
        best = None
        for _ in range(3):
            m = beamguide.run(scenario, detector=fn).metrics
            if best is None or m["realtime_factor"] > best["realtime_factor"]:
                best = m
        detect_us = 1e6 * best["timing_s"]["detect"] / best["frames"]
        print(f"| {label} | {best['realtime_factor']:.2f} | {detect_us:.1f} | {best['settle_time_s']:.4f} | "
              f"{best['final_error_mm']:.4f} |")


if __name__ == "__main__":
    main()
