#!/usr/bin/env python3
"""The numbers the README quotes for a paper run: force on the barrier against the pile.

Reads a run folder's series.csv and profile.csv (python3, standard library only):

  python3 scenes/paper/pile_law.py runs/full-H3.5 [--from 250] [--until 3000]

and prints
  * the mean and peak force on the barrier over windows (--window, 250 s),
  * every 50 s (profile.csv's snapshot times): the mean ice thickness t over the last 15 m
    before the barrier (floe volume per unit area), the mean force F over +-25 s around it (--around),
    K = F / (1/2 rho_i (1 - rho_i/rho_w) g t^2 W), the thrust coefficient of a floating
    granular layer pushed against a wall, and the pile's length (from the barrier back to
    where the profile, averaged over 5 m, falls under --pile-level, 0.12 m),
  * the exponent b of a least-squares fit F ~ t^b between --from and --until.

The densities, gravity, width and barrier position are the paper scenes' (Table 1); pass
others with --rho-ice, --rho-water, --width, --barrier.
"""
import argparse
import csv
import math
import os
import signal
import sys
from collections import defaultdict


def read_series(run):
    path = os.path.join(run, "series.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"pile_law.py: {path} has no rows")
    t = [float(r["t"]) for r in rows]
    force = [float(r["barrier_force"]) for r in rows]
    peak = [float(r["barrier_force_peak"]) for r in rows]
    return t, force, peak, rows[-1]["floes"]


def read_profile(run):
    path = os.path.join(run, "profile.csv")
    profile = defaultdict(list)
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            profile[float(r["t"])].append((float(r["x"]), float(r["thickness"])))
    return profile


def mean(values):
    return sum(values) / len(values) if values else float("nan")


def windows(t, force, peak, width):
    """(start, end, mean force, peak force, whole) of each window of width s from t = 0 that
    holds a row; whole is False for the last one where the series ends inside it."""
    out = []
    start = 0.0
    while start < t[-1] - 0.01:  # not a window for the last row alone, a round-off past its end
        end = start + width
        f = [x for tt, x in zip(t, force) if start < tt <= end]
        pk = [x for tt, x in zip(t, peak) if start < tt <= end]
        if f:
            out.append((start, end, mean(f), max(pk), end <= t[-1] + 0.01))
        start = end
    return out


def highest_peak(t, peak):
    """(peak force, its time) of the highest 0.5 s peak of the series."""
    k = max(range(len(peak)), key=lambda i: peak[i])
    return peak[k], t[k]


def pile_length(points, barrier, level):
    """Distance from the barrier back to where the 5 m running mean first falls under level."""
    xs = sorted(points)
    seen = False
    for k in range(len(xs) - 1, -1, -1):
        local = mean([h for x, h in xs if abs(x - xs[k][0]) <= 2.5])
        if local >= level:
            seen = True
        elif seen:
            return barrier - xs[k][0]
    return 0.0


def main():
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quietly, into head or less
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("run", help="run folder (series.csv, profile.csv)")
    p.add_argument("--window", type=float, default=250.0, help="s, for the mean and peak force (250)")
    p.add_argument("--from", dest="t_from", type=float, default=250.0, help="s, first time of the fit (250)")
    p.add_argument("--until", type=float, default=math.inf, help="s, last time of the fit (the run's end)")
    p.add_argument("--every", type=float, default=50.0, help="s, between the thickness samples (50)")
    p.add_argument("--around", type=float, default=25.0, help="s either side of a sample for F (25)")
    p.add_argument("--near", type=float, default=15.0, help="m before the barrier averaged for t (15)")
    p.add_argument("--pile-level", type=float, default=0.12, help="m, thickness the pile ends under (0.12)")
    p.add_argument("--rho-ice", type=float, default=900.0)
    p.add_argument("--rho-water", type=float, default=1010.0)
    p.add_argument("--g", type=float, default=9.81)
    p.add_argument("--width", type=float, default=8.75, help="m, the domain's width W")
    p.add_argument("--barrier", type=float, default=600.0, help="m, the barrier's x")
    a = p.parse_args()

    try:
        t, force, peak, floes = read_series(a.run)
        profile = read_profile(a.run)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"pile_law.py: {a.run}: {e}")

    print(f"{a.run}: {len(t)} rows to t = {t[-1]:.1f} s, {floes} floes at the end")
    for start, end, f, pk, whole in windows(t, force, peak, a.window):
        part = "" if whole else f" (only to {t[-1]:.1f} s)"
        print(f"  {start:6.0f}-{end:6.0f} s: mean {f / 1e3:7.2f} kN, peak {pk / 1e3:6.1f} kN{part}")
    top, t_top = highest_peak(t, peak)
    print(f"  highest peak {top / 1e3:.1f} kN at t = {t_top:.1f} s")

    c = 0.5 * a.rho_ice * (1.0 - a.rho_ice / a.rho_water) * a.g * a.width
    fit = []
    print(f"\n  {'t (s)':>7s} {'thickness (m)':>14s} {'F (kN)':>8s} {'K':>6s} {'pile (m)':>9s}")
    for ts in sorted(profile):
        # snapshot times land on the grid to within a step (round-off in t)
        on_grid = abs(ts - a.every * round(ts / a.every)) < 0.01
        if ts < a.t_from - 0.01 or ts > a.until + 0.01 or not on_grid:
            continue
        near = [h for x, h in profile[ts] if a.barrier - a.near <= x <= a.barrier]
        window = [x for tt, x in zip(t, force) if ts - a.around < tt <= ts + a.around]
        if not near or len(window) < 10:
            continue
        thick, f = mean(near), mean(window)
        length = pile_length(profile[ts], a.barrier, a.pile_level)
        print(f"  {ts:7.0f} {thick:14.3f} {f / 1e3:8.2f} {f / (c * thick * thick):6.2f} {length:9.0f}")
        if thick > 0.0 and f > 0.0:
            fit.append((math.log(thick), math.log(f)))
    if len(fit) < 2:
        sys.exit("pile_law.py: fewer than two samples to fit")
    mx = mean([x for x, _ in fit])
    my = mean([y for _, y in fit])
    b = sum((x - mx) * (y - my) for x, y in fit) / sum((x - mx) ** 2 for x, _ in fit)
    print(f"\n  F ~ t^{b:.2f} (least squares of log F on log t, {len(fit)} samples)")


if __name__ == "__main__":
    main()
