// Cost of the full base-complex optimizer (issue 6): a generated shifted cube (Smoke, for CI),
// fertility_3357q run to the end, dragon_qex_23157q capped at a fixed number of operations and
// run to the end, and (QMS_BENCH_HUGE=1) its Catmull-Clark subdivisions (1, 2 and 3 levels:
// 92,628, 370,512 and 1,482,048 quads) run to the end: the optimizer recognizes them as
// uniform refinements and works on the mesh they refine (coarsen_uniform_refinements).
//
// Every iteration optimizes a fresh copy of the input; the copy is made with the timer paused.
// Counters: quads_in/out, patches_in/out, operations, s_per_op (seconds per applied operation,
// including detection and trial evaluation), s_detect/s_search/s_eval/s_smooth (per-phase
// seconds of the last iteration), peak_MiB (process high-water mark), chase_4MiB_ns (the
// machine's memory latency just before the runs, memory_latency.h: the times drift with it).
#include "bench_support.h"
#include "memory_latency.h"

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/parameters.h>

#include <cstddef>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_bench::Mesh;

namespace {

const std::size_t dragon_operation_cap = 20;

// `threads`: the optimizer's number_of_threads (the same result with any number).
void optimize(benchmark::State& state, const Mesh& input, std::size_t max_ops, unsigned threads = 1)
{
  QMS::Base_complex_optimization_report report;
  double total_seconds = 0;
  std::size_t total_ops = 0;
  const double latency = qms_bench::chase_4MiB_ns(); // before the timed loop
  for(auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<Mesh> m(new Mesh(input));
    state.ResumeTiming();
    report = QMS::optimize_base_complex(*m,
      QMS::parameters::maximum_number_of_operations(max_ops, QMS::parameters::number_of_threads(threads,
        CGAL::parameters::random_seed(0))));
    benchmark::DoNotOptimize(report.operations);
    total_seconds += report.seconds;
    total_ops += report.operations;
    state.PauseTiming();
    m.reset(); // destruction outside the timed region too
    state.ResumeTiming();
  }
  state.counters["threads"] = double(threads);
  state.counters["quads_in"] = double(report.input.faces);
  state.counters["quads_out"] = double(report.output.faces);
  state.counters["patches_in"] = double(report.input.base_complex.number_of_patches);
  state.counters["patches_out"] = double(report.output.base_complex.number_of_patches);
  state.counters["helices_in"] = double(report.input_q_helices);
  state.counters["helices_out"] = double(report.output_q_helices);
  state.counters["operations"] = double(report.operations);
  state.counters["candidates"] = double(report.candidates_evaluated);
  state.counters["s_per_op"] = total_ops > 0 ? total_seconds / double(total_ops) : 0.;
  state.counters["s_detect"] = report.seconds_detection;
  state.counters["s_search"] = report.seconds_search;
  state.counters["s_eval"] = report.seconds_evaluation;
  state.counters["s_smooth"] = report.seconds_smoothing;
  state.counters["levels"] = double(report.refinement_levels);
  state.counters["peak_MiB"] = qms_bench::peak_memory_mib();
  state.counters["chase_4MiB_ns"] = latency;
}

void BM_Optimizer_Smoke_ShiftedCube(benchmark::State& state)
{
  static Mesh cube;
  if(num_faces(cube) == 0)
    QMS::make_quad_cube(8, cube, 1);
  optimize(state, cube, (std::numeric_limits<std::size_t>::max)());
}
BENCHMARK(BM_Optimizer_Smoke_ShiftedCube)->Unit(benchmark::kMillisecond);

// range(0) = threads
void BM_Optimizer_Fertility(benchmark::State& state)
{
  optimize(state, qms_bench::shared_mesh("fertility_3357q.off"), (std::numeric_limits<std::size_t>::max)(),
           unsigned(state.range(0)));
}
BENCHMARK(BM_Optimizer_Fertility)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond);

// range(0) = Catmull-Clark levels (0: 23157, 1: 92628, 2: 370512 quads), range(1) = threads
void BM_Optimizer_Dragon_Capped(benchmark::State& state)
{
  optimize(state, qms_bench::subdivided_dragon(int(state.range(0))), dragon_operation_cap, unsigned(state.range(1)));
}
BENCHMARK(BM_Optimizer_Dragon_Capped)->Args({0, 1})->Args({0, 2})->Iterations(1)->Unit(benchmark::kMillisecond);

// Uncapped: the "dragon_qex_23157q in <= 10 s" target. range(0) = levels, range(1) = threads
void BM_Optimizer_Dragon_Full(benchmark::State& state)
{
  optimize(state, qms_bench::subdivided_dragon(int(state.range(0))), (std::numeric_limits<std::size_t>::max)(),
           unsigned(state.range(1)));
}
BENCHMARK(BM_Optimizer_Dragon_Full)->Args({0, 1})->Args({0, 2})->Iterations(1)->Unit(benchmark::kMillisecond);

} // namespace

// QMS_BENCH_HUGE=1 also registers full runs of the subdivided dragons (1, 2 and 3 levels), the
// last for the "1.48M quads in <= 5 min and <= 4 GB" target. Off by default (minutes,
// GBs). Without coarsening no single operator improves them (the 92,628-quad one had not
// finished its first pass over 2652 helices in 375 s).
int main(int argc, char** argv)
{
  const char* huge = std::getenv("QMS_BENCH_HUGE");
  if(huge && std::string(huge) == "1") {
    for(int level : {1, 2, 3})
      benchmark::RegisterBenchmark(("BM_Optimizer_Dragon_Full/" + std::to_string(level) + "/2").c_str(),
                                   [level](benchmark::State& st) {
                                     optimize(st, qms_bench::subdivided_dragon(level),
                                              (std::numeric_limits<std::size_t>::max)(), 2);
                                   })->Iterations(1)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if(benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
