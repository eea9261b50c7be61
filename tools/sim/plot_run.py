#!/usr/bin/env python3
"""Pictures that explain one isc-sim run, in the style of the paper's Figs. 7 and 8.

    plot_run.py OUT_DIR [SCENARIO] [--animate]

Reads OUT_DIR/telemetry.csv, plan_costs.csv, summary.json, scene.json and scene.csv; writes
  commands_cues_costs.png  λ, λ_u; cues f; H_JL and H_S along the plan and ∫H du over time
  joints.png               every joint of both arms against its limits: the gripper arm's cost
                           bands, the camera arm's soft limits and its servo's pull band
  haptics.png              the PSPM reservoir, the cue f and the rendered force τ
  image_plane.png          gripper, object and the servo's features (mid-point, spread) in the
                           camera image against the field of view and the servo's goal (img_*
                           columns when the telemetry has them, else projected from the truth)
  scene.png                the cell at the run's events (first constraint, cue peaks, end)
  run.mp4 (--animate)      the run, through ffmpeg (run.gif when ffmpeg is missing)
On every time plot: the scenario's hand windows shaded and labelled with their DOFs, faults
as red lines, the run's events as grey ones; legends sit above the axes, never on the data.
Only the tools need matplotlib; the firmware never does.
"""

import sys

if __name__ == "__main__" and any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip())  # before matplotlib is imported: help works without it
    sys.exit(0)

import csv
import json
import math
import os

try:
    import tomllib  # Python 3.11: only for shading the scenario's hand windows
except ImportError:
    tomllib = None

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_scene  # noqa: E402

DOF_COLOURS = ("tab:blue", "tab:orange", "tab:green")


def read_csv(path):
    if not os.path.exists(path):
        return {}
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def window_label(w):
    """Which DOFs a hand window moves: 'λ1 0.27, λ2 0.25' or 'λu 1'."""
    parts = [f"λ{i + 1} {v:g}" for i, v in enumerate(w.get("lambda", [])) if v]
    if w.get("lambda_u"):
        parts.append(f"λu {w['lambda_u']:g}")
    return ", ".join(parts) or "hand at rest"


def legend_above(ax, handles=None, labels=None, ncol=4):
    """A legend in a strip above the axes: it can never hide a curve."""
    if handles is None:
        handles, labels = ax.get_legend_handles_labels()
    ax.legend(handles, labels, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=ncol, fontsize=7,
              frameon=False, borderaxespad=0.2, handlelength=1.8, columnspacing=1.0)


def mark_run(axes, windows, faults, events, label_windows=True):
    """Shaded hand windows (labelled on the first axes), faults and events as vertical lines."""
    for i, w in enumerate(windows):
        for a in axes:
            a.axvspan(w["from_s"], w["to_s"], color="0.93", zorder=0)
        if label_windows:
            top = axes[0]
            # Windows that overlap get their labels on different rows.
            row = sum(1 for v in windows[:i] if v["to_s"] > w["from_s"] and v["from_s"] < w["to_s"])
            top.text(w["from_s"], 1.0 - 0.09 * (row + 1), " " + window_label(w), transform=top.get_xaxis_transform(),
                     fontsize=6.5, color="0.35", va="bottom", clip_on=True)
    for f in faults:
        for a in axes:
            a.axvline(f["t"], color="tab:red", lw=0.9, alpha=0.8, zorder=1)
        axes[-1].text(f["t"], 0.02, " " + f["kind"], transform=axes[-1].get_xaxis_transform(), rotation=90,
                      fontsize=6.5, color="tab:red", va="bottom")
    for e in events:
        if e["category"] == "fault" or e["kind"] == "end":
            continue
        for a in axes:
            a.axvline(e["t"], color="0.45", lw=0.7, ls=":", zorder=1)


