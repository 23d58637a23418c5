// Base-complex extraction: time per quad on the shared meshes and on Catmull-Clark copies of
// the dragon (23k, 93k, 370k, 1.48M quads), to show linear growth (target <= 0.5 us/quad).
// And the optimizer's patch count of a trial-executed GP-operator: from scratch or
// incrementally (internal/patch_count.h).
#include "bench_support.h"

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/internal/patch_count.h>

#include <random>
#include <stdexcept>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_bench::Mesh;
using qms_bench::K;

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

// Trial-executes 64 GP-operators (found from random halfedges) in turn, rolled back after
// each; arg 0: nothing else (the trial's own cost), 1: the full patch count during each
// trial, 2: the incremental count on the layout of the mesh.
void run_trial_counts(benchmark::State& state, const Mesh& input)
{
  Mesh m = input;
  QMS::GP_operator_finder<Mesh> finder(m);
  std::vector<QMS::GP_operator<Mesh> > ops;
  std::vector<Mesh::Halfedge_index> hs(m.halfedges().begin(), m.halfedges().end());
  std::mt19937 rng(3);
  for(int attempt = 0; attempt < 4000 && ops.size() < 64; ++attempt) {
    const auto op = finder.find(hs[rng() % hs.size()], QMS::Atomic_operation(rng() % 3));
    if(op) ops.push_back(*op);
  }
  if(ops.empty()) throw std::runtime_error("no GP-operator found");
  QMS::internal::Patch_counter<K::Point_3> full;
  QMS::internal::Patch_layout<K::Point_3> layout;
  layout.build(m);
  QMS::internal::Incremental_patch_counter<K::Point_3> incremental;
  const int mode = int(state.range(0));
  std::size_t sum = 0, k = 0;
  for(auto _ : state) {
    const auto& op = ops[k++ % ops.size()];
    if(!finder.trial(op.steps, long(op.predicted_removed_faces), true)) throw std::runtime_error("trial failed");
    auto removed = [&](auto x) { return finder.removed_by_trial(x); };
    if(mode == 1) sum += full(m, removed);
    if(mode == 2) sum += incremental(layout, m, finder.last_trial(), removed);
    finder.rollback();
  }
  benchmark::DoNotOptimize(sum);
  state.counters["quads"] = double(m.number_of_faces());
  state.counters["patches"] = double(layout.number_of_patches());
}

void BM_TrialPatchCount_Smoke(benchmark::State& state)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  run_trial_counts(state, m);
}
BENCHMARK(BM_TrialPatchCount_Smoke)->Arg(2);

void BM_TrialPatchCount_Shared(benchmark::State& state, const char* name)
{
  run_trial_counts(state, qms_bench::shared_mesh(name));
}
BENCHMARK_CAPTURE(BM_TrialPatchCount_Shared, fertility, "fertility_3357q.off")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrialPatchCount_Shared, dragon, "dragon_qex_23157q.obj")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
