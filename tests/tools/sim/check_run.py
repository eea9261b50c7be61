#!/usr/bin/env python3
"""Checks one isc-sim run (written with --every 1) against the simulated cell issue's contract.

    check_run.py OUT_DIR SCENARIO CHECK [CHECK ...]

Checks (each prints what it measured; any failure exits 1):
  final                 u_final >= 0.999, final distance error <= 5 mm, pointing error <= 2 deg
  safety                never beyond a joint limit (summary and every row's q), reservoir never negative
  energy                W = sum tau_k . (y_k+1 - y_k), recomputed from the rows, matches the summary and
                        never exceeds E(0) + phi(y_0, psibar_0) + Z_k (docs/simulation.md, "Energy")
  cues-off              |f| = 0 on every row where H_traj = 0
  push:FROM:TO:N:DOFS   while the operator pushes (FROM..TO s), |f| > N somewhere; at its peak the cue
                        opposes the command on each of DOFS (e.g. 13: f_1 lambda_1 < 0 and f_3 lambda_3 < 0),
                        the plan is in a constraint's band (plan_costs.csv) and H_traj > 0
  cue-on:FROM:TO:N      |f| > N somewhere in FROM..TO s (no direction asked)
  cue-dir:FROM:TO:I     the paper's "highest force cue along the direction of the commanded motion" (Sect.
                        IV-A; IV-B: pushed back along lambda_1): over FROM..TO s, |f_I| is the largest of the
                        three at the row of peak |f| and its largest value beats each other component's;
                        prints the share of cue-on rows (|f| >= 10 % of the peak) where f_I leads, and at the
                        peak lambda_A (lambda_A_*) split into the rotations' and the translations' parts
  no-jump               per tick, the commanded gripper pose moves at most max_speed_m_s * T and turns at
                        most max_angular_speed_rad_s * T; qcmd moves at most max_joint_velocity * T
  fault:KIND:FROM:TO    the fault injected over FROM..TO s is visible in the `fault` column and in the
                        summary, and does what docs/safety.md says (KIND: vision_dropout,
                        haptic_link_loss, haptic_delay, drive_fault, loop_stall)
  device-energy         at the device (device.csv, the cell's own samples): W = sum tau_k . (y_k+1 - y_k)
                        matches the cell's W column and the summary, and W_k <= E(0) + phi(y_0, psibar_0) + Z_k
                        at every tick (docs/haptics.md); the coupling ran at the device, its reservoir >= 0
  link                  the scenario's haptic_delay / haptic_loss really happened: the round trip the firmware
                        measured reached the delays, the datagrams dropped are the loss fraction (+-20 %)
  no-fault:KIND         KIND never appears in the `fault` column
  view:SETTLE:MARGIN:PIN  the camera arm's servo (Sect. III-E; telemetry img_*): from the first vision sample
                        on, both image points at least MARGIN inside the camera's half field of view
                        (scene.json) on every row; from SETTLE s on, the spread within 20 % of its target
                        ([camera_servo] spread) and the mid-point within 0.1 of the centre; no camera joint
                        on its soft limit (within 0.2 deg) for longer than PIN s at a time
  held:FROM:TO:BOUND     at the goal (u = 1 from FROM s on) the gripper arm holds still: every joint's range
                        over FROM..TO s (q_1..q_6) at most BOUND rad
Reads the scenario's system config (or config/sim.toml, the embedded default) for the limits and gains.
"""
import csv
import json
import math
import os
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
DEG = math.pi / 180.0

FAULT = {"vision_stale": 1, "vision_lost": 2, "haptic_link_lost": 3, "drive_fault": 5, "loop_stall": 11,
         "haptic_delay": 13}


def read_columns(out, name):
    """A run's CSV file as {column: [values]}."""
    with open(os.path.join(out, name), newline="") as f:
        r = csv.reader(f)
        header = next(r)
        cols = {column: [] for column in header}
        lists = [cols[column] for column in header]
        for row in r:
            for lst, v in zip(lists, row):
                lst.append(float(v))
    return cols


def read_device(out):
    return read_columns(out, "device.csv")


