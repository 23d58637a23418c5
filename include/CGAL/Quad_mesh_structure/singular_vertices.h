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

/// The valence a vertex has in a regular quad grid: 4 inside, 3 on the boundary.
template <class FaceGraph>
unsigned int regular_valence(typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                             const FaceGraph& g)
{
  return is_border(v, g) ? 3u : 4u;
}

/// `true` if `v` is singular: interior valence != 4 or boundary valence != 3.
template <class FaceGraph>
bool is_singular_vertex(typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                        const FaceGraph& g)
{
  return degree(v, g) != regular_valence(v, g);
}

/// Writes `true` into `is_singular` for every singular vertex, `false` otherwise;
/// returns the number of singular vertices.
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

/// Valence histograms: interior valence -> count, boundary valence -> count.
struct Valence_histogram
{
  std::map<unsigned int, std::size_t> interior;
  std::map<unsigned int, std::size_t> boundary;
};

template <class FaceGraph>
Valence_histogram valence_histogram(const FaceGraph& g)
{
  Valence_histogram h;
  for(auto v : vertices(g))
    ++(is_border(v, g) ? h.boundary : h.interior)[static_cast<unsigned int>(degree(v, g))];
  return h;
}

/// The multiset of singular valences, keyed by (is_boundary, valence): the invariant every
/// GP-operator keeps.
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
