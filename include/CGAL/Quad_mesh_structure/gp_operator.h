// Grid-preserving operators (Bommes, Lempfer, Kobbelt 2011, Section 2.3): finding a
// shortest cycle through a start vertex of the state-machine graph, post-evaluating it for
// realizability, restarting with a modified graph, and executing the atomic operations.
//
// Beyond the paper (see ../shared/notes/gp-operators.md): the face-visit rule is only a
// cheap filter; every candidate is trial-executed with an undo log, which checks the link
// condition at every collapse, the face the walker stands in at every step, and at the end
// that the touched region is an all-quad manifold with the same singular valences and the
// predicted number of removed faces.
#ifndef CGAL_QUAD_MESH_STRUCTURE_GP_OPERATOR_H
#define CGAL_QUAD_MESH_STRUCTURE_GP_OPERATOR_H

#include <CGAL/Quad_mesh_structure/State_machine_graph.h>
#include <CGAL/Quad_mesh_structure/dual_halfedge.h>
#include <CGAL/Quad_mesh_structure/internal/gp_context.h>
#include <CGAL/Quad_mesh_structure/internal/gp_execution.h>
#include <CGAL/Quad_mesh_structure/internal/gp_search.h>
#include <CGAL/Quad_mesh_structure/parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <functional>
#include <iterator>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// One step of a GP-operator: the atomic operation applied to the edge of dual halfedge
/// `halfedge` while the walker leaves face(halfedge) for face(opposite(halfedge)).
template <class FaceGraph>
struct GP_operator_step
{
  /// the dual halfedge of the step (the walker leaves its face across its edge)
  typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge;
  /// the atomic operation applied to the edge of `halfedge`
  Atomic_operation operation;
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// A GP-operator: a cycle of the state-machine graph, in execution order from its start
/// vertex. Valid only for the mesh state it was found on.
template <class FaceGraph>
struct GP_operator
{
  /// the steps in execution order; the last one leads back to the first
  std::vector<GP_operator_step<FaceGraph> > steps;
  /// faces the operator removes: its collapse steps minus the collapse steps the execution
  /// skips (second passes through faces removed earlier by the same operator)
  std::size_t predicted_removed_faces = 0;
  /// breadth-first searches the iterative search needed (1: the first cycle was valid)
  std::size_t number_of_searches = 0;
  /// number of steps whose operation is `Atomic_operation::collapse`
  std::size_t number_of_collapses() const
  {
    std::size_t n = 0;
    for(const auto& s : steps) n += s.operation == Atomic_operation::collapse ? 1 : 0;
    return n;
  }
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Result of `execute_gp_operator()`.
struct GP_execution_result
{
  /// `GP_execution_status::success`, or why the operator was not executed (`to_string()`
  /// gives a short description)
  GP_execution_status status = GP_execution_status::success;
  std::size_t failed_step = 0;   ///< the failing step, or the number of steps if a final check failed
  std::size_t removed_faces = 0; ///< faces removed (0 unless `status` is `success`)
  /// `true` if the operator was executed (`status` is `success`)
  explicit operator bool() const { return status == GP_execution_status::success; }
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Counters a `GP_operator_finder` accumulates over all its searches.
struct GP_search_statistics
{
  std::size_t calls = 0;                       ///< `find()` and `close()` calls
  std::size_t searches = 0;                    ///< breadth-first searches
  std::size_t post_evaluation_rejections = 0;  ///< cycles the face-visit rule rejected
  std::size_t trial_rejections = 0;            ///< post-evaluated cycles a trial execution rejected
  std::size_t backtracks = 0;                  ///< prefix vertices given up because no cycle continued them
  /// trial rejections by `GP_execution_status`
  std::size_t trial_rejections_by_status[16] = {};
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Why the last search of a `GP_operator_finder` ended without an operator.
enum class GP_search_status {
  found = 0,
  start_forbidden,   ///< the start vertex is excluded (feature, frozen, boundary, singular merge)
  no_cycle,          ///< no cycle through the start in what is left of the graph
  search_limit,      ///< the restart budget was used up
  invalid_prefix     ///< the open path is not a path of the state-machine graph
};

namespace internal {

template <class FaceGraph, class NamedParameters>
using Gp_vpm = typename CGAL::GetVertexPointMap<FaceGraph, NamedParameters>::type;

// The public result of an executor's run.
inline GP_execution_result execution_result(const Gp_walk_result& w)
{
  GP_execution_result r;
  r.status = w.status;
  r.failed_step = w.failed_step;
  if(w.ok()) r.removed_faces = w.removed_faces;
  return r;
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Searches GP-operators on one state of a mesh. Building it costs time linear in the mesh
/// size (index tables, flags, scratch arrays); afterwards every search costs what it visits.
/// Rebuild it after the mesh changes (for example after `execute()`).
///
/// The mesh is not const because candidates are trial-executed on it and rolled back; it is
/// exactly as before when `find()` or `close()` returns.
///
/// \tparam FaceGraph a model of `MutableFaceGraph` whose faces are quadrilaterals
/// \tparam VertexPointMap a read/write property map from vertices to points
template <class FaceGraph,
          class VertexPointMap = typename boost::property_map<FaceGraph, CGAL::vertex_point_t>::type>
class GP_operator_finder
{
public:
  /// the graph traits of the mesh
  typedef boost::graph_traits<FaceGraph> GT;
  /// a halfedge of the mesh, i.e. a dual halfedge
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  /// the state-machine graph type
  typedef State_machine_graph<FaceGraph> Graph;
  /// a step of a GP-operator
  typedef GP_operator_step<FaceGraph> Step;
  /// \cond SKIP_IN_MANUAL
  typedef internal::Gp_context<FaceGraph, VertexPointMap> Context;
  typedef internal::Gp_search<FaceGraph, VertexPointMap> Search;
  typedef internal::Gp_executor<FaceGraph, VertexPointMap> Executor;
  /// \endcond

  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{vertex_point_map}
  ///     \cgalParamDescription{the vertex positions; collapses write merged positions}
  ///     \cgalParamType{a model of `ReadWritePropertyMap`, vertex_descriptor -> Point_3}
  ///     \cgalParamDefault{`get(CGAL::vertex_point, g)`}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{edge_is_feature_map}
  ///     \cgalParamDescription{feature edges: never shifted; a collapse may not merge two feature lines}
  ///     \cgalParamType{a model of `ReadablePropertyMap`, edge_descriptor -> bool}
  ///     \cgalParamDefault{no feature edges}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{edge_is_frozen_map}
  ///     \cgalParamDescription{edges no operation may shift or collapse}
  ///     \cgalParamType{a model of `ReadablePropertyMap`, edge_descriptor -> bool}
  ///     \cgalParamDefault{no frozen edge}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{vertex_is_constrained_map}
  ///     \cgalParamDescription{frozen vertices: never merged or moved, no edge shifted onto or off them}
  ///     \cgalParamType{a model of `ReadablePropertyMap`, vertex_descriptor -> bool}
  ///     \cgalParamDefault{no frozen vertex}
  ///   \cgalParamNEnd
  ///   \cgalParamNBegin{allow_singularity_merges}
  ///     \cgalParamDescription{whether a collapse may merge two singular vertices}
  ///     \cgalParamType{bool}
  ///     \cgalParamDefault{`false`}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  template <class NamedParameters = parameters::Default>
  explicit GP_operator_finder(FaceGraph& g, const NamedParameters& np = parameters::default_values())
    : m_context(new Context(g, CGAL::parameters::choose_parameter(
                                   CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                   get_property_map(CGAL::vertex_point, g)),
                            np)),
      m_search(new Search(*m_context)), m_executor(new Executor(*m_context))
  {}

  /// The state-machine graph of the mesh.
  const Graph& graph() const { return m_context->smg; }
  /// The state-machine graph with the excluded vertices and blocked transitions of the
  /// current search filtered out (a `boost::filtered_graph`, no copy).
  typename Search::Filtered_graph filtered_graph() const { return m_search->filtered_graph(); }

  /// Upper bound on breadth-first searches per `find()` / `close()` (default 64).
  void set_maximum_number_of_searches(std::size_t n) { m_max_searches = n; }

  /// Makes the search prefer cycles with fewer collapse steps (fewer removed faces): each
  /// step into the collapse state costs `1 + c` instead of 1, and the cheapest cycle is found
  /// by Dijkstra's algorithm: `boost::breadth_first_visit` over a bucket queue for an integral
  /// `c` up to 64, `boost::dijkstra_shortest_paths_no_color_map` otherwise. `c = 0` (the default) is the paper's
  /// breadth-first search for the shortest cycle.
  void set_collapse_cost(double c) { m_search->set_collapse_cost(c); }
  /// The extra cost of a collapse step (see `set_collapse_cost()`).
  double collapse_cost() const { return m_search->collapse_cost(); }

  /// Makes the cost-weighted searches of `set_collapse_cost()` (bucket queue) goal-directed:
  /// A* with the number of faces between a vertex and the goal as the lower bound of the
  /// cost left. The cycles cost the same; ties may go another way. Pays on large meshes,
  /// whose searches reach far (default `false`).
  void set_goal_directed(bool b) { m_search->set_goal_directed(b); }

  /// Makes the cost-weighted searches of `set_collapse_cost()` (bucket queue, integral cost)
  /// that are not goal-directed bidirectional: Dijkstra's algorithm from both ends at once
  /// (for a cycle, `find()`, from the start forwards and backwards), the backward half a
  /// `boost::breadth_first_visit` over `boost::reverse_graph` of the same filtered graph.
  /// The paths cost the same; ties may go another way; it reaches fewer vertices (default
  /// `false`).
  void set_bidirectional(bool b) { m_search->set_bidirectional(b); }

  /// Forbids shifting `h` (both shift states) in every later search of this finder, as if
  /// passed to every `close()` among the forbidden steps, without the cost of passing it.
  void forbid_shifts_always(halfedge_descriptor h)
  {
    m_search->exclude(graph().vertex(h, Atomic_operation::shift_left));
    m_search->exclude(graph().vertex(h, Atomic_operation::shift_right));
  }

  /// Forbids shifting the halfedges of `hs` (both shift states) in every later search
  /// (`find()`, `close()`), except on the halfedges of the open path `close()` closes, until
  /// the next call (an empty range lifts them): what passing them minus the open path's
  /// halfedges to each `close()` among the forbidden steps does, at O(|hs|) once instead of
  /// per `close()`.
  template <class HalfedgeRange>
  void forbid_shifts_in_closings(const HalfedgeRange& hs)
  {
    std::vector<std::size_t> vs;
    vs.reserve(2 * std::size_t(std::distance(std::begin(hs), std::end(hs))));
    for(halfedge_descriptor h : hs) {
      vs.push_back(graph().vertex(h, Atomic_operation::shift_left));
      vs.push_back(graph().vertex(h, Atomic_operation::shift_right));
    }
    m_search->set_shared_exclusions(std::move(vs));
  }

  /// Whether the static exclusions (features, frozen elements, direct singular merges,
  /// boundary) allow the graph vertex (`h`, `op`).
  bool is_allowed(halfedge_descriptor h, Atomic_operation op) const
  {
    return m_search->statically_allowed(graph().vertex(h, op));
  }

  /// Finds a GP-operator whose first step applies `op` to the edge of dual halfedge `h`:
  /// the shortest cycle through (`h`, `op`) of the state-machine graph that survives the
  /// post-evaluation and a trial execution, searched again with the offending vertex removed
  /// and from the last good vertex (backtracking when that vertex leads nowhere) until one
  /// is valid, none is left, or the search budget is used up.
  std::optional<GP_operator<FaceGraph> > find(halfedge_descriptor h, Atomic_operation op)
  {
    m_search->new_call();
    const std::size_t v0 = graph().vertex(h, op);
    if(!m_search->keep_vertex(v0)) { m_status = GP_search_status::start_forbidden; m_searches = 0; return std::nullopt; }
    std::vector<std::size_t> prefix(1, v0);
    return iterate(prefix, 1);
  }

  /// Extends the open dual path `open_path` = [d_0 .. d_m] (consecutive steps must be
  /// transitions of the state-machine graph) to a GP-operator by searching from d_m back to
  /// d_0 (Section 2.5, step 4), never using a graph vertex of `forbidden_steps`. The
  /// operator starts with `open_path`.
  template <class StepRange>
  std::optional<GP_operator<FaceGraph> > close(const std::vector<Step>& open_path, const StepRange& forbidden_steps)
  {
    m_search->new_call();
    m_searches = 0;
    if(open_path.empty()) { m_status = GP_search_status::invalid_prefix; return std::nullopt; }
    // The open path's own shifts are not among forbid_shifts_in_closings()' for this call.
    struct Lift
    {
      Search* s;
      ~Lift() { s->restore_shared_exclusions(); }
    } lift{m_search.get()};
    for(const Step& s : open_path) {
      m_search->lift_shared_exclusion(graph().vertex(s.halfedge, Atomic_operation::shift_left));
      m_search->lift_shared_exclusion(graph().vertex(s.halfedge, Atomic_operation::shift_right));
    }
    for(const auto& s : forbidden_steps)
      m_search->forbid(graph().vertex(s.halfedge, s.operation));
    std::vector<std::size_t> prefix;
    for(const Step& s : open_path) {
      const std::size_t v = graph().vertex(s.halfedge, s.operation);
      if(!m_search->keep_vertex(v)) { m_status = GP_search_status::start_forbidden; return std::nullopt; }
      if(!prefix.empty() && !is_graph_edge(prefix.back(), v)) { m_status = GP_search_status::invalid_prefix; return std::nullopt; }
      prefix.push_back(v);
    }
    // A prefix vertex is never used twice; d_0 stays: it is the goal.
    for(std::size_t i = 1; i < prefix.size(); ++i) m_search->forbid(prefix[i]);
    return iterate(prefix, prefix.size());
  }

  /// Whether a search that finds no way on also excludes every graph vertex it reached
  /// before backtracking (default `true`). They cannot reach the goal in the same filtered
  /// graph; backtracking frees the face of the step it gives up, so this may, rarely, miss
  /// a cycle, and it saves repeating an exhaustive search at every backtrack.
  void set_prune_dead_ends(bool b) { m_prune_dead_ends = b; }

  /// Status and number of breadth-first searches of the last `find()` / `close()`.
  GP_search_status last_status() const { return m_status; }
  /// Number of breadth-first searches of the last `find()` / `close()`.
  std::size_t last_number_of_searches() const { return m_searches; }
  /// Trial executions that rejected a post-evaluated cycle in the last call.
  std::size_t last_number_of_rejected_trials() const { return m_rejected_trials; }
  /// Counters over all calls since construction.
  const GP_search_statistics& statistics() const { return m_stats; }

  /// Executes `op` (found on the current mesh state) with the strong guarantee; see
  /// `execute_gp_operator()`. The finder must be rebuilt afterwards.
  GP_execution_result execute(const GP_operator<FaceGraph>& op)
  {
    return run(op.steps, long(op.predicted_removed_faces), true);
  }

  /// Shortest cycle through graph vertex `v0` in the unfiltered-by-prefix graph with
  /// boost::breadth_first_visit (no post-evaluation); for benchmarks.
  bool bgl_shortest_cycle(std::size_t v0, std::vector<std::size_t>& cycle)
  {
    m_search->new_call();
    m_search->set_prefix(std::vector<std::size_t>(1, v0));
    return m_search->bgl_shortest_path(v0, v0, cycle);
  }
  /// The first search of a closing: from the last graph vertex of `prefix` (consecutive
  /// vertices joined by transitions) back to its first, the other prefix vertices
  /// excluded, without post-evaluation; `path` receives the last prefix vertex .. the vertex
  /// before the first. For benchmarks and tests.
  bool bgl_closing_path(const std::vector<std::size_t>& prefix, std::vector<std::size_t>& path)
  {
    m_search->new_call();
    for(std::size_t i = 1; i < prefix.size(); ++i) m_search->forbid(prefix[i]);
    m_search->set_prefix(prefix);
    return m_search->bgl_shortest_path(prefix.back(), prefix.front(), path);
  }
  /// The same search with a hand-rolled BFS over the same filtered graph: the benchmark's
  /// baseline for BGL's overhead and the test's independent check of the BGL search.
  bool hand_rolled_shortest_cycle(std::size_t v0, std::vector<std::size_t>& cycle)
  {
    m_search->new_call();
    m_search->set_prefix(std::vector<std::size_t>(1, v0));
    return m_search->hand_rolled_shortest_path(v0, v0, cycle);
  }
  /// Graph vertices visited by the last shortest-cycle search; for benchmarks.
  std::size_t last_number_of_visited_vertices() const { return m_search->last_number_of_visited_vertices(); }

  /// \cond SKIP_IN_MANUAL
  /// Internal: runs `steps` on the mesh. On failure the mesh is as before; on success it is
  /// left modified until `commit()` (removes the disconnected elements) or `rollback()`.
  template <class Steps>
  GP_execution_result trial(const Steps& steps, long predicted, bool check_invariants)
  {
    const GP_execution_result out = internal::execution_result(m_executor->run(steps, predicted, check_invariants));
    if(out) m_glued = m_executor->glued_edges();
    return out;
  }
  /// Internal: whether the pending successful trial disconnected `x` (a halfedge, vertex or
  /// face): such elements stay in the mesh until `commit()` and must be skipped.
  template <class Element>
  bool removed_by_trial(Element x) const { return m_executor->removed_by_run(x); }
  /// Internal: the change log of the pending successful trial (see `trial()`).
  const Executor& last_trial() const { return *m_executor; }
  /// Internal: see `trial()`.
  void commit() { m_executor->commit(); }
  /// Internal: see `trial()`.
  void rollback() { m_executor->rollback(); }
  /// Internal: runs `steps` and commits on success.
  template <class Steps>
  GP_execution_result run(const Steps& steps, long predicted, bool check_invariants)
  {
    GP_execution_result r = trial(steps, predicted, check_invariants);
    if(r) commit();
    return r;
  }
  /// Internal: `f(steps, removed_faces)` is called for every operator `find()` or `close()` returns,
  /// while the successful trial that validated it is still pending (as after `trial()`):
  /// the optimizer counts the patches of that state there instead of executing the
  /// operator again to evaluate it. An empty `f` removes the observer.
  void set_found_observer(std::function<void(const std::vector<Step>&, std::size_t)> f) { m_on_found = std::move(f); }
  /// Internal: (kept, removed) halfedges of the edges glued by the last successful run.
  const std::vector<std::pair<halfedge_descriptor, halfedge_descriptor> >& last_glued_edges() const { return m_glued; }
  /// \endcond

  /// Post-evaluation of a closed cycle of steps (exposed for poly-chord collapse): returns
  /// `std::nullopt` if the face-visit rule rejects it, else the predicted removed faces.
  std::optional<std::size_t> post_evaluate(const std::vector<Step>& steps)
  {
    std::vector<std::size_t> cycle;
    for(const Step& s : steps) cycle.push_back(graph().vertex(s.halfedge, s.operation));
    long predicted = 0;
    if(cycle.empty() || m_search->post_evaluate(cycle, predicted) != internal::gp_npos) return std::nullopt;
    return std::size_t(predicted);
  }

private:
  bool is_graph_edge(std::size_t u, std::size_t v) const
  {
    const std::size_t d = graph().out_degree(u);
    for(std::size_t k = 0; k < d; ++k)
      if(graph().out_edge(u, int(k)).target == v) return true;
    return false;
  }

  std::vector<Step> to_steps(const std::vector<std::size_t>& cycle) const
  {
    std::vector<Step> steps;
    steps.reserve(cycle.size());
    for(std::size_t v : cycle) steps.push_back(Step{graph().dual_halfedge(v), Graph::operation(v)});
    return steps;
  }

  // The iterative search of Section 2.3. `prefix` holds v_0 .. v_k; its first `mandatory`
  // vertices are never given up.
  std::optional<GP_operator<FaceGraph> > iterate(std::vector<std::size_t>& prefix, std::size_t mandatory)
  {
    m_searches = 0;
    m_rejected_trials = 0;
    ++m_stats.calls;
    std::vector<std::size_t> path, cycle;
    // Gives up the cycle from position `cut` on and excludes the vertex there; false if
    // that would eat into the mandatory prefix.
    auto restart_before = [&](std::size_t cut) {
      if(cut < mandatory || cut >= cycle.size()) return false;
      m_search->forbid(cycle[cut]);
      prefix.assign(cycle.begin(), cycle.begin() + long(cut));
      return true;
    };
    while(true) {
      if(m_searches >= m_max_searches) { m_status = GP_search_status::search_limit; return std::nullopt; }
      ++m_searches;
      ++m_stats.searches;
      m_search->set_prefix(prefix);
      if(!m_search->bgl_shortest_path(prefix.back(), prefix.front(), path)) {
        if(prefix.size() > mandatory) { // backtrack: this vertex leads nowhere
          m_search->forbid(prefix.back());
          // Nor does anything the failed search reached: without this, every backtrack
          // repeats an exhaustive search. (Approximate: the popped step frees one face.)
          if(m_prune_dead_ends)
            for(std::size_t v : m_search->last_reached()) m_search->forbid(v);
          prefix.pop_back();
          ++m_stats.backtracks;
          continue;
        }
        m_status = GP_search_status::no_cycle;
        return std::nullopt;
      }
      cycle.assign(prefix.begin(), prefix.end() - 1);
      cycle.insert(cycle.end(), path.begin(), path.end());
      long predicted = 0;
      const std::size_t k = m_search->post_evaluate(cycle, predicted);
      if(k != internal::gp_npos) {
        ++m_stats.post_evaluation_rejections;
        // Visit k enters a face it may not enter: drop step k (or, inside the mandatory
        // prefix, the step leaving that face).
        const std::size_t cut = k < mandatory ? k + 1 : k;
        if(!restart_before(cut)) { m_status = GP_search_status::no_cycle; return std::nullopt; }
        continue;
      }
      const std::vector<Step> steps = to_steps(cycle);
      const internal::Gp_walk_result r = m_executor->run(steps, predicted, true);
      if(r.ok()) {
        if(m_on_found) {
          try { m_on_found(steps, r.removed_faces); } catch(...) { m_executor->rollback(); throw; }
        }
        m_executor->rollback();
        GP_operator<FaceGraph> op;
        op.steps = steps;
        op.predicted_removed_faces = std::size_t(predicted);
        op.number_of_searches = m_searches;
        m_status = GP_search_status::found;
        return op;
      }
      ++m_rejected_trials;
      ++m_stats.trial_rejections;
      ++m_stats.trial_rejections_by_status[std::size_t(r.status) & 15];
      // A step failed: keep what executed, exclude the failing step. A final check failed:
      // exclude the closing step.
      const std::size_t cut = (std::min)(r.failed_step, cycle.size() - 1);
      if(!restart_before(cut)) { m_status = GP_search_status::no_cycle; return std::nullopt; }
    }
  }

  std::unique_ptr<Context> m_context;
  std::unique_ptr<Search> m_search;
  std::unique_ptr<Executor> m_executor;
  std::size_t m_max_searches = 64;
  GP_search_status m_status = GP_search_status::found;
  std::size_t m_searches = 0, m_rejected_trials = 0;
  GP_search_statistics m_stats;
  bool m_prune_dead_ends = true;
  std::vector<std::pair<halfedge_descriptor, halfedge_descriptor> > m_glued;
  std::function<void(const std::vector<Step>&, std::size_t)> m_on_found;
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Finds a GP-operator starting with `op` on dual halfedge `h` (see
/// `GP_operator_finder::find()`). Builds a finder, so it costs time linear in the mesh size;
/// use a `GP_operator_finder` for many searches on the same mesh. `g` is left unchanged.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map}
///     \cgalParamDescription{the vertex positions}
///     \cgalParamType{a model of `ReadWritePropertyMap`, vertex_descriptor -> Point_3}
///     \cgalParamDefault{`get(CGAL::vertex_point, g)`}
///   \cgalParamNEnd
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges: never shifted; no merge of two feature lines}
///     \cgalParamType{a model of `ReadablePropertyMap`, edge_descriptor -> bool}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
///   \cgalParamNBegin{edge_is_frozen_map}
///     \cgalParamDescription{edges no operation may touch}
///     \cgalParamType{a model of `ReadablePropertyMap`, edge_descriptor -> bool}
///     \cgalParamDefault{no frozen edge}
///   \cgalParamNEnd
///   \cgalParamNBegin{vertex_is_constrained_map}
///     \cgalParamDescription{frozen vertices}
///     \cgalParamType{a model of `ReadablePropertyMap`, vertex_descriptor -> bool}
///     \cgalParamDefault{no frozen vertex}
///   \cgalParamNEnd
///   \cgalParamNBegin{allow_singularity_merges}
///     \cgalParamDescription{whether a collapse may merge singular vertices}
///     \cgalParamType{bool}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class FaceGraph, class NamedParameters = parameters::Default>
std::optional<GP_operator<FaceGraph> >
find_gp_operator(FaceGraph& g, typename boost::graph_traits<FaceGraph>::halfedge_descriptor h,
                 Atomic_operation op, const NamedParameters& np = parameters::default_values())
{
  GP_operator_finder<FaceGraph, internal::Gp_vpm<FaceGraph, NamedParameters> > finder(g, np);
  return finder.find(h, op);
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Extends the open dual path `open_path` to a GP-operator, searching from its last to its
/// first vertex and never using a step of `forbidden_steps` (Section 2.5, step 4); see
/// `GP_operator_finder::close()`. Named parameters as for `find_gp_operator()`.
template <class FaceGraph, class StepRange, class NamedParameters = parameters::Default>
std::optional<GP_operator<FaceGraph> >
close_gp_operator(FaceGraph& g, const std::vector<GP_operator_step<FaceGraph> >& open_path,
                  const StepRange& forbidden_steps, const NamedParameters& np = parameters::default_values())
{
  GP_operator_finder<FaceGraph, internal::Gp_vpm<FaceGraph, NamedParameters> > finder(g, np);
  return finder.close(open_path, forbidden_steps);
}

namespace internal {

// Commits `executor`'s pending successful run on `g`. Glued edges keep the feature flag of
// either half, read before the commit removes one of them.
template <class FaceGraph, class Executor, class EdgeIsFeatureMap>
void commit_keeping_features(FaceGraph& g, Executor& executor, EdgeIsFeatureMap is_feature)
{
  std::vector<std::pair<typename boost::graph_traits<FaceGraph>::edge_descriptor, bool> > updates;
  for(const auto& kr : executor.glued_edges())
    updates.emplace_back(edge(kr.first, g), get(is_feature, edge(kr.first, g)) || get(is_feature, edge(kr.second, g)));
  executor.commit();
  for(const auto& u : updates) put(is_feature, u.first, u.second);
}

// Undo-logged trial executions without a search: a finder's flags and executor without its
// graph's transitions and search records, which are most of the cost of building a finder.
// execute_gp_operator() is one trial and its commit.
template <class FaceGraph, class VertexPointMap>
class Gp_trial_executor
{
  typedef Gp_context<FaceGraph, VertexPointMap> Context;
  typedef Gp_executor<FaceGraph, VertexPointMap> Executor;

public:
  template <class NamedParameters>
  Gp_trial_executor(FaceGraph& g, VertexPointMap vpm, const NamedParameters& np)
    : context_(g, vpm, np, false), executor_(context_) {}
  Gp_trial_executor(const Gp_trial_executor&) = delete; // the executor refers to the context

  // Runs `steps` on the mesh: on failure it is as before, on success it stays modified until
  // commit() or rollback().
  template <class Steps>
  GP_execution_result trial(const Steps& steps, long predicted, bool check_invariants)
  {
    return execution_result(executor_.run(steps, predicted, check_invariants));
  }
  template <class Element>
  bool removed_by_trial(Element x) const { return executor_.removed_by_run(x); }
  const Executor& last_trial() const { return executor_; }
  void rollback() { executor_.rollback(); }
  // Keeps the pending successful trial; glued edges keep either half's feature flag.
  template <class EdgeIsFeatureMap>
  void commit(FaceGraph& g, EdgeIsFeatureMap is_feature) { commit_keeping_features(g, executor_, is_feature); }

private:
  Context context_;
  Executor executor_;
};

} // namespace internal

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Executes the GP-operator `op` on `g`, the mesh state it was found on: the atomic
/// operations in step order, 2-gons removed as they appear, collapsed vertices merged at the
/// midpoint (or at the more constrained vertex: boundary, feature, singular). Strong
/// guarantee: if any step is not executable or any check fails (link condition, all-quad,
/// manifold, singular valences, removed faces = `op.predicted_removed_faces`), `g` is left
/// exactly as it was and the status says why. Removed elements stay as garbage in a
/// `Surface_mesh` (call `collect_garbage()` when convenient). A writable
/// `edge_is_feature_map` is updated where two edges are glued into one.
///
/// Named parameters as for `find_gp_operator()`.
template <class FaceGraph, class NamedParameters = parameters::Default>
GP_execution_result execute_gp_operator(FaceGraph& g, const GP_operator<FaceGraph>& op,
                                        const NamedParameters& np = parameters::default_values())
{
  // Execution needs no search state: only the flags and the undo-logged executor.
  typedef internal::Gp_vpm<FaceGraph, NamedParameters> VPM;
  internal::Gp_trial_executor<FaceGraph, VPM> executor(
    g, CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                          get_property_map(CGAL::vertex_point, g)),
    np);
  const GP_execution_result r = executor.trial(op.steps, long(op.predicted_removed_faces), true);
  if(r)
    executor.commit(g, CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(np, internal_np::edge_is_feature),
      CGAL::Constant_property_map<typename boost::graph_traits<FaceGraph>::edge_descriptor, bool>(false)));
  return r;
}

namespace internal {

/// Executes `steps` without the final invariant checks (singular valences, all-quad,
/// predicted face count) but still with the strong guarantee on realizability; for tests
/// that show what automaton violations do.
template <class FaceGraph>
GP_execution_result execute_steps_unchecked(FaceGraph& g, const std::vector<GP_operator_step<FaceGraph> >& steps)
{
  typedef typename boost::property_map<FaceGraph, CGAL::vertex_point_t>::type VPM;
  internal::Gp_context<FaceGraph, VPM> context(g, get_property_map(CGAL::vertex_point, g), parameters::default_values(), false);
  internal::Gp_executor<FaceGraph, VPM> executor(context);
  const internal::Gp_walk_result w = executor.run(steps, -1, false);
  GP_execution_result r;
  r.status = w.status;
  r.failed_step = w.failed_step;
  if(w.ok()) { r.removed_faces = w.removed_faces; executor.commit(); }
  return r;
}

} // namespace internal

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
