#!/usr/bin/env python3
"""Markdown tables of the integrator study (tests/benchmarks/bench_integrators.cpp)
from Google Benchmark's JSON (with --benchmark_repetitions, the medians).

    build/cddr_bench --benchmark_filter=BM_Integrator --benchmark_min_time=0.01 \\
        --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \\
        --benchmark_out=integrators.json --benchmark_out_format=json
    tools/integrator_table.py integrators.json > tests/benchmarks/integrators.md

Per control mode (1 kHz sampled, continuous) and case (3 and 4 cables): for
each integrator and accuracy the median wall time of a 1 s run, the
evaluations of the equations of motion per simulated second, the largest
position error against the reference run, and whether the cable events match
the reference's. Runs with an error of 1e-6 m or more are marked; the cheapest
run under it is in bold, cheapest by evaluations (which do not depend on the
machine's load, and cost about the same in every integrator), ties broken by
wall time.
"""
import json
import re
import sys

LIMIT_M = 1e-6


def si(x):
    for scale, unit in ((1, ""), (1e-3, "m"), (1e-6, "u"), (1e-9, "n"), (1e-12, "p")):
        if abs(x) >= scale:
            return f"{x / scale:.3g} {unit}"
    return f"{x:.3g} "


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        data = json.load(f)
    has_medians = any(b.get("aggregate_name") == "median" for b in data["benchmarks"])
    runs, refs, failed = {}, {}, []
    for b in data["benchmarks"]:
        if has_medians and b.get("aggregate_name") not in ("median", None):
            continue
        if has_medians and b.get("run_type") == "iteration" and "error_occurred" not in b:
            continue
        m = re.match(r"BM_Integrator/(\w+)/(\w+)/(\w+)/([0-9.e-]+)", b["name"])
        r = re.match(r"BM_IntegratorReference/(\w+)/(\w+)", b["name"])
        if m:
            key = (m.group(2), m.group(1))
            if b.get("error_occurred"):
                lines = b.get("error_message", "").splitlines() or ["?"]
                why = next((l for l in lines if "Unable to advance" in l), lines[-1])
                entry = (key, m.group(3), m.group(4), why.split("): ")[-1])
                if entry not in failed:  # once, not once per repetition
                    failed.append(entry)
                continue
            runs.setdefault(key, []).append((m.group(3), m.group(4), b))
        elif r:
            refs[(r.group(2), r.group(1))] = b
    if not runs:
        sys.exit(f"{sys.argv[1]}: no BM_Integrator results")
    ctx = data.get("context", {})
    print(f"Measured {ctx.get('date', '?')} on {ctx.get('num_cpus', '?')} CPUs, load average "
          f"{', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}; medians of "
          f"{ctx.get('repetitions', data['benchmarks'][0].get('repetitions', '?'))} (Debian's Simbody).\n")
    for key in sorted(runs, key=lambda k: (k[0] != "1000Hz", k[1] != "three")):
        control, case = key
        ref = refs.get(key)
        title = f"{'1 kHz sampled control' if control == '1000Hz' else 'continuous control'}, " \
                f"{'3' if case == 'three' else '4'}-cable paper case"
        print(f"### {title}\n")
        if ref:
            print(f"Reference: RungeKuttaMerson at 1e-12; RungeKuttaFeldberg at 1e-12 is within "
                  f"{si(ref['ref_spread_m'])}m of it.\n")
        print("| integrator | accuracy | ms per run | evaluations / s | steps / s | max error, m | events |")
        print("|---|---|---|---|---|---|---|")
        rows = runs[key]
        ok = [x for x in rows if x[2]["error_m"] < LIMIT_M and x[2]["event_dt_s"] >= 0]
        best = min(ok, key=lambda x: (x[2]["evals"], x[2]["real_time"])) if ok else None
        for name, acc, b in rows:
            ms = f"{b['real_time']:.0f}"
            err = si(b["error_m"]) + ("" if b["error_m"] < LIMIT_M else " (over 1 µm)")
            events = f"within {si(b['event_dt_s'])}s" if b["event_dt_s"] >= 0 else "differ"
            cells = [name, acc, ms, f"{b['evals']:.0f}", f"{b['steps']:.0f}", err, events]
            if best and (name, acc) == (best[0], best[1]):
                cells = [f"**{c}**" for c in cells]
            print("| " + " | ".join(cells) + " |")
        for fkey, name, acc, why in failed:
            if fkey == key:
                print(f"| {name} | {acc} | failed: {why.strip()} | | | | |")
        print()


if __name__ == "__main__":
    main()
