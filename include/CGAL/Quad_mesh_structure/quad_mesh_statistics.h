// The figures of a quad mesh that the package reports before and after optimization.
#ifndef CGAL_QUAD_MESH_STRUCTURE_QUAD_MESH_STATISTICS_H
#define CGAL_QUAD_MESH_STRUCTURE_QUAD_MESH_STATISTICS_H

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/boost/graph/helpers.h>
#include <boost/property_map/property_map.hpp>

#include <cstddef>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureStatisticsRef
/// Counts, valences and base-complex figures of a quad mesh.
struct Quad_mesh_statistics
{
  /// \var vertices
  /// number of vertices
  /// \var edges
  /// number of edges
  /// \var faces
  /// number of faces
  /// \var boundary_edges
  /// number of edges on the boundary (0 for a closed mesh)
  std::size_t vertices = 0, edges = 0, faces = 0, boundary_edges = 0;
  /// V - E + F (2 for a sphere, 2 - 2g for a closed surface of genus g)
  long euler_characteristic = 0;
  /// `true` if every face is a quadrilateral; the base-complex figures are computed only then
  bool all_quads = false;
  /// number of singular vertices (see `is_singular_vertex()`)
  std::size_t singular_vertices = 0;
  /// interior and boundary valence histograms
  Valence_histogram valences;
  /// The base complex without feature edges: the paper's figure (headline).
  Base_complex_statistics base_complex;
  /// The base complex with feature edges as extra borders; equal to `base_complex` when no
  /// feature map is given.
  Base_complex_statistics base_complex_with_features;
};

/// \ingroup PkgQuadMeshStructureStatisticsRef
/// Computes `Quad_mesh_statistics` of `g`.
///
/// \tparam FaceGraph a model of `FaceListGraph` with internal edge and face indices
/// \tparam NamedParameters a sequence of named parameters
/// \param g the mesh; if it is not all quads only the counts and valences are filled in
/// \param np optional named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges, counted as extra patch borders in `base_complex_with_features`}
///     \cgalParamType{a class model of `ReadablePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class FaceGraph, class NamedParameters = parameters::Default>
Quad_mesh_statistics compute_quad_mesh_statistics(const FaceGraph& g,
                                                  const NamedParameters& np = parameters::default_values())
{
  Quad_mesh_statistics s;
  s.vertices = vertices(g).size();
  s.edges = edges(g).size();
  s.faces = faces(g).size();
  s.all_quads = true;
  for(auto f : faces(g))
    s.all_quads = s.all_quads && degree(f, g) == 4;
  for(auto e : edges(g))
    s.boundary_edges += is_border(e, g) ? 1 : 0;
  s.euler_characteristic = long(s.vertices) - long(s.edges) + long(s.faces);
  s.valences = valence_histogram(g);
  for(auto v : vertices(g))
    s.singular_vertices += is_singular_vertex(v, g) ? 1 : 0;
  if(!s.all_quads)
    return s; // the base complex is defined for all-quad meshes only

  // Arrays over the internal indices, so any FaceGraph with internal indices works.
  std::vector<char> sep(num_edges(g), 0);
  std::vector<std::size_t> patch(num_faces(g), 0);
  auto sep_map = boost::make_iterator_property_map(sep.begin(), get(CGAL::edge_index, g));
  auto patch_map = boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, g));
  s.base_complex = compute_base_complex(g, sep_map, patch_map);
  s.base_complex_with_features = compute_base_complex(g, sep_map, patch_map, np);
  return s;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
