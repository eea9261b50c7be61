#!/usr/bin/env python3
"""Plots of one isc-sim run, in the style of the paper's Figs. 7 and 8.

    plot_run.py OUT_DIR [SCENARIO]

Reads OUT_DIR/telemetry.csv, summary.json and scene.json; writes OUT_DIR/commands_cues_costs.png
(lambda, lambda_u; cues f; H_JL and H_S over time) and OUT_DIR/scene.png (both arms, the
planned trajectory, the object and the gripper at a few instants). Only the tools need
matplotlib; the firmware never does.
"""
import csv
import json
import os
import sys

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
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for k, c in zip(("lambda_1", "lambda_2", "lambda_3"), ("tab:blue", "tab:orange", "tab:green")):
        ax[0].plot(t, d[k], color=c, label=k.replace("lambda_", "λ"))
    ax[0].plot(t, d["lambda_u"], color="k", ls="--", label="λu")
    ax[0].set_ylabel("commands")
    ax[0].legend(loc="upper right", ncol=4, fontsize=8)
    for k, c in zip(("f_1", "f_2", "f_3"), ("tab:blue", "tab:orange", "tab:green")):
        ax[1].plot(t, d[k], color=c, label=k)
    ax[1].set_ylabel("cues f (N)")
    ax[1].legend(loc="upper right", ncol=3, fontsize=8)
    ax[2].plot(t, d["H_JL"], label="H_JL")
    ax[2].plot(t, d["H_S"], label="H_S")
    ax[2].plot(t, d["H_C"], label="H_C")
    ax[2].plot(t, d["H_traj"], color="k", ls=":", label="∫H du")
    ax[2].set_ylabel("costs")
    ax[2].set_xlabel("t (s)")
    ax[2].legend(loc="upper right", ncol=4, fontsize=8)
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
