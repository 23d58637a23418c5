// The machine's memory latency at the time of a measurement: a pointer chase over a random
// cycle of cache lines, from 256 KiB to 16 MiB. The optimizer's searches wait on cache misses
// (README, Speed), and on a shared machine the part of the last-level cache left to a process
// changes with the other tenants: fertility's 2-thread time went from 0.76 to 1.2 s within an
// hour while an integer loop kept its speed. This benchmark reports the latency per step so
// that the times of the others can be read against it (scripts/make_results_table.py --probe
// writes it next to the table). Not a test of the library.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace {

struct alignas(64) Line
{
  std::uint32_t next = 0;
};

// One random cycle through all `n` lines (Sattolo's algorithm), so that every step leaves the
// line it is on and the hardware prefetchers cannot guess the next one.
std::vector<Line> random_cycle(std::size_t n)
{
  std::vector<std::uint32_t> order(n);
  for(std::size_t i = 0; i < n; ++i) order[i] = std::uint32_t(i);
  std::mt19937_64 rng(20261217);
  for(std::size_t i = n - 1; i > 0; --i) {
    const std::size_t j = std::uniform_int_distribution<std::size_t>(0, i - 1)(rng);
    std::swap(order[i], order[j]);
  }
  std::vector<Line> lines(n);
  for(std::size_t i = 0; i < n; ++i) lines[order[i]].next = order[(i + 1) % n];
  return lines;
}

// Latency per step of a chase over `bytes` (state.range(0)); `steps` per iteration.
void chase(benchmark::State& state, std::size_t steps)
{
  const std::size_t bytes = std::size_t(state.range(0));
  const std::vector<Line> lines = random_cycle(bytes / sizeof(Line));
  std::uint32_t at = 0;
  for(std::size_t k = 0; k < lines.size(); ++k) at = lines[at].next; // warm up: one round
  double seconds = 0;
  std::size_t total = 0;
  for(auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for(std::size_t k = 0; k < steps; ++k) at = lines[at].next;
    benchmark::DoNotOptimize(at);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    total += steps;
  }
  state.counters["ns_per_step"] = 1e9 * seconds / double(total);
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
