#!/usr/bin/env python3
"""A video of one beamguide run folder (timeseries.csv, config.yaml).

Each frame shows, at one simulated time:
- the arm from above: link 1 and link 2 from the true joint angles (q1_rad,
  q2_rad) and the link lengths of config.yaml, link 2 bent by its deflection
  (deflection_m) drawn magnified by a stated factor, the beam spot and the
  programmed path;
- the work plane around the tip (true scale, millimetres): programmed path,
  beam spot and tip traces;
- the detector: the recorded camera frame nearest in time when a dataset
  recorded with the run is given (--dataset), else a schematic: the
  detector's square with the true and the measured spot drawn as marks (not
  pixels);
- the tip error (the true beam offset on the detector) against time with a
  moving cursor, and the supervisor's mode as a coloured band.

MP4 (H.264) is encoded by ffmpeg through a pipe, GIF by Pillow. Beside the
video, FILE.json says what is in it: frame count, size, the simulated time of
every frame, the magnification, and the top view's metres-to-pixels map.

Exit codes as the tool's: 2 usage, 3 unreadable input, 4 unwritable output.
"""
import argparse
import csv
import json
import math
import shutil
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np

from animation_frame import HEIGHT_PX, LINK1_COLOR, LINK2_COLOR, WIDTH_PX, Animation  # scripts/animation_frame.py

NEEDED = ("time_s", "mode", "q1_rad", "q2_rad", "deflection_m", "true_x_m", "true_y_m", "meas_found", "meas_x_m",
          "meas_y_m", "beam_x_m", "beam_y_m", "cmd_x_m", "cmd_y_m", "tip_x_m", "tip_y_m")


