"""What the animation and the HTML viewer show of one run, from the file alone:
the links' capsules at every tick (placed from the recorded `link_pose`, or,
for files written before it existed, from q with the run's own model file),
the obstacles (up to 4, each its shape, at its recorded position of every
tick), the flange path and its reference, the contact forces, the mode and
the residuals with their thresholds (docs/schema.md)."""
import numpy as np

from .io import ReportInputError
from .scene_figures import rotation

# Colours of the mode text and of the viewer's mode band, by mode name (names from the file).
MODE_COLORS = {"tracking": "#2e7d32", "reacting": "#ef6c00", "relaxed": "#1565c0", "aborted": "#c62828",
               "stopped": "#616161"}
OTHER_MODE_COLOR = "#6a1b9a"
FORCE_COLOR = "#ff00ff"  # the contact force arrow: a colour nothing else in a frame has
# Obstacles 1..4: tab:red (the paper's sphere, as in the figures), then colours no link has.
OBSTACLE_COLORS = ("#d62728", "#bcbd22", "#17becf", "#7f7f7f")
MAX_OBSTACLES = 4  # model/types.h kMaxObstacles


def mode_color(name):
    return MODE_COLORS.get(name, OTHER_MODE_COLOR)


def quaternion_matrices(qwxyz):
    """Rotation matrices [..., 3, 3] of unit quaternions [..., 4] (w, x, y, z)."""
    w, x, y, z = (qwxyz[..., i] for i in range(4))
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1)], axis=-2)


def link_frames(g, arm):
    """(positions [N, 7, 3], rotations [N, 7, 3, 3]) of the DH frames of links 1..7 at every
    tick, and where they come from: the dataset link_pose, else q and the model's kinematics."""
    if "link_pose" in g:
        pose = g["link_pose"][:]
        if pose.ndim != 3 or pose.shape[1:] != (7, 7):
            raise ReportInputError(f"/runs/{g.name.split('/')[-1]}/link_pose has shape {pose.shape}; "
                                   "allowed: [N, 7, 7] (docs/schema.md)")
        return pose[:, :, :3], quaternion_matrices(pose[:, :, 3:]), "link_pose"
    frames = np.array([arm.frames(qk) for qk in g["q"][:]])  # [N, 7, 4, 4]
    return frames[:, :, :3, 3], frames[:, :, :3, :3], "q and the model's kinematics"


def attr_text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


class Obstacle:
    """Obstacle `index` (1..4) of a run: its shape and size parameters (docs/options.md,
    "Obstacles") and its position at every tick (`obstacle_position`; files without it: the
    options' centre throughout). Obstacles translate only: the orientation is the options'."""

    def __init__(self, g, index, n):
        a, prefix = g.attrs, ("obstacle." if index == 1 else f"obstacle.{index}.")
        self.index, self.color = index, OBSTACLE_COLORS[index - 1]
        self.shape = attr_text(a.get(prefix + "shape", "sphere"))
        if self.shape not in ("sphere", "capsule", "box", "plane"):
            raise ReportInputError(f"{g.name}: {prefix}shape is '{self.shape}'; allowed: sphere, capsule, box, plane")
        vec = lambda key: np.asarray(a[prefix + key], dtype=float).reshape(3)  # noqa: E731
        self.radius = float(a[prefix + "radius"]) if self.shape in ("sphere", "capsule") else None
        self.axis = self.half_extents = self.normal = None
        self.R = np.eye(3)
        if self.shape == "capsule":
            self.axis = vec("axis") / np.linalg.norm(vec("axis"))
            self.length = float(a[prefix + "length"])
        elif self.shape == "box":
            self.half_extents, self.R = vec("half_extents"), rotation(vec("rotation"))
        elif self.shape == "plane":
            self.normal = vec("normal") / np.linalg.norm(vec("normal"))
        if "obstacle_position" in g:
            self.positions = np.asarray(g["obstacle_position"][:, index - 1], dtype=float)
        else:
            self.positions = np.repeat(vec("center")[None, :], n, axis=0)
        self.moving = bool((self.positions != self.positions[:1]).any())

    def extent(self):
        """The points a box around the scene must hold (a plane: its point only)."""
        p = self.positions
        if self.shape == "plane":
            return p
        if self.shape == "box":
            r = np.abs(self.R) @ self.half_extents
        else:
            r = self.radius + (0.5 * self.length * np.abs(self.axis) if self.shape == "capsule" else 0.0)
        return np.concatenate([p - r, p + r])


