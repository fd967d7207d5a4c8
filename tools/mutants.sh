#!/usr/bin/env bash
# Mutation testing of one Python module/folder or one Rust file/folder at a
# time (docs/testing.md). Not part of CI: a folder takes minutes to hours.
#
#   tools/mutants.sh python python/casing/design            [TEST_FILE ...]
#   tools/mutants.sh rust   rust/core/oscillator/forward.rs [CARGO_MUTANTS_ARG ...]
#   SHARD=3/80 tools/mutants.sh rust rust/core/numerics,rust/core/capability
#                      # one mutant in 80 of the files (round robin), a sample
#   tools/mutants.sh score  python/casing/design   # the score of a (stopped) run
#   tools/mutants.sh rerun  python/casing/design   [TEST_FILE ...]  # survivors again, with today's tests
#   SAMPLE=40 tools/mutants.sh sample python/casing/design [TEST_FILE ...]
#                      # 40 mutants drawn at random (seed 0) of all, the score over them
#   SAMPLE=8 tools/mutants.sh sample python/casing/cli,python/casing/report
#                      # several Python targets in one run (commas): one copy, one
#                      # generation and one test-statistics run for all, 8 drawn of each
#                      # (scratch folder group_<hash of the list>)
#   ONLY=python/casing/cli KEEP_STATS=1 SAMPLE=8 tools/mutants.sh sample python/casing/cli,python/casing/report
#                      # of that draw, the mutants of cli/ alone, one target after another;
#                      # KEEP_STATS: the statistics of the last run kept (no test file added)
#
# Python: mutmut (pip install mutmut) in a scratch copy of the package,
# python/ copied as src/ (with the prebuilt native module, which is used, not
# rebuilt), running only the test files that exercise the target (the table
# below, or the TEST_FILEs given). Rust: cargo-mutants (cargo install
# cargo-mutants) on the pure core, with its own `cargo test --lib` (no Python),
# in a scratch copy of the crate with a cheap build profile (run_rust).
#
# Both run at nice 19 with one job by default (the machine is shared):
# JOBS=2 for two. The scratch folder is $MUTANTS_DIR/<target> (default
# /tmp/casing-mutants), kept for `mutmut results` / `mutmut show NAME` there,
# or mutants.out/ for cargo-mutants. The last line printed is the score.
set -euo pipefail

usage() {
    sed -n '2,31p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
}
[ $# -ge 2 ] || usage
lang=$1
target=${2%/}
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
jobs=${JOBS:-1}
scratch_root=${MUTANTS_DIR:-/tmp/casing-mutants}
name=$(echo "$target" | tr '/.' '__')
# several targets: a name of their list's hash (the list itself is too long)
case $target in *,*) name=group_$(printf %s "$target" | md5sum | cut -c1-10) ;; esac
# Python targets may be several, separated by commas (one run for all).
IFS=, read -r -a targets <<<"$target"
for t in "${targets[@]}"; do
    [ -e "$root/${t%/}" ] || { echo "mutants.sh: no such file or folder: $t" >&2; exit 2; }
done

