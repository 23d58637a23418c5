// q-helices of an all-quad mesh (Bommes, Lempfer, Kobbelt 2011, Section 2.4 and the
// detection paragraph of Section 3).
//
// Reading of the definition implemented here (see also the README of the tests):
//
// * Side step. For a dual halfedge e (walker leaves face A across edge {R, L}, L = target(e)),
//   the side step to the left is the parallel dual halfedge one quad to the left,
//   next(opposite(next(e))). It is defined in the grid metric only if L is an interior
//   vertex of valence 4. Side steps to the right are the inverse. h side steps to the left
//   from e walk along the dual line orthogonal to e's line through A.
// * Relation. Walking left from e, the first face of that orthogonal line where e's own
//   line crosses again *in the same orientation* as e, at position q, gives the pitch
//   candidate h >= 1 (the smallest number of side steps equivalent to a walk along the
//   line); it counts only if all h left vertices passed are interior and regular. Crossings
//   of the line in the opposite orientation are passed over (interleaved windings running
//   the other way, e.g. the cube with a shifted band). Stopping at the first crossing of
//   either orientation (the paper's detection heuristic read literally) misses those.
// * Reading. On an open line q > p gives pitch +h with turn length q - p (anchored at e_p),
//   q < p gives pitch -h with turn length p - q (anchored at e_q). On a closed line of length
//   L the same adjacency reads (+h, delta) at e_p or (-h, L - delta) at e_q, delta = q - p mod L;
//   the turn is the shorter way round (ties: +h). Positive pitch = left side steps =
//   right-handed for outward (counter-clockwise) orientation.
// * q-helix. A maximal run of consecutive anchors e_p..e_{p+m-1} of one line with the same
//   (pitch, turn length tau): the helix is e_p..e_{p+m-1+tau} (capped at the line on a closed
//   line), its length l = m + tau dual edges, its winding number gamma = l / tau.
// * Minimal q-helix. |pitch| <= tau, and no other q-helix of smaller |pitch| lies on a
//   subset of its dual edges.
// * Pitch-0 loop. A closed dual line without self-intersection that carries no minimal
//   q-helix of nonzero pitch (a line whose windings lie beside each other is a helix to be
//   removed, not a loop to protect). Its turn length and length are the line length.
//
// Cost: one pass over the dual halfedges with O(1) work each (precomputed per dual halfedge:
// line, position, steps to the next face where the same directed transverse line recurs, and prefix
// counts of non-regular vertices), plus sorting the anchors: O(n log n).
#ifndef CGAL_QUAD_MESH_STRUCTURE_Q_HELICES_H
#define CGAL_QUAD_MESH_STRUCTURE_Q_HELICES_H

#include <CGAL/Quad_mesh_structure/dual_parametric_lines.h>
#include <CGAL/Quad_mesh_structure/parameters.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>
#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <ostream>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureHelicesRef
/// A q-helix (or, with `pitch == 0`, a self-intersection-free quad loop).
template <class FaceGraph>
struct Q_helix
{
  /// a halfedge of the mesh, i.e. a dual halfedge
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  int pitch = 0;                 ///< signed: > 0 right-handed (left side steps), < 0 left-handed
  std::size_t turn_length = 0;   ///< tau: steps along the line equal to |pitch| side steps
  std::size_t length = 0;        ///< l: number of dual edges of the helix
  double winding_number = 0.;    ///< gamma = l / tau
  /// the dual halfedges in walking order (each leaves one face; see dual_halfedge.h)
  std::vector<halfedge_descriptor> dual_halfedges;
  std::size_t line = 0;          ///< index of the directed line in `Dual_parametric_lines::lines()`
  std::size_t first_position = 0;///< position of `dual_halfedges.front()` on that line
  /// number of dual edges e_i of the helix for which e_{i+tau} is |pitch| side steps away
  /// (= length - turn_length for a helix, = length for a pitch-0 loop)
  std::size_t number_of_anchors = 0;
};

