// Singular vertices of a quad mesh: interior valence != 4, boundary valence != 3.
#ifndef CGAL_QUAD_MESH_STRUCTURE_SINGULAR_VERTICES_H
#define CGAL_QUAD_MESH_STRUCTURE_SINGULAR_VERTICES_H

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/properties.h>
#include <boost/graph/graph_traits.hpp>

#include <cstddef>
#include <map>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureSingularRef
/// The valence a vertex has in a regular quad grid: 4 inside, 3 on the boundary.
///
/// \tparam FaceGraph a model of `FaceGraph`
/// \param v a vertex of `g`
/// \param g the quad mesh
template <class FaceGraph>
unsigned int regular_valence(typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                             const FaceGraph& g)
{
  return is_border(v, g) ? 3u : 4u;
}

/// \ingroup PkgQuadMeshStructureSingularRef
/// `true` if `v` is singular: interior valence != 4 or boundary valence != 3.
///
/// \tparam FaceGraph a model of `FaceGraph`
/// \param v a vertex of `g`
/// \param g the quad mesh
template <class FaceGraph>
bool is_singular_vertex(typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                        const FaceGraph& g)
{
  return degree(v, g) != regular_valence(v, g);
}

/// \ingroup PkgQuadMeshStructureSingularRef
/// Writes `true` into `is_singular` for every singular vertex, `false` otherwise;
/// returns the number of singular vertices.
///
/// \tparam FaceGraph a model of `FaceListGraph`
/// \tparam VertexIsSingularMap a model of `WritablePropertyMap` with `vertex_descriptor` as
///   key type and `bool` as value type
/// \param g the quad mesh
/// \param is_singular the property map that receives the result
template <class FaceGraph, class VertexIsSingularMap>
std::size_t mark_singular_vertices(const FaceGraph& g, VertexIsSingularMap is_singular)
{
  std::size_t n = 0;
  for(auto v : vertices(g)) {
    const bool s = is_singular_vertex(v, g);
    put(is_singular, v, s);
    n += s ? 1 : 0;
  }
  return n;
}

/// \ingroup PkgQuadMeshStructureSingularRef
/// Valence histograms: interior valence -> count, boundary valence -> count.
struct Valence_histogram
{
  /// number of interior vertices of each valence
  std::map<unsigned int, std::size_t> interior;
  /// number of boundary vertices of each valence
  std::map<unsigned int, std::size_t> boundary;
};

/// \ingroup PkgQuadMeshStructureSingularRef
/// The valence histograms of `g`, interior and boundary vertices apart.
///
/// \tparam FaceGraph a model of `FaceListGraph`
/// \param g the quad mesh
template <class FaceGraph>
Valence_histogram valence_histogram(const FaceGraph& g)
{
  Valence_histogram h;
  for(auto v : vertices(g))
    ++(is_border(v, g) ? h.boundary : h.interior)[static_cast<unsigned int>(degree(v, g))];
  return h;
}

/// \ingroup PkgQuadMeshStructureSingularRef
/// The multiset of singular valences, keyed by (is_boundary, valence): the invariant every
/// GP-operator keeps.
///
/// \tparam FaceGraph a model of `FaceListGraph`
/// \param g the quad mesh
template <class FaceGraph>
std::map<std::pair<bool, unsigned int>, std::size_t> singular_valences(const FaceGraph& g)
{
  std::map<std::pair<bool, unsigned int>, std::size_t> m;
  for(auto v : vertices(g))
    if(is_singular_vertex(v, g))
      ++m[std::make_pair(bool(is_border(v, g)), static_cast<unsigned int>(degree(v, g)))];
  return m;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
