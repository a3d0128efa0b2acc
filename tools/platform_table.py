#!/usr/bin/env python3
"""Runs scenarios/platform/*.yaml (rigid platforms) on the Simbody
and the reduced plant and prints the README's table of them (markdown):
position and orientation errors, tensions, slack, and the largest difference
between the two plants, read from each run's summary.json through cddr_runs.

    tools/platform_table.py [--cddr build/cddr] [--out out/platform]
"""
import argparse
import glob
import math
import os

from cddr_runs import run_summary


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cddr", default="build/cddr")
    ap.add_argument("--out", default="out/platform")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print("| scenario (Simbody plant) | peak error (mm) | RMS error (mm) | peak e_θ (deg) | RMS e_θ (deg) "
          "| tensions (N) | slack events (time) | reduced plant: peak error (mm), peak e_θ (deg) |")
    print("|---|---|---|---|---|---|---|---|")
    for path in sorted(glob.glob(os.path.join(root, "scenarios", "platform", "*.yaml"))):
        name = os.path.basename(path)[:-5]
        s = run_summary(a.cddr, path, os.path.join(a.out, name))
        r = run_summary(a.cddr, path, os.path.join(a.out, name + "_reduced"), ["--set", "simulation.model=reduced"])
        deg = 180 / math.pi
        print(f"| `platform/{name}.yaml` | {1e3 * s['peak_error_m']:.3g} | {1e3 * s['rms_error_m']:.3g} | "
              f"{deg * s['peak_error_theta_rad']:.3g} | {deg * s['rms_error_theta_rad']:.3g} | "
              f"{s['min_tension_N']:.2f} .. {s['max_tension_N']:.2f} | {s['slack_events']} "
              f"({1e3 * s['slack_time_s']:.0f} ms) | {1e3 * r['peak_error_m']:.3g}, "
              f"{deg * r['peak_error_theta_rad']:.3g} |")


if __name__ == "__main__":
    main()
