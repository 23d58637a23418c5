// Counting base-complex patches for the optimizer's candidate evaluations: from scratch on
// flat index arrays (Patch_counter), and incrementally after an undo-logged trial execution
// (Patch_layout + Incremental_patch_counter), which recounts only what the trial can have
// changed. Both give the number compute_base_complex() gives (separatrices and boundary cut,
// no features).
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_PATCH_COUNT_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_PATCH_COUNT_H

#include <CGAL/Surface_mesh.h>
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

enum : unsigned char { patch_count_singular = 1, patch_count_border = 2 };

// Vertex flags (patch_count_singular, patch_count_border) of `m` without its garbage and
// the elements `removed(x)` names, from the valences found by counting the live halfedges
// into each vertex: one pass over the halfedge array instead of a walk around every vertex
// (the mesh is manifold: a trial execution that is not fails its final checks before it
// is counted). Isolated and disconnected vertices get no flag. `degree` is scratch.
template <class Mesh, class Removed>
void patch_count_vertex_flags(const Mesh& m, const Removed& removed, std::vector<unsigned char>& flags,
                              std::vector<unsigned char>& degree)
{
  typedef typename Mesh::Halfedge_index H;
  const bool garbage = m.has_garbage();
  const std::size_t nv = m.num_vertices(), nh = m.num_halfedges();
  degree.assign(nv, 0);
  flags.assign(nv, 0);
  for(std::size_t i = 0; i < nh; ++i) {
    const H h(static_cast<typename Mesh::size_type>(i));
    if((garbage && m.is_removed(h)) || removed(h)) continue;
    const std::size_t t = std::size_t(m.target(h));
    if(degree[t] < 255) ++degree[t];
    if(m.is_border(h)) flags[t] = patch_count_border;
  }
  for(std::size_t i = 0; i < nv; ++i)
    if(degree[i] != 0 && degree[i] != ((flags[i] & patch_count_border) ? 3u : 4u)) flags[i] |= patch_count_singular;
}

// The number of base-complex patches on flat index arrays reused across calls: the same
// cuts as compute_base_complex() and the same number, which does not depend on the order
// lines are traced or faces are flooded. `removed(x)` names elements to skip besides
// garbage: after a trial execution the mesh still holds the elements the operator
// disconnected, until commit.
template <class Point>
class Patch_counter
{
public:
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Halfedge_index H;
  typedef typename Mesh::Face_index F;

  template <class Removed>
  std::size_t operator()(const Mesh& m, const Removed& removed)
  {
    const bool garbage = m.has_garbage();
    const std::size_t nv = m.num_vertices(), ne = m.num_edges(), nf = m.num_faces();
    enum : unsigned char { singular = patch_count_singular, border = patch_count_border };
    patch_count_vertex_flags(m, removed, vflags_, degree_);
    cut_.assign(ne, 0);
    for(std::size_t i = 0; i < ne; ++i) {
      const H h(static_cast<typename Mesh::size_type>(2 * i));
      if(m.is_border(h) || m.is_border(m.opposite(h))) cut_[i] = 1;
    }
    // trace_separatrices()
    for(std::size_t i = 0; i < nv; ++i) {
      if(!(vflags_[i] & singular)) continue;
      const V v(static_cast<typename Mesh::size_type>(i));
      const H h0 = m.halfedge(v);
      H hin = h0;
      do {
        H h = m.opposite(hin);
        while(!cut_[std::size_t(h) / 2]) {
          cut_[std::size_t(h) / 2] = 1;
          const unsigned char w = vflags_[std::size_t(m.target(h))];
          if(w & (singular | border)) break;
          h = m.next(m.opposite(m.next(h))); // straight on through a regular interior vertex
        }
        hin = m.opposite(m.next(hin));
      } while(hin != h0);
    }
    // Face components across uncut edges.
    seen_.assign(nf, 0);
    std::size_t patches = 0;
    for(std::size_t i = 0; i < nf; ++i) {
      const F f(static_cast<typename Mesh::size_type>(i));
      if(seen_[i] || (garbage && m.is_removed(f)) || removed(f)) continue;
      ++patches;
      seen_[i] = 1;
      stack_.assign(1, f);
      while(!stack_.empty()) {
        const F c = stack_.back();
        stack_.pop_back();
        const H h0 = m.halfedge(c);
        H h = h0;
        do {
          if(!cut_[std::size_t(h) / 2]) {
            const F o = m.face(m.opposite(h));
            if(!seen_[std::size_t(o)]) { seen_[std::size_t(o)] = 1; stack_.push_back(o); }
          }
          h = m.next(h);
        } while(h != h0);
      }
    }
    return patches;
  }

