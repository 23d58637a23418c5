// Execution of GP-operators: the atomic operations shift left / collapse / shift right on a
// polygon mesh that tolerates triangles, pentagons and 2-gons between steps, with an undo
// log so that a trial run can be rolled back exactly (the strong guarantee) and a trial
// costs what the operator touches, never a mesh copy.
//
// Conventions (see dual_halfedge.h and ../shared/notes/gp-operators.md): a step names the
// halfedge h of the face A the walker leaves; t = opposite(h) lies in B, L = target(h),
// R = source(h), L' = source(prev(t)), R' = target(next(t)).
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_GP_EXECUTION_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_GP_EXECUTION_H

#include <CGAL/Quad_mesh_structure/internal/gp_context.h>

#include <CGAL/boost/graph/iterator.h>
#include <CGAL/Kernel/global_functions.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// Why a GP-operator could or could not be executed.
enum class GP_execution_status {
  success = 0,
  empty_operator,          ///< no steps
  not_realizable,          ///< a step's halfedge is gone or not in the face the walker stands in
  degenerate_face,         ///< the face the walker enters collapses to a 2-gon before the end
  feature_shift,           ///< a shift of a feature edge
  frozen_element,          ///< an operation on a user-frozen edge or vertex
  singularity_merge,       ///< a collapse merges two (possibly merged) singular vertices
  feature_merge,           ///< a collapse merges two feature lines
  link_condition,          ///< a collapse would create a double edge, a pinch or a folded face
  non_manifold,            ///< the result is not a manifold polygon mesh around the operator
  not_all_quad,            ///< a face touched by the operator is not a quad at the end
  singularities_changed,   ///< the multiset of singular valences changed
  wrong_face_count         ///< removed faces differ from the operator's prediction
};

/// A short English description of `s`.
inline const char* to_string(GP_execution_status s)
{
  switch(s) {
    case GP_execution_status::success: return "success";
    case GP_execution_status::empty_operator: return "empty operator";
    case GP_execution_status::not_realizable: return "not realizable";
    case GP_execution_status::degenerate_face: return "entered face degenerates";
    case GP_execution_status::feature_shift: return "shift of a feature edge";
    case GP_execution_status::frozen_element: return "operation on a frozen edge or vertex";
    case GP_execution_status::singularity_merge: return "merge of singular vertices";
    case GP_execution_status::feature_merge: return "merge of feature lines";
    case GP_execution_status::link_condition: return "link condition violated";
    case GP_execution_status::non_manifold: return "non-manifold result";
    case GP_execution_status::not_all_quad: return "result not all-quad";
    case GP_execution_status::singularities_changed: return "singular valences changed";
    case GP_execution_status::wrong_face_count: return "removed faces differ from prediction";
  }
  return "unknown";
}

namespace internal {

struct Gp_walk_result
{
  GP_execution_status status = GP_execution_status::success;
  std::size_t failed_step = 0;   // index of the failing step, or the number of steps for a final check
  std::size_t removed_faces = 0;
  std::size_t skipped_steps = 0;
  bool ok() const { return status == GP_execution_status::success; }
};

// Epoch-stamped scratch arrays: resetting them costs O(1), so every trial pays only for
// the elements it touches.
class Epoch
{
public:
  unsigned next(std::vector<unsigned>* const* arrays, std::size_t n)
  {
    if(++m_value == 0) { // wrapped around: clear once every 2^32 uses
      for(std::size_t i = 0; i < n; ++i)
        std::fill(arrays[i]->begin(), arrays[i]->end(), 0u);
      m_value = 1;
    }
    return m_value;
  }
  unsigned value() const { return m_value; }

private:
  unsigned m_value = 0;
};

// The undo-logged editor and the walker over the steps of an operator.
template <class FaceGraph, class VertexPointMap>
class Gp_executor
{
public:
  typedef Gp_context<FaceGraph, VertexPointMap> Context;
  typedef boost::graph_traits<FaceGraph> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::edge_descriptor edge_descriptor;
  typedef typename boost::property_traits<VertexPointMap>::value_type Point;