# The test files that exercise each Python target (fast ones: each mutant
# reruns those of them that reach the mutated function).
python_tests() {
    case $1 in
        python/casing/design/optimize.py)
            echo tests/oscillator/test_design_studies.py tests/oscillator/test_optimizer_checks.py \
                tests/capability/test_capability_optimizer.py ;;
        python/casing/design/sweep.py)
            echo tests/oscillator/test_design_studies.py tests/oscillator/test_design_sweep_checks.py ;;
        python/casing/design/family.py)
            echo tests/oscillator/test_design_studies.py tests/oscillator/test_family_geometry.py ;;
        python/casing/design/machine.py | python/casing/design/machine_sweep.py)
            echo tests/mechanism/test_mechanism_design.py tests/hardening/test_mutants_pass4.py \
                tests/hardening/test_mutants_pass5.py ;;
        python/casing/design*)
            echo tests/oscillator/test_design_studies.py ;;
        python/casing/mechanism/forward.py)
            echo tests/mechanism/test_mechanism_forward.py tests/hardening/test_mutants_pass5.py ;;
        python/casing/mechanism/guide.py)
            echo tests/mechanism/test_mechanism_best_guide.py tests/mechanism/test_mechanism_guide_native.py \
                tests/mechanism/test_mechanism_best_l5.py tests/hardening/test_mutants_pass5.py ;;
        python/casing/mechanism/summary.py)
            echo tests/mechanism/test_mechanism_summary.py tests/capability/test_capability_reductions.py \
                tests/oscillator/test_grid.py tests/face/test_repr_results.py \
                tests/hardening/test_mutants_pass5.py ;;
        python/casing/capability_mechanism.py)
            echo tests/mechanism/test_mechanism_capability.py tests/capability/test_grid_capability_fields.py \
                tests/capability/test_capability_reductions.py tests/hardening/test_mutants_pass4.py ;;
        python/casing/capability.py)
            echo tests/capability/test_force_capability.py tests/capability/test_stiffness.py \
                tests/capability/test_limits.py tests/capability/test_actuator_data.py \
                tests/capability/test_capability_reductions.py tests/capability/test_capability_sweep.py \
                tests/hardening/test_mutants_pass4.py ;;
        python/casing/dask/mechanism.py)
            echo tests/dask/test_dask_mechanism.py tests/dask/test_dask_mechanism_defaults.py ;;
        python/casing/forward.py)
            echo tests/oscillator/test_forward.py ;;
        python/casing/redundancy.py)
            echo tests/oscillator/test_redundancy.py tests/oscillator/test_best_l5_checks.py ;;
        python/casing/_arrays.py)
            echo tests/oscillator/test_input_helpers.py tests/oscillator/test_inputs.py \
                tests/hardening/test_error_types.py ;;
        python/casing/_out.py)
            echo tests/oscillator/test_out.py tests/oscillator/test_out_batch.py \
                tests/mechanism/test_mechanism_out.py ;;
        python/casing/grid.py)
            echo tests/oscillator/test_grid.py tests/oscillator/test_out.py \
                tests/oscillator/test_design_studies.py tests/oscillator/test_grid_xarray_units.py \
                tests/hardening/test_mutants_pass4.py tests/capability/test_grid_capability_fields.py \
                tests/face/test_repr.py tests/oscillator/test_redundancy.py \
                tests/hardening/test_mutants_pass5.py ;;
        python/casing/dask*)
            echo tests/dask/test_dask_grid.py tests/dask/test_dask_inputs.py tests/dask/test_dask_summary.py \
                tests/dask/test_dask_ranges.py tests/dask/test_dask_mechanism.py tests/dask/test_dask_study_local.py \
                tests/dask/test_dask_mechanism_defaults.py tests/dask/test_dask_capability.py \
                tests/dask/test_dask_graph_keys.py tests/hardening/test_mutants_pass5.py ;;
        python/casing/parallel_drive*)
            echo tests/parallel_drive/test_parallel_drive.py tests/parallel_drive/test_motion.py \
                tests/parallel_drive/test_design.py tests/parallel_drive/test_six_axis.py \
                tests/hardening/test_mutants_pass5.py ;;
        python/casing/cli*)
            echo tests/face/test_cli_face.py tests/oscillator/test_cli_design.py \
                tests/parallel_drive/test_parallel_drive_cli.py tests/hardening/test_cli_limits.py \
                tests/oscillator/test_report.py tests/mechanism/test_mechanism_cli.py \
                tests/hardening/test_dynamics_estimate.py tests/hardening/test_mutants_pass4.py \
                tests/hardening/test_mutants_pass5.py ;;
        python/casing/report*)
            echo tests/oscillator/test_report.py tests/oscillator/test_report_parts.py \
                tests/oscillator/test_report_l5.py tests/face/test_netcdf.py \
                tests/mechanism/test_mechanism_cli.py tests/oscillator/test_report_sources.py \
                tests/mechanism/test_mechanism_report.py tests/capability/test_report_capability.py \
                tests/hardening/test_mutants_pass5.py ;;
        *)
            echo "mutants.sh: no test files known for $1: give them after the target" >&2
            exit 2 ;;
    esac
}

# The test files of every target (of a comma-separated list), each once.
all_tests() {
    local t
    for t in "${targets[@]}"; do python_tests "${t%/}" | tr ' ' '\n'; done | awk 'NF && !seen[$0]++' | tr '\n' ' '
}

