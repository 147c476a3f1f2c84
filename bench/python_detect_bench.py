#!/usr/bin/env python3
"""Per-call cost of beamguide.detect from Python against the C++ detector.

Usage: PYTHONPATH=build/release/python python3 bench/python_detect_bench.py
100 rendered 128x128 uint16 frames (the closed loop's camera defaults), the
spot drifting < 0.5 px per frame. The C++ cost is Detector.detect_batch over the
stack divided by the frame count (one Python call for all frames); the
overhead is what one Detector.detect call adds to it, and what the one-shot
beamguide.detect (a new detector per call) adds on top.
"""
import math
import time

import numpy as np

import beamguide


def best_of(fn, repeats=7):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    n = 100
    frames = np.stack([beamguide.render(64 + 6 * math.sin(2 * math.pi * k / n),
                                        64 + 4 * math.cos(2 * math.pi * k / n), seed=7, index=k)[0]
                       for k in range(n)])
    print("| detector | C++ (batch) µs/frame | Detector.detect µs/call | overhead µs | detect() µs/call |")
    print("|---|---|---|---|---|")
    for name in ("cog", "gauss-mle"):
        det = beamguide.Detector(name)
        batch = best_of(lambda: (det.reset(), det.detect_batch(frames))) / n * 1e6
        det.reset()
        single = best_of(lambda: [det.detect(f) for f in frames]) / n * 1e6
        oneshot = best_of(lambda: [beamguide.detect(f, name) for f in frames]) / n * 1e6
        print(f"| {name} | {batch:.2f} | {single:.2f} | {single - batch:.2f} | {oneshot:.2f} |")


if __name__ == "__main__":
    main()
