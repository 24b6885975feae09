#!/usr/bin/env bash
# Mutation testing: apply each small plausible bug in mutations.txt to a scratch copy of
# the repository, rebuild incrementally, run ctest, and report which mutations the suite
# catches. Not run by CI (one rebuild per mutation).
#
#   Testing/mutations/run_mutations.sh [--quick] [--only NAME]... [--jobs N] [--test-jobs N]
#        [--scratch DIR] [--list FILE] [--core "TestA TestB"] [--timeout S] [--results FILE]
#
#   --quick      run only each mutation's expected catchers plus the core set (and build
#                only what they need); default: build everything, run every ctest test
#   --only NAME  run only this mutation (repeatable; NAME as in the list's first column)
#   --jobs N     parallel build jobs (default 2)
#   --test-jobs N  ctest -j N (default 1: one test at a time; tests that share Xvfb or MPI
#                keep their RESOURCE_LOCK either way)
#   --scratch    scratch folder (default ${TMPDIR:-/tmp}/metropolis-mutations). It is
#                reused: the working tree (git ls-files, plus untracked files that git does
#                not ignore) is synced into DIR/src, copying only files whose content
#                changed, so a second run rebuilds incrementally
#   --results    also write the markdown table to FILE (with date, commit, mode)
#
# Before the mutations, the unmutated scratch copy is built and its selected tests run (the
# baseline): a test failing there is listed and never counted as catching a mutation.
# Verdicts: caught (a selected test that passed at baseline fails), MISSED, NOT APPLIED
# (the text was not found: the list is stale), BUILD FAILED (the mutation does not
# compile: fix the list). The exit status is 1 if any mutation is not "caught".
set -euo pipefail
set -f # no globbing: catchers are regular expressions

here="${RUN_MUTATIONS_HERE:-$(cd "$(dirname "$0")" && pwd)}"
# Run from a copy of this script, so that editing the file during a long run is safe.
if [ -z "${RUN_MUTATIONS_COPY:-}" ]; then
  copy="$(mktemp "${TMPDIR:-/tmp}/run_mutations.XXXXXX")"
  cp "$0" "$copy"
  RUN_MUTATIONS_COPY="$copy" RUN_MUTATIONS_HERE="$here" exec bash "$copy" "$@"
fi
repo="$(git -C "$here" rev-parse --show-toplevel)"
trap 'rm -f "$RUN_MUTATIONS_COPY"' EXIT
list="$here/mutations.txt"
scratch="${TMPDIR:-/tmp}/metropolis-mutations"
quick=0
jobs=2
test_jobs=1
timeout=900
results=""
core="TestCore TestAccumulatorCore"
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --only) only+=("$2"); shift ;;
    --jobs) jobs="$2"; shift ;;
    --test-jobs) test_jobs="$2"; shift ;;
    --scratch) scratch="$2"; shift ;;
    --list) list="$2"; shift ;;
    --core) core="$2"; shift ;;
    --timeout) timeout="$2"; shift ;;
    --results) results="$2"; shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "run_mutations: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

src="$scratch/src"
build="$src/build"
logs="$scratch/logs"
mkdir -p "$src" "$logs"

# --- the list ----------------------------------------------------------------------------
# Fields: name | file | change | catchers (split on " | ": two from the left, one from the
# right). Written as NAME<TAB>FILE<TAB>CHANGE-as-JSON<TAB>CATCHERS for the loop below.
parsed="$scratch/mutations.tsv"
python3 - "$list" > "$parsed" <<'PY'
import json, sys
for n, line in enumerate(open(sys.argv[1]), 1):
    s = line.rstrip("\n")
    if not s.strip() or s.lstrip().startswith("#"):
        continue
    left = s.split(" | ", 2)
    if len(left) < 3 or " | " not in left[2]:
        sys.exit(f"mutations.txt:{n}: expected 'name | file | change | catchers'")
    change, catchers = left[2].rsplit(" | ", 1)
    print("\t".join([left[0].strip(), left[1].strip(), json.dumps(change.strip()),
                     " ".join(catchers.split())]))
