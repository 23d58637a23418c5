// The stop policy of optimize_base_complex(): what it is shown at an operator boundary, and
// the default, which adds no stop to the named parameters' limits.
#ifndef CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_OPTIMIZATION_STOP_H
#define CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_OPTIMIZATION_STOP_H

#include <cstddef>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The state of an optimization at an operator boundary, as a stop policy
/// (`BaseComplexOptimizationStop`) sees it.
struct Base_complex_optimization_stop_state
{
  std::size_t rounds = 0;       ///< detection rounds so far
  std::size_t operations = 0;   ///< GP-operators applied so far
  std::size_t faces = 0;        ///< faces of the current mesh
  std::size_t patches = 0;      ///< base-complex patches of the current mesh
  std::size_t input_faces = 0;  ///< faces of the input
  std::size_t input_patches = 0; ///< base-complex patches of the input
  double seconds = 0;           ///< since the optimizer started
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The default model of `BaseComplexOptimizationStop`: it never stops the run itself, which
/// then ends when no improving operator is left or at the named parameters'
/// `maximum_number_of_operations`, `time_limit` or the visitor's `stop_requested()`.
struct No_stop_policy
{
  /// Never true.
  bool operator()(const Base_complex_optimization_stop_state&) const { return false; }
};

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
