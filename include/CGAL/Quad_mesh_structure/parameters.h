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

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal_np {
enum edge_is_feature_t { edge_is_feature };
enum allow_singularity_merges_t { allow_singularity_merges };
enum maximum_number_of_operations_t { maximum_number_of_operations };
enum number_of_smoothing_iterations_t { number_of_smoothing_iterations };
enum repair_polygon_soup_t { repair_polygon_soup };
enum edge_is_frozen_t { edge_is_frozen };
} // namespace internal_np

namespace parameters {

using Default = CGAL::parameters::Default_named_parameters;

inline Default default_values() { return Default(); }

#define CGAL_QMS_NAMED_PARAMETER(TAG, NAME)                                          \
  template <typename T, typename Base = Default>                                     \
  CGAL::Named_function_parameters<T, internal_np::TAG, Base> NAME(const T& t,        \
                                                                  const Base& b = Base()) \
  {                                                                                  \
    return CGAL::Named_function_parameters<T, internal_np::TAG, Base>(t, b);        \
  }

/// a property map with value type `bool` over edges: `true` for feature edges.
CGAL_QMS_NAMED_PARAMETER(edge_is_feature_t, edge_is_feature_map)
/// `bool`: whether a GP-operator may merge singular vertices (default `false`).
CGAL_QMS_NAMED_PARAMETER(allow_singularity_merges_t, allow_singularity_merges)
/// `std::size_t`: upper bound on the number of GP-operators the optimizer applies.
CGAL_QMS_NAMED_PARAMETER(maximum_number_of_operations_t, maximum_number_of_operations)
/// `unsigned int`: smoothing iterations after each helix removal.
CGAL_QMS_NAMED_PARAMETER(number_of_smoothing_iterations_t, number_of_smoothing_iterations)
/// `bool`: whether the reader may orient the polygon soup and drop isolated points.
CGAL_QMS_NAMED_PARAMETER(repair_polygon_soup_t, repair_polygon_soup)
/// a property map with value type `bool` over edges: `true` for edges no GP-operator may touch.
CGAL_QMS_NAMED_PARAMETER(edge_is_frozen_t, edge_is_frozen_map)

#undef CGAL_QMS_NAMED_PARAMETER

} // namespace parameters
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