/// \ingroup PkgQuadMeshStructureHelicesRef
/// What `detect_q_helices()` finds.
template <class FaceGraph>
struct Q_helix_detection_result
{
  std::vector<Q_helix<FaceGraph> > helices;          ///< minimal q-helices, pitch != 0
  std::vector<Q_helix<FaceGraph> > pitch_zero_loops; ///< self-intersection-free quad loops to protect
  std::size_t number_of_candidates = 0;      ///< all q-helices before the minimality tests
  std::size_t rejected_pitch_above_turn = 0; ///< |pitch| > tau (the orthogonal helices)
  std::size_t rejected_containing_smaller_pitch = 0; ///< contain a q-helix of smaller |pitch|
  std::size_t number_of_dual_lines = 0;      ///< undirected dual lines
  /// undirected dual lines that are closed (quad loops)
  std::size_t number_of_closed_dual_lines = 0;

  /// minimal helices per signed pitch
  std::map<int, std::size_t> pitch_histogram() const
  {
    std::map<int, std::size_t> m;
    for(const auto& h : helices) ++m[h.pitch];
    return m;
  }
  /// minimal helices with winding number at least `gamma`
  std::size_t number_of_helices_with_winding_at_least(double gamma) const
  {
    std::size_t n = 0;
    for(const auto& h : helices) n += h.winding_number >= gamma ? 1 : 0;
    return n;
  }
};

namespace internal {

template <class FaceGraph>
struct Q_helix_anchor
{
  std::size_t line, pos;
  int pitch;
  std::size_t tau;
  bool operator<(const Q_helix_anchor& o) const
  {
    return std::tie(line, pitch, tau, pos) < std::tie(o.line, o.pitch, o.tau, o.pos);
  }
};

// Interval [start, start + len) on a line of length n (cyclic if closed).
inline bool interval_contains(std::size_t bs, std::size_t bl, std::size_t as, std::size_t al,
                              std::size_t n, bool closed)
{
  if(closed) {
    if(bl >= n) return true;
    const std::size_t off = (as + n - bs) % n;
    return off + al <= bl;
  }
  return as >= bs && as + al <= bs + bl;
}

} // namespace internal