  std::size_t operator()(const Mesh& m)
  {
    return (*this)(m, [](auto) { return false; });
  }

private:
  std::vector<char> cut_, seen_;
  std::vector<unsigned char> vflags_, degree_;
  std::vector<F> stack_;
};

// The base complex of one mesh state (no garbage) as an incremental count needs it: vertex
// flags, the cut edges with the separatrix line each lies on (a line runs between two
// singular or boundary vertices; every interior cut edge lies on exactly one, since lines
// go straight through regular vertices), the lines at each vertex, and the faces of each
// patch. Built once per optimizer round, then read (by any number of threads) while the
// round's candidates are trial-executed on the mesh or on copies with the same indices.
template <class Point>
class Patch_layout
{
public:
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Halfedge_index H;
  typedef typename Mesh::Face_index F;
  enum : unsigned char { singular = patch_count_singular, border = patch_count_border };
  static constexpr std::uint32_t none = (std::numeric_limits<std::uint32_t>::max)();

  void build(const Mesh& m)
  {
    const std::size_t nv = m.num_vertices(), ne = m.num_edges(), nf = m.num_faces();
    std::vector<unsigned char> degree;
    patch_count_vertex_flags(m, [](auto) { return false; }, vflags, degree);
    cut.assign(ne, 0);
    line_of.assign(ne, none);
    for(auto e : m.edges())
      if(m.is_border(e)) cut[std::size_t(e)] = 1;
    line_start.clear();
    line_end.clear();
    line_begin.assign(1, 0);
    line_h.clear();
    position.assign(ne, 0);
    for(V v : m.vertices()) {
      if(!(vflags[std::size_t(v)] & singular)) continue;
      for(H hin : halfedges_around_target(m.halfedge(v), m)) {
        H h = m.opposite(hin);
        if(cut[std::size_t(h) / 2]) continue;
        const std::uint32_t l = std::uint32_t(line_start.size());
        line_start.push_back(h);
        H last = h;
        while(!cut[std::size_t(h) / 2]) {
          cut[std::size_t(h) / 2] = 1;
          line_of[std::size_t(h) / 2] = l;
          position[std::size_t(h) / 2] = std::uint32_t(line_h.size()) - line_begin[l];
          line_h.push_back(h);
          last = h;
          if(vflags[std::size_t(m.target(h))] & (singular | border)) break;
          h = m.next(m.opposite(m.next(h))); // straight on through a regular interior vertex
        }
        // A line ending at a singular vertex is also traced from there: remember that side.
        line_end.push_back((vflags[std::size_t(m.target(last))] & singular) ? m.opposite(last) : Mesh::null_halfedge());
        line_begin.push_back(std::uint32_t(line_h.size()));
      }
    }
    // Vertices -> (line, position) of their cut interior edges, at both ends of each.
    vline_begin.assign(nv + 1, 0);
    for(H h : line_h) {
      ++vline_begin[std::size_t(m.target(h)) + 1];
      ++vline_begin[std::size_t(m.source(h)) + 1];
    }
    for(std::size_t i = 0; i < nv; ++i) vline_begin[i + 1] += vline_begin[i];
    vlines.resize(vline_begin[nv]);
    std::vector<std::uint32_t> vfill(vline_begin.begin(), vline_begin.end() - 1);
    for(H h : line_h) {
      const std::size_t e = std::size_t(h) / 2;
      const std::pair<std::uint32_t, std::uint32_t> x(line_of[e], position[e]);
      vlines[vfill[std::size_t(m.target(h))]++] = x;
      vlines[vfill[std::size_t(m.source(h))]++] = x;
    }
    // Patches: face components across uncut edges, and the faces of each.
    patch_of.assign(nf, none);
    std::vector<F> stack;
    std::uint32_t np = 0;
    for(F f : m.faces()) {
      if(patch_of[std::size_t(f)] != none) continue;
      patch_of[std::size_t(f)] = np;
      stack.assign(1, f);
      while(!stack.empty()) {
        const F c = stack.back();
        stack.pop_back();
        for(H h : halfedges_around_face(m.halfedge(c), m)) {
          if(cut[std::size_t(h) / 2]) continue;
          const F o = m.face(m.opposite(h));
          if(patch_of[std::size_t(o)] == none) { patch_of[std::size_t(o)] = np; stack.push_back(o); }
        }
      }
      ++np;
    }
    patches = np;
    patch_begin.assign(std::size_t(np) + 1, 0);
    for(std::size_t f = 0; f < nf; ++f)
      if(patch_of[f] != none) ++patch_begin[std::size_t(patch_of[f]) + 1];
    for(std::size_t p = 0; p < np; ++p) patch_begin[p + 1] += patch_begin[p];
    patch_faces.resize(patch_begin[np]);
    std::vector<std::uint32_t> pfill(patch_begin.begin(), patch_begin.end() - 1);
    for(std::size_t f = 0; f < nf; ++f)
      if(patch_of[f] != none) patch_faces[pfill[patch_of[f]]++] = std::uint32_t(f);
  }

