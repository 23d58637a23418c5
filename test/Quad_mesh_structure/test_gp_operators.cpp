// GP-operators (Section 2.3): the state-machine graph, the search and the execution.
#include <CGAL/Quad_mesh_structure/State_machine_graph.h>
#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/poly_chord_collapse.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <boost/graph/filtered_graph.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/graph/graph_concepts.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <cstdio>
#include <fstream>
#include <map>
#include <tuple>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Epick K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
typedef boost::graph_traits<Mesh>::vertex_descriptor vertex_descriptor;
typedef boost::graph_traits<Mesh>::edge_descriptor edge_descriptor;
typedef boost::graph_traits<Mesh>::face_descriptor face_descriptor;
typedef QMS::GP_operator_step<Mesh> Step;
typedef QMS::Atomic_operation Op;
typedef QMS::State_machine_graph<Mesh> SMG;

BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<SMG>));
BOOST_CONCEPT_ASSERT((boost::VertexListGraphConcept<SMG>));

namespace {

#if defined(__GLIBC__)
// These tests execute tens of thousands of operators, each on a fresh mesh copy with its own
// O(n) scratch arrays; glibc would return the heap top to the system after every one and
// fault it back in (most of the run time went to the kernel). Keep the heap instead.
[[maybe_unused]] const int keep_heap = (mallopt(M_TRIM_THRESHOLD, 256 << 20), mallopt(M_TOP_PAD, 64 << 20), 0);
#endif

const Op kOps[3] = {Op::shift_left, Op::collapse, Op::shift_right};

std::string mesh_path(const std::string& name) { return std::string(QMS_SHARED_MESHES_DIR) + "/" + name; }

// Loads a shared mesh; the calling test fails (not skips) when it is missing.
bool load(const std::string& name, Mesh& m)
{
  std::ifstream probe(mesh_path(name));
  if(!probe) {
    ADD_FAILURE() << "shared mesh missing: " << mesh_path(name);
    return false;
  }
  const auto check = QMS::read_quad_mesh(mesh_path(name), m);
  if(!check) {
    ADD_FAILURE() << "cannot read " << mesh_path(name) << ": " << check.message;
    return false;
  }
  return true;
}

long euler(const Mesh& m)
{
  return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
}

struct Snapshot
{
  long euler = 0;
  std::size_t faces = 0;
  std::map<std::pair<bool, unsigned>, std::size_t> singular;
};

Snapshot snapshot(const Mesh& m) { return Snapshot{euler(m), m.number_of_faces(), QMS::singular_valences(m)}; }

// Every invariant a GP-operator must keep; returns an empty string or what is broken.
std::string check_result(Mesh& m, const Snapshot& before, std::size_t removed)
{
  m.collect_garbage();
  if(!CGAL::is_valid_polygon_mesh(m)) return "invalid polygon mesh";
  for(face_descriptor f : faces(m))
    if(degree(f, m) != 4) return "not all-quad";
  std::size_t fan_total = 0;
  for(vertex_descriptor v : vertices(m)) fan_total += degree(v, m);
  if(fan_total != num_halfedges(m)) return "non-manifold vertex";
  for(edge_descriptor e : edges(m)) {
    const auto& p = m.point(source(e, m));
    const auto& q = m.point(target(e, m));
    if(CGAL::squared_distance(p, q) == 0) return "zero-length edge";
    if(source(e, m) == target(e, m)) return "loop edge";
  }
  if(euler(m) != before.euler) return "Euler characteristic changed";
  if(QMS::singular_valences(m) != before.singular) return "singular valences changed";
  if(m.number_of_faces() + removed != before.faces) return "face count differs from prediction";
  return std::string();
}

halfedge_descriptor he(const Mesh& m, std::size_t u, std::size_t v)
{
  auto r = CGAL::halfedge(Mesh::Vertex_index(u), Mesh::Vertex_index(v), m);
  EXPECT_TRUE(r.second) << "no halfedge " << u << "->" << v;
  return r.first;
}

// A dual path: segments of straight steps in one state, each entered with a turn.
struct Segment
{
  QMS::Turn turn_in;
  Op state;
  int count;
};

std::vector<Step> build_path(const Mesh& m, halfedge_descriptor h0, const std::vector<Segment>& segs)
{
  std::vector<Step> steps;
  halfedge_descriptor h = h0;
  for(std::size_t s = 0; s < segs.size(); ++s)
    for(int k = 0; k < segs[s].count; ++k) {
      if(!steps.empty())
        h = QMS::next_dual_halfedge(h, k == 0 ? segs[s].turn_in : QMS::Turn::straight, m);
      steps.push_back(Step{h, segs[s].state});
    }
  return steps;
}

// The turn from one dual halfedge to the next, or -1 if they are not consecutive.
int turn_between(const Mesh& m, halfedge_descriptor a, halfedge_descriptor b)
{
  for(QMS::Turn t : {QMS::Turn::straight, QMS::Turn::left, QMS::Turn::right})
    if(QMS::next_dual_halfedge(a, t, m) == b) return int(t);
  return -1;
}

// Whether the cyclic step sequence is a closed path accepted by the automaton of Figure 4.
bool is_automaton_cycle(const Mesh& m, const std::vector<Step>& steps)
{
  for(std::size_t i = 0; i < steps.size(); ++i) {
    const Step& a = steps[i];
    const Step& b = steps[(i + 1) % steps.size()];
    const int t = turn_between(m, a.halfedge, b.halfedge);
    if(t < 0 || !QMS::is_automaton_transition(a.operation, QMS::Turn(t), b.operation)) return false;
  }
  return true;
}

struct Connectivity
{
  std::vector<std::size_t> next, target, hface, vh, fh;
  std::vector<K::Point_3> points;
  bool operator==(const Connectivity& o) const
  {
    return next == o.next && target == o.target && hface == o.hface && vh == o.vh && fh == o.fh && points == o.points;
  }
};

// Every connectivity field, removed elements included: the strong guarantee means equality.
Connectivity connectivity(const Mesh& m)
{
  Connectivity c;
  for(std::size_t i = 0; i < m.num_halfedges(); ++i) {
    const Mesh::Halfedge_index h(i);
    c.next.push_back(std::size_t(m.next(h)));
    c.target.push_back(std::size_t(m.target(h)));
    c.hface.push_back(std::size_t(m.face(h)));
  }
  for(std::size_t i = 0; i < m.num_vertices(); ++i) {
    c.vh.push_back(std::size_t(m.halfedge(Mesh::Vertex_index(i))));
    c.points.push_back(m.point(Mesh::Vertex_index(i)));
  }
  for(std::size_t i = 0; i < m.num_faces(); ++i) c.fh.push_back(std::size_t(m.halfedge(Mesh::Face_index(i))));
  return c;
}

std::size_t number_of_patches(Mesh m)
{
  m.collect_garbage();
  auto sep = m.add_property_map<edge_descriptor, bool>("e:sep", false).first;
  auto pid = m.add_property_map<face_descriptor, std::size_t>("f:pid", 0).first;
  return QMS::compute_base_complex(m, sep, pid).number_of_patches;
}

// Torus of make_quad_torus: vertex id(i, j) = i * nv + j; face (i, j) = [id(i,j), id(i+1,j),
// id(i+1,j+1), id(i,j+1)]. The dual halfedge leaving face (i, j-1) upwards (+j) is
// id(i+1, j) -> id(i, j).
halfedge_descriptor torus_up(const Mesh& m, std::size_t nu, std::size_t nv, std::size_t i, std::size_t j)
{
  return he(m, ((i + 1) % nu) * nv + (j % nv), (i % nu) * nv + (j % nv));
}

} // namespace