class Failure(Exception):
    """A one-line error with the tool's exit code."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


def read_columns(folder):
    path = Path(folder) / "timeseries.csv"
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            rows = list(reader)
    except OSError as e:
        raise Failure(3, f"{path}: cannot read ({e.strerror})")
    if header is None or not rows:
        raise Failure(3, f"{path}: no rows")
    missing = [k for k in NEEDED if k not in header]
    if missing:
        raise Failure(3, f"{path}: missing column {', '.join(missing)}")
    c = {}
    for k in NEEDED:
        j = header.index(k)
        try:
            c[k] = [r[j] for r in rows] if k == "mode" else np.array([float(r[j]) for r in rows])
        except (ValueError, IndexError):
            raise Failure(3, f"{path}: column {k} has a row that is not a number or is short")
    j = header.index("beam_on") if "beam_on" in header else None  # older run folders lack it
    c["beam_on"] = np.array([r[j] == "1" if j is not None and j < len(r) else True for r in rows])
    return c


def read_config(folder):
    path = Path(folder) / "config.yaml"
    try:
        import yaml

        with open(path) as f:
            cfg = yaml.safe_load(f) or {}
    except OSError as e:
        raise Failure(3, f"{path}: cannot read ({e.strerror})")
    except Exception as e:  # noqa: BLE001  a YAML error of any kind
        raise Failure(3, f"{path}: not YAML ({str(e).splitlines()[0]})")
    geometry = ((cfg.get("arm") or {}).get("geometry")) or {}
    try:
        l1, l2 = float(geometry["link1_length_m"]), float(geometry["link2_length_m"])
    except (KeyError, TypeError, ValueError):
        raise Failure(3, f"{path}: arm.geometry.link1_length_m / link2_length_m missing")
    cam = (((cfg.get("sensor") or {}).get("camera")) or {}).get("camera") or {}
    return {
        "name": cfg.get("name", Path(folder).name),
        "l1": l1,
        "l2": l2,
        "sensor": (cfg.get("sensor") or {}).get("type", "camera"),
        "width_px": int(cam.get("width_px", 128)),
        "height_px": int(cam.get("height_px", 128)),
        "fov_x_m": float(cam.get("field_of_view_x_m", 0.0128)),
        "u0": float(cam.get("u0_px", -1)),
        "v0": float(cam.get("v0_px", -1)),
    }


class Dataset:
    """The frames of a dataset recorded with the run (data/FORMAT.md)."""

    def __init__(self, folder):
        import yaml

        self.folder = Path(folder)
        try:
            with open(self.folder / "manifest.yaml") as f:
                m = yaml.safe_load(f)
            with open(self.folder / "frames.csv", newline="") as f:
                rows = list(csv.DictReader(f))
        except OSError as e:
            raise Failure(3, f"{e.filename}: cannot read ({e.strerror}): not a dataset")
        if not rows:
            raise Failure(3, f"{self.folder / 'frames.csv'}: no frames")
        self.w, self.h = int(m["width_px"]), int(m["height_px"])
        self.dtype = "<u2" if int(m["bit_depth"]) > 8 else "u1"
        self.times = np.array([float(r["time_s"]) for r in rows])
        self.files = [r["file"] for r in rows]
        self.stride = self.raw_stride() if any(f.startswith("frames.raw#") for f in self.files) else 0

    def raw_stride(self):
        """Bytes from one frame of frames.raw to the next (data/FORMAT.md: version 1,
        or 2 with a CRC-32 after each frame); the header is read once."""
        path = self.folder / "frames.raw"
        try:
            with open(path, "rb") as f:
                header = f.read(32)
        except OSError as e:
            raise Failure(3, f"{path}: cannot read ({e.strerror})")
        if header[:8] not in (b"BGRAWFR1", b"BGRAWFR2"):
            raise Failure(3, f"{path}: not a raw frame container of version 1 or 2")
        trailer = int.from_bytes(header[24:28], "little") if header[:8] == b"BGRAWFR2" else 0
        return self.w * self.h * np.dtype(self.dtype).itemsize + trailer

    def raw_frame(self, k):
        """Frame k of frames.raw, its CRC-32 checked in version 2."""
        path = self.folder / "frames.raw"
        frame_bytes = self.w * self.h * np.dtype(self.dtype).itemsize
        with open(path, "rb") as f:
            f.seek(32 + k * self.stride)
            data = f.read(self.stride)
        if len(data) != self.stride:
            raise Failure(3, f"{path}: frame {k} is cut short")
        if self.stride > frame_bytes and zlib.crc32(data[:frame_bytes]) != int.from_bytes(data[frame_bytes:frame_bytes + 4], "little"):
            raise Failure(3, f"{path}: frame {k} is damaged (its CRC-32 disagrees)")
        return np.frombuffer(data[:frame_bytes], self.dtype).reshape(self.h, self.w).astype(float)

    def frame(self, t):
        k = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.files) - 1))
        name = self.files[k]
        if name.startswith("frames.raw#"):
            return self.raw_frame(int(name[11:]))
        from PIL import Image

        return np.asarray(Image.open(self.folder / name), dtype=float)


class Mp4Writer:
    def __init__(self, path, fps):
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg is None:
            raise Failure(2, f"{path}: MP4 needs ffmpeg (scripts/setup installs it); --out FILE.gif needs only Pillow")
        cmd = [ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
               f"{WIDTH_PX}x{HEIGHT_PX}", "-r", str(fps), "-i", "-", "-c:v", "libx264", "-preset", "veryfast",
               "-crf", "20", "-pix_fmt", "yuv420p", "-movflags", "+faststart", str(path)]
        self.path = path
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE)

    def add(self, rgb):
        try:
            self.proc.stdin.write(np.ascontiguousarray(rgb).tobytes())
        except BrokenPipeError:
            raise Failure(4, f"{self.path}: ffmpeg stopped (cannot write the file?)")

    def close(self):
        self.proc.stdin.close()
        if self.proc.wait() != 0:
            raise Failure(4, f"{self.path}: ffmpeg failed to write the video")


class GifWriter:
    def __init__(self, path, fps):
        from PIL import Image

        self.Image, self.path, self.fps, self.frames = Image, path, fps, []

    def add(self, rgb):
        # a palette per frame keeps memory at one byte a pixel
        self.frames.append(self.Image.fromarray(rgb).quantize(256, method=self.Image.Quantize.FASTOCTREE))

    def close(self):
        try:
            self.frames[0].save(self.path, save_all=True, append_images=self.frames[1:], loop=0,
                                duration=round(1000 / self.fps), disposal=1)
        except OSError as e:
            raise Failure(4, f"{self.path}: cannot write ({e.strerror or e})")


def frame_times(t_end, speed, fps):
    n = int(math.floor(t_end * fps / speed + 1e-9)) + 1
    return [k * speed / fps for k in range(n)]


def animate(folder, out, speed=1.0, fps=25, dataset=None, progress=True):
    folder, out = Path(folder), Path(out)
    if not (folder / "timeseries.csv").is_file() or not (folder / "config.yaml").is_file():
        raise Failure(3, f"{folder}: not a run folder (no timeseries.csv and config.yaml)")
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise Failure(2, f"{out}: unknown video type '{out.suffix}' (use .mp4 or .gif)")
    if not speed > 0 or not 1 <= fps <= 120:
        raise Failure(2, f"--speed must be > 0 and --fps in 1..120 (got {speed}, {fps})")
    c = read_columns(folder)
    cfg = read_config(folder)
    ds = Dataset(dataset) if dataset else None
    if not out.parent.is_dir():
        raise Failure(4, f"{out}: its folder {out.parent} does not exist")
    t0 = time.monotonic()
    anim = Animation(c, cfg, ds)
    if ds is not None:  # one grey scale for the whole video: the recorded frames' range
        sample = [ds.frame(t) for t in np.linspace(c["time_s"][0], c["time_s"][-1], 12)]
        lo, hi = min(float(np.percentile(f, 1)) for f in sample), max(float(f.max()) for f in sample)
        anim.image.set_clim(lo, max(hi, lo + 1))
    times = frame_times(float(c["time_s"][-1] - c["time_s"][0]), speed, fps)
    writer = Mp4Writer(out, fps) if suffix == ".mp4" else GifWriter(out, fps)
    for k, tk in enumerate(times):
        writer.add(anim.draw(c["time_s"][0] + tk))
        if progress and sys.stderr.isatty() and (k % 25 == 0 or k == len(times) - 1):
            print(f"\ranimate: frame {k + 1}/{len(times)}", end="", file=sys.stderr, flush=True)
    if progress and sys.stderr.isatty():
        print(file=sys.stderr)
    view = anim.top_view_map()
    anim.close()
    writer.close()
    wall = time.monotonic() - t0
    info = {"video": out.name, "frames": len(times), "fps": fps, "speed": speed, "width_px": WIDTH_PX,
            "height_px": HEIGHT_PX, "frame_time_s": [c["time_s"][0] + x for x in times],
            "deflection_scale": anim.scale, "detector": "recorded frames" if ds else "schematic", "top_view": view, "detector_box_px": anim.detector_box_px(),
            "colors": {"link1": LINK1_COLOR, "link2": LINK2_COLOR}, "encode_wall_s": round(wall, 2)}
    try:
        out.with_suffix(".json").write_text(json.dumps(info, indent=1) + "\n")
    except OSError as e:
        raise Failure(4, f"{out.with_suffix('.json')}: cannot write ({e.strerror})")
    print(f"animation: {out} ({len(times)} frames, {WIDTH_PX}x{HEIGHT_PX}, {fps} fps, {speed}x; "
          f"{out.stat().st_size / 1e6:.1f} MB in {wall:.1f} s)", file=sys.stderr)
    return 0


def main(folder, argv=None):
    """plot_jobs.py's entry: FOLDER/animation.mp4 with the defaults."""
    try:
        return animate(folder, Path(folder) / "animation.mp4", progress=False)
    except Failure as e:
        print(f"animate: {e}", file=sys.stderr)
        return e.code


def cli(argv):
    p = argparse.ArgumentParser(prog="animate_run.py", description="A video of a beamguide run folder")
    p.add_argument("run_dir")
    p.add_argument("--out", required=True, help="FILE.mp4 or FILE.gif")
    p.add_argument("--speed", type=float, default=1.0, help="simulated seconds per video second")
    p.add_argument("--fps", type=int, default=25)
    p.add_argument("--dataset", help="the dataset recorded with the run (run --record): real detector frames")
    a = p.parse_args(argv)
    try:
        return animate(a.run_dir, a.out, a.speed, a.fps, a.dataset)
    except Failure as e:
        print(f"animate: {e}", file=sys.stderr)
        return e.code


if __name__ == "__main__":
    sys.exit(cli(sys.argv[1:]))
