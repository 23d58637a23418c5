// Feature-aware tangential smoothing of a quad mesh, with the vertices projected back onto a
// reference surface (the input before optimization) so the shape does not shrink. Two
// variants: the paper's explicit relaxation, and one implicit step solved as a sparse system
// with Eigen (through CGAL's Eigen solver traits).
#ifndef CGAL_QUAD_MESH_STRUCTURE_TANGENTIAL_SMOOTHING_H
#define CGAL_QUAD_MESH_STRUCTURE_TANGENTIAL_SMOOTHING_H

#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Eigen_matrix.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/copy_face_graph.h>
#include <CGAL/property_map.h>

#include <Eigen/SparseLU>

#include <memory>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// The surface and feature lines that smoothing projects onto: a triangulated copy of the
/// reference mesh in an AABB tree, and its feature edges (and boundary edges) as segments
/// in a second AABB tree. Build it once from the input and reuse it across smoothing calls.
template <class Point>
class Smoothing_reference
{
  typedef typename CGAL::Kernel_traits<Point>::Kernel K;
  typedef typename K::Segment_3 Segment;
  typedef CGAL::Surface_mesh<Point> Triangle_mesh;
  typedef CGAL::AABB_face_graph_triangle_primitive<Triangle_mesh> Face_primitive;
  typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Face_primitive> > Face_tree;
  typedef typename std::vector<Segment>::const_iterator Segment_iterator;
  typedef CGAL::AABB_segment_primitive<K, Segment_iterator> Segment_primitive;
  typedef CGAL::AABB_tree<CGAL::AABB_traits<K, Segment_primitive> > Segment_tree;

public:
  /// `edge_is_feature` marks the feature edges of `reference`; boundary edges always count.
  template <class FaceGraph, class EdgeIsFeatureMap>
  Smoothing_reference(const FaceGraph& reference, EdgeIsFeatureMap edge_is_feature)
    : triangles_(std::make_unique<Triangle_mesh>())
  {
    CGAL::copy_face_graph(reference, *triangles_);
    CGAL::Polygon_mesh_processing::triangulate_faces(*triangles_);
    face_tree_ = std::make_unique<Face_tree>(faces(*triangles_).first, faces(*triangles_).second, *triangles_);
    face_tree_->accelerate_distance_queries();
    const auto vpm = get(CGAL::vertex_point, reference);
    for(auto e : edges(reference))
      if(get(edge_is_feature, e) || is_border(e, reference))
        segments_.emplace_back(get(vpm, source(halfedge(e, reference), reference)),
                               get(vpm, target(halfedge(e, reference), reference)));
    if(!segments_.empty()) {
      segment_tree_ = std::make_unique<Segment_tree>(segments_.begin(), segments_.end());
      segment_tree_->accelerate_distance_queries();
    }
  }

  /// The closest point to `p` on the (triangulated) reference surface.
  Point project_to_surface(const Point& p) const { return face_tree_->closest_point(p); }
  /// The same, searched within the distance from `p` to `hint` first (a point near `p`, such
  /// as the position a vertex is moved from): cheaper than the tree's own hint when `hint`
  /// is close. The result is exact either way: if nothing is closer than `hint`, the search
  /// is done again without it.
  Point project_to_surface(const Point& p, const Point& hint) const
  {
    const Point q = face_tree_->closest_point(p, hint);
    return q == hint ? face_tree_->closest_point(p) : q;
  }
  /// The closest point to `p` on the feature and boundary edges of the reference, or on the
  /// reference surface if it has none.
  Point project_to_features(const Point& p) const
  {
    return segment_tree_ ? segment_tree_->closest_point(p) : project_to_surface(p);
  }
  /// The same with a hint, as for `project_to_surface()`.
  Point project_to_features(const Point& p, const Point& hint) const
  {
    if(!segment_tree_) return project_to_surface(p, hint);
    const Point q = segment_tree_->closest_point(p, hint);
    return q == hint ? segment_tree_->closest_point(p) : q;
  }

private:
  std::unique_ptr<Triangle_mesh> triangles_;
  std::unique_ptr<Face_tree> face_tree_;
  std::vector<Segment> segments_;
  std::unique_ptr<Segment_tree> segment_tree_;
};