namespace internal {

// `stop_at_any_crossing`: the paper's detection heuristic taken literally (the side walk
// stops at the first face its line crosses, in either orientation). The default (false)
// follows the definition: the smallest number of side steps that reaches the line in the
// same orientation, passing crossings in the other orientation (interleaved opposite
// windings, as on the cube with a shifted band).
template <class FaceGraph, class NamedParameters>
Q_helix_detection_result<FaceGraph>
detect_q_helices_impl(const Dual_parametric_lines<FaceGraph>& lines, const NamedParameters& np,
                      bool stop_at_any_crossing)
{
  typedef boost::graph_traits<FaceGraph> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef Dual_parametric_line<FaceGraph> Line;
  const std::size_t npos = Dual_parametric_lines<FaceGraph>::npos;
  const FaceGraph& g = lines.graph();
  auto vimap = CGAL::get_initialized_vertex_index_map(g, np);
  auto himap = CGAL::get_initialized_halfedge_index_map(g, np);

  Q_helix_detection_result<FaceGraph> result;
  result.number_of_dual_lines = lines.number_of_undirected_lines();

  // Regular interior vertices (side steps go around them).
  std::vector<char> regular(num_vertices(g), 0);
  for(vertex_descriptor v : vertices(g))
    regular[get(vimap, v)] = (!is_border(v, g) && degree(v, g) == 4) ? 1 : 0;

  // Per directed line: prefix counts of non-regular right vertices (doubled on closed
  // lines), and per dual halfedge the steps to the next face where the same transverse line
  // crosses again (the first intersection of the orthogonal line with that line).
  const std::vector<Line>& L = lines.lines();
  std::vector<std::vector<unsigned> > bad_prefix(L.size());
  std::vector<std::size_t> next_same(num_halfedges(g), npos);
  std::vector<std::size_t> last_seen(stop_at_any_crossing ? lines.number_of_undirected_lines()
                                                          : lines.number_of_lines(), npos);
  for(std::size_t li = 0; li < L.size(); ++li) {
    const Line& l = L[li];
    const std::size_t n = l.length();
    const std::size_t passes = l.closed ? 2 : 1;
    auto& bp = bad_prefix[li];
    bp.assign(passes * n + 1, 0);
    for(std::size_t k = 0; k < passes * n; ++k)
      bp[k + 1] = bp[k] + (regular[get(vimap, source(l.halfedges[k % n], g))] ? 0u : 1u);
    std::vector<std::size_t> trans(n);
    for(std::size_t i = 0; i < n; ++i)
      trans[i] = stop_at_any_crossing ? lines.undirected_line_index(prev(l.halfedges[i], g))
                                      : lines.line_index(prev(l.halfedges[i], g));
    for(std::size_t k = passes * n; k-- > 0;) {
      const std::size_t i = k % n;
      std::size_t& ls = last_seen[trans[i]];
      if(k < n) next_same[get(himap, l.halfedges[i])] = ls == npos ? npos : ls - k;
      ls = k;
    }
    for(std::size_t i = 0; i < n; ++i) last_seen[trans[i]] = npos;
  }

  // Anchors: one left walk per dual halfedge of the canonical direction of each line.
  std::vector<internal::Q_helix_anchor<FaceGraph> > anchors;
  for(std::size_t li = 0; li < L.size(); ++li) {
    const Line& l = L[li];
    if(l.reverse < li) continue; // each undirected line once
    if(l.closed) ++result.number_of_closed_dual_lines;
    const std::size_t n = l.length();
    const std::size_t first_anchor = anchors.size();
    for(std::size_t p = 0; p < n; ++p) {
      const halfedge_descriptor e = l.halfedges[p];
      const halfedge_descriptor d0 = next(e, g);
      if(!lines.is_on_a_line(d0)) continue;
      const std::size_t k = next_same[get(himap, d0)];
      if(k == npos) continue;
      const std::size_t lp = lines.line_index(d0), j0 = lines.position(d0);
      const Line& lo = L[lp];
      if(bad_prefix[lp][j0 + k] - bad_prefix[lp][j0] != 0) continue;
      const halfedge_descriptor x = prev(lo.halfedges[(j0 + k) % lo.length()], g);
      if(x == e) continue;                         // the orthogonal loop closes: no offset
      if(lines.line_index(x) != li) continue;      // crossed the other way: orientation differs
      const std::size_t q = lines.position(x);
      const int h = int(k);
      if(!l.closed) {
        if(q > p) anchors.push_back({li, p, h, q - p});
        else anchors.push_back({li, q, -h, p - q});
      } else {
        const std::size_t delta = (q + n - p) % n;
        if(delta <= n - delta) anchors.push_back({li, p, h, delta});
        else anchors.push_back({li, q, -h, n - delta});
      }
    }
    // The anchors are sorted by line first and made line by line: sorting each line's is
    // the full sort, at a fraction of its cost.
    std::sort(anchors.begin() + std::ptrdiff_t(first_anchor), anchors.end());
  }
  anchors.erase(std::unique(anchors.begin(), anchors.end(),
                            [](const internal::Q_helix_anchor<FaceGraph>& a,
                               const internal::Q_helix_anchor<FaceGraph>& b) {
                              return !(a < b) && !(b < a);
                            }),
                anchors.end());

  // Maximal runs of consecutive anchors with equal (line, pitch, tau).
  std::vector<Q_helix<FaceGraph> > candidates;
  for(std::size_t a = 0; a < anchors.size();) {
    std::size_t b = a;
    while(b < anchors.size() && anchors[b].line == anchors[a].line &&
          anchors[b].pitch == anchors[a].pitch && anchors[b].tau == anchors[a].tau)
      ++b;
    const Line& l = L[anchors[a].line];
    const std::size_t n = l.length();
    // runs of consecutive positions within [a, b)
    std::vector<std::pair<std::size_t, std::size_t> > runs; // (start, count)
    for(std::size_t i = a; i < b; ++i) {
      if(!runs.empty() && runs.back().first + runs.back().second == anchors[i].pos)
        ++runs.back().second;
      else
        runs.emplace_back(anchors[i].pos, 1);
    }
    if(l.closed && runs.size() > 1 && runs.front().first == 0 &&
       runs.back().first + runs.back().second == n) {
      runs.back().second += runs.front().second; // wrap around
      runs.erase(runs.begin());
    }
    for(const auto& r : runs) {
      Q_helix<FaceGraph> hx;
      hx.pitch = anchors[a].pitch;
      hx.turn_length = anchors[a].tau;
      hx.line = anchors[a].line;
      hx.first_position = r.first;
      hx.number_of_anchors = r.second;
      hx.length = r.second + hx.turn_length;
      if(l.closed) hx.length = (std::min)(hx.length, n);
      hx.winding_number = double(hx.length) / double(hx.turn_length);
      candidates.push_back(std::move(hx)); // dual halfedges filled in once accepted

    }
    a = b;
  }
  result.number_of_candidates = candidates.size();

  // Minimality. Candidates are grouped by line (anchors were sorted by line first).
  std::vector<char> has_minimal_helix(L.size(), 0);
  std::vector<std::pair<std::size_t, std::size_t> > by_pitch; // (|pitch|, candidate) of one line
  for(std::size_t a = 0; a < candidates.size();) {
    std::size_t b = a;
    while(b < candidates.size() && candidates[b].line == candidates[a].line) ++b;
    const Line& l = L[candidates[a].line];
    // The line's candidates by increasing |pitch|: each one is compared with those of a
    // smaller |pitch| only (testing all pairs was a third of dragon's detection).
    by_pitch.clear();
    for(std::size_t j = a; j < b; ++j) by_pitch.emplace_back(std::size_t(std::abs(candidates[j].pitch)), j);
    std::sort(by_pitch.begin(), by_pitch.end());
    for(std::size_t i = a; i < b; ++i) {
      Q_helix<FaceGraph>& H = candidates[i];
      const std::size_t ah = std::size_t(std::abs(H.pitch));
      if(ah > H.turn_length) { ++result.rejected_pitch_above_turn; continue; }
      bool contains_smaller = false;
      for(std::size_t k = 0; k < by_pitch.size() && by_pitch[k].first < ah && !contains_smaller; ++k) {
        const Q_helix<FaceGraph>& S = candidates[by_pitch[k].second];
        contains_smaller = internal::interval_contains(H.first_position, H.length, S.first_position,
                                                       S.length, l.length(), l.closed);
      }
      if(contains_smaller) { ++result.rejected_containing_smaller_pitch; continue; }
      has_minimal_helix[H.line] = 1;
      // positions first_position .. first_position + length - 1, modulo the line's length
      // (two copies, not a division per halfedge: dragon's helices hold 1.8 million)
      const std::size_t head = (std::min)(H.length, l.length() - H.first_position);
      H.dual_halfedges.reserve(H.length);
      H.dual_halfedges.assign(l.halfedges.begin() + std::ptrdiff_t(H.first_position),
                              l.halfedges.begin() + std::ptrdiff_t(H.first_position + head));
      H.dual_halfedges.insert(H.dual_halfedges.end(), l.halfedges.begin(),
                              l.halfedges.begin() + std::ptrdiff_t(H.length - head));
      result.helices.push_back(std::move(H));
    }
    a = b;
  }

  // Pitch-0 loops.
  for(std::size_t li = 0; li < L.size(); ++li) {
    const Line& l = L[li];
    if(l.reverse < li || !l.is_simple_loop() || has_minimal_helix[li]) continue;
    Q_helix<FaceGraph> z;
    z.pitch = 0;
    z.turn_length = z.length = z.number_of_anchors = l.length();
    z.winding_number = 1.;
    z.line = li;
    z.dual_halfedges = l.halfedges;
    result.pitch_zero_loops.push_back(std::move(z));
  }
  return result;
}


} // namespace internal

