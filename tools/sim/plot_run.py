#!/usr/bin/env python3
"""Plots of one isc-sim run, in the style of the paper's Figs. 7 and 8.

    plot_run.py OUT_DIR [SCENARIO]

Reads OUT_DIR/telemetry.csv, plan_costs.csv, summary.json and scene.json; writes
OUT_DIR/commands_cues_costs.png (lambda, lambda_u; cues f; H_JL and H_S along the planned
trajectory and its integral over time, the operator's scripted windows shaded) and
OUT_DIR/scene.png (both arms, the planned trajectory, the object and the gripper at a few
instants). Only the tools need
matplotlib; the firmware never does.
"""
import csv
import json
import os
import sys

try:
    import tomllib  # Python 3.11: only for shading the scenario's hand windows
except ImportError:
    tomllib = None

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def main():
    out = sys.argv[1]
    title = os.path.basename(sys.argv[2]) if len(sys.argv) > 2 else out
    d = read_csv(os.path.join(out, "telemetry.csv"))
    if not d:
        print("plot_run: empty telemetry", file=sys.stderr)
        return 1
    t = d["t"]
    windows = []
    if len(sys.argv) > 2 and tomllib:
        with open(sys.argv[2], "rb") as f:
            windows = tomllib.load(f).get("hand", [])
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for w in windows:
        for a in ax:
            a.axvspan(w["from_s"], w["to_s"], color="0.92", zorder=0)
    for k, c in zip(("lambda_1", "lambda_2", "lambda_3"), ("tab:blue", "tab:orange", "tab:green")):
        ax[0].plot(t, d[k], color=c, label=k.replace("lambda_", "λ"))
    ax[0].set_ylabel("λ1, λ2, λ3")
    # λ_u is a fraction of the speed limit (≤ 1), λ a rate of order 1e-2: one axis each.
    ru = ax[0].twinx()
    ru.plot(t, d["lambda_u"], color="k", ls="--", label="λu (right)")
    ru.set_ylabel("λu")
    h0, h1 = ax[0].get_legend_handles_labels(), ru.get_legend_handles_labels()
    ax[0].legend(h0[0] + h1[0], h0[1] + h1[1], loc="upper right", ncol=4, fontsize=8)
    for k, c in zip(("f_1", "f_2", "f_3"), ("tab:blue", "tab:orange", "tab:green")):
        ax[1].plot(t, d[k], color=c, label=k)
    ax[1].set_ylabel("cues f (N)")
    ax[1].legend(loc="upper right", ncol=3, fontsize=8)
    plan_path = os.path.join(out, "plan_costs.csv")
    plan = read_csv(plan_path) if os.path.exists(plan_path) else {}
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
    lines = ax[2].get_legend_handles_labels()
    more = right.get_legend_handles_labels()
    ax[2].legend(lines[0] + more[0], lines[1] + more[1], loc="upper left", ncol=2, fontsize=7)
    fig.suptitle(f"{title}: commands, cues and costs")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "commands_cues_costs.png"), dpi=110)
    plt.close(fig)

    with open(os.path.join(out, "scene.json")) as f:
        scene = json.load(f)
    snaps = scene["snapshots"]
    fig = plt.figure(figsize=(4 * len(snaps), 4.4))
    for i, s in enumerate(snaps):
        a = fig.add_subplot(1, len(snaps), i + 1, projection="3d")
        for arm, c in (("gripper_arm", "tab:blue"), ("camera_arm", "tab:gray")):
            xs, ys, zs = zip(*s[arm])
            a.plot(xs, ys, zs, "-o", color=c, ms=2, lw=2)
        xs, ys, zs = zip(*s["trajectory"])
        a.plot(xs, ys, zs, color="tab:cyan", lw=1.5)
        o = scene["object"]
        a.scatter([o[0]], [o[1]], [o[2]], color="tab:red", s=30)
        g, z = s["gripper"], s["gripper_z"]
        a.quiver(g[0], g[1], g[2], z[0], z[1], z[2], length=0.1, color="tab:green")
        a.set_xlim(-0.2, 1.0)
        a.set_ylim(-0.4, 1.0)
        a.set_zlim(-0.1, 1.0)
        a.set_title(f"t = {s['t']:.1f} s, u = {s['u']:.2f}", fontsize=9)
        a.view_init(elev=25, azim=-60)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "scene.png"), dpi=100)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
