// Breadth-first search in the state-machine graph (boost::breadth_first_visit on a
// boost::filtered_graph), a hand-rolled BFS over the same filtered graph for comparison,
// and the post-evaluation of a cycle (the paper's face-visit rule with its two exceptions).
//
// Cost-weighted searches may run from both ends at once (bidirectional_cheapest_path(), the
// backward half over boost::reverse_graph; a cycle's ends are its start).
//
// Every per-search record is epoch-stamped: starting a search costs O(1) and a search costs
// what it visits, whatever the mesh size. What a search reads and writes of a graph vertex
// (colour, distance, predecessor) is one 12-byte record instead of four arrays (on the
// 92,628-quad dragon: 157 -> 113 ns per vertex reached, with the exclusion stamp then in the
// record), next to the vertex's record for the backward half of a bidirectional search.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_GP_SEARCH_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_GP_SEARCH_H

#include <CGAL/Quad_mesh_structure/State_machine_graph.h>
#include <CGAL/Quad_mesh_structure/internal/gp_context.h>
#include <CGAL/Quad_mesh_structure/internal/gp_execution.h>

#include <boost/graph/breadth_first_search.hpp>
#include <boost/graph/dijkstra_shortest_paths_no_color_map.hpp>
#include <boost/property_map/property_map.hpp>
#include <limits>
#include <boost/graph/filtered_graph.hpp>
#include <boost/graph/reverse_graph.hpp>
#include <boost/graph/graph_concepts.hpp>
#include <boost/property_map/property_map.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

constexpr std::uint32_t gp_npos32 = (std::numeric_limits<std::uint32_t>::max)();
constexpr std::size_t gp_npos = (std::numeric_limits<std::size_t>::max)();

template <class FaceGraph, class VertexPointMap>
class Gp_search
{
public:
  typedef Gp_context<FaceGraph, VertexPointMap> Context;
  typedef State_machine_graph<FaceGraph> Graph;
  typedef boost::graph_traits<FaceGraph> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::face_descriptor face_descriptor;

  // ---- filtered_graph predicates: small handles on the search state. (An own adapter that
  // tested a vertex's out-edges together, since they all enter one face, executed 9 % fewer
  // instructions on fertility but ran 8 % slower: filtered_graph's iterators inline whole.)
  struct Keep_vertex
  {
    const Gp_search* s = nullptr;
    // The backward half of a bidirectional search must enter its goal, the forward half's
    // source, which is excluded (a prefix vertex).
    std::size_t allowed = gp_npos;
    bool operator()(std::size_t v) const { return v == allowed || s->keep_vertex(v); }
  };
  struct Keep_transition
  {
    const Gp_search* s = nullptr;
    bool operator()(const State_machine_edge& e) const { return s->keep_transition(e); }
  };
  typedef boost::filtered_graph<Graph, Keep_transition, Keep_vertex> Filtered_graph;

  // ---- Per-vertex search record. `stamp` tells whether the other search fields belong to
  // the current search (m_epoch); `dc` packs distance << 3 | colour (boost's colours fit in
  // 3 bits).
  struct Vstate
  {
    std::uint32_t stamp = 0;
    std::uint32_t dc = 0;
    std::uint32_t pred = 0;
  };
  // A vertex's forward record and the backward one of bidirectional_cheapest_path() side by
  // side: the forward half reads the backward distance of every vertex it reaches.
  struct Vrecords
  {
    Vstate f, b;
  };
  static constexpr std::uint32_t no_distance = (1u << 29) - 1;
  // The record `r` of `v` (forward or backward), made current (listed in `reached`) on first
  // touch in this search.
  Vstate& touch_in(Vstate& r, std::vector<std::size_t>& reached, std::size_t v)
  {
    if(r.stamp != m_epoch) {
      r.stamp = m_epoch;
      r.dc = (no_distance << 3) | unsigned(boost::white_color);
      reached.push_back(v);
    }
    return r;
  }
  boost::default_color_type color_in(const Vstate& r) const
  {
    return r.stamp == m_epoch ? boost::default_color_type(r.dc & 7u) : boost::white_color;
  }
  Vstate& touch(std::size_t v) { return touch_in(m_vs[v].f, m_reached, v); }
  boost::default_color_type color(std::size_t v) const { return color_in(m_vs[v].f); }
  void set_color(std::size_t v, boost::default_color_type c)
  {
    Vstate& r = touch(v);
    r.dc = (r.dc & ~7u) | unsigned(c);
  }

  // ---- BFS plumbing
  struct Color_map
  {
    typedef std::size_t key_type;
    typedef boost::default_color_type value_type;
    typedef value_type reference;
    typedef boost::read_write_property_map_tag category;
    Gp_search* s = nullptr;
    friend value_type get(const Color_map& m, std::size_t v) { return m.s->color(v); }
    friend void put(const Color_map& m, std::size_t v, value_type c) { m.s->set_color(v, c); }
  };
  // Predecessors (Dijkstra's predecessor map) in the records.
  struct Pred_map
  {
    typedef std::size_t key_type;
    typedef std::size_t value_type;
    typedef value_type reference;
    typedef boost::read_write_property_map_tag category;
    Gp_search* s = nullptr;
    friend value_type get(const Pred_map& m, std::size_t v) { return m.s->m_vs[v].f.pred; }
    friend void put(const Pred_map& m, std::size_t v, value_type p) { m.s->touch(v).pred = std::uint32_t(p); }
  };
  // A FIFO over a reused vector whose empty() turns true once the goal is found: the
  // early exit of breadth_first_visit without exceptions.
  struct Buffer
  {
    typedef std::size_t value_type;
    typedef std::size_t size_type;
    std::vector<std::size_t>* q = nullptr;
    std::size_t head = 0;
    const bool* done = nullptr;
    void push(std::size_t v) { q->push_back(v); }
    void pop() { ++head; }
    std::size_t& top() { return (*q)[head]; }
    const std::size_t& top() const { return (*q)[head]; }
    bool empty() const { return *done || head == q->size(); }
    std::size_t size() const { return q->size() - head; }
  };
  struct Visitor : public boost::default_bfs_visitor
  {
    std::size_t goal = 0;
    Gp_search* s = nullptr;
    std::size_t* last = nullptr;
    bool* done = nullptr;
    template <class E, class G>
    void examine_edge(const E& e, const G&) const
    {
      if(!*done && e.target == goal) { *last = e.source; *done = true; }
    }
    template <class E, class G>
    void tree_edge(const E& e, const G&) const { s->touch(e.target).pred = std::uint32_t(e.source); }
  };

