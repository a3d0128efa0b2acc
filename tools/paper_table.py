#!/usr/bin/env python3
"""Runs the paper's four cases under both readings on both plants and prints
the README's reproduction table (markdown). Standard library only.

    tools/paper_table.py [--cddr build/cddr] [--out out/paper]
"""
import argparse
import os
import sys

from cddr_runs import run_summary

CASES = [("three_cable_no_feedforward", "3 cables, no feedforward"),
         ("three_cable_feedforward", "3 cables, feedforward"),
         ("four_cable_no_feedforward", "4 cables, no feedforward"),
         ("four_cable_feedforward", "4 cables, feedforward")]
PAPER = {
    "three_cable_no_feedforward": "peak ~±4 cm after halfway (Fig. 8)",
    "three_cable_feedforward": "peak ~±2 cm after halfway, ~0 at the end; all 3 tensions dip below 0; torques > 0 (Figs. 9a-d)",
    "four_cable_no_feedforward": "worse than 3 cables (Fig. 10)",
    "four_cable_feedforward": "worse than 3 cables, FF halves error; some tensions < 0; torques > 0 (Figs. 11a-d)",
}


def run(cddr, scenario, reading, plant, out):
    folder = os.path.join(out, f"{os.path.basename(scenario)[:-5]}_{reading}_{plant}")
    return run_summary(cddr, scenario, folder, ("--set", f"simulation.model={plant}"))


def cell(s):
    text = (f"{1e3 * s['peak_error_m']:.1f} mm @ {s['t_peak_s']:.2f} s, "
            f"rms {1e3 * s['rms_error_m']:.1f}, end {1e3 * s['final_error_m']:.1f} mm; "
            f"T {s['min_tension_N']:.2f}..{s['max_tension_N']:.1f} N; "
            f"τ {s['min_torque_Nm']:.3f}..{s['max_torque_Nm']:.2f} N m")
    if s["plant"] == "simbody":
        text += f"; {s['slack_events']} slack ({1e3 * s['slack_time_s']:.0f} ms)"
    return text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cddr", default="build/cddr")
    ap.add_argument("--out", default="out/paper")
    a = ap.parse_args()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    print("| case | paper | reading | reduced model (eq. 11) | Simbody model |")
    print("|---|---|---|---|---|")
    for name, label in CASES:
        for reading in ("force", "torque"):
            path = os.path.join(root, "scenarios", "paper",
                                f"{name}.yaml" if reading == "force" else f"torque/{name}_torque.yaml")
            red = run(a.cddr, path, reading, "reduced", a.out)
            sim = run(a.cddr, path, reading, "simbody", a.out)
            paper = PAPER[name] if reading == "force" else "″"
            print(f"| {label} | {paper} | {reading} | {cell(red)} | {cell(sim)} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