def commands_cues_costs(out, title, d, plan, marks):
    t = d["t"]
    fig, ax = plt.subplots(3, 1, figsize=(9, 8.6), sharex=True, constrained_layout=True)
    mark_run(ax, *marks)
    for k, c in zip(("lambda_1", "lambda_2", "lambda_3"), DOF_COLOURS):
        ax[0].plot(t, d[k], color=c, label=k.replace("lambda_", "λ"))
    ax[0].set_ylabel("λ1, λ2, λ3")
    # λ_u is a fraction of the speed limit (≤ 1), λ a rate of order 1e-2: one axis each.
    ru = ax[0].twinx()
    ru.plot(t, d["lambda_u"], color="k", ls="--", label="λu (right)")
    ru.set_ylabel("λu")
    h0, h1 = ax[0].get_legend_handles_labels(), ru.get_legend_handles_labels()
    legend_above(ax[0], h0[0] + h1[0], h0[1] + h1[1])
    for k, c in zip(("f_1", "f_2", "f_3"), DOF_COLOURS):
        ax[1].plot(t, d[k], color=c, label=k)
    ax[1].set_ylabel("cues f (N)")
    legend_above(ax[1], ncol=3)
    if plan:
        # What the paper's Figs. 7c/8c show: which constraint the plan runs into.
        ax[2].plot(plan["t"], plan["max_H_JL"], color="tab:red", label="H_JL (max along the plan)")
        ax[2].plot(plan["t"], plan["max_H_S"], color="tab:purple", label="H_S (max along the plan)")
    ax[2].plot(t, d["H_JL"], color="tab:red", ls="--", lw=0.8, label="H_JL (current pose)")
    ax[2].plot(t, d["H_S"], color="tab:purple", ls="--", lw=0.8, label="H_S (current pose)")
    ax[2].set_ylabel("costs")
    ax[2].set_xlabel("t (s)")
    right = ax[2].twinx()
    right.plot(t, d["H_traj"], color="k", ls=":", label="∫H du (right)")
    right.set_ylabel("∫H du")
    lines, more = ax[2].get_legend_handles_labels(), right.get_legend_handles_labels()
    legend_above(ax[2], lines[0] + more[0], lines[1] + more[1], ncol=3)
    fig.suptitle(f"{title}: commands, cues and costs (shaded: the hand's windows; red: faults; dotted: events)",
                 fontsize=9)
    fig.savefig(os.path.join(out, "commands_cues_costs.png"), dpi=110)
    plt.close(fig)


