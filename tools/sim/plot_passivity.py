#!/usr/bin/env python3
"""Issue #20's figures: the work at the device W_k against its bound E(0) + Z_k over time, and
the force the device rendered, for several isc-sim runs (docs/haptics.md).

    plot_passivity.py OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Each RUN_DIR is an isc-sim output written with --every 1 (device.csv, summary.json); the
system config is read from the scenario's `system` (summary.json does not name it), so
pass E(0) and the gains through the environment only if they differ from the experiments'
(ISC_E0, default 0.05 J; K_M, B_M as config/sim.toml). Writes one
figure: a W panel and a |tau| panel per run, side by side, runs in rows.
"""

import sys

if __name__ == "__main__" and any(a in ("-h", "--help") for a in sys.argv[1:]):
    print(__doc__.strip())  # before matplotlib is imported: help works without it
    sys.exit(0)

import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

K = [150.0, 150.0, 150.0, 1.5]
B = [5.0, 5.0, 5.0, 0.05]


def read_device(path):
    with open(os.path.join(path, "device.csv"), newline="") as f:
        r = csv.reader(f)
        header = next(r)
        cols = [[] for _ in header]
        for row in r:
            for c, v in zip(cols, row):
                c.append(float(v))
    return dict(zip(header, cols))


def bound_series(d, E0, period):
    """W_k and E(0) + Z_k at every row (as tests/tools/sim/check_run.py, 'device-energy')."""
    y = [d[f"y_{i + 1}"] for i in range(4)]
    tau = [d[f"tau_{i + 1}"] for i in range(4)]
    n = len(y[0])
    W = spring = damper_dd = 0.0
    Ws, bounds = [], []
    for k in range(n - 1):
        dy_k = [y[i][k] - y[i][k - 1] for i in range(4)] if k else [0.0] * 4
        Z = spring + (0.5 * sum(B[i] * dy_k[i] ** 2 for i in range(4)) + 0.5 * damper_dd) / period
        Ws.append(W)
        bounds.append(E0 + Z)
        dy = [y[i][k + 1] - y[i][k] for i in range(4)]
        W += sum(tau[i][k] * dy[i] for i in range(4))
        spring += 0.5 * sum(K[i] * dy[i] ** 2 for i in range(4))
        damper_dd += sum(B[i] * (dy[i] - dy_k[i]) ** 2 for i in range(4))
    return Ws, bounds


def main():
    out, runs = sys.argv[1], sys.argv[2:]
    E0 = float(os.environ.get("ISC_E0", "0.05"))
    fig, axes = plt.subplots(len(runs), 2, figsize=(10, 1.7 * len(runs)), sharex=True, squeeze=False)
    for row, spec in enumerate(runs):
        label, path = spec.split("=", 1)
        d = read_device(path)
        t = d["t"]
        period = t[1] - t[0]
        Ws, bounds = bound_series(d, E0, period)
        step = max(1, len(Ws) // 4000)  # a few thousand points per curve: small pngs
        ax = axes[row][0]
        ax.plot(t[:len(Ws):step], bounds[::step], color="tab:red", lw=1.0, label="E(0) + Z_k")
        ax.plot(t[:len(Ws):step], Ws[::step], color="tab:blue", lw=1.0, label="W_k")
        ax.set_ylabel("J")
        ax.set_title(f"{label}: max W_k - bound = {max(w - b for w, b in zip(Ws, bounds)):.3g} J", fontsize=8)
        if row == 0:
            ax.legend(fontsize=7, loc="lower left")
        ax = axes[row][1]
        for i in range(3):
            ax.plot(t[::step], d[f"tau_{i + 1}"][::step], lw=0.8, label=f"tau_{i + 1}")
        ax.set_ylabel("N")
        ax.set_title(f"{label}: force rendered at the device", fontsize=8)
        if row == 0:
            ax.legend(fontsize=7, loc="lower left", ncol=3)
        for a in axes[row]:
            a.tick_params(labelsize=7)
            a.grid(alpha=0.3)
    for a in axes[-1]:
        a.set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=70)
    print(f"plot_passivity: wrote {out}")


if __name__ == "__main__":
    main()
