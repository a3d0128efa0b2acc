"""Shared by tools/paper_table.py and tools/beyond_table.py: run one scenario
with the cddr program (no rendering) and return its summary.json."""
import json
import os
import subprocess


def run_summary(cddr, scenario, folder, extra=()):
    """`cddr run SCENARIO --out FOLDER --quiet --no-render EXTRA...`; the summary as a dict."""
    subprocess.run([cddr, "run", scenario, "--out", folder, "--quiet", "--no-render", *extra],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(folder, "summary.json")) as f:
        return json.load(f)