namespace internal {

// How a vertex may move: freely on the surface, along its feature line, or not at all
// (constrained, feature corner, boundary corner).
enum class Smoothing_role { surface, feature_line, fixed };

// (Only for the vertices flagged in `only`, by vertex index, if given: the optimizer smooths
// the surroundings of each round's operators.)
template <class FaceGraph, class EdgeIsFeatureMap, class VertexIsConstrainedMap>
std::vector<Smoothing_role> smoothing_roles(const FaceGraph& g, EdgeIsFeatureMap efm,
                                            VertexIsConstrainedMap vcm,
                                            const std::vector<char>* only = nullptr)
{
  std::vector<Smoothing_role> roles(num_vertices(g), Smoothing_role::surface);
  for(auto v : vertices(g)) {
    const std::size_t vi = get(CGAL::vertex_index, g, v);
    if(only && (vi >= only->size() || !(*only)[vi]))
      continue;
    std::size_t lines = 0;
    for(auto h : halfedges_around_target(v, g))
      lines += (get(efm, edge(h, g)) || is_border(edge(h, g), g)) ? 1 : 0;
    Smoothing_role r = lines == 0 ? Smoothing_role::surface
                     : lines == 2 ? Smoothing_role::feature_line : Smoothing_role::fixed;
    if(get(vcm, v)) r = Smoothing_role::fixed;
    roles[vi] = r;
  }
  return roles;
}

// The neighbours a vertex is averaged with: all of them on the surface, the two along the
// line on a feature line.
template <class FaceGraph, class EdgeIsFeatureMap, class Out>
void smoothing_neighbours(typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                          Smoothing_role r, const FaceGraph& g, EdgeIsFeatureMap efm, Out& out)
{
  out.clear();
  for(auto h : halfedges_around_target(v, g))
    if(r == Smoothing_role::surface || get(efm, edge(h, g)) || is_border(edge(h, g), g))
      out.push_back(source(h, g));
}

// The named parameters both smoothing variants read.
template <class FaceGraph, class NamedParameters>
auto smoothing_feature_map(const NamedParameters& np)
{
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, Quad_mesh_structure::internal_np::edge_is_feature),
    CGAL::Constant_property_map<typename boost::graph_traits<FaceGraph>::edge_descriptor, bool>(false));
}
template <class FaceGraph, class NamedParameters>
auto smoothing_constrained_map(const NamedParameters& np)
{
  return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_is_constrained),
    CGAL::Constant_property_map<typename boost::graph_traits<FaceGraph>::vertex_descriptor, bool>(false));
}

template <class FaceGraph>
double worst_incident_jacobian(typename boost::graph_traits<FaceGraph>::vertex_descriptor v, const FaceGraph& g)
{
  double w = 1.;
  for(auto f : faces_around_target(halfedge(v, g), g))
    if(f != boost::graph_traits<FaceGraph>::null_face())
      w = (std::min)(w, scaled_jacobian(f, g, get(CGAL::vertex_point, g)));
  return w;
}

// smooth_tangentially() on the vertices flagged in `only` (by vertex index; all if null).
template <class PolygonMesh, class Point, class NamedParameters>
void smooth_tangentially_some(PolygonMesh& pm, const Smoothing_reference<Point>& reference,
                              const NamedParameters& np, const std::vector<char>* only)
{
  typedef boost::graph_traits<PolygonMesh> GT;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename CGAL::Kernel_traits<Point>::Kernel::Vector_3 Vector;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const unsigned int iterations = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 5u);
  auto efm = internal::smoothing_feature_map<PolygonMesh>(np);
  auto vpm = get(CGAL::vertex_point, pm);
  const auto roles = internal::smoothing_roles(pm, efm, internal::smoothing_constrained_map<PolygonMesh>(np), only);
  std::vector<vertex_descriptor> nbrs;
  for(unsigned int it = 0; it < iterations; ++it) {
    for(vertex_descriptor v : vertices(pm)) {
      const std::size_t vi = get(CGAL::vertex_index, pm, v);
      if(only && (vi >= only->size() || !(*only)[vi]))
        continue;
      const internal::Smoothing_role r = roles[vi];
      if(r == internal::Smoothing_role::fixed)
        continue;
      internal::smoothing_neighbours(v, r, pm, efm, nbrs);
      if(nbrs.empty())
        continue;
      const Point p = get(vpm, v);
      Vector d(0, 0, 0);
      for(vertex_descriptor w : nbrs)
        d = d + (get(vpm, w) - p);
      d = d / double(nbrs.size()) * 0.5;
      Point q;
      if(r == internal::Smoothing_role::surface) {
        const Vector n = CGAL::Polygon_mesh_processing::compute_vertex_normal(v, pm);
        q = reference.project_to_surface(p + (d - (d * n) * n), p);
      } else {
        q = reference.project_to_features(p + d, p);
      }
      // Undone if after < min(before, 0.05): `before` matters only when after < 0.05 (most
      // moves keep every incident quad above that: one evaluation instead of two).
      put(vpm, v, q);
      const double after = internal::worst_incident_jacobian(v, pm);
      if(after < 0.05) {
        put(vpm, v, p);
        const double before = internal::worst_incident_jacobian(v, pm);
        if(!(after < before))
          put(vpm, v, q);
      }
    }
  }
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// Explicit tangential relaxation (the paper's smoothing, after [ZBX05] as in [DSSC08]):
/// each free vertex moves half-way towards the mean of its neighbours, restricted to its
/// tangent plane and projected onto the reference surface; vertices on a feature line (or the
/// boundary) average their two line neighbours and are projected onto the reference feature
/// lines; feature corners, boundary corners and constrained vertices stay. Vertices are
/// visited in index order (deterministic). A move that would push an incident quad's scaled
/// Jacobian below `min(before, 0.05)` is not made, so smoothing never folds a quad.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{number_of_iterations}
///     \cgalParamDescription{relaxation sweeps}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`5`}
///   \cgalParamNEnd
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges of `pm`: their vertices slide along them}
///     \cgalParamType{a class model of `ReadablePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
///   \cgalParamNBegin{vertex_is_constrained_map}
///     \cgalParamDescription{vertices that must not move}
///     \cgalParamType{a class model of `ReadablePropertyMap` with `vertex_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no constrained vertex}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class PolygonMesh, class Point, class NamedParameters = parameters::Default>
void smooth_tangentially(PolygonMesh& pm, const Smoothing_reference<Point>& reference,
                         const NamedParameters& np = parameters::default_values())
{
  internal::smooth_tangentially_some(pm, reference, np, nullptr);
}