def joints(out, title, d, scene, marks, system):
    """Every joint of both arms against its limits (docs/simulation.md): left the gripper arm
    (measured, commanded, the joint-limit cost's band q_th inside each limit), right the camera
    arm (measured; its soft limits, limit -/+ margin, where the camera servo's velocity damper
    stops it, and inside them the servo's pull band `[camera_servo] joint_limit_band_rad`)."""
    arms = scene.get("joint_limits", {})
    servo_band = system.get("camera_servo", {}).get("joint_limit_band_rad")
    t = d["t"]
    fig, ax = plt.subplots(6, 2, figsize=(12, 13), sharex=True, constrained_layout=True)
    for col, (arm, column) in enumerate((("gripper_arm", "q"), ("camera_arm", "qc"))):
        limits = arms.get(arm)
        for i in range(6):
            a = ax[i][col]
            mark_run([a], *marks, label_windows=False)
            deg = [math.degrees(v) for v in d[f"{column}_{i + 1}"]]
            a.plot(t, deg, color="tab:blue" if col == 0 else "tab:purple", label=f"{column}{i + 1} measured")
            if col == 0:
                a.plot(t, [math.degrees(v) for v in d[f"qcmd_{i + 1}"]], color="k", ls="--", lw=0.7, label="commanded")
            if limits:
                lo, hi = math.degrees(limits["lower"][i]), math.degrees(limits["upper"][i])
                if col == 0:
                    band = math.degrees(limits["band"][i])
                    a.axhspan(lo, lo + band, color="orange", alpha=0.25, lw=0, label="cost band q_th")
                    a.axhspan(hi - band, hi, color="orange", alpha=0.25, lw=0)
                else:
                    margin = math.degrees(limits.get("margin", [0.0] * 6)[i])
                    soft_lo, soft_hi = lo + margin, hi - margin
                    a.axhline(soft_lo, color="tab:red", ls="--", lw=0.8, label="soft limit")
                    a.axhline(soft_hi, color="tab:red", ls="--", lw=0.8)
                    if servo_band:
                        b = math.degrees(servo_band)
                        a.axhspan(soft_lo, soft_lo + b, color="tab:purple", alpha=0.15, lw=0, label="servo's pull band")
                        a.axhspan(soft_hi - b, soft_hi, color="tab:purple", alpha=0.15, lw=0)
                a.axhline(lo, color="tab:red", lw=1.0, label="limit")
                a.axhline(hi, color="tab:red", lw=1.0)
                # The data decide the zoom, the limits stay in view when they are near.
                span = max(deg) - min(deg)
                a.set_ylim(max(lo - 5, min(deg) - max(20, span)), min(hi + 5, max(deg) + max(20, span)))
            a.set_ylabel(f"{column}{i + 1} (deg)")
            legend_above(a, ncol=4)
        ax[0][col].set_title("gripper arm" if col == 0 else "camera arm", fontsize=9, pad=22)
    for a in ax[-1]:
        a.set_xlabel("t (s)")
    fig.suptitle(f"{title}: every joint against its limits (left the gripper arm, orange: the joint-limit cost's band; "
                 "right the camera arm, dashed: its soft limits, purple: the camera servo's pull band)", fontsize=9)
    fig.savefig(os.path.join(out, "joints.png"), dpi=100)
    plt.close(fig)


def haptics(out, title, d, summary, marks):
    t = d["t"]
    fig, ax = plt.subplots(3, 1, figsize=(9, 7.5), sharex=True, constrained_layout=True)
    mark_run(ax, *marks)
    ax[0].plot(t, d["tank"], color="tab:brown", label="PSPM reservoir E")
    if summary.get("initial_tank_J") is not None:
        ax[0].axhline(summary["initial_tank_J"], color="0.5", ls="--", lw=0.8, label="E(0)")
    ax[0].axhline(0.0, color="tab:red", lw=0.8, label="empty")
    ax[0].set_ylabel("reservoir (J)")
    legend_above(ax[0], ncol=3)
    for k, c in zip((1, 2, 3), DOF_COLOURS):
        ax[1].plot(t, d[f"f_{k}"], color=c, lw=0.9, ls=":", label=f"f{k} (cue)")
        ax[1].plot(t, d[f"tau_{k}"], color=c, lw=1.3, label=f"τ{k} (rendered)")
    ax[1].set_ylabel("force (N)")
    legend_above(ax[1], ncol=6)
    ax[2].plot(t, d["tau_4"], color="k", lw=1.0, label="τ4 (rendered, λu knob)")
    ax[2].set_ylabel("torque (N m)")
    ax[2].set_xlabel("t (s)")
    legend_above(ax[2], ncol=2)
    fig.suptitle(f"{title}: what the operator feels: the cue f before PSPM and the force τ it lets through",
                 fontsize=9)
    fig.savefig(os.path.join(out, "haptics.png"), dpi=110)
    plt.close(fig)


