#!/usr/bin/env python3
"""Runs the examples built against the installed package and checks their
numbers. Usage: check_examples.py EXAMPLES_BUILD_DIR CDDR_BINARY SCENARIO_DIR WORK_DIR

Each example prints `key value` lines (paper_robot also `event cable kind t`).
"""
import json
import subprocess
import sys

build, cddr, scenarios, work = sys.argv[1:5]
failures = []


def run(name, *args):
    out = subprocess.run([f"{build}/{name}", *args], check=True, capture_output=True, text=True).stdout
    values, events = {}, []
    for line in out.splitlines():
        words = line.split()
        if words and words[0] == "event":
            events.append((int(words[1]), words[2], float(words[3])))
        elif len(words) == 2:
            values[words[0]] = float(words[1])
    return values, events


def check(what, found, expected, tol):
    ok = abs(found - expected) <= tol
    print(f"{'ok  ' if ok else 'FAIL'} {what}: found {found:.12g}, expected {expected:.12g}, tolerance {tol:g}")
    if not ok:
        failures.append(what)


# paper_robot against `cddr run` of the same scenario: the same model built
# from the same components and stepped the same way, so round-off only.
values, events = run("paper_robot")
subprocess.run([cddr, "run", f"{scenarios}/paper/three_cable_feedforward.yaml", "--no-render", "--quiet",
                "--out", f"{work}/paper_run"], check=True, capture_output=True)
summary = json.load(open(f"{work}/paper_run/summary.json"))
check("paper_robot peak error (m)", values["peak_error_m"], summary["peak_error_m"], 1e-9)
check("paper_robot slack events", values["slack_events"], summary["slack_events"], 0)
expected_events = [(e["cable"], e["kind"], e["t_s"]) for e in summary["cable_events"]]
check("paper_robot number of cable events", len(events), len(expected_events), 0)
for (c, k, t), (ce, ke, te) in zip(events, expected_events):
    check(f"paper_robot cable {c} {k} time (s)", t, te, 1e-9)
    if (c, k) != (ce, ke):
        failures.append(f"event {c} {k} is {ce} {ke} in cddr run")

# payload_pendulum swing: the measured period against the linear model of a
# bob on the held pivot (1e-4 relative: that model leaves out the
# controller's damping K_D and the vertical coupling; 2.3e-6 was measured).
values, _ = run("payload_pendulum", "swing")
check("pendulum period (s)", values["period_s"], values["held_pivot_period_s"], 1e-4 * values["held_pivot_period_s"])
check("pendulum slack events", values["slack_events"], 0, 0)
# payload_pendulum rest: the settled cable tensions are the allocator's
# statics for S T = -(m + m_b) g (1e-6 N: the swing has decayed to ~1e-16
# rad; 1.3e-13 N was measured), and the end effector sags by m_b g / K_P.
values, _ = run("payload_pendulum", "rest")
check("pendulum rest tensions vs statics (N)", values["max_tension_difference_N"], 0, 1e-6)
check("pendulum sag (m)", values["sag_m"], 0.2 * 9.81 / 2000, 1e-9)
# payload_pendulum move: runs; the swing loads the cables.
values, _ = run("payload_pendulum", "move")
if not values["max_swing_rad"] > 0.1:
    failures.append("the move does not swing the bob")
print(f"pendulum move: swing {values['max_swing_rad']:.3f} rad, tensions {values['min_tension_N']:.2f}.."
      f"{values['max_tension_N']:.2f} N, {values['slack_events']:.0f} slack events")
# wall_spring: the PD law settles where K_P e balances the spring (1e-8 m:
# the transient has decayed by e^-13 after 4 s; 8e-11 m was measured).
values, _ = run("wall_spring")
check("wall spring equilibrium x (m)", values["final_x_m"], values["expected_x_m"], 1e-8)
check("wall spring equilibrium y (m)", values["final_y_m"], 0.0, 1e-8)

if failures:
    print("FAILED:", ", ".join(failures))
    sys.exit(1)
