// Base-complex extraction: time per quad on the shared meshes and on Catmull-Clark copies of
// the dragon (23k, 93k, 370k, 1.48M quads), to show linear growth (target <= 0.5 us/quad).
#include "bench_support.h"

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_bench::Mesh;

namespace {

void run_base_complex(benchmark::State& state, const Mesh& mesh)
{
  std::vector<char> sep(num_edges(mesh));
  std::vector<std::size_t> patch(num_faces(mesh));
  auto sep_map = boost::make_iterator_property_map(sep.begin(), get(CGAL::edge_index, mesh));
  auto patch_map = boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, mesh));
  std::size_t patches = 0;
  for(auto _ : state) {
    patches = QMS::compute_base_complex(mesh, sep_map, patch_map).number_of_patches;
    benchmark::DoNotOptimize(patches);
  }
  const double quads = double(mesh.number_of_faces());
  state.counters["quads"] = quads;
  state.counters["patches"] = double(patches);
  state.counters["us_per_quad"] =
    benchmark::Counter(quads * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["peak_MiB"] = qms_bench::peak_memory_mib();
}

void BM_BaseComplex_Smoke(benchmark::State& state)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  run_base_complex(state, m);
}
BENCHMARK(BM_BaseComplex_Smoke);

void BM_BaseComplex_Shared(benchmark::State& state, const char* name)
{
  run_base_complex(state, qms_bench::shared_mesh(name));
}
BENCHMARK_CAPTURE(BM_BaseComplex_Shared, fertility, "fertility_3357q.off")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BaseComplex_Shared, botijo, "botijo_miq_qex_1056q.obj")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BaseComplex_Shared, joint, "joint_quadwild_5477q.obj")->Unit(benchmark::kMillisecond);

void BM_BaseComplex_Dragon(benchmark::State& state)
{
  run_base_complex(state, qms_bench::subdivided_dragon(int(state.range(0))));
}
BENCHMARK(BM_BaseComplex_Dragon)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
