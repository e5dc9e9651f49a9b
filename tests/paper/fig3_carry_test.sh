#!/usr/bin/env bash
# scenes/paper/fig3_carry.sh: a sweep saved in the middle, restored elsewhere and resumed ends
# with the same bytes as the sweep that ran through; a completed height travels as its data.
# usage: fig3_carry_test.sh PANCAKE FIG3_CARRY_SH SCENE
set -euo pipefail
pancake="$1" carry_sh="$2" scene="$3"
t="$(mktemp -d /tmp/pancake-carry-test.XXXXXX)"
trap 'rm -rf "$t"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 0.5 s of the shortened paper scene at two wave heights, a checkpoint at 0.3 s
sets=(--set run.duration=0.5 --set output.checkpoint_interval=0.3 --set output.snapshot_interval=0.25)
sweep() { "$1" sweep "$scene" --vary waves.height=3,4 -o "$2" -j 2 --threads 1 "${sets[@]}" "${@:3}" >/dev/null 2>&1; }

# the reference: straight through
sweep "$pancake" "$t/ref/fig3"
for h in 3 4; do grep -q '"status": "completed"' "$t/ref/fig3/waves.height=$h/run.json" || fail "reference H=$h did not complete"; done

# the same sweep, with H = 4 "interrupted" after its checkpoint at 0.3 s (run.json says
# running, as a stopped run's does; its checkpoint is the one at 0.3 s)
mkdir -p "$t/a/bin" && cp "$pancake" "$t/a/bin/pancake-test"
sweep "$t/a/bin/pancake-test" "$t/a/fig3"
sed -i 's/"status": "completed"/"status": "running"/' "$t/a/fig3/waves.height=4/run.json"
"$carry_sh" save "$t/a/fig3" "$t/carry" >/dev/null
[[ "$(cat "$t/carry/BINARY")" == test ]] || fail "BINARY should name the sweep's binary: $(cat "$t/carry/BINARY")"
[[ -f "$t/carry/waves.height=3/profile.csv.gz" && ! -e "$t/carry/waves.height=3/state.bin.gz" ]] \
  || fail "a completed height should carry its profile and no checkpoint"
[[ -f "$t/carry/waves.height=4/state.bin.gz" ]] || fail "a running height should carry its checkpoint"
grep -q "^| 3 m | completed | 0.5 of 0.5 s |" "$t/carry/README.md" && grep -q "^| 4 m | running | 0.5 of 0.5 s |" "$t/carry/README.md" \
  || fail "the carried README should say where each height stands: $(cat "$t/carry/README.md")"

# restored on "another machine" (the binary already built there), then resumed
mkdir -p "$t/b/bin" && cp "$pancake" "$t/b/bin/pancake-test"
"$carry_sh" restore "$t/b/fig3" "$t/carry" >/dev/null
out="$("$t/b/bin/pancake-test" sweep "$scene" --vary waves.height=3,4 -o "$t/b/fig3" -j 2 --threads 1 "${sets[@]}" --resume 2>&1)" \
  || fail "the resumed sweep failed: $out"
grep -q "waves.height=3 already completed" <<<"$out" || fail "H=3 should be kept as completed: $out"
grep -q "resuming waves.height=4" <<<"$out" || fail "H=4 should resume: $out"
for h in 3 4; do
  cmp -s "$t/ref/fig3/waves.height=$h/series.csv" "$t/b/fig3/waves.height=$h/series.csv" \
    || fail "H=$h: the carried series differs from the one run straight through"
done
cmp -s "$t/ref/fig3/waves.height=3/profile.csv" "$t/b/fig3/waves.height=3/profile.csv" \
  || fail "H=3: the carried profile differs"
grep -q '"status": "completed"' "$t/b/fig3/waves.height=4/run.json" || fail "H=4 did not complete after the restore"

# two binaries beside the sweep: which one wrote the checkpoints is unclear, so save refuses
cp "$pancake" "$t/a/bin/pancake-other"
if "$carry_sh" save "$t/a/fig3" "$t/carry2" 2>"$t/err"; then fail "save with two binaries should fail"; fi
grep -q "more than one binary" "$t/err" || fail "unclear error: $(cat "$t/err")"

# nothing to restore from is an error that says so
if "$carry_sh" restore "$t/c/fig3" "$t/nothing" 2>"$t/err"; then fail "restore from an empty carry should fail"; fi
grep -q "nothing carried" "$t/err" || fail "unclear error: $(cat "$t/err")"
echo "fig3_carry: save, restore and resume give the same bytes"
