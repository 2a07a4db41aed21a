#!/usr/bin/env bash
# fuzz/check_breaks.sh [SECONDS] [PATCH...] - "a check that cannot fail is a defect": for every
# patch in fuzz/breaks/ (index.tsv: patch, harness, the text its broken invariant prints), build
# the harness on a copy of the tree with the patch applied, fuzz it from its seed corpus for at
# most SECONDS (default 300), and require that the harness reports exactly that invariant. The
# patch is applied to the copy only (never to the work tree) and reverted after its run.
# Prints one line per patch and a closing "N passed, N failed" (passed: the break was caught).
set -uo pipefail
cd "$(dirname "$0")/.."
secs=${1:-300}; shift || true
want=("$@")
copy=${BREAK_TREE:-build/fuzz-breaks/tree}
mkdir -p "$copy" build/fuzz-breaks/logs
# a pristine copy of the committed tree plus the working changes of the files patches touch
# -m: the files get the time of extraction, so nothing built earlier in the copy (perhaps from a
# patched file) is taken as up to date
git archive HEAD | tar -x -m -C "$copy"
for f in $(git diff --name-only HEAD); do [[ -f $f ]] && cp "$f" "$copy/$f"; done
passed=0 failed=0
while IFS=$'\t' read -r name harness text extra; do
  [[ $name == \#* || -z $name ]] && continue
  if [[ ${#want[@]} -gt 0 && ! " ${want[*]} " == *" $name "* ]]; then continue; fi
  log="build/fuzz-breaks/logs/$name.log"
  if ! patch -s -d "$copy" -p1 < "fuzz/breaks/$name.patch"; then
    echo "break $name: patch does not apply"; failed=$((failed + 1)); continue
  fi
  # a harness built with extra flags (FUZZ_EXTRA=...) is rebuilt from scratch and again after
  [[ -n ${extra:-} ]] && rm -f "$copy/build/fuzz/obj/fuzz/harness/fuzz_$harness.o"
  if ! make -s -C "$copy" -j2 ${extra:-} "build/fuzz/bin/$harness" >"$log.build" 2>&1; then
    echo "break $name: build failed (see $log.build)"; failed=$((failed + 1))
  else
    work=$(mktemp -d)
    start=$(date +%s)
    "$copy/build/fuzz/bin/$harness" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$work/" "$work" "fuzz/corpus/$harness" >"$log" 2>&1
    took=$(( $(date +%s) - start ))
    execs=$(grep -oE '^#[0-9]+' "$log" | tail -n 1 | tr -d '#')
    line=$(grep -m1 'fuzz invariant broken' "$log")
    if [[ -n $line && $line == *"$text"* ]]; then
      echo "break $name: caught by $harness in ${took}s (~${execs:-?} execs): ${line#*: }"
      passed=$((passed + 1))
    else
      echo "break $name: NOT caught by $harness within ${took}s (${line:-no invariant report}; see $log)"
      failed=$((failed + 1))
    fi
    rm -rf "$work"
  fi
  patch -s -R -d "$copy" -p1 < "fuzz/breaks/$name.patch"
  [[ -n ${extra:-} ]] && rm -f "$copy/build/fuzz/obj/fuzz/harness/fuzz_$harness.o"
done < fuzz/breaks/index.tsv
echo "breaks: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
