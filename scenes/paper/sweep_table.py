#!/usr/bin/env python3
"""The README's tables of a sweep: each run's state, and its mean force per window, side by side.

Reads each run folder's run.json and series.csv (python3, standard library only):

  python3 scenes/paper/sweep_table.py runs/fig3/waves.height=3 runs/fig3/waves.height=3.5 ...

and prints two Markdown tables:
  * one row per run: status, simulated time, floes at the end, wall time (run.json's
    wall_seconds, summed over resumed sessions), floe-steps per second over the whole run,
    the highest 0.5 s peak of the force on the barrier, and the energy balance error,
  * one row per --window (250 s) and one column per run: the mean force on the barrier, kN,
    in brackets where the series ends inside the window,
and the runs' total wall time. A run's column is named by its folder: `waves.height=3.5` (as
`pancake sweep` names them) gives "H = 3.5 m"; --label names them instead, once per run.
"""
import argparse
import json
import os
import signal
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pile_law import highest_peak, read_series, windows  # noqa: E402  (the same windows and peak as pile_law.py's)

SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def scientific(x):
    """-3.27e-06 as "−3.3 × 10⁻⁶", the README's way."""
    if x == 0.0:
        return "0"
    mantissa, exponent = f"{x:.1e}".split("e")
    sign = "−" if mantissa.startswith("-") else ""
    return f"{sign}{mantissa.lstrip('-')} × 10{str(int(exponent)).translate(SUPERSCRIPT)}"


def label_of(run):
    name = os.path.basename(os.path.normpath(run))
    if name.startswith("waves.height="):
        return f"H = {name.split('=', 1)[1]} m"
    return name


def read_run(run, width):
    try:
        with open(os.path.join(run, "run.json")) as f:
            info = json.load(f)
        t, force, peak, _ = read_series(run)
        return {
            "status": "complete" if info["status"] == "completed" else info["status"],
            "sim_time": info["sim_time"],
            "floes": info["floes"],
            "wall": info["wall_seconds"],
            "rate": info["floe_steps"] / info["wall_seconds"] if info["wall_seconds"] > 0 else float("nan"),
            "error": info["energy"]["energy_error"],
            "peak": highest_peak(t, peak),
            "windows": windows(t, force, peak, width),
            "series_end": t[-1],
        }
    except (OSError, KeyError, ValueError, ZeroDivisionError) as e:
        sys.exit(f"sweep_table.py: {run}: {e}")


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quietly, into head or less
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("runs", nargs="+", help="run folders (run.json, series.csv)")
    p.add_argument("--window", type=float, default=250.0, help="s, for the mean force (250)")
    p.add_argument("--label", action="append", help="name of each run's column, once per run, in their order")
    a = p.parse_args()
    if a.window <= 0.0:
        sys.exit("sweep_table.py: --window must be positive")
    labels = a.label or [label_of(r) for r in a.runs]
    if len(labels) != len(a.runs):
        sys.exit(f"sweep_table.py: {len(labels)} --label for {len(a.runs)} runs: give one per run")
    runs = [read_run(r, a.window) for r in a.runs]

    print("| run | status | simulated | floes | wall time | floe-steps/s | highest peak | energy balance error |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, r in zip(labels, runs):
        print(f"| {name} | {r['status']} | {r['sim_time']:.0f} s | {r['floes']} | {r['wall'] / 3600:.2f} h | "
              f"{r['rate'] / 1e6:.2f} × 10⁶ | {r['peak'][0] / 1e3:.1f} kN at {r['peak'][1]:.0f} s | "
              f"{scientific(r['error'])} |")
    print()
    print("| window (s) | " + " | ".join(labels) + " |")
    print("| --- " * (len(runs) + 1) + "|")
    rows = max(len(r["windows"]) for r in runs)
    for k in range(rows):
        start, end = k * a.window, (k + 1) * a.window
        cells = []
        for r in runs:
            w = [x for x in r["windows"] if abs(x[0] - start) < 1e-9]
            if not w:
                cells.append("")
            elif w[0][4]:
                cells.append(f"{w[0][2] / 1e3:.2f}")
            else:
                cells.append(f"({w[0][2] / 1e3:.2f} to {r['series_end']:.0f} s)")
        print(f"| {start:.0f}–{end:.0f} | " + " | ".join(cells) + " |")
    print()
    total = sum(r["wall"] for r in runs)
    parts = " + ".join(f"{r['wall'] / 3600:.2f}" for r in runs)
    print(f"Total wall time: {parts} = {total / 3600:.2f} h")


if __name__ == "__main__":
    main()