/// \ingroup PkgQuadMeshStructureHelicesRef
/// Detects the minimal q-helices and the pitch-0 loops of an all-quad mesh whose dual lines
/// are `lines` (see the header comment for the exact reading of the paper's definition).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_index_map}
///     \cgalParamDescription{a property map associating to each vertex a unique index in
///       `[0, num_vertices(g))`}
///     \cgalParamType{a model of `ReadablePropertyMap` with `vertex_descriptor` key, `std::size_t` value}
///     \cgalParamDefault{an automatically indexed internal map}
///   \cgalParamNEnd
///   \cgalParamNBegin{halfedge_index_map}
///     \cgalParamDescription{a property map associating to each halfedge a unique index in
///       `[0, num_halfedges(g))`; must be the map `lines` was built with}
///     \cgalParamType{a model of `ReadablePropertyMap` with `halfedge_descriptor` key, `std::size_t` value}
///     \cgalParamDefault{an automatically indexed internal map}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class FaceGraph, class NamedParameters = CGAL::parameters::Default_named_parameters>
Q_helix_detection_result<FaceGraph>
detect_q_helices(const Dual_parametric_lines<FaceGraph>& lines,
                 const NamedParameters& np = CGAL::parameters::default_values())
{
  return internal::detect_q_helices_impl(lines, np, false);
}