// ---------------------------------------------------------------------------------------
// The graph
// ---------------------------------------------------------------------------------------

TEST(StateMachineGraph, OutEdgesFollowTheAutomaton)
{
  Mesh m;
  QMS::make_quad_torus(6, 5, m);
  SMG g(m);
  EXPECT_EQ(num_vertices(g), 3 * num_halfedges(m));
  typedef boost::filtered_graph<SMG, boost::keep_all, boost::keep_all> FG;
  BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<FG>));
  std::size_t checked = 0;
  for(auto vit = vertices(g).first; vit != vertices(g).second; ++vit) {
    const std::size_t v = *vit;
    const halfedge_descriptor h = g.dual_halfedge(v);
    ASSERT_EQ(g.vertex(h, SMG::operation(v)), v);
    std::set<std::pair<int, int> > seen;
    for(auto e : CGAL::make_range(out_edges(v, g))) {
      ASSERT_EQ(source(e, g), v);
      const std::size_t w = target(e, g);
      EXPECT_EQ(g.dual_halfedge(w), QMS::next_dual_halfedge(h, e.turn, m));
      EXPECT_TRUE(QMS::is_automaton_transition(SMG::operation(v), e.turn, SMG::operation(w)));
      seen.emplace(int(e.turn), int(SMG::operation(w)));
    }
    std::set<std::pair<int, int> > expected;
    switch(SMG::operation(v)) {
      case Op::shift_left: expected = {{0, 0}, {2, 1}}; break;
      case Op::collapse: expected = {{0, 1}, {1, 0}, {2, 2}}; break;
      case Op::shift_right: expected = {{0, 2}, {1, 1}}; break;
    }
    EXPECT_EQ(seen, expected);
    EXPECT_EQ(out_degree(v, g), expected.size());
    ++checked;
  }
  EXPECT_EQ(checked, 3 * num_halfedges(m));
  // Never step back: no transition turns the same way twice in a row.
  EXPECT_FALSE(QMS::is_automaton_transition(Op::shift_left, QMS::Turn::left, Op::shift_left));
  EXPECT_FALSE(QMS::is_automaton_transition(Op::shift_left, QMS::Turn::straight, Op::collapse));
  EXPECT_FALSE(QMS::is_automaton_transition(Op::shift_right, QMS::Turn::right, Op::collapse));
}

// In-edges (the BidirectionalGraph side, searched through boost::reverse_graph) are the
// out-edges seen from their target: the same multiset, on closed and bordered meshes.
TEST(StateMachineGraph, InEdgesAreTheOutEdgesReversed)
{
  auto check = [](const Mesh& m, const char* name) {
    SMG g(m);
    typedef boost::filtered_graph<SMG, boost::keep_all, boost::keep_all> FG;
    BOOST_CONCEPT_ASSERT((boost::BidirectionalGraphConcept<SMG>));
    BOOST_CONCEPT_ASSERT((boost::BidirectionalGraphConcept<FG>));
    typedef std::tuple<std::size_t, std::size_t, int> E;
    std::vector<E> out, in;
    for(auto vit = vertices(g).first; vit != vertices(g).second; ++vit) {
      for(auto e : CGAL::make_range(out_edges(*vit, g))) out.emplace_back(e.source, e.target, int(e.turn));
      std::size_t n = 0;
      for(auto e : CGAL::make_range(in_edges(*vit, g))) {
        EXPECT_EQ(target(e, g), *vit) << name;
        EXPECT_EQ(g.predecessor_index(*vit / 3, e.turn), e.source / 3) << name; // the table = the walk back
        in.emplace_back(e.source, e.target, int(e.turn));
        ++n;
      }
      EXPECT_EQ(in_degree(*vit, g), n) << name;
      EXPECT_EQ(degree(*vit, g), n + out_degree(*vit, g)) << name;
    }
    std::sort(out.begin(), out.end());
    std::sort(in.begin(), in.end());
    EXPECT_GT(out.size(), 0u) << name;
    EXPECT_TRUE(out == in) << name << ": " << out.size() << " out-edges, " << in.size() << " in-edges";
    // The reversed graph's out-edges are the in-edges, sources and targets swapped.
    const FG fg(g, boost::keep_all(), boost::keep_all());
    const auto rg = boost::make_reverse_graph(fg);
    std::vector<std::pair<std::size_t, std::size_t> > reversed, expected;
    for(const E& e : in) expected.emplace_back(std::get<0>(e), std::get<1>(e));
    for(auto vit = vertices(g).first; vit != vertices(g).second; ++vit)
      for(auto e : CGAL::make_range(out_edges(*vit, rg))) {
        EXPECT_EQ(boost::source(e, rg), *vit) << name;
        reversed.emplace_back(boost::target(e, rg), *vit);
      }
    std::sort(reversed.begin(), reversed.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_TRUE(reversed == expected) << name;
  };
  Mesh torus, grid;
  QMS::make_quad_torus(6, 5, torus);
  QMS::make_quad_grid(3, 4, grid);
  check(torus, "torus");
  check(grid, "grid");
  for(const char* name : {"fertility_3357q.off", "aquadom_827q_bnd.obj"}) {
    Mesh m;
    ASSERT_TRUE(load(name, m)) << name;
    check(m, name);
  }
}

TEST(StateMachineGraph, BoundaryHalfedgesHaveNoOutEdges)
{
  Mesh m;
  QMS::make_quad_grid(3, 3, m);
  SMG g(m);
  for(halfedge_descriptor h : halfedges(m)) {
    const bool dead_end = is_border(h, m) || is_border(opposite(h, m), m);
    for(Op op : kOps) EXPECT_EQ(out_degree(g.vertex(h, op), g) == 0, dead_end);
  }
}

// ---------------------------------------------------------------------------------------
// Execution on regular tori (Figure 5)
// ---------------------------------------------------------------------------------------

TEST(GPExecution, StraightCollapseLoopRemovesOneColumn)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  const Snapshot before = snapshot(m);
  QMS::GP_operator<Mesh> op;
  op.steps = build_path(m, torus_up(m, 12, 8, 3, 0), {{QMS::Turn::straight, Op::collapse, 8}});
  op.predicted_removed_faces = 8;
  ASSERT_TRUE(is_automaton_cycle(m, op.steps));
  const auto r = QMS::execute_gp_operator(m, op);
  ASSERT_TRUE(r) << QMS::to_string(r.status);
  EXPECT_EQ(r.removed_faces, 8u);
  EXPECT_EQ(check_result(m, before, 8), "");
  EXPECT_EQ(m.number_of_faces(), 88u);
}

TEST(GPExecution, StraightShiftLoopsKeepAllQuads)
{
  for(Op s : {Op::shift_left, Op::shift_right}) {
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    const Snapshot before = snapshot(m);
    QMS::GP_operator<Mesh> op;
    op.steps = build_path(m, torus_up(m, 12, 8, 3, 0), {{QMS::Turn::straight, s, 8}});
    const auto r = QMS::execute_gp_operator(m, op);
    ASSERT_TRUE(r) << QMS::to_string(r.status);
    EXPECT_EQ(check_result(m, before, 0), "");
    EXPECT_EQ(m.number_of_faces(), 96u);
  }
}

