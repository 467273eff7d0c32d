"""The scene of one run, like the paper's Fig. 1: the arm's capsules and the
sphere at t = 0, at first contact, at peak force and at the end of the run,
with the desired flange path and the elbow's trace over the whole run (the
elbow: joint 4's centre, the origin of DH frame 3), a dot where the elbow is
at the panel's time. Poses from q with the model's kinematics (kinematics.py).
"""
import numpy as np

from .style import JOINT_COLORS, plt, save

ELBOW_FRAME = 3  # DH frame 3 sits on joint 4's axis: the elbow


def scene_ticks(s):
    """(title, tick) of the scene's panels: t = 0, first contact, peak force, the end."""
    f = np.linalg.norm(s.g["contact_force"][:], axis=2).max(axis=1)
    pen = s.g["penetration"][:].max(axis=1)
    ticks = [("t = 0", 0)]
    if (pen > 0).any():
        ticks.append((f"first contact, t = {s.t[np.argmax(pen > 0)]:.3f} s", int(np.argmax(pen > 0))))
        ticks.append((f"peak force, t = {s.t[np.argmax(f)]:.3f} s", int(np.argmax(f))))
    last = len(s.t) - 1
    if last > 0:
        ticks.append((f"final pose, t = {s.t[last]:.3f} s", last))
    return ticks


def elbow_trace(arm, q):
    """World position (m) of the elbow at every row of q."""
    return np.array([arm.frames(qk)[ELBOW_FRAME - 1][:3, 3] for qk in q])


def scene_panel(ax, s, arm, q_k, elbow, k, first):
    a = s.g.attrs
    for link, p0, p1, r in arm.capsule_segments(q_k):
        ax.plot(*zip(p0, p1), color=JOINT_COLORS[link - 1], lw=max(2.0, 120 * r), solid_capstyle="round",
                label=f"link {link}" if first else None)
    if a.get("obstacle.enabled", 1.0):
        centre, radius = np.array(a["obstacle.center"]), float(a["obstacle.radius"])
        u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
        ax.plot_surface(centre[0] + radius * np.cos(u) * np.sin(v), centre[1] + radius * np.sin(u) * np.sin(v),
                        centre[2] + radius * np.cos(v), color="tab:red", alpha=0.6)
    path = s.g["x_d"][:, :3]
    ax.plot(path[:, 0], path[:, 1], path[:, 2], "k--", lw=1, label="desired flange path" if first else None)
    ax.plot(elbow[:, 0], elbow[:, 1], elbow[:, 2], color="0.35", lw=1.2, label="elbow trace" if first else None)
    ax.scatter(*elbow[k], color="0.2", s=14, depthshade=False)
    ax.set(xlim=(-0.1, 0.9), ylim=(-0.6, 0.6), zlim=(0, 1.0))
    ax.set_xlabel("x (m)", labelpad=2, fontsize=8)
    ax.set_ylabel("y (m)", labelpad=2, fontsize=8)
    ax.set_zlabel("z (m)", labelpad=2, fontsize=8)
    ax.tick_params(labelsize=7, pad=0)
    # zoom < 1 shrinks the box inside its panel so the axis labels stay inside the figure
    ax.set_box_aspect((1.0, 1.2, 1.0), zoom=0.92)
    ax.view_init(elev=20, azim=-130)


def scene_figure(s, arm, out, formats):
    q = s.g["q"][:]
    ticks = scene_ticks(s)
    elbow = elbow_trace(arm, q)
    fig = plt.figure(figsize=(3.9 * len(ticks), 4.2))
    for i, (label, k) in enumerate(ticks):
        ax = fig.add_subplot(1, len(ticks), i + 1, projection="3d")
        scene_panel(ax, s, arm, q[k], elbow, k, i == 0)
        ax.set_title(label, fontsize=9)
    fig.legend(loc="lower center", ncol=9, fontsize=7)
    fig.suptitle(f"{s.title}: scene", fontsize=10)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.08, top=0.92, wspace=0.0)
    return save(fig, out, f"{s.name}_scene", formats, rect=None, layout=False)
