#!/usr/bin/env python3
"""Runs the paper's four cases under both readings on both plants and prints
the README's reproduction table (markdown). Standard library only.

    tools/paper_table.py [--cddr build/cddr] [--out out/paper]
"""
import argparse
import json
import os
import sys

from cddr_runs import run_summary

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The paper's cases and what it says of each: scenarios/paper/paper.json, the
# same data the comparison report and test_paper use.
with open(os.path.join(ROOT, "scenarios", "paper", "paper.json"), encoding="utf-8") as f:
    PAPER_DATA = json.load(f)
CASES = [(c["scenario"][:-len(".yaml")],
          f"{c['cables']} cables, {'feedforward' if c['feedforward'] else 'no feedforward'}",
          f"{c['paper']} ({c['figure']})") for c in PAPER_DATA["cases"]]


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
    root = ROOT
    print("| case | paper | reading | reduced model (eq. 11) | Simbody model |")
    print("|---|---|---|---|---|")
    for name, label, says in CASES:
        for reading in ("force", "torque"):
            path = os.path.join(root, "scenarios", "paper",
                                f"{name}.yaml" if reading == "force" else f"torque/{name}_torque.yaml")
            red = run(a.cddr, path, reading, "reduced", a.out)
            sim = run(a.cddr, path, reading, "simbody", a.out)
            paper = says if reading == "force" else "″"
            print(f"| {label} | {paper} | {reading} | {cell(red)} | {cell(sim)} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
