#!/usr/bin/env python3
"""A soak benchmark of the closed loop (not a unit test): an hour of simulated
time (the 40 mm circle at 0.05 m/s again and again, the beam cut for 0.1 s
every minute, the segment announced, camera frames recorded once a second),
watched from outside while it runs:

- memory: the process's resident set (VmRSS) and its peak (VmHWM) over time;
- speed: the real-time factor in each tenth of the run, from the simulated
  time of the frames recorded so far;
- the run: exit status, no NaN in the commands of timeseries.csv, its metrics;
- the data: the recording is complete and reads back whole (`replay`).

Usage: soak.py BEAMGUIDE OUT_DIR [--hours H] [--poll-s S]
Writes OUT_DIR/soak.json and prints the figures.
"""
import argparse
import csv
import json
import math
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CYCLE_S = 0.3 + 2 * math.pi * 0.04 / 0.05 + 0.1 + 1.0  # dwell, one turn (+ its ramps, about), dwell


def scenario(hours):
    duration = 3600.0 * hours
    cycles = int(duration / CYCLE_S) + 2
    segments = []
    for _ in range(cycles):
        segments.append("      - {type: arc, center_m: [0.30, 0.71], sweep_deg: 360, speed_m_per_s: 0.05, "
                        "accel_m_per_s2: 0.5}")
        segments.append("      - {type: dwell, duration_s: 1.0}")
    cuts = [f"      - {{start_s: {t:.1f}, end_s: {t + 0.1:.1f}}}" for t in range(60, int(duration), 60)]
    return "\n".join([
        f"base: {ROOT / 'sim/loop/scenarios/circle.yaml'}",
        "name: soak",
        f"duration_s: {duration}",
        "log: {decimate: 125}",  # a sample every 0.1 s: the series of an hour stays small
        "metrics: {event_time_s: 0.3, steady_window_s: [" + f"{duration - 0.5}, {duration}" + "]}",
        "guidance:",
        "  announce: segment",
        "  program:",
        "    segments:",
        "      - {type: dwell, duration_s: 0.3}",
        *segments,
        "    interruptions:" if cuts else "    interruptions: []",
        *cuts,
    ]) + "\n"


def status_kb(pid, key):
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except OSError:
        pass
    return None


def last_frame_time(frames_csv):
    """Simulated time of the newest recorded frame (the rows are flushed as written)."""
    try:
        with open(frames_csv, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - 4096))
            lines = f.read().decode(errors="replace").splitlines()
        header = Path(frames_csv).open().readline().strip().split(",")
        col = header.index("time_s")
        for line in reversed(lines[1:]):
            cells = line.split(",")
            if len(cells) == len(header):
                return float(cells[col])
    except (OSError, ValueError):
        pass
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("beamguide")
    ap.add_argument("out")
    ap.add_argument("--hours", type=float, default=1.0)
    ap.add_argument("--poll-s", type=float, default=5.0)
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "soak.yaml").write_text(scenario(a.hours))
    run, rec = out / "run", out / "rec"
    cmd = [a.beamguide, "run", str(out / "soak.yaml"), "--out", str(run), "--record", str(rec),
           "--record-every", "1250", "--no-plots", "--quiet"]
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    samples = []  # (wall_s, sim_s, rss_kb, hwm_kb)
    while proc.poll() is None:
        time.sleep(a.poll_s)
        rss, hwm = status_kb(proc.pid, "VmRSS"), status_kb(proc.pid, "VmHWM")
        sim = last_frame_time(rec / "frames.csv")
        if rss is not None and sim is not None:
            samples.append((time.monotonic() - start, sim, rss, hwm))
    stdout, stderr = proc.communicate()
    wall = time.monotonic() - start
    result = {"command": cmd, "exit_status": proc.returncode, "wall_s": wall, "stderr": stderr[-2000:]}
    duration = 3600.0 * a.hours
    if samples:
        # resident memory once the loop runs (after its first tenth) and at the end
        settled = [s for s in samples if s[1] >= 0.1 * duration] or samples
        result["rss_mb"] = {"start": settled[0][2] / 1024, "end": samples[-1][2] / 1024,
                            "peak": max(s[3] for s in samples) / 1024}
        # real-time factor per tenth of the simulated time
        rtf = []
        for k in range(10):
            lo, hi = k * duration / 10, (k + 1) * duration / 10
            win = [s for s in samples if lo <= s[1] < hi]
            if len(win) >= 2 and win[-1][0] > win[0][0]:
                rtf.append((win[-1][1] - win[0][1]) / (win[-1][0] - win[0][0]))
        result["realtime_factor_per_tenth"] = rtf
    if proc.returncode == 0:
        with open(run / "timeseries.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        cmd_cols = ["qd1_motion_rad_s", "qd2_motion_rad_s", "qd1_dither_rad_s", "qd2_dither_rad_s"]
        result["samples"] = len(rows)
        result["nan_commands"] = sum(1 for r in rows for c in cmd_cols if not math.isfinite(float(r[c])))
        metrics = json.loads((run / "metrics.json").read_text())
        result["metrics"] = {k: metrics.get(k) for k in ("complete", "losses", "reacquired", "max_error_mm",
                                                         "final_error_mm", "time_without_tracking_s",
                                                         "realtime_factor", "frames")}
        manifest = (rec / "manifest.yaml").read_text()
        result["dataset_complete"] = "complete: true" in manifest
        replay = subprocess.run([a.beamguide, "replay", str(rec), "--detector", "cog", "--out", str(out / "replay"),
                                 "--quiet"], capture_output=True, text=True)
        result["replay_exit_status"] = replay.returncode
        with open(out / "replay" / "detections.csv", newline="") as f:
            result["replayed_frames"] = sum(1 for _ in csv.DictReader(f)) if replay.returncode == 0 else 0
        with open(rec / "frames.csv", newline="") as f:
            result["recorded_frames"] = sum(1 for _ in csv.DictReader(f))
    (out / "soak.json").write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k not in ("command", "stderr")}, indent=2))
    ok = (proc.returncode == 0 and result.get("nan_commands") == 0 and result.get("dataset_complete")
          and result.get("replayed_frames") == result.get("recorded_frames"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
