#!/usr/bin/env python3
"""Issue #17's figure: experiment 2 with the C¹ barrier on |det J| (the default) beside the
paper's k_S / det J as printed, the same run otherwise (docs/experiments.md).

    plot_singularity_forms.py OUT.png BARRIER_RUN PAPER_RUN

Each run is an isc-sim output written with --every 1 (telemetry.csv, plan_costs.csv). Panels:
H_S at the current pose, the largest H_S along the plan, |f| and the wrist joint q5.
"""

import sys

if __name__ == "__main__" and any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip())  # before matplotlib is imported: help works without it
    sys.exit(0)

import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def columns(path, names):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {n: [float(r[n]) for r in rows] for n in names}


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    out, runs = sys.argv[1], {"C¹ barrier (default)": sys.argv[2], "k_S / det J (paper)": sys.argv[3]}
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    for label, run in runs.items():
        d = columns(os.path.join(run, "telemetry.csv"), ["t", "H_S", "f_1", "f_2", "f_3", "q_5"])
        p = columns(os.path.join(run, "plan_costs.csv"), ["t", "max_H_S"])
        ax[0].plot(d["t"], d["H_S"], label=label)
        ax[1].plot(p["t"], p["max_H_S"], label=label)
        ax[2].plot(d["t"], [math.sqrt(a * a + b * b + c * c) for a, b, c in zip(d["f_1"], d["f_2"], d["f_3"])], label=label)
        ax[3].plot(d["t"], [math.degrees(q) for q in d["q_5"]], label=label)
    ax[0].set_ylabel("H_S at the pose")
    ax[1].set_ylabel("max H_S along the plan")
    ax[2].set_ylabel("|f| (N)")
    ax[3].set_ylabel("q5 (deg)")
    ax[3].set_xlabel("t (s)")
    for a in ax:
        a.axhline(0.0, color="grey", linewidth=0.5)
        a.grid(True, alpha=0.3)
    ax[0].legend()
    fig.suptitle("Experiment 2: the singularity cost as printed against the C¹ barrier")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main()