  std::size_t number_of_patches() const { return patches; }

  std::vector<unsigned char> vflags;       // per vertex: singular, border
  std::vector<char> cut;                   // per edge
  std::vector<std::uint32_t> line_of;      // per edge: its line, `none` if uncut or on the boundary
  std::vector<H> line_start, line_end;     // per line: out of its first singular end; out of the other, if singular
  std::vector<std::uint32_t> line_begin;   // line l's halfedges are line_h[line_begin[l] .. line_begin[l + 1])
  std::vector<H> line_h;                   // in tracing order, pointing away from line_start's source
  std::vector<std::uint32_t> position;     // per cut interior edge: its index along its line
  std::vector<std::uint32_t> vline_begin;  // vertex -> (line, position) of its cut interior edges
  std::vector<std::pair<std::uint32_t, std::uint32_t> > vlines;
  std::vector<std::uint32_t> patch_of;                 // per face
  std::vector<std::uint32_t> patch_begin, patch_faces; // patch -> its faces
  std::size_t patches = 0;
};

// The number of patches after a successful, not yet rolled back trial execution on a mesh
// whose state before the trial `layout` describes. Only elements the trial's log names can
// have changed, so:
//  - the vertices whose fans changed are the ends of the touched and disconnected edges;
//  - a line changes only if it passes through one of them (elsewhere it goes straight
//    through the same vertices), and only between its first and last edge at one: that
//    part is traced again from the parts kept on either side, and every separatrix of a
//    changed singular vertex is traced again; the other lines keep their edges;
//  - a patch changes only if it holds a face the trial touched or borders an edge whose cut
//    changed: those patches are flooded again, within themselves (a flood that leaves
//    them takes in the patch it enters, so the count stays exact).
// The count is patches before - changed patches + components of their faces after. The
// cost is that of the changed lines and patches, not of the mesh. Scratch arrays are
// epoch-stamped: one counter per thread.
template <class Point>
class Incremental_patch_counter
{
public:
  typedef Patch_layout<Point> Layout;
  typedef typename Layout::Mesh Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Halfedge_index H;
  typedef typename Mesh::Face_index F;