  explicit Gp_executor(Context& c) : m_c(c)
  {
    m_h_saved.assign(c.nh, 0); m_h_dead.assign(c.nh, 0); m_h_alias.assign(c.nh, 0); m_h_fan.assign(c.nh, 0);
    m_v_saved.assign(c.nv, 0); m_v_dead.assign(c.nv, 0);
    m_f_saved.assign(c.nf, 0); m_f_dead.assign(c.nf, 0);
    m_h_data.resize(c.nh); m_alias_to.resize(c.nh); m_v_data.resize(c.nv); m_f_data.resize(c.nf);
    m_v_dyn.assign(c.nv, 0);
  }

  /// Runs `steps` on the mesh. On failure the mesh is rolled back; on success it is left
  /// modified but uncommitted: call `commit()` or `rollback()`.
  template <class Steps>
  Gp_walk_result run(const Steps& steps, long predicted_removed_faces, bool check_invariants)
  {
    begin();
    Gp_walk_result r = walk(steps, predicted_removed_faces, check_invariants);
    if(!r.ok())
      rollback();
    return r;
  }

  /// Whether the last successful run disconnected `x` (a halfedge, vertex or face); valid
  /// until `commit()` or `rollback()`, while the mesh still holds such elements.
  template <class Element>
  bool removed_by_run(Element x) const { return dead(x); }

  /// The change log of the last successful run, valid until `commit()` or `rollback()`:
  /// the halfedges whose next, target or face changed (with their original target and
  /// face), the faces given another halfedge, and the edges and faces disconnected. What an
  /// incremental patch count needs to know what the run can have changed.
  const std::vector<halfedge_descriptor>& touched_halfedges() const { return m_saved_h; }
  const std::vector<face_descriptor>& touched_faces() const { return m_saved_f; }
  const std::vector<halfedge_descriptor>& disconnected_edges() const { return m_dead_edges; }
  const std::vector<face_descriptor>& disconnected_faces() const { return m_dead_faces; }
  vertex_descriptor original_target(halfedge_descriptor h) const
  {
    const std::size_t i = m_c.hi(h);
    return m_h_saved[i] == m_e ? m_h_data[i].target : target(h, *m_c.g);
  }
  face_descriptor original_face(halfedge_descriptor h) const
  {
    const std::size_t i = m_c.hi(h);
    return m_h_saved[i] == m_e ? m_h_data[i].face : face(h, *m_c.g);
  }

  /// Glued edge pairs (kept, removed) of the last run, for updating edge property maps.
  const std::vector<std::pair<halfedge_descriptor, halfedge_descriptor> >& glued_edges() const { return m_glued; }

  void rollback()
  {
    FaceGraph& g = *m_c.g;
    for(halfedge_descriptor h : m_saved_h) {
      const Saved_halfedge& s = m_h_data[m_c.hi(h)];
      // Writing original next and prev of every touched halfedge restores both arrays:
      // every write below stores an original value (see set_next's prev side effect).
      set_next(h, s.next, g);
      set_next(s.prev, h, g);
      set_target(h, s.target, g);
      set_face(h, s.face, g);
    }
    for(vertex_descriptor v : m_saved_v) {
      const Saved_vertex& s = m_v_data[m_c.vi(v)];
      set_halfedge(v, s.halfedge, g);
      put(m_c.vpm, v, s.point);
    }
    for(face_descriptor f : m_saved_f)
      set_halfedge(f, m_f_data[m_c.fi(f)], g);
    clear_lists();
  }

  /// Removes the elements the run disconnected.
  void commit()
  {
    FaceGraph& g = *m_c.g;
    for(halfedge_descriptor h : m_dead_edges)
      remove_edge(edge(h, g), g);
    for(face_descriptor f : m_dead_faces)
      remove_face(f, g);
    for(vertex_descriptor v : m_dead_vertices)
      remove_vertex(v, g);
    clear_lists();
  }

private:
  struct Saved_halfedge { halfedge_descriptor next, prev; vertex_descriptor target; face_descriptor face; };
  struct Saved_vertex { halfedge_descriptor halfedge; Point point; };

