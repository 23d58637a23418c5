// The two smoothing variants compared (issue 5): explicit tangential relaxation (5 sweeps)
// against one implicit step solved with Eigen, both projected onto the input surface.
// Counters: minimum and mean scaled Jacobian after smoothing and the relative Hausdorff
// distance to the input.
#include "bench_support.h"

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_bench::Mesh;

namespace {

void run_smoothing(benchmark::State& state, const Mesh& input, bool global)
{
  auto no_features = CGAL::Constant_property_map<Mesh::Edge_index, bool>(false);
  const QMS::Smoothing_reference<qms_bench::K::Point_3> reference(input, no_features);
  Mesh out;
  for(auto _ : state) {
    state.PauseTiming();
    out = input;
    state.ResumeTiming();
    if(global)
      QMS::smooth_globally(out, reference);
    else
      QMS::smooth_tangentially(out, reference, CGAL::parameters::number_of_iterations(5));
  }
  const auto j = QMS::scaled_jacobian_statistics(out);
  state.counters["min_scaled_jacobian"] = j.minimum;
  state.counters["mean_scaled_jacobian"] = j.mean;
  state.counters["hausdorff_relative"] = QMS::relative_Hausdorff_distance(input, out);
  state.counters["quads"] = double(input.number_of_faces());
}

void BM_Smoothing_Smoke(benchmark::State& state)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  run_smoothing(state, m, state.range(0) != 0);
}
BENCHMARK(BM_Smoothing_Smoke)->Arg(0)->Arg(1);

void BM_Smoothing_Explicit(benchmark::State& state, const char* name)
{
  run_smoothing(state, qms_bench::shared_mesh(name), false);
}
void BM_Smoothing_Global(benchmark::State& state, const char* name)
{
  run_smoothing(state, qms_bench::shared_mesh(name), true);
}
BENCHMARK_CAPTURE(BM_Smoothing_Explicit, fertility, "fertility_3357q.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Smoothing_Global, fertility, "fertility_3357q.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Smoothing_Explicit, fandisk, "fandisk_qex_897q.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Smoothing_Global, fandisk, "fandisk_qex_897q.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Smoothing_Explicit, botijo, "botijo_miq_qex_1056q.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Smoothing_Global, botijo, "botijo_miq_qex_1056q.obj")->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