TEST(GPExecution, StaircaseColumnRemovesOneQuadPerRow)
{
  // Figure 5: up 3 collapsing, 2 shift-left steps sideways, up 1, 2 shift-right steps back,
  // up 4: one quad per row goes, as for a straight column, and no singularity appears.
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  const Snapshot before = snapshot(m);
  QMS::GP_operator<Mesh> op;
  op.steps = build_path(m, torus_up(m, 12, 8, 5, 0),
                        {{QMS::Turn::straight, Op::collapse, 3}, {QMS::Turn::left, Op::shift_left, 2},
                         {QMS::Turn::right, Op::collapse, 1}, {QMS::Turn::right, Op::shift_right, 2},
                         {QMS::Turn::left, Op::collapse, 4}});
  ASSERT_EQ(op.steps.size(), 12u);
  ASSERT_TRUE(is_automaton_cycle(m, op.steps));
  op.predicted_removed_faces = op.number_of_collapses();
  EXPECT_EQ(op.predicted_removed_faces, 8u);
  const auto r = QMS::execute_gp_operator(m, op);
  ASSERT_TRUE(r) << QMS::to_string(r.status) << " at step " << r.failed_step;
  EXPECT_EQ(check_result(m, before, 8), "");
  EXPECT_EQ(m.number_of_faces(), 88u);
  EXPECT_TRUE(QMS::singular_valences(m).empty());
}

TEST(GPExecution, AutomatonViolationsCreateValence3And5Pairs)
{
  // Straight loops whose state changes without a turn (shift-left -> collapse, collapse ->
  // shift-left): executable and all-quad, but singularities appear. The checked execution
  // refuses them and leaves the mesh untouched.
  const std::vector<std::vector<Segment> > violations = {
    {{QMS::Turn::straight, Op::shift_left, 4}, {QMS::Turn::straight, Op::collapse, 4}},
    {{QMS::Turn::straight, Op::shift_right, 3}, {QMS::Turn::straight, Op::collapse, 5}},
  };
  for(const auto& segs : violations) {
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    const Snapshot before = snapshot(m);
    QMS::GP_operator<Mesh> op;
    op.steps = build_path(m, torus_up(m, 12, 8, 2, 0), segs);
    ASSERT_FALSE(is_automaton_cycle(m, op.steps));
    op.predicted_removed_faces = op.number_of_collapses();
    const Connectivity c0 = connectivity(m);
    const auto refused = QMS::execute_gp_operator(m, op);
    EXPECT_FALSE(refused);
    EXPECT_TRUE(connectivity(m) == c0) << "refused operator changed the mesh";

    const auto r = QMS::internal::execute_steps_unchecked(m, op.steps);
    ASSERT_TRUE(r) << QMS::to_string(r.status);
    Mesh c = m;
    c.collect_garbage();
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(c));
    for(face_descriptor f : faces(c)) EXPECT_EQ(degree(f, c), 4u);
    const auto sv = QMS::singular_valences(c);
    const std::size_t v3 = sv.count({false, 3u}) ? sv.at({false, 3u}) : 0;
    const std::size_t v5 = sv.count({false, 5u}) ? sv.at({false, 5u}) : 0;
    EXPECT_GE(v3, 1u);
    EXPECT_EQ(v3, v5) << "valence-3 and valence-5 vertices come in pairs";
    EXPECT_NE(sv, before.singular);
  }
}

// ---------------------------------------------------------------------------------------
// Search: every found operator must execute and keep every invariant
// ---------------------------------------------------------------------------------------

namespace {

struct Tally
{
  std::size_t starts = 0, found = 0, restarts = 0, none = 0, excluded = 0, violations = 0;
  std::size_t steps = 0, removed = 0;
  std::map<std::string, std::size_t> problems;
  void print(const char* name) const
  {
    std::printf("[gp] %-26s starts %6zu  found %6zu  (restarts %5zu)  none %6zu  excluded %6zu  "
                "violations %zu  mean steps %.1f  mean removed %.1f\n",
                name, starts, found, restarts, none, excluded, violations,
                found ? double(steps) / double(found) : 0., found ? double(removed) / double(found) : 0.);
    for(const auto& p : problems) std::printf("[gp]     %s: %zu\n", p.first.c_str(), p.second);
  }
};

void print_statistics(const QMS::GP_search_statistics& s)
{
  std::printf("[gp]     %zu BFS for %zu calls; rejected: %zu by post-evaluation, %zu by trial execution",
              s.searches, s.calls, s.post_evaluation_rejections, s.trial_rejections);
  for(int k = 0; k < 16; ++k)
    if(s.trial_rejections_by_status[k])
      std::printf(" [%s: %zu]", QMS::to_string(QMS::GP_execution_status(k)), s.trial_rejections_by_status[k]);
  std::printf("; %zu backtracks\n", s.backtracks);
}

template <class Finder>
void try_start(Mesh& m, Finder& finder, const Snapshot& before, halfedge_descriptor h, Op op, Tally& t,
               bool execute = true)
{
  ++t.starts;
  const auto r = finder.find(h, op);
  if(!r) {
    if(finder.last_status() == QMS::GP_search_status::start_forbidden) ++t.excluded; else ++t.none;
    return;
  }
  ++t.found;
  t.steps += r->steps.size();
  t.removed += r->predicted_removed_faces;
  if(r->number_of_searches > 1) ++t.restarts;
  auto problem = [&](const std::string& what) { ++t.violations; ++t.problems[what]; };
  if(r->steps.empty() || r->steps[0].halfedge != h || r->steps[0].operation != op) problem("does not start at the start");
  if(!is_automaton_cycle(m, r->steps)) problem("violates the automaton");
  if(!execute) return;
  Mesh c = m;
  const auto res = QMS::execute_gp_operator(c, *r);
  if(!res) { problem(std::string("execution failed: ") + QMS::to_string(res.status)); return; }
  if(res.removed_faces != r->predicted_removed_faces) problem("removed faces differ from prediction");
  const std::string bad = check_result(c, before, r->predicted_removed_faces);
  if(!bad.empty()) problem(bad);
}

void exhaustive(Mesh& m, const char* name, Tally& t)
{
  const Snapshot before = snapshot(m);
  const Connectivity c0 = connectivity(m);
  QMS::GP_operator_finder<Mesh> finder(m);
  std::vector<halfedge_descriptor> hs(halfedges(m).begin(), halfedges(m).end());
  for(halfedge_descriptor h : hs)
    for(Op op : kOps) try_start(m, finder, before, h, op, t);
  EXPECT_TRUE(connectivity(m) == c0) << name << ": searching changed the mesh";
  t.print(name);
  print_statistics(finder.statistics());
  EXPECT_EQ(t.violations, 0u) << name;
}

void random_starts(Mesh& m, const char* name, std::size_t n, unsigned seed, Tally& t)
{
  const Snapshot before = snapshot(m);
  const Connectivity c0 = connectivity(m);
  QMS::GP_operator_finder<Mesh> finder(m);
  std::vector<halfedge_descriptor> hs(halfedges(m).begin(), halfedges(m).end());
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, hs.size() - 1);
  std::uniform_int_distribution<int> state(0, 2);
  for(std::size_t i = 0; i < n; ++i) try_start(m, finder, before, hs[pick(rng)], kOps[state(rng)], t);
  EXPECT_TRUE(connectivity(m) == c0) << name << ": searching changed the mesh";
  t.print(name);
  print_statistics(finder.statistics());
  EXPECT_EQ(t.violations, 0u) << name;
}

} // namespace

