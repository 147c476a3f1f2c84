#!/usr/bin/env python3
"""A spot detector outside beamguide, for `beamguide score`: numpy only, no beamguide import.

Usage: detect_centroid.py DATASET > detections.csv
       beamguide score DATASET detections.csv --name centroid --compare cog,gauss-mle

Reads a raw dataset (`beamguide record --preset benchmark-v1`; data/FORMAT.md
"frames.raw": a 32-byte header "BGRAWFR1" or "BGRAWFR2", width, height, bytes
per pixel, bit depth, bytes after each frame as little-endian uint32, then the
frames, each followed in version 2 by its CRC-32) and the frame index of each row
of frames.csv (not its truth), and writes one row per frame: frame, found,
u_px, v_px. The detector: the median as background, the centroid of the pixels
more than 5 robust sigma above it, within 3 px of the brightest; found when at
least 3 pixels pass.
"""
import csv
import struct
import sys

import numpy as np


def frames(dataset):
    with open(f"{dataset}/frames.raw", "rb") as f:
        header = f.read(32)
    if header[:8] not in (b"BGRAWFR1", b"BGRAWFR2"):
        sys.exit(f"{dataset}/frames.raw: not a beamguide raw container of version 1 or 2")
    width, height, bytes_per_px, _bit_depth, trailer = struct.unpack("<5I", header[8:28])
    raw = np.memmap(f"{dataset}/frames.raw", dtype="u1", mode="r", offset=32)
    frame_bytes = width * height * bytes_per_px
    stride = frame_bytes + (trailer if header[:8] == b"BGRAWFR2" else 0)
    dtype = np.dtype("<u2" if bytes_per_px == 2 else "u1")
    with open(f"{dataset}/frames.csv", newline="") as f:
        for row in csv.DictReader(f):
            slot = int(row["file"].split("#")[1])
            data = raw[slot * stride:slot * stride + frame_bytes]
            yield int(row["index"]), np.frombuffer(data, dtype).astype(float).reshape(height, width)


def centroid(image):
    background = np.median(image)
    noise = 1.4826 * np.median(np.abs(image - background)) + 1e-9
    v0, u0 = np.unravel_index(np.argmax(image), image.shape)
    vs, us = np.mgrid[0:image.shape[0], 0:image.shape[1]]
    mask = (image - background > 5 * noise) & ((us - u0) ** 2 + (vs - v0) ** 2 <= 9)
    if mask.sum() < 3:
        return False, float("nan"), float("nan")
    w = (image - background) * mask
    return True, float((w * us).sum() / w.sum()), float((w * vs).sum() / w.sum())


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(["frame", "found", "u_px", "v_px"])
    for index, image in frames(sys.argv[1]):
        found, u, v = centroid(image)
        out.writerow([index, int(found), repr(u), repr(v)])


if __name__ == "__main__":
    main()
