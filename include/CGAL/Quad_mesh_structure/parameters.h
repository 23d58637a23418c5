// Named parameters of the Quad_mesh_structure package.
//
// CGAL 5.5 has no hook to add members to Named_function_parameters, so our own
// parameters are free functions in CGAL::Quad_mesh_structure::parameters. Each
// takes an optional base pack, so they combine with CGAL's in both orders:
//   QMS::parameters::edge_is_feature_map(efm).vertex_point_map(vpm)
//   QMS::parameters::edge_is_feature_map(efm, CGAL::parameters::random_seed(3))
// CGAL functions ignore tags they do not know, so forwarding a pack is safe.
#ifndef CGAL_QUAD_MESH_STRUCTURE_PARAMETERS_H
#define CGAL_QUAD_MESH_STRUCTURE_PARAMETERS_H

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <functional>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal_np {
enum edge_is_feature_t { edge_is_feature };
enum allow_singularity_merges_t { allow_singularity_merges };
enum maximum_number_of_operations_t { maximum_number_of_operations };
enum number_of_smoothing_iterations_t { number_of_smoothing_iterations };
enum edge_is_frozen_t { edge_is_frozen };
enum face_loss_weight_t { face_loss_weight };
enum minimum_number_of_faces_t { minimum_number_of_faces };
enum number_of_threads_t { number_of_threads };
enum coarsen_uniform_refinements_t { coarsen_uniform_refinements };
enum respect_fidelity_bounds_t { respect_fidelity_bounds };
enum maximum_size_growth_t { maximum_size_growth };
enum maximum_hausdorff_distance_t { maximum_hausdorff_distance };
enum minimum_face_ratio_t { minimum_face_ratio };
enum number_of_starts_t { number_of_starts };
enum time_limit_t { time_limit };
enum candidate_score_t { candidate_score };
enum acceptance_filter_t { acceptance_filter };
enum stop_policy_t { stop_policy };
enum collapse_quad_loops_t { collapse_quad_loops };
enum reference_mesh_t { reference_mesh };
enum reference_edge_is_feature_t { reference_edge_is_feature };
} // namespace internal_np

