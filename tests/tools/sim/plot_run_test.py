#!/usr/bin/env python3
"""isc-sim's pictures (tools/sim/plot_run.py): the scene figure's instants and the joint figure.
    plot_run_test.py   (with a Python that has matplotlib: ISC_PYTHON)"""
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tools", "sim"))
import plot_run  # noqa: E402


def event(t, kind, value=0.0, category="event"):
    return {"t": t, "kind": kind, "category": category, "value": value}


class SceneInstants(unittest.TestCase):
    def test_the_first_constraint_and_the_end_are_kept_with_four_cue_peaks(self):
        # The case that cut the end: 4 cue peaks before it, plus the first constraint.
        events = [event(3.0, "cue_peak", 1.0), event(5.0, "constraint", 1.0), event(6.0, "constraint", 2.0),
                  event(8.0, "cue_peak", 3.0), event(12.0, "cue_peak", 2.0), event(15.0, "cue_peak", 4.0),
                  event(20.0, "end")]
        chosen = plot_run.scene_instants({"events": events}, [])
        self.assertEqual(len(chosen), 5)
        self.assertEqual([e["t"] for e in chosen], sorted(e["t"] for e in chosen))
        self.assertIn(5.0, [e["t"] for e in chosen if e["kind"] == "constraint"])
        self.assertEqual(chosen[-1]["kind"], "end")
        # The room left goes to the largest peaks: 4, 3, 2 N (the 1 N one is dropped).
        self.assertEqual(sorted(e["value"] for e in chosen if e["kind"] == "cue_peak"), [2.0, 3.0, 4.0])

    def test_a_fault_comes_before_the_peaks_and_the_limit_holds(self):
        events = [event(1.0, "vision_stale", 1, "fault"), event(2.0, "constraint", 1.0)] + \
                 [event(3.0 + i, "cue_peak", float(i)) for i in range(4)] + [event(9.0, "end")]
        chosen = plot_run.scene_instants({"events": events}, [], limit=4)
        self.assertEqual([e["kind"] for e in chosen], ["vision_stale", "constraint", "cue_peak", "end"])
        self.assertEqual(chosen[2]["value"], 3.0)

    def test_without_events_the_snapshots(self):
        scene = {"events": [event(4.0, "end")], "snapshots": [{"t": float(t)} for t in range(7)]}
        chosen = plot_run.scene_instants(scene, [])
        self.assertEqual([e["t"] for e in chosen], [0.0, 1.0, 2.0, 3.0, 4.0])


class Joints(unittest.TestCase):
    def test_both_arms_every_joint(self):
        n = 50
        d = {"t": [i * 0.1 for i in range(n)]}
        for i in range(1, 7):
            d[f"q_{i}"] = [0.1 * i + 0.01 * k for k in range(n)]
            d[f"qcmd_{i}"] = d[f"q_{i}"]
            d[f"qc_{i}"] = [-0.1 * i - 0.01 * k for k in range(n)]
        lim = {"lower": [-3.0] * 6, "upper": [3.0] * 6, "margin": [0.035] * 6}
        scene = {"joint_limits": {"gripper_arm": dict(lim, band=[0.26] * 6), "camera_arm": dict(lim, band=[0.0] * 6)}}
        drawn = []
        real_plot = plot_run.plt.Axes.plot

        def plot(ax, *args, **kw):
            drawn.append(kw.get("label"))
            return real_plot(ax, *args, **kw)

        with tempfile.TemporaryDirectory() as out:
            plot_run.plt.Axes.plot = plot
            try:
                plot_run.joints(out, "test", d, scene, ([], [], []), {"camera_servo": {"joint_limit_band_rad": 0.3}})
            finally:
                plot_run.plt.Axes.plot = real_plot
            self.assertTrue(os.path.getsize(os.path.join(out, "joints.png")) > 10_000)
        for i in range(1, 7):
            self.assertIn(f"q{i} measured", drawn)
            self.assertIn(f"qc{i} measured", drawn)


if __name__ == "__main__":
    unittest.main(verbosity=2)
