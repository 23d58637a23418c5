// The machine's memory latency at the time of a measurement (memory_latency.h): a pointer
// chase from 256 KiB to 16 MiB. Fertility's 2-thread time went from 0.76 to 1.2 s within an
// hour while an integer loop kept its speed, and the chase over 4 MiB went from 20 to 85-130 ns
// per step (README, Speed). scripts/make_results_table.py runs this before and after its timed
// runs and writes the latencies next to the table. Not a test of the library.
#include "memory_latency.h"

#include <benchmark/benchmark.h>

#include <cstddef>

namespace {

// Latency per step over `bytes` (state.range(0)); `steps` per iteration.
void chase(benchmark::State& state, std::size_t steps)
{
  const std::size_t bytes = std::size_t(state.range(0));
  qms_bench::Pointer_chase c(bytes);
  double ns = 0;
  std::size_t n = 0;
  for(auto _ : state) {
    ns += c.ns_per_step(steps);
    ++n;
  }
  state.counters["ns_per_step"] = ns / double(n);
  state.counters["KiB"] = double(bytes) / 1024.;
}

void BM_PointerChase(benchmark::State& state) { chase(state, std::size_t(1) << 22); }
BENCHMARK(BM_PointerChase)
  ->Arg(256 << 10)->Arg(1 << 20)->Arg(2 << 20)->Arg(4 << 20)->Arg(8 << 20)->Arg(16 << 20)
  ->Iterations(4)->Unit(benchmark::kMillisecond);

// CI's smoke test: a small chase, so that the program is built and run.
void BM_PointerChase_Smoke(benchmark::State& state) { chase(state, std::size_t(1) << 12); }
BENCHMARK(BM_PointerChase_Smoke)->Arg(64 << 10)->Iterations(1);

} // namespace

BENCHMARK_MAIN();