def zoh_bound_check(y, tau, K, B, period, bound0):
    """max over k of W_k - (bound0 + Z_k), its time index, W at the end, Z at the end (check 'energy')."""
    n = len(y[0])
    W = spring = damper_dd = 0.0
    worst, worst_k = -math.inf, 0
    Z = 0.0
    for k in range(n - 1):
        dy_k = [y[i][k] - y[i][k - 1] for i in range(4)] if k else [0.0] * 4
        Z = spring + (0.5 * sum(B[i] * dy_k[i] ** 2 for i in range(4)) + 0.5 * damper_dd) / period
        if W - (bound0 + Z) > worst:
            worst, worst_k = W - (bound0 + Z), k
        dy = [y[i][k + 1] - y[i][k] for i in range(4)]
        W += sum(tau[i][k] * dy[i] for i in range(4))
        spring += 0.5 * sum(K[i] * dy[i] ** 2 for i in range(4))
        damper_dd += sum(B[i] * (dy[i] - dy_k[i]) ** 2 for i in range(4))
    return worst, worst_k, W, Z

failures = []


def check(ok, what):
    print(("  ok   " if ok else "  FAIL ") + what)
    if not ok:
        failures.append(what)


def load_system(scenario_path):
    with open(scenario_path, "rb") as f:
        scenario = tomllib.load(f)
    system = scenario.get("system")
    path = os.path.join(os.path.dirname(scenario_path), system) if system else os.path.join(SOURCE, "config", "sim.toml")
    with open(path, "rb") as f:
        return scenario, tomllib.load(f), os.path.dirname(path)


def robot_limits(system, system_dir, arm):
    """An arm's hard limits and the soft margin inside them (rad)."""
    robot = system.get(arm, {}).get("robot", "embedded")
    path = os.path.join(SOURCE, "config", "robot", "viper850.toml") if robot == "embedded" else os.path.join(system_dir, robot)
    with open(path, "rb") as f:
        lim = tomllib.load(f)["limits"]
    margin = lim.get("margin_deg", [0.0] * 6)
    return [v * DEG for v in lim["lower_deg"]], [v * DEG for v in lim["upper_deg"]], [v * DEG for v in margin]


def joint_limits(system, system_dir):
    lo, hi, _ = robot_limits(system, system_dir, "gripper_arm")
    return lo, hi


def read_rows(out):
    return read_columns(out, "telemetry.csv")


