// The default acceptance filter of optimize_base_complex() (the fidelity bounds) and what a
// filter is shown of a candidate.
#ifndef CGAL_QUAD_MESH_STRUCTURE_FIDELITY_BOUNDS_FILTER_H
#define CGAL_QUAD_MESH_STRUCTURE_FIDELITY_BOUNDS_FILTER_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// An improving candidate as an acceptance filter (`BaseComplexOptimizationFilter`) sees it:
/// the operator, its figures, the current mesh and a copy of it after the operator and its
/// local smoothing, with the verdict of the fidelity bounds on that copy.
template <class Mesh>
struct Base_complex_optimization_check
{
  const GP_operator<Mesh>& gp_operator;               ///< the candidate operator
  const Base_complex_optimization_candidate& candidate; ///< its figures (from its trial execution)
  const Mesh& before;                                 ///< the current mesh
  const Mesh& after;                                  ///< after the operator and its local smoothing
  /// `nullptr` if `after` is within the fidelity bounds (or they are off), otherwise the name
  /// of the bound it breaks (`folded_quads`, `size_growth`, `hausdorff_distance`)
  const char* failed_bound;
  /// Whether `after` is within the fidelity bounds (always with `respect_fidelity_bounds(false)`).
  bool within_bounds() const { return failed_bound == nullptr; }
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The default model of `BaseComplexOptimizationFilter`: a candidate is applied if the mesh
/// after it is within the fidelity bounds. A user's filter may wrap it (call it and add its
/// own test) or replace it.
struct Fidelity_bounds_filter
{
  /// Whether the candidate `c` may be applied.
  template <class Mesh>
  bool operator()(const Base_complex_optimization_check<Mesh>& c) const { return c.within_bounds(); }
};

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