  // ---------------------------------------------------------------- logging
  void begin()
  {
    std::vector<unsigned>* arrays[] = {&m_h_saved, &m_h_dead, &m_h_alias, &m_v_saved, &m_v_dead, &m_f_saved, &m_f_dead};
    m_e = m_epoch.next(arrays, 7);
    m_merged_singularities = false;
    clear_lists();
  }
  void clear_lists()
  {
    m_saved_h.clear(); m_saved_v.clear(); m_saved_f.clear();
    m_dead_edges.clear(); m_dead_faces.clear(); m_dead_vertices.clear(); m_glued.clear();
  }

  void save(halfedge_descriptor h)
  {
    const std::size_t i = m_c.hi(h);
    if(m_h_saved[i] == m_e) return;
    const FaceGraph& g = *m_c.g;
    m_h_saved[i] = m_e;
    m_h_data[i] = Saved_halfedge{next(h, g), prev(h, g), target(h, g), face(h, g)};
    m_saved_h.push_back(h);
  }
  // First touch of a vertex: before any change of its valence (every operation touches the
  // corners of A and B first), so the context's original flags still describe it.
  void touch(vertex_descriptor v)
  {
    const std::size_t i = m_c.vi(v);
    if(m_v_saved[i] == m_e) return;
    m_v_saved[i] = m_e;
    m_v_data[i] = Saved_vertex{halfedge(v, *m_c.g), get(m_c.vpm, v)};
    m_v_dyn[i] = m_c.vflags[i];
    m_saved_v.push_back(v);
  }
  void touch(face_descriptor f)
  {
    const std::size_t i = m_c.fi(f);
    if(m_f_saved[i] == m_e) return;
    m_f_saved[i] = m_e;
    m_f_data[i] = halfedge(f, *m_c.g);
    m_saved_f.push_back(f);
  }
  void s_next(halfedge_descriptor h, halfedge_descriptor n) { save(h); save(n); set_next(h, n, *m_c.g); }
  void s_target(halfedge_descriptor h, vertex_descriptor v) { save(h); set_target(h, v, *m_c.g); }
  void s_face(halfedge_descriptor h, face_descriptor f) { save(h); set_face(h, f, *m_c.g); }
  void s_vhalfedge(vertex_descriptor v, halfedge_descriptor h) { touch(v); set_halfedge(v, h, *m_c.g); }
  void s_fhalfedge(face_descriptor f, halfedge_descriptor h) { touch(f); set_halfedge(f, h, *m_c.g); }

  bool dead(halfedge_descriptor h) const { return m_h_dead[m_c.hi(h)] == m_e; }
  bool dead(face_descriptor f) const { return m_f_dead[m_c.fi(f)] == m_e; }
  bool dead(vertex_descriptor v) const { return m_v_dead[m_c.vi(v)] == m_e; }
  void kill_edge(halfedge_descriptor h)
  {
    m_h_dead[m_c.hi(h)] = m_e;
    m_h_dead[m_c.hi(opposite(h, *m_c.g))] = m_e;
    m_dead_edges.push_back(h);
  }
  void kill(face_descriptor f) { m_f_dead[m_c.fi(f)] = m_e; m_dead_faces.push_back(f); }
  void kill(vertex_descriptor v) { m_v_dead[m_c.vi(v)] = m_e; m_dead_vertices.push_back(v); }
  void alias(halfedge_descriptor from, halfedge_descriptor to)
  {
    m_h_alias[m_c.hi(from)] = m_e;
    m_alias_to[m_c.hi(from)] = to;
  }
  // A halfedge glued away by a 2-gon removal lives on as its surviving twin.
  halfedge_descriptor resolve(halfedge_descriptor h) const
  {
    for(int guard = 0; m_h_alias[m_c.hi(h)] == m_e && guard < 1 << 20; ++guard)
      h = m_alias_to[m_c.hi(h)];
    return h;
  }

