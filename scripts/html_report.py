#!/usr/bin/env python3
"""report.html of a run, paper or campaign folder: one self-contained file.

Everything is inside it: the figures (every PNG of the folder) and the
animation (animation.mp4 / .gif of the folder or, for paper, of a run folder
in it) as base64 data URIs, the numbers (report.md, or a run's metrics.json),
the resolved configuration (config.yaml; paper: each run's; campaign: the
campaign file), and for a campaign every run of campaign.csv in a table that
sorts when a column's header is clicked (or on load: report.html#sort=COLUMN,
#sort=-COLUMN for descending).

Usage: html_report.py FOLDER. Exit codes: 3 not such a folder, 4 cannot write.
"""
import base64
import csv
import html
import json
import sys
from pathlib import Path

from markdown_html import to_html  # scripts/markdown_html.py

MIME = {".png": "image/png", ".gif": "image/gif", ".mp4": "video/mp4"}

STYLE = """
body { font-family: sans-serif; max-width: 1200px; margin: 1em auto; padding: 0 1em; color: #222; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: left; }
thead th { background: #eef2f7; }
table.sortable th { cursor: pointer; }
table.sortable th[data-dir=asc]::after { content: " \\25b2"; }
table.sortable th[data-dir=desc]::after { content: " \\25bc"; }
.scroll { max-height: 32em; overflow: auto; }
figure { margin: 1em 0; } img, video { max-width: 100%; }
figcaption { color: #555; font-size: 0.9em; }
pre { background: #f6f6f6; padding: 0.6em; overflow: auto; font-size: 0.85em; }
code { background: #f2f2f2; padding: 0 0.2em; }
"""

# sorts a table.sortable by the clicked column (numbers as numbers, nan last);
# a video that cannot be decoded says so on the console, one that can says
# its size in data-decoded (what a test in a headless browser reads)
SCRIPT = """
function sortBy(th, dir) {
  const table = th.closest('table'), body = table.tBodies[0], col = th.cellIndex;
  table.querySelectorAll('th').forEach(h => h.removeAttribute('data-dir'));
  th.setAttribute('data-dir', dir);
  const num = s => { const v = parseFloat(s); return isNaN(v) ? null : v; };
  const rows = Array.from(body.rows);
  rows.sort((a, b) => {
    const x = a.cells[col].textContent, y = b.cells[col].textContent, nx = num(x), ny = num(y);
    if (nx === null && ny === null) return (dir === 'asc' ? 1 : -1) * x.localeCompare(y);
    if (nx === null) return 1;
    if (ny === null) return -1;
    return dir === 'asc' ? nx - ny : ny - nx;
  });
  rows.forEach(r => body.appendChild(r));
}
document.querySelectorAll('table.sortable th').forEach(th => th.addEventListener('click',
  () => sortBy(th, th.getAttribute('data-dir') === 'asc' ? 'desc' : 'asc')));
const wanted = decodeURIComponent(location.hash).match(/^#sort=(-?)(.+)$/);
if (wanted) {
  const th = Array.from(document.querySelectorAll('table.sortable th')).find(h => h.textContent === wanted[2]);
  if (th) sortBy(th, wanted[1] ? 'desc' : 'asc'); else console.warn('no column ' + wanted[2]);
}
document.querySelectorAll('video').forEach(v => {
  v.addEventListener('error', () => console.error('the animation cannot be decoded by this browser'));
  v.addEventListener('loadeddata', () => v.setAttribute('data-decoded', v.videoWidth + 'x' + v.videoHeight));
});
"""


def data_uri(path):
    return f"data:{MIME[path.suffix.lower()]};base64," + base64.b64encode(path.read_bytes()).decode("ascii")


def kind_of(folder):
    if (folder / "campaign.csv").is_file():
        return "campaign"
    if (folder / "timeseries.csv").is_file() and (folder / "metrics.json").is_file():
        return "run"
    if (folder / "report.md").is_file() and (folder / "summary.json").is_file():
        return "paper"
    return None


def animations(folder, kind):
    found = [p for ext in ("mp4", "gif") for p in [folder / f"animation.{ext}"] if p.is_file()]
    if kind == "paper":
        found += sorted(p for ext in ("mp4", "gif") for p in folder.glob(f"*/animation.{ext}"))
    return found


def animation_html(folder, path):
    name = html.escape(str(path.relative_to(folder)))
    if path.suffix.lower() == ".gif":
        media = f'<img alt="{name}" src="{data_uri(path)}">'
    else:
        media = f'<video controls loop muted preload="auto" src="{data_uri(path)}"></video>'
    return f"<figure>{media}<figcaption>{name} (beamguide animate)</figcaption></figure>"


