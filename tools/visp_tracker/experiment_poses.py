#!/usr/bin/env python3
"""The true camera-frame poses of the object and the gripper along an isc-sim run, for
isc-visp-sweep --poses (docs/vision.md, "The experiments' views").

    experiment_poses.py ISC_KIN TELEMETRY.csv [--object X Y Z ROLL PITCH YAW] [--every N] > poses.txt

From telemetry.csv's measured joints of both arms (q_*, qc_*) through isc-kin's forward
kinematics and the cell geometry of config/sim.toml (camera arm
base at (0, 0.9, 0), flange to camera 0.05 m and flange to gripper 0.10 m along the
flange's z). One line per row: t, cTo (x y z qw qx qy qz), cTg (the same)."""
import argparse
import csv
import math
import subprocess
import sys


def quat_to_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]


def rpy_to_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def apply(m, v):
    return [sum(m[i][j] * v[j] for j in range(3)) for i in range(3)]


def transpose(m):
    return [[m[j][i] for j in range(3)] for i in range(3)]


def matrix_to_quat(m):
    """w >= 0 (the record's rule); Shepperd's method."""
    tr = m[0][0] + m[1][1] + m[2][2]
    d = [tr, m[0][0], m[1][1], m[2][2]]
    k = d.index(max(d))
    if k == 0:
        s = 2 * math.sqrt(1 + tr)
        q = [0.25 * s, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s]
    elif k == 1:
        s = 2 * math.sqrt(1 + m[0][0] - m[1][1] - m[2][2])
        q = [(m[2][1] - m[1][2]) / s, 0.25 * s, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s]
    elif k == 2:
        s = 2 * math.sqrt(1 + m[1][1] - m[0][0] - m[2][2])
        q = [(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, 0.25 * s, (m[1][2] + m[2][1]) / s]
    else:
        s = 2 * math.sqrt(1 + m[2][2] - m[0][0] - m[1][1])
        q = [(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, 0.25 * s]
    return [-v for v in q] if q[0] < 0 else q


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("isc_kin")
    ap.add_argument("telemetry")
    ap.add_argument("--object", nargs=6, type=float, default=[0.60, 0.05, 0.10, 0.0, 0.0, 0.0],
                    metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"))
    ap.add_argument("--every", type=int, default=1, help="every N-th telemetry row")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.telemetry)))[::a.every]
    requests = []
    for r in rows:
        requests.append("fk " + " ".join(r["q_%d" % i] for i in range(1, 7)))
        requests.append("fk " + " ".join(r["qc_%d" % i] for i in range(1, 7)))
    out = subprocess.run([a.isc_kin, "--batch"], input="\n".join(requests) + "\n", capture_output=True, text=True,
                         check=True).stdout.split("\n")
    bTo_R = rpy_to_matrix(*a.object[3:])
    bTo_p = a.object[:3]
    for k, r in enumerate(rows):
        g = [float(v) for v in out[2 * k].split()]
        c = [float(v) for v in out[2 * k + 1].split()]
        Rg = quat_to_matrix(*g[3:7])
        pg = [g[i] + apply(Rg, [0, 0, 0.10])[i] for i in range(3)]
        Rc = quat_to_matrix(*c[3:7])
        pc = [c[i] + [0, 0.9, 0][i] + apply(Rc, [0, 0, 0.05])[i] for i in range(3)]
        Rct = transpose(Rc)
        line = [r["t"]]
        for R, p in ((bTo_R, bTo_p), (Rg, pg)):
            cR = mul(Rct, R)
            cp = apply(Rct, [p[i] - pc[i] for i in range(3)])
            line += ["%.9f" % v for v in cp + matrix_to_quat(cR)]
        print(" ".join(line))


if __name__ == "__main__":
    sys.exit(main())
