#!/usr/bin/env python3
"""Draws the figures of many folders in one interpreter, so that Python and
matplotlib start once rather than once per folder.

Reads jobs from stdin, one a line, "SCRIPT<TAB>FOLDER", where SCRIPT is one of
the plot scripts beside this file whose main(FOLDER) draws a folder
(plot_run.py, plot_paper.py, plot_frf.py, plot_campaign.py; animate_run.py
films a run folder into FOLDER/animation.mp4, html_report.py writes FOLDER/report.html); draws each job as
it arrives (the tool feeds them while it is still simulating) and prints one
progress line per job on stderr. Exits 1 after the last job if any failed.
"""
import importlib
import sys
import time
import traceback
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

SCRIPTS = {"plot_run.py", "plot_paper.py", "plot_frf.py", "plot_campaign.py", "animate_run.py", "html_report.py"}


def run_job(modules, script, folder):
    if script not in SCRIPTS:
        print(f"plot_jobs: unknown script {script!r} (one of {', '.join(sorted(SCRIPTS))})", file=sys.stderr)
        return False
    name = script[: -len(".py")]
    try:
        if name not in modules:
            modules[name] = importlib.import_module(name)
        rc = modules[name].main(folder)
    except SystemExit as e:  # a script that exits instead of returning
        rc = e.code
    except Exception:  # noqa: BLE001  one bad folder must not stop the others
        traceback.print_exc()
        return False
    return rc in (None, 0)


def main():
    modules = {}
    done = failed = 0
    for line in sys.stdin:
        line = line.rstrip("\n")
        if not line:
            continue
        script, _, folder = line.partition("\t")
        t0 = time.monotonic()
        ok = run_job(modules, script, folder)
        done += 1
        failed += not ok
        state = "drawn" if ok else "FAILED"
        print(f"plots: {done} done ({failed} failed): {script} {folder} {state} in {time.monotonic() - t0:.1f} s",
              file=sys.stderr, flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