/// \ingroup PkgQuadMeshStructureSmoothingRef
/// The global variant: one implicit smoothing step for all free vertices at once, solving
/// (L + I) x = x0 with the uniform graph Laplacian L (feature-line vertices coupled to their
/// line neighbours only, fixed vertices as boundary conditions) with Eigen's sparse LU
/// through `CGAL::Eigen_solver_traits`, then projecting every moved vertex back onto the
/// reference surface or feature lines. Same named parameters as `smooth_tangentially()`
/// (`number_of_iterations` is the number of implicit steps, default 1). Returns `false`
/// (mesh unchanged) if the solver fails.
template <class PolygonMesh, class Point, class NamedParameters = parameters::Default>
bool smooth_globally(PolygonMesh& pm, const Smoothing_reference<Point>& reference,
                     const NamedParameters& np = parameters::default_values())
{
  typedef boost::graph_traits<PolygonMesh> GT;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef CGAL::Eigen_solver_traits<Eigen::SparseLU<CGAL::Eigen_sparse_matrix<double>::EigenType> > Solver;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const unsigned int steps = choose_parameter(get_parameter(np, CGAL::internal_np::number_of_iterations), 1u);
  auto efm = internal::smoothing_feature_map<PolygonMesh>(np);
  auto vpm = get(CGAL::vertex_point, pm);
  const auto roles = internal::smoothing_roles(pm, efm, internal::smoothing_constrained_map<PolygonMesh>(np));
  std::vector<long> unknown(num_vertices(pm), -1);
  std::vector<vertex_descriptor> free_vertices;
  for(vertex_descriptor v : vertices(pm))
    if(roles[get(CGAL::vertex_index, pm, v)] != internal::Smoothing_role::fixed) {
      unknown[get(CGAL::vertex_index, pm, v)] = long(free_vertices.size());
      free_vertices.push_back(v);
    }
  const std::size_t n = free_vertices.size();
  if(n == 0)
    return true;
  std::vector<vertex_descriptor> nbrs;
  for(unsigned int s = 0; s < steps; ++s) {
    typename Solver::Matrix A(n, n);
    typename Solver::Vector b[3] = {typename Solver::Vector(n), typename Solver::Vector(n), typename Solver::Vector(n)};
    for(std::size_t i = 0; i < n; ++i) {
      const vertex_descriptor v = free_vertices[i];
      internal::smoothing_neighbours(v, roles[get(CGAL::vertex_index, pm, v)], pm, efm, nbrs);
      const Point p = get(vpm, v);
      double rhs[3] = {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
      A.set_coef(i, i, 1. + double(nbrs.size()), true);
      for(vertex_descriptor w : nbrs) {
        const long j = unknown[get(CGAL::vertex_index, pm, w)];
        if(j >= 0)
          A.set_coef(i, std::size_t(j), -1., true);
        else {
          const Point q = get(vpm, w);
          rhs[0] += CGAL::to_double(q.x()); rhs[1] += CGAL::to_double(q.y()); rhs[2] += CGAL::to_double(q.z());
        }
      }
      for(int c = 0; c < 3; ++c) b[c].set(i, rhs[c]);
    }
    Solver solver;
    typename Solver::Vector x[3] = {typename Solver::Vector(n), typename Solver::Vector(n), typename Solver::Vector(n)};
    double determinant = 0;
    if(!solver.factor(A, determinant))
      return false;
    for(int c = 0; c < 3; ++c)
      if(!solver.linear_solver(b[c], x[c]))
        return false;
    for(std::size_t i = 0; i < n; ++i) {
      const vertex_descriptor v = free_vertices[i];
      const Point q(x[0](i), x[1](i), x[2](i));
      put(vpm, v, roles[get(CGAL::vertex_index, pm, v)] == internal::Smoothing_role::surface
                    ? reference.project_to_surface(q) : reference.project_to_features(q));
    }
  }
  return true;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