def image_plane(out, title, d, rows, scene, marks, system):
    """The camera arm's view (Sect. III-E): both points and the servo's features (mid-point,
    spread) against the field of view and the servo's targets (centre, `[camera_servo] spread`)."""
    half = scene.get("camera_half_fov", 0.6)
    target = system.get("camera_servo", {}).get("spread", 0.3)
    features = "img_mid_x" in d
    if "img_g_x" in d:
        t, src = d["t"], {k: d[k] for k in ("img_g_x", "img_g_y", "img_o_x", "img_o_y")}
        g, o = ("img_g_x", "img_g_y"), ("img_o_x", "img_o_y")
        note = "the tracker's image features (telemetry img_* columns)"
    elif rows:
        t = [r["t"] for r in rows]
        src = {k: [r[k] for r in rows] for k in ("proj_g_x", "proj_g_y", "proj_o_x", "proj_o_y")}
        g, o = ("proj_g_x", "proj_g_y"), ("proj_o_x", "proj_o_y")
        note = "no img_* columns in this telemetry: gripper and object projected from the simulated truth (scene.csv)"
    else:
        note = "no image features: neither img_* columns nor scene.csv"
        t, src = [], {}
    if src and not features:
        # The servo's features from the two points, as control/camera/image_features.cpp has them.
        src["mid_x"] = [0.5 * (a + b) for a, b in zip(src[g[0]], src[o[0]])]
        src["mid_y"] = [0.5 * (a + b) for a, b in zip(src[g[1]], src[o[1]])]
        src["spread"] = [math.hypot(a - b, c - e) for a, b, c, e in zip(src[g[0]], src[o[0]], src[g[1]], src[o[1]])]
    elif features:
        src.update(mid_x=d["img_mid_x"], mid_y=d["img_mid_y"], spread=d["img_spread"])
    fig = plt.figure(figsize=(11, 6.2), constrained_layout=True)
    grid = fig.add_gridspec(3, 2, width_ratios=(1, 1.5))
    a = fig.add_subplot(grid[:, 0])
    a.add_patch(plt.Rectangle((-half, -half), 2 * half, 2 * half, fill=False, color="k", lw=1.0,
                              label=f"field of view ±{half:g}"))
    # The servo's goal: mid-point at the centre, the points `spread` apart (on this circle).
    a.add_patch(plt.Circle((0.0, 0.0), 0.5 * target, fill=False, color="tab:green", ls="--", lw=0.9,
                           label=f"goal: spread {target:g} about the centre"))
    a.plot([0.0], [0.0], "+", color="tab:green", ms=10, mew=1.5)
    if src:
        a.plot(src[g[0]], src[g[1]], color="tab:blue", lw=1.0, label="gripper")
        a.plot(src[o[0]], src[o[1]], color="tab:red", lw=1.0, label="object")
        a.plot(src["mid_x"], src["mid_y"], color="tab:purple", lw=1.0, label="mid-point (feature)")
        first = next((k for k in range(len(t)) if math.isfinite(src[g[0]][k]) and math.isfinite(src[o[0]][k])), None)
        if first is not None:
            for key, c in ((g, "tab:blue"), (o, "tab:red"), (("mid_x", "mid_y"), "tab:purple")):
                a.plot(src[key[0]][first], src[key[1]][first], "o", color=c, ms=4)
                a.plot(src[key[0]][-1], src[key[1]][-1], "s", color=c, ms=4)
    a.set_xlim(-1.15 * half, 1.15 * half)
    a.set_ylim(1.15 * half, -1.15 * half)  # image y points down
    a.set_aspect("equal")
    a.set_xlabel("x = X/Z  (o: start, s: end)")
    a.set_ylabel("y = Y/Z")
    legend_above(a, ncol=2)
    for k, (name, pair) in enumerate((("x", (g[0], o[0])), ("y", (g[1], o[1])))):
        b = fig.add_subplot(grid[k, 1])
        mark_run([b], *marks, label_windows=False)
        if src:
            b.plot(t, src[pair[0]], color="tab:blue", label=f"gripper {name}")
            b.plot(t, src[pair[1]], color="tab:red", label=f"object {name}")
            b.plot(t, src[f"mid_{name}"], color="tab:purple", label=f"mid-point {name}")
        b.axhline(half, color="k", lw=0.6)
        b.axhline(-half, color="k", lw=0.6)
        b.axhline(0.0, color="tab:green", ls="--", lw=0.8, label="goal (centre)")
        b.set_ylabel(name)
        legend_above(b, ncol=4)
    c = fig.add_subplot(grid[2, 1], sharex=b)
    mark_run([c], *marks, label_windows=False)
    if src:
        c.plot(t, src["spread"], color="tab:purple", label="spread (feature)")
    c.axhline(target, color="tab:green", ls="--", lw=0.8, label=f"goal {target:g}")
    c.axhspan(0.8 * target, 1.2 * target, color="tab:green", alpha=0.1, lw=0, label="±20 %")
    c.set_ylabel("spread")
    c.set_xlabel("t (s)")
    legend_above(c, ncol=3)
    fig.suptitle(f"{title}: the camera image ({note})", fontsize=8.5)
    fig.savefig(os.path.join(out, "image_plane.png"), dpi=100)
    plt.close(fig)


