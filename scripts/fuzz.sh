#!/usr/bin/env bash
# Builds the libFuzzer targets of test/fuzz with Debian's clang 14 (ASan + UBSan) and runs
# each for FUZZ_SECONDS seconds (default 60) on a copy of its committed seed corpus.
# Exits non-zero when a target crashes, leaks, times out or violates an invariant; the
# reproducer is left in build-fuzz/artifacts/.
#   FUZZ_SECONDS=600 bash scripts/fuzz.sh            # a longer run
#   FUZZ_TARGETS="fuzz_read_quad_mesh" bash scripts/fuzz.sh
#   bash scripts/fuzz.sh --make-seeds                # regenerate test/fuzz/corpus/fuzz_read_quad_mesh
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${FUZZ_SECONDS:-60}
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}

packages=(clang-14 libclang-rt-14-dev libcgal-dev libboost-graph-dev libeigen3-dev libgmp-dev libmpfr-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cxx=$(command -v clang++-14 || command -v clang++)
common=(-std=c++17 -g -O1 -I"$root/include" -I/usr/include/eigen3 -DCGAL_DISABLE_ROUNDING_MATH_CHECK
        -fno-omit-frame-pointer)
san=(-fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
mkdir -p "$build/artifacts"

if [ "${1:-}" = "--make-seeds" ]; then
  out="$root/test/fuzz/corpus/fuzz_read_quad_mesh"
  "$cxx" "${common[@]}" test/fuzz/make_seeds.cpp -o "$build/make_seeds" -lgmp -lmpfr
  rm -rf "$out" && mkdir -p "$out"
  d=test/Quad_mesh_structure/data/bad_input
  "$build/make_seeds" "$out" $d/ok_binary.off $d/ok_coff_colors.off $d/ok_slashes_normals.obj \
    $d/ok_relative_indices.obj $d/ok_binary_be.ply $d/ok_binary_uint_indices.ply $d/flipped_face.off \
    $d/isolated_vertex.off $d/non_manifold_vertex_two_cubes.off $d/index_negative_forward.obj \
    $d/huge_list_binary.ply $d/nan_binary_le.ply $d/moebius_strip.off $d/ok_pillow_two_quads.off
  echo "fuzz: wrote $(ls "$out" | wc -l) seeds to $out"
  exit 0
fi

targets=${FUZZ_TARGETS:-$(cd test/fuzz && ls fuzz_*.cpp | sed 's/\.cpp$//')}
status=0
# The targets are built at once and then run at once: a libFuzzer run takes one core, and CI
# has two (it waited for each build and run in turn before).
start=$(date +%s)
pids=()
for t in $targets; do
  echo "fuzz: building $t"
  "$cxx" "${common[@]}" "${san[@]}" "test/fuzz/$t.cpp" -o "$build/$t" -lgmp -lmpfr &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || { echo "fuzz: a build failed" >&2; exit 1; }; done
echo "fuzz: built $targets in $(( $(date +%s) - start )) s; running each for $seconds s"
run_one() {
  local t=$1 work="$build/corpus/$1" dict=()
  mkdir -p "$work"
  [ -d "test/fuzz/corpus/$t" ] && cp -n test/fuzz/corpus/$t/* "$work/" 2>/dev/null || true
  [ -f "test/fuzz/$t.dict" ] && dict=(-dict="test/fuzz/$t.dict")
  # rss/malloc limits make an over-allocation a reported failure; -timeout a hang.
  TMPDIR="$build" ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/$t" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=20 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "${dict[@]}" \
    "$work" > "$build/$t.log" 2>&1
}
pids=()
for t in $targets; do
  run_one "$t" &
  pids+=($!)
done
i=0
for t in $targets; do
  set +e
  wait "${pids[$i]}"
  rc=$?
  set -e
  i=$((i + 1))
  grep -E "^#[0-9]+.*(INITED|DONE)|^stat::|ERROR|invariant|SUMMARY|Test unit written" "$build/$t.log" || true
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $t FAILED (exit $rc); see $build/$t.log and $build/artifacts/" >&2
    status=1
  else
    echo "fuzz: $t ok"
  fi
done
exit $status