TEST(GPSearch, EveryStartOnGeneratedMeshes)
{
  {
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    Tally t;
    exhaustive(m, "torus 12x8", t);
    // On a regular torus every start closes: straight loops or detours of shifts.
    EXPECT_EQ(t.found, t.starts);
  }
  {
    Mesh m;
    QMS::make_quad_torus(9, 7, m, 2);
    Tally t;
    exhaustive(m, "torus 9x7 shift 2", t);
    EXPECT_GT(t.found, 0u);
  }
  {
    Mesh m;
    QMS::make_quad_grid(6, 5, m);
    Tally t;
    exhaustive(m, "grid 6x5", t);
    EXPECT_EQ(t.found, 0u) << "a planar grid has no closed dual path";
  }
  {
    Mesh m;
    QMS::make_quad_cube(4, m);
    Tally t;
    exhaustive(m, "cube 4", t);
    EXPECT_GT(t.found, t.starts / 2);
  }
  {
    Mesh m;
    QMS::make_quad_cube(6, m, 1);
    Tally t;
    exhaustive(m, "cube 6 band shift 1", t);
    EXPECT_GT(t.found, 0u);
  }
}

TEST(GPSearch, RegularTorusFindsOneColumnOrOneRing)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  QMS::GP_operator_finder<Mesh> finder(m);
  // Collapse start going up: the shortest cycle is the straight column of 8 collapses.
  const auto op = finder.find(torus_up(m, 12, 8, 4, 3), Op::collapse);
  ASSERT_TRUE(op);
  EXPECT_EQ(op->steps.size(), 8u);
  EXPECT_EQ(op->predicted_removed_faces, 8u);
  EXPECT_EQ(op->number_of_searches, 1u);
  const auto sl = finder.find(torus_up(m, 12, 8, 4, 3), Op::shift_left);
  ASSERT_TRUE(sl);
  EXPECT_EQ(sl->steps.size(), 8u);
  EXPECT_EQ(sl->predicted_removed_faces, 0u);
}

TEST(GPSearch, EveryStartOnDuck)
{
  Mesh m;
  if(!load("duck_miq8_qex_267q.obj", m)) return;
  Tally t;
  exhaustive(m, "duck_miq8_qex_267q", t);
  EXPECT_GT(t.found, t.starts / 4);
}

TEST(GPSearch, EveryStartOnFandisk)
{
  Mesh m;
  if(!load("fandisk_qex_897q.obj", m)) return;
  Tally t;
  exhaustive(m, "fandisk_qex_897q", t);
  EXPECT_GT(t.found, t.starts / 4);
}

TEST(GPSearch, RandomStartsOnFertility)
{
  Mesh m;
  if(!load("fertility_3357q.off", m)) return;
  Tally t;
  random_starts(m, "fertility_3357q", 3000, 20110401u, t);
  EXPECT_GT(t.found, t.starts / 4);
}

TEST(GPSearch, RandomStartsOnBotijo)
{
  Mesh m;
  if(!load("botijo_miq_qex_1056q.obj", m)) return;
  Tally t;
  random_starts(m, "botijo_miq_qex_1056q", 2000, 7u, t);
  EXPECT_GT(t.found, t.starts / 10);
}

TEST(GPSearch, RandomStartsOnHalftunnel)
{
  Mesh m;
  if(!load("halftunnel_784q_bnd.off", m)) return;
  Tally t;
  random_starts(m, "halftunnel_784q_bnd", 2000, 11u, t);
  EXPECT_GT(t.found, 0u);
}

TEST(GPSearch, SequencesOfOperatorsOnFertility)
{
  // Link-condition failures show up on thin handles after many collapses (notes): apply
  // operators one after the other and check the whole mesh after each.
  Mesh m;
  if(!load("fertility_3357q.off", m)) return;
  std::mt19937 rng(3);
  std::size_t applied = 0, attempts = 0, link = 0, rejected = 0;
  const std::size_t target = 400;
  while(applied < target && attempts < 3000) {
    ++attempts;
    const Snapshot before = snapshot(m);
    std::vector<halfedge_descriptor> hs(halfedges(m).begin(), halfedges(m).end());
    QMS::GP_operator_finder<Mesh> finder(m);
    const halfedge_descriptor h = hs[std::uniform_int_distribution<std::size_t>(0, hs.size() - 1)(rng)];
    const auto op = finder.find(h, kOps[std::uniform_int_distribution<int>(0, 2)(rng)]);
    link += finder.statistics().trial_rejections_by_status[int(QMS::GP_execution_status::link_condition)];
    rejected += finder.statistics().trial_rejections;
    if(!op) continue;
    ASSERT_TRUE(is_automaton_cycle(m, op->steps));
    const auto r = finder.execute(*op);
    ASSERT_TRUE(r) << "operator " << applied << ": " << QMS::to_string(r.status);
    ASSERT_EQ(check_result(m, before, op->predicted_removed_faces), "") << "after operator " << applied;
    ++applied;
  }
  std::printf("[gp] fertility sequence: %zu operators applied in %zu attempts, %zu quads left; "
              "%zu trial rejections, %zu of them link condition\n",
              applied, attempts, std::size_t(m.number_of_faces()), rejected, link);
  EXPECT_GE(applied, 200u) << "the sequence should run deep into thin handles";
}

// ---------------------------------------------------------------------------------------
// Cube with a shifted side band (Figure 1(b)): a straight shift ring untwists the helix
// ---------------------------------------------------------------------------------------

TEST(GPExecution, ShiftRingAroundBandRowGivesTheSixPatchCube)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  const Snapshot before = snapshot(m);
  ASSERT_EQ(before.faces, 384u);
  const std::size_t patches_before = number_of_patches(m);
  EXPECT_GT(patches_before, 6u);
  auto is_band_face = [&](face_descriptor f) {
    double zmin = 1e9, zmax = -1e9;
    for(vertex_descriptor v : vertices_around_face(halfedge(f, m), m)) {
      zmin = (std::min)(zmin, m.point(v).z());
      zmax = (std::max)(zmax, m.point(v).z());
    }
    return zmax > zmin;
  };
  // Band rows: straight dual loops of 32 band faces crossing non-horizontal edges.
  std::set<std::size_t> seen_rings;
  std::size_t rings = 0, sr_six = 0, sl_six = 0;
  std::map<std::size_t, std::size_t> patch_histogram;
  for(halfedge_descriptor h : halfedges(m)) {
    if(is_border(h, m) || m.point(source(h, m)).z() == m.point(target(h, m)).z()) continue;
    const auto loop = QMS::poly_chord(m, h);
    if(loop.size() != 32) continue;
    bool band = true;
    for(halfedge_descriptor x : loop) band = band && is_band_face(face(x, m));
    if(!band || !seen_rings.insert(std::size_t(*std::min_element(loop.begin(), loop.end()))).second) continue;
    ++rings;
    for(Op s : {Op::shift_left, Op::shift_right}) {
      Mesh c = m;
      QMS::GP_operator<Mesh> op;
      for(halfedge_descriptor x : loop) op.steps.push_back(Step{x, s});
      const auto r = QMS::execute_gp_operator(c, op);
      ASSERT_TRUE(r) << QMS::to_string(r.status);
      ASSERT_EQ(check_result(c, before, 0), "");
      const std::size_t p = number_of_patches(c);
      ++patch_histogram[p];
      if(p == 6) ++(s == Op::shift_right ? sr_six : sl_six);
    }
  }
  EXPECT_EQ(rings, 16u) << "8 band rows, walked both ways";
  std::printf("[gp] cube 8 band shift 1: %zu patches before; shift rings give", patches_before);
  for(const auto& p : patch_histogram) std::printf(" %zu patches x%zu", p.first, p.second);
  std::printf("; 6-patch cube from %zu shift-right and %zu shift-left rings\n", sr_six, sl_six);
  EXPECT_GT(sr_six, 0u);
}

