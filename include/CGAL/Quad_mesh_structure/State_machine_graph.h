// The state-machine graph of Bommes, Lempfer, Kobbelt 2011, Section 2.3 / Figure 7(a), as an
// implicit Boost graph in the shape of <CGAL/boost/graph/Dual.h>.
//
// Every dual halfedge h of the quad mesh carries three graph vertices, one per state of the
// automaton of Figure 4 (shift left, collapse, shift right); vertex descriptor
// 3 * halfedge_index(h) + state. Out-edges and in-edges are computed on the fly from the
// automaton and two tables per halfedge (the continuation and the predecessor for each turn),
// so a breadth-first search pays only for what it visits, and boost::reverse_graph searches
// backwards (a BidirectionalGraph). Removed vertices and blocked transitions are expressed
// with boost::filtered_graph.
#ifndef CGAL_QUAD_MESH_STRUCTURE_STATE_MACHINE_GRAPH_H
#define CGAL_QUAD_MESH_STRUCTURE_STATE_MACHINE_GRAPH_H

#include <CGAL/Quad_mesh_structure/dual_halfedge.h>

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <boost/graph/graph_traits.hpp>
#include <boost/iterator/counting_iterator.hpp>
#include <boost/iterator/iterator_facade.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// The atomic operations of a GP-operator (Figure 3); also the states of the automaton of
/// Figure 4. The numeric value is the state part of a state-machine graph vertex.
enum class Atomic_operation : unsigned char { shift_left = 0, collapse = 1, shift_right = 2 };

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// A transition of the automaton of Figure 4: leave the entered quad with `turn` and
/// continue in `state`.
struct State_transition
{
  /// how the walker leaves the quad it entered
  Turn turn;
  /// the state (atomic operation) of the next step
  Atomic_operation state;
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// The transitions allowed from `s` (Figure 4): straight keeps the state; from shift-left
/// only a right turn into collapse; from collapse a left turn into shift-left or a right turn
/// into shift-right; from shift-right only a left turn into collapse. Never turning twice
/// the same way is what keeps the singularities (notes: every violation moves them).
/// Returns the number of transitions written to `out` (2 or 3).
inline int automaton_transitions(Atomic_operation s, State_transition out[3])
{
  switch(s) {
    case Atomic_operation::shift_left:
      out[0] = {Turn::straight, Atomic_operation::shift_left};
      out[1] = {Turn::right, Atomic_operation::collapse};
      return 2;
    case Atomic_operation::collapse:
      out[0] = {Turn::straight, Atomic_operation::collapse};
      out[1] = {Turn::left, Atomic_operation::shift_left};
      out[2] = {Turn::right, Atomic_operation::shift_right};
      return 3;
    default:
      out[0] = {Turn::straight, Atomic_operation::shift_right};
      out[1] = {Turn::left, Atomic_operation::collapse};
      return 2;
  }
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// `true` if the automaton of Figure 4 allows `from` followed by `to` after leaving the
/// quad with `turn`.
inline bool is_automaton_transition(Atomic_operation from, Turn turn, Atomic_operation to)
{
  State_transition tr[3];
  const int n = automaton_transitions(from, tr);
  for(int k = 0; k < n; ++k)
    if(tr[k].turn == turn && tr[k].state == to)
      return true;
  return false;
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// An edge of the state-machine graph: from `source` the walker leaves the entered quad with
/// `turn` and reaches `target`.
struct State_machine_edge
{
  /// the graph vertex the edge leaves
  std::size_t source = 0;
  /// the graph vertex the edge enters
  std::size_t target = 0;
  /// how the walker leaves the quad entered at `source` (the automaton transition taken)
  Turn turn = Turn::straight;

  /// Equal if `source` and `target` are equal (`turn` follows from them).
  friend bool operator==(const State_machine_edge& a, const State_machine_edge& b)
  {
    return a.source == b.source && a.target == b.target;
  }
  /// `!(a == b)`
  friend bool operator!=(const State_machine_edge& a, const State_machine_edge& b) { return !(a == b); }
};

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// The state-machine graph of a quad mesh (Figure 7(a)): a directed graph with three vertices
/// per dual halfedge whose paths are exactly the dual paths compatible with the automaton
/// of Figure 4. Models `BidirectionalGraph` and `VertexListGraph` through the
/// `boost::graph_traits` specialization below.
///
/// The graph refers to the halfedges of `g` when it is built; it must be rebuilt after the
/// mesh connectivity changes (for example after executing a GP-operator).
///
/// \tparam FaceGraph a model of `FaceGraph` whose faces are quadrilaterals
template <class FaceGraph>
class State_machine_graph
{
public:
  /// the graph traits of the quad mesh
  typedef boost::graph_traits<FaceGraph> Face_graph_traits;
  /// a halfedge of the quad mesh, i.e. a dual halfedge
  typedef typename Face_graph_traits::halfedge_descriptor halfedge_descriptor;
  /// a graph vertex: `3 * index(h) + state` for dual halfedge `h` in a state
  typedef std::size_t vertex_descriptor;
  /// a graph edge
  typedef State_machine_edge edge_descriptor;
  /// the halfedge index map of the quad mesh the graph numbers its vertices with
  typedef typename CGAL::GetInitializedHalfedgeIndexMap<FaceGraph>::const_type Halfedge_index_map;

  /// Out-edge iterator: enumerates the automaton transitions of the source state. The edge
  /// is computed once per position and cached, since filter iterators (filtered_graph)
  /// dereference every position twice.
  class Out_edge_iterator
    : public boost::iterator_facade<Out_edge_iterator, State_machine_edge,
                                    std::forward_iterator_tag, const State_machine_edge&>
  {
  public:
    Out_edge_iterator() = default;
    /// The iterator at the `k`-th of the `n` out-edges of `v` in `g` (`k == n`: past the end).
    Out_edge_iterator(const State_machine_graph* g, vertex_descriptor v, int k, int n)
      : m_g(g), m_k(k), m_n(n)
    {
      m_edge.source = v;
      m_state = unsigned(v % 3); // once per vertex, not per edge
      if(m_k < m_n) m_g->set_out_edge(m_edge, m_state, m_k);
    }

  private:
    friend class boost::iterator_core_access;
    const State_machine_edge& dereference() const { return m_edge; }
    // Only iterators of one vertex's range are compared (as for any forward iterator).
    bool equal(const Out_edge_iterator& o) const { return m_k == o.m_k; }
    void increment()
    {
      if(++m_k < m_n) m_g->set_out_edge(m_edge, m_state, m_k);
    }

    const State_machine_graph* m_g = nullptr;
    unsigned m_state = 0;
    int m_k = 0, m_n = 0;
    State_machine_edge m_edge;
  };

  /// In-edge iterator: enumerates the automaton transitions into the target state, over the
  /// predecessor table (dual halfedges without a predecessor for a turn are skipped).
  class In_edge_iterator
    : public boost::iterator_facade<In_edge_iterator, State_machine_edge,
                                    std::forward_iterator_tag, const State_machine_edge&>
  {
  public:
    In_edge_iterator() = default;
    /// The iterator at the first in-edge of `v` in `g` from position `k` on (`k == 3`: past the end).
    In_edge_iterator(const State_machine_graph* g, vertex_descriptor v, int k)
      : m_g(g), m_k(k)
    {
      m_edge.target = v;
      m_state = unsigned(v % 3); // once per vertex, not per edge
      advance();
    }

  private:
    friend class boost::iterator_core_access;
    const State_machine_edge& dereference() const { return m_edge; }
    // Only iterators of one vertex's range are compared (as for any forward iterator).
    bool equal(const In_edge_iterator& o) const { return m_k == o.m_k; }
    void increment()
    {
      ++m_k;
      advance();
    }
    // Moves to the first existing in-edge from position m_k on.
    void advance()
    {
      for(const int n = in_count_of_state(m_state); m_k < n; ++m_k)
        if(m_g->set_in_edge(m_edge, m_state, m_k)) return;
      m_k = 3;
    }

    const State_machine_graph* m_g = nullptr;
    unsigned m_state = 0;
    int m_k = 3;
    State_machine_edge m_edge;
  };

  /// Builds the graph of `g`: a table from halfedge indices to halfedges, and for every
  /// interior dual halfedge the indices of its straight, left and right continuations and of its predecessors for each
  /// turn, so that a search reads out-edges and in-edges from arrays instead of walking the mesh.
  explicit State_machine_graph(const FaceGraph& g)
    : m_g(&g), m_hidx(CGAL::get_initialized_halfedge_index_map(g))
  {
    const std::size_t n = build_index_table();
    m_continuation.assign(3 * n, no_continuation);
    for(halfedge_descriptor h : halfedges(g)) {
      if(is_border(h, g) || is_border(opposite(h, g), g))
        continue; // no out-edge (see out_degree())
      const std::size_t i = index(h);
      for(Turn t : {Turn::straight, Turn::left, Turn::right})
        m_continuation[3 * i + std::size_t(t)] = std::uint32_t(index(next_dual_halfedge(h, t, g)));
    }
    // Every (halfedge, turn) has at most one predecessor: the continuation is a bijection
    // per turn (predecessor_index() walks it back).
    m_predecessor.assign(3 * n, no_continuation);
    for(std::size_t k = 0; k < m_continuation.size(); ++k)
      if(m_continuation[k] != no_continuation)
        m_predecessor[3 * std::size_t(m_continuation[k]) + k % 3] = std::uint32_t(k / 3);
  }

  /// \cond SKIP_IN_MANUAL
  struct Without_transitions {};
  /// Internal: the index table only, and no edge: for contexts that execute GP-operators
  /// but never search (the transitions were most of their construction time).
  State_machine_graph(const FaceGraph& g, Without_transitions)
    : m_g(&g), m_hidx(CGAL::get_initialized_halfedge_index_map(g))
  {
    const std::size_t n = build_index_table();
    m_continuation.assign(3 * n, no_continuation);
    m_predecessor.assign(3 * n, no_continuation);
  }
  /// \endcond

  /// The quad mesh of the graph.
  const FaceGraph& face_graph() const { return *m_g; }
  /// The halfedge index map of the quad mesh.
  const Halfedge_index_map& halfedge_index_map() const { return m_hidx; }

  /// Size of the halfedge index space (removed halfedges of a `Surface_mesh` included).
  std::size_t number_of_halfedge_indices() const { return m_halfedges.size(); }
  /// Number of graph vertices: three per halfedge index.
  std::size_t number_of_graph_vertices() const { return 3 * m_halfedges.size(); }

  /// The index of halfedge `h` in the halfedge index map.
  std::size_t index(halfedge_descriptor h) const { return std::size_t(get(m_hidx, h)); }
  /// The halfedge of index `i` (the null halfedge for a removed halfedge).
  halfedge_descriptor halfedge_of_index(std::size_t i) const { return m_halfedges[i]; }

  /// The graph vertex of dual halfedge `h` in state `op`.
  vertex_descriptor vertex(halfedge_descriptor h, Atomic_operation op) const
  {
    return 3 * index(h) + std::size_t(op);
  }
  /// The dual halfedge of graph vertex `v` (the null halfedge for a removed halfedge).
  halfedge_descriptor dual_halfedge(vertex_descriptor v) const { return m_halfedges[v / 3]; }
  /// The state (atomic operation) of graph vertex `v`.
  static Atomic_operation operation(vertex_descriptor v) { return Atomic_operation(v % 3); }

  /// Number of automaton transitions out of `v`: none when its dual halfedge leads onto the
  /// boundary (there is no quad to enter) or leaves the outer face (no walker stands there).
  std::size_t out_degree(vertex_descriptor v) const
  {
    if(m_continuation[v - v % 3] == no_continuation)
      return 0;
    return operation(v) == Atomic_operation::collapse ? 3 : 2;
  }

  /// The `k`-th out-edge of `v`, `k < out_degree(v)`.
  State_machine_edge out_edge(vertex_descriptor v, int k) const
  {
    State_machine_edge e;
    e.source = v;
    set_out_edge(e, unsigned(v % 3), k);
    return e;
  }
  /// \cond SKIP_IN_MANUAL
  /// Internal: sets `e`'s target and turn to those of the `k`-th out-edge of `e.source`,
  /// whose state is `s`.
  void set_out_edge(State_machine_edge& e, unsigned s, int k) const
  {
    // automaton_transitions() as a table: (turn, state) per (state, k).
    static constexpr unsigned char turn_of[3][3] = {{0, 2, 0}, {0, 1, 2}, {0, 1, 0}};
    static constexpr unsigned char state_of[3][3] = {{0, 1, 0}, {1, 0, 2}, {2, 1, 0}};
    const unsigned char turn = turn_of[s][k];
    e.target = 3 * std::size_t(m_continuation[e.source - s + turn]) + state_of[s][k];
    e.turn = Turn(turn);
  }
  /// \endcond

  /// The index of the dual halfedge whose `turn` continuation is the halfedge of index `i`
  /// (the graph is searched backwards with it), or `std::size_t(-1)` if there is none.
  std::size_t predecessor_index(std::size_t i, Turn turn) const
  {
    const halfedge_descriptor h = m_halfedges[i];
    if(h == Face_graph_traits::null_halfedge()) return std::size_t(-1);
    const halfedge_descriptor t = turn == Turn::straight ? prev(prev(h, *m_g), *m_g)
                                : turn == Turn::left     ? next(h, *m_g) : prev(h, *m_g);
    const std::size_t p = index(opposite(t, *m_g));
    return m_continuation[3 * p + std::size_t(turn)] == i ? p : std::size_t(-1);
  }

  /// The out-edges of `v`, one per automaton transition (see `out_degree()`).
  std::pair<Out_edge_iterator, Out_edge_iterator> out_edges(vertex_descriptor v) const
  {
    const int n = int(out_degree(v));
    return std::make_pair(Out_edge_iterator(this, v, 0, n), Out_edge_iterator(this, v, n, n));
  }

  /// Positions of the in-edge table of `v` (3 into the collapse state, 2 into a shift); a
  /// position is an edge only if the predecessor exists (see `in_edge()`).
  static int in_count(vertex_descriptor v) { return in_count_of_state(unsigned(v % 3)); }
  /// \cond SKIP_IN_MANUAL
  /// Internal: in_count() for a vertex in state `s`.
  static int in_count_of_state(unsigned s) { return s == unsigned(Atomic_operation::collapse) ? 3 : 2; }
  /// \endcond
  /// The `k`-th possible transition into `v` (the automaton reversed: the predecessor's state
  /// and the turn for the state entered) in `e`; `false` if that predecessor does not exist.
  bool in_edge(vertex_descriptor v, int k, State_machine_edge& e) const
  {
    State_machine_edge x;
    x.target = v;
    if(!set_in_edge(x, unsigned(v % 3), k)) return false;
    e = x;
    return true;
  }
  /// \cond SKIP_IN_MANUAL
  /// Internal: in_edge() for `e.target`, whose state is `s`; sets `e`'s source and turn.
  bool set_in_edge(State_machine_edge& e, unsigned s, int k) const
  {
    static constexpr unsigned char in_state[3][3] = {{0, 1, 0}, {0, 1, 2}, {1, 2, 0}};
    static constexpr unsigned char in_turn[3][3] = {{0, 1, 0}, {2, 0, 1}, {2, 0, 0}};
    const unsigned char turn = in_turn[s][k];
    const std::uint32_t p = m_predecessor[e.target - s + turn];
    if(p == no_continuation) return false;
    e.source = 3 * std::size_t(p) + in_state[s][k];
    e.turn = Turn(turn);
    return true;
  }
  /// \endcond
  /// The in-edges of `v` (a `BidirectionalGraph`, so that `boost::reverse_graph` searches
  /// backwards).
  std::pair<In_edge_iterator, In_edge_iterator> in_edges(vertex_descriptor v) const
  {
    return std::make_pair(In_edge_iterator(this, v, 0), In_edge_iterator(this, v, 3));
  }
  /// The number of in-edges of `v`.
  std::size_t in_degree(vertex_descriptor v) const
  {
    std::size_t n = 0;
    for(auto r = in_edges(v); r.first != r.second; ++r.first) ++n;
    return n;
  }

private:
  // The table from halfedge indices to halfedges; returns the size of the index space.
  std::size_t build_index_table()
  {
    std::size_t n = 0;
    for(halfedge_descriptor h : halfedges(*m_g))
      n = (std::max)(n, std::size_t(get(m_hidx, h)) + 1);
    m_halfedges.assign(n, Face_graph_traits::null_halfedge());
    for(halfedge_descriptor h : halfedges(*m_g))
      m_halfedges[get(m_hidx, h)] = h;
    return n;
  }

  static constexpr std::uint32_t no_continuation = (std::numeric_limits<std::uint32_t>::max)();
  const FaceGraph* m_g;
  Halfedge_index_map m_hidx;
  std::vector<halfedge_descriptor> m_halfedges;
  // 3 * index(h) + turn -> index of next_dual_halfedge(h, turn); no_continuation where h
  // has no out-edge
  std::vector<std::uint32_t> m_continuation;
  // 3 * index(h) + turn -> index of the dual halfedge whose `turn` continuation is h
  std::vector<std::uint32_t> m_predecessor;
};

} // namespace Quad_mesh_structure
} // namespace CGAL

/// \cond SKIP_IN_MANUAL
namespace boost {

/// `BidirectionalGraph` (hence `IncidenceGraph`) and `VertexListGraph` traits of the state-machine graph.
template <class FaceGraph>
struct graph_traits<CGAL::Quad_mesh_structure::State_machine_graph<FaceGraph> >
{
private:
  typedef CGAL::Quad_mesh_structure::State_machine_graph<FaceGraph> G;

public:
  struct traversal_category : public virtual boost::bidirectional_graph_tag,
                              public virtual boost::vertex_list_graph_tag
  {};
  typedef std::size_t vertex_descriptor;
  typedef CGAL::Quad_mesh_structure::State_machine_edge edge_descriptor;
  typedef boost::directed_tag directed_category;
  typedef boost::allow_parallel_edge_tag edge_parallel_category;
  typedef typename G::Out_edge_iterator out_edge_iterator;
  typedef boost::counting_iterator<std::size_t> vertex_iterator;
  typedef std::size_t degree_size_type;
  typedef std::size_t vertices_size_type;
  typedef typename G::In_edge_iterator in_edge_iterator;
  // Not a model of EdgeListGraph: this typedef exists only because boost::filtered_graph
  // names it unconditionally.
  typedef out_edge_iterator edge_iterator;
  typedef std::size_t edges_size_type;

