#!/usr/bin/env bash
# Carries the full-length Figure 3 sweep (runs/fig3, hours of running) from one working
# machine to the next through the repository, for machines that keep nothing but what is
# committed. The runs themselves stay in runs/ (ignored); what travels is, per height, what
# `sweep --resume` needs to continue it with the same bits, or, once the height is complete, the
# data its plot is made from.
#
# usage: scenes/paper/fig3_carry.sh save    [RUNS] [CARRY]
#        scenes/paper/fig3_carry.sh restore [RUNS] [CARRY]
#   defaults: RUNS = runs/fig3, CARRY = media/fig3-runs
#
# save:    (with the sweep's runs paused, kill -STOP, or stopped, so that each height's files
#          are from one checkpoint) for each RUNS/waves.height=H: run.json and series.csv, then the checkpoint
#          (checkpoint/state.bin, gzipped) while the run is not complete, or profile.csv
#          (gzipped; -n, so that an unchanged file saves to the same bytes) once it is. The
#          commit whose binary runs the sweep goes in CARRY/BINARY
#          (from RUNS/../bin/pancake-COMMIT). Commit CARRY afterwards.
# restore: the reverse, into RUNS, and builds the sweep's binary from the commit in
#          CARRY/BINARY (a git worktree in /tmp, the pancake target only) into
#          RUNS/../bin/pancake-COMMIT when it is missing. Then continue with
#          RUNS/../bin/pancake-COMMIT sweep scenes/paper/fig3-H3.5.toml \
#            --vary waves.height=3,3.5,4,4.5,5 -o RUNS -j 2 --threads 1 --resume
# The snapshots (VTK, CSV) do not travel: a restored run's earlier frames are gone, its force
# series and thickness profiles are whole.
set -euo pipefail

mode="${1:-}"
runs="${2:-runs/fig3}"
carry="${3:-media/fig3-runs}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"

# "status" of a run.json ("running", "completed", "failed: ...")
status_of() { sed -n 's/^ *"status": "\([^"]*\)".*/\1/p' "$1" | head -1; }
# a top-level number of a run.json ("sim_time", "wall_seconds", ...)
number_of() { sed -n "s/^  \"$2\": \([-0-9.eE+]*\),*$/\1/p" "$1" | head -1; }

case "$mode" in
  save)
    [[ -d "$runs" ]] || { echo "fig3_carry.sh: no sweep at $runs" >&2; exit 2; }
    bins=("$(dirname "$runs")"/bin/pancake-*)
    [[ -e "${bins[0]}" ]] || { echo "fig3_carry.sh: no $(dirname "$runs")/bin/pancake-COMMIT: which binary runs the sweep?" >&2; exit 2; }
    # the checkpoints continue with the same bits only on the binary that wrote them
    ((${#bins[@]} == 1)) || { echo "fig3_carry.sh: more than one binary in $(dirname "$runs")/bin (${bins[*]##*/}): keep only the one that runs the sweep" >&2; exit 2; }
    bin="${bins[0]}"
    mkdir -p "$carry"
    echo "${bin##*/pancake-}" > "$carry/BINARY"
    for d in "$runs"/waves.height=*; do
      [[ -f "$d/run.json" ]] || continue
      name="$(basename "$d")"
      out="$carry/$name"
      status="$(status_of "$d/run.json")"
      if [[ "$status" != completed && ! -f "$d/checkpoint/state.bin" ]]; then
        echo "skipped $name: no checkpoint yet (it starts over after a restore)"
        continue
      fi
      rm -rf "$out.new" && mkdir -p "$out.new"
      cp "$d/run.json" "$out.new/"
      [[ -f "$d/series.csv" ]] && cp "$d/series.csv" "$out.new/"
      if [[ "$status" == completed ]]; then
        [[ -f "$d/profile.csv" ]] && gzip -9 -n -c "$d/profile.csv" > "$out.new/profile.csv.gz"
      else
        gzip -9 -n -c "$d/checkpoint/state.bin" > "$out.new/state.bin.gz"
      fi
      rm -rf "$out" && mv "$out.new" "$out"
      echo "saved $name ($status, $(du -sh "$out" | cut -f1))"
    done
    # where each height stood, for whoever opens the folder
    {
      echo "# The full-length Figure 3 sweep, carried between machines"
      echo
      echo "Written by \`scenes/paper/fig3_carry.sh save\` on $(date -u '+%Y-%m-%d %H:%M UTC'); the sweep runs the"
      echo "binary of commit $(cat "$carry/BINARY"). Restore and continue with \`scenes/paper/fig3_carry.sh restore\`"
      echo "(see the script's header and the main README, *Figure 3 at full length*)."
      echo
      echo "| height | status | simulated | floes | wall time so far |"
      echo "| --- | --- | --- | --- | --- |"
      for c in "$carry"/waves.height=*; do
        j="$c/run.json"
        awk -v h="${c##*=}" -v st="$(status_of "$j")" -v t="$(number_of "$j" sim_time)" -v d="$(number_of "$j" duration)" \
            -v f="$(number_of "$j" floes)" -v w="$(number_of "$j" wall_seconds)" \
          'BEGIN { printf "| %s m | %s | %.1f of %.1f s | %s | %.2f h |\n", h, st, t, d, f, w / 3600 }'
      done
    } > "$carry/README.md"
    ;;
  restore)
    [[ -f "$carry/BINARY" ]] || { echo "fig3_carry.sh: nothing carried in $carry" >&2; exit 2; }
    commit="$(cat "$carry/BINARY")"
    bin="$(dirname "$runs")/bin/pancake-$commit"
    if [[ ! -x "$bin" ]]; then
      src="/tmp/pancake-sweep-$commit"
      [[ -d "$src" ]] || git worktree add --detach "$src" "$commit"
      cmake -S "$src" -B "$src/build" >/dev/null
      cmake --build "$src/build" -j"$(nproc)" --target pancake
      mkdir -p "$(dirname "$bin")"
      cp "$src/build/pancake" "$bin"
    fi
    for c in "$carry"/waves.height=*; do
      name="$(basename "$c")"
      d="$runs/$name"
      if [[ -e "$d/run.json" ]]; then echo "kept $d (already there)"; continue; fi
      mkdir -p "$d"
      cp "$c/run.json" "$d/"
      [[ -f "$c/series.csv" ]] && cp "$c/series.csv" "$d/"
      [[ -f "$c/profile.csv.gz" ]] && gunzip -c "$c/profile.csv.gz" > "$d/profile.csv"
      if [[ -f "$c/state.bin.gz" ]]; then
        mkdir -p "$d/checkpoint"
        gunzip -c "$c/state.bin.gz" > "$d/checkpoint/state.bin"
      fi
      echo "restored $d ($(status_of "$d/run.json"))"
    done
    echo "continue with: $bin sweep scenes/paper/fig3-H3.5.toml --vary waves.height=3,3.5,4,4.5,5 -o $runs -j 2 --threads 1 --resume"
    ;;
  *)
    sed -n '2,23p' "$0"
    exit 2
    ;;
esac
