// Removing a q-helix with a GP-operator (Bommes et al. 2011, Section 2.5).
//
// For a helix H the correction path D is a column of quads across H's cylindrical region:
// the dual line orthogonal to H through one of its faces, followed in both directions as long
// as it stays in the region (the faces H visits, windings of either direction included).
// Every crossed edge is shifted (all shift-left or all shift-right: both are tried, the
// paper does not say which, and on the shifted cube only one of them repairs the band).
// If the column closes on itself, D is already a GP-operator (a shift ring); otherwise every
// other shift of a region edge parallel to the column is forbidden and D is closed by the
// iterative GP-operator search from its last to its first step. One removal lowers |pitch|
// by one: helices of pitch > 1 are removed by repeating it.
#ifndef CGAL_QUAD_MESH_STRUCTURE_REMOVE_Q_HELIX_H
#define CGAL_QUAD_MESH_STRUCTURE_REMOVE_Q_HELIX_H

#include <CGAL/Quad_mesh_structure/dual_halfedge.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>

#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// One way to remove a helix: the correction column and the GP-operator that closes it.
template <class FaceGraph>
struct Helix_correction
{
  /// a halfedge of the mesh, i.e. a dual halfedge
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  std::vector<halfedge_descriptor> column; ///< dual halfedges of D, in walking order
  bool closed_column = false;              ///< D closed on itself: a pure shift ring
  /// the shift applied along D (`Atomic_operation::shift_left` or `shift_right`)
  Atomic_operation shift = Atomic_operation::shift_right;
  GP_operator<FaceGraph> gp_operator;      ///< D extended to a GP-operator
};

