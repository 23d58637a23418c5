// GP-operator search cost (median and p95 over random starts), the overhead of the BGL
// breadth-first search against a hand-rolled BFS over the same filtered state-machine graph,
// and a closing's first search one-way, goal-directed and bidirectional.
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
typedef std::chrono::steady_clock Clock;

namespace {

// Meshes are loaded once per process: benchmarks re-enter their function several times.
Mesh* shared_mesh(const std::string& name)
{
  static std::map<std::string, std::unique_ptr<Mesh> > cache;
  auto it = cache.find(name);
  if(it != cache.end()) return it->second.get();
  std::unique_ptr<Mesh> m(new Mesh);
  if(name == "torus") {
    QMS::make_quad_torus(24, 16, *m);
  } else if(name == "cube") {
    QMS::make_quad_cube(8, *m, 1);
  } else if(!QMS::read_quad_mesh(std::string(QMS_SHARED_MESHES_DIR) + "/" + name, *m)) {
    m.reset();
  }
  Mesh* p = m.get();
  cache[name] = std::move(m);
  return p;
}

struct Start
{
  halfedge_descriptor h;
  QMS::Atomic_operation op;
};

std::vector<Start> random_starts(const Mesh& m, std::size_t n, unsigned seed)
{
  std::vector<halfedge_descriptor> hs(halfedges(m).begin(), halfedges(m).end());
  std::mt19937 rng(seed);
  std::vector<Start> s;
  for(std::size_t i = 0; i < n; ++i)
    s.push_back(Start{hs[std::uniform_int_distribution<std::size_t>(0, hs.size() - 1)(rng)],
                      QMS::Atomic_operation(std::uniform_int_distribution<int>(0, 2)(rng))});
  return s;
}

double quantile(std::vector<double> v, double q)
{
  if(v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

// One iteration = one complete find() (BFS, post-evaluation, restarts, trial executions).
void find_operators(benchmark::State& state, const std::string& name)
{
  Mesh* m = shared_mesh(name);
  if(!m) { state.SkipWithError(("missing mesh " + name).c_str()); return; }
  QMS::GP_operator_finder<Mesh> finder(*m);
  const std::vector<Start> starts = random_starts(*m, 4096, 42);
  std::vector<double> us;
  std::size_t i = 0, found = 0, searches = 0;
  for(auto _ : state) {
    const Start& s = starts[i++ % starts.size()];
    const auto t0 = Clock::now();
    const auto op = finder.find(s.h, s.op);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    benchmark::DoNotOptimize(op);
    found += op ? 1 : 0;
    searches += finder.last_number_of_searches();
  }
  state.counters["median_us"] = quantile(us, 0.5);
  state.counters["p95_us"] = quantile(us, 0.95);
  state.counters["found_pct"] = 100. * double(found) / double(std::max<std::size_t>(1, us.size()));
  state.counters["bfs_per_find"] = double(searches) / double(std::max<std::size_t>(1, us.size()));
  state.counters["quads"] = double(m->number_of_faces());
}

// One iteration = the shortest cycle through one start, with boost::breadth_first_visit and
// with the hand-rolled BFS on the same start, in alternating order.
void bgl_vs_hand_rolled(benchmark::State& state, const std::string& name)
{
  Mesh* m = shared_mesh(name);
  if(!m) { state.SkipWithError(("missing mesh " + name).c_str()); return; }
  QMS::GP_operator_finder<Mesh> finder(*m);
  const std::vector<Start> starts = random_starts(*m, 4096, 7);
  std::vector<std::size_t> a, b;
  double t_bgl = 0, t_hand = 0;
  std::size_t i = 0, visited = 0, mismatches = 0;
  std::vector<double> bgl_us;
  for(auto _ : state) {
    const Start& s = starts[i++ % starts.size()];
    const std::size_t v0 = finder.graph().vertex(s.h, s.op);
    // Alternate which search runs first: the second one finds the mesh data in the cache.
    const bool bgl_first = (i % 2) == 0;
    bool fa = false, fb = false;
    double d_bgl = 0, d_hand = 0;
    for(int pass = 0; pass < 2; ++pass) {
      const auto t0 = Clock::now();
      if((pass == 0) == bgl_first) {
        fa = finder.bgl_shortest_cycle(v0, a);
        d_bgl = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
        visited += finder.last_number_of_visited_vertices();
      } else {
        fb = finder.hand_rolled_shortest_cycle(v0, b);
        d_hand = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      }
    }
    t_bgl += d_bgl;
    t_hand += d_hand;
    bgl_us.push_back(d_bgl);
    if(fa != fb || (fa && a != b)) ++mismatches;
  }
  state.counters["bgl_over_hand"] = t_hand > 0 ? t_bgl / t_hand : 0;
  state.counters["bgl_median_us"] = quantile(bgl_us, 0.5);
  state.counters["bgl_p95_us"] = quantile(bgl_us, 0.95);
  state.counters["visited_per_bfs"] = double(visited) / double(std::max<std::size_t>(1, i));
  state.counters["path_mismatches"] = double(mismatches);
}

// One iteration = the first search of one closing (an open path of 4 straight collapses
// closed back to its start, collapse cost 2) three ways: one-way Dijkstra, goal-directed
// (A*) and bidirectional, each on its own finder, in rotating order. Costs must agree.
void closing_searches(benchmark::State& state, const std::string& name)
{
  Mesh* m = shared_mesh(name);
  if(!m) { state.SkipWithError(("missing mesh " + name).c_str()); return; }
  QMS::GP_operator_finder<Mesh> one_way(*m), goal_directed(*m), both_ways(*m);
  QMS::GP_operator_finder<Mesh>* finders[3] = {&one_way, &goal_directed, &both_ways};
  for(auto* f : finders) f->set_collapse_cost(2);
  goal_directed.set_goal_directed(true);
  both_ways.set_bidirectional(true);
  std::vector<std::vector<std::size_t> > prefixes;
  for(const Start& s : random_starts(*m, 8192, 11)) {
    std::vector<std::size_t> p;
    halfedge_descriptor h = s.h;
    for(int k = 0; k < 4 && !is_border(h, *m) && !is_border(opposite(h, *m), *m); ++k) {
      p.push_back(one_way.graph().vertex(h, QMS::Atomic_operation::collapse));
      h = QMS::next_dual_halfedge(h, QMS::Turn::straight, *m);
    }
    if(p.size() == 4) prefixes.push_back(p);
  }
  if(prefixes.empty()) { state.SkipWithError("no open path"); return; }
  auto cost = [](const std::vector<std::size_t>& path) {
    std::size_t c = 0;
    for(std::size_t i = 1; i < path.size(); ++i) c += path[i] % 3 == 1 ? 3 : 1;
    return c;
  };
  double t[3] = {0, 0, 0};
  std::size_t reached[3] = {0, 0, 0}, i = 0, found = 0, mismatches = 0;
  std::vector<std::size_t> path[3];
  for(auto _ : state) {
    const std::vector<std::size_t>& p = prefixes[i % prefixes.size()];
    bool f[3];
    for(int pass = 0; pass < 3; ++pass) {
      const int k = int((i + std::size_t(pass)) % 3);
      const auto t0 = Clock::now();
      f[k] = finders[k]->bgl_closing_path(p, path[k]);
      t[k] += std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      reached[k] += finders[k]->last_number_of_visited_vertices();
    }
    ++i;
    if(f[0]) ++found;
    if(f[0] != f[1] || f[0] != f[2] || (f[0] && (cost(path[0]) != cost(path[1]) || cost(path[0]) != cost(path[2]))))
      ++mismatches;
  }
  const double n = double(std::max<std::size_t>(1, i));
  state.counters["dijkstra_us"] = t[0] / n;
  state.counters["astar_us"] = t[1] / n;
  state.counters["bidirectional_us"] = t[2] / n;
  state.counters["dijkstra_reached"] = double(reached[0]) / n;
  state.counters["astar_reached"] = double(reached[1]) / n;
  state.counters["bidirectional_reached"] = double(reached[2]) / n;
  state.counters["found_pct"] = 100. * double(found) / n;
  state.counters["cost_mismatches"] = double(mismatches);
}

} // namespace

static void BM_FindGPOperator_Smoke(benchmark::State& s) { find_operators(s, "torus"); }
static void BM_ClosingSearches_Smoke(benchmark::State& s) { closing_searches(s, "cube"); }
static void BM_ClosingSearches_Fertility(benchmark::State& s) { closing_searches(s, "fertility_3357q.off"); }
static void BM_ClosingSearches_Dragon(benchmark::State& s) { closing_searches(s, "dragon_qex_23157q.obj"); }
static void BM_BglVsHandRolledBFS_Smoke(benchmark::State& s) { bgl_vs_hand_rolled(s, "torus"); }
static void BM_FindGPOperator_ShiftedCube(benchmark::State& s) { find_operators(s, "cube"); }
static void BM_FindGPOperator_Fertility(benchmark::State& s) { find_operators(s, "fertility_3357q.off"); }
static void BM_FindGPOperator_Dragon(benchmark::State& s) { find_operators(s, "dragon_qex_23157q.obj"); }
static void BM_BglVsHandRolledBFS_Fertility(benchmark::State& s) { bgl_vs_hand_rolled(s, "fertility_3357q.off"); }
static void BM_BglVsHandRolledBFS_Dragon(benchmark::State& s) { bgl_vs_hand_rolled(s, "dragon_qex_23157q.obj"); }

BENCHMARK(BM_FindGPOperator_Smoke)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosingSearches_Smoke)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ClosingSearches_Fertility)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_ClosingSearches_Dragon)->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK(BM_BglVsHandRolledBFS_Smoke)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FindGPOperator_ShiftedCube)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FindGPOperator_Fertility)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_FindGPOperator_Dragon)->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK(BM_BglVsHandRolledBFS_Fertility)->Unit(benchmark::kMicrosecond)->Iterations(2000);
BENCHMARK(BM_BglVsHandRolledBFS_Dragon)->Unit(benchmark::kMicrosecond)->Iterations(1000);

BENCHMARK_MAIN();
