// Detection time of dual parametric lines and q-helices (issue 3): a generated torus
// (Smoke, for CI), dragon_qex_23157q and its Catmull-Clark subdivision (about 4x the quads)
// to show near-linear growth.
#include <CGAL/Quad_mesh_structure/dual_parametric_lines.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <iostream>
#include <string>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;

namespace {

const Mesh& dragon(int subdivision_steps)
{
  static Mesh meshes[3];
  static bool loaded[3] = {false, false, false};
  Mesh& m = meshes[subdivision_steps];
  if(!loaded[subdivision_steps]) {
    const std::string path = std::string(QMS_SHARED_MESHES_DIR) + "/dragon_qex_23157q.obj";
    const QMS::Mesh_check c = QMS::read_quad_mesh(path, m);
    if(!c) {
      std::cerr << "cannot read " << path << ": " << c.message << std::endl;
      std::exit(1);
    }
    if(subdivision_steps > 0)
      CGAL::Subdivision_method_3::CatmullClark_subdivision(
        m, CGAL::parameters::number_of_iterations(subdivision_steps));
    loaded[subdivision_steps] = true;
  }
  return m;
}

void run(benchmark::State& state, const Mesh& m)
{
  std::size_t helices = 0, loops = 0;
  for(auto _ : state) {
    const auto r = QMS::detect_q_helices(m);
    helices = r.helices.size();
    loops = r.pitch_zero_loops.size();
    benchmark::DoNotOptimize(helices);
  }
  state.counters["quads"] = double(num_faces(m));
  state.counters["helices"] = double(helices);
  state.counters["pitch0_loops"] = double(loops);
  // seconds per quad (printed with an SI prefix, e.g. 2.1u = 2.1 microseconds)
  state.counters["time_per_quad"] = benchmark::Counter(
    double(num_faces(m)), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_QHelices_Smoke_ShiftedTorus(benchmark::State& state)
{
  Mesh m;
  QMS::make_quad_torus(48, 32, m, 2);
  run(state, m);
}
BENCHMARK(BM_QHelices_Smoke_ShiftedTorus)->Unit(benchmark::kMillisecond);

void BM_QHelices_Dragon(benchmark::State& state) { run(state, dragon(int(state.range(0)))); }
BENCHMARK(BM_QHelices_Dragon)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_DualLines_Dragon(benchmark::State& state)
{
  const Mesh& m = dragon(int(state.range(0)));
  for(auto _ : state) {
    QMS::Dual_parametric_lines<Mesh> lines(m);
    benchmark::DoNotOptimize(lines.number_of_lines());
  }
  state.counters["quads"] = double(num_faces(m));
}
BENCHMARK(BM_DualLines_Dragon)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
