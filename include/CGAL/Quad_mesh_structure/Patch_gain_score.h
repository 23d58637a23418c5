// The default score policy of optimize_base_complex(): patches gained per quad removed.
#ifndef CGAL_QUAD_MESH_STRUCTURE_PATCH_GAIN_SCORE_H
#define CGAL_QUAD_MESH_STRUCTURE_PATCH_GAIN_SCORE_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The default model of `BaseComplexOptimizationScore`: a candidate ranks by the base-complex
/// patches it removes per quad it removes, plus one (so lossless operators rank by how many
/// patches they remove), and it is worth applying if it removes patches and more than
/// `face_loss_weight` of them per quad removed (the named parameter `face_loss_weight` of
/// `optimize_base_complex()` sets it).
struct Patch_gain_score
{
  /// patches a removed quad costs in the improvement test
  double face_loss_weight = 0;

  /// The score with `face_loss_weight`.
  Patch_gain_score(double face_loss_weight = 0) : face_loss_weight(face_loss_weight) {}

  /// The rank of `c`: higher is tried first.
  double operator()(const Base_complex_optimization_candidate& c) const
  {
    return c.patches_after < c.patches_before
             ? double(c.patches_before - c.patches_after) / (1. + double(c.removed_faces)) : 0.;
  }
  /// Whether `c` is worth applying.
  bool is_improving(const Base_complex_optimization_candidate& c) const
  {
    return c.patches_after < c.patches_before &&
           double(c.patches_before - c.patches_after) > face_loss_weight * double(c.removed_faces);
  }
};

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
