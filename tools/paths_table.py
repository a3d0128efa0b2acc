#!/usr/bin/env python3
"""Runs scenarios/paths/*.yaml (the trajectory types beyond the circle) on the
Simbody plant and prints the README's table of them (markdown): peak and RMS
error, min tension, slack events, peak torque and the pre-flight result,
read from each run's summary.json through cddr_runs.

    tools/paths_table.py [--cddr build/cddr] [--out out/paths]
"""
import argparse
import glob
import os

from cddr_runs import run_summary


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cddr", default="build/cddr")
    ap.add_argument("--out", default="out/paths")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print("| scenario (Simbody plant) | peak error (mm) | RMS error (mm) | min actual tension (N) "
          "| slack events (time) | peak torque (N m) | pre-flight |")
    print("|---|---|---|---|---|---|---|")
    for path in sorted(glob.glob(os.path.join(root, "scenarios", "paths", "*.yaml"))):
        name = os.path.basename(path)[:-5]
        s = run_summary(a.cddr, path, os.path.join(a.out, name))
        torque = max(abs(s["min_torque_Nm"]), abs(s["max_torque_Nm"]))
        pre = "ok" if s["preflight"] == "ok" else (
            f"failed: {s['preflight_failure']}; {100 * s['preflight_failed_fraction']:.1f} % of the samples")
        print(f"| `paths/{name}.yaml` | {1e3 * s['peak_error_m']:.3g} | {1e3 * s['rms_error_m']:.3g} | "
              f"{s['min_tension_N']:.2f} | {s['slack_events']} ({1e3 * s['slack_time_s']:.0f} ms) | "
              f"{torque:.2f} | {pre} |")


if __name__ == "__main__":
    main()