  // `trial` is the executor's log (touched_halfedges(), original_target(), ...);
  // `removed(x)` whether the trial disconnected `x`.
  template <class Trial, class Removed>
  std::size_t operator()(const Layout& L, const Mesh& m, const Trial& trial, const Removed& removed)
  {
    begin(L);
    const std::uint32_t none = Layout::none;
    // Vertices whose fans may have changed, with their flags after the trial.
    auto add_vertex = [&](V v) {
      const std::size_t i = std::size_t(v);
      if(vstamp_[i] == ep_) return;
      vstamp_[i] = ep_;
      changed_vertices_.push_back(v);
    };
    auto add_edge_ends = [&](H h) {
      add_vertex(trial.original_target(h));
      add_vertex(trial.original_target(m.opposite(h)));
      if(!removed(h)) { add_vertex(m.target(h)); add_vertex(m.target(m.opposite(h))); }
    };
    for(H h : trial.touched_halfedges()) add_edge_ends(h);
    for(H h : trial.disconnected_edges()) add_edge_ends(h);
    for(V v : changed_vertices_)
      vflags_new_[std::size_t(v)] = removed(v) ? 0 : flags_after(m, v, removed);
    // Lines through those vertices, with the first and last of their edges at one. Before
    // the first (and after the last, if the line ends at a singular vertex) a line keeps
    // its edges: the vertices there kept their fans, so tracing from the unchanged end
    // goes the same way. Only its middle is traced again.
    for(V v : changed_vertices_)
      for(std::uint32_t k = L.vline_begin[std::size_t(v)]; k < L.vline_begin[std::size_t(v) + 1]; ++k) {
        const std::uint32_t l = L.vlines[k].first, pos = L.vlines[k].second;
        if(lstamp_[l] != ep_) { lstamp_[l] = ep_; lines_.push_back(l); lo_[l] = pos; hi_[l] = pos; }
        else { lo_[l] = (std::min)(lo_[l], pos); hi_[l] = (std::max)(hi_[l], pos); }
      }
    for(std::uint32_t l : lines_)
      if(L.line_end[l] == Mesh::null_halfedge()) hi_[l] = L.line_begin[l + 1] - L.line_begin[l]; // no kept end
    // Edges the trial touched: cut after the trial if on the boundary (lines are added below).
    auto touch_edge = [&](H h) {
      const std::size_t e = std::size_t(h) / 2;
      if(estamp_[e] == ep_) return;
      estamp_[e] = ep_;
      ecut_[e] = !removed(h) && (m.is_border(h) || m.is_border(m.opposite(h)));
      changed_edges_.push_back(e);
    };
    for(H h : trial.touched_halfedges()) touch_edge(h);
    for(H h : trial.disconnected_edges()) touch_edge(h);
    const std::size_t touched_edges = changed_edges_.size();
    auto cut_after = [&](std::size_t e) -> bool {
      if(estamp_[e] == ep_) return ecut_[e];
      if(!L.cut[e]) return false;
      const std::uint32_t l = L.line_of[e];
      if(l == none || lstamp_[l] != ep_) return true;
      return L.position[e] < lo_[l] || L.position[e] > hi_[l];
    };
    auto flags_of = [&](V v) -> unsigned char {
      return vstamp_[std::size_t(v)] == ep_ ? vflags_new_[std::size_t(v)] : L.vflags[std::size_t(v)];
    };
    // Retrace: from the changed vertices that are singular after the trial (every direction),
    // and from the kept ends of the changed lines on.
    auto trace = [&](H h) {
      while(!cut_after(std::size_t(h) / 2)) {
        const std::size_t e = std::size_t(h) / 2;
        estamp_[e] = ep_;
        ecut_[e] = 1;
        traced_.push_back(e);
        if(flags_of(m.target(h)) & (Layout::singular | Layout::border)) break;
        h = m.next(m.opposite(m.next(h)));
      }
    };
    auto straight = [&](H h) { return m.next(m.opposite(m.next(h))); };
    for(V v : changed_vertices_) {
      if(!(flags_of(v) & Layout::singular)) continue;
      const H h0 = m.halfedge(v);
      H hin = h0;
      std::size_t guard = 0;
      do {
        trace(m.opposite(hin));
        hin = m.opposite(m.next(hin));
      } while(hin != h0 && ++guard < 4096);
    }
    // An unchanged end keeps its halfedges (a touched or disconnected edge's ends changed).
    auto unchanged_source = [&](H h) { return vstamp_[std::size_t(trial.original_target(m.opposite(h)))] != ep_; };
    for(std::uint32_t l : lines_) {
      const std::uint32_t b = L.line_begin[l], n = L.line_begin[l + 1] - b;
      if(lo_[l] > 0) trace(straight(L.line_h[b + lo_[l] - 1])); // on from the kept first part
      else if(unchanged_source(L.line_start[l])) trace(L.line_start[l]);
      if(L.line_end[l] == Mesh::null_halfedge()) continue;
      if(hi_[l] + 1 < n) trace(straight(m.opposite(L.line_h[b + hi_[l] + 1]))); // back from the kept last part
      else if(unchanged_source(L.line_end[l])) trace(L.line_end[l]);
    }
    // Edges whose cut changed: those the trial touched, the lines' middle edges now uncut
    // and the traced edges uncut before.
    for(std::uint32_t l : lines_) {
      const std::uint32_t b = L.line_begin[l], n = L.line_begin[l + 1] - b;
      for(std::uint32_t k = lo_[l]; k <= hi_[l] && k < n; ++k) {
        const std::size_t e = std::size_t(L.line_h[b + k]) / 2;
        if(!cut_after(e)) changed_edges_.push_back(e);
      }
    }
    for(std::size_t e : traced_)
      if(!L.cut[e]) changed_edges_.push_back(e);
    // Changed patches: those of the faces on either side of a changed edge (before and
    // after the trial) and of the faces the trial touched or disconnected.
    auto add_face = [&](F f) {
      if(f == Mesh::null_face()) return;
      const std::uint32_t p = L.patch_of[std::size_t(f)];
      if(p != none && pstamp_[p] != ep_) { pstamp_[p] = ep_; patches_.push_back(p); }
    };
    for(std::size_t k = 0; k < changed_edges_.size(); ++k) {
      const H h(static_cast<typename Mesh::size_type>(2 * changed_edges_[k]));
      for(H x : {h, m.opposite(h)}) {
        if(k < touched_edges) add_face(trial.original_face(x));
        if(!removed(x)) add_face(m.face(x));
      }
    }
    for(F f : trial.touched_faces()) add_face(f);
    for(F f : trial.disconnected_faces()) add_face(f);
    // Flood the changed patches' live faces across uncut edges.
    std::size_t components = 0;
    for(std::size_t k = 0; k < patches_.size(); ++k) {
      const std::uint32_t p = patches_[k];
      for(std::uint32_t j = L.patch_begin[p]; j < L.patch_begin[p + 1]; ++j) {
        const F f(static_cast<typename Mesh::size_type>(L.patch_faces[j]));
        if(fstamp_[std::size_t(f)] == ep_ || removed(f)) continue;
        ++components;
        fstamp_[std::size_t(f)] = ep_;
        stack_.assign(1, f);
        while(!stack_.empty()) {
          const F c = stack_.back();
          stack_.pop_back();
          const H h0 = m.halfedge(c);
          H h = h0;
          do {
            if(!cut_after(std::size_t(h) / 2)) {
              const F o = m.face(m.opposite(h));
              if(o != Mesh::null_face() && fstamp_[std::size_t(o)] != ep_) {
                fstamp_[std::size_t(o)] = ep_;
                stack_.push_back(o);
                add_face(o); // outside the changed patches (should not happen): take its patch in
              }
            }
            h = m.next(h);
          } while(h != h0);
        }
      }
    }
    last_changed_patches_ = patches_.size();
    last_changed_lines_ = lines_.size();
    last_line_edges_ = 0;
    for(std::uint32_t l : lines_)
      last_line_edges_ += (std::min)(hi_[l] + 1, L.line_begin[l + 1] - L.line_begin[l]) - lo_[l];
    last_traced_edges_ = traced_.size();
    return L.patches - patches_.size() + components;
  }

