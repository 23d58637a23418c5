// The machine's memory latency of the moment: a pointer chase over a random cycle of cache
// lines. The optimizer's searches wait on cache misses, and on a shared machine the part of
// the last-level cache left to a process changes with the other tenants (README, Speed), so
// the benchmarks report it next to their times. No CGAL: bench_memory_latency uses it alone.
#ifndef QMS_BENCH_MEMORY_LATENCY_H
#define QMS_BENCH_MEMORY_LATENCY_H

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace qms_bench {

// A pointer chase over `bytes`: one random cycle through all its cache lines (Sattolo's
// algorithm), so that every step leaves the line it is on and no prefetcher can guess the next.
class Pointer_chase
{
public:
  explicit Pointer_chase(std::size_t bytes) : m_lines(random_cycle(bytes / sizeof(Line)))
  {
    run(m_lines.size()); // warm up: one round
  }
  // Nanoseconds per step over `steps` steps.
  double ns_per_step(std::size_t steps)
  {
    const auto start = std::chrono::steady_clock::now();
    run(steps);
    return 1e9 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / double(steps);
  }

private:
  struct alignas(64) Line
  {
    std::uint32_t next = 0;
  };
  static std::vector<Line> random_cycle(std::size_t n)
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
  void run(std::size_t steps)
  {
    std::uint32_t at = m_at;
    for(std::size_t k = 0; k < steps; ++k) at = m_lines[at].next;
    benchmark::DoNotOptimize(at); // else a chase whose end nobody reads is optimized away
    m_at = at;
  }

  std::vector<Line> m_lines;
  std::uint32_t m_at = 0;
};

// The latency over 4 MiB right now (about 0.1 s): where this machine's times drift.
inline double chase_4MiB_ns() { return Pointer_chase(std::size_t(4) << 20).ns_per_step(std::size_t(1) << 20); }

} // namespace qms_bench

#endif
