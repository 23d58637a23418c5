#!/bin/sh
# Builds the benchmarks in Release and runs every bench_* program in full (not the CI smoke
# filter), writing Google Benchmark JSON to build/benchmarks/NAME.json, then prints a summary
# and the issue-6 speed targets next to the measured figures.
#
# Usage: scripts/run_benchmarks.sh [FILTER]      (FILTER: --benchmark_filter regex, default all)
# Environment: BUILD_DIR (default build-release), OUT_DIR (default build/benchmarks),
#              JOBS (default 1: CI-like 2-core machines are shared), BENCH_ARGS (extra arguments).
#
# Speed targets (issue 6; 2-core machine like CI's, Release build). Benchmarks are not tests:
# nothing fails when a target is missed, the summary just says so.
#   - full optimization of fertility_3357q        <= 1 s     (BM_Optimizer_Fertility)
#   - full optimization of dragon_qex_23157q      <= 10 s    (BM_Optimizer_Dragon_Full)
#   - base-complex extraction, linear in size     <= 0.5 us per quad (BM_BaseComplex_Dragon/*)
#   - 1.48M-quad dragon (3 Catmull-Clark levels)  <= 5 min and <= 4 GB peak memory
#     (BM_Optimizer_Dragon_Full/3/2 is not registered by default: set QMS_BENCH_HUGE=1, which
#     also registers full runs of the 92,628- and 370,512-quad dragons; all three are uniform
#     refinements, optimized on the mesh they refine)
set -eu

REPO=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$REPO/build-release}
OUT_DIR=${OUT_DIR:-$REPO/build/benchmarks}
JOBS=${JOBS:-1}
FILTER=${1:-.}

cmake -S "$REPO" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
BENCH_SOURCES=$(ls "$REPO"/benchmark/Quad_mesh_structure/bench_*.cpp)
TARGETS=""
for src in $BENCH_SOURCES; do
  TARGETS="$TARGETS $(basename "$src" .cpp)"
done
# shellcheck disable=SC2086
cmake --build "$BUILD_DIR" -j"$JOBS" --target $TARGETS

mkdir -p "$OUT_DIR"
status=0
for t in $TARGETS; do
  echo "== $t"
  # shellcheck disable=SC2086
  if ! "$BUILD_DIR/bin/$t" --benchmark_filter="$FILTER" --benchmark_out="$OUT_DIR/$t.json" \
       --benchmark_out_format=json --benchmark_counters_tabular=true ${BENCH_ARGS:-}; then
    echo "   $t FAILED" >&2
    status=1
  fi
done

python3 - "$OUT_DIR" <<'EOF'
import glob, json, os, sys
out = sys.argv[1]
rows = {}
print("\n== summary (real and CPU time per iteration; counters) ==")
for f in sorted(glob.glob(os.path.join(out, "bench_*.json"))):
    try:
        data = json.load(open(f))
    except ValueError:
        continue
    ctx = data.get("context", {})
    for b in data.get("benchmarks", []):
        if b.get("run_type") == "aggregate":
            continue
        scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b.get("time_unit", "ns")]
        secs = b["real_time"] * scale
        cpu = b["cpu_time"] * scale
        rows[b["name"]] = dict(b, seconds=secs, cpu_seconds=cpu)
        keys = [k for k in ("threads", "quads", "quads_in", "quads_out", "patches", "patches_in", "patches_out",
                            "operations", "s_per_op", "us_per_quad", "median_us", "p95_us", "peak_MiB",
                            "ns_per_step", "chase_4MiB_ns")
                if k in b]
        extra = " ".join("%s=%.4g" % (k, b[k]) for k in keys)
        err = (" ERROR: " + b["error_message"]) if b.get("error_occurred") else ""
        print("%-48s %10.4g s real %10.4g s cpu  %s%s" % (b["name"], secs, cpu, extra, err))
print("machine: %s cores, %s MHz, load average %s (a shared machine inflates real time: compare CPU time)"
      % (ctx.get("num_cpus"), ctx.get("mhz_per_cpu"), ctx.get("load_avg")))

def find(prefix):
    return [r for n, r in rows.items() if n.startswith(prefix)]

print("\n== targets (issue 6) ==")
def secs(r):
    # With the memory latency of the moment (memory_latency.h): the times drift with it.
    lat = (", 4 MiB chase %.0f ns" % r["chase_4MiB_ns"]) if "chase_4MiB_ns" in r else ""
    return "%.3g s real, %.3g s cpu%s" % (r["seconds"], r["cpu_seconds"], lat)
def line(what, measured, target, ok):
    print("%-46s %-34s %-18s %s" % (what, measured, target,
                                    "-" if ok is None else ("met" if ok else "MISSED")))
# One line per thread count (the optimizer's number_of_threads; the same result with any).
for r in sorted(find("BM_Optimizer_Fertility/"), key=lambda x: x.get("threads", 1)) or [None]:
    line("fertility_3357q full optimization" + (", %d thread(s)" % r.get("threads", 1) if r else ""),
         secs(r) if r else "not run", "<= 1 s", (r["seconds"] <= 1) if r else None)
for r in sorted(find("BM_Optimizer_Dragon_Full/0/"), key=lambda x: x.get("threads", 1)) or [None]:
    line("dragon_qex_23157q full optimization" + (", %d thread(s)" % r.get("threads", 1) if r else ""),
         secs(r) if r else "not run", "<= 10 s", (r["seconds"] <= 10) if r else None)
bc = find("BM_BaseComplex_Dragon")
worst = max((x["us_per_quad"] for x in bc if "us_per_quad" in x), default=None)
line("base-complex extraction (worst dragon level)", "%.3g us/quad" % worst if worst is not None else "not run",
     "<= 0.5 us/quad", (worst <= 0.5) if worst is not None else None)
r = find("BM_Optimizer_Dragon_Full/3")
if r:
    line("1.48M-quad dragon full optimization", "%.3g s, %.0f MiB" % (r[0]["seconds"], r[0].get("peak_MiB", -1)),
         "<= 300 s, 4096 MiB", r[0]["seconds"] <= 300 and r[0].get("peak_MiB", 1e9) <= 4096)
else:
    line("1.48M-quad dragon full optimization", "not run (QMS_BENCH_HUGE=1)", "<= 300 s, 4096 MiB", None)
caps = sorted(find("BM_Optimizer_Dragon_Capped"), key=lambda x: x.get("quads_in", 0))
for x in caps:
    print("  capped dragon %8d quads, %d thread(s): %d operations, %.3g s per operation, peak %.0f MiB" %
          (x.get("quads_in", 0), x.get("threads", 1), x.get("operations", 0), x.get("s_per_op", 0), x.get("peak_MiB", -1)))
EOF
echo "JSON in $OUT_DIR"
exit $status
