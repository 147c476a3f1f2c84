"""One frame of a run's animation (scripts/animate_run.py): the figure's
layout, drawn once, and the artists that move, redrawn over it for each
frame (blitting: a frame costs a few milliseconds instead of a full redraw).
"""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

WIDTH_PX, HEIGHT_PX, DPI = 1280, 720, 100
LINK1_COLOR = "#1f5fbf"
LINK2_COLOR = "#e07b00"
BEAM_COLOR = "#d62728"
PATH_COLOR = "0.45"
MODE_COLORS = {
    "tracking": "#2ca02c",
    "lost": "#d62728",
    "predicting": "#6baed6",
    "heading_to_target": "#ff9f40",
    "searching": "#c51b8a",
    "reacquiring": "#9467bd",
    "safe_stop": "#222222",
    "joint": "#8c8c8c",
}

def nice_scale(x):
    """1, 2 or 5 times a power of ten, at most x (>= 1)."""
    if not x > 1:
        return 1
    p = 10 ** math.floor(math.log10(x))
    return max(1, int(max(s * p for s in (1, 2, 5) if s * p <= x)))


def mode_segments(t, modes):
    out, start = [], 0
    for i in range(1, len(modes) + 1):
        if i == len(modes) or modes[i] != modes[start]:
            end = t[i] if i < len(modes) else t[-1]
            out.append((t[start], end - t[start], modes[start]))
            start = i
    return out