/// \ingroup PkgQuadMeshStructureNamedParameters
/// The named parameters of the package. They are free functions (CGAL 5.5 offers no way to
/// add members to `CGAL::Named_function_parameters`); each takes an optional pack as its
/// last argument, so they chain with CGAL's own named parameters in both orders:
/// \code
/// namespace QMS = CGAL::Quad_mesh_structure;
/// QMS::parameters::edge_is_feature_map(efm).vertex_point_map(vpm);
/// QMS::parameters::edge_is_feature_map(efm, CGAL::parameters::vertex_point_map(vpm));
/// \endcode
namespace parameters {

/// \ingroup PkgQuadMeshStructureNamedParameters
/// The type of the empty pack of named parameters, the default of every `np` argument.
using Default = CGAL::parameters::Default_named_parameters;

/// \ingroup PkgQuadMeshStructureNamedParameters
/// The empty pack of named parameters: every parameter takes its default value.
inline Default default_values() { return Default(); }

#define CGAL_QMS_NAMED_PARAMETER(TAG, NAME)                                          \
  template <typename T, typename Base = Default>                                     \
  CGAL::Named_function_parameters<T, internal_np::TAG, Base> NAME(const T& t,        \
                                                                  const Base& b = Base()) \
  {                                                                                  \
    return CGAL::Named_function_parameters<T, internal_np::TAG, Base>(t, b);        \
  }

/// \ingroup PkgQuadMeshStructureNamedParameters
/// A property map with key type `edge_descriptor` and value type `bool`: `true` for feature
/// edges (for instance from `CGAL::Polygon_mesh_processing::detect_sharp_edges()`). The base
/// complex uses them as additional patch borders. Default: no feature edge.
CGAL_QMS_NAMED_PARAMETER(edge_is_feature_t, edge_is_feature_map)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `bool`: whether a GP-operator may collapse the edges between two singular vertices and
/// so merge them (the paper's right-most FERTILITY result). Default: `false`.
CGAL_QMS_NAMED_PARAMETER(allow_singularity_merges_t, allow_singularity_merges)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `std::size_t`: upper bound on the number of GP-operators the optimizer applies.
/// Default: unlimited.
CGAL_QMS_NAMED_PARAMETER(maximum_number_of_operations_t, maximum_number_of_operations)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `unsigned int`: tangential smoothing iterations after each helix removal (Section 3,
/// step 3 of the paper). Default: `2`.
CGAL_QMS_NAMED_PARAMETER(number_of_smoothing_iterations_t, number_of_smoothing_iterations)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// CGAL's own `CGAL::parameters::repair_polygon_soup` (`bool`), so that either spelling
/// reaches `read_quad_mesh()`: whether it may orient an inconsistently oriented polygon soup and
/// drop isolated points instead of reporting them. Default here: `false` (a defect is
/// reported, not repaired silently; CGAL's readers default to `true`).
using CGAL::parameters::repair_polygon_soup;
/// \ingroup PkgQuadMeshStructureNamedParameters
/// A property map with key type `edge_descriptor` and value type `bool`: `true` for edges
/// that no atomic operation of a GP-operator may shift or collapse. Default: no frozen edge.
CGAL_QMS_NAMED_PARAMETER(edge_is_frozen_t, edge_is_frozen_map)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// `double`: how many base-complex patches one removed quad costs when the optimizer ranks
/// GP-operators: an operator is applied only if it removes more patches than this times the
/// quads it removes. Default: `0.0`.
CGAL_QMS_NAMED_PARAMETER(face_loss_weight_t, face_loss_weight)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// `std::size_t`: the optimizer never applies a GP-operator that would leave fewer faces.
/// Default: `0`.
CGAL_QMS_NAMED_PARAMETER(minimum_number_of_faces_t, minimum_number_of_faces)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// `unsigned int`: threads the optimizer uses for its GP-operator searches and trial
/// executions; the result does not depend on it. Default: `1`.
CGAL_QMS_NAMED_PARAMETER(number_of_threads_t, number_of_threads)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// `bool`: the optimizer works on the coarsest mesh a uniform refinement (quads split into
/// four, as by Catmull-Clark subdivision) refines, and refines the result back. Default: `true`.
CGAL_QMS_NAMED_PARAMETER(coarsen_uniform_refinements_t, coarsen_uniform_refinements)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// `bool`: whether the optimizer keeps every output within its fidelity bounds (no new
/// folded quads, `maximum_size_growth`, `maximum_hausdorff_distance`, `minimum_face_ratio`).
/// `false` turns all four off; the search is the same. Default: `true`.
CGAL_QMS_NAMED_PARAMETER(respect_fidelity_bounds_t, respect_fidelity_bounds)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `double`: no output quad is larger than this times the input's local quad area there (the
/// largest of the area of the input quad with the nearest centroid, the mean area of the 8
/// nearest and the input's median quad area). Default: `4`.
CGAL_QMS_NAMED_PARAMETER(maximum_size_growth_t, maximum_size_growth)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `double`: the largest two-sided Hausdorff distance between input and output surfaces, as
/// a fraction of the input's bounding-box diagonal. Default: `0.01`.
CGAL_QMS_NAMED_PARAMETER(maximum_hausdorff_distance_t, maximum_hausdorff_distance)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `double`: the output keeps at least this fraction of the input's quads
/// (`minimum_number_of_faces` replaces it when given). Default: `0.7`.
CGAL_QMS_NAMED_PARAMETER(minimum_face_ratio_t, minimum_face_ratio)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `unsigned int`: independent greedy runs (each with its own seed, derived from
/// `random_seed`); the best result within the bounds is returned. The result does not depend
/// on the number of threads. Default: `1`.
CGAL_QMS_NAMED_PARAMETER(number_of_starts_t, number_of_starts)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// `double`: a soft limit, in seconds since the call, on the optimizer's search: the first
/// operator boundary after it ends the run with the best state so far, finished as usual
/// (refined back, smoothed, checked whole), and `Base_complex_optimization_report::stopped_by`
/// says `time_limit`. The finishing steps run after it. Default: no limit.
CGAL_QMS_NAMED_PARAMETER(time_limit_t, time_limit)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// A model of `BaseComplexOptimizationScore`: how `optimize_base_complex()` ranks candidate
/// operators and which ones are worth applying. Default: `Patch_gain_score` with the
/// `face_loss_weight` given.
CGAL_QMS_NAMED_PARAMETER(candidate_score_t, candidate_score)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// A model of `BaseComplexOptimizationFilter`: whether an improving candidate, executed and
/// smoothed on a copy, may be applied. Default: `Fidelity_bounds_filter`.
CGAL_QMS_NAMED_PARAMETER(acceptance_filter_t, acceptance_filter)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// A model of `BaseComplexOptimizationStop`: asked at every operator boundary whether to end
/// the run there (`stopped_by` is then `stop_policy`). Default: `No_stop_policy`.
CGAL_QMS_NAMED_PARAMETER(stop_policy_t, stop_policy)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// `bool`: after helix removal, the quad-loop reduction of `collapse_quad_loops()` (the
/// paper's FANDISK experiment): poly-chords whose collapse lowers the patch count, merges no
/// singular vertices, moves none onto a feature line, collapses no feature edge and keeps the
/// bounds against the input. Default: `false`.
CGAL_QMS_NAMED_PARAMETER(collapse_quad_loops_t, collapse_quad_loops)
/// \ingroup PkgQuadMeshStructureNamedParameters
/// The edge flags of `reference_mesh`: a property map with key type `edge_descriptor` of the
/// reference and value type `bool`, `true` for its feature edges (the crease lines that
/// feature vertices slide along when smoothed). Default: no feature edge.
CGAL_QMS_NAMED_PARAMETER(reference_edge_is_feature_t, reference_edge_is_feature_map)

/// \ingroup PkgQuadMeshStructureNamedParameters
/// The mesh the fidelity bounds are measured against and smoothing projects onto, usually the
/// original input of an optimization (`collapse_quad_loops()`); it is held by reference and
/// must outlive the call. Default: the mesh itself, as it is when the call begins.
template <typename PolygonMesh, typename Base = Default>
CGAL::Named_function_parameters<std::reference_wrapper<const PolygonMesh>, internal_np::reference_mesh_t, Base>
reference_mesh(const PolygonMesh& m, const Base& b = Base())
{
  return CGAL::Named_function_parameters<std::reference_wrapper<const PolygonMesh>, internal_np::reference_mesh_t, Base>(
    std::cref(m), b);
}

#undef CGAL_QMS_NAMED_PARAMETER

} // namespace parameters
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