  std::size_t face_degree(face_descriptor f, std::size_t limit = 64) const
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor h0 = halfedge(f, g);
    halfedge_descriptor h = h0;
    std::size_t n = 0;
    do {
      if(face(h, g) != f || ++n > limit) return (std::numeric_limits<std::size_t>::max)();
      h = next(h, g);
    } while(h != h0);
    return n;
  }
  void touch_corners(face_descriptor f)
  {
    touch(f);
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor h0 = halfedge(f, g);
    halfedge_descriptor h = h0;
    std::size_t n = 0;
    do { touch(target(h, g)); h = next(h, g); } while(h != h0 && ++n < 64);
  }

  // ---------------------------------------------------------------- atomic operations
  // shift-left: edge {L,R} becomes {L',R}; the halfedge L'->L moves from B to A.
  void shift_left(halfedge_descriptor h)
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor t = opposite(h, g), pt = prev(t, g), ppt = prev(pt, g), na = next(h, g);
    const vertex_descriptor L = target(h, g), Lp = source(pt, g);
    const face_descriptor A = face(h, g), B = face(t, g);
    s_target(h, Lp);
    s_next(h, pt);
    s_next(pt, na);
    s_face(pt, A);
    s_next(ppt, t);
    if(halfedge(L, g) == h) s_vhalfedge(L, pt);
    if(halfedge(B, g) == pt) s_fhalfedge(B, t);
  }
  // shift-right: edge {L,R} becomes {L,R'}; the halfedge R->R' moves from B to A.
  void shift_right(halfedge_descriptor h)
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor t = opposite(h, g), nt = next(t, g), nnt = next(nt, g), pa = prev(h, g);
    const vertex_descriptor R = target(t, g), Rp = target(nt, g);
    const face_descriptor A = face(h, g), B = face(t, g);
    s_next(pa, nt);
    s_next(nt, h);
    s_face(nt, A);
    s_target(t, Rp);
    s_next(t, nnt);
    if(halfedge(R, g) == t) s_vhalfedge(R, pa);
    if(halfedge(B, g) == nt) s_fhalfedge(B, t);
  }

  static int pin(std::uint8_t f)
  {
    if(f & gp_v_border) return 3;
    if(f & gp_v_feature) return 2;
    if(f & (gp_v_singular | gp_v_frozen)) return 1;
    return 0;
  }

  // The link condition of a polygon-mesh edge collapse: L and R may share no neighbour
  // except the third corner of a triangle A or B (that triangle becomes a 2-gon and is
  // glued), no face but A and B may contain both, and an interior edge may not join two
  // boundary vertices (that would pinch the surface).
  bool link_condition(halfedge_descriptor h) const
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor t = opposite(h, g);
    const vertex_descriptor L = target(h, g), R = target(t, g);
    const face_descriptor A = face(h, g), B = face(t, g);
    if(L == R) return false;
    if(is_border(L, g) && is_border(R, g)) return false;
    const vertex_descriptor null_v = GT::null_vertex();
    const vertex_descriptor wa = face_degree(A) == 3 ? target(next(h, g), g) : null_v;
    const vertex_descriptor wb = face_degree(B) == 3 ? target(next(t, g), g) : null_v;
    m_tmp.clear();
    for(halfedge_descriptor x : halfedges_around_target(h, g)) {
      const vertex_descriptor w = source(x, g);
      if(w != R) m_tmp.push_back(w);
      const face_descriptor f = face(x, g);
      if(f != GT::null_face() && f != A && f != B)
        for(halfedge_descriptor y : halfedges_around_face(x, g))
          if(target(y, g) == R) return false;
    }
    for(halfedge_descriptor x : halfedges_around_target(t, g)) {
      const vertex_descriptor w = source(x, g);
      if(w == L) continue;
      if(std::find(m_tmp.begin(), m_tmp.end(), w) != m_tmp.end() && w != wa && w != wb)
        return false;
    }
    return true;
  }

  GP_execution_status collapse(halfedge_descriptor h)
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor t = opposite(h, g), pa = prev(h, g), na = next(h, g), pt = prev(t, g), nt = next(t, g);
    vertex_descriptor keep = target(h, g), gone = target(t, g);
    std::uint8_t& fk = m_v_dyn[m_c.vi(keep)];
    std::uint8_t& fg = m_v_dyn[m_c.vi(gone)];
    if((fk & gp_v_frozen) || (fg & gp_v_frozen) || (m_c.hflags[m_c.hi(h)] & gp_h_frozen))
      return GP_execution_status::frozen_element;
    if((fk & gp_v_singular) && (fg & gp_v_singular)) {
      if(!m_c.allow_singularity_merges) return GP_execution_status::singularity_merge;
      m_merged_singularities = true; // the valences legitimately change
    }
    if((fk & gp_v_feature) && (fg & gp_v_feature) && !(m_c.hflags[m_c.hi(h)] & gp_h_feature))
      return GP_execution_status::feature_merge;
    if(!link_condition(h))
      return GP_execution_status::link_condition;

    // Keep the more constrained vertex where it is (boundary, feature, singular); merge two
    // free ones at the midpoint, which keeps edges away from zero length. Two equally
    // constrained ones keep one position: a midpoint of two feature-line vertices would leave
    // the (possibly bent) line.
    const int pk = pin(fk), pg = pin(fg);
    Point p;
    if(pk == pg && pk == 0) {
      p = CGAL::midpoint(get(m_c.vpm, keep), get(m_c.vpm, gone));
    } else {
      if(pg > pk) std::swap(keep, gone);
      p = get(m_c.vpm, keep);
    }
    const std::uint8_t merged = std::uint8_t(m_v_dyn[m_c.vi(keep)] | m_v_dyn[m_c.vi(gone)]);

    m_tmp_h.clear();
    const halfedge_descriptor into_gone = (target(h, g) == gone) ? h : t;
    for(halfedge_descriptor x : halfedges_around_target(into_gone, g))
      if(x != h && x != t) m_tmp_h.push_back(x);
    for(halfedge_descriptor x : m_tmp_h)
      s_target(x, keep);
    s_next(pa, na);
    s_next(pt, nt);
    const face_descriptor A = face(h, g), B = face(t, g);
    if(halfedge(A, g) == h) s_fhalfedge(A, pa);
    if(halfedge(B, g) == t) s_fhalfedge(B, pt);
    s_vhalfedge(keep, pa);
    touch(keep);
    put(m_c.vpm, keep, p);
    m_v_dyn[m_c.vi(keep)] = merged;
    kill_edge(h);
    kill(gone);
    return GP_execution_status::success;
  }

  // Removes the 2-gon f = [a, b] and glues its two edges into one: edge(a) survives and a
  // takes the place of opposite(b); the dead halfedges alias their surviving twins.
  bool remove_2gon(face_descriptor f)
  {
    const FaceGraph& g = *m_c.g;
    const halfedge_descriptor a = halfedge(f, g), b = next(a, g);
    const halfedge_descriptor oa = opposite(a, g), ob = opposite(b, g);
    if(b == oa || next(b, g) != a) return false;
    if(next(ob, g) == oa || next(oa, g) == ob) return false; // gluing would leave a dangling edge
    const vertex_descriptor u = target(b, g), v = target(a, g);
    touch(u); touch(v);
    const halfedge_descriptor p = prev(ob, g), n = next(ob, g);
    const face_descriptor fo = face(ob, g);
    s_next(p, a);
    s_next(a, n);
    s_face(a, fo);
    if(fo != GT::null_face()) {
      touch(fo);
      if(halfedge(fo, g) == ob) s_fhalfedge(fo, a);
    }
    if(halfedge(v, g) == ob || halfedge(v, g) == a) s_vhalfedge(v, a);
    if(halfedge(u, g) == b) s_vhalfedge(u, oa);
    alias(ob, a);
    alias(b, oa);
    kill_edge(b);
    kill(f);
    m_glued.emplace_back(a, b);
    return true;
  }

  // ---------------------------------------------------------------- the walk
  template <class Steps>
  Gp_walk_result walk(const Steps& steps, long predicted, bool check_invariants)
  {
    const FaceGraph& g = *m_c.g;
    Gp_walk_result r;
    const std::size_t n = steps.size();
    if(n == 0) { r.status = GP_execution_status::empty_operator; return r; }
    auto fail = [&](GP_execution_status s, std::size_t i) { r.status = s; r.failed_step = i; return r; };

    const face_descriptor A0 = face(steps[0].halfedge, g);
    if(A0 == GT::null_face()) return fail(GP_execution_status::not_realizable, 0);
    face_descriptor W = A0; // the face the walker stands in
    halfedge_descriptor previous = GT::null_halfedge(), previous_original = GT::null_halfedge();
    for(std::size_t i = 0; i < n; ++i) {
      const halfedge_descriptor h = resolve(steps[i].halfedge);
      const Atomic_operation op = steps[i].operation;
      // The second, orthogonal pass through a face removed by a straight collapse: the face
      // is gone and its side edges are one, so the step names the edge just operated on.
      // Only gluing can make two different steps name one edge; the same step twice is not
      // realizable and is caught below.
      if(i > 0 && h == previous && steps[i].halfedge != previous_original) { ++r.skipped_steps; continue; }
      if(dead(h) || face(h, g) != W) return fail(GP_execution_status::not_realizable, i);
      const halfedge_descriptor t = opposite(h, g);
      const face_descriptor B = face(t, g);
      if(B == GT::null_face() || B == W) return fail(GP_execution_status::not_realizable, i);
      if(i + 1 == n && B != A0) return fail(GP_execution_status::not_realizable, i);
      touch_corners(W);
      touch_corners(B);
      const bool last = (i + 1 == n);
      if(op == Atomic_operation::collapse) {
        const GP_execution_status s = collapse(h);
        if(s != GP_execution_status::success) return fail(s, i);
        if(face_degree(W) == 2) {
          if(!remove_2gon(W)) return fail(GP_execution_status::link_condition, i);
          ++r.removed_faces;
        }
      } else {
        const std::size_t hi = m_c.hi(h);
        if(m_c.hflags[hi] & gp_h_frozen) return fail(GP_execution_status::frozen_element, i);
        if(m_c.hflags[hi] & gp_h_feature) return fail(GP_execution_status::feature_shift, i);
        // A frozen vertex keeps its edges: no shift may rotate an edge off or onto it.
        const vertex_descriptor moved_from = op == Atomic_operation::shift_left ? target(h, g) : source(h, g);
        const vertex_descriptor moved_to = op == Atomic_operation::shift_left ? source(prev(t, g), g)
                                                                              : target(next(t, g), g);
        if((m_v_dyn[m_c.vi(moved_from)] & gp_v_frozen) || (m_v_dyn[m_c.vi(moved_to)] & gp_v_frozen) ||
           (m_v_dyn[m_c.vi(target(h, g))] & gp_v_frozen) || (m_v_dyn[m_c.vi(source(h, g))] & gp_v_frozen))
          return fail(GP_execution_status::frozen_element, i);
        if(op == Atomic_operation::shift_left) shift_left(h); else shift_right(h);
      }
      if(!dead(B) && face_degree(B) == 2) {
        // Only closing the cycle may finish a face on entry: the start face, which step 0
        // already left.
        if(!last) return fail(GP_execution_status::degenerate_face, i);
        if(!remove_2gon(B)) return fail(GP_execution_status::link_condition, i);
        ++r.removed_faces;
      }
      previous = h;
      previous_original = steps[i].halfedge;
      W = B;
    }
    if(predicted >= 0 && long(r.removed_faces) != predicted)
      return fail(GP_execution_status::wrong_face_count, n);
    if(check_invariants) {
      const GP_execution_status s = final_checks();
      if(s != GP_execution_status::success) return fail(s, n);
    }
    return r;
  }

  // Local checks around everything the operator touched: cheaper than a global validation
  // and sufficient because nothing else changed.
  GP_execution_status final_checks()
  {
    FaceGraph& g = *m_c.g;
    for(face_descriptor f : m_saved_f)
      if(!dead(f) && face_degree(f) != 4) return GP_execution_status::not_all_quad;
    for(halfedge_descriptor h : m_saved_h) {
      if(dead(h)) continue;
      if(next(h, g) == opposite(h, g)) return GP_execution_status::non_manifold;
      const face_descriptor f = face(h, g);
      if(f != GT::null_face() && (dead(f) || face_degree(f) != 4)) return GP_execution_status::not_all_quad;
      if(dead(target(h, g))) return GP_execution_status::non_manifold;
    }
    std::vector<unsigned>* arrays[] = {&m_h_fan};
    const unsigned fan = m_fan_epoch.next(arrays, 1);
    m_before.clear();
    m_after.clear();
    for(vertex_descriptor v : m_saved_v) {
      const std::size_t i = m_c.vi(v);
      if(m_c.vflags[i] & gp_v_singular)
        m_before.emplace_back(bool(m_c.vflags[i] & gp_v_border), unsigned(m_c.vdegree[i]));
      if(dead(v)) continue;
      const halfedge_descriptor h0 = halfedge(v, g);
      if(h0 == GT::null_halfedge() || dead(h0) || target(h0, g) != v) return GP_execution_status::non_manifold;
      m_tmp.clear();
      halfedge_descriptor border_h = GT::null_halfedge();
      halfedge_descriptor x = h0;
      std::size_t d = 0;
      do {
        if(target(x, g) != v || dead(x) || ++d > 4096) return GP_execution_status::non_manifold;
        m_h_fan[m_c.hi(x)] = fan;
        m_tmp.push_back(source(x, g));
        if(is_border(x, g)) border_h = x;
        x = opposite(next(x, g), g);
      } while(x != h0);
      std::sort(m_tmp.begin(), m_tmp.end());
      if(std::adjacent_find(m_tmp.begin(), m_tmp.end()) != m_tmp.end())
        return GP_execution_status::non_manifold; // a double edge
      // CGAL's convention: a boundary vertex points to a border halfedge.
      if(border_h != GT::null_halfedge() && border_h != h0) s_vhalfedge(v, border_h);
      const bool b = border_h != GT::null_halfedge();
      if(d != (b ? 3u : 4u)) m_after.emplace_back(b, unsigned(d));
    }
    // Every touched halfedge into a live vertex must be in that vertex's single fan.
    for(halfedge_descriptor h : m_saved_h) {
      if(dead(h)) continue;
      if(m_v_saved[m_c.vi(target(h, g))] == m_e && m_h_fan[m_c.hi(h)] != fan)
        return GP_execution_status::non_manifold;
    }
    std::sort(m_before.begin(), m_before.end());
    std::sort(m_after.begin(), m_after.end());
    if(m_before != m_after && !m_merged_singularities) return GP_execution_status::singularities_changed;
    return GP_execution_status::success;
  }

  Context& m_c;
  Epoch m_epoch, m_fan_epoch;
  unsigned m_e = 0;
  bool m_merged_singularities = false;
  std::vector<unsigned> m_h_saved, m_h_dead, m_h_alias, m_h_fan, m_v_saved, m_v_dead, m_f_saved, m_f_dead;
  std::vector<Saved_halfedge> m_h_data;
  std::vector<halfedge_descriptor> m_alias_to;
  std::vector<Saved_vertex> m_v_data;
  std::vector<halfedge_descriptor> m_f_data;
  std::vector<std::uint8_t> m_v_dyn; // flags of (merged) vertices during a run
  std::vector<halfedge_descriptor> m_saved_h;
  std::vector<vertex_descriptor> m_saved_v;
  std::vector<face_descriptor> m_saved_f;
  std::vector<halfedge_descriptor> m_dead_edges;
  std::vector<face_descriptor> m_dead_faces;
  std::vector<vertex_descriptor> m_dead_vertices;
  std::vector<std::pair<halfedge_descriptor, halfedge_descriptor> > m_glued;
  mutable std::vector<vertex_descriptor> m_tmp;
  std::vector<halfedge_descriptor> m_tmp_h;
  std::vector<std::pair<bool, unsigned> > m_before, m_after;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
