#!/usr/bin/env python3
"""scenes/paper/pile_law.py on a synthetic run whose force is the thrust law by construction.

A pile of thickness t(time) = 0.2 m + 0.8 mm/s * time fills the last 40 m before the barrier
(a 5 cm layer elsewhere), and the force is F = K * 1/2 rho_i (1 - rho_i/rho_w) g t^2 W with
K = 3. The script must give back K (its force is a mean over +-25 s, which adds
(0.8 mm/s)^2 (25 s)^2 / 3 / t^2 < 0.35% to K), the exponent 2, and the pile's length (the 5 m
running mean falls under 0.12 m between 557 and 560 m).
"""
import os
import re
import subprocess
import sys
import tempfile

script = sys.argv[1]
K, rho_i, rho_w, g, W = 3.0, 900.0, 1010.0, 9.81, 8.75
c = 0.5 * rho_i * (1.0 - rho_i / rho_w) * g * W


def thickness(time):
    return 0.2 + 0.0008 * time


failures = []
with tempfile.TemporaryDirectory() as run:
    with open(os.path.join(run, "series.csv"), "w") as f:
        f.write("t,floes,barrier_force,barrier_force_peak\n")
        for k in range(1, 2001):
            time = 0.5 * k
            force = K * c * thickness(time) ** 2
            f.write(f"{time!r},1000,{force!r},{2.0 * force!r}\n")
    with open(os.path.join(run, "profile.csv"), "w") as f:
        f.write("t,x,thickness\n")
        for k in range(0, 101):
            time = 10.0 * k + 0.0004  # snapshot times a little off the grid, as in a run
            for i in range(600):
                x = i + 0.5
                f.write(f"{time!r},{x!r},{thickness(time) if x >= 560.0 else 0.05!r}\n")
    out = subprocess.run([sys.executable, script, run, "--until", "950"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"pile_law.py failed ({out.returncode}): {out.stderr}")
    rows = re.findall(r"^\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+(\d+)\s*$", out.stdout, re.M)
    times = [float(r[0]) for r in rows]
    if times != [250.0 + 50.0 * i for i in range(15)]:
        failures.append(f"samples at {times}, not every 50 s from 250 to 950 s")
    for r in rows:
        ts, thick, kn, k_fit, pile = float(r[0]), float(r[1]), float(r[2]), float(r[3]), float(r[4])
        if abs(thick - thickness(ts)) > 1e-3:
            failures.append(f"t = {ts}: thickness {thick}, not {thickness(ts):.3f}")
        if abs(k_fit - K) > 0.02:
            failures.append(f"t = {ts}: K = {k_fit}, not {K}")
        if not 40 <= pile <= 43:
            failures.append(f"t = {ts}: pile {pile} m, not 40-43 m")
    m = re.search(r"F ~ t\^([\d.]+) .*?(\d+) samples", out.stdout)
    if not m or abs(float(m.group(1)) - 2.0) > 0.01 or int(m.group(2)) != 15:
        failures.append(f"fit line wrong: {m.group(0) if m else 'missing'}")
    means = re.findall(r"^\s+0-\s+250 s: mean\s+([\d.]+) kN, peak\s+([\d.]+) kN", out.stdout, re.M)
    want = sum(K * c * thickness(0.5 * k) ** 2 for k in range(1, 501)) / 500 / 1e3
    if not means or abs(float(means[0][0]) - want) > 0.01 or abs(float(means[0][1]) - 2 * K * c * thickness(250) ** 2 / 1e3) > 0.1:
        failures.append(f"first window {means}, want mean {want:.2f} kN")
    bad = subprocess.run([sys.executable, script, os.path.join(run, "missing")], capture_output=True, text=True)
    if bad.returncode == 0 or "missing" not in bad.stderr:
        failures.append(f"a missing run folder gave exit {bad.returncode} and {bad.stderr!r}")

if failures:
    print(*failures, sep="\n")
    print("--- output ---\n" + out.stdout)
    sys.exit(1)
print("ok")