def obstacles_of(g, n):
    """The obstacles in the scene of run group `g` (enabled ones; obstacle 1 by default)."""
    a, out = g.attrs, []
    for i in range(1, MAX_OBSTACLES + 1):
        prefix = "obstacle." if i == 1 else f"obstacle.{i}."
        if prefix + "center" in a and a.get(prefix + "enabled", 1.0 if i == 1 else 0.0):
            out.append(Obstacle(g, i, n))
    return out


class SceneData:
    """One run's scene over its ticks, SI units, links 1..7 at index 0..6."""

    def __init__(self, s):
        g, arm = s.g, s.model.arm
        self.name, self.t, self.mode, self.mode_names = s.name, s.t, s.mode, s.mode_names
        p, R, self.pose_source = link_frames(g, arm)
        # Capsule end points [N, 7, 2, 3] and radii [7] of the run's own model file.
        ends = np.array([[arm.capsules[k][0], arm.capsules[k][1]] for k in range(1, 8)])  # [7, 2, 3]
        self.capsules = np.einsum("nkij,kej->nkei", R, ends) + p[:, :, None, :]
        self.radii = np.array([arm.capsules[k][2] for k in range(1, 8)])
        a = g.attrs
        self.obstacles = obstacles_of(g, len(self.t))
        self.flange = g["x"][:, :3] if "x" in g else None
        self.desired = g["x_d"][:, :3]
        self.force = g["contact_force"][:]  # [N, 7, 3]
        self.point = g["contact_point"][:] if "contact_point" in g else self.capsules.mean(axis=2)
        # Per obstacle (index i-1): the sum of its forces and its strongest link's contact point.
        self.obstacle_force = g["obstacle_force"][:] if "obstacle_force" in g else None
        self.obstacle_point = g["obstacle_point"][:] if "obstacle_point" in g else None
        self.r = g["r"][:]
        self.thresholds = {key: float(a[key]) for key in ("monitor.r_relax", "monitor.r_abort")
                           if key in a and float(a[key]) > 0}

    def tick_at(self, time):
        """The tick nearest to `time` (s)."""
        k = int(np.searchsorted(self.t, time))
        if k >= len(self.t):
            return len(self.t) - 1
        if k > 0 and time - self.t[k - 1] <= self.t[k] - time:
            return k - 1
        return k

    def strongest_contact(self, k):
        """(point, force) of the link with the largest contact force at tick k, or None."""
        norms = np.linalg.norm(self.force[k], axis=1)
        j = int(np.argmax(norms))
        return (self.point[k, j], self.force[k, j]) if norms[j] > 0 else None

    def contacts(self, k):
        """[(point, force)] of the contacts at tick k: one per obstacle that touches, from
        obstacle_force and obstacle_point; files without them: the most loaded link's."""
        if self.obstacle_force is None or self.obstacle_point is None:
            c = self.strongest_contact(k)
            return [] if c is None else [c]
        return [(self.obstacle_point[k, i], self.obstacle_force[k, i]) for i in range(self.obstacle_force.shape[1])
                if np.linalg.norm(self.obstacle_force[k, i]) > 0]

    def bounds(self):
        """(low, high) corners of a box holding the arm, the paths and the obstacle over the run."""
        pts = [self.capsules.reshape(-1, 3), self.desired]
        pts += [o.extent() for o in self.obstacles]
        allp = np.concatenate(pts)
        return allp.min(axis=0) - 0.1, allp.max(axis=0) + 0.1
