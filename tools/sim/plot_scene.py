"""The cell in 3D for isc-sim's pictures: both arms, the collision shapes, the object frame,
the planned trajectory with its control points and travelled part, the pre-grasp pose and the
camera frustum, from scene.json (geometry, events) and scene.csv (the cell at 10 Hz, posed by
isc-sim with the firmware's own Viper model: nothing here computes kinematics). Used by
plot_run.py for scene.png and the --animate animation."""
import math

import numpy as np

ARM_COLOURS = {"ga": "tab:blue", "ca": "0.45"}


def rotation(qw, qx, qy, qz):
    """Rotation matrix of a unit quaternion (w, x, y, z)."""
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]])


def frame(row, prefix):
    """(R, p) of a pose column group (prefix_x … prefix_qz) of a scene.csv row."""
    p = np.array([row[f"{prefix}_{a}"] for a in "xyz"])
    return rotation(*(row[f"{prefix}_q{a}"] for a in "wxyz")), p


def points(row, prefix, n):
    return np.array([[row[f"{prefix}_{i}_{a}"] for a in "xyz"] for i in range(n)])


def box_edges(half):
    """The 12 edges of a box of half extents `half`, centred at the origin."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * half
    return [(corners[i], corners[j]) for i in range(8) for j in range(i + 1, 8)
            if np.count_nonzero(np.abs(corners[i] - corners[j]) > 1e-12) == 1]


def draw_shapes(ax, shapes, row, handles):
    for i, s in enumerate(shapes):
        R, p = frame(row, f"shape_{i + 1}") if f"shape_{i + 1}_x" in row else (np.eye(3), np.zeros(3))
        world = s["owner"] == "world"
        colour = "goldenrod" if world else "lightsteelblue"
        label = "collision shapes (world)" if world else "collision shapes (arms)"
        if s["kind"] == "box":
            half = np.array(s["half_extents"]) + s["radius"]
            for a, b in box_edges(half):
                a, b = R @ a + p, R @ b + p
                h, = ax.plot(*zip(a, b), color=colour, lw=1.0)
        elif s["kind"] == "capsule":
            a, b = R @ np.array(s["a"]) + p, R @ np.array(s["b"]) + p
            # A capsule's radius in points: about the size it has at this scale.
            h, = ax.plot(*zip(a, b), color=colour, lw=max(2.0, 200 * s["radius"]), alpha=0.6, solid_capstyle="round")
        elif s["kind"] == "sphere":
            h = ax.scatter(*p, color=colour, s=(300 * s["radius"]) ** 2, alpha=0.5)
        else:
            v = np.array(s.get("vertices", [[0, 0, 0]])) @ R.T + p
            h = ax.scatter(v[:, 0], v[:, 1], v[:, 2], color=colour, s=6)
        handles.setdefault(label, h)


def draw_frustum(ax, R, p, half_fov, depth=0.3):
    corners = [R @ np.array([sx * half_fov * depth, sy * half_fov * depth, depth]) + p
               for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    h = None
    for i in range(4):
        h, = ax.plot(*zip(p, corners[i]), color="0.25", lw=0.7)
        ax.plot(*zip(corners[i], corners[(i + 1) % 4]), color="0.25", lw=0.7)
    return h


def draw_axes(ax, R, p, length, lw=1.5):
    for k, c in enumerate(("r", "g", "b")):
        ax.plot(*zip(p, p + length * R[:, k]), color=c, lw=lw)


def draw_cell(ax, scene, row, control_points):
    """Everything at one scene.csv row; returns {label: artist} for a legend."""
    handles = {}
    draw_shapes(ax, scene.get("shapes", []), row, handles)
    for arm, label in (("ga", "gripper arm"), ("ca", "camera arm")):
        pts = points(row, arm, 9)
        handles[label], = ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-o", color=ARM_COLOURS[arm], ms=2.5, lw=2.5)
    path = points(row, "path", 41)
    handles["planned trajectory"], = ax.plot(path[:, 0], path[:, 1], path[:, 2], color="tab:cyan", lw=1.5)
    k = int(math.floor(row["u"] * 40))
    done = np.vstack([path[: k + 1], frame(row, "gripper")[1]])
    handles["travelled part"], = ax.plot(done[:, 0], done[:, 1], done[:, 2], color="tab:orange", lw=2.5)
    cps = np.array([[row[f"cp_{i}_{a}"] for a in "xyz"] for i in range(1, control_points + 1)])
    handles["control points"], = ax.plot(cps[:, 0], cps[:, 1], cps[:, 2], "--o", color="tab:purple", ms=3, lw=0.8)
    Ro, po = frame(row, "object")
    draw_axes(ax, Ro, po, 0.08)
    handles["object frame (x y z: r g b)"] = ax.scatter(*po, color="tab:red", s=25)
    Rg, pg = frame(row, "goal")
    handles["pre-grasp pose"] = ax.scatter(*pg, color="tab:green", marker="*", s=60)
    draw_axes(ax, Rg, pg, 0.04, lw=1.0)
    Rc, pc = frame(row, "camera")
    handles["camera frustum"] = draw_frustum(ax, Rc, pc, scene.get("camera_half_fov", 0.6))
    ax.set_xlim(-0.3, 1.0)
    ax.set_ylim(-0.5, 1.0)
    ax.set_zlim(-0.1, 1.1)
    # Zoomed out a little: the z label stays inside the panel (at 1 it was cut to "7 (m)").
    ax.set_box_aspect((1.3, 1.5, 1.2), zoom=0.86)
    ax.set_xlabel("x (m)", fontsize=8)
    ax.set_ylabel("y (m)", fontsize=8)
    ax.set_zlabel("z (m)", fontsize=8)
    ax.tick_params(labelsize=6)
    ax.view_init(elev=22, azim=-55)
    return handles
