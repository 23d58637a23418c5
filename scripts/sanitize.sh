#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (issue 8): configures
# build-asan with -fsanitize=address,undefined -fno-sanitize-recover=undefined -O1 -g1 (CGAL
# assertions on: no NDEBUG; -g1 keeps the line tables the reports need, with less to compile),
# builds the CLI and every test_* target and runs them with ctest
# (not the Python module: an ASan runtime cannot be loaded into an unsanitized python3).
# Any sanitizer report fails the run.
#   SANITIZE_JOBS=1 bash scripts/sanitize.sh          # build/test parallelism (default nproc)
#   SANITIZE_CTEST_EXCLUDE='Suite\.Test' ...          # extra ctest -E regex (consumer_project is
#                                                      # always out: it only re-runs cmake)
#   SANITIZE_SLOW_TESTS='' ...                         # run the tests that are skipped by default
#                                                      # because ASan makes them take > 90 s each
#                                                      # (they run unsanitized in scripts/test.sh)
#   SANITIZE_CTEST_ARGS='-R BadInput' ...             # more ctest arguments
#   SANITIZE_TARGETS='test_robustness' ...            # only these test targets
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build=${SANITIZE_BUILD_DIR:-build-asan}
jobs=${SANITIZE_JOBS:-$(nproc)}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -O1 -g1"
start=$(date +%s)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DQMS_BUILD_BENCHMARKS=OFF -DQMS_BUILD_EXAMPLES=OFF -DQMS_BUILD_TOOLS=ON -DQMS_BUILD_PYTHON=OFF > /dev/null
# Without SANITIZE_TARGETS, everything configured (the CLI, the tools, every test_*) in one
# call: each target is one translation unit, and CMake's top-level Makefile is .NOTPARALLEL,
# so naming targets builds them one after another on one core (a 963-1316 s build on CI).
if [ -n "${SANITIZE_TARGETS:-}" ]; then
  targets=$SANITIZE_TARGETS
  echo "sanitize: building quad_mesh_structure $targets (-j$jobs)"
  for t in quad_mesh_structure $targets; do # one target per call: a failing compile names its target
    cmake --build "$build" -j"$jobs" --target "$t"
  done
else
  echo "sanitize: building all (-j$jobs)"
  cmake --build "$build" -j"$jobs"
fi
echo "sanitize: built in $(( $(date +%s) - start )) s"
exclude='^consumer_project$|_NOT_BUILT$'
# Measured under ASan+UBSan (-O1): these two exhaustive GP-operator searches take > 90 s
# each; every other test of test_gp_operators takes < 60 s.
# The optimizer's whole-mesh runs (every shared mesh, fertility to the end, several seeds)
# take minutes each under ASan; they run unsanitized in scripts/test.sh, and the sanitized
# run keeps the optimizer's cubes, budget, strong-guarantee and determinism tests (the thread
# test on botijo and 4 fertility operators; its whole runs, ThreadsDoNotChangeLongRuns, not).
# The bounded whole runs of test_fidelity (FidelityBounds.*) and the subdivided botijo, whose
# refused candidates are each executed, smoothed and checked, take minutes each as well; so
# do the shifted cubes of 10 quads per edge and more (their look-ahead), n = 6 and 8 stay.
# the optimizer stop tests' stop between the operators of a round runs dragon (23,157 quads) to its third
# operator and checks the result's bounds: over a minute and a half under ASan (the CLI's
# signal and --time-limit tests on dragon stay, at 40 s each).
slow=${SANITIZE_SLOW_TESTS-'^GPSearch\.(EveryStartOnFandisk|RandomStartsOnFertility)$|^(AllSharedMeshes|SharedAndGenerated)/Optimizer(OnSharedMesh|EveryOperator)\.|^OptimizerSharedMeshes\.(FertilityFullRun|FertilityBeatsThePapersPointOnBothAxes|DrillholeAlreadyOptimizedLosesPatchesWithinTheBounds)$|^OptimizerDeterminism\.ThreadsDoNotChangeLongRuns$|^OptimizerFeatures\.|^OptimizerStrongGuarantee\.VisitorThrowRestoresMeshAndUserMap$|^FidelityBounds\.|^UniformRefinement\.SubdividedBotijoMatchesItsCoarseOptimization$|^BandShifts/OptimizerShiftedCube\..*/n(1[0-9]|20)shift|^OptimizerStop\.VisitorStopBetweenTheOperatorsOfARound$|^QuadLoopReduction\.Invariants(AfterHelixRemoval.*|WhereALoopGoesOnFertility)$|^OptimizerPolicies\.StopPolicyEndsTheRunAsTheOperatorBudgetWould$'}
[ -n "$slow" ] && exclude="$exclude|$slow"
[ -n "${SANITIZE_CTEST_EXCLUDE:-}" ] && exclude="$exclude|$SANITIZE_CTEST_EXCLUDE"
echo "sanitize: ctest -E '$exclude'"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build"
run_start=$(date +%s)
# shellcheck disable=SC2086
ctest --output-on-failure -j"$jobs" -E "$exclude" --timeout 900 ${SANITIZE_CTEST_ARGS:-}
echo "sanitize: tests passed in $(( $(date +%s) - run_start )) s; total $(( $(date +%s) - start )) s"