  // Figures of the last count, for tests and benchmarks.
  std::size_t last_number_of_changed_patches() const { return last_changed_patches_; }
  std::size_t last_number_of_changed_lines() const { return last_changed_lines_; }
  // edges of the changed lines between their kept ends
  std::size_t last_number_of_changed_line_edges() const { return last_line_edges_; }
  std::size_t last_number_of_traced_edges() const { return last_traced_edges_; }

private:
  template <class Removed>
  static unsigned char flags_after(const Mesh& m, V v, const Removed& removed)
  {
    const H h0 = m.halfedge(v);
    if(h0 == Mesh::null_halfedge() || removed(h0)) return 0;
    unsigned char f = 0;
    std::size_t d = 0;
    H h = h0;
    do {
      if(m.is_border(h)) f = Layout::border;
      h = m.opposite(m.next(h));
    } while(++d < 4096 && h != h0);
    return (d != ((f & Layout::border) ? 3u : 4u)) ? (f | Layout::singular) : f;
  }

  void begin(const Layout& L)
  {
    const std::size_t nv = L.vflags.size(), ne = L.cut.size(), nf = L.patch_of.size();
    const std::size_t nl = L.line_start.size(), np = L.patches;
    if(vstamp_.size() < nv) { vstamp_.resize(nv, 0); vflags_new_.resize(nv, 0); }
    if(estamp_.size() < ne) { estamp_.resize(ne, 0); ecut_.resize(ne, 0); }
    if(fstamp_.size() < nf) fstamp_.resize(nf, 0);
    if(lstamp_.size() < nl) { lstamp_.resize(nl, 0); lo_.resize(nl, 0); hi_.resize(nl, 0); }
    if(pstamp_.size() < np) pstamp_.resize(np, 0);
    if(++ep_ == 0) { // wrapped around: clear once every 2^32 counts
      for(auto* a : {&vstamp_, &estamp_, &fstamp_, &lstamp_, &pstamp_}) std::fill(a->begin(), a->end(), 0u);
      ep_ = 1;
    }
    changed_vertices_.clear(); lines_.clear(); changed_edges_.clear(); traced_.clear(); patches_.clear();
  }

  std::uint32_t ep_ = 0;
  std::vector<std::uint32_t> vstamp_, estamp_, fstamp_, lstamp_, pstamp_;
  std::vector<std::uint32_t> lo_, hi_; // per changed line: its first and last edge at a changed vertex
  std::vector<unsigned char> vflags_new_;
  std::vector<char> ecut_;
  std::vector<V> changed_vertices_;
  std::vector<std::uint32_t> lines_, patches_;
  std::vector<std::size_t> changed_edges_, traced_;
  std::vector<F> stack_;
  std::size_t last_changed_patches_ = 0, last_changed_lines_ = 0, last_line_edges_ = 0, last_traced_edges_ = 0;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
