"""The scene of one run, like the paper's Fig. 1: the arm's capsules and the
obstacles (each in its shape, where `obstacle_position` has it at that tick;
older files: the sphere of obstacle.center) at t = 0, at first contact, at peak force and at the end of the run,
with the desired flange path (whatever its shape: the line, a path through
waypoints, marked, or a joint move), the flange's own path and the elbow's
trace over the whole run (the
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


def rotation(vector):
    """The rotation matrix of a rotation vector (axis times angle; Rodrigues)."""
    angle = float(np.linalg.norm(vector))
    if angle == 0.0:
        return np.eye(3)
    k = np.asarray(vector, float) / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def draw_obstacle(ax, a, prefix, centre):
    """Obstacle `prefix` ("obstacle." or "obstacle.N.") of the run's attributes `a`, centred at `centre`."""
    shape = a.get(prefix + "shape", "sphere")
    shape = shape.decode() if isinstance(shape, bytes) else shape
    if shape in ("sphere", "capsule"):
        radius = float(a[prefix + "radius"])
        u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
        ball = [radius * np.cos(u) * np.sin(v), radius * np.sin(u) * np.sin(v), radius * np.cos(v)]
        ends = [centre]
        if shape == "capsule":
            axis = np.asarray(a[prefix + "axis"], float)
            half = 0.5 * float(a[prefix + "length"]) * axis / np.linalg.norm(axis)
            ends = [centre - half, centre + half]
            ax.plot(*zip(*ends), color="tab:red", lw=max(2.0, 120 * radius), alpha=0.6, solid_capstyle="round")
        for e in ends:
            ax.plot_surface(e[0] + ball[0], e[1] + ball[1], e[2] + ball[2], color="tab:red", alpha=0.6)
    elif shape == "box":
        R, h = rotation(a[prefix + "rotation"]), np.asarray(a[prefix + "half_extents"], float)
        corners = [np.array([sx, sy, sz]) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        for i, c in enumerate(corners):
            for j in range(i + 1, len(corners)):
                if np.abs(c - corners[j]).sum() == 2:  # the 12 edges: corners that differ in one sign
                    ax.plot(*zip(centre + R @ (c * h), centre + R @ (corners[j] * h)), color="tab:red", lw=1.2)
    elif shape == "plane":
        n = np.asarray(a[prefix + "normal"], float)
        n = n / np.linalg.norm(n)
        t1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        g1, g2 = np.meshgrid(np.linspace(-0.3, 0.3, 2), np.linspace(-0.3, 0.3, 2))
        patch = [centre[i] + g1 * t1[i] + g2 * t2[i] for i in range(3)]
        ax.plot_surface(*patch, color="tab:red", alpha=0.3)


def draw_obstacles(ax, s, k):
    a = s.g.attrs
    positions = s.g["obstacle_position"][k] if "obstacle_position" in s.g else None
    for i in range(1, 5):
        prefix = "obstacle." if i == 1 else f"obstacle.{i}."
        if prefix + "center" not in a or not a.get(prefix + "enabled", 1.0 if i == 1 else 0.0):
            continue
        centre = np.asarray(positions[i - 1] if positions is not None else a[prefix + "center"], float)
        draw_obstacle(ax, a, prefix, centre)


def waypoint_positions(a, start):
    """World positions [N, 3] of the enabled waypoints of a trajectory.type waypoints run
    (docs/options.md, "Paths"); `start` is where the path starts (x_d at t = 0)."""
    text = lambda v: v.decode() if isinstance(v, bytes) else str(v)  # noqa: E731
    if text(a.get("trajectory.type", "line")) != "waypoints":
        return np.zeros((0, 3))
    out = []
    for i in range(1, 7):
        prefix = "waypoint." if i == 1 else f"waypoint.{i}."
        if prefix + "position" not in a or not a.get(prefix + "enabled", 1.0 if i == 1 else 0.0):
            break
        p = np.asarray(a[prefix + "position"], float)
        out.append(start + p if text(a[prefix + "frame"]) == "start" else p)
    return np.array(out).reshape(-1, 3)


def scene_panel(ax, s, arm, q_k, elbow, k, first):
    for link, p0, p1, r in arm.capsule_segments(q_k):
        ax.plot(*zip(p0, p1), color=JOINT_COLORS[link - 1], lw=max(2.0, 120 * r), solid_capstyle="round",
                label=f"link {link}" if first else None)
    draw_obstacles(ax, s, k)
    path = s.g["x_d"][:, :3]
    ax.plot(path[:, 0], path[:, 1], path[:, 2], "k--", lw=1, label="desired flange path" if first else None)
    if "x" in s.g:
        flange = s.g["x"][:, :3]
        ax.plot(flange[:, 0], flange[:, 1], flange[:, 2], color="tab:orange", lw=0.8,
                label="flange path" if first else None)
    points = waypoint_positions(s.g.attrs, path[0])
    if len(points):
        ax.scatter(points[:, 0], points[:, 1], points[:, 2], marker="x", color="k", s=22, depthshade=False,
                   label="waypoints" if first else None)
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
    fig.legend(loc="lower center", ncol=6, fontsize=7)
    fig.suptitle(f"{s.title}: scene", fontsize=10)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.08, top=0.92, wspace=0.0)
    return save(fig, out, f"{s.name}_scene", formats, rect=None, layout=False)
