#!/usr/bin/env bash
# Installs what is missing, builds hquad with its tests, and runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DHQUAD_BUILD_TESTS=ON
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The Python module's tests against that build; no module built is a failure.
test -f build/python/hquad/__init__.py || { echo "test.sh: the Python module was not built" >&2; exit 1; }
PYTHONPATH="$PWD/build/python" HQUAD_BUILD_DIR="$PWD/build" /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests
# `hquad serve` through a real HTTP client: every endpoint and bad request (docs/SERVER.md).
HQUAD_BUILD_DIR="$PWD/build" /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/serve

# The viewer (issue 14): the built page in Debian's headless chromium against
# a real `hquad serve` on the sample mesh (tests/web/; screenshots go to
# build/test-artifacts/).
stage_start=$SECONDS
node --test tests/web/
echo "test.sh: browser test took $((SECONDS - stage_start)) s"

# A sharded `hquad batch` on a real single-node Slurm (installed, started and
# stopped by the script), checked against a local batch of the same jobs.
stage_start=$SECONDS
bash tests/slurm/run_slurm_test.sh build/hquad
echo "test.sh: slurm test took $((SECONDS - stage_start)) s"

# Stage 2: the whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# (build-asan). Every sanitizer report aborts the process that made it, and is also
# written to build-asan/sanitizer-logs/, so a report in a child process (the CLI
# run by the cli and robustness tests) fails this script even if a test missed it.
stage_start=$SECONDS
# -O1 -g1 (line tables only) instead of RelWithDebInfo's -O2 -g: the sanitizers'
# reports keep function names and lines, and this stage's build, which was over
# half of the CI time, takes about 60% of the CPU (measured per file: the HTTP
# routes 55 -> 26 s, a test file 7.4 -> 6.0 s, the extraction 6.9 -> 3.8 s).
cmake -S . -B build-asan -DHQUAD_SANITIZE=ON -DHQUAD_BUILD_TESTS=ON -DHQUAD_BUILD_BENCH=OFF -DHQUAD_BUILD_PYTHON=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
cmake --build build-asan -j"$(nproc)"
san_logs="$PWD/build-asan/sanitizer-logs"
rm -rf "$san_logs" && mkdir -p "$san_logs"
san_status=0
# The tests on the shared real meshes (names with Shared, AwkwardMeshes, the
# octopus targets) ran in the Release stage above; under the sanitizers they
# took over half of this stage (the ogre alone minutes) and reach no code the
# generated meshes, the fuzz findings and the fuzzers below do not, so they
# are left out here to keep CI within its time.
ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:log_path=$san_logs/asan" \
UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$san_logs/ubsan" \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E 'Shared|AwkwardMeshes|VertexTarget.Octopus' ||
  san_status=$?
if compgen -G "$san_logs/*" >/dev/null; then
  cat "$san_logs"/*
  echo "test.sh: sanitizer reports above (logs in $san_logs)" >&2
  san_status=1
fi
echo "test.sh: sanitized build and tests took $((SECONDS - stage_start)) s"
[ "$san_status" -eq 0 ] || exit "$san_status"

# Stage 3: libFuzzer harnesses (fuzz/, build-fuzz), each run for a bounded time from
# its seed corpus fuzz/corpus/<name>/ (read only; new inputs go to build-fuzz/corpus/).
# A crash, leak, sanitizer report or timeout stops the fuzzer with a non-zero exit and
# leaves the input in build-fuzz/artifacts/.
stage_start=$SECONDS
fuzzers="fuzz_read_obj fuzz_read_off fuzz_read_ply fuzz_read_stl fuzz_read_gltf fuzz_constraints fuzz_pipeline"
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DHQUAD_BUILD_FUZZ=ON \
  -DHQUAD_BUILD_TESTS=OFF -DHQUAD_BUILD_BENCH=OFF -DHQUAD_BUILD_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" >/dev/null
# shellcheck disable=SC2086
cmake --build build-fuzz -j"$(nproc)" --target $fuzzers
mkdir -p build-fuzz/artifacts
# One harness a core: each is single-threaded, and with a fixed seed and run count
# its runs do not depend on what runs beside it.
run_fuzzer() {
  local f=$1 runs seconds
  mkdir -p "build-fuzz/corpus/$f"
  # A fixed seed and run count make CI repeatable (a finding fails every run, not
  # one run in ten); HQUAD_FUZZ_SECONDS caps the time per harness.
  # The pipeline harness runs longer: its slow inputs (fuzz/corpus/fuzz_pipeline/slow_*)
  # were found only past a few hundred runs.
  case "$f" in
    fuzz_pipeline) runs=400 seconds=300 ;;
    *) runs=200000 seconds=30 ;;
  esac
  if "build-fuzz/fuzz/$f" -seed=1 -runs="${HQUAD_FUZZ_RUNS:-$runs}" -max_total_time="${HQUAD_FUZZ_SECONDS:-$seconds}" \
    -timeout=25 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="build-fuzz/artifacts/$f-" \
    "build-fuzz/corpus/$f" "fuzz/corpus/$f" 2>"build-fuzz/$f.log"; then
    echo "test.sh: $f: $(grep -o 'number_of_executed_units: *[0-9]*' "build-fuzz/$f.log" | grep -o '[0-9]*$') runs, no finding"
  else
    tail -n 60 "build-fuzz/$f.log"
    echo "test.sh: $f found a problem; the input is in build-fuzz/artifacts/" >&2
    return 1
  fi
}
export -f run_fuzzer
# The longest harness first, so the others share the remaining cores beside it.
# shellcheck disable=SC2086
printf '%s\n' fuzz_pipeline $fuzzers | awk '!seen[$0]++' |
  xargs -P "$(nproc)" -I{} bash -c 'run_fuzzer "$1"' _ {} || {
    echo "test.sh: fuzzing found a problem (above)" >&2
    exit 1
  }
echo "test.sh: fuzzing took $((SECONDS - stage_start)) s"