// ---------------------------------------------------------------------------------------
// Strong guarantee
// ---------------------------------------------------------------------------------------

TEST(GPExecution, RefusedOperatorsLeaveTheMeshUntouched)
{
  {
    // Shifting the same edge twice is not realizable: the second step's halfedge is no
    // longer in the face the walker stands in.
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    const Connectivity c0 = connectivity(m);
    QMS::GP_operator<Mesh> op;
    const halfedge_descriptor h = torus_up(m, 12, 8, 1, 1);
    op.steps = {Step{h, Op::shift_left}, Step{h, Op::shift_left}};
    const auto r = QMS::execute_gp_operator(m, op);
    EXPECT_EQ(r.status, QMS::GP_execution_status::not_realizable);
    EXPECT_EQ(r.failed_step, 1u);
    EXPECT_TRUE(connectivity(m) == c0);
  }
  {
    // Collapsing a column of a 3-column torus leaves two columns glued twice to each other:
    // the link condition fails at the last collapses and nothing may change.
    Mesh m;
    QMS::make_quad_torus(3, 4, m);
    const Connectivity c0 = connectivity(m);
    QMS::GP_operator<Mesh> op;
    op.steps = build_path(m, torus_up(m, 3, 4, 0, 0), {{QMS::Turn::straight, Op::collapse, 4}});
    op.predicted_removed_faces = 4;
    const auto r = QMS::execute_gp_operator(m, op);
    EXPECT_FALSE(r);
    EXPECT_EQ(r.status, QMS::GP_execution_status::link_condition) << QMS::to_string(r.status);
    EXPECT_TRUE(connectivity(m) == c0);
    // And the search never offers it.
    QMS::GP_operator_finder<Mesh> finder(m);
    const auto found = finder.find(torus_up(m, 3, 4, 0, 0), Op::collapse);
    if(found) {
      Mesh c = m;
      const auto e = QMS::execute_gp_operator(c, *found);
      EXPECT_TRUE(e) << QMS::to_string(e.status);
    }
    EXPECT_TRUE(connectivity(m) == c0);
  }
  {
    // A wrong prediction is refused too.
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    const Connectivity c0 = connectivity(m);
    QMS::GP_operator<Mesh> op;
    op.steps = build_path(m, torus_up(m, 12, 8, 3, 0), {{QMS::Turn::straight, Op::collapse, 8}});
    op.predicted_removed_faces = 7;
    EXPECT_EQ(QMS::execute_gp_operator(m, op).status, QMS::GP_execution_status::wrong_face_count);
    EXPECT_TRUE(connectivity(m) == c0);
  }
}

// ---------------------------------------------------------------------------------------
// Forbidden operations: features, frozen elements, singularity merges
// ---------------------------------------------------------------------------------------

TEST(GPSearch, FeatureEdgesAreNeverShiftedNorFeatureLinesMerged)
{
  Mesh m;
  if(!load("fandisk_qex_897q.obj", m)) return;
  auto feature = m.add_property_map<edge_descriptor, bool>("e:feature", false).first;
  std::size_t nfeat = 0;
  for(edge_descriptor e : edges(m)) {
    const halfedge_descriptor h = halfedge(e, m);
    if(is_border(e, m)) continue;
    const auto n0 = CGAL::Polygon_mesh_processing::compute_face_normal(face(h, m), m);
    const auto n1 = CGAL::Polygon_mesh_processing::compute_face_normal(face(opposite(h, m), m), m);
    if(n0 * n1 < std::cos(40. * CGAL_PI / 180.)) { put(feature, e, true); ++nfeat; }
  }
  ASSERT_GT(nfeat, 50u);
  std::vector<char> on_feature(m.num_vertices(), 0);
  for(edge_descriptor e : edges(m))
    if(get(feature, e)) on_feature[std::size_t(source(e, m))] = on_feature[std::size_t(target(e, m))] = 1;

  const auto np = QMS::parameters::edge_is_feature_map(feature);
  QMS::GP_operator_finder<Mesh> finder(m, np);
  const Snapshot before = snapshot(m);
  std::vector<halfedge_descriptor> hs(halfedges(m).begin(), halfedges(m).end());
  std::mt19937 rng(5);
  std::size_t found = 0, excluded = 0, bad = 0;
  for(int i = 0; i < 1500; ++i) {
    const halfedge_descriptor h = hs[std::uniform_int_distribution<std::size_t>(0, hs.size() - 1)(rng)];
    const Op op = kOps[i % 3];
    const auto r = finder.find(h, op);
    if(op != Op::collapse && get(feature, edge(h, m))) {
      EXPECT_FALSE(r) << "a shift of a feature edge was accepted as start";
      ++excluded;
    }
    if(!r) continue;
    ++found;
    for(const Step& s : r->steps) {
      const edge_descriptor e = edge(s.halfedge, m);
      if(s.operation != Op::collapse && get(feature, e)) ++bad;
      if(s.operation == Op::collapse && !get(feature, e) && on_feature[std::size_t(source(s.halfedge, m))] &&
         on_feature[std::size_t(target(s.halfedge, m))])
        ++bad;
    }
    Mesh c = m;
    auto cfeature = c.property_map<edge_descriptor, bool>("e:feature").first;
    const auto res = QMS::execute_gp_operator(c, *r, QMS::parameters::edge_is_feature_map(cfeature));
    ASSERT_TRUE(res) << QMS::to_string(res.status);
    ASSERT_EQ(check_result(c, before, r->predicted_removed_faces), "");
  }
  std::printf("[gp] fandisk with %zu feature edges: %zu of 1500 starts found an operator, %zu feature-shift starts refused\n",
              nfeat, found, excluded);
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(found, 300u);
  EXPECT_GT(excluded, 0u);
}

