// Poly-chord collapse (Daniels et al. 2008): the GP-operator made of collapses only, along
// a closed dual parametric loop (Section 2.3, "Using GP-operators").
#ifndef CGAL_QUAD_MESH_STRUCTURE_POLY_CHORD_COLLAPSE_H
#define CGAL_QUAD_MESH_STRUCTURE_POLY_CHORD_COLLAPSE_H

#include <CGAL/Quad_mesh_structure/dual_halfedge.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>

#include <optional>
#include <utility>
#include <unordered_map>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// The poly-chord through dual halfedge `h`: the dual halfedges met walking straight from `h`
/// until it comes back, `h` first. Empty if the walk reaches the boundary (an open
/// poly-chord, which no GP-operator can collapse) or if `h` is a boundary halfedge.
template <class FaceGraph>
std::vector<typename boost::graph_traits<FaceGraph>::halfedge_descriptor>
poly_chord(const FaceGraph& g, typename boost::graph_traits<FaceGraph>::halfedge_descriptor h)
{
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  std::vector<halfedge_descriptor> loop;
  if(!is_interior_dual_halfedge(h, g)) return loop;
  const std::size_t limit = num_halfedges(g) + 1;
  halfedge_descriptor x = h;
  do {
    loop.push_back(x);
    x = next_dual_halfedge(x, Turn::straight, g);
    if(x == boost::graph_traits<FaceGraph>::null_halfedge() || is_border(opposite(x, g), g) ||
       x == opposite(h, g) || loop.size() > limit) {
      loop.clear();
      return loop;
    }
  } while(x != h);
  return loop;
}

namespace internal {

// The collapse of the closed poly-chord `loop` (as poly_chord() gives it) as a GP-operator,
// trial-executed with `finder` (built on the current state of `g`) and left pending on
// success: the caller reads the changed mesh (the quad-loop reduction counts its patches)
// and then calls finder.rollback(). `last_failure`, if given, receives the status of the
// last rejected trial (or `not_realizable` if no start passed the post-evaluation).
template <class FaceGraph, class Finder>
std::optional<GP_operator<FaceGraph> >
poly_chord_collapse_trial(const FaceGraph& g, Finder& finder,
                          const std::vector<typename boost::graph_traits<FaceGraph>::halfedge_descriptor>& loop,
                          GP_execution_status* last_failure = nullptr)
{
  typedef typename boost::graph_traits<FaceGraph>::face_descriptor face_descriptor;
  if(last_failure) *last_failure = GP_execution_status::not_realizable;
  if(loop.empty()) return std::nullopt;
  // Faces crossed once may start the cycle (a start face must not be revisited).
  std::unordered_map<std::size_t, int> crossings;
  auto fidx = CGAL::get_initialized_face_index_map(g);
  for(const auto& x : loop) ++crossings[std::size_t(get(fidx, face(x, g)))];
  const std::size_t n = loop.size();
  int tries = 0;
  for(std::size_t s = 0; s < n && tries < 8; ++s) {
    const face_descriptor f = face(loop[s], g);
    if(crossings[std::size_t(get(fidx, f))] != 1) continue;
    ++tries;
    GP_operator<FaceGraph> op;
    for(std::size_t k = 0; k < n; ++k)
      op.steps.push_back(GP_operator_step<FaceGraph>{loop[(s + k) % n], Atomic_operation::collapse});
    const auto predicted = finder.post_evaluate(op.steps);
    if(!predicted) continue;
    op.predicted_removed_faces = *predicted;
    op.number_of_searches = 0;
    const GP_execution_result r = finder.trial(op.steps, long(*predicted), true);
    if(!r) {
      if(last_failure) *last_failure = r.status;
      continue;
    }
    return op;
  }
  return std::nullopt;
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// The GP-operator that collapses the poly-chord through `h` (all steps collapses), checked
/// by a trial execution; `std::nullopt` if the poly-chord is open or its collapse is not
/// executable (link condition, singular or feature merges, frozen elements). A
/// self-intersecting poly-chord crosses faces twice orthogonally, which the paper allows;
/// since the result of such double visits depends on where the cycle starts, the start is
/// chosen on a face crossed once, and a few of them are tried. `g` is left unchanged.
///
/// Named parameters as for `find_gp_operator()`.
template <class FaceGraph, class NamedParameters = parameters::Default>
std::optional<GP_operator<FaceGraph> >
poly_chord_collapse_operator(FaceGraph& g, typename boost::graph_traits<FaceGraph>::halfedge_descriptor h,
                             const NamedParameters& np = parameters::default_values())
{
  const auto loop = poly_chord(g, h);
  if(loop.empty()) return std::nullopt;
  GP_operator_finder<FaceGraph, internal::Gp_vpm<FaceGraph, NamedParameters> > finder(g, np);
  auto op = internal::poly_chord_collapse_trial(std::as_const(g), finder, loop);
  if(op) finder.rollback();
  return op;
}

/// \ingroup PkgQuadMeshStructureGPOperatorsRef
/// Collapses the poly-chord through dual halfedge `h`: every edge it crosses is collapsed
/// and its quads disappear. Strong guarantee: on failure `g` is unchanged. Returns the
/// status and the number of removed faces.
///
/// Named parameters as for `find_gp_operator()`.
template <class FaceGraph, class NamedParameters = parameters::Default>
GP_execution_result collapse_poly_chord(FaceGraph& g, typename boost::graph_traits<FaceGraph>::halfedge_descriptor h,
                                        const NamedParameters& np = parameters::default_values())
{
  const auto op = poly_chord_collapse_operator(g, h, np);
  if(!op) {
    GP_execution_result r;
    r.status = GP_execution_status::not_realizable;
    return r;
  }
  return execute_gp_operator(g, *op, np);
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