namespace internal {

// Flags over face indices: the faces of a helix's whole dual line (its bundle: the other
// windings of the same line, in either direction, lie beside it). A column across the bundle
// closes on itself where the line covers a whole cylinder (the shifted cube's band).
template <class FaceGraph>
std::vector<char> line_region(const Dual_parametric_lines<FaceGraph>& lines, std::size_t line,
                              const FaceGraph& g)
{
  std::vector<char> region(num_faces(g), 0);
  for(auto h : lines.line(line).halfedges)
    region[get(CGAL::face_index, g, face(h, g))] = 1;
  return region;
}

// The column of quads through face(e), orthogonal to e's line, kept inside `region`;
// walking order: leaving face(e) to the left. Stops where the column leaves the region,
// meets the boundary, or comes back to a face it passed (closed if it returns to its start
// in the same direction).
template <class FaceGraph>
std::pair<std::vector<typename boost::graph_traits<FaceGraph>::halfedge_descriptor>, bool>
correction_column(typename boost::graph_traits<FaceGraph>::halfedge_descriptor e,
                  const std::vector<char>& region, const FaceGraph& g)
{
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  typedef typename boost::graph_traits<FaceGraph>::face_descriptor face_descriptor;
  auto fid = [&](face_descriptor f) { return std::size_t(get(CGAL::face_index, g, f)); };
  const face_descriptor start = face(e, g);
  // The faces passed, as stamps kept per thread: flags cleared per column cost O(#faces) per
  // column, and an unordered_set was 1.8 % of fertility's instructions.
  static thread_local std::vector<std::uint32_t> stamp;
  static thread_local std::uint32_t epoch = 0;
  if(stamp.size() < region.size()) stamp.resize(region.size(), 0u);
  if(++epoch == 0) { std::fill(stamp.begin(), stamp.end(), 0u); epoch = 1; }
  stamp[fid(start)] = epoch;
  auto walk = [&](halfedge_descriptor h, std::vector<halfedge_descriptor>& out) -> bool {
    for(;;) {
      if(is_border(opposite(h, g), g)) return false;
      const face_descriptor b = face(opposite(h, g), g);
      const std::size_t fb = fid(b);
      if(!region[fb]) return false;
      if(b == start) { out.push_back(h); return true; }
      if(stamp[fb] == epoch) return false;
      stamp[fb] = epoch;
      out.push_back(h);
      h = next_dual_halfedge(h, Turn::straight, g);
    }
  };
  std::vector<halfedge_descriptor> forward, backward;
  if(walk(next(e, g), forward)) {
    // Closed only if the ring re-enters the start face where the column began.
    if(next_dual_halfedge(forward.back(), Turn::straight, g) == next(e, g))
      return std::make_pair(forward, true);
    forward.pop_back();
    return std::make_pair(forward, false);
  }
  walk(prev(e, g), backward);
  std::vector<halfedge_descriptor> column;
  for(auto it = backward.rbegin(); it != backward.rend(); ++it)
    column.push_back(opposite(*it, g));
  column.insert(column.end(), forward.begin(), forward.end());
  return std::make_pair(column, false);
}

// Marks (by halfedge index) the halfedges parallel to a helix's line in the faces it
// visits, both orientations: shifting one of them changes that helix's pitch or breaks
// that loop.
// `list`, if given, receives the indices marked (repeats included).
template <class FaceGraph, class Helix>
void mark_side_halfedges(const Helix& helix, const FaceGraph& g, std::vector<char>& marks,
                         const std::vector<char>* skip_faces = nullptr, std::vector<std::size_t>* list = nullptr)
{
  for(auto h : helix.dual_halfedges) {
    if(skip_faces && (*skip_faces)[get(CGAL::face_index, g, face(h, g))])
      continue;
    for(auto s : {next(h, g), prev(h, g)})
      for(auto x : {s, opposite(s, g)}) {
        const std::size_t i = get(CGAL::halfedge_index, g, x);
        marks[i] = 1;
        if(list) list->push_back(i);
      }
  }
}

// Deterministic, platform-independent Fisher-Yates shuffle.
template <class T>
void seeded_shuffle(std::vector<T>& v, std::uint32_t seed)
{
  std::mt19937 rng(seed);
  for(std::size_t i = v.size(); i > 1; --i)
    std::swap(v[i - 1], v[std::size_t(rng() % i)]);
}

// q_helix_corrections() with every column closed once per collapse cost of `costs`
// (GP_operator_finder::set_collapse_cost()): `out[k]` receives the corrections closed with
// `costs[k]`, as q_helix_corrections() with that cost would; the columns and forbidden
// shifts are computed once. The finder's cost is restored.
template <class FaceGraph, class VertexPointMap, class Helix>
void q_helix_corrections_for_costs(GP_operator_finder<FaceGraph, VertexPointMap>& finder, const FaceGraph& g,
                                   const Helix& helix, const std::vector<char>& region,
                                   const std::vector<char>& protected_halfedges,
                                   std::size_t maximum_number_of_columns, std::uint32_t seed,
                                   const std::vector<double>& costs,
                                   std::vector<std::vector<Helix_correction<FaceGraph> > >& out,
                                   const std::vector<typename boost::graph_traits<FaceGraph>::halfedge_descriptor>*
                                     protected_list = nullptr)
{
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  typedef GP_operator_step<FaceGraph> Step;
  out.assign(costs.size(), std::vector<Helix_correction<FaceGraph> >());
  if(helix.dual_halfedges.empty())
    return;
  const double cost_before = finder.collapse_cost();
  auto hid = [&](halfedge_descriptor h) { return std::size_t(get(CGAL::halfedge_index, g, h)); };

  const std::size_t first_winding = (std::min)(helix.dual_halfedges.size(),
                                               (std::max)(std::size_t(1), helix.turn_length));
  std::vector<std::size_t> positions(first_winding);
  for(std::size_t i = 0; i < first_winding; ++i) positions[i] = i;
  internal::seeded_shuffle(positions, seed);

  // The shifts never used, whatever the column: the helix's side halfedges (as
  // mark_side_halfedges() marks them) and the protected ones, forbidden once in the finder
  // for all the columns (each column's own halfedges are lifted by close()). From
  // `protected_list` if given: no pass over all halfedges per helix (on dragon that pass was
  // 11 % of the optimizer's time). Sorting this list and building each column's forbidden
  // steps from it were 13 % of fertility's time.
  std::vector<halfedge_descriptor> never_shifted;
  never_shifted.reserve(4 * helix.dual_halfedges.size() + (protected_list ? protected_list->size() : 0));
  for(auto h : helix.dual_halfedges)
    for(auto s : {next(h, g), prev(h, g)}) {
      never_shifted.push_back(s);
      never_shifted.push_back(opposite(s, g));
    }
  if(protected_list)
    never_shifted.insert(never_shifted.end(), protected_list->begin(), protected_list->end());
  else if(!protected_halfedges.empty())
    for(auto h : halfedges(g))
      if(protected_halfedges[hid(h)]) never_shifted.push_back(h);
  finder.forbid_shifts_in_closings(never_shifted);
  const std::vector<Step> forbidden; // (all in never_shifted)

  std::vector<std::vector<halfedge_descriptor> > tried;
  std::size_t columns = 0;
  for(std::size_t pos : positions) {
    if(columns >= maximum_number_of_columns)
      break;
    auto col = internal::correction_column(helix.dual_halfedges[pos], region, g);
    if(col.first.empty())
      continue;
    // Columns through faces of one ring are the same ring.
    std::vector<halfedge_descriptor> key = col.first;
    std::sort(key.begin(), key.end());
    if(std::find(tried.begin(), tried.end(), key) != tried.end())
      continue;
    tried.push_back(key);
    ++columns;
    bool touches_protected = false;
    for(auto h : col.first)
      touches_protected = touches_protected ||
        (!protected_halfedges.empty() && protected_halfedges[get(CGAL::halfedge_index, g, h)]);
    if(touches_protected)
      continue;
    for(std::size_t k = 0; k < costs.size(); ++k) {
      if(costs.size() > 1 || costs[k] != cost_before) finder.set_collapse_cost(costs[k]);
      for(Atomic_operation shift : {Atomic_operation::shift_right, Atomic_operation::shift_left}) {
        std::vector<Step> open_path;
        for(auto h : col.first) open_path.push_back(Step{h, shift});
        std::optional<GP_operator<FaceGraph> > op = finder.close(open_path, forbidden);
        if(!op)
          continue;
        Helix_correction<FaceGraph> c;
        c.column = col.first;
        c.closed_column = col.second;
        c.shift = shift;
        c.gp_operator = *op;
        out[k].push_back(std::move(c));
      }
    }
  }
  if(finder.collapse_cost() != cost_before) finder.set_collapse_cost(cost_before);
  finder.forbid_shifts_in_closings(std::vector<halfedge_descriptor>());
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Computes the ways to remove `helix` with GP-operators found by `finder` on the current
/// mesh: for up to `maximum_number_of_columns` columns through faces of its first winding
/// (in a seeded order), kept inside `region` (flags over face indices: the faces of the
/// helix's dual line, see the header comment), and both shift directions, D extended to a
/// GP-operator. Shifts on the
/// halfedges flagged in `protected_halfedges` (indexed by halfedge index; may be empty) are
/// never used: the optimizer protects pitch-0 loops and helices with two or more windings
/// there. The mesh is unchanged.
template <class FaceGraph, class VertexPointMap, class Helix>
std::vector<Helix_correction<FaceGraph> >
q_helix_corrections(GP_operator_finder<FaceGraph, VertexPointMap>& finder, const FaceGraph& g,
                    const Helix& helix, const std::vector<char>& region,
                    const std::vector<char>& protected_halfedges,
                    std::size_t maximum_number_of_columns = 8, std::uint32_t seed = 0)
{
  std::vector<std::vector<Helix_correction<FaceGraph> > > out;
  internal::q_helix_corrections_for_costs(finder, g, helix, region, protected_halfedges,
                                          maximum_number_of_columns, seed,
                                          std::vector<double>(1, finder.collapse_cost()), out);
  return std::move(out.front());
}

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Result of `remove_q_helix()`.
struct Helix_removal_result
{
  bool removed = false;             ///< a GP-operator was applied
  std::size_t candidates = 0;       ///< GP-operators found for the columns tried
  std::size_t removed_faces = 0;    ///< faces the applied operator removed
  /// the status of the last execution tried: `success` if `removed`; also `success` when no
  /// operator was found (`candidates == 0`)
  GP_execution_status status = GP_execution_status::success;
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Removes one unit of pitch of `helix` (detected on the current `pm`) with the GP-operator
/// that removes the fewest faces among those found for up to eight correction columns and
/// both shift directions (ties: first found, in the seeded column order). Strong guarantee:
/// if no operator is found or none executes, `pm` is unchanged.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{random_seed}
///     \cgalParamDescription{seed of the column order}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges: never shifted, feature lines never merged}
///     \cgalParamType{a class model of `ReadWritePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
///   \cgalParamNBegin{allow_singularity_merges}
///     \cgalParamDescription{whether singular vertices may be merged}
///     \cgalParamType{Boolean}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class PolygonMesh, class Helix, class NamedParameters = parameters::Default>
Helix_removal_result remove_q_helix(PolygonMesh& pm, const Helix& helix,
                                    const NamedParameters& np = parameters::default_values())
{
  const std::uint32_t seed = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, CGAL::internal_np::random_seed), 0u);
  Helix_removal_result r;
  std::vector<Helix_correction<PolygonMesh> > cands;
  {
    const Dual_parametric_lines<PolygonMesh> lines(pm);
    if(helix.line >= lines.number_of_lines())
      return r;
    GP_operator_finder<PolygonMesh, internal::Gp_vpm<PolygonMesh, NamedParameters> > finder(pm, np);
    cands = q_helix_corrections(finder, pm, helix, internal::line_region(lines, helix.line, pm),
                                std::vector<char>(), 8, seed);
  }
  r.candidates = cands.size();
  std::stable_sort(cands.begin(), cands.end(), [](const auto& a, const auto& b) {
    return a.gp_operator.predicted_removed_faces < b.gp_operator.predicted_removed_faces;
  });
  for(const auto& c : cands) {
    const GP_execution_result e = execute_gp_operator(pm, c.gp_operator, np);
    r.status = e.status;
    if(e) {
      r.removed = true;
      r.removed_faces = e.removed_faces;
      return r;
    }
  }
  return r;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