TEST(GPSearch, FrozenEdgesAndVerticesAreNeverTouched)
{
  Mesh m;
  if(!load("duck_miq8_qex_267q.obj", m)) return;
  auto frozen_e = m.add_property_map<edge_descriptor, bool>("e:frozen", false).first;
  auto frozen_v = m.add_property_map<vertex_descriptor, bool>("v:frozen", false).first;
  std::mt19937 rng(9);
  for(edge_descriptor e : edges(m)) put(frozen_e, e, std::uniform_int_distribution<int>(0, 9)(rng) == 0);
  for(vertex_descriptor v : vertices(m)) put(frozen_v, v, std::uniform_int_distribution<int>(0, 19)(rng) == 0);
  const auto np = QMS::parameters::edge_is_frozen_map(frozen_e, CGAL::parameters::vertex_is_constrained_map(frozen_v));
  QMS::GP_operator_finder<Mesh> finder(m, np);
  const Snapshot before = snapshot(m);
  std::size_t found = 0, bad = 0;
  for(halfedge_descriptor h : halfedges(m))
    for(Op op : kOps) {
      const auto r = finder.find(h, op);
      if(!r) continue;
      ++found;
      for(const Step& s : r->steps) {
        if(get(frozen_e, edge(s.halfedge, m))) ++bad;
        if(get(frozen_v, source(s.halfedge, m)) || get(frozen_v, target(s.halfedge, m))) ++bad;
      }
      if(found % 7 != 0) continue; // executing a sample keeps the test fast; all are trial-executed
      Mesh c = m;
      const auto res = QMS::execute_gp_operator(c, *r, np);
      ASSERT_TRUE(res) << QMS::to_string(res.status);
      // Frozen vertices keep position and valence (indices are stable before collect_garbage).
      for(vertex_descriptor v : vertices(m))
        if(get(frozen_v, v)) {
          ASSERT_FALSE(c.is_removed(v));
          EXPECT_EQ(c.point(v), m.point(v));
          EXPECT_EQ(degree(v, c), degree(v, m));
        }
      ASSERT_EQ(check_result(c, before, r->predicted_removed_faces), "");
    }
  std::printf("[gp] duck with frozen edges/vertices: %zu operators found\n", found);
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(found, 100u);
}

TEST(GPSearch, SingularityMergesOnlyWhenAllowed)
{
  Mesh m;
  if(!load("duck_miq8_qex_267q.obj", m)) return;
  const Snapshot before = snapshot(m);
  QMS::GP_operator_finder<Mesh> strict(m);
  QMS::GP_operator_finder<Mesh> lax(m, QMS::parameters::allow_singularity_merges(true));
  std::size_t found_strict = 0, found_lax = 0, merged = 0;
  for(halfedge_descriptor h : halfedges(m)) {
    const bool direct = QMS::is_singular_vertex(source(h, m), m) && QMS::is_singular_vertex(target(h, m), m);
    if(direct && !is_border(h, m)) EXPECT_FALSE(strict.is_allowed(h, Op::collapse));
    if(strict.find(h, Op::collapse)) ++found_strict;
    const auto r = lax.find(h, Op::collapse);
    if(!r) continue;
    ++found_lax;
    Mesh c = m;
    const auto res = QMS::execute_gp_operator(c, *r, QMS::parameters::allow_singularity_merges(true));
    ASSERT_TRUE(res) << QMS::to_string(res.status);
    c.collect_garbage();
    ASSERT_TRUE(CGAL::is_valid_polygon_mesh(c));
    for(face_descriptor f : faces(c)) ASSERT_EQ(degree(f, c), 4u);
    ASSERT_EQ(euler(c), before.euler);
    if(QMS::singular_valences(c) != before.singular) ++merged;
  }
  std::printf("[gp] duck collapse starts: %zu operators without, %zu with singularity merges (%zu merged)\n",
              found_strict, found_lax, merged);
  EXPECT_GE(found_lax, found_strict);
  EXPECT_GT(merged, 0u);
}

// ---------------------------------------------------------------------------------------
// Closing an open path (Section 2.5, step 4)
// ---------------------------------------------------------------------------------------

TEST(GPSearch, ClosingAnOpenPath)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  const Snapshot before = snapshot(m);
  QMS::GP_operator_finder<Mesh> finder(m);
  const std::vector<Step> D = build_path(m, torus_up(m, 12, 8, 4, 0), {{QMS::Turn::straight, Op::shift_right, 3}});
  {
    const auto op = finder.close(D, std::vector<Step>());
    ASSERT_TRUE(op);
    ASSERT_GE(op->steps.size(), D.size());
    for(std::size_t i = 0; i < D.size(); ++i) {
      EXPECT_EQ(op->steps[i].halfedge, D[i].halfedge);
      EXPECT_EQ(op->steps[i].operation, D[i].operation);
    }
    EXPECT_TRUE(is_automaton_cycle(m, op->steps));
    EXPECT_EQ(op->steps.size(), 8u) << "the rest of the straight shift ring is the shortest closure";
    Mesh c = m;
    ASSERT_TRUE(QMS::execute_gp_operator(c, *op));
    EXPECT_EQ(check_result(c, before, op->predicted_removed_faces), "");
  }
  {
    // Forbid the straight continuation: the closure must detour and never use a forbidden step.
    const std::vector<Step> rest = build_path(m, D.back().halfedge, {{QMS::Turn::straight, Op::shift_right, 6}});
    const std::vector<Step> forbidden(rest.begin() + 1, rest.end());
    const auto op = finder.close(D, forbidden);
    ASSERT_TRUE(op) << "status " << int(finder.last_status());
    for(const Step& s : op->steps)
      for(const Step& f : forbidden)
        EXPECT_FALSE(s.halfedge == f.halfedge && s.operation == f.operation);
    EXPECT_TRUE(is_automaton_cycle(m, op->steps));
    Mesh c = m;
    ASSERT_TRUE(QMS::execute_gp_operator(c, *op));
    EXPECT_EQ(check_result(c, before, op->predicted_removed_faces), "");
  }
  {
    // Not a path of the graph: a shift-left step followed by a left turn.
    std::vector<Step> bad = {D[0], Step{QMS::next_dual_halfedge(D[0].halfedge, QMS::Turn::left, m), Op::shift_left}};
    bad[0].operation = Op::shift_left;
    EXPECT_FALSE(finder.close(bad, std::vector<Step>()));
    EXPECT_EQ(finder.last_status(), QMS::GP_search_status::invalid_prefix);
  }
}

TEST(GPSearch, ClosingPartialBandRingsOnTheShiftedCube)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  const Snapshot before = snapshot(m);
  QMS::GP_operator_finder<Mesh> finder(m);
  std::size_t closed = 0, tried = 0;
  for(halfedge_descriptor h : halfedges(m)) {
    if(is_border(h, m) || m.point(source(h, m)).z() == m.point(target(h, m)).z()) continue;
    const auto loop = QMS::poly_chord(m, h);
    if(loop.size() != 32 || tried >= 24) continue;
    ++tried;
    std::vector<Step> D;
    for(std::size_t i = 0; i < 6; ++i) D.push_back(Step{loop[i], Op::shift_right});
    const auto op = finder.close(D, std::vector<Step>());
    if(!op) continue;
    ++closed;
    EXPECT_TRUE(is_automaton_cycle(m, op->steps));
    Mesh c = m;
    const auto r = QMS::execute_gp_operator(c, *op);
    ASSERT_TRUE(r) << QMS::to_string(r.status);
    EXPECT_EQ(check_result(c, before, op->predicted_removed_faces), "");
  }
  std::printf("[gp] shifted cube: %zu of %zu partial band rings closed\n", closed, tried);
  EXPECT_GT(closed, 0u);
}