PY
if [ ${#only[@]} -gt 0 ]; then
  for o in "${only[@]}"; do
    cut -f1 "$parsed" | grep -qxF -- "$o" || { echo "run_mutations: no mutation named $o" >&2; exit 2; }
  done
fi

selected() { # is mutation $1 selected by --only?
  [ ${#only[@]} -eq 0 ] && return 0
  local o; for o in "${only[@]}"; do [ "$o" = "$1" ] && return 0; done; return 1
}

# --- scratch copy, configure once --------------------------------------------------------
commit="$(git -C "$repo" rev-parse --short HEAD)"
dirty="$(git -C "$repo" status --porcelain --untracked-files=normal | { grep -v '^?? Testing/mutations/' || true; } | wc -l)"
echo "run_mutations: syncing $repo (commit $commit) into $src"
(cd "$repo" && git ls-files --cached --others --exclude-standard -z) |
  while IFS= read -r -d '' f; do
    [ -f "$repo/$f" ] || continue # deleted in the working tree
    if ! cmp -s "$repo/$f" "$src/$f"; then
      mkdir -p "$src/$(dirname "$f")"
      cp "$repo/$f" "$src/$f"
    fi
  done
if [ ! -f "$build/CMakeCache.txt" ]; then
  echo "run_mutations: configuring $build"
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DMETROPOLIS_BUILD_BENCHMARKS=ON > "$logs/configure.log" 2>&1 ||
    { tail -30 "$logs/configure.log"; echo "run_mutations: configure failed" >&2; exit 2; }
else
  cmake "$build" -DMETROPOLIS_BUILD_BENCHMARKS=ON > "$logs/configure.log" 2>&1 ||
    { tail -30 "$logs/configure.log"; echo "run_mutations: configure failed" >&2; exit 2; }
fi
alltests="$(cd "$build" && ctest -N | sed -n 's/^ *Test *#[0-9]*: //p')"
targets="$(cmake --build "$build" --target help | sed -n 's/^\.\.\. \([A-Za-z0-9_]*\)$/\1/p')"

# The ctest names a mutation runs: its catchers (anchored regexes) plus the core set in
# --quick mode; every test otherwise. Prints one name a line.
tests_for() {
  if [ $quick -eq 0 ]; then printf '%s\n' "$alltests"; return; fi
  local re="" p
  for p in $1 $core; do re="$re${re:+|}$p"; done
  printf '%s\n' "$alltests" | grep -E "^($re)\$" || true
}
# The build targets those tests need (all, unless --quick): C++ tests are targets of their
# own name, DataObjectTypes.* run TestDataObjectTypes, the rest (Python, MPI, GUI, docs)
# need the plugin.
targets_for() {
  if [ $quick -eq 0 ]; then echo all; return; fi
  local t out="MetropolisSampling"
  while IFS= read -r t; do
    [ -z "$t" ] && continue
    case "$t" in DataObjectTypes.*) t=TestDataObjectTypes ;; Benchmark*) t=all ;; esac
    if [ "$t" = all ] || printf '%s\n' "$targets" | grep -qxF "$t"; then out="$out $t"; fi
  done
  echo "$out" | tr ' ' '\n' | sort -u | tr '\n' ' '
}
build_targets() { # $1: targets, $2: log
  local t args=()
  for t in $1; do args+=(--target "$t"); done
  nice cmake --build "$build" -j "$jobs" "${args[@]}" < /dev/null > "$2" 2>&1
}
# Runs the named tests; prints the failing ones (one a line) to stdout. A test that could not
# run (missing executable) is printed as NAME(not-run).
run_tests() { # $1: newline-separated names, $2: log
  local re
  re="$(printf '%s\n' "$1" | sed '/^$/d; s/[][\.*^$+?(){}|]/\\&/g' | paste -sd'|')"
  [ -z "$re" ] && return 0
  (cd "$build" && ctest -j "$test_jobs" -R "^($re)\$" --timeout "$timeout" --output-on-failure) < /dev/null > "$2" 2>&1 || true
  sed -n '/The following tests FAILED:/,$p' "$2" |
    sed -n 's/^[[:space:]]*[0-9]* - \(.*\) (\(.*\))[[:space:]]*$/\1 \2/p' |
    while read -r name why; do
      case "$why" in "Not Run"*) echo "$name(not-run)" ;; *) echo "$name" ;; esac
    done
}

# --- baseline ----------------------------------------------------------------------------
base_tests=""
base_targets=""
while IFS=$'\t' read -r -u 3 name file change catchers; do
  selected "$name" || continue
  base_tests="$(printf '%s\n%s\n' "$base_tests" "$(tests_for "$catchers")" | sed '/^$/d' | sort -u)"
