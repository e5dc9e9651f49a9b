#!/usr/bin/env python3
"""scenes/paper/sweep_table.py on two synthetic runs whose tables are known by construction.

Run waves.height=3 is complete: 1000 s in rows every 0.5 s with the force F = 2 N/s * t, so the
mean over a window (a, a + 250] is 2 * (a + 125.25) N (the rows' times, 0.5 s apart, average to
a + 125.25), its peak column 3 F with one spike of 9 kN at t = 600 s. Run waves.height=4 stopped
at t = 600 s with F = 1 kN: its third window is partial and must show in brackets to 600 s. The
wall times (2 h and 1.5 h) must add to 3.50 h, and the floe-steps per second and the energy error
must come from run.json as written.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

script = sys.argv[1]
failures = []


def write_run(folder, rows, force, status, wall, floe_steps, error, sim_time):
    os.makedirs(folder)
    with open(os.path.join(folder, "series.csv"), "w") as f:
        f.write("t,floes,barrier_force,barrier_force_peak\n")
        for k in range(1, rows + 1):
            t = 0.5 * k
            peak = 9000.0 if k == 1200 else 3.0 * force(t)
            f.write(f"{t!r},500,{force(t)!r},{peak!r}\n")
    with open(os.path.join(folder, "run.json"), "w") as f:
        json.dump({"status": status, "sim_time": sim_time, "floes": 500, "wall_seconds": wall,
                   "floe_steps": floe_steps, "energy": {"energy_error": error}}, f)


def run(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as d:
    a, b = os.path.join(d, "waves.height=3"), os.path.join(d, "waves.height=4")
    write_run(a, 2000, lambda t: 2.0 * t, "completed", 7200.0, 1.8e10, -3.27e-6, 1000.0)
    write_run(b, 1200, lambda t: 1000.0, "running", 5400.0, 2.7e9, 4.0e-7, 600.0)
    out = run(a, b)
    if out.returncode != 0:
        sys.exit(f"sweep_table.py failed ({out.returncode}): {out.stderr}")
    text = out.stdout

    want_rows = [
        "| H = 3 m | complete | 1000 s | 500 | 2.00 h | 2.50 × 10⁶ | 9.0 kN at 600 s | −3.3 × 10⁻⁶ |",
        "| H = 4 m | running | 600 s | 500 | 1.50 h | 0.50 × 10⁶ | 9.0 kN at 600 s | 4.0 × 10⁻⁷ |",
    ]
    for w in want_rows:
        if w not in text:
            failures.append(f"missing summary row {w!r}")
    if "| window (s) | H = 3 m | H = 4 m |" not in text:
        failures.append("window table's header is not named by the folders")
    windows = re.findall(r"^\| (\d+)–(\d+) \| ([^|]*) \| ([^|]*) \|$", text, re.M)
    if [(int(x[0]), int(x[1])) for x in windows] != [(250 * k, 250 * (k + 1)) for k in range(4)]:
        failures.append(f"windows {[(x[0], x[1]) for x in windows]}, not 0-250 ... 750-1000")
    for start, _, cell_a, cell_b in windows:
        want = 2.0 * (float(start) + 125.25) / 1e3
        if not re.fullmatch(r"\s*[\d.]+\s*", cell_a) or abs(float(cell_a) - want) > 0.005:
            failures.append(f"window from {start} s of H = 3 m: {cell_a} kN, not {want:.2f}")
        start = int(start)
        want_b = {0: "1.00", 250: "1.00", 500: "(1.00 to 600 s)", 750: ""}[start]
        if cell_b.strip() != want_b:
            failures.append(f"window from {start} s of H = 4 m: {cell_b.strip()!r}, not {want_b!r}")
    if "Total wall time: 2.00 + 1.50 = 3.50 h" not in text:
        failures.append("total wall time line missing or wrong")

    labelled = run(a, b, "--label", "first", "--label", "second")
    if "| first | complete" not in labelled.stdout or "| window (s) | first | second |" not in labelled.stdout:
        failures.append("--label does not name the rows and columns")

    # bad input: a clear error naming what is wrong, no table
    one_label = run(a, b, "--label", "only")
    if one_label.returncode == 0 or "give one per run" not in one_label.stderr:
        failures.append(f"one --label for two runs accepted: {one_label.returncode} {one_label.stderr!r}")
    missing = os.path.join(d, "nothing")
    gone = run(a, missing)
    if gone.returncode == 0 or missing not in gone.stderr or "|" in gone.stdout:
        failures.append(f"a missing run folder: {gone.returncode} {gone.stderr!r}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("ok")
