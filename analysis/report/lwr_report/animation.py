"""Animations of a run (lwr-report --animate): an MP4 (H.264, Debian's ffmpeg
with libx264) and a small GIF per run, both from the same frames.

A frame shows the links' capsules (scene_data.py: from the recorded
link_pose), the obstacles (up to 4, each its shape in its colour, where
obstacle_position has it at the frame's tick: moving obstacles move), the
desired flange path (dashed) and the flange's path so far, each obstacle's
contact force as a magenta arrow (ARROW_M_PER_N) ending on its contact point
(files without obstacle_force: the most loaded link's), the time and the monitor's mode as text in the mode's
colour, and in an inset the residuals |r_j| with r_relax and r_abort, the
mode intervals shaded as in the figures, and a cursor at the frame's time. Frame i shows the tick nearest to
t_i = i * speed / fps: --animate-speed 1 is real time, 0.2 (the default) five
times slower. Frames are drawn by matplotlib's Agg back end, the same
pixels on every run; the encoders are run single-threaded with bit-exact
flags, so the same file and options give the same MP4 and GIF bytes.
"""
import os
import shutil
import subprocess
import sys

import numpy as np
from matplotlib.lines import Line2D
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from .io import ReportInputError
from .run_figures import mark_modes
from .scene_data import FORCE_COLOR, SceneData, mode_color
from .style import JOINT_COLORS, plt

WIDTH, HEIGHT, DPI = 800, 600, 100  # MP4 frame size (pixels): even, as yuv420p needs
GIF_WIDTH = 480                     # the GIF is scaled down and takes every second frame
ARROW_M_PER_N = 0.002               # force arrow length: 2 mm per N (55 N: 11 cm)


def ffmpeg_path():
    """The ffmpeg program; ReportInputError naming --animate when it is missing."""
    path = shutil.which("ffmpeg")
    if path is None:
        raise ReportInputError("--animate: ffmpeg not found; allowed: with Debian's ffmpeg installed "
                               "(scripts/setup.sh installs it)")
    return path


