// Geometric quality of a quad mesh: scaled Jacobian of its quads, and the Hausdorff distance
// between two quad meshes (used to report what optimization and smoothing did to the shape).
#ifndef CGAL_QUAD_MESH_STRUCTURE_QUAD_MESH_QUALITY_H
#define CGAL_QUAD_MESH_STRUCTURE_QUAD_MESH_QUALITY_H

#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Random.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/Kernel_traits.h>
#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// Scaled Jacobian of a polygon face: the minimum over its corners of
/// ((e1 x e2) . n) / (|e1| |e2|), with e1, e2 the edges leaving the corner and n the face's
/// Newell normal. 1 for a rectangle, 0 for a degenerate corner, negative for a fold.
template <class FaceGraph, class VertexPointMap>
double scaled_jacobian(typename boost::graph_traits<FaceGraph>::face_descriptor f, const FaceGraph& g,
                       VertexPointMap vpm)
{
  typedef typename boost::property_traits<VertexPointMap>::value_type Point;
  typedef typename CGAL::Kernel_traits<Point>::Kernel::Vector_3 Vector;
  boost::container::small_vector<Point, 8> p; // no allocation for a quad: smoothing calls this per move
  for(auto v : vertices_around_face(halfedge(f, g), g))
    p.push_back(get(vpm, v));
  const std::size_t n = p.size();
  double nx = 0, ny = 0, nz = 0; // Newell normal
  for(std::size_t i = 0; i < n; ++i) {
    const Point& a = p[i];
    const Point& b = p[(i + 1) % n];
    nx += (CGAL::to_double(a.y()) - CGAL::to_double(b.y())) * (CGAL::to_double(a.z()) + CGAL::to_double(b.z()));
    ny += (CGAL::to_double(a.z()) - CGAL::to_double(b.z())) * (CGAL::to_double(a.x()) + CGAL::to_double(b.x()));
    nz += (CGAL::to_double(a.x()) - CGAL::to_double(b.x())) * (CGAL::to_double(a.y()) + CGAL::to_double(b.y()));
  }
  const double nl = std::sqrt(nx * nx + ny * ny + nz * nz);
  if(!(nl > 0))
    return 0.;
  double worst = 1.;
  for(std::size_t i = 0; i < n; ++i) {
    const Vector e1 = p[(i + 1) % n] - p[i], e2 = p[(i + n - 1) % n] - p[i];
    const Vector c = CGAL::cross_product(e1, e2);
    const double l = std::sqrt(CGAL::to_double(e1.squared_length()) * CGAL::to_double(e2.squared_length()));
    const double j = l > 0 ? (CGAL::to_double(c.x()) * nx + CGAL::to_double(c.y()) * ny + CGAL::to_double(c.z()) * nz) / (nl * l) : 0.;
    worst = (std::min)(worst, j);
  }
  return worst;
}

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// Minimum and mean scaled Jacobian over the faces of a mesh.
struct Scaled_jacobian_statistics
{
  /// smallest scaled Jacobian of a face
  double minimum = 0, mean = 0;
  std::size_t inverted = 0; ///< faces with a negative scaled Jacobian
  /// \var mean
  /// mean scaled Jacobian of the faces
};

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// The scaled Jacobians (`scaled_jacobian()`) of all faces of `g`, with the points of its
/// internal vertex point map; all zero for a mesh without faces.
template <class FaceGraph>
Scaled_jacobian_statistics scaled_jacobian_statistics(const FaceGraph& g)
{
  Scaled_jacobian_statistics s;
  const auto vpm = get(CGAL::vertex_point, g);
  s.minimum = (std::numeric_limits<double>::max)();
  std::size_t n = 0;
  for(auto f : faces(g)) {
    const double j = scaled_jacobian(f, g, vpm);
    s.minimum = (std::min)(s.minimum, j);
    s.mean += j;
    s.inverted += j < 0 ? 1 : 0;
    ++n;
  }
  if(n == 0) return Scaled_jacobian_statistics{};
  s.mean /= double(n);
  return s;
}

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// Length of the bounding-box diagonal of a mesh.
template <class FaceGraph>
double bounding_box_diagonal(const FaceGraph& g)
{
  const CGAL::Bbox_3 b = CGAL::Polygon_mesh_processing::bbox(g);
  const double dx = b.xmax() - b.xmin(), dy = b.ymax() - b.ymin(), dz = b.zmax() - b.zmin();
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// Symmetric Hausdorff distance between two polygon meshes, divided by the bounding-box
/// diagonal of `a`: both are triangulated (copies) and compared with CGAL's
/// `approximate_symmetric_Hausdorff_distance()` with a fixed seed, so the result is
/// deterministic. (CGAL 5.5 draws the points inside a sampled triangle and on the edges
/// from its global `CGAL::get_default_random()` whatever the seed given, which made the
/// result for one pair of meshes vary from call to call; that generator is seeded for the
/// call and restored after it.)
template <class FaceGraph>
double relative_Hausdorff_distance(const FaceGraph& a, const FaceGraph& b)
{
  typedef typename boost::property_traits<typename boost::property_map<FaceGraph, CGAL::vertex_point_t>::type>::value_type Point;
  CGAL::Surface_mesh<Point> ta, tb;
  CGAL::copy_face_graph(a, ta);
  CGAL::copy_face_graph(b, tb);
  CGAL::Polygon_mesh_processing::triangulate_faces(ta);
  CGAL::Polygon_mesh_processing::triangulate_faces(tb);
  const double diag = bounding_box_diagonal(ta);
  if(!(diag > 0))
    return 0.;
  const auto np = CGAL::parameters::random_seed(1).number_of_points_per_area_unit(4000. / (diag * diag));
  struct Seeded_default_random
  {
    CGAL::Random saved = CGAL::get_default_random();
    Seeded_default_random() { CGAL::get_default_random() = CGAL::Random(1); }
    ~Seeded_default_random() { CGAL::get_default_random() = saved; }
  } seeded;
  const double d = CGAL::Polygon_mesh_processing::approximate_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
    ta, tb, np, np);
  return d / diag;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
