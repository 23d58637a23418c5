// Dual parametric lines of an all-quad mesh (Bommes et al. 2011, Section 2.1): the
// quad loops / poly-chords obtained by walking straight through quads, closed or running
// from boundary to boundary, with their self-intersections.
//
// Convention (see dual_halfedge.h): a dual halfedge is the primal halfedge `h` of the
// face A = face(h) that the walker leaves; it enters B = face(opposite(h)). A directed
// dual line is the sequence e_0, e_1, ... with e_{i+1} = next_dual_halfedge(e_i, straight).
// Every primal halfedge with a face lies on exactly one directed line; the opposite
// halfedges form the reverse line. A face is a self-intersection of a line when both pairs
// of its opposite edges belong to that line.
#ifndef CGAL_QUAD_MESH_STRUCTURE_DUAL_PARAMETRIC_LINES_H
#define CGAL_QUAD_MESH_STRUCTURE_DUAL_PARAMETRIC_LINES_H

#include <CGAL/Quad_mesh_structure/dual_halfedge.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>
#include <boost/graph/graph_traits.hpp>

#include <cstddef>
#include <functional>
#include <limits>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureDualRef
/// One directed dual parametric line.
template <class FaceGraph>
struct Dual_parametric_line
{
  /// a halfedge of the mesh, i.e. a dual halfedge
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  /// the dual halfedges in walking order; `halfedges[i]` leaves the i-th face of the line.
  /// For an open line the first face has its entry edge on the boundary and the last
  /// halfedge is a boundary edge (its opposite is a border halfedge).
  std::vector<halfedge_descriptor> halfedges;
  bool closed = false;                 ///< a quad loop (`true`) or a boundary-to-boundary poly-chord
  std::size_t reverse = 0;             ///< index of the same line walked the other way
  std::size_t undirected_id = 0;       ///< shared by a line and its reverse
  std::size_t number_of_self_intersections = 0; ///< faces the line crosses twice (once each way)

  /// number of faces the line visits (= number of its dual halfedges)
  std::size_t length() const { return halfedges.size(); }
  /// a self-intersection-free quad loop
  bool is_simple_loop() const { return closed && number_of_self_intersections == 0; }
};

/// \ingroup PkgQuadMeshStructureDualRef
/// All dual parametric lines of an all-quad mesh, with per dual halfedge its line, its
/// position on the line and the position of the next self-intersection (the speed-up data
/// of the paper's Section 3).
///
/// Halfedges are addressed through a halfedge index map (`get(himap, h)` in
/// `[0, num_halfedges(g))`); halfedges without a face (border halfedges) are on no line.
template <class FaceGraph>
class Dual_parametric_lines
{
public:
  /// the graph traits of the mesh
  typedef boost::graph_traits<FaceGraph> GT;
  /// a halfedge of the mesh, i.e. a dual halfedge
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  /// a face of the mesh
  typedef typename GT::face_descriptor face_descriptor;
  /// one directed line
  typedef Dual_parametric_line<FaceGraph> Line;

  /// "no line" / "no position": the value for border halfedges and for positions past the end
  static constexpr std::size_t npos = (std::numeric_limits<std::size_t>::max)();

  /// Traces all lines of `g`, which must be an all-quad mesh.
  ///
  /// \cgalNamedParamsBegin
  ///   \cgalParamNBegin{halfedge_index_map}
  ///     \cgalParamDescription{a property map associating to each halfedge of `g` a unique index
  ///       in `[0, num_halfedges(g))`}
  ///     \cgalParamType{a model of `ReadablePropertyMap` with `halfedge_descriptor` as key and
  ///       `std::size_t` as value}
  ///     \cgalParamDefault{an automatically indexed internal map}
  ///   \cgalParamNEnd
  /// \cgalNamedParamsEnd
  template <class NamedParameters = CGAL::parameters::Default_named_parameters>
  explicit Dual_parametric_lines(const FaceGraph& g,
                                 const NamedParameters& np = CGAL::parameters::default_values())
    : g_(g)
  {
    auto himap = CGAL::get_initialized_halfedge_index_map(g, np);
    index_ = [himap](halfedge_descriptor h) { return static_cast<std::size_t>(get(himap, h)); };
    build();
  }

  /// the mesh the lines were traced on
  const FaceGraph& graph() const { return g_; }
  /// all directed lines; each undirected line appears twice, once per direction
  const std::vector<Line>& lines() const { return lines_; }
  /// the directed line of index `i`
  const Line& line(std::size_t i) const { return lines_[i]; }
  /// number of directed lines (twice the number of undirected lines)
  std::size_t number_of_lines() const { return lines_.size(); }
  /// number of undirected lines (each counted once, not once per direction)
  std::size_t number_of_undirected_lines() const { return lines_.size() / 2; }