def obstacle_artists(ax, o, p, span):
    """The artists of obstacle `o` (scene_data.Obstacle) at position p; a plane is a square of
    half-width `span` (m) around p."""
    style = dict(color=o.color, alpha=0.5, lw=0, zorder=0)
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    if o.shape == "sphere":
        r = o.radius
        return [ax.plot_surface(p[0] + r * np.cos(u) * np.sin(v), p[1] + r * np.sin(u) * np.sin(v),
                                p[2] + r * np.cos(v), **style)]
    if o.shape == "capsule":  # one surface: the upper half sphere moved up the axis, the lower down
        a = o.axis
        e1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(a, e1)
        u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 24), np.concatenate([np.linspace(0, np.pi / 2, 6),
                                                                          np.linspace(np.pi / 2, np.pi, 6)]))
        shift = np.where(np.arange(12) < 6, 0.5, -0.5)[:, None] * o.length
        xyz = [p[i] + o.radius * (np.cos(u) * np.sin(v) * e1[i] + np.sin(u) * np.sin(v) * e2[i] + np.cos(v) * a[i])
               + shift * a[i] for i in range(3)]
        return [ax.plot_surface(*xyz, **style)]
    if o.shape == "box":
        h = o.half_extents
        faces = []
        for axis in range(3):
            for sign in (-1, 1):
                others = [i for i in range(3) if i != axis]
                quad = []
                for s1, s2 in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                    c = np.zeros(3)
                    c[axis], c[others[0]], c[others[1]] = sign, s1, s2
                    quad.append(p + o.R @ (c * h))
                faces.append(quad)
        return [ax.add_collection3d(Poly3DCollection(faces, facecolor=o.color, edgecolor=o.color, alpha=0.35,
                                                     lw=0.5, zorder=0))]
    n = o.normal  # a plane: the solid half-space is below it
    t1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    quad = [p + span * (s1 * t1 + s2 * t2) for s1, s2 in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    return [ax.add_collection3d(Poly3DCollection([quad], facecolor=o.color, alpha=0.25, lw=0, zorder=0))]


def frame_times(t_end, fps, speed):
    """Times (s) of the frames: every speed / fps seconds of the run, from 0 to its end."""
    step = speed / fps
    return np.arange(int(np.floor(t_end / step + 1e-9)) + 1) * step


class Frame:
    """The figure of an animation, its artists made once and updated for each tick."""

    def __init__(self, d):
        self.d = d
        self.fig = plt.figure(figsize=(WIDTH / DPI, HEIGHT / DPI), dpi=DPI)
        self.ax = self.fig.add_axes([0.0, 0.19, 1.0, 0.76], projection="3d")
        self._scene()
        self.inset = self.fig.add_axes([0.08, 0.065, 0.88, 0.13])
        self._inset()
        self.text = self.fig.text(0.02, 0.955, "", fontsize=12, weight="bold", va="center")
        self.arrows = []

    def _scene(self):
        ax, d = self.ax, self.d
        lo, hi = d.bounds()
        lo[2] = max(lo[2], 0.0)  # the base stands on z = 0
        ax.set(xlim=(lo[0], hi[0]), ylim=(lo[1], hi[1]), zlim=(lo[2], hi[2]))
        ax.set_box_aspect(tuple(hi - lo), zoom=1.3)  # equal scales on the three axes
        ax.view_init(elev=20, azim=-130)
        ax.computed_zorder = False  # drawn in zorder: the obstacle, the paths and links, the force arrow on top
        ax.set_xlabel("x (m)", fontsize=8)
        ax.set_ylabel("y (m)", fontsize=8)
        ax.set_zlabel("z (m)", fontsize=8)
        ax.tick_params(labelsize=7, pad=0)
        self.span = 0.5 * float(np.max(hi - lo))  # half-width of a plane's square
        # Each obstacle's artists and the tick they show: redrawn only when it has moved.
        self.obstacles = [[o, obstacle_artists(ax, o, o.positions[0], self.span), 0] for o in d.obstacles]
        ax.plot(*d.desired.T, "k--", lw=1, label="desired flange path")
        self.path = ax.plot([], [], [], color="0.3", lw=1.5, label="flange path")[0]
        self.links = [ax.plot([], [], [], color=JOINT_COLORS[j], lw=max(2.0, 250 * d.radii[j]),
                              solid_capstyle="round", label=f"link {j + 1}")[0] for j in range(7)]
        handles, labels = ax.get_legend_handles_labels()
        handles = [Line2D([], [], color=h.get_color(), ls=h.get_linestyle(), lw=min(h.get_linewidth(), 5))
                   for h in handles]
        ax.legend(handles, labels, loc="upper left", fontsize=7, ncol=1)

    def _inset(self):
        d, ax = self.d, self.inset
        mark_modes(ax, d.t, d.mode, d.mode_names)
        for j in range(7):
            ax.plot(d.t, np.abs(d.r[:, j]), color=JOINT_COLORS[j], lw=0.8)
        for key, style in (("monitor.r_relax", "--"), ("monitor.r_abort", "-.")):
            if key in d.thresholds:
                ax.axhline(d.thresholds[key], color="k", ls=style, lw=0.8, label=key.split(".")[1])
        if d.thresholds:
            ax.legend(fontsize=6, loc="upper right", ncol=2)
        self.cursor = ax.axvline(0.0, color="k", lw=0.8)
        ax.set_xlim(d.t[0], d.t[-1])
        ax.set_ylabel("|r_j| (N·m)", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.set_xlabel("t (s)", fontsize=6, labelpad=1)

    def draw(self, k):
        """RGB pixels [HEIGHT, WIDTH, 3] of tick k."""
        d = self.d
        for j, line in enumerate(self.links):
            ends = d.capsules[k, j]
            line.set_data_3d(ends[:, 0], ends[:, 1], ends[:, 2])
        if d.flange is not None:
            self.path.set_data_3d(*d.flange[:k + 1].T)
        for entry in self.obstacles:
            o, artists, shown = entry
            if o.moving and (o.positions[k] != o.positions[shown]).any():
                for art in artists:
                    art.remove()
                entry[1:] = [obstacle_artists(self.ax, o, o.positions[k], self.span), k]
        for arrow in self.arrows:
            arrow.remove()
        self.arrows = []
        for point, f in d.contacts(k):
            tail = point - f * ARROW_M_PER_N  # the arrow ends on the contact point, pushing the link
            self.arrows.append(self.ax.quiver(*tail, *(f * ARROW_M_PER_N), color=FORCE_COLOR, lw=3,
                                              arrow_length_ratio=0.3, zorder=5))
        name = d.mode_names[d.mode[k]]
        total = np.linalg.norm(d.force[k], axis=1).max()
        force = f", contact {total:.1f} N" if total > 0 else ""
        self.text.set_text(f"{d.name}   t = {d.t[k]:.3f} s   mode: {name}{force}")
        self.text.set_color(mode_color(name))
        self.cursor.set_xdata([d.t[k], d.t[k]])
        self.fig.canvas.draw()
        return np.asarray(self.fig.canvas.buffer_rgba())[:, :, :3]

    def close(self):
        plt.close(self.fig)


def ffmpeg_command(ffmpeg, fps, mp4, gif):
    """One ffmpeg reading raw RGB frames on stdin and writing both files: the MP4 at full size,
    the GIF from every second frame, scaled to GIF_WIDTH, with one palette for the whole run."""
    graph = (f"[0:v]split=2[m][g];[g]select='not(mod(n\\,2))',setpts=N/({fps}/2)/TB,"
             f"scale={GIF_WIDTH}:-2:flags=lanczos,split[g1][g2];[g1]palettegen=stats_mode=full[p];"
             f"[g2][p]paletteuse=dither=bayer:bayer_scale=3[gif]")
    exact = ["-fflags", "+bitexact", "-flags:v", "+bitexact", "-map_metadata", "-1"]
    return [ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
            "-s", f"{WIDTH}x{HEIGHT}", "-r", f"{fps}", "-i", "-", "-filter_complex", graph, "-threads", "1",
            "-map", "[m]", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "23", "-x264-params", "threads=1",
            "-movflags", "+faststart", *exact, mp4,
            "-map", "[gif]", "-r", f"{fps / 2}", *exact, gif]


def progress(name, i, n):
    """A progress bar on stderr: redrawn in place on a terminal, every quarter otherwise."""
    done = int(30 * (i + 1) / n)
    line = f"lwr-report: animating {name} [{'#' * done}{'.' * (30 - done)}] {i + 1}/{n} frames"
    if sys.stderr.isatty():
        print("\r" + line, end="\n" if i + 1 == n else "", file=sys.stderr, flush=True)
    elif (i + 1) in (n, max(1, n // 4), max(1, n // 2), max(1, 3 * n // 4)):
        print(line, file=sys.stderr, flush=True)


def animate_run(s, out, fps, speed):
    """Writes OUT/<run>_animation.mp4 and .gif; returns their names and the number of frames."""
    d = SceneData(s)
    times = frame_times(float(d.t[-1]), fps, speed)
    mp4, gif = (os.path.join(out, f"{s.name}_animation.{ext}") for ext in ("mp4", "gif"))
    frame = Frame(d)
    proc = subprocess.Popen(ffmpeg_command(ffmpeg_path(), fps, mp4, gif), stdin=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    try:
        for i, time in enumerate(times):
            proc.stdin.write(frame.draw(d.tick_at(time)).tobytes())
            progress(s.name, i, len(times))
        proc.stdin.close()
    except BrokenPipeError:
        pass
    finally:
        frame.close()
        err = proc.stderr.read().decode(errors="replace")
        proc.wait()
    if proc.returncode != 0:
        reason = err.strip().splitlines()[-1] if err.strip() else f"exit {proc.returncode}"
        raise OSError(28 if "No space" in err else 5, f"ffmpeg failed: {reason}", mp4)
    return [os.path.basename(mp4), os.path.basename(gif)], len(times)