def scene_instants(scene, rows, limit=5):
    """The run's events worth a picture, at most `limit`, in time order: the first constraint
    and the end always, then the first fault and the cue peaks, largest first, as room allows
    (the old fixed instants when the run had none of them)."""
    events = scene.get("events", [])
    must = [e for e in events if e["kind"] == "constraint" and e["value"] == 1][:1]
    must += [e for e in events if e["kind"] == "end"][-1:]
    extra = [e for e in events if e["category"] == "fault"][:1]
    extra += sorted((e for e in events if e["kind"] == "cue_peak"), key=lambda e: -e.get("value", 0))
    chosen = must + extra[:max(0, limit - len(must))]
    chosen.sort(key=lambda e: e["t"])
    if len(chosen) < 2:
        chosen = [{"t": s["t"], "kind": "snapshot"} for s in scene.get("snapshots", [])][:limit]
    return chosen


def nearest_row(rows, t):
    return min(rows, key=lambda r: abs(r["t"] - t))


def describe(e):
    return {"constraint": "first constraint", "cue_peak": f"cue peak {e.get('value', 0):.1f} N",
            "end": "end", "snapshot": "snapshot"}.get(e["kind"], e["kind"].replace("_", " "))


def scene_figure(out, title, scene, rows):
    instants = scene_instants(scene, rows)
    fig = plt.figure(figsize=(3.9 * len(instants), 4.8))
    handles = {}
    for i, e in enumerate(instants):
        a = fig.add_subplot(1, len(instants), i + 1, projection="3d")
        row = nearest_row(rows, e["t"])
        handles = plot_scene.draw_cell(a, scene, row, scene["control_points"])
        a.set_title(f"{describe(e)}\nt = {row['t']:.1f} s, u = {row['u']:.2f}", fontsize=9)
    fig.legend(list(handles.values()), list(handles.keys()), loc="lower center", ncol=6, fontsize=7, frameon=False)
    fig.suptitle(f"{title}: the cell at the run's events (gripper arm's base frame)", fontsize=10)
    fig.subplots_adjust(left=0.01, right=0.99, top=0.86, bottom=0.12, wspace=0.05)
    fig.savefig(os.path.join(out, "scene.png"), dpi=100)
    plt.close(fig)


def old_scene_figure(out, scene):
    """scene.png from scene.json's snapshots alone (a run folder without scene.csv)."""
    snaps = scene["snapshots"]
    fig = plt.figure(figsize=(4 * len(snaps), 4.4))
    for i, s in enumerate(snaps):
        a = fig.add_subplot(1, len(snaps), i + 1, projection="3d")
        for arm, c in (("gripper_arm", "tab:blue"), ("camera_arm", "tab:gray")):
            a.plot(*zip(*s[arm]), "-o", color=c, ms=2, lw=2)
        a.plot(*zip(*s["trajectory"]), color="tab:cyan", lw=1.5)
        a.set_title(f"t = {s['t']:.1f} s, u = {s['u']:.2f}", fontsize=9)
        a.set_xlabel("x (m)")
        a.set_ylabel("y (m)")
        a.set_zlabel("z (m)")
    fig.savefig(os.path.join(out, "scene.png"), dpi=100)
    plt.close(fig)


