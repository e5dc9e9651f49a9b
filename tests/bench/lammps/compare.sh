#!/usr/bin/env bash
# pancake against LAMMPS on the same work: a monolayer of about 4000 spheres (pancake's sphere
# limit, diameter = thickness = 0.167 m) with the same positions, velocities, stiffness,
# damping, tangential spring and friction, no gravity and no water; each code on one core for
# the same steps, alternating, several times. Prints particle-steps per second for both and
# their ratio (medians), and writes the per-run figures as CSV.
#
# usage: tests/bench/lammps/compare.sh [-b PANCAKE] [-n SPHERES] [-s STEPS] [-r RUNS] [-w WORKDIR] [-o CSV] [-c CPU]
#   defaults: -b build/pancake -n 4000 -s 2000 -r 5 -w /tmp/pancake-lammps -o WORKDIR/lammps.csv
#   -c: the CPU both codes run on (taskset), by default the lowest this shell may use; "none"
#       leaves the placement to the scheduler. One CPU for both matters on a virtual machine:
#       on the 2-core one this was measured on, either code ran 40% slower on CPU 1 than on
#       CPU 0, whichever build it was, so unpinned runs that land on different CPUs compare
#       the CPUs, not the codes.
#
# Two rates per code, both counting only the stepping loop:
#   wall: LAMMPS's "Loop time" (its setup, with the first neighbour build and the output of
#         step 0, is outside it); for pancake, run.json's wall_seconds less that of the same
#         run with 1 step, over the steps after the first (run.json's time includes the
#         output of t = 0, a snapshot and a series row, some 4 ms here, which LAMMPS's loop
#         time leaves out). On a shared machine this includes time spent waiting for a core.
#   cpu:  CPU seconds (user + sys, getrusage through cputime.py) of the process minus those of the same run
#         with 1 step (reading the scene, building, writing): the stepping loop's CPU time,
#         much less sensitive to other load on the machine.
# What differs (same physics, different bookkeeping): pancake integrates full 3-D rigid-body
# rotation with quaternions (Walton-Braun predictor-corrector), keeps the energy ledger
# (kinetic, elastic, dissipated normal and by friction) every step, checks the state's health
# every step, and predicts the velocity at the force time by half a kick; LAMMPS
# (gran/hooke/history + nve/sphere) updates only the angular velocity (spheres need no
# orientation) and keeps no ledger. Both keep a neighbour list with a skin, rebuilt only when
# a particle has moved half of it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
pancake="$root/build/pancake"
n=4000
steps=2000
runs=5
work=/tmp/pancake-lammps
csv=""
pin_cpu=""
while getopts "b:n:s:r:w:o:c:h" opt; do
  case "$opt" in
    b) pancake="$OPTARG" ;;
    n) n="$OPTARG" ;;
    s) steps="$OPTARG" ;;
    r) runs="$OPTARG" ;;
    w) work="$OPTARG" ;;
    o) csv="$OPTARG" ;;
    c) pin_cpu="$OPTARG" ;;
    *) sed -n '2,17p' "$0"; exit 2 ;;
  esac
done
[[ -x "$pancake" ]] || { echo "compare.sh: no pancake binary at $pancake (build it, or pass -b)" >&2; exit 2; }
pancake="$(cd "$(dirname "$pancake")" && pwd)/$(basename "$pancake")"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
[[ -n "$csv" ]] || csv="$work/lammps.csv"
mkdir -p "$(dirname "$csv")"
csv="$(cd "$(dirname "$csv")" && pwd)/$(basename "$csv")"

# both codes on one CPU
[[ -n "$pin_cpu" ]] || pin_cpu="$(python3 -c 'import os; print(min(os.sched_getaffinity(0)))')"
pin=()
if [[ "$pin_cpu" != none ]]; then
  command -v taskset >/dev/null 2>&1 || { echo "compare.sh: taskset (util-linux) is missing; pass -c none to run unpinned" >&2; exit 2; }
  taskset -c "$pin_cpu" true 2>/dev/null || { echo "compare.sh: cannot run on CPU $pin_cpu (-c): this shell may use $(python3 -c 'import os; print(sorted(os.sched_getaffinity(0)))')" >&2; exit 2; }
  pin=(taskset -c "$pin_cpu")
fi

# LAMMPS from Debian's packages when missing
if ! command -v lmp >/dev/null 2>&1; then
  echo "installing LAMMPS (apt-get install -y lammps)"
  apt-get install -y lammps >/dev/null || { apt-get update >/dev/null && apt-get install -y lammps >/dev/null; }
fi
lmp_version="$(lmp -h 2>/dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - \(.*\)$/\1/p' | head -1)"

