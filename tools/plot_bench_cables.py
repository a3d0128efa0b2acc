#!/usr/bin/env python3
"""Plots BM_CablesRun (tests/benchmarks/bench_cables.cpp): wall time per
simulated second against the number of cables n, for both plants, on log-log
axes with an n^2 line through the Simbody plant's n = 3 point, and prints the
markdown table of the same numbers. Reads Google Benchmark's JSON (with
--benchmark_repetitions, the medians).

    build/cddr_bench --benchmark_filter=BM_CablesRun --benchmark_repetitions=3 \\
        --benchmark_out=cables.json --benchmark_out_format=json
    tools/plot_bench_cables.py cables.json tests/benchmarks/figures/cost_vs_cables.png
"""
import json
import os
import re
import subprocess
import sys
import tempfile


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, png = sys.argv[1], sys.argv[2]
    with open(src) as f:
        data = json.load(f)
    rows = {}  # (plant, n) -> (per_sim_s_ms, setup_ms)
    has_medians = any(b.get("aggregate_name") == "median" for b in data["benchmarks"])
    for b in data["benchmarks"]:
        if has_medians and b.get("aggregate_name") != "median":
            continue
        m = re.match(r"BM_CablesRun/simbody:(\d)/cables:(\d+)", b["name"])
        if not m:
            continue
        plant = "simbody" if m.group(1) == "1" else "reduced"
        rows[(plant, int(m.group(2)))] = (b["per_sim_s_ms"], b["setup_ms"])
    if not rows:
        sys.exit(f"{src}: no BM_CablesRun results")
    ns = sorted({n for _, n in rows})
    print("| n | Simbody, ms per simulated s | Simbody set-up, ms | reduced, ms per simulated s | "
          "Simbody / reduced | Simbody / its n = 3 |")
    print("|---|---|---|---|---|---|")
    base = rows[("simbody", ns[0])][0]
    for n in ns:
        s, r = rows[("simbody", n)], rows[("reduced", n)]
        print(f"| {n} | {s[0]:.0f} | {s[1]:.2f} | {r[0]:.1f} | {s[0] / r[0]:.0f} | {s[0] / base:.2f} |")
    with tempfile.TemporaryDirectory() as tmp:
        dat = os.path.join(tmp, "cables.dat")
        with open(dat, "w") as f:
            for n in ns:
                f.write(f"{n} {rows[('simbody', n)][0]} {rows[('reduced', n)][0]}\n")
        n0 = ns[0]
        script = f"""set terminal pngcairo size 800,450 font 'DejaVu Sans,11'
set output '{png}'
set logscale xy
set xtics ({', '.join(str(n) for n in ns)})
set xlabel 'cables n'
set ylabel 'wall ms per simulated s'
set key top left
set grid
set title 'cost against the number of cables (1 kHz sampled control, exact allocator)'
plot '{dat}' using 1:2 with linespoints lw 2 pt 7 title 'Simbody plant', \\
     '{dat}' using 1:3 with linespoints lw 2 pt 5 title 'reduced plant', \\
     {base} * (x / {n0})**2 with lines dt 2 lc rgb 'gray' title 'n^2 from Simbody at n = {n0}'
"""
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
    print(f"\n{png}", file=sys.stderr)


if __name__ == "__main__":
    main()
