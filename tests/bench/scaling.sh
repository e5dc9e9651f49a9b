#!/usr/bin/env bash
# Throughput and peak memory against floe count: the paper's floe with every effect on
# (scenes/paper/short-H3.5.toml: gravity, contact, water with the buoyancy table, waves, drag,
# added mass, barrier, inflow) in domains 8.75 m wide and long enough for about 10^3, 10^4,
# 10^5 and 10^6 floes at 50%, a few steps each.
#
# usage: tests/bench/scaling.sh [-b PANCAKE] [-t THREADS] [-w WORKDIR] [-o CSV] [-m MAX_FLOES]
#   defaults: -b build/pancake -t 2 -w /tmp/pancake-scaling -o WORKDIR/scaling.csv -m 1000000
#
# Each size runs twice, for S and 2S steps. Columns:
#   floe_steps_per_s   from OUT/run.json floe_steps_per_second of the 2S run (its wall_seconds
#                      cover the stepping loop and the first snapshot, which it writes in full)
#   marginal_rate      floe-steps/s of the extra S steps alone: (2S - S) steps x floes over the
#                      difference of the two wall_seconds (no first snapshot, no warm-up)
#   peak_rss_kib       "Maximum resident set size" of /usr/bin/time -v for the 2S run
#   bytes_per_floe     peak RSS / floes (everything: binary, libraries, the scene, output)
#   setup_s            elapsed - wall_seconds of the 2S run: reading the scene, the random layer,
#                      the buoyancy table, the final snapshot and run.json
# The shared 2-core machine makes single figures noisy; the marginal rate is the steadier one.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
pancake="$root/build/pancake"
threads=2
work=/tmp/pancake-scaling
csv=""
max_floes=1000000
while getopts "b:t:w:o:m:h" opt; do
  case "$opt" in
    b) pancake="$OPTARG" ;;
    t) threads="$OPTARG" ;;
    w) work="$OPTARG" ;;
    o) csv="$OPTARG" ;;
    m) max_floes="$OPTARG" ;;
    *) sed -n '2,22p' "$0"; exit 2 ;;
  esac
done
[[ -x "$pancake" ]] || { echo "scaling.sh: no pancake binary at $pancake (build it, or pass -b)" >&2; exit 2; }
[[ -x /usr/bin/time ]] || apt-get install -y time >/dev/null
mkdir -p "$work"
[[ -n "$csv" ]] || csv="$work/scaling.csv"
mkdir -p "$(dirname "$csv")"
csv="$(cd "$(dirname "$csv")" && pwd)/$(basename "$csv")"
scene="$root/scenes/paper/short-H3.5.toml"

# dt of the paper scene (automatic, 1/50 of the contact period)
dt="$("$pancake" check "$scene" | awk '/^time step/ {print $3}')"

echo "floes_target,floes,domain_length_m,steps,threads,floe_steps_per_s,marginal_rate,peak_rss_kib,bytes_per_floe,setup_s,wall_s" > "$csv"
# floes: steps S per size (the long run has 2S): 4 x 10^6 floe-steps or more for S, so that the
# extra S steps take seconds and the marginal rate is not the difference of two noisy
# sub-second wall times
for spec in 1000:4000 10000:400 100000:40 1000000:8; do
  target="${spec%%:*}"
  s="${spec##*:}"
  ((target <= max_floes)) || continue
  # 50% of a domain 8.75 m wide: N pi (d/2)^2 = 0.5 L 8.75
  length="$(python3 -c "import math; print(round($target * math.pi * 0.25 / (0.5 * 8.75), 3))")"
  walls=()
  for steps in "$s" "$((2 * s))"; do
    duration="$(python3 -c "print(repr(($steps + 0.25) * $dt))")"
    out="$work/n$target-s$steps"
    /usr/bin/time -v -o "$work/time.txt" "$pancake" run "$scene" -o "$out" --force -q --threads "$threads" \
      --set run.duration="$duration" --set domain.length="$length" --set barrier.position="$length" \
      --set output.snapshot_interval=0 --set output.checkpoint_interval=0 --set output.series_interval=1000 \
      >/dev/null
    walls+=("$(python3 -c "import json; print(json.load(open('$out/run.json'))['wall_seconds'])")")
  done
  python3 - "$target" "$length" "$s" "$threads" "$out/run.json" "$work/time.txt" "${walls[0]}" "${walls[1]}" >> "$csv" <<'EOF'
import json, re, sys
target, length, s, threads, run_json, time_txt, wall1, wall2 = sys.argv[1:]
j = json.load(open(run_json))
t = open(time_txt).read()
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", t)
elapsed = int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
floes = j["floes"]
s = int(s)
wall1, wall2 = float(wall1), float(wall2)
marginal = (j["floe_steps"] / j["steps"]) * s / (wall2 - wall1) if wall2 > wall1 else float("nan")
print(f"{target},{floes},{length},{j['steps']},{threads},{j['floe_steps_per_second']:.4g},{marginal:.4g},"
      f"{rss},{rss * 1024 / floes:.0f},{elapsed - j['wall_seconds']:.3g},{j['wall_seconds']:.4g}")
EOF
  tail -1 "$csv"
done

python3 - "$csv" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print()
print(f"{'floes':>9s} {'steps':>5s} {'floe-steps/s':>13s} {'marginal':>10s} {'peak RSS':>10s} {'B/floe':>7s} {'setup':>7s}")
for r in rows:
    print(f"{int(r['floes']):9d} {int(r['steps']):5d} {float(r['floe_steps_per_s']):13.3g} {float(r['marginal_rate']):10.3g} "
          f"{int(r['peak_rss_kib']) / 1024:8.1f} MiB {float(r['bytes_per_floe']):7.0f} {float(r['setup_s']):6.2f}s")
if len(rows) >= 2:
    a, b = rows[-2], rows[-1]
    slope = (int(b["peak_rss_kib"]) - int(a["peak_rss_kib"])) * 1024 / (int(b["floes"]) - int(a["floes"]))
    print(f"memory per extra floe between the two largest: {slope:.0f} B")
EOF
echo "per-size figures: $csv"