def figures_html(folder, skip):
    out = []
    for p in sorted(folder.glob("*.png")):
        if p.name in skip:
            continue
        out.append(f'<figure><img alt="{html.escape(p.name)}" src="{data_uri(p)}">'
                   f"<figcaption>{html.escape(p.name)}</figcaption></figure>")
    return "\n".join(out)


def metrics_table(path):
    m = json.loads(path.read_text())
    rows = []
    for k, v in m.items():
        if isinstance(v, dict):
            rows += [(f"{k}.{k2}", v2) for k2, v2 in v.items()]
        else:
            rows.append((k, v))
    cell = lambda v: f"{v:.6g}" if isinstance(v, float) else json.dumps(v)  # noqa: E731
    body = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(cell(v))}</td></tr>\n" for k, v in rows)
    return f"<table><thead><tr><th>metric</th><th>value</th></tr></thead><tbody>\n{body}</tbody></table>"


def csv_table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return "<p>(no runs)</p>"
    th = "".join(f"<th>{html.escape(c)}</th>" for c in rows[0])
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>\n" for r in rows[1:])
    return (f'<div class="scroll"><table class="sortable" id="runs"><thead><tr>{th}</tr></thead>'
            f"<tbody>\n{body}</tbody></table></div>")


def pre(title, path):
    return f"<details><summary>{html.escape(title)}</summary><pre>{html.escape(path.read_text())}</pre></details>"


def config_html(folder, kind):
    if kind == "run":
        return "<h2>Configuration (config.yaml, every default written out)</h2>" + pre("config.yaml",
                                                                                        folder / "config.yaml")
    if kind == "paper":
        runs = sorted(p for p in folder.glob("*/config.yaml"))
        return "<h2>Configuration of each run</h2>" + "\n".join(pre(str(p.relative_to(folder)), p) for p in runs)
    try:
        campaign = Path(json.loads((folder / "runs.json").read_text())["campaign"])
        return "<h2>Campaign file</h2>" + pre(str(campaign), campaign)
    except (OSError, KeyError, ValueError):
        return "<p>(the campaign file named by runs.json cannot be read)</p>"


def report(folder):
    kind = kind_of(folder)
    if kind is None:
        raise FileNotFoundError(f"{folder}: not a run, paper or campaign folder "
                                "(no timeseries.csv + metrics.json, report.md + summary.json, or campaign.csv)")
    parts, embedded = [], set()
    if (folder / "report.md").is_file():
        def image(src):  # the figures report.md shows, embedded where it shows them
            p = folder / src
            if p.suffix.lower() not in MIME or not p.is_file():
                return None
            embedded.add(p.name)
            return data_uri(p)

        parts.append(to_html((folder / "report.md").read_text(), image))
    else:
        name = json.loads((folder / "metrics.json").read_text()).get("scenario", folder.name)
        parts.append(f"<h1>Run {html.escape(str(name))}</h1>")
        parts.append("<h2>Metrics (metrics.json)</h2>" + metrics_table(folder / "metrics.json"))
    anims = animations(folder, kind)
    if anims:
        parts.append("<h2>Animation</h2>" + "\n".join(animation_html(folder, p) for p in anims))
    if kind == "campaign":
        parts.append("<h2>Every run (campaign.csv; click a column to sort)</h2>" + csv_table(folder / "campaign.csv"))
    figures = figures_html(folder, embedded)
    if figures:
        parts.append("<h2>Figures, embedded</h2>" + figures)
    parts.append(config_html(folder, kind))
    title = html.escape(f"beamguide {kind}: {folder.resolve().name}")
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
            f"<style>{STYLE}</style></head>\n<body>\n" + "\n".join(parts) +
            f"\n<script>{SCRIPT}</script>\n</body></html>\n")


def main(folder):
    folder = Path(folder)
    try:
        text = report(folder)
    except (OSError, ValueError) as e:
        print(f"html_report: {e}", file=sys.stderr)
        return 3
    out = folder / "report.html"
    tmp = folder / "report.html.part"
    try:  # written whole, then renamed: a reader never sees half a report
        tmp.write_text(text)
        tmp.replace(out)
    except OSError as e:
        print(f"html_report: {out}: cannot write ({e.strerror})", file=sys.stderr)
        return 4
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: html_report.py FOLDER", file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