def animate(out, title, d, scene, rows):
    """The run at 10 Hz (every scene.csv row, at most ~300 frames): the cell and |f|, u beside it."""
    from matplotlib import animation

    step = max(1, math.ceil(len(rows) / 300))
    frames = rows[::step]
    fps = max(5, min(20, round(10 / step * 2)))  # about twice real time
    fig = plt.figure(figsize=(10, 5))
    a3 = fig.add_subplot(1, 2, 1, projection="3d")
    a2 = fig.add_subplot(2, 2, 2)
    a4 = fig.add_subplot(2, 2, 4, sharex=a2)
    cue = [math.sqrt(d["f_1"][k] ** 2 + d["f_2"][k] ** 2 + d["f_3"][k] ** 2) for k in range(len(d["t"]))]
    a2.plot(d["t"], cue, color="tab:purple")
    a2.set_ylabel("|f| (N)")
    a4.plot(d["t"], d["u"], color="tab:orange")
    a4.set_ylabel("u")
    a4.set_xlabel("t (s)")
    cursors = [a.axvline(0, color="k") for a in (a2, a4)]

    def draw(row):
        a3.cla()
        plot_scene.draw_cell(a3, scene, row, scene["control_points"])
        a3.set_title(f"{title}  t = {row['t']:.1f} s", fontsize=9)
        for c in cursors:
            c.set_xdata([row["t"], row["t"]])
        return []

    anim = animation.FuncAnimation(fig, draw, frames=frames, blit=False)
    if animation.writers.is_available("ffmpeg"):
        path = os.path.join(out, "run.mp4")
        anim.save(path, writer=animation.FFMpegWriter(fps=fps, bitrate=1800))
    else:
        path = os.path.join(out, "run.gif")
        print("plot_run: ffmpeg not found: writing an animated GIF instead", file=sys.stderr)
        anim.save(path, writer=animation.PillowWriter(fps=fps))
    plt.close(fig)
    return path


def load_system(scenario_path):
    """The scenario's system config (for the servo's targets); {} when it cannot be read."""
    if not tomllib:
        return {}
    try:
        with open(scenario_path, "rb") as f:
            system = tomllib.load(f).get("system")
        if not system:
            return {}
        with open(os.path.join(os.path.dirname(scenario_path), system), "rb") as f:
            return tomllib.load(f)
    except (OSError, ValueError):
        return {}


def main(argv):
    args = [a for a in argv[1:] if a != "--animate"]
    animated = "--animate" in argv[1:]
    out = args[0]
    title = os.path.basename(args[1]) if len(args) > 1 else out
    d = read_csv(os.path.join(out, "telemetry.csv"))
    if not d:
        print("plot_run: empty telemetry", file=sys.stderr)
        return 1
    windows = []
    if len(args) > 1 and tomllib:
        with open(args[1], "rb") as f:
            windows = tomllib.load(f).get("hand", [])
    summary_path = os.path.join(out, "summary.json")
    summary = json.load(open(summary_path)) if os.path.exists(summary_path) else {}
    with open(os.path.join(out, "scene.json")) as f:
        scene = json.load(f)
    faults = summary.get("faults", [e for e in scene.get("events", []) if e["category"] == "fault"])
    marks = (windows, faults, scene.get("events", []))
    plan = read_csv(os.path.join(out, "plan_costs.csv"))
    rows = read_rows(os.path.join(out, "scene.csv"))
    commands_cues_costs(out, title, d, plan, marks)
    system = load_system(args[1]) if len(args) > 1 else {}
    joints(out, title, d, scene, marks, system)
    haptics(out, title, d, summary, marks)
    image_plane(out, title, d, rows, scene, marks, system)
    if rows and "control_points" in scene:
        scene_figure(out, title, scene, rows)
        if animated:
            print("plot_run: animation in " + animate(out, title, d, scene, rows))
    else:
        old_scene_figure(out, scene)
        if animated:
            print("plot_run: --animate needs scene.csv", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