  /// whether `h` is a dual halfedge (has a face to leave)
  bool is_on_a_line(halfedge_descriptor h) const { return line_of_[index_(h)] != npos; }
  /// index of the directed line `h` lies on (`npos` for a border halfedge)
  std::size_t line_index(halfedge_descriptor h) const { return line_of_[index_(h)]; }
  /// position of `h` on its directed line
  std::size_t position(halfedge_descriptor h) const { return pos_of_[index_(h)]; }
  /// undirected id of the line through edge(h) (same for `h` and `opposite(h)`)
  std::size_t undirected_line_index(halfedge_descriptor h) const
  {
    std::size_t l = line_of_[index_(h)];
    if(l == npos) l = line_of_[index_(opposite(h, g_))];
    return lines_[l].undirected_id;
  }
  /// whether the face `h` leaves is crossed twice by the line of `h`
  bool leaves_self_intersection(halfedge_descriptor h) const
  {
    return lines_[line_of_[index_(h)]].undirected_id == undirected_line_index(prev(h, g_));
  }
  /// Position (on the directed line of `h`, counted from `position(h)` forward, cyclically on
  /// closed lines, `position(h)` included) of the next face that the line crosses twice; the
  /// returned value is the number of steps from `h` to it, or `npos` if there is none ahead.
  std::size_t steps_to_next_self_intersection(halfedge_descriptor h) const
  {
    return next_self_[index_(h)];
  }

  /// the step along a directed line, cyclic on closed ones (`npos` past the end of an open one)
  std::size_t advance(std::size_t line, std::size_t pos, std::size_t steps) const
  {
    const Line& l = lines_[line];
    if(l.closed) return (pos + steps) % l.length();
    return pos + steps < l.length() ? pos + steps : npos;
  }

private:
  std::size_t idx(halfedge_descriptor h) const { return index_(h); }

  void build()
  {
    const std::size_t nh = num_halfedges(g_);
    line_of_.assign(nh, npos);
    pos_of_.assign(nh, npos);
    next_self_.assign(nh, npos);
    for(face_descriptor f : faces(g_))
      if(degree(f, g_) != 4)
        throw std::invalid_argument("Dual_parametric_lines: the mesh has a face that is not a quad");

    for(halfedge_descriptor h0 : halfedges(g_)) {
      if(is_border(h0, g_) || line_of_[idx(h0)] != npos) continue;
      // Walk back to the start of an open line, or around to h0 on a closed one.
      halfedge_descriptor s = h0;
      bool closed = false;
      for(;;) {
        const halfedge_descriptor p = opposite(next(next(s, g_), g_), g_); // previous dual halfedge
        if(is_border(p, g_)) break;
        s = p;
        if(s == h0) { closed = true; break; }
      }
      Line l;
      l.closed = closed;
      const std::size_t id = lines_.size();
      halfedge_descriptor h = s;
      do {
        line_of_[idx(h)] = id;
        pos_of_[idx(h)] = l.halfedges.size();
        l.halfedges.push_back(h);
        h = next_dual_halfedge(h, Turn::straight, g_);
      } while(h != GT::null_halfedge() && h != s);
      lines_.push_back(std::move(l));
    }
    // Pair each line with its reverse and give both one undirected id.
    std::size_t nu = 0;
    for(std::size_t i = 0; i < lines_.size(); ++i) {
      Line& l = lines_[i];
      const std::size_t r = line_of_[idx(opposite(l.halfedges.front(), g_))];
      if(r == npos) {
        // An open line's first halfedge has a face on both sides, so its reverse exists,
        // unless the line is a single boundary-to-boundary face: then the opposite of the
        // first halfedge is the border; use the entry edge instead.
        l.reverse = line_of_[idx(next(next(l.halfedges.front(), g_), g_))];
      } else {
        l.reverse = r;
      }
      if(l.reverse > i || l.reverse == i) l.undirected_id = nu++;
      else l.undirected_id = lines_[l.reverse].undirected_id;
    }
    // Self-intersections and steps to the next one.
    for(Line& l : lines_) {
      const std::size_t n = l.length();
      std::vector<char> self(n, 0);
      for(std::size_t i = 0; i < n; ++i) {
        self[i] = lines_[line_of_[idx(prev(l.halfedges[i], g_))]].undirected_id == l.undirected_id;
        l.number_of_self_intersections += self[i] ? 1 : 0;
      }
      std::size_t next = npos;
      const std::size_t passes = l.closed ? 2 : 1;
      for(std::size_t k = passes * n; k-- > 0;) {
        const std::size_t i = k % n;
        if(self[i]) next = k;
        if(k < n) next_self_[idx(l.halfedges[i])] = next == npos ? npos : next - k;
      }
    }
  }

  const FaceGraph& g_;
  std::function<std::size_t(halfedge_descriptor)> index_;
  std::vector<Line> lines_;
  std::vector<std::size_t> line_of_, pos_of_, next_self_;
};

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