class Animation:
    def __init__(self, c, cfg, dataset):
        self.c, self.cfg, self.dataset = c, cfg, dataset
        t = c["time_s"]
        self.q12 = c["q1_rad"] + c["q2_rad"]
        self.elbow = np.stack([cfg["l1"] * np.cos(c["q1_rad"]), cfg["l1"] * np.sin(c["q1_rad"])], axis=1)
        peak = float(np.nanmax(np.abs(c["deflection_m"]))) if len(t) else 0.0
        # the largest deflection drawn as about 8% of link 2
        self.scale = nice_scale(0.08 * cfg["l2"] / peak) if peak > 0 else 1
        self.fig = plt.figure(figsize=(WIDTH_PX / DPI, HEIGHT_PX / DPI), dpi=DPI)
        self.title = self.fig.text(0.02, 0.965, "", fontsize=13, weight="bold", va="center")
        self._arm_axes()
        self._zoom_axes()
        self._detector_axes()
        self._trace_axes()
        self.moving = [self.link1, self.link2, self.spot, self.z_path, self.z_tip, self.z_beam, self.z_spot,
                       self.d_true, self.d_meas, self.d_note, self.cursor, self.band_cursor, self.title, self.mode_text]
        if self.image is not None:
            self.moving.insert(0, self.image)
        # what does not move is drawn once; each frame redraws only the moving artists over it
        for a in self.moving:
            a.set_animated(True)
        self.fig.canvas.draw()
        self.background = self.fig.canvas.copy_from_bbox(self.fig.bbox)

    def _arm_axes(self):
        c, cfg = self.c, self.cfg
        ax = self.fig.add_axes([0.05, 0.43, 0.36, 0.48])
        xs = np.concatenate([[0.0], self.elbow[:, 0], c["tip_x_m"], c["cmd_x_m"]])
        ys = np.concatenate([[0.0], self.elbow[:, 1], c["tip_y_m"], c["cmd_y_m"]])
        margin = 0.12 * (cfg["l1"] + cfg["l2"])
        x0, x1 = np.nanmin(xs) - margin, np.nanmax(xs) + margin
        y0, y1 = np.nanmin(ys) - margin, np.nanmax(ys) + margin
        # equal scales on both axes with a fixed box: widen the shorter span
        box = ax.get_position()
        aspect = (box.height * HEIGHT_PX) / (box.width * WIDTH_PX)
        if (y1 - y0) / (x1 - x0) < aspect:
            mid, half = (y0 + y1) / 2, aspect * (x1 - x0) / 2
            y0, y1 = mid - half, mid + half
        else:
            mid, half = (x0 + x1) / 2, (y1 - y0) / aspect / 2
            x0, x1 = mid - half, mid + half
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("auto")
        ax.grid(alpha=0.25)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"arm from above (link 2 deflection drawn x{self.scale})", fontsize=10)
        ax.plot(c["cmd_x_m"], c["cmd_y_m"], color=PATH_COLOR, ls="--", lw=1.0, label="programmed path")
        ax.plot([0], [0], "s", color="k", ms=9)
        (self.link1,) = ax.plot([], [], color=LINK1_COLOR, lw=8, solid_capstyle="round", label="link 1")
        (self.link2,) = ax.plot([], [], color=LINK2_COLOR, lw=6, solid_capstyle="round", label="link 2")
        (self.spot,) = ax.plot([], [], "o", color=BEAM_COLOR, ms=6, label="beam spot")
        ax.legend(loc="lower left", fontsize=8)
        self.arm_ax = ax

    def _zoom_axes(self):
        c = self.c
        ax = self.fig.add_axes([0.47, 0.40, 0.22, 0.51])
        far = np.nanmax(np.hypot(c["beam_x_m"] - c["tip_x_m"], c["beam_y_m"] - c["tip_y_m"]))
        self.zoom_half_mm = max(2.0, 1.3e3 * float(far) if np.isfinite(far) else 2.0)
        ax.set_title("work plane at the tip (true scale)", fontsize=10)
        ax.set_xlabel("x - tip (mm)")
        ax.set_ylabel("y - tip (mm)")
        ax.set_xlim(-self.zoom_half_mm, self.zoom_half_mm)
        ax.set_ylim(-self.zoom_half_mm, self.zoom_half_mm)
        ax.grid(alpha=0.25)
        (self.z_path,) = ax.plot([], [], color=PATH_COLOR, ls="--", lw=1.0, label="programmed")
        (self.z_tip,) = ax.plot([], [], color=LINK2_COLOR, lw=1.0, label="tip (trace)")
        (self.z_beam,) = ax.plot([], [], color=BEAM_COLOR, lw=0.8, alpha=0.7, label="beam (trace)")
        (self.z_spot,) = ax.plot([], [], "o", color=BEAM_COLOR, ms=7)
        ax.plot([0], [0], "+", color="k", ms=12, mew=1.5)
        ax.legend(loc="lower left", fontsize=7)

    def _detector_axes(self):
        cfg = self.cfg
        ax = self.fig.add_axes([0.74, 0.40, 0.24, 0.51])
        self.det_ax = ax
        w, h = cfg["width_px"], cfg["height_px"]
        ax.set_xlim(-0.5, w - 0.5)
        ax.set_ylim(h - 0.5, -0.5)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_aspect("equal")
        self.pitch = cfg["fov_x_m"] / w
        self.u0 = cfg["u0"] if cfg["u0"] >= 0 else (w - 1) / 2
        self.v0 = cfg["v0"] if cfg["v0"] >= 0 else (h - 1) / 2
        self.image = None
        if self.dataset is not None:
            ax.set_title(f"detector: recorded frame ({w}x{h} px)", fontsize=10)
            # a square-root grey scale shows the noise floor and the spot's wings
            self.image = ax.imshow(np.zeros((h, w)), cmap="gray", interpolation="nearest",
                                   norm=matplotlib.colors.PowerNorm(0.5, vmin=0, vmax=1),
                                   extent=(-0.5, w - 0.5, h - 0.5, -0.5))
        else:
            ax.set_facecolor("#101018")
            ax.set_title(f"detector {w}x{h} px (schematic: spot marks, no pixels)", fontsize=9)
        (self.d_true,) = ax.plot([], [], "o", mfc="none", mec="#33dd55", ms=22, mew=1.2)
        (self.d_meas,) = ax.plot([], [], "+", color="#ff4040", ms=30, mew=0.8)
        self.d_note = ax.text(0.5, 0.93, "", transform=ax.transAxes, ha="center", color="#ffcc00", fontsize=10)
        ax.set_xlabel("green ring: true spot, red cross: measured", fontsize=8)

    def _trace_axes(self):
        c = self.c
        t = c["time_s"]
        ax = self.fig.add_axes([0.06, 0.135, 0.92, 0.17])
        ax.plot(t, 1e3 * c["true_y_m"], lw=0.9, label="across link 2 (flexible, y)")
        ax.plot(t, 1e3 * c["true_x_m"], lw=0.9, label="along link 2 (x)")
        ax.set_xlim(t[0], t[-1])
        ax.set_ylabel("tip error (mm)")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
        ax.tick_params(labelbottom=False)
        self.cursor = ax.axvline(t[0], color="k", lw=1.2)
        band = self.fig.add_axes([0.06, 0.085, 0.92, 0.035], sharex=ax)
        seen = []
        for start, width, mode in mode_segments(t, c["mode"]):
            band.broken_barh([(start, width)], (0, 1), color=MODE_COLORS.get(mode, "#bbbbbb"))
            if mode not in seen:
                seen.append(mode)
        band.set_yticks([])
        band.set_ylim(0, 1)
        self.band_cursor = band.axvline(t[0], color="k", lw=1.2)
        x = 0.06
        self.fig.text(x, 0.015, "time (s)        mode:", fontsize=9)
        x += 0.11
        for m in seen:  # the band's key, each mode in its colour
            self.fig.text(x, 0.015, "\u25a0 " + m.replace("_", " "), fontsize=9, color=MODE_COLORS.get(m, "#bbbbbb"))
            x += 0.012 + 0.0075 * len(m)
        self.mode_text = self.fig.text(0.98, 0.965, "", fontsize=13, ha="right", va="center", weight="bold")

    def draw(self, tk):
        c, cfg = self.c, self.cfg
        i = max(0, int(np.searchsorted(c["time_s"], tk, side="right")) - 1)
        e = self.elbow[i]
        a = self.q12[i]
        along, across = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        s = np.linspace(0.0, 1.0, 24)
        bend = self.scale * c["deflection_m"][i] * s * s * (3 - s) / 2  # a cantilever's shape
        pts = e + np.outer(s * cfg["l2"], along) + np.outer(bend, across)
        self.link1.set_data([0.0, e[0]], [0.0, e[1]])
        self.link2.set_data(pts[:, 0], pts[:, 1])
        self.spot.set_data([c["beam_x_m"][i]], [c["beam_y_m"][i]])
        tx, ty = c["tip_x_m"][i], c["tip_y_m"][i]
        mm = lambda k, o: 1e3 * (c[k][: i + 1] - o)  # noqa: E731
        self.z_path.set_data(1e3 * (c["cmd_x_m"] - tx), 1e3 * (c["cmd_y_m"] - ty))
        self.z_tip.set_data(mm("tip_x_m", tx), mm("tip_y_m", ty))
        self.z_beam.set_data(mm("beam_x_m", tx), mm("beam_y_m", ty))
        self.z_spot.set_data([1e3 * (c["beam_x_m"][i] - tx)], [1e3 * (c["beam_y_m"][i] - ty)])
        if self.image is not None:
            self.image.set_data(self.dataset.frame(tk))
        u = self.u0 + c["true_x_m"][i] / self.pitch
        v = self.v0 + c["true_y_m"][i] / self.pitch
        on = c["beam_on"][i] and -0.5 <= u <= cfg["width_px"] - 0.5 and -0.5 <= v <= cfg["height_px"] - 0.5
        self.d_true.set_data([u] if on else [], [v] if on else [])
        self.d_note.set_text("" if on else ("beam off" if not c["beam_on"][i] else "spot off the detector"))
        if c["meas_found"][i] > 0:
            self.d_meas.set_data([self.u0 + c["meas_x_m"][i] / self.pitch], [self.v0 + c["meas_y_m"][i] / self.pitch])
        else:
            self.d_meas.set_data([], [])
        self.cursor.set_xdata([tk, tk])
        self.band_cursor.set_xdata([tk, tk])
        mode = c["mode"][i]
        self.title.set_text(f"{cfg['name']}   t = {tk:6.3f} s")
        self.mode_text.set_text(mode.replace("_", " "))
        self.mode_text.set_color(MODE_COLORS.get(mode, "k"))
        canvas = self.fig.canvas
        canvas.restore_region(self.background)
        for a in self.moving:
            self.fig.draw_artist(a)
        return np.asarray(self.fig.canvas.buffer_rgba())[:, :, :3]

    def top_view_map(self):
        """Pixel (column, row from the top) of the top view's origin and pixels per metre."""
        tr = self.arm_ax.transData
        (ox, oy), (ux, _) = tr.transform([(0.0, 0.0), (1.0, 0.0)])
        (_, vy) = tr.transform([(0.0, 1.0)])[0]
        return {"origin_px": [float(ox), float(HEIGHT_PX - oy)], "px_per_m_x": float(ux - ox),
                "px_per_m_y": float(vy - oy)}

    def detector_box_px(self):
        """The detector inset's pixels: [left column, top row, right column, bottom row]."""
        x0, y0, x1, y1 = self.det_ax.get_window_extent().extents
        return [float(x0), float(HEIGHT_PX - y1), float(x1), float(HEIGHT_PX - y0)]

    def close(self):
        plt.close(self.fig)
