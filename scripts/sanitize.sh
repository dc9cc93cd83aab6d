#!/usr/bin/env bash
# The hardening run (docs/robustness.md), after scripts/test.sh in CI:
#  1. builds everything with clang, AddressSanitizer + UndefinedBehaviorSanitizer (any finding
#     aborts), into build-sanitize/; libFuzzer's coverage feedback only on the readers the
#     harnesses fuzz and on the harnesses (src/CMakeLists.txt, CONISIM_FUZZ_READERS), not on the
#     closed loop, where it made the instrumented trials about a third slower;
#  2. runs the test suite under the sanitizers (leak checking on), all but the success-rate
#     regression campaign (see below);
#  3. runs each fuzz harness (tests/fuzz/) for CONISIM_FUZZ_SECONDS (default 30: seven harnesses,
#     two at a time, in about 2 minutes of CI's 30-minute budget; docs/robustness.md) on a copy of
#     its seed corpus and kept crashers. A crash, sanitizer report, leak, hang (> 25 s on one
#     input) or out-of-memory (> 2 GiB) fails the run; the input is left in
#     build-sanitize/fuzz-artifacts/<harness>/ -- fix the bug, then keep the input in
#     tests/fuzz/crashers/<harness>/ as a regression input.
# Usage: scripts/sanitize.sh [--no-build] [--no-tests] [--no-fuzz]  (.ci/run times each step as a
# stage: --no-tests --no-fuzz, then --no-build --no-fuzz, then --no-build --no-tests)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${CONISIM_SANITIZE_BUILD_DIR:-$ROOT/build-sanitize}"
JOBS="${CONISIM_JOBS:-2}"
SECONDS_PER_HARNESS="${CONISIM_FUZZ_SECONDS:-30}"
run_build=1 run_tests=1 run_fuzz=1
for a in "$@"; do
  case "$a" in
    --no-build) run_build=0 ;;
    --no-tests) run_tests=0 ;;
    --no-fuzz) run_fuzz=0 ;;
    *) echo "sanitize.sh: unknown argument '$a' (expected --no-build, --no-tests, --no-fuzz)" >&2; exit 2 ;;
  esac
done

if ((run_build)); then
  CONISIM_WITH_CLANG=1 "$ROOT/scripts/install-deps.sh"
  # -O2 with line tables: the closed-loop tests run about 27x slower at -O1 with Eigen's own
  # assertions (measured on the regression campaign), so those are off (EIGEN_NO_DEBUG); conisim's
  # assertions stay on (no NDEBUG). lld links the ~60 instrumented executables in a fraction of
  # the time of GNU ld (docs/robustness.md, "What CI pays").
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Sanitize \
    -DCMAKE_CXX_FLAGS_SANITIZE="-O2 -g1 -DEIGEN_NO_DEBUG" -DCMAKE_C_FLAGS_SANITIZE="-O2 -g1" -DCONISIM_SANITIZE=ON -DCONISIM_FUZZ=ON \
    -DCONISIM_BUILD_BENCHMARKS=OFF -DBUILD_TESTING=ON -DCMAKE_EXE_LINKER_FLAGS=-fuse-ld=lld-14 -DCONISIM_PYTHON=OFF >&2
  cmake --build "$BUILD" -j "$JOBS" >&2
fi

# malloc_context_size=5: reports show five frames of where a block was allocated and freed
# instead of 30 (diagnostics only, no check is lost; about a sixth of the closed-loop time). The
# closed-loop tests append detect_stack_use_after_return=0 (tests/CMakeLists.txt, CLOSED_LOOP).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:malloc_context_size=5"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$ROOT/tests/fuzz/lsan.supp:print_suppressions=0"
if command -v llvm-symbolizer-14 >/dev/null; then export ASAN_SYMBOLIZER_PATH="$(command -v llvm-symbolizer-14)"; fi

if ((run_tests)); then
  # All but the success-rate regression (label `regression`): its floors describe the default
  # GCC Release build's numerics, which this clang build does not reproduce trajectory for
  # trajectory, and its 80 closed-loop trials take over an hour instrumented. The closed loop
  # still runs here, in the campaign, run, fault and controller tests. The Python module is not
  # built here (CONISIM_PYTHON=OFF): an instrumented extension cannot load into Debian's
  # uninstrumented interpreter, and the bridge's tests (Python.*) run in the Release suite.
  # The style check (clang-format over the sources) runs no instrumented code: the Release suite has it.
  # The install test (label `install`) builds examples/out_of_tree_planner with the system compiler
  # against the installed libraries, which instrumented libraries cannot link (they need the
  # sanitizer's runtime); the Release suite runs it, and the plugin tests run here.
  (cd "$BUILD" && ctest --output-on-failure -j "$JOBS" --timeout 1800 -LE "regression|style|install")
fi

if ((run_fuzz)); then
  # campaign_h5_bytes is left out of the timed runs: it finds memory errors inside libhdf5 1.10
  # itself within a minute (tests/fuzz/README.md); its seeds and crashers still run in ctest.
  harnesses=(scenario_yaml campaign_yaml point_cloud scan_pattern octomap campaign_h5 journal)
  failed=()
  fuzz_one() {
    local h="$1" work="$BUILD/fuzz-work/$1" art="$BUILD/fuzz-artifacts/$1/"
    rm -rf "$work" && mkdir -p "$work" "$art"
    cp "$ROOT/tests/fuzz/corpus/$h/"* "$work/"
    if [[ -d "$ROOT/tests/fuzz/crashers/$h" ]]; then cp "$ROOT/tests/fuzz/crashers/$h/"* "$work/" 2>/dev/null || true; fi
    # timeout bounds the harness itself: libFuzzer's out-of-memory report under ASan prints a heap
    # profile that once ran for over an hour (tests/fuzz/README.md, crashers kept).
    timeout -k 10 $((SECONDS_PER_HARNESS + 90)) \
      "$BUILD/fuzz/fuzz_$h" "$work" -max_total_time="$SECONDS_PER_HARNESS" -timeout=25 -rss_limit_mb=2048 -max_len=131072 \
      -print_final_stats=1 -artifact_prefix="$art" >"$BUILD/fuzz-artifacts/$h.log" 2>&1 || {
      local rc=$?
      if ((rc == 124 || rc == 137)); then echo "(stopped by timeout after $((SECONDS_PER_HARNESS + 90)) s)" >>"$BUILD/fuzz-artifacts/$h.log"; fi
      return "$rc"
    }
  }
  # Two at a time on the two cores.
  for ((i = 0; i < ${#harnesses[@]}; i += JOBS)); do
    pids=()
    for ((j = i; j < i + JOBS && j < ${#harnesses[@]}; ++j)); do
      fuzz_one "${harnesses[j]}" &
      pids+=("$!:${harnesses[j]}")
    done
    for p in "${pids[@]}"; do
      if wait "${p%%:*}"; then
        echo "fuzz ${p#*:}: clean for ${SECONDS_PER_HARNESS} s ($(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$BUILD/fuzz-artifacts/${p#*:}.log" | grep -o '[0-9]*$') inputs)" >&2
      else
        failed+=("${p#*:}")
        echo "fuzz ${p#*:}: FAILED -- log build-sanitize/fuzz-artifacts/${p#*:}.log, input in build-sanitize/fuzz-artifacts/${p#*:}/" >&2
        tail -40 "$BUILD/fuzz-artifacts/${p#*:}.log" >&2
      fi
    done
  done
  if ((${#failed[@]})); then echo "sanitize.sh: fuzzing failed: ${failed[*]}" >&2; exit 1; fi
fi
echo "sanitize.sh: clean" >&2