  explicit Gp_search(const Context& c) : m_c(c)
  {
    BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<Graph>));
    BOOST_CONCEPT_ASSERT((boost::VertexListGraphConcept<Graph>));
    BOOST_CONCEPT_ASSERT((boost::IncidenceGraphConcept<Filtered_graph>));
    BOOST_CONCEPT_ASSERT((boost::ReadWritePropertyMapConcept<Color_map, std::size_t>));
    const std::size_t nvert = c.smg.number_of_graph_vertices();
    m_vs.assign(nvert, Vrecords());
    m_forbid.assign(nvert, 0u);
    m_back_stamp.assign(nvert, 0);
    m_static_ok.assign(nvert, 0);
    for(std::size_t v = 0; v < nvert; ++v)
      m_static_ok[v] = statically_allowed(v) ? 1 : 0;
    mark_static_exclusions();
    m_fv_stamp.assign(c.nf, 0);
    m_fv_count.assign(c.nf, 0);
    m_fv_entry.assign(c.nf, gp_npos32);
    m_pe_stamp.assign(c.nf, 0);
    m_pe_count.assign(c.nf, 0);
    m_pe_entry.assign(c.nf, gp_npos32);
    m_face_of_halfedge.assign(c.nh, gp_npos32);
    for(halfedge_descriptor h : halfedges(*c.g))
      if(!is_border(h, *c.g))
        m_face_of_halfedge[c.hi(h)] = std::uint32_t(c.fi(face(h, *c.g)));
  }

  const Graph& graph() const { return m_c.smg; }
  Filtered_graph filtered_graph(std::size_t allowed = gp_npos) const
  {
    return Filtered_graph(m_c.smg, Keep_transition{this}, Keep_vertex{this, allowed});
  }

  // Static exclusions (Section 2.3, "Feature and singularity preservation").
  bool statically_allowed(std::size_t v) const
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor h = m_c.smg.dual_halfedge(v);
    if(h == GT::null_halfedge() || is_border(h, g) || is_border(opposite(h, g), g)) return false;
    const std::uint8_t hf = m_c.hflags[m_c.hi(h)];
    if(hf & gp_h_frozen) return false;
    const std::uint8_t fl = m_c.vflags[m_c.vi(target(h, g))], fr = m_c.vflags[m_c.vi(source(h, g))];
    if((fl | fr) & gp_v_frozen) return false;
    const Atomic_operation op = Graph::operation(v);
    if(op == Atomic_operation::collapse) {
      if((fl & gp_v_singular) && (fr & gp_v_singular) && !m_c.allow_singularity_merges) return false;
      if((fl & gp_v_feature) && (fr & gp_v_feature) && !(hf & gp_h_feature)) return false;
      return true;
    }
    if(hf & gp_h_feature) return false;
    const halfedge_descriptor t = opposite(h, g);
    const auto moved_to = op == Atomic_operation::shift_left ? source(prev(t, g), g) : target(next(t, g), g);
    return !(m_c.vflags[m_c.vi(moved_to)] & gp_v_frozen);
  }

  // One load: stamps of earlier calls are below the current epoch, static exclusions above.
  bool keep_vertex(std::size_t v) const { return m_forbid[v] < m_forbid_epoch; }

  // Blocks the transitions that pass through a face the prefix already visited, unless it
  // is the second pass the paper allows (straight, orthogonal to a first straight collapse
  // pass), and any transition through the start face but the one closing the cycle.
  bool keep_transition(const State_machine_edge& e) const
  {
    const std::uint32_t F = m_face_of_halfedge[e.target / 3];
    if(F == m_start_face) return e.target == m_goal;
    if(m_fv_stamp[F] != m_fv_epoch) return true;
    if(m_fv_count[F] >= 2 || m_fv_entry[F] == gp_npos32) return false;
    if(e.turn != Turn::straight || Graph::operation(e.source) != Graph::operation(e.target)) return false;
    return orthogonal(opposite(m_c.smg.dual_halfedge(e.source), *m_c.g), m_fv_entry[F]);
  }

  bool orthogonal(halfedge_descriptor entry, std::uint32_t first_entry) const
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor f = m_c.smg.halfedge_of_index(first_entry);
    return entry == next(f, g) || entry == prev(f, g);
  }

  // ---- search state management
  void new_call()
  {
    if(++m_forbid_epoch >= static_exclusion - shared_window) { // wrapped around: clear once every ~2^32 calls
      std::fill(m_forbid.begin(), m_forbid.end(), 0u);
      m_forbid_epoch = 1;
      mark_static_exclusions();
      stamp_shared_exclusions();
    } else if(!m_shared.empty() && m_forbid_epoch > m_shared_until) {
      stamp_shared_exclusions();
    }
  }
  // Never lowers a stamp: static and shared exclusions outlast the call.
  void forbid(std::size_t v) { if(m_forbid[v] < m_forbid_epoch) m_forbid[v] = m_forbid_epoch; }

  // Shared exclusions (GP_operator_finder::forbid_shifts_in_closings()): stamped with an
  // epoch `shared_window` calls ahead, so that they hold for the calls until then without
  // being stamped again; replacing them moves the calls' epoch past that stamp.
  void set_shared_exclusions(std::vector<std::size_t> vs)
  {
    if(!m_shared.empty()) m_forbid_epoch = m_shared_until; // lifts the old ones at the next call
    m_shared = std::move(vs);
    if(m_forbid_epoch >= static_exclusion - 2 * shared_window) { // keep the window below the static stamp
      std::fill(m_forbid.begin(), m_forbid.end(), 0u);
      m_forbid_epoch = 0;
      mark_static_exclusions();
    }
    stamp_shared_exclusions();
  }
  void lift_shared_exclusion(std::size_t v)
  {
    if(m_shared.empty() || m_forbid[v] != m_shared_until) return;
    m_forbid[v] = 0;
    m_lifted.push_back(v);
  }
  void restore_shared_exclusions()
  {
    for(std::size_t v : m_lifted) m_forbid[v] = m_shared_until;
    m_lifted.clear();
  }
  // Excludes `v` from every later search (as the static exclusions).
  void exclude(std::size_t v) { m_static_ok[v] = 0; m_forbid[v] = static_exclusion; }

  // The faces visited by the prefix v_0..v_k: visit i is the transition v_i -> v_{i+1}
  // through face(opposite(h_i)).
  void set_prefix(const std::vector<std::size_t>& prefix)
  {
    std::vector<unsigned>* arrays[] = {&m_fv_stamp};
    m_fv_epoch = m_fv_epoch_counter.next(arrays, 1);
    m_goal = prefix.front();
    m_start_face = m_face_of_halfedge[prefix.front() / 3];
    for(std::size_t i = 0; i + 1 < prefix.size(); ++i) {
      const std::size_t u = prefix[i], w = prefix[i + 1];
      const halfedge_descriptor e = opposite(m_c.smg.dual_halfedge(u), *m_c.g);
      const std::uint32_t F = m_face_of_halfedge[w / 3];
      const bool straight_collapse = Graph::operation(u) == Atomic_operation::collapse &&
                                     Graph::operation(w) == Atomic_operation::collapse &&
                                     m_c.smg.dual_halfedge(w) == next(next(e, *m_c.g), *m_c.g);
      if(m_fv_stamp[F] != m_fv_epoch) {
        m_fv_stamp[F] = m_fv_epoch;
        m_fv_count[F] = 1;
        m_fv_entry[F] = straight_collapse ? std::uint32_t(m_c.hi(e)) : gp_npos32;
      } else {
        ++m_fv_count[F];
      }
    }
  }

  /// Shortest path from `src` to `goal` (goal may equal src: a cycle) with
  /// boost::breadth_first_visit; `path` receives src .. last vertex before goal.
  /// Extra cost of a step into the collapse state (0: plain breadth-first search, shortest
  /// cycles). With a positive cost the search is BGL's Dijkstra over step weights
  /// 1 + cost * [collapse], so cycles that remove fewer faces are preferred.
  void set_collapse_cost(double c)
  {
    m_collapse_cost = c;
    // Integral costs (up to 64) take the bucket queue, others BGL's Dijkstra.
    m_icost = (c > 0 && c <= 64 && c == double(unsigned(c))) ? unsigned(c) : 0u;
  }
  double collapse_cost() const { return m_collapse_cost; }

  // Dijkstra's early exit: the next vertex is no closer than the best way into the goal.
  struct Dijkstra_done {};
  struct Dijkstra_visitor : public boost::default_dijkstra_visitor
  {
    std::size_t goal = 0;
    const Gp_search* s = nullptr;
    double* best = nullptr;
    std::size_t* last = nullptr;
    double collapse_cost = 0;
    template <class G>
    void examine_vertex(std::size_t u, const G&) const
    {
      if(s->distance(u) >= *best) throw Dijkstra_done();
    }
    template <class E, class G>
    void examine_edge(const E& e, const G&) const
    {
      if(e.target != goal) return;
      const double w = 1. + (State_machine_graph<FaceGraph>::operation(e.target) == Atomic_operation::collapse ? collapse_cost : 0.);
      if(s->distance(e.source) + w < *best) { *best = s->distance(e.source) + w; *last = e.source; }
    }
  };
  struct Step_weight
  {
    typedef State_machine_edge key_type;
    typedef double value_type;
    typedef double reference;
    typedef boost::readable_property_map_tag category;
    double collapse_cost = 0;
    friend double get(const Step_weight& w, const State_machine_edge& e)
    {
      return 1. + (State_machine_graph<FaceGraph>::operation(e.target) == Atomic_operation::collapse ? w.collapse_cost : 0.);
    }
  };

  // Distances valid in the current search only (stamped), so that a search costs what it
  // reaches instead of an initialisation over the whole graph; reached vertices are listed.
  double distance(std::size_t v) const
  {
    return m_vs[v].f.stamp == m_epoch ? m_dist[v] : (std::numeric_limits<double>::max)();
  }
  struct Dist_map
  {
    typedef std::size_t key_type;
    typedef double value_type;
    typedef double reference;
    typedef boost::read_write_property_map_tag category;
    Gp_search* s = nullptr;
    friend double get(const Dist_map& m, std::size_t v) { return m.s->distance(v); }
    friend void put(const Dist_map& m, std::size_t v, double d) { m.s->set_distance(v, d); }
  };
  void set_distance(std::size_t v, double d)
  {
    touch(v);
    m_dist[v] = d;
  }

  bool bgl_cheapest_path(std::size_t src, std::size_t goal, std::vector<std::size_t>& path)
  {
    const Filtered_graph fg = filtered_graph();
    if(m_dist.size() != m_vs.size()) m_dist.assign(m_vs.size(), 0.);
    new_search_epoch();
    double best = (std::numeric_limits<double>::max)();
    std::size_t last = gp_npos;
    Dijkstra_visitor vis;
    vis.goal = goal;
    vis.s = this;
    vis.best = &best;
    vis.last = &last;
    vis.collapse_cost = m_collapse_cost;
    Step_weight w;
    w.collapse_cost = m_collapse_cost;
    Dist_map dm;
    dm.s = this;
    Pred_map pm;
    pm.s = this;
    put(dm, src, 0.);
    put(pm, src, src);
    try {
      boost::dijkstra_shortest_paths_no_color_map_no_init(fg, src, pm, dm, w,
        boost::typed_identity_property_map<std::size_t>(), std::less<double>(), boost::closed_plus<double>(),
        (std::numeric_limits<double>::max)(), 0., vis);
    } catch(const Dijkstra_done&) {}
    m_last_visited = m_reached.size();
    return last != gp_npos && reconstruct(src, last, path);
  }

  // src .. last along the predecessors in the records (every search variant records them).
  bool reconstruct(std::size_t src, std::size_t last, std::vector<std::size_t>& path) const
  {
    path.clear();
    for(std::size_t v = last; v != src; v = m_vs[v].f.pred) {
      path.push_back(v);
      if(path.size() > m_reached.size() || m_vs[v].f.pred == v) return false; // corrupt chain: cannot happen
    }
    path.push_back(src);
    std::reverse(path.begin(), path.end());
    return true;
  }

  // ---- Dijkstra as breadth_first_visit over a bucket queue (Dial's algorithm). The step
  // weights are the integers 1 and 1 + collapse cost; BGL's Dijkstra is the same
  // breadth_first_visit loop over a d-ary heap with decrease-key, which here cost twice as
  // much as the plain breadth-first search. A vertex that gets closer is pushed again; the
  // entry it leaves behind is skipped when met.
  unsigned idistance(std::size_t v) const
  {
    const Vstate& r = m_vs[v].f;
    return r.stamp == m_epoch ? (r.dc >> 3) : no_distance;
  }
  void set_idistance(std::size_t v, unsigned d)
  {
    Vstate& r = touch(v);
    r.dc = (d << 3) | (r.dc & 7u);
  }
  unsigned step_weight(std::size_t target) const
  {
    return 1u + (Graph::operation(target) == Atomic_operation::collapse ? m_icost : 0u);
  }
  // ---- A* (Hart, Nilsson, Raphael 1968) lower bound: every transition enters an adjacent
  // face and costs at least 1, so the number of faces between a vertex's face and the goal's
  // is a consistent lower bound of the cost left. Computed by a breadth-first search over
  // faces from the goal's face, expanded lazily (only as far as the closing asks) and kept
  // for every search towards the same face (the restarts of one closing). Measured on the
  // optimizer: dragon (23157 quads) reached 302 M instead of 526 M vertices; fertility
  // (3357) about as many as Dijkstra, the face search then costing 25 % more time.
  void aim_at(std::uint32_t goal_face)
  {
    if(goal_face == m_fd_source && m_fd_stamp[goal_face] == m_fd_epoch) return;
    std::vector<unsigned>* arrays[] = {&m_fd_stamp};
    m_fd_epoch = m_fd_epoch_counter.next(arrays, 1);
    m_fd_source = goal_face;
    m_fd_queue.clear();
    m_fd_head = 0;
    m_fd_stamp[goal_face] = m_fd_epoch;
    m_fd[goal_face] = 0;
    m_fd_queue.push_back(goal_face);
  }
  // Whether the cost-weighted searches are goal-directed (A*) or plain Dijkstra (the same
  // costs; other ties).
  void set_goal_directed(bool b)
  {
    m_astar = b;
    if(!b || !m_fadj_begin.empty()) return;
    // Face adjacency across interior edges (CSR), built only for a goal-directed finder.
    const Context& c = m_c;
    m_fadj_begin.assign(c.nf + 1, 0);
    for(face_descriptor f : faces(*c.g))
      for(halfedge_descriptor h : halfedges_around_face(halfedge(f, *c.g), *c.g))
        if(!is_border(opposite(h, *c.g), *c.g)) ++m_fadj_begin[c.fi(f) + 1];
    for(std::size_t i = 0; i < c.nf; ++i) m_fadj_begin[i + 1] += m_fadj_begin[i];
    m_fadj.assign(m_fadj_begin[c.nf], 0);
    for(face_descriptor f : faces(*c.g)) {
      std::uint32_t k = m_fadj_begin[c.fi(f)];
      for(halfedge_descriptor h : halfedges_around_face(halfedge(f, *c.g), *c.g))
        if(!is_border(opposite(h, *c.g), *c.g)) m_fadj[k++] = std::uint32_t(c.fi(face(opposite(h, *c.g), *c.g)));
    }
    m_fd_stamp.assign(c.nf, 0);
    m_fd.assign(c.nf, 0);
  }
  // Faces between v's face and the goal's; no_distance if none leads there.
  unsigned lower_bound_to_goal(std::size_t v)
  {
    const std::uint32_t F = m_face_of_halfedge[v / 3];
    if(F == gp_npos32) return no_distance;
    while(m_fd_stamp[F] != m_fd_epoch) {
      if(m_fd_head == m_fd_queue.size()) return no_distance;
      const std::uint32_t f = m_fd_queue[m_fd_head++];
      for(std::uint32_t k = m_fadj_begin[f]; k < m_fadj_begin[f + 1]; ++k) {
        const std::uint32_t n = m_fadj[k];
        if(m_fd_stamp[n] == m_fd_epoch) continue;
        m_fd_stamp[n] = m_fd_epoch;
        m_fd[n] = m_fd[f] + 1;
        m_fd_queue.push_back(n);
      }
    }
    return m_fd[F];
  }

  // A bucket of the bucket queues: (vertex, distance when pushed) entries in a vector used
  // up to `n`, so that a push is inline (std::vector::emplace_back was an out-of-line call
  // per push, 2.5 % of fertility's instructions).
  struct Bucket
  {
    typedef std::pair<std::uint32_t, std::uint32_t> Entry;
    std::vector<Entry> v;
    std::size_t n = 0;
    void push(std::uint32_t vertex, std::uint32_t d)
    {
      if(n == v.size()) v.resize(2 * n + 16);
      v[n++] = Entry(vertex, d);
    }
    bool empty() const { return n == 0; }
    const Entry& back() const { return v[n - 1]; }
    void pop_back() { --n; }
    void clear() { n = 0; }
  };

  // Buckets by g + lower bound (A*; without the bound, Dial's Dijkstra). With a consistent
  // bound the keys popped never decrease and a step raises the key by at most its weight
  // + 1, so icost + 3 buckets in a ring hold every live entry.
  struct Bucket_buffer
  {
    typedef std::size_t value_type;
    typedef std::size_t size_type;
    Gp_search* s = nullptr;
    const bool* done = nullptr;
    mutable unsigned current = 0;  // the distance being settled
    mutable std::size_t count = 0; // entries, stale ones included
    mutable bool settled = false;  // the back of bucket(current) is live (no push since)
    // A ring of a power of two buckets: a mask instead of a division per access (the
    // division was the hottest instruction of the search).
    Bucket& bucket(unsigned d) const { return s->m_buckets[d & s->m_bucket_mask]; }
    void push(std::size_t v)
    {
      const unsigned d = s->idistance(v);
      const unsigned lb = s->m_astar ? s->lower_bound_to_goal(v) : 0u;
      if(lb == no_distance) return; // the goal's face is out of reach
      bucket(d + lb).push(std::uint32_t(v), d);
      ++count;
      settled = false;
    }
    // Moves to the closest live entry (weights are below the number of buckets, so the
    // bucket of `current` holds distance `current` only).
    void settle() const
    {
      if(settled) return;
      while(count > 0) {
        auto& b = bucket(current);
        if(b.empty()) { ++current; continue; }
        if(s->idistance(b.back().first) == b.back().second) { settled = true; return; }
        b.pop_back();
        --count;
      }
    }
    std::size_t top() const { settle(); return bucket(current).back().first; }
    void pop() { settle(); bucket(current).pop_back(); --count; settled = false; }
    bool empty() const { if(*done) return true; settle(); return count == 0; }
    std::size_t size() const { return count; }
  };
  struct Bucket_visitor : public boost::default_bfs_visitor
  {
    Gp_search* s = nullptr;
    Bucket_buffer* q = nullptr;
    std::size_t goal = 0;
    unsigned* best = nullptr;
    std::size_t* last = nullptr;
    bool* done = nullptr;
    mutable unsigned du = 0; // the distance of the vertex examined (the source of its edges)
    template <class G>
    void examine_vertex(std::size_t u, const G&) const
    {
      // The key popped bounds every way in left from below: the best one found is the cheapest.
      if(q->current >= *best) *done = true;
      du = s->idistance(u);
    }
    template <class E, class G>
    void examine_edge(const E& e, const G&) const
    {
      if(*done || e.target != goal) return;
      const unsigned d = du + s->step_weight(e.target);
      if(d < *best) { *best = d; *last = e.source; }
      // Without a lower bound the first way into the goal is the cheapest: every edge into
      // a vertex weighs the same (the weight depends on the target's state only) and the
      // vertices are examined in order of distance. (With A*, the way found first may not be.)
      if(!s->m_astar) *done = true;
    }
    template <class E, class G>
    void tree_edge(const E& e, const G&) const
    {
      s->set_idistance(e.target, du + s->step_weight(e.target));
      s->m_vs[e.target].f.pred = std::uint32_t(e.source);
    }
    template <class E, class G>
    void gray_target(const E& e, const G&) const
    {
      const unsigned d = du + s->step_weight(e.target);
      if(d < s->idistance(e.target)) {
        s->set_idistance(e.target, d);
        s->m_vs[e.target].f.pred = std::uint32_t(e.source);
        q->push(e.target);
      }
    }
  };

  bool bucket_cheapest_path(std::size_t src, std::size_t goal, std::vector<std::size_t>& path)
  {
    new_search_epoch();
    if(m_astar) aim_at(m_start_face);
    std::size_t ring = 1;
    while(ring < m_icost + 3) ring *= 2;
    m_buckets.resize(ring);
    m_bucket_mask = unsigned(ring - 1);
    for(auto& b : m_buckets) b.clear();
    unsigned best = (std::numeric_limits<unsigned>::max)();
    std::size_t last = gp_npos;
    bool done = false;
    Bucket_buffer Q;
    Q.s = this;
    Q.done = &done;
    Bucket_visitor vis;
    vis.s = this;
    vis.q = &Q;
    vis.goal = goal;
    vis.best = &best;
    vis.last = &last;
    vis.done = &done;
    Color_map cm;
    cm.s = this;
    set_idistance(src, 0u);
    m_vs[src].f.pred = std::uint32_t(src);
    const Filtered_graph fg = filtered_graph();
    boost::breadth_first_visit(fg, src, Q, vis, cm);
    m_last_visited = m_reached.size();
    return last != gp_npos && reconstruct(src, last, path);
  }

  // ---- Bidirectional Dijkstra (Pohl 1971): the bucket-queue search of
  // bucket_cheapest_path() from the source, and the same search from the goal over
  // boost::reverse_graph of the same filtered graph, each a boost::breadth_first_visit
  // resumed one distance level at a time (the smaller queue goes next), until the cheapest
  // meeting found costs no more than the two closest unsettled keys together. Cheapest
  // paths cost the same as one-way Dijkstra's (ties may go another way). Measured on the
  // optimizer's closings, the vertices within half the cost of the source and of the goal
  // were 61 % of those the one-way search reached on fertility and 36 % on dragon.
  //
  // Backward records: B(v) is the cost of the way on from v to the goal (the weights of the
  // vertices after v), `pred` the next vertex towards the goal.
  Vstate& touch_b(std::size_t v) { return touch_in(m_vs[v].b, m_reached_b, v); }
  unsigned bdistance(std::size_t v) const
  {
    const Vstate& r = m_vs[v].b;
    return r.stamp == m_epoch ? (r.dc >> 3) : no_distance;
  }
  void set_bdistance(std::size_t v, unsigned d)
  {
    Vstate& r = touch_b(v);
    r.dc = (d << 3) | (r.dc & 7u);
  }
  struct Color_map_b
  {
    typedef std::size_t key_type;
    typedef boost::default_color_type value_type;
    typedef value_type reference;
    typedef boost::read_write_property_map_tag category;
    Gp_search* s = nullptr;
    friend value_type get(const Color_map_b& m, std::size_t v) { return m.s->color_b(v); }
    friend void put(const Color_map_b& m, std::size_t v, value_type c) { m.s->set_color_b(v, c); }
  };
  boost::default_color_type color_b(std::size_t v) const { return color_in(m_vs[v].b); }
  void set_color_b(std::size_t v, boost::default_color_type c)
  {
    Vstate& r = touch_b(v);
    r.dc = (r.dc & ~7u) | unsigned(c);
  }
  // One direction's bucket queue; empty() also turns true once the closest live entry lies
  // beyond `limit` (the pause that lets the other direction go), or when the search is done.
  struct Bidi_buffer
  {
    typedef std::size_t value_type;
    typedef std::size_t size_type;
    Gp_search* s = nullptr;
    bool backward = false;
    std::size_t end = gp_npos;  // the other direction's start: reached, never expanded ...
    std::size_t root = gp_npos; // ... unless it is this direction's own (a cycle: src == goal)
    std::vector<Bucket>* buckets = nullptr;
    unsigned mask = 0;
    const bool* done = nullptr;
    unsigned limit = 0;
    mutable unsigned current = 0;
    mutable std::size_t count = 0;
    mutable bool settled = false;
    unsigned dist(std::size_t v) const { return backward ? s->bdistance(v) : s->idistance(v); }
    Bucket& bucket(unsigned d) const { return (*buckets)[d & mask]; }
    void push(std::size_t v)
    {
      if(v == end && v != root) return;
      const unsigned d = dist(v);
      bucket(d).push(std::uint32_t(v), d);
      ++count;
      settled = false;
    }
    void settle() const
    {
      if(settled) return;
      while(count > 0) {
        auto& b = bucket(current);
        if(b.empty()) { ++current; continue; }
        if(dist(b.back().first) == b.back().second) { settled = true; return; }
        b.pop_back();
        --count;
      }
    }
    std::size_t top() const { settle(); return bucket(current).back().first; }
    void pop() { settle(); bucket(current).pop_back(); --count; settled = false; }
    bool empty() const { if(*done) return true; settle(); return count == 0 || current > limit; }
    std::size_t size() const { return count; }
    bool exhausted() const { settle(); return count == 0; }
    unsigned key() const { settle(); return count == 0 ? no_distance : current; }
  };
  struct Bidi_meeting
  {
    unsigned cost = (std::numeric_limits<unsigned>::max)();
    std::size_t forward = gp_npos, backward = gp_npos; // the edge forward -> backward joining the halves
    void offer(unsigned c, std::size_t f, std::size_t b)
    {
      if(c < cost) { cost = c; forward = f; backward = b; }
    }
  };
  struct Bidi_forward_visitor : public boost::default_bfs_visitor
  {
    Gp_search* s = nullptr;
    Bidi_meeting* meet = nullptr;
    Bidi_buffer* q = nullptr;
    unsigned other_key = 0; // the backward direction's closest unsettled key
    bool* done = nullptr;
    mutable unsigned du = 0;
    template <class G>
    void examine_vertex(std::size_t u, const G&) const
    {
      if(q->current + other_key >= meet->cost) *done = true;
      du = s->idistance(u);
    }
    template <class E, class G>
    void examine_edge(const E& e, const G&) const
    {
      const unsigned b = s->bdistance(e.target);
      if(b != no_distance) meet->offer(du + s->step_weight(e.target) + b, e.source, e.target);
    }
    template <class E, class G>
    void tree_edge(const E& e, const G&) const
    {
      s->set_idistance(e.target, du + s->step_weight(e.target));
      s->m_vs[e.target].f.pred = std::uint32_t(e.source);
    }
    template <class E, class G>
    void gray_target(const E& e, const G&) const
    {
      const unsigned d = du + s->step_weight(e.target);
      if(d < s->idistance(e.target)) {
        s->set_idistance(e.target, d);
        s->m_vs[e.target].f.pred = std::uint32_t(e.source);
        q->push(e.target);
      }
    }
  };
  // Over the reverse graph: an edge w -> p there is the transition p -> w, which costs w's
  // weight.
  struct Bidi_backward_visitor : public boost::default_bfs_visitor
  {
    Gp_search* s = nullptr;
    Bidi_meeting* meet = nullptr;
    Bidi_buffer* q = nullptr;
    unsigned other_key = 0;
    bool* done = nullptr;
    mutable unsigned bw = 0; // B(w) + w's weight: what the way through w costs from a predecessor on
    template <class G>
    void examine_vertex(std::size_t w, const G&) const
    {
      if(q->current + other_key >= meet->cost) *done = true;
      bw = s->bdistance(w) + s->step_weight(w);
    }
    template <class E, class G>
    void examine_edge(const E& e, const G& g) const
    {
      const std::size_t p = boost::target(e, g);
      const unsigned f = s->idistance(p);
      if(f != no_distance) meet->offer(f + bw, p, boost::source(e, g));
    }
    template <class E, class G>
    void tree_edge(const E& e, const G& g) const
    {
      const std::size_t p = boost::target(e, g);
      s->set_bdistance(p, bw);
      s->m_vs[p].b.pred = std::uint32_t(boost::source(e, g));
    }
    template <class E, class G>
    void gray_target(const E& e, const G& g) const
    {
      const std::size_t p = boost::target(e, g);
      if(bw < s->bdistance(p)) {
        s->set_bdistance(p, bw);
        s->m_vs[p].b.pred = std::uint32_t(boost::source(e, g));
        q->push(p);
      }
    }
  };

  // Whether cost-weighted searches between distinct vertices run in both directions.
  void set_bidirectional(bool b) { m_bidirectional = b; }
  bool bidirectional() const { return m_bidirectional; }

  bool bidirectional_cheapest_path(std::size_t src, std::size_t goal, std::vector<std::size_t>& path)
  {
    new_search_epoch();
    m_reached_b.clear();
    std::size_t ring = 1;
    while(ring < m_icost + 3) ring *= 2;
    m_buckets.resize(ring);
    m_buckets_b.resize(ring);
    for(auto& b : m_buckets) b.clear();
    for(auto& b : m_buckets_b) b.clear();
    bool done = false;
    Bidi_meeting meet;
    Bidi_buffer F, B;
    F.s = B.s = this;
    F.done = B.done = &done;
    F.mask = B.mask = unsigned(ring - 1);
    F.buckets = &m_buckets;
    B.buckets = &m_buckets_b;
    B.backward = true;
    F.end = B.root = goal;
    B.end = F.root = src;
    Bidi_forward_visitor fv;
    fv.s = this;
    fv.meet = &meet;
    fv.q = &F;
    fv.done = &done;
    Bidi_backward_visitor bv;
    bv.s = this;
    bv.meet = &meet;
    bv.q = &B;
    bv.done = &done;
    Color_map cm;
    cm.s = this;
    Color_map_b cmb;
    cmb.s = this;
    set_idistance(src, 0u);
    m_vs[src].f.pred = std::uint32_t(src);
    set_bdistance(goal, 0u);
    m_vs[goal].b.pred = std::uint32_t(goal);
    const Filtered_graph fg = filtered_graph();
    const Filtered_graph bg = filtered_graph(src);
    const auto rg = boost::make_reverse_graph(bg);
    const std::size_t* none = nullptr;
    // Seeds both queues (limit 0: the sources only), then one level of the smaller queue
    // at a time.
    F.limit = 0;
    boost::breadth_first_visit(fg, &src, &src + 1, F, fv, cm);
    B.limit = 0;
    bv.other_key = F.key();
    boost::breadth_first_visit(rg, &goal, &goal + 1, B, bv, cmb);
    while(!done) {
      if(F.exhausted() || B.exhausted()) break; // the meeting found, if any, is the cheapest
      if(F.key() + B.key() >= meet.cost) break;
      if(F.size() <= B.size()) {
        F.limit = F.key();
        fv.other_key = B.key();
        boost::breadth_first_visit(fg, none, none, F, fv, cm);
      } else {
        B.limit = B.key();
        bv.other_key = F.key();
        boost::breadth_first_visit(rg, none, none, B, bv, cmb);
      }
    }
    m_last_visited = m_reached.size() + m_reached_b.size();
    if(meet.forward == gp_npos) return false;
    if(!reconstruct(src, meet.forward, path)) return false;
    for(std::size_t v = meet.backward; v != goal; v = m_vs[v].b.pred) {
      path.push_back(v);
      if(path.size() > m_reached.size() + m_reached_b.size() || m_vs[v].b.pred == v) return false; // cannot happen
    }
    return true;
  }

  // The vertices the last failed search reached: none of them leads to the goal.
  const std::vector<std::size_t>& last_reached() const { return m_reached; }

  // Whether no path of the filtered graph leads from `src` into `goal`, decided by searching
  // backwards from `goal` over the same filters: true if the vertices that can reach it run
  // out (within `budget`) without meeting `src`. A search that cannot succeed otherwise
  // explores everything reachable from `src` (on a large mesh, the whole graph); this answers
  // the same, usually after a handful of vertices (the goal is boxed in by the prefix and
  // the forbidden shifts).
  bool goal_unreachable(std::size_t src, std::size_t goal, std::size_t budget)
  {
    if(!keep_vertex(goal)) return true; // filtered_graph drops every edge into it
    if(++m_back_epoch == 0) { std::fill(m_back_stamp.begin(), m_back_stamp.end(), 0u); m_back_epoch = 1; }
    m_back_queue.clear();
    m_back_queue.push_back(goal);
    m_back_stamp[goal] = m_back_epoch;
    for(std::size_t head = 0; head < m_back_queue.size(); ++head) {
      const std::size_t w = m_back_queue[head];
      for(int k = 0; k < Graph::in_count(w); ++k) {
        State_machine_edge e;
        if(!m_c.smg.in_edge(w, k, e) || !keep_transition(e)) continue;
        if(e.source == src) return false;
        if(!keep_vertex(e.source) || m_back_stamp[e.source] == m_back_epoch) continue;
        m_back_stamp[e.source] = m_back_epoch;
        if(m_back_queue.size() >= budget) return false; // undecided: search forwards
        m_back_queue.push_back(e.source);
      }
    }
    return true;
  }

  bool bgl_shortest_path(std::size_t src, std::size_t goal, std::vector<std::size_t>& path)
  {
    // Budget 256: the least total work (both directions) measured on fertility and dragon.
    if(goal_unreachable(src, goal, 256)) {
      m_last_visited = m_back_queue.size();
      m_reached.clear(); // last_reached(): this search reached nothing forwards
      return false;
    }
    if(m_collapse_cost > 0) {
      if(m_icost > 0 && m_bidirectional && !m_astar) return bidirectional_cheapest_path(src, goal, path);
      return m_icost > 0 ? bucket_cheapest_path(src, goal, path) : bgl_cheapest_path(src, goal, path);
    }
    new_search_epoch();
    m_queue.clear();
    bool done = false;
    std::size_t last = gp_npos;
    Buffer Q;
    Q.q = &m_queue;
    Q.done = &done;
    Visitor vis;
    vis.goal = goal;
    vis.s = this;
    vis.last = &last;
    vis.done = &done;
    Color_map cm;
    cm.s = this;
    const Filtered_graph fg = filtered_graph();
    boost::breadth_first_visit(fg, src, Q, vis, cm);
    m_last_visited = m_queue.size();
    if(!done) return false;
    return reconstruct(src, last, path);
  }

  /// The same search, hand-rolled over the same filtered graph (the reference for the
  /// BGL overhead measured in the benchmark).
  bool hand_rolled_shortest_path(std::size_t src, std::size_t goal, std::vector<std::size_t>& path)
  {
    new_search_epoch();
    m_queue.clear();
    m_queue.push_back(src);
    set_color(src, boost::gray_color);
    const Graph& G = m_c.smg;
    for(std::size_t head = 0; head < m_queue.size(); ++head) {
      const std::size_t u = m_queue[head];
      const int d = int(G.out_degree(u));
      for(int k = 0; k < d; ++k) {
        const State_machine_edge e = G.out_edge(u, k);
        if(!keep_vertex(e.target) || !keep_transition(e)) continue;
        if(e.target == goal) { m_last_visited = m_queue.size(); return reconstruct(src, u, path); }
        if(color(e.target) != boost::white_color) continue;
        set_color(e.target, boost::gray_color);
        m_vs[e.target].f.pred = std::uint32_t(u);
        m_queue.push_back(e.target);
      }
    }
    m_last_visited = m_queue.size();
    return false;
  }

  std::size_t last_number_of_visited_vertices() const { return m_last_visited; }

  /// Post-evaluation of a closed cycle (Section 2.3): a face may be visited twice only by a
  /// straight collapse pass followed by a straight orthogonal pass, and the start face only
  /// by the closing visit. Returns the index of the first illegal visit (visit k enters
  /// face(opposite(h_k)) by step k), or gp_npos; counts the steps the execution will skip
  /// (the second pass' exit step) and the predicted number of removed faces.
  std::size_t post_evaluate(const std::vector<std::size_t>& cycle, long& predicted_removed_faces)
  {
    const FaceGraph& g = *m_c.g;
    std::vector<unsigned>* arrays[] = {&m_pe_stamp};
    const unsigned ep = m_pe_epoch_counter.next(arrays, 1);
    const std::size_t n = cycle.size();
    const std::uint32_t start_face = m_face_of_halfedge[cycle.front() / 3];
    long collapses = 0, skipped_collapses = 0;
    for(std::size_t k = 0; k < n; ++k)
      if(Graph::operation(cycle[k]) == Atomic_operation::collapse) ++collapses;
    for(std::size_t k = 0; k < n; ++k) {
      const std::size_t u = cycle[k], w = cycle[(k + 1) % n];
      const halfedge_descriptor e = opposite(m_c.smg.dual_halfedge(u), g);
      const std::uint32_t F = m_face_of_halfedge[m_c.hi(e)];
      if(F == gp_npos32) return k;
      if(F == start_face && k + 1 != n) return k;
      const bool straight = m_c.smg.dual_halfedge(w) == next(next(e, g), g);
      const Atomic_operation su = Graph::operation(u), sw = Graph::operation(w);
      if(m_pe_stamp[F] != ep) {
        m_pe_stamp[F] = ep;
        m_pe_count[F] = 1;
        m_pe_entry[F] = (straight && su == Atomic_operation::collapse && sw == Atomic_operation::collapse)
                          ? std::uint32_t(m_c.hi(e)) : gp_npos32;
        continue;
      }
      if(m_pe_count[F] == 1 && m_pe_entry[F] != gp_npos32 && straight && su == sw &&
         orthogonal(e, m_pe_entry[F]) && k + 1 != n) {
        m_pe_count[F] = 2;
        if(sw == Atomic_operation::collapse) ++skipped_collapses;
        continue;
      }
      return k;
    }
    predicted_removed_faces = collapses - skipped_collapses;
    return gp_npos;
  }

