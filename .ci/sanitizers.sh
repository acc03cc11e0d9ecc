#!/usr/bin/env bash
# CI: the C++ core and its C++ tests built with AddressSanitizer and UndefinedBehaviorSanitizer
# (Eigen's debug assertions on: no NDEBUG), run by ctest; exits non-zero on any failure or report.
#
#   .ci/sanitizers.sh [build-dir]          (default build-asan/)
#
# Eigen and urdfdom come from ROBODYN_CMEEL_PREFIX when set, else from the cmeel.prefix of the
# active Python's site-packages (the venv of .ci/run), else from the system. ccache is used when
# installed. Only the library and the tests are built: no benchmark, no Python module.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build-asan}"
start=$(date +%s)

if [ -z "${ROBODYN_CMEEL_PREFIX:-}" ] && command -v python >/dev/null; then
  prefix=$(python -c "import sysconfig, os; p = os.path.join(sysconfig.get_paths()['purelib'], 'cmeel.prefix'); print(p if os.path.isdir(p) else '')")
  [ -n "$prefix" ] && export ROBODYN_CMEEL_PREFIX="$prefix"
fi

sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)

# Debug keeps assertions (Eigen's eigen_assert, bounds checks of operator()); -O1 keeps the
# tests quick, -g1 (line tables) gives the reports file:line at a third less compile time than -g
cmake -S . -B "$build" "${generator[@]}" "${launcher[@]}" \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="" \
  -DCMAKE_CXX_FLAGS="-O1 -g1 $sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="$sanitize" -DCMAKE_SHARED_LINKER_FLAGS="$sanitize" \
  -DROBODYN_BUILD_TESTS=ON -DROBODYN_BUILD_BENCH=OFF -DROBODYN_BUILD_PYTHON=OFF
cmake --build "$build" --parallel "${CMAKE_BUILD_PARALLEL_LEVEL:-2}"

# every report is fatal (halt_on_error, -fno-sanitize-recover), and the log is searched as well
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=0:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
(cd "$build" && ctest --output-on-failure --parallel "${CMAKE_BUILD_PARALLEL_LEVEL:-2}")
log="$build/Testing/Temporary/LastTest.log"
if grep -E "ERROR: (Address|Leak)Sanitizer|runtime error:|SUMMARY: UndefinedBehaviorSanitizer" "$log"; then
  echo "sanitizers: reports in $log" >&2
  exit 1
fi
echo "sanitizers: clean ($(($(date +%s) - start)) s)"