// forbid_shifts_in_closings() once must close every open path as passing the same shifts,
// minus the path's own halfedges, to each close() does (the optimizer's helix columns).
TEST(GPSearch, SharedForbiddenShiftsCloseAsForbiddenSteps)
{
  Mesh m;
  if(!load("fertility_3357q.off", m)) return;
  std::vector<halfedge_descriptor> hs;
  for(halfedge_descriptor h : halfedges(m)) hs.push_back(h);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, hs.size() - 1);
  QMS::GP_operator_finder<Mesh> per_call(m), shared(m), unconstrained(m);
  std::size_t found = 0, compared = 0, changed = 0;
  for(int round = 0; round < 3; ++round) {
    std::vector<halfedge_descriptor> forbidden_halfedges;
    for(int i = 0; i < 2000; ++i) forbidden_halfedges.push_back(hs[pick(rng)]);
    std::vector<std::vector<Step> > paths;
    for(int i = 0; i < 30; ++i) {
      paths.push_back(build_path(m, hs[pick(rng)], {{QMS::Turn::straight, i % 2 ? Op::shift_left : Op::shift_right, 4}}));
      // Some paths run over forbidden halfedges: close() must lift those for its own path.
      if(i % 3 == 0)
        for(const Step& s : paths.back()) forbidden_halfedges.push_back(s.halfedge);
    }
    shared.forbid_shifts_in_closings(forbidden_halfedges);
    for(const auto& D : paths) {
      std::vector<Step> forbidden;
      for(halfedge_descriptor h : forbidden_halfedges) {
        bool own = false;
        for(const Step& s : D) own = own || s.halfedge == h;
        if(own) continue;
        forbidden.push_back(Step{h, Op::shift_left});
        forbidden.push_back(Step{h, Op::shift_right});
      }
      const auto a = per_call.close(D, forbidden);
      const auto b = shared.close(D, std::vector<Step>());
      const auto c = unconstrained.close(D, std::vector<Step>());
      if(bool(c) != bool(b) || (c && c->steps.size() != b->steps.size())) ++changed;
      ++compared;
      ASSERT_EQ(bool(a), bool(b));
      EXPECT_EQ(per_call.last_status(), shared.last_status());
      if(!a) continue;
      ++found;
      ASSERT_EQ(a->steps.size(), b->steps.size());
      for(std::size_t i = 0; i < a->steps.size(); ++i) {
        EXPECT_EQ(a->steps[i].halfedge, b->steps[i].halfedge);
        EXPECT_EQ(a->steps[i].operation, b->steps[i].operation);
      }
    }
  }
  // Lifted: the same closings as a finder that never forbade anything.
  shared.forbid_shifts_in_closings(std::vector<halfedge_descriptor>());
  QMS::GP_operator_finder<Mesh> fresh(m);
  for(int i = 0; i < 20; ++i) {
    const auto D = build_path(m, hs[pick(rng)], {{QMS::Turn::straight, Op::shift_right, 4}});
    const auto a = fresh.close(D, std::vector<Step>());
    const auto b = shared.close(D, std::vector<Step>());
    ASSERT_EQ(bool(a), bool(b));
    if(a) EXPECT_EQ(a->steps.size(), b->steps.size());
  }
  std::printf("[gp] shared forbidden shifts: %zu of %zu closings found, all equal; %zu differ from the unconstrained ones\n",
              found, compared, changed);
  EXPECT_GT(found, 10u);
  EXPECT_GT(changed, 5u); // the forbidden shifts matter
}

// Goal-directed (A*) closing finds cycles as cheap as Dijkstra's, and valid GP-operators.
// The hand-rolled breadth-first search (the benchmark's baseline for BGL's overhead) is an
// independent implementation of the same search: both must find the same shortest cycles.
TEST(GPSearch, BglBreadthFirstSearchAgreesWithTheHandRolledOne)
{
  Mesh m;
  if(!load("fertility_3357q.off", m)) return;
  std::vector<halfedge_descriptor> hs;
  for(halfedge_descriptor h : halfedges(m))
    if(!is_border(h, m)) hs.push_back(h);
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, hs.size() - 1);
  QMS::GP_operator_finder<Mesh> finder(m);
  std::size_t found = 0;
  for(int i = 0; i < 200; ++i) {
    const std::size_t v0 = finder.graph().vertex(hs[pick(rng)], i % 3 == 0 ? Op::collapse : (i % 3 == 1 ? Op::shift_left : Op::shift_right));
    std::vector<std::size_t> a, b;
    const bool fa = finder.bgl_shortest_cycle(v0, a);
    const bool fb = finder.hand_rolled_shortest_cycle(v0, b);
    ASSERT_EQ(fa, fb) << "start " << i;
    EXPECT_EQ(a, b) << "start " << i;
    found += fa ? 1 : 0;
  }
  EXPECT_GT(found, 100u) << "most starts close on fertility";
}

TEST(GPSearch, GoalDirectedClosingsCostWhatDijkstrasCost)
{
  Mesh m;
  if(!load("fertility_3357q.off", m)) return;
  const Snapshot before = snapshot(m);
  std::vector<halfedge_descriptor> hs;
  for(halfedge_descriptor h : halfedges(m)) hs.push_back(h);
  std::mt19937 rng(5);
  std::uniform_int_distribution<std::size_t> pick(0, hs.size() - 1);
  QMS::GP_operator_finder<Mesh> dijkstra(m), astar(m);
  dijkstra.set_collapse_cost(2);
  astar.set_collapse_cost(2);
  astar.set_goal_directed(true);
  auto cost = [](const QMS::GP_operator<Mesh>& op, std::size_t from) {
    std::size_t c = 0;
    for(std::size_t i = from; i < op.steps.size(); ++i) c += op.steps[i].operation == Op::collapse ? 3 : 1;
    return c;
  };
  std::size_t compared = 0, executed = 0;
  for(int i = 0; i < 60; ++i) {
    const auto D = build_path(m, hs[pick(rng)], {{QMS::Turn::straight, i % 2 ? Op::shift_left : Op::shift_right, 3}});
    const auto a = dijkstra.close(D, std::vector<Step>());
    const auto b = astar.close(D, std::vector<Step>());
    if(a && b && a->number_of_searches == 1 && b->number_of_searches == 1) {
      ++compared; // the cheapest closing either way
      EXPECT_EQ(cost(*a, D.size()), cost(*b, D.size()));
    }
    if(b) {
      EXPECT_TRUE(is_automaton_cycle(m, b->steps));
      Mesh c = m;
      const auto r = QMS::execute_gp_operator(c, *b);
      ASSERT_TRUE(r) << QMS::to_string(r.status);
      EXPECT_EQ(check_result(c, before, b->predicted_removed_faces), "");
      ++executed;
    }
  }
  std::printf("[gp] goal-directed closings: %zu executed, %zu costs compared\n", executed, compared);
  EXPECT_GT(compared, 20u);
}