private:
  static constexpr unsigned static_exclusion = (std::numeric_limits<unsigned>::max)();
  static constexpr unsigned shared_window = 1u << 16;
  void stamp_shared_exclusions()
  {
    m_shared_until = m_forbid_epoch + shared_window;
    for(std::size_t v : m_shared)
      if(m_forbid[v] != static_exclusion) m_forbid[v] = m_shared_until;
  }
  void mark_static_exclusions()
  {
    for(std::size_t v = 0; v < m_static_ok.size(); ++v)
      if(!m_static_ok[v]) m_forbid[v] = static_exclusion;
  }
  void new_search_epoch()
  {
    if(++m_epoch == 0) { // wrapped around: clear once every 2^32 searches
      for(Vrecords& r : m_vs) r.f.stamp = r.b.stamp = 0;
      m_epoch = 1;
    }
    m_reached.clear();
  }

public:
  // Read by the property maps' free get/put (friends of those maps, not of this class).
  std::vector<Vrecords> m_vs;

private:
  const Context& m_c;
  Epoch m_fv_epoch_counter, m_pe_epoch_counter;
  unsigned m_forbid_epoch = 0, m_fv_epoch = 0;
  std::uint32_t m_epoch = 0; // the current search (Vstate::stamp)
  double m_collapse_cost = 0;
  std::vector<double> m_dist; // BGL's Dijkstra (non-integral costs) only
  std::vector<std::size_t> m_reached;
  // bidirectional_cheapest_path(): the backward records and what they reached
  bool m_bidirectional = false;
  std::vector<std::size_t> m_reached_b;
  std::vector<Bucket> m_buckets_b;
  unsigned m_icost = 0;
  std::vector<Bucket> m_buckets;
  unsigned m_bucket_mask = 0;
  std::vector<std::uint8_t> m_static_ok;
  // The exclusion stamps (see keep_vertex()), apart from the search records: the shared
  // exclusions of a helix's closings stamp ~16,000 vertices on fertility, a cache line each
  // in the records (13 % of its misses of a simulated 1 MB L2), 16 per line here.
  std::vector<std::uint32_t> m_forbid;
  std::vector<unsigned> m_fv_stamp, m_pe_stamp;
  std::vector<std::uint8_t> m_fv_count, m_pe_count;
  std::vector<std::uint32_t> m_fv_entry, m_pe_entry;
  std::vector<std::uint32_t> m_face_of_halfedge;
  // A* lower bound (aim_at(), lower_bound_to_goal())
  bool m_astar = false;
  std::vector<std::uint32_t> m_fadj_begin, m_fadj;
  std::vector<unsigned> m_fd_stamp;
  std::vector<std::uint32_t> m_fd, m_fd_queue;
  Epoch m_fd_epoch_counter;
  unsigned m_fd_epoch = 0;
  std::uint32_t m_fd_source = gp_npos32;
  std::size_t m_fd_head = 0;
  std::vector<std::size_t> m_queue;
  std::vector<unsigned> m_back_stamp; // goal_unreachable(): vertices met, by epoch
  unsigned m_back_epoch = 0;
  std::vector<std::size_t> m_back_queue;
  std::size_t m_goal = 0;
  std::uint32_t m_start_face = gp_npos32;
  std::vector<std::size_t> m_shared, m_lifted; // shared exclusions, and those lifted for a call
  unsigned m_shared_until = 0;
  std::size_t m_last_visited = 0;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