/// \ingroup PkgQuadMeshStructureHelicesRef
/// Traces the dual lines of `g` and detects its minimal q-helices and pitch-0 loops.
/// Named parameters: as for the other overload.
template <class FaceGraph, class NamedParameters = CGAL::parameters::Default_named_parameters>
Q_helix_detection_result<FaceGraph>
detect_q_helices(const FaceGraph& g, const NamedParameters& np = CGAL::parameters::default_values())
{
  const Dual_parametric_lines<FaceGraph> lines(g, np);
  return detect_q_helices(lines, np);
}

/// \ingroup PkgQuadMeshStructureHelicesRef
/// Writes each helix as one polyline through the centroids of the faces it visits (the
/// faces its dual halfedges leave, plus the face the last one enters when there is one),
/// in CGAL's `.polylines.txt` format: one line `n x1 y1 z1 ... xn yn zn` per helix.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map}
///     \cgalParamDescription{a property map associating points to the vertices of `g`}
///     \cgalParamType{a model of `ReadablePropertyMap` with `vertex_descriptor` key}
///     \cgalParamDefault{`boost::get(CGAL::vertex_point, g)`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class FaceGraph, class HelixRange,
          class NamedParameters = CGAL::parameters::Default_named_parameters>
void write_q_helices_polylines(std::ostream& os, const FaceGraph& g, const HelixRange& helices,
                               const NamedParameters& np = CGAL::parameters::default_values())
{
  typedef boost::graph_traits<FaceGraph> GT;
  auto vpm = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
    get_const_property_map(CGAL::vertex_point, g));
  auto centroid = [&](typename GT::face_descriptor f, double c[3]) {
    c[0] = c[1] = c[2] = 0.;
    std::size_t k = 0;
    for(auto v : vertices_around_face(halfedge(f, g), g)) {
      const auto& p = get(vpm, v);
      c[0] += CGAL::to_double(p.x()); c[1] += CGAL::to_double(p.y()); c[2] += CGAL::to_double(p.z());
      ++k;
    }
    for(int i = 0; i < 3; ++i) c[i] /= double(k);
  };
  const auto old_precision = os.precision(17);
  for(const auto& hx : helices) {
    std::vector<typename GT::face_descriptor> fs;
    for(auto h : hx.dual_halfedges) fs.push_back(face(h, g));
    if(!hx.dual_halfedges.empty()) {
      auto f = face(opposite(hx.dual_halfedges.back(), g), g);
      if(f != GT::null_face()) fs.push_back(f);
    }
    os << fs.size();
    double c[3];
    for(auto f : fs) {
      centroid(f, c);
      os << ' ' << c[0] << ' ' << c[1] << ' ' << c[2];
    }
    os << '\n';
  }
  os.precision(old_precision);
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