# mutmut's configuration (setup.cfg) in the scratch folder $1, running the
# test files $2.
write_config() {
    local dir=$1 tests=$2 t only
    {
        echo "[mutmut]"
        echo "source_paths = src/casing"
        echo "only_mutate ="
        for t in "${targets[@]}"; do
            t=${t%/}
            only=${t#python/}
            [ -d "$root/$t" ] && only="$only/*"
            echo "    src/$only"
        done
        echo "pytest_add_cli_args_test_selection ="
        for t in $tests; do echo "    $t"; done
        # Not fork: a child forked from mutmut's process, whose native thread
        # pool (rayon) has started in the clean run, would wait for the pool's
        # workers forever. Spawn: a fresh interpreter per mutant (~3 s more).
        echo "process_isolation = spawn"
        # A wall-clock limit of (the tests' own time + 60 s) x 5: on the
        # loaded machine a fresh interpreter, its imports and the collection
        # take up to a minute at nice 19 (with 10 s, quick tests timed out).
        echo "timeout_multiplier = 5.0"
        echo "timeout_constant = 60.0"
        echo "pytest_add_cli_args ="
        echo "    -p"
        echo "    no:cacheprovider"
        echo "    -q"
    } >"$dir/setup.cfg"
}

run_python() {
    command -v mutmut >/dev/null || { echo "mutants.sh: pip install mutmut" >&2; exit 2; }
    local tests
    if [ $# -gt 0 ]; then tests="$*"; else tests=$(all_tests); fi
    local dir=$scratch_root/$name
    rm -rf "$dir"
    mkdir -p "$dir"
    # The package as src/casing (mutmut imports mutants from src/), the
    # tests and pyproject.toml (pytest's configuration) beside it.
    cp -a "$root/python" "$dir/src"
    cp -a "$root/tests" "$dir/tests"
    cp "$root/pyproject.toml" "$dir/"
    write_config "$dir" "$tests"
    cd "$dir"
    echo "mutants.sh: mutmut on $target with: $tests (in $dir)"
    HYPOTHESIS_PROFILE=ci nice -n 19 mutmut run --max-children "$jobs" | tail -n 5
    python_score
}

# Which tests reach which function is collected again from scratch (a full
# run of the selection, a minute or two): mutmut 3.10's incremental update
# for new tests recorded only some of the functions they reach, so that the
# mutants of the others were run without them, or given "no tests".
forget_stats() {
    rm -f mutants/mutmut-stats.json
}

# After new tests: the worktree's tests/ copied into the scratch folder, the
# test selection written again (the table below may name new test files, or
# give them after the target) and the mutants that were not killed
# (survived, timeout, no tests) run again.
python_rerun() {
    local tests
    if [ $# -gt 0 ]; then tests="$*"; else tests=$(all_tests); fi
    cd "$scratch_root/$name"
    rm -rf tests && cp -a "$root/tests" tests
    write_config "$PWD" "$tests"
    forget_stats
    echo "mutants.sh: mutmut again on the mutants of $target not killed, with: $tests"
    local names
    names=$(mutmut results --all true 2>/dev/null |
        awk -F': ' '$2 == "survived" || $2 == "timeout" || $2 == "no tests" {print $1}' | tr -d ' ')
    [ -n "$names" ] || { echo "mutants.sh: nothing to run again"; python_score; return; }
    # shellcheck disable=SC2086
    HYPOTHESIS_PROFILE=ci nice -n 19 mutmut run --max-children "$jobs" $names | tail -n 3
    python_score
}

# A random sample of the mutants (SAMPLE of them, seed 0, drawn from every
# mutant generated), for a module whose every mutant would take hours on the
# shared machine: the mutants are generated (in the scratch folder, made if
# need be), the draw is written to sample.txt and the mutants of it not yet
# killed are run, with today's tests; the score is then over the sample.
python_sample() {
    command -v mutmut >/dev/null || { echo "mutants.sh: pip install mutmut" >&2; exit 2; }
    local tests n=${SAMPLE:-40}
    if [ $# -gt 0 ]; then tests="$*"; else tests=$(all_tests); fi
    local dir=$scratch_root/$name
    if [ ! -d "$dir/mutants" ]; then
        rm -rf "$dir"
        mkdir -p "$dir"
        cp -a "$root/python" "$dir/src"
        cp "$root/pyproject.toml" "$dir/"
    fi
    cd "$dir"
    rm -rf tests && cp -a "$root/tests" tests
    write_config "$dir" "$tests"
    # KEEP_STATS=1: keep the tests-per-function statistics of the last run
    # (the same test files, none added since: a later target of a group)
    [ -n "${KEEP_STATS:-}" ] || forget_stats
    # Generates the mutants and the test-per-function statistics, then stops
    # (no mutant has that name).
    HYPOTHESIS_PROFILE=ci nice -n 19 mutmut run "generate-only" >/dev/null 2>&1 || true
    # n of each target's mutants (a target's mutants: those of its modules)
    [ -f sample.txt ] || mutmut results --all true 2>/dev/null | python -c "
import random, sys
names = sorted(line.strip().rpartition(': ')[0] for line in sys.stdin if ': ' in line)
for t in sys.argv[1].split(','):
    mod = t.strip('/').removeprefix('python/').removesuffix('.py').replace('/', '.') + '.'
    mine = [m for m in names if m.startswith(mod)]
    for name in sorted(random.Random(0).sample(mine, min($n, len(mine)))):
        print(name)
" "$target" >sample.txt
    local names
    names=$(mutmut results --all true 2>/dev/null | python -c "
import sys
sample = set(open('sample.txt').read().split())
# ONLY=t1,t2: run the drawn mutants of these targets alone (of the group)
only = [t.strip('/').removeprefix('python/').removesuffix('.py').replace('/', '.') + '.'
        for t in sys.argv[1].split(',') if t]
for line in sys.stdin:
    name, _, what = line.strip().rpartition(': ')
    if name in sample and what not in ('killed',) and (not only or name.startswith(tuple(only))):
        print(name)
" "${ONLY:-}")
    echo "mutants.sh: mutmut on a sample of $(wc -l <sample.txt) mutants of $target with: $tests"
    # shellcheck disable=SC2086
    [ -z "$names" ] || HYPOTHESIS_PROFILE=ci nice -n 19 mutmut run --max-children "$jobs" $names | tail -n 3
    python_score
}

# The score of a Python run from its scratch folder (also after an
# interrupted run: `tools/mutants.sh score python/casing/_out.py`).
python_score() {
    cd "$scratch_root/$name"
    nice -n 19 mutmut results --all true >results.txt 2>/dev/null
    python - "$target" <<'PY'
# The score: killed / (killed + survived + timeout + suspicious + no tests).
# A timeout is not counted as killed (on a loaded machine it is no evidence
# that the mutant hangs). A survivor whose diff changes only the text of a
# string inside a raise statement (the argument names that the tests match
# are still there) is listed apart as a message mutant.
import re, subprocess, sys
import os
status = {}
for line in open("results.txt"):
    name, _, what = line.strip().rpartition(": ")
    if name:
        status[name] = what
generated = len(status)
if os.path.exists("sample.txt"):  # the score over the sample alone
    sample = set(open("sample.txt").read().split())
    status = {k: v for k, v in status.items() if k in sample}
    print(f"a sample of {len(status)} of the {generated} mutants (sample.txt)")
counts = {}
for what in status.values():
    counts[what] = counts.get(what, 0) + 1
strings = re.compile(r"""(f?r?)("([^"\\]|\\.)*"|'([^'\\]|\\.)*')""")
message = []
for name, what in status.items():
    if what != "survived":
        continue
    diff = subprocess.run(["mutmut", "show", name], capture_output=True, text=True).stdout
    lines = diff.splitlines()
    minus = [ln[1:] for ln in lines if ln.startswith("-") and not ln.startswith("---")]
    plus = [ln[1:] for ln in lines if ln.startswith("+") and not ln.startswith("+++")]
    bare = lambda ls: [strings.sub("S", ln).strip() for ln in ls]
    near_raise = "raise " in diff or "Error(" in diff
    if minus and len(minus) == len(plus) and bare(minus) == bare(plus) and near_raise:
        message.append(name)
killed = counts.get("killed", 0)
total = sum(counts.values()) - counts.get("skipped", 0) - counts.get("not checked", 0)
survived = counts.get("survived", 0)
print("counts:", counts)
print("message mutants (survived, text of an error message only):", len(message))
for name in message:
    print("   ", name)
print("other survivors:")
for name, what in status.items():
    if what == "survived" and name not in message:
        print("   ", name)
rest = total - len(message)
targets = sys.argv[1].split(",")
if len(targets) > 1:  # each target's own score
    for t in targets:
        mod = t.strip("/").removeprefix("python/").removesuffix(".py").replace("/", ".") + "."
        mine = {k: v for k, v in status.items() if k.startswith(mod)}
        k_ = sum(v == "killed" for v in mine.values())
        n_ = sum(v not in ("skipped", "not checked") for v in mine.values())
        m_ = sum(k in message for k in mine)
        print(f"  {t}: {k_}/{n_} killed ({100 * k_ / max(n_, 1):.1f} %); without its "
              f"{m_} message mutants {k_}/{n_ - m_}; survived "
              f"{sum(v == 'survived' for v in mine.values())}, "
              f"timeout {sum(v == 'timeout' for v in mine.values())}")
print(f"{sys.argv[1]}: {killed}/{total} killed ({100 * killed / max(total, 1):.1f} %); "
      f"without the {len(message)} message mutants {killed}/{rest} "
      f"({100 * killed / max(rest, 1):.1f} %); survived {survived}, "
      f"timeout {counts.get('timeout', 0)}, not checked {counts.get('not checked', 0)}")
PY
}

run_rust() {
    command -v cargo-mutants >/dev/null || { echo "mutants.sh: cargo install cargo-mutants" >&2; exit 2; }
    # A scratch copy of the crate ($MUTANTS_DIR/rust-tree: rust/, benches/,
    # the manifests; its target/ kept warm from run to run), mutated in
    # place there, so the worktree is never touched and no copy of the tree
    # is made per run. Its Cargo.toml gets a profile of its own, "mutants":
    # the dev profile without debug information, the dependencies built once
    # at opt-level 2 (the core's tests then run in 15 s, not minutes) and the
    # crate itself at opt-level 0, so that a mutant's rebuild is an
    # incremental debug build (about a minute at nice 19, one job).
    local tree=$scratch_root/rust-tree out=$scratch_root/$name
    mkdir -p "$tree" "$out"
    rm -rf "$tree/rust" "$tree/benches"
    (cd "$root" && tar cf - rust benches Cargo.toml Cargo.lock README.md clippy.toml) | (cd "$tree" && tar xf -)
    cat >>"$tree/Cargo.toml" <<'TOML'

[profile.mutants]
inherits = "dev"
debug = false

[profile.mutants.package."*"]
opt-level = 2
TOML
    local files=() t
    for t in "${targets[@]}"; do
        t=${t%/}
        if [ -d "$root/$t" ]; then files+=(--file "$t/**/*.rs" --file "$t/*.rs"); else files+=(--file "$t"); fi
    done
    # SHARD=k/n: mutant i of the list runs if i % n == k (a sample of one
    # in n, spread over the files; `cargo mutants --list` with the same
    # options shows it).
    local shard=()
    [ -z "${SHARD:-}" ] || shard=(--shard "$SHARD" --sharding round-robin)
    echo "mutants.sh: cargo-mutants on $target in $tree (output in $out/mutants.out)"
    # --lib: the core's unit tests only (no Python feature, no doctests);
    # one mutant at a time (in place), one compiler job, nice 19. The
    # baseline is skipped (the tests pass on the branch; run `cargo test
    # --lib` first): hence the explicit limits, a test run of 120 s (the
    # tests take 15 s) and a build of 15 minutes. A test-name filter goes
    # after `--`, e.g. `-- core::numerics`.
    cd "$tree"
    CARGO_BUILD_JOBS=$jobs nice -n 19 cargo mutants "${files[@]}" --in-place --profile mutants \
        -o "$out" --cargo-arg=--lib --no-shuffle --baseline=skip --timeout 120 --build-timeout 900 \
        "${shard[@]}" "$@" || true
    rust_score
}

# The score of a Rust run from its outcome lists (also while it runs:
# `tools/mutants.sh rust-score rust/core/numerics/vec3.rs`).
rust_score() {
    python - "$target" "$scratch_root/$name/mutants.out" <<'PY'
import sys
from pathlib import Path
d = Path(sys.argv[2])
s = {k: len((d / f"{k}.txt").read_text().split("\n")) - 1 if (d / f"{k}.txt").exists() else 0
     for k in ("caught", "missed", "timeout", "unviable")}
caught, missed = s.get("caught", 0), s.get("missed", 0)
timeout, unviable = s.get("timeout", 0), s.get("unviable", 0)
total = caught + missed + timeout
# caught alone, and caught or timed out (the whole test binary must end
# in time: a test that hangs under the mutant times out the run even when
# another test has failed).
print(f"{sys.argv[1]}: {caught}/{total} caught ({100 * caught / max(total, 1):.1f} %), "
      f"{caught + timeout}/{total} caught or timed out "
      f"({100 * (caught + timeout) / max(total, 1):.1f} %); missed {missed}, "
      f"timeout {timeout}, unviable {unviable} (not counted)")
PY
}

# (`esac; exit`: an edit of this file while it runs is never read.)
case $lang in
    python) run_python "$@" ;;
    score) python_score ;;
    rerun) python_rerun "$@" ;;
    sample) python_sample "$@" ;;
    rust-score) rust_score ;;
    rust) run_rust "$@" ;;
    *) usage ;;
esac; exit
