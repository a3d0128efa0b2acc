#!/usr/bin/env python3
"""Runs scenarios/beyond/*.yaml and the paper's 3-cable feedforward case (the
baseline: the paper's controller and static allocator on the same circle) on
the Simbody plant and prints the README's comparison table (markdown).

    tools/beyond_table.py [--cddr build/cddr] [--out out/beyond]
"""
import argparse
import glob
import os

from cddr_runs import run_summary


def run(cddr, path, out, extra=()):
    return run_summary(cddr, path, os.path.join(out, os.path.basename(path)[:-5]), extra)


def row(name, s):
    torque = max(abs(s["min_torque_Nm"]), abs(s["max_torque_Nm"]))
    return (f"| {name} | {1e3 * s['peak_error_m']:.3g} | {1e3 * s['rms_error_m']:.3g} | "
            f"{s['min_tension_N']:.2f} | {s['slack_events']} ({1e3 * s['slack_time_s']:.0f} ms) | "
            f"{torque:.2f} | {s['min_torque_Nm']:.2f} | {s.get('saturated_samples', 0)} | "
            f"{s.get('limited_samples', 0)} |")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cddr", default="build/cddr")
    ap.add_argument("--out", default="out/beyond")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print("| scenario (Simbody plant) | peak error (mm) | RMS error (mm) | min actual tension (N) "
          "| slack events (time) | peak torque (N m) | min torque (N m) | saturated samples "
          "| acceleration-limited samples |")
    print("|---|---|---|---|---|---|---|---|---|")
    base = os.path.join(root, "scenarios", "paper", "three_cable_feedforward.yaml")
    print(row("paper: PD + feedforward, static allocation (baseline)",
              run(a.cddr, base, a.out, ("--set", "allocator.method=exact"))))
    print(row("baseline at 1 kHz (for the encoder rows)",
              run(a.cddr, base, os.path.join(a.out, "1khz"),
                  ("--set", "allocator.method=exact", "--set", "controller.rate_hz=1000"))))
    for path in sorted(glob.glob(os.path.join(root, "scenarios", "beyond", "*.yaml"))):
        print(row(f"`beyond/{os.path.basename(path)}`", run(a.cddr, path, a.out)))


if __name__ == "__main__":
    main()
