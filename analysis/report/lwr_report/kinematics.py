"""Standard-DH forward kinematics of the model file (model/lwr4_params.yaml),
independent of the C++ code, for the scene figure: the frames of links 1..7
and their collision capsules."""
import math
import os

import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_MODEL = os.path.normpath(os.path.join(HERE, "..", "..", "..", "model", "lwr4_params.yaml"))


class Arm:
    def __init__(self, path=None, parameters=None):
        if parameters is None:
            with open(path) as fh:
                parameters = yaml.safe_load(fh)
        p = parameters
        self.dh = [(r["a"], r["alpha"], r["d"], r.get("theta_offset", 0.0)) for r in p["kinematics"]["dh"]]
        shapes = [s for s in p["collision_geometry"]["shapes"] if s["link"] >= 1]
        self.capsules = {s["link"]: (np.array(s["p0_dh"]), np.array(s["p1_dh"]), s["radius"]) for s in shapes}

    @classmethod
    def from_parameters(cls, p):
        """The arm of an already parsed model file (a dict)."""
        return cls(parameters=p)

    def frames(self, q):
        """World poses (4x4) of the DH frames 1..7 at joint positions q (rad)."""
        T = np.eye(4)
        out = []
        for (a, alpha, d, th0), qi in zip(self.dh, q):
            ct, st = math.cos(qi + th0), math.sin(qi + th0)
            ca, sa = math.cos(alpha), math.sin(alpha)
            A = np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])
            T = T @ A
            out.append(T.copy())
        return out

    def capsule_segments(self, q):
        """(link 1..7, end point 0, end point 1, radius) of every capsule, world frame, m."""
        segs = []
        for k, T in enumerate(self.frames(q), start=1):
            p0, p1, r = self.capsules[k]
            segs.append((k, T[:3, :3] @ p0 + T[:3, 3], T[:3, :3] @ p1 + T[:3, 3], r))
        return segs