done 3< "$parsed"
base_targets="$(printf '%s\n' "$base_tests" | targets_for)"
echo "run_mutations: baseline build ($base_targets)"
build_targets "$base_targets" "$logs/baseline-build.log" ||
  { tail -30 "$logs/baseline-build.log"; echo "run_mutations: the unmutated copy does not build" >&2; exit 2; }
echo "run_mutations: baseline tests ($(printf '%s\n' "$base_tests" | wc -l))"
base_fail="$(run_tests "$base_tests" "$logs/baseline-ctest.log")"
if [ -n "$base_fail" ]; then
  echo "run_mutations: failing without any mutation (never counted): $(echo $base_fail)"
fi

# --- mutations ---------------------------------------------------------------------------
apply_change() { # $1 file, $2 change (JSON string); exits 3 when the text is not found
  python3 - "$1" "$2" <<'PY'
import ast, json, subprocess, sys
path, change = sys.argv[1], json.loads(sys.argv[2])
text = open(path).read()
if change.startswith("sed:"):
    new = subprocess.run(["sed", "-E", change[4:]], input=text, capture_output=True,
                         text=True, check=True).stdout
else:
    t = ast.literal_eval(change)
    old, rep, count = t[0], t[1], (t[2] if len(t) > 2 else 1)
    found = text.count(old)
    if found != count:
        print(f"text found {found} times, expected {count}: {old!r}", file=sys.stderr)
        sys.exit(3)
    new = text.replace(old, rep)
if new == text:
    print("the change leaves the file unchanged", file=sys.stderr)
    sys.exit(3)
open(path, "w").write(new)
PY
}

mode=$([ $quick -eq 1 ] && echo quick || echo full)
# The table so far (rewritten after each mutation, so that an interrupted run keeps its rows).
write_table() {
  {
    echo "Mutation run: $(date -u '+%Y-%m-%d %H:%M UTC'), commit $commit$([ "$dirty" -gt 0 ] && echo " plus $dirty uncommitted/untracked paths"), mode: $mode"
    echo
    if [ -n "$base_fail" ]; then echo "Failing without any mutation (not counted): $(echo $base_fail)"; echo; fi
    echo "| mutation | file | caught by | verdict |"
    echo "|---|---|---|---|"
    if [ ${#rows[@]} -gt 0 ]; then printf '%s\n' "${rows[@]}"; fi
  } > "$scratch/table.md"
  if [ -n "$results" ]; then cp "$scratch/table.md" "$results"; fi
}
rows=()
status=0
while IFS=$'\t' read -r -u 3 name file change catchers; do
  selected "$name" || continue
  echo "run_mutations: $name ($file)"
  safe="$(echo "$name" | tr -c 'A-Za-z0-9._\n-' '_')"
  target="$src/$file"
  if [ ! -f "$target" ]; then
    rows+=("| $name | $file | - | NOT APPLIED (no such file) |"); status=1; write_table; continue
  fi
  cp "$target" "$scratch/original"
  if ! apply_change "$target" "$change" 2> "$logs/$safe-apply.log"; then
    echo "  NOT APPLIED: $(cat "$logs/$safe-apply.log")"
    rows+=("| $name | $file | - | **NOT APPLIED** (text not found) |"); status=1; write_table; continue
  fi
  tests="$(tests_for "$catchers")"
  verdict=""
  caught=""
  if ! build_targets "$(printf '%s\n' "$tests" | targets_for)" "$logs/$safe-build.log"; then
    verdict="**BUILD FAILED** (see $logs/$safe-build.log)"; status=1
  else
    fails="$(run_tests "$tests" "$logs/$safe-ctest.log")"
    notrun=""
    for f in $fails; do
      case "$f" in
        *"(not-run)") notrun="$notrun ${f%(not-run)}" ;;
        *) printf '%s\n' "$base_fail" | grep -qxF "$f" || caught="$caught${caught:+, }$f" ;;
      esac
    done
    if [ -n "$caught" ]; then verdict="caught"
    else verdict="**MISSED**"; status=1; fi
    [ -n "$notrun" ] && verdict="$verdict (not run:$notrun)"
  fi
  # Revert (a fresh mtime: the next build recompiles what the mutation touched).
  cp "$scratch/original" "$target"
  echo "  $verdict${caught:+ by $caught}"
  rows+=("| $name | $file | ${caught:--} | $verdict |")
  write_table
done 3< "$parsed"

write_table
echo
cat "$scratch/table.md"
exit $status
