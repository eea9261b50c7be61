#!/usr/bin/env python3
"""Compare two isc-sim telemetry.csv files column by column (docs/simulation.md, "Comparing
runs"): the same header, the same rows, and every value within a tolerance scaled to its
column, |a - b| <= rtol * max(1, largest |value| of the column in A) (integer-valued columns,
such as fault codes and counters, must be equal). Prints the worst column and exits 1 when
one is beyond the tolerance, 2 on unreadable input.

  compare_runs.py A.csv B.csv [--rtol 1e-6] [--report N]
"""
import argparse
import csv
import math
import sys


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        sys.exit(f"compare_runs: {path}: {e.strerror}")
    if not rows:
        sys.exit(f"compare_runs: {path}: empty")
    return rows[0], rows[1:]


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a")
    parser.add_argument("b")
    parser.add_argument("--rtol", type=float, default=1e-6)
    parser.add_argument("--report", type=int, default=5, help="columns listed, worst first")
    args = parser.parse_args()
    header_a, rows_a = read(args.a)
    header_b, rows_b = read(args.b)
    if header_a != header_b:
        print(f"FAIL headers differ: {len(header_a)} vs {len(header_b)} columns")
        return 1
    if len(rows_a) != len(rows_b):
        print(f"FAIL {len(rows_a)} rows vs {len(rows_b)}")
        return 1
    worst = []
    failed = False
    for c, name in enumerate(header_a):
        column_a = [number(r[c]) for r in rows_a]
        column_b = [number(r[c]) for r in rows_b]
        if any(v is None for v in column_a + column_b):
            differing = sum(1 for r, s in zip(rows_a, rows_b) if r[c] != s[c])
            if differing:
                print(f"FAIL {name}: {differing} non-numeric values differ")
                failed = True
            continue
        finite = [abs(v) for v in column_a if math.isfinite(v)]
        scale = max([1.0] + finite)
        integral = all(v == int(v) for v in column_a + column_b if math.isfinite(v))
        deviation, row = 0.0, 0
        for k, (x, y) in enumerate(zip(column_a, column_b)):
            if math.isnan(x) and math.isnan(y):
                continue
            d = abs(x - y) if math.isfinite(x) and math.isfinite(y) else (0.0 if x == y else math.inf)
            if d > deviation:
                deviation, row = d, k
        bound = 0.0 if integral else args.rtol * scale
        worst.append((deviation / scale, name, deviation, scale, row, deviation > bound))
        failed |= deviation > bound
    worst.sort(reverse=True)
    for relative, name, deviation, scale, row, bad in worst[: args.report]:
        print(f"{'FAIL' if bad else 'ok  '} {name}: max |a - b| = {deviation:.3g} (row {row + 1}), "
              f"{relative:.3g} of the column's scale {scale:.3g}")
    print(f"{len(rows_a)} rows, {len(header_a)} columns: " +
          ("beyond the tolerance" if failed else f"every column within {args.rtol:g} of its scale"))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