  static vertex_descriptor null_vertex() { return (std::numeric_limits<std::size_t>::max)(); }
};

template <class FaceGraph>
struct graph_traits<const CGAL::Quad_mesh_structure::State_machine_graph<FaceGraph> >
  : public graph_traits<CGAL::Quad_mesh_structure::State_machine_graph<FaceGraph> >
{};

} // namespace boost
/// \endcond

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `IncidenceGraph` interface: the out-edges of graph vertex `v` of `g`.
template <class FaceGraph>
std::pair<typename State_machine_graph<FaceGraph>::Out_edge_iterator,
          typename State_machine_graph<FaceGraph>::Out_edge_iterator>
out_edges(std::size_t v, const State_machine_graph<FaceGraph>& g)
{
  return g.out_edges(v);
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `IncidenceGraph` interface: the number of out-edges of graph vertex `v` of `g`.
template <class FaceGraph>
std::size_t out_degree(std::size_t v, const State_machine_graph<FaceGraph>& g)
{
  return g.out_degree(v);
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `BidirectionalGraph` interface: the in-edges of `v`.
template <class FaceGraph>
std::pair<typename State_machine_graph<FaceGraph>::In_edge_iterator,
          typename State_machine_graph<FaceGraph>::In_edge_iterator>
in_edges(std::size_t v, const State_machine_graph<FaceGraph>& g)
{
  return g.in_edges(v);
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `BidirectionalGraph` interface: the number of in-edges of `v`.
template <class FaceGraph>
std::size_t in_degree(std::size_t v, const State_machine_graph<FaceGraph>& g)
{
  return g.in_degree(v);
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `BidirectionalGraph` interface: in-degree plus out-degree of `v`.
template <class FaceGraph>
std::size_t degree(std::size_t v, const State_machine_graph<FaceGraph>& g)
{
  return g.in_degree(v) + g.out_degree(v);
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `IncidenceGraph` interface: the source vertex of `e`.
template <class FaceGraph>
std::size_t source(const State_machine_edge& e, const State_machine_graph<FaceGraph>&)
{
  return e.source;
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `IncidenceGraph` interface: the target vertex of `e`.
template <class FaceGraph>
std::size_t target(const State_machine_edge& e, const State_machine_graph<FaceGraph>&)
{
  return e.target;
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `VertexListGraph` interface: all graph vertices of `g`, the integers from 0 up to
/// `num_vertices(g)` excluded, including those of removed halfedges (which have no out-edge).
template <class FaceGraph>
std::pair<boost::counting_iterator<std::size_t>, boost::counting_iterator<std::size_t> >
vertices(const State_machine_graph<FaceGraph>& g)
{
  return std::make_pair(boost::counting_iterator<std::size_t>(0),
                        boost::counting_iterator<std::size_t>(g.number_of_graph_vertices()));
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// BGL `VertexListGraph` interface: `g.number_of_graph_vertices()`.
template <class FaceGraph>
std::size_t num_vertices(const State_machine_graph<FaceGraph>& g)
{
  return g.number_of_graph_vertices();
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