def read_plan(out):
    with open(os.path.join(out, "plan_costs.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def quat_angle(a, b):
    """Rotation angle between two unit quaternions (w, x, y, z); atan2 keeps small angles exact."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    w = aw * bw + ax * bx + ay * by + az * bz
    x = aw * bx - ax * bw - ay * bz + az * by
    y = aw * by + ax * bz - ay * bw - az * bx
    z = aw * bz - ax * by + ay * bx - az * bw
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def main():
    out, scenario_path, checks = sys.argv[1], sys.argv[2], sys.argv[3:]
    scenario, system, system_dir = load_system(scenario_path)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    d = read_rows(out)
    t = d["t"]
    n = len(t)
    period = system.get("period_s", 1e-3)
    # `realtime`: rows of a real-time run (tools/run-bench --every 1): one per tick, t on the
    # loop's clock, so the spacing jitters around the period instead of being exact.
    realtime = "realtime" in checks
    checks = [c for c in checks if c != "realtime"]
    spacing = sorted(b - a for a, b in zip(t, t[1:]))[len(t) // 2] if n >= 2 else 0.0
    if n < 2 or (not realtime and abs((t[1] - t[0]) - period) > 1e-9) or (realtime and abs(spacing - period) > 0.05 * period):
        print("check_run: needs a run written with --every 1")
        return 2
    f = list(zip(d["f_1"], d["f_2"], d["f_3"]))
    fnorm = [math.sqrt(a * a + b * b + c * c) for a, b, c in f]
    lam = list(zip(d["lambda_1"], d["lambda_2"], d["lambda_3"]))
    kinds = [e["kind"] for e in s["faults"]]
    safety = system.get("safety", {})

    def window(a, b):
        return [k for k in range(n) if a <= t[k] <= b]

    for c in checks:
        name, *args = c.split(":")
        print(c)
        if name == "final":
            check(s["u_final"] >= 0.999, f"u_final = {s['u_final']:.6f} >= 0.999")
            check(s["final_distance_error_m"] <= 0.005, f"final distance error {s['final_distance_error_m'] * 1e3:.3f} mm <= 5 mm")
            check(s["final_pointing_error_rad"] <= 2 * DEG, f"final pointing error {s['final_pointing_error_rad'] / DEG:.3f} deg <= 2 deg")
            if s.get("goal_drift_m") is not None:  # reported, not bounded: the corrector may move the goal on its sphere
                print(f"  --   against the pre-grasp pose first planned: {s['final_error_to_original_goal_m'] * 1e3:.2f} mm, "
                      f"{s['final_error_to_original_goal_rad'] / DEG:.2f} deg; the goal moved {s['goal_drift_m'] * 1e3:.2f} mm, "
                      f"{s['goal_drift_rad'] / DEG:.2f} deg along its sphere")
        elif name == "safety":
            lo, hi = joint_limits(system, system_dir)
            worst = min(min(min(q - lo[j], hi[j] - q) for q in d[f"q_{j + 1}"]) for j in range(6))
            if s["min_joint_margin_rad"] is not None:  # null from the bench: it has no model probe, the rows below
                check(s["min_joint_margin_rad"] >= 0.0, f"summary min_joint_margin_rad = {s['min_joint_margin_rad']:.4f} >= 0")
            check(worst >= 0.0, f"smallest margin to a limit over the rows = {worst:.4f} rad >= 0")
            check(s["min_tank_J"] >= 0.0 and min(d["tank"]) >= 0.0, f"min reservoir {s['min_tank_J']:.4g} J >= 0")
        elif name == "energy":
            hap = system.get("haptics", {})
            K = hap.get("stiffness", [150.0, 150.0, 150.0, 1.5])
            B = hap.get("damping", [5.0, 5.0, 5.0, 0.05])
            y = [d[f"y_{i + 1}"] for i in range(4)]
            tau = [d[f"tau_{i + 1}"] for i in range(4)]
            pb = [d[f"psibar_{i + 1}"] for i in range(3)]
            phi0 = 0.5 * sum(K[i] * (y[i][0] - pb[i][0]) ** 2 for i in range(3)) + 0.5 * K[3] * y[3][0] ** 2
            bound0 = s["initial_tank_J"] + phi0
            W = spring = damper_dd = 0.0
            worst = -math.inf
            worst_t = 0.0
            dy_prev = [0.0] * 4
            for k in range(n - 1):
                dy_k = [y[i][k] - y[i][k - 1] for i in range(4)] if k else [0.0] * 4
                Z = spring + (0.5 * sum(B[i] * dy_k[i] ** 2 for i in range(4)) + 0.5 * damper_dd) / period
                if W - (bound0 + Z) > worst:
                    worst, worst_t = W - (bound0 + Z), t[k]
                dy = [y[i][k + 1] - y[i][k] for i in range(4)]
                W += sum(tau[i][k] * dy[i] for i in range(4))
                spring += 0.5 * sum(K[i] * dy[i] ** 2 for i in range(4))
                damper_dd += sum(B[i] * (dy[i] - dy_k[i]) ** 2 for i in range(4))
                dy_prev = dy
            del dy_prev
            # The summary integrates one tick more (the last row's force over the last step).
            check(abs(W - s["energy_to_operator_J"]) <= 1e-6 + 1e-3 * abs(W) + 0.01 * s["energy_dissipated_J"] / n,
                  f"W from the rows {W:.6g} J ~ summary energy_to_operator_J {s['energy_to_operator_J']:.6g} J")
            check(s["energy_to_operator_J"] <= bound0 + Z + 1e-9,
                  f"energy_to_operator_J {s['energy_to_operator_J']:.6g} J <= E(0) + phi_0 + Z = {bound0:.4g} + {Z:.4g} J")
            check(worst <= 1e-9, f"max over ticks of W_k - (E(0) + phi_0 + Z_k) = {worst:.3g} J (at {worst_t:.3f} s) <= 1e-9 J")
            check(Z <= 0.05 * max(s["energy_dissipated_J"], 1e-12) or Z < 1e-6,
                  f"the zero-order-hold term Z = {Z:.4g} J is small next to the dissipated {s['energy_dissipated_J']:.4g} J")
        elif name == "device-energy":
            hap = system.get("haptics", {})
            K = hap.get("stiffness", [150.0, 150.0, 150.0, 1.5])
            B = hap.get("damping", [5.0, 5.0, 5.0, 0.05])
            E0 = system.get("pspm", {}).get("initial_energy_j", 0.0)
            dev = read_device(out)
            dt_rows = dev["t"][1] - dev["t"][0]
            check(abs(dt_rows - period) < 1e-9, "device.csv has one row per period")
            check(s.get("haptic_coupling") == "device", f"the coupling ran at the device ({s.get('haptic_coupling')})")
            y = [dev[f"y_{i + 1}"] for i in range(4)]
            tau = [dev[f"tau_{i + 1}"] for i in range(4)]
            # The spring is connected at psibar = y (docs/haptics.md): phi(y_0, psibar_0) = 0.
            worst, wk, W, Z = zoh_bound_check(y, tau, K, B, period, E0)
            cell_W = dev["W"][-2] if len(dev["W"]) > 1 else 0.0
            check(abs(W - cell_W) <= 1e-9 + 1e-9 * abs(W), f"W from the device rows {W:.9g} J = the cell's own {cell_W:.9g} J")
            check(abs(dev["W"][-1] - s["energy_to_operator_J"]) <= 1e-12 + 1e-12 * abs(W),
                  f"the summary's energy_to_operator_J {s['energy_to_operator_J']:.9g} J is the device's")
            check(worst <= 1e-9, f"max over ticks of W_k - (E(0) + Z_k) = {worst:.4g} J at {dev['t'][wk]:.3f} s <= 1e-9 J "
                                 f"(E(0) = {E0} J, W_max = {max(dev['W']):.4g} J, Z = {Z:.4g} J)")
            check(min(dev["tank"]) >= 0.0, f"the device's reservoir >= 0 (min {min(dev['tank']):.4g} J)")
            check(max(abs(v) for i in range(4) for v in tau[i]) > 0.0, "the device applied forces in this run")
        elif name == "link":
            faults = scenario.get("fault", [])
            delays = [fw for fw in faults if fw["kind"] == "haptic_delay"]
            losses = [fw for fw in faults if fw["kind"] == "haptic_loss"]
            check(bool(delays or losses), f"{len(delays)} haptic_delay and {len(losses)} haptic_loss windows")
            rtt = s.get("max_haptic_round_trip_ms")
            for fw in delays:
                up = fw.get("delay_up_ms", fw.get("delay_ms", 0.0))
                down = fw.get("delay_down_ms", fw.get("delay_ms", 0.0))
                check(rtt is not None and rtt >= up + down, f"measured round trip {rtt} ms >= {up} + {down} ms")
            end = scenario["duration_s"]
            expected = sum(fw["loss"] * max(0.0, min(fw["at_s"] + fw["duration_s"], end) - fw["at_s"]) / period for fw in losses)
            for key in ("haptic_commands_dropped", "haptic_states_dropped"):
                check(abs(s[key] - expected) <= 0.2 * expected + 10, f"{key} = {s[key]} ~ {expected:.0f} (the loss asked)")
        elif name == "view":
            settle, margin, pin = float(args[0]), float(args[1]), float(args[2])
            with open(os.path.join(out, "scene.json")) as fs:
                half = json.load(fs).get("camera_half_fov", 0.6)
            spread_target = system.get("camera_servo", {}).get("spread", 0.3)
            points = ("img_g_x", "img_g_y", "img_o_x", "img_o_y")
            seen = [k for k in range(n) if all(math.isfinite(d[c][k]) for c in points)]
            check(bool(seen), f"the image points are in telemetry ({len(seen)} of {n} rows)")
            if not seen:
                continue
            first = seen[0]
            rows = range(first, n)
            lost = [k for k in rows if not all(math.isfinite(d[c][k]) for c in points)]
            check(not lost, f"both points seen on every row from the first vision sample ({t[first]:.3f} s)"
                  + (f" (not at {t[lost[0]]:.3f} s)" if lost else ""))
            k_edge = max(rows, key=lambda k: max(abs(d[c][k]) if math.isfinite(d[c][k]) else math.inf for c in points))
            edge = max(abs(d[c][k_edge]) for c in points)
            check(edge <= half - margin, f"largest |image coordinate| {edge:.3f} (at {t[k_edge]:.2f} s) "
                                         f"<= {half:g} - {margin:g} (field of view minus margin)")
            after = [k for k in rows if t[k] >= settle]
            spread = [d["img_spread"][k] for k in after]
            mid = [math.hypot(d["img_mid_x"][k], d["img_mid_y"][k]) for k in after]
            k_s = max(range(len(after)), key=lambda i: abs(spread[i] - spread_target))
            k_m = max(range(len(after)), key=lambda i: mid[i])
            check(abs(spread[k_s] - spread_target) <= 0.2 * spread_target,
                  f"from {settle:g} s on, spread {min(spread):.3f}..{max(spread):.3f} within 20 % of {spread_target:g} "
                  f"(worst {spread[k_s]:.3f} at {t[after[k_s]]:.2f} s)")
            check(mid[k_m] <= 0.1, f"from {settle:g} s on, mid-point at most {mid[k_m]:.3f} <= 0.1 from the centre "
                                   f"(at {t[after[k_m]]:.2f} s)")
            lo, hi, soft = robot_limits(system, system_dir, "camera_arm")
            tol = 0.2 * DEG
            worst_pin, worst_joint, worst_at = 0.0, 0, 0.0
            for j in range(6):
                qc = d[f"qc_{j + 1}"]
                since = None
                for k in range(n):
                    on = qc[k] <= lo[j] + soft[j] + tol or qc[k] >= hi[j] - soft[j] - tol
                    if on and since is None:
                        since = t[k]
                    if since is not None and (not on or k == n - 1):
                        if t[k] - since > worst_pin:
                            worst_pin, worst_joint, worst_at = t[k] - since, j, since
                        since = None
            check(worst_pin <= pin, f"longest time a camera joint sits on its soft limit: {worst_pin:.3f} s"
                                    + (f" (joint {worst_joint + 1} from {worst_at:.2f} s)" if worst_pin else "")
                                    + f" <= {pin:g} s")
        elif name == "held":
            a, b, bound = float(args[0]), float(args[1]), float(args[2])
            w = window(a, b)
            check(bool(w) and min(d["u"][k] for k in w) >= 0.999999, f"u = 1 over {a}..{b} s")
            for j in range(6):
                q = [d[f"q_{j + 1}"][k] for k in w]
                check(max(q) - min(q) <= bound, f"q_{j + 1} moves {max(q) - min(q):.4f} rad over {a}..{b} s <= {bound} rad")
        elif name == "no-fault":
            code = FAULT[args[0]]
            rows = [k for k in range(n) if d["fault"][k] == code]
            check(not rows, f"no {args[0]} in the fault column" + (f" (first at {t[rows[0]]:.3f} s)" if rows else ""))
        elif name == "cues-off":
            free = [k for k in range(n) if d["H_traj"][k] == 0.0]
            bad = [k for k in free if fnorm[k] != 0.0]
            check(len(free) > 0, f"{len(free)} rows with H_traj = 0")
            check(not bad, f"|f| = 0 on all of them" + (f" (not at t = {t[bad[0]]:.3f} s: {fnorm[bad[0]]:.3g} N)" if bad else ""))
        elif name in ("push", "cue-on"):
            a, b, threshold = float(args[0]), float(args[1]), float(args[2])
            w = window(a, b)
            k = max(w, key=lambda i: fnorm[i])
            check(fnorm[k] > threshold, f"max |f| over {a}..{b} s = {fnorm[k]:.3f} N at {t[k]:.2f} s > {threshold} N")
            if name == "push":
                for j in (int(c) - 1 for c in args[3]):
                    check(f[k][j] * lam[k][j] < 0.0, f"at the peak f_{j + 1} = {f[k][j]:.3f} N opposes lambda_{j + 1} = {lam[k][j]:.5f}")
                if os.path.exists(os.path.join(out, "plan_costs.csv")):
                    plan = read_plan(out)
                    pw = [i for i in range(len(plan["t"])) if a <= plan["t"][i] <= b]
                    hjl = max(plan["max_H_JL"][i] for i in pw)
                    hs = max(plan["max_H_S"][i] for i in pw)
                    check(max(hjl, hs) > 1e-3, f"the plan is in a band meanwhile: max along it H_JL {hjl:.3g}, H_S {hs:.3g} > 1e-3")
                else:
                    print("  --   no plan_costs.csv (a bench run: the plan probe is isc-sim's); H_traj below")
                check(d["H_traj"][k] > 0.0, f"H_traj = {d['H_traj'][k]:.3g} > 0 at the peak")
        elif name == "cue-dir":
            a, b, i = float(args[0]), float(args[1]), int(args[2]) - 1
            w = window(a, b)
            k = max(w, key=lambda r: fnorm[r])
            others = [j for j in range(3) if j != i]
            comps = ", ".join(f"{f[k][j]:.3f}" for j in range(3))
            check(all(abs(f[k][i]) > abs(f[k][j]) for j in others),
                  f"at the peak ({t[k]:.2f} s, |f| = {fnorm[k]:.3f} N) f = ({comps}) N: |f_{i + 1}| is the largest")
            peak = [max(abs(f[r][j]) for r in w) for j in range(3)]
            check(all(peak[i] > peak[j] for j in others),
                  f"over {a:g}..{b:g} s max |f_j| = " + ", ".join(f"{v:.3f}" for v in peak) + f" N: f_{i + 1}'s is the largest")
            on = [r for r in w if fnorm[r] >= 0.1 * fnorm[k]]
            leads = sum(1 for r in on if all(abs(f[r][i]) >= abs(f[r][j]) for j in others))
            print(f"  --   f_{i + 1} leads on {leads} of {len(on)} cue-on rows ({100.0 * leads / max(len(on), 1):.1f} %)")
            if "lambda_A_1" in d:
                la = [d[f"lambda_A_{j + 1}"][k] for j in range(3)]
                ang = [d[f"lambda_A_ang_{j + 1}"][k] for j in range(3)]
                print("  --   at the peak lambda_A = (" + ", ".join(f"{v:.3g}" for v in la) + ") 1/s: from the rotations ("
                      + ", ".join(f"{v:.3g}" for v in ang) + "), from the translations ("
                      + ", ".join(f"{x - y:.3g}" for x, y in zip(la, ang)) + ")")
        elif name == "no-jump":
            tr = system.get("trajectory", {})
            vmax = tr.get("max_speed_m_s", 0.05) * period
            wmax = tr.get("max_angular_speed_rad_s", 0.5) * period
            qv = system.get("gripper_arm", {}).get("max_joint_velocity_rad_s", [1.0, 1.0, 1.0, 1.5, 1.5, 1.5])
            p = list(zip(d["grip_x"], d["grip_y"], d["grip_z"]))
            q = list(zip(d["grip_qw"], d["grip_qx"], d["grip_qy"], d["grip_qz"]))
            # Before the first object estimate there is no trajectory: the placeholder is the
            # identity in the object frame (docs/telemetry.md), and nothing is commanded from it.
            first = next(k for k in range(n) if p[k] != (0.0, 0.0, 0.0) or q[k] != (1.0, 0.0, 0.0, 0.0))
            # The first estimate averages settle_frames frames: the last of them captured at
            # (settle - 1) / rate, then the latency, then a few ticks.
            camera = {**system.get("sim", {})}
            vision = scenario.get("vision", {})
            rate = vision.get("rate_hz", camera.get("vision_rate_hz", 25.0))
            latency = vision.get("latency_ms", camera.get("vision_latency_s", 0.045) * 1e3) * 1e-3
            settle = system.get("estimator", {}).get("settle_frames", 10)
            ready = (settle - 1) / rate + latency + 0.01
            check(t[first] <= ready, f"the commanded pose exists from {t[first]:.3f} s (the first estimate, "
                  f"{settle} frames at {rate:g} Hz + {latency * 1e3:g} ms: {ready:.3f} s) on")
            step = max(math.dist(p[k], p[k - 1]) for k in range(first + 1, n))
            turn = max(quat_angle(q[k], q[k - 1]) for k in range(first + 1, n))
            qstep = [max(abs(d[f"qcmd_{j + 1}"][k] - d[f"qcmd_{j + 1}"][k - 1]) for k in range(1, n)) / period for j in range(6)]
            moved = math.dist(p[first], p[-1])
            check(moved > 0.01, f"the commanded gripper pose moved ({moved:.3f} m from start to end)")
            # 0.1 %: the limiter (control/trajectory/along_trajectory_motion.cpp) scales du by the
            # path's derivatives at the start of the tick, a first-order estimate of the step; a jump
            # would be orders of magnitude beyond it.
            check(step <= vmax * (1 + 1e-3), f"largest per-tick step {step * 1e6:.3f} um <= {vmax * 1e6:.3f} um (+0.1 %)")
            check(turn <= wmax * (1 + 1e-3), f"largest per-tick turn {turn * 1e6:.3f} urad <= {wmax * 1e6:.3f} urad (+0.1 %)")
            check(all(qstep[j] <= qv[j] * (1 + 1e-6) for j in range(6)),
                  "largest qcmd rates " + ", ".join(f"{v:.3f}" for v in qstep) + " rad/s within max_joint_velocity_rad_s")
        elif name == "fault":
            kind, a, b = args[0], float(args[1]), float(args[2])
            codes = d["fault"]
            if kind == "vision_dropout":
                rows = [k for k in range(n) if codes[k] == FAULT["vision_stale"]]
                check(len(rows) > 0 and "vision_stale" in kinds, f"vision_stale in {len(rows)} rows and in the summary ({kinds})")
                if rows:
                    check(a <= t[rows[0]] <= b + 0.1, f"it starts inside the dropout ({t[rows[0]]:.3f} s)")
                    cols = ["u", "grip_x", "grip_y", "grip_z", "grip_qw", "grip_qx", "grip_qy", "grip_qz"]
                    frozen = all(d[c][k] == d[c][rows[0]] for c in cols for k in rows)
                    check(frozen, "u and grip_* constant while vision is stale")
                    before = window(a - 0.5, a)
                    check(d["u"][before[-1]] != d["u"][before[0]], "u was moving before the dropout (the freeze is real)")
                    after = [k for k in range(rows[-1] + 1, n) if t[k] <= t[rows[-1]] + 1.0]
                    check(after and d["u"][after[-1]] != d["u"][after[0]] and codes[after[-1]] == 0,
                          "motion resumes after it, with no fault left")
            elif kind == "haptic_link_loss":
                rows = [k for k in range(n) if codes[k] == FAULT["haptic_link_lost"]]
                check(len(rows) > 0 and "haptic_link_lost" in kinds, f"haptic_link_lost in {len(rows)} rows and in the summary ({kinds})")
                if rows:
                    check(a <= t[rows[0]] <= b, f"it starts inside the loss ({t[rows[0]]:.3f} s)")
                    check(all(d[f"tau_{i + 1}"][k] == 0.0 for i in range(4) for k in rows), "tau = 0 while the link is lost")
                    # docs/safety.md: the slave holds its command while the loss is short, and a loss
                    # longer than haptic_loss_stop_ms latches a safe stop (an e-stop pressed meanwhile
                    # would have gone unseen): the arms stop where they stand, to the end of the run.
                    stop_after = safety.get("haptic_loss_stop_ms", 100.0) * 1e-3
                    short = [k for k in rows if t[k] < t[rows[0]] + stop_after - 0.002]
                    held = all(d[f"qcmd_{j + 1}"][k] == d[f"qcmd_{j + 1}"][short[0]] for j in range(6) for k in short)
                    check(held, f"qcmd constant (slave held) for the first {stop_after * 1e3:.0f} ms of the loss")
                    if b - a > stop_after:
                        check(rows[-1] == n - 1, "a loss longer than haptic_loss_stop_ms latches: the stop lasts to the end")
                        settle = [k for k in rows if t[k] >= t[rows[0]] + stop_after + 0.005]
                        still = all(d[f"q_{j + 1}"][k] == d[f"q_{j + 1}"][settle[0]] for j in range(6) for k in settle)
                        check(still, "the gripper arm's measured joints constant once the stop latched")
                    before = window(a - 0.5, a)
                    check(any(d[f"qcmd_{j + 1}"][before[-1]] != d[f"qcmd_{j + 1}"][before[0]] for j in range(6)),
                          "qcmd was moving before the loss (the hold is real)")
            elif kind == "drive_fault":
                rows = [k for k in range(n) if codes[k] == FAULT["drive_fault"]]
                check(len(rows) > 0 and "drive_fault" in kinds, f"drive_fault in {len(rows)} rows and in the summary ({kinds})")
                if rows:
                    check(a <= t[rows[0]] <= a + 0.01, f"raised within 10 ms of the injection ({t[rows[0]]:.3f} s)")
                    check(rows[-1] == n - 1, "latched to the end of the run")
                    settle = [k for k in rows if t[k] >= t[rows[0]] + 0.005]
                    still = all(d[f"{arm}_{j + 1}"][k] == d[f"{arm}_{j + 1}"][settle[0]]
                                for arm in ("q", "qc") for j in range(6) for k in settle)
                    check(still, "both arms' measured joints constant from 5 ms after the fault (every drive stopped)")
                    before = window(a - 0.5, a)
                    check(any(d[f"{arm}_{j + 1}"][before[-1]] != d[f"{arm}_{j + 1}"][before[0]] for arm in ("q", "qc") for j in range(6)),
                          "the arms were moving before the fault (the stop is real)")
            elif kind == "haptic_delay":
                rows = [k for k in range(n) if codes[k] == FAULT["haptic_delay"]]
                check(len(rows) > 0 and "haptic_delay" in kinds, f"haptic_delay in {len(rows)} rows and in the summary ({kinds})")
                if rows:
                    # A longer round trip is seen when the first answer that went through it arrives:
                    # the measured round trip rises by a period per period from the slow-down on.
                    bound = safety.get("max_haptic_round_trip_ms", 20.0) * 1e-3
                    check(a <= t[rows[0]] <= a + bound + 0.01,
                          f"seen within the bound + 10 ms of the slow-down ({t[rows[0]] - a:.3f} s after it)")
                    check(all(d[f"tau_{i + 1}"][k] == 0.0 for i in range(4) for k in rows), "tau = 0 while the delay is beyond the bound")
                    # The round trip is the largest of the last 64 measured: it clears 64 periods
                    # after the link is fast again.
                    check(t[rows[-1]] <= b + 0.2, f"it clears after the slow-down ({t[rows[-1]]:.3f} s)")
                    after = window(b + 0.3, b + 1.0)
                    check(all(codes[k] != FAULT["haptic_delay"] for k in after) and any(
                        d["tau_1"][k] != 0.0 or d["tau_2"][k] != 0.0 for k in after), "forces come back once it cleared")
                    if os.path.exists(os.path.join(out, "device.csv")):
                        # At the device the force is zero from when "forces off" reaches it (the
                        # command delay later) for as long as the fault lasts.
                        dev = read_device(out)
                        down = max(fw.get("delay_down_ms", fw.get("delay_ms", 0.0)) + fw.get("jitter_ms", 0.0)
                                   for fw in scenario.get("fault", []) if fw["kind"] == "haptic_delay") * 1e-3
                        off = [k for k in range(len(dev["t"])) if t[rows[0]] + down + 0.002 <= dev["t"][k] <= t[rows[-1]]]
                        check(len(off) > 0 and all(dev[f"tau_{i + 1}"][k] == 0.0 for i in range(4) for k in off),
                              f"the device applies no force from {down * 1e3:.0f} ms after the fault to its end ({len(off)} periods)")
            elif kind == "loop_stall":
                rows = [k for k in range(n) if codes[k] == FAULT["loop_stall"]]
                check(len(rows) > 0 and "loop_stall" in kinds, f"loop_stall in {len(rows)} rows and in the summary ({kinds})")
                gap = max(t[k] - t[k - 1] for k in range(1, n))
                check(abs(gap - (b - a) - period) < 1e-6, f"no tick ran during the stall (a {gap * 1e3:.0f} ms gap)")
                if rows:
                    check(abs(t[rows[0]] - b) < 2 * period, f"the stop fires on the first tick after it ({t[rows[0]]:.3f} s)")
                    check(rows[-1] == n - 1, "latched to the end of the run")
                    check(all(d[f"tau_{i + 1}"][k] == 0.0 for i in range(4) for k in rows), "tau = 0 from then on")
                missed = d["missed_periods"][-1]
                check(abs(missed - (b - a) / period) <= 1, f"missed_periods = {missed:.0f} in telemetry (and {s['missed_periods']} in the summary)")
            else:
                check(False, f"unknown fault kind {kind}")
        else:
            check(False, f"unknown check {c}")
    print(f"check_run: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