// Bidirectional closings and cycles cost what one-way Dijkstra's cost, and are valid
// GP-operators, on closed and bordered real meshes.
TEST(GPSearch, BidirectionalClosingsCostWhatDijkstrasCost)
{
  auto cost = [](const QMS::GP_operator<Mesh>& op, std::size_t from) {
    std::size_t c = 0;
    for(std::size_t i = from; i < op.steps.size(); ++i) c += op.steps[i].operation == Op::collapse ? 3 : 1;
    return c;
  };
  for(const char* name : {"fertility_3357q.off", "aquadom_827q_bnd.obj", "botijo_miq_qex_1056q.obj"}) {
    Mesh m;
    ASSERT_TRUE(load(name, m)) << name;
    const Snapshot before = snapshot(m);
    std::vector<halfedge_descriptor> hs;
    for(halfedge_descriptor h : halfedges(m))
      if(!is_border(h, m) && !is_border(opposite(h, m), m)) hs.push_back(h);
    std::mt19937 rng(11);
    std::uniform_int_distribution<std::size_t> pick(0, hs.size() - 1);
    QMS::GP_operator_finder<Mesh> one_way(m), both_ways(m);
    one_way.set_collapse_cost(2);
    both_ways.set_collapse_cost(2);
    both_ways.set_bidirectional(true);
    auto interior = [&](const std::vector<Step>& D) { return !D.empty(); };
    // build_path() without walking off a border: empty if the straight path meets one.
    auto straight_path = [&](halfedge_descriptor h, Op op, int n) {
      std::vector<Step> D;
      for(int k = 0; k < n; ++k) {
        if(is_border(h, m) || is_border(opposite(h, m), m)) return std::vector<Step>();
        D.push_back(Step{h, op});
        if(k + 1 < n) h = QMS::next_dual_halfedge(h, QMS::Turn::straight, m);
      }
      return D;
    };
    std::size_t compared = 0, executed = 0, fewer = 0;
    for(int i = 0; i < 60; ++i) {
      const Op op = i % 3 == 0 ? Op::collapse : i % 3 == 1 ? Op::shift_left : Op::shift_right;
      const auto D = straight_path(hs[pick(rng)], op, 3);
      if(!interior(D)) continue;
      const auto a = one_way.close(D, std::vector<Step>());
      const auto b = both_ways.close(D, std::vector<Step>());
      if(a && b && a->number_of_searches == 1 && b->number_of_searches == 1) {
        ++compared; // the cheapest closing either way
        EXPECT_EQ(cost(*a, D.size()), cost(*b, D.size())) << name << " path " << i;
      }
      if(b) {
        EXPECT_TRUE(is_automaton_cycle(m, b->steps)) << name;
        for(std::size_t k = 0; k < D.size(); ++k) {
          EXPECT_EQ(b->steps[k].halfedge, D[k].halfedge) << name;
          EXPECT_EQ(b->steps[k].operation, D[k].operation) << name;
        }
        Mesh c = m;
        const auto r = QMS::execute_gp_operator(c, *b);
        ASSERT_TRUE(r) << name << ": " << QMS::to_string(r.status);
        EXPECT_EQ(check_result(c, before, b->predicted_removed_faces), "") << name;
        ++executed;
      }
    }
    // Cycles through one start (find(): the search's source is its goal) cost the same too.
    std::size_t cycles = 0;
    for(int i = 0; i < 60; ++i) {
      const halfedge_descriptor h = hs[pick(rng)];
      const Op op = i % 3 == 0 ? Op::collapse : i % 3 == 1 ? Op::shift_left : Op::shift_right;
      const auto a = one_way.find(h, op);
      const auto b = both_ways.find(h, op);
      if(a && b && a->number_of_searches == 1 && b->number_of_searches == 1) {
        ++cycles;
        EXPECT_EQ(cost(*a, 0), cost(*b, 0)) << name << " start " << i;
      }
      if(b) {
        EXPECT_TRUE(is_automaton_cycle(m, b->steps)) << name;
        EXPECT_EQ(b->steps.front().halfedge, h) << name;
        EXPECT_EQ(b->steps.front().operation, op) << name;
        Mesh c = m;
        const auto r = QMS::execute_gp_operator(c, *b);
        ASSERT_TRUE(r) << name << ": " << QMS::to_string(r.status);
        EXPECT_EQ(check_result(c, before, b->predicted_removed_faces), "") << name;
      }
    }
    EXPECT_GE(cycles, 15u) << name;
    // Fewer vertices reached: the same random cycles, searched both ways.
    QMS::GP_operator_finder<Mesh> cyc_one(m), cyc_both(m);
    cyc_one.set_collapse_cost(2);
    cyc_both.set_collapse_cost(2);
    cyc_both.set_bidirectional(true);
    std::size_t reached_one = 0, reached_both = 0;
    for(int i = 0; i < 40; ++i) {
      const auto D = straight_path(hs[pick(rng)], Op::collapse, 4);
      if(!interior(D)) continue;
      std::vector<std::size_t> prefix;
      for(const Step& s : D) prefix.push_back(cyc_one.graph().vertex(s.halfedge, s.operation));
      std::vector<std::size_t> p1, p2;
      const bool f1 = cyc_one.bgl_closing_path(prefix, p1);
      reached_one += cyc_one.last_number_of_visited_vertices();
      const bool f2 = cyc_both.bgl_closing_path(prefix, p2);
      reached_both += cyc_both.last_number_of_visited_vertices();
      EXPECT_EQ(f1, f2) << name;
      if(f1 && f2) ++fewer;
    }
    std::printf("[gp] %s: bidirectional closings: %zu executed, %zu costs compared, %zu cycles compared; %zu paths: %zu vertices reached one way, %zu both ways\n",
                name, executed, compared, cycles, fewer, reached_one, reached_both);
    EXPECT_GE(compared, 15u) << name;
    EXPECT_LT(reached_both, reached_one) << name;
  }
}

// ---------------------------------------------------------------------------------------
// Poly-chord collapse
// ---------------------------------------------------------------------------------------

TEST(PolyChordCollapse, TorusAndRealMeshes)
{
  {
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    const Snapshot before = snapshot(m);
    const auto r = QMS::collapse_poly_chord(m, torus_up(m, 12, 8, 0, 0));
    ASSERT_TRUE(r) << QMS::to_string(r.status);
    EXPECT_EQ(r.removed_faces, 8u);
    EXPECT_EQ(check_result(m, before, 8), "");
    EXPECT_EQ(m.number_of_faces(), 88u);
  }
  {
    Mesh m;
    QMS::make_quad_grid(4, 4, m);
    EXPECT_TRUE(QMS::poly_chord(m, *halfedges(m).begin()).empty()) << "open poly-chords are not collapsible";
  }
  for(const char* name : {"fertility_3357q.off", "botijo_miq_qex_1056q.obj", "fandisk_qex_897q.obj"}) {
    Mesh m;
    if(!load(name, m)) continue;
    const Snapshot before = snapshot(m);
    std::vector<halfedge_descriptor> hs(halfedges(m).begin(), halfedges(m).end());
    std::mt19937 rng(17);
    std::size_t closed = 0, collapsible = 0, self_intersecting = 0;
    for(int i = 0; i < 150; ++i) {
      const halfedge_descriptor h = hs[std::uniform_int_distribution<std::size_t>(0, hs.size() - 1)(rng)];
      const auto loop = QMS::poly_chord(m, h);
      if(loop.empty()) continue;
      ++closed;
      const auto op = QMS::poly_chord_collapse_operator(m, h);
      if(!op) continue;
      ++collapsible;
      EXPECT_EQ(op->number_of_collapses(), op->steps.size());
      if(op->predicted_removed_faces < op->steps.size()) ++self_intersecting;
      Mesh c = m;
      const auto r = QMS::execute_gp_operator(c, *op);
      ASSERT_TRUE(r) << QMS::to_string(r.status);
      ASSERT_EQ(check_result(c, before, op->predicted_removed_faces), "") << name;
    }
    std::printf("[gp] %s: %zu closed poly-chords of 150 samples, %zu collapsible (%zu self-intersecting)\n",
                name, closed, collapsible, self_intersecting);
    EXPECT_GT(collapsible, 0u) << name;
  }
}