# pancake's damping ratio and automatic time step for this sphere and contact law
cat > "$work/probe.toml" <<'EOF'
[run]
duration = 1.0
[domain]
length = 10.0
width = 2.0
[floes]
diameter = 0.167
thickness = 0.167
density = 900.0
[[floes.place]]
position = [1.0, 1.0, 0.0]
[contact]
stiffness = 167e3
restitution = 0.25
friction = 0.35
tangential_ratio = 0.6
EOF
check="$("$pancake" check "$work/probe.toml")"
zeta="$(awk '/damping ratio/ {print $3}' <<<"$check")"
dt="$(awk '/^time step/ {print $3}' <<<"$check")"
mass="$(awk '/^  mass/ {print $2}' <<<"$check")"
echo "both codes on CPU $pin_cpu (-c)"
echo "sphere: mass $mass kg (pancake check), damping ratio $zeta, time step $dt s (pancake's automatic: 1/50 contact period)"

python3 "$here/gen.py" "$work/case" --n "$n" --steps "$steps" --dt "$dt" --zeta "$zeta"
cd "$work/case"

export OMP_NUM_THREADS=1
# one run of each; prints "loop_wall_s cpu_s kinetic_end"
run_pancake() {  # $1: steps
  local duration
  duration="$(python3 -c "print(repr($1 * $dt))")"
  python3 "$here/cputime.py" cpu.txt "${pin[@]}" "$pancake" run spheres.toml -o out --force --threads 1 -q \
    --set run.duration="$duration" --set output.series_interval="$duration" >/dev/null
  local wall cpu ke
  wall="$(python3 -c "import json; print(json.load(open('out/run.json'))['wall_seconds'])")"
  cpu="$(cat cpu.txt)"
  ke="$(tail -1 out/series.csv | cut -d, -f4)"
  echo "$wall $cpu $ke"
}
run_lammps() {  # $1: steps
  python3 "$here/cputime.py" cpu.txt "${pin[@]}" lmp -in in.spheres -var steps "$1" -log none -nocite -screen lammps.out >/dev/null
  local wall cpu ke
  wall="$(awk '/^Loop time of/ {print $4}' lammps.out)"
  cpu="$(cat cpu.txt)"
  ke="$(awk '/^Step/ {getline; getline; print $4}' lammps.out)"
  echo "$wall $cpu $ke"
}

# the fixed cost of a run (read, build, write), to take from the CPU time; pancake's first
# output and first step, to take from its wall time
read -r p_setup_wall p_setup _ < <(run_pancake 1)
read -r _ l_setup _ < <(run_lammps 1)

echo "run,code,particles,steps,loop_wall_s,cpu_s,setup_cpu_s,wall_particle_steps_per_s,cpu_particle_steps_per_s,kinetic_end_J" > "$csv"
for ((i = 1; i <= runs; i++)); do
  for code in pancake lammps; do
    if [[ $code == pancake ]]; then read -r wall cpu ke < <(run_pancake "$steps"); setup=$p_setup; setup_wall=$p_setup_wall
    else read -r wall cpu ke < <(run_lammps "$steps"); setup=$l_setup; setup_wall=0; fi
    python3 - "$i" "$code" "$n" "$steps" "$wall" "$cpu" "$setup" "$ke" "$setup_wall" >> "$csv" <<'EOF'
import sys
i, code, n, steps, wall, cpu, setup, ke, setup_wall = sys.argv[1:]
n, steps, wall, cpu, setup, setup_wall = int(n), int(steps), float(wall), float(cpu), float(setup), float(setup_wall)
work = n * steps
loop_cpu = max(cpu - setup, 1e-9)
# pancake: the steps after the first, timed from the end of the 1-step run's share
loop_wall, wall_work = (max(wall - setup_wall, 1e-9), n * (steps - 1)) if setup_wall > 0 else (wall, work)
print(f"{i},{code},{n},{steps},{loop_wall:.6g},{cpu:.6g},{setup:.6g},{wall_work / loop_wall:.6g},{work / loop_cpu:.6g},{ke}")
EOF
    tail -1 "$csv"
  done
done

python3 - "$csv" "$lmp_version" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
med = {}
for code in ("pancake", "lammps"):
    r = [x for x in rows if x["code"] == code]
    med[code] = (statistics.median(float(x["wall_particle_steps_per_s"]) for x in r),
                 statistics.median(float(x["cpu_particle_steps_per_s"]) for x in r),
                 r[-1]["kinetic_end_J"])
print()
print(f"LAMMPS {sys.argv[2]}; {rows[0]['particles']} spheres, {rows[0]['steps']} steps, "
      f"median of {len(rows) // 2} alternating runs, one core each")
print(f"{'':10s} {'particle-steps/s (wall)':>24s} {'particle-steps/s (cpu)':>24s} {'kinetic at end (J)':>20s}")
for code in ("pancake", "lammps"):
    w, c, ke = med[code]
    print(f"{code:10s} {w:24.4g} {c:24.4g} {float(ke):20.6g}")
print(f"{'ratio':10s} {med['pancake'][0] / med['lammps'][0]:24.3f} {med['pancake'][1] / med['lammps'][1]:24.3f}"
      "   (pancake / LAMMPS; > 1: pancake faster)")
EOF
echo "per-run figures: $csv"
