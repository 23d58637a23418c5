// How faithful a quad mesh is to a reference quad mesh (the optimizer's input): folded quads,
// growth of the quads against the reference's local quad size, and the two-sided Hausdorff
// distance. These are the figures the optimizer's bounds are stated in.
#ifndef CGAL_QUAD_MESH_STRUCTURE_QUAD_MESH_FIDELITY_H
#define CGAL_QUAD_MESH_STRUCTURE_QUAD_MESH_FIDELITY_H

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Kernel_traits.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Search_traits_adapter.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The figures the optimizer's bounds are stated in, for one mesh against a reference (see
/// `compute_quad_mesh_fidelity()`).
struct Quad_mesh_fidelity
{
  /// quads with a corner whose cross product (next - corner) x (previous - corner) has a dot
  /// product <= 0 with the sum of the four (scaled Jacobian <= 0; degenerate corners count)
  std::size_t folded_quads = 0;
  /// largest and 99th-percentile quad area over the reference's local quad area there
  double size_growth_max = 0, size_growth_p99 = 0;
  /// two-sided Hausdorff distance between the surfaces (quads split along their 0-2
  /// diagonal), over the reference's bounding-box diagonal
  double hausdorff_relative = 0;
  /// \var size_growth_p99
  /// 99th percentile (linear interpolation) of the same ratio
};

namespace internal {

template <class Point>
using Fidelity_kernel = typename CGAL::Kernel_traits<Point>::Kernel;

// Distances are measured in plain double arithmetic: the filtered kernels' exact fallback
// (a point on a bounding-box plane, common on the flat faces of CAD models) was a third of
// the bound checks' time, and a distance needs no exact predicate.
typedef CGAL::Simple_cartesian<double> Distance_kernel;
typedef Distance_kernel::Point_3 Distance_point;
typedef Distance_kernel::Triangle_3 Distance_triangle;
typedef CGAL::AABB_tree<CGAL::AABB_traits<Distance_kernel,
          CGAL::AABB_triangle_primitive<Distance_kernel, std::vector<Distance_triangle>::const_iterator> > > Distance_tree;

template <class Point>
Distance_point to_distance_point(const Point& p)
{
  return Distance_point(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
}

// The four corners of quad `f`, from the target of halfedge(f): the order in which CGAL
// writes the face (so that corner 0-2 is the diagonal a reader of the file splits along).
template <class FaceGraph>
auto quad_corners(typename boost::graph_traits<FaceGraph>::face_descriptor f, const FaceGraph& g)
{
  typedef typename boost::property_traits<typename boost::property_map<FaceGraph, CGAL::vertex_point_t>::const_type>::value_type Point;
  std::array<Point, 4> p;
  auto h = halfedge(f, g);
  const auto vpm = get(CGAL::vertex_point, g);
  for(int i = 0; i < 4; ++i, h = next(h, g)) p[i] = get(vpm, target(h, g));
  return p;
}

// The fold rule of the bounds (and of ../shared/tools/fidelity.py): a corner whose cross
// product does not point along the sum of the four.
template <class Point>
bool is_folded_quad(const std::array<Point, 4>& p)
{
  typedef typename Fidelity_kernel<Point>::Vector_3 Vector;
  std::array<Vector, 4> c;
  Vector n(0, 0, 0);
  for(int i = 0; i < 4; ++i) {
    c[i] = CGAL::cross_product(p[(i + 1) % 4] - p[i], p[(i + 3) % 4] - p[i]);
    n = n + c[i];
  }
  for(int i = 0; i < 4; ++i)
    if(!(CGAL::to_double(c[i] * n) > 0)) return true;
  return false;
}

template <class Point>
double triangle_area(const Point& a, const Point& b, const Point& c)
{
  return 0.5 * std::sqrt(CGAL::to_double(CGAL::cross_product(b - a, c - a).squared_length()));
}

// The mean of the areas of the quad's two triangulations (along 0-2 and along 1-3).
template <class Point>
double quad_area(const std::array<Point, 4>& p)
{
  return 0.5 * ((triangle_area(p[0], p[1], p[2]) + triangle_area(p[0], p[2], p[3])) +
                (triangle_area(p[0], p[1], p[3]) + triangle_area(p[1], p[2], p[3])));
}

template <class Point>
Point quad_centroid(const std::array<Point, 4>& p)
{
  return Point((CGAL::to_double(p[0].x()) + CGAL::to_double(p[1].x()) + CGAL::to_double(p[2].x()) + CGAL::to_double(p[3].x())) / 4,
               (CGAL::to_double(p[0].y()) + CGAL::to_double(p[1].y()) + CGAL::to_double(p[2].y()) + CGAL::to_double(p[3].y())) / 4,
               (CGAL::to_double(p[0].z()) + CGAL::to_double(p[1].z()) + CGAL::to_double(p[2].z()) + CGAL::to_double(p[3].z())) / 4);
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// A quad mesh kept as the reference of the fidelity figures: its quads' areas and centroids
/// (in a CGAL k-d tree, for the local quad size) and its surface split into triangles along
/// each quad's 0-2 diagonal (in a CGAL AABB tree, for distances). Build it once from the
/// optimizer's input.
template <class Point>
class Fidelity_reference
{
  typedef internal::Fidelity_kernel<Point> K;
  typedef internal::Distance_triangle Triangle;
  typedef internal::Distance_tree Tree;
  typedef CGAL::Search_traits_3<K> Base_traits;
  typedef typename CGAL::Pointer_property_map<Point>::const_type Centroid_map;
  typedef CGAL::Search_traits_adapter<std::size_t, Centroid_map, Base_traits> Traits;
  typedef CGAL::Orthogonal_k_neighbor_search<Traits, CGAL::Distance_adapter<std::size_t, Centroid_map, CGAL::Euclidean_distance<Base_traits> > > Knn;
  typedef typename Knn::Tree Kd_tree;

public:
  /// The reference `g`, a quad mesh (faces of other degrees are ignored).
  template <class FaceGraph>
  explicit Fidelity_reference(const FaceGraph& g)
  {
    for(auto f : faces(g)) {
      if(CGAL::halfedges_around_face(halfedge(f, g), g).size() != 4) continue;
      const auto p = internal::quad_corners(f, g);
      areas_.push_back(internal::quad_area(p));
      centroids_.push_back(internal::quad_centroid(p));
      const auto d0 = internal::to_distance_point(p[0]), d1 = internal::to_distance_point(p[1]),
                 d2 = internal::to_distance_point(p[2]), d3 = internal::to_distance_point(p[3]);
      triangles_.emplace_back(d0, d1, d2);
      triangles_.emplace_back(d0, d2, d3);
      folded_ += internal::is_folded_quad(p) ? 1 : 0;
      for(const Point& q : p) bbox_ += q.bbox();
    }
    diagonal_ = std::sqrt(CGAL::square(bbox_.xmax() - bbox_.xmin()) + CGAL::square(bbox_.ymax() - bbox_.ymin()) +
                          CGAL::square(bbox_.zmax() - bbox_.zmin()));
    if(!areas_.empty()) {
      std::vector<double> a = areas_;
      std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
      median_area_ = a[a.size() / 2];
      if(a.size() % 2 == 0) { // numpy's median: the mean of the two middle values
        const double lower = *std::max_element(a.begin(), a.begin() + a.size() / 2);
        median_area_ = 0.5 * (median_area_ + lower);
      }
      std::vector<std::size_t> ids(areas_.size());
      for(std::size_t i = 0; i < ids.size(); ++i) ids[i] = i;
      kd_ = std::make_unique<Kd_tree>(ids.begin(), ids.end(), typename Kd_tree::Splitter(),
                                      Traits(Centroid_map(centroids_.data())));
      kd_->build();
      tree_ = std::make_unique<Tree>(triangles_.begin(), triangles_.end());
      tree_->accelerate_distance_queries();
    }
  }

  /// The local quad area at centroid `c`: the largest of the area of the reference quad whose
  /// centroid is nearest, the mean area of the 8 nearest, and the reference's median quad
  /// area (so that an unchanged quad has growth at most 1).
  double local_area(const Point& c) const
  {
    if(!kd_) return 0;
    const unsigned k = unsigned((std::min)(std::size_t(8), areas_.size()));
    Knn search(*kd_, c, k, 0, true, typename Knn::Distance(Centroid_map(centroids_.data())));
    double nearest = 0, sum = 0;
    bool first = true;
    unsigned n = 0;
    for(auto it = search.begin(); it != search.end(); ++it, ++n) {
      const double a = areas_[it->first];
      if(first) { nearest = a; first = false; }
      sum += a;
    }
    return (std::max)((std::max)(nearest, n ? sum / n : 0.), median_area_);
  }
  /// The growth of a quad with corners `p`: its area over the local area at its centroid.
  double growth(const std::array<Point, 4>& p) const
  {
    const double local = local_area(internal::quad_centroid(p));
    return internal::quad_area(p) / (std::max)(local, 1e-300);
  }
  /// Whether the growth of a quad with corners `p` exceeds `bound`; the neighbour search only
  /// for quads larger than `bound` times the median area (the local area is never smaller).
  bool grows_beyond(const std::array<Point, 4>& p, double bound) const
  {
    const double a = internal::quad_area(p);
    if(a <= bound * median_area_) return false;
    return a > bound * (std::max)(local_area(internal::quad_centroid(p)), 1e-300);
  }
  /// The distance from `p` to the reference surface.
  double distance(const Point& p) const
  {
    return tree_ ? std::sqrt(tree_->squared_distance(internal::to_distance_point(p))) : 0.;
  }
  /// Its closest point to `p` (in double precision), searched first within the distance to
  /// `hint`, a point of the surface.
  internal::Distance_point closest_point(const internal::Distance_point& p, const internal::Distance_point& hint) const
  {
    return tree_->closest_point(p, hint);
  }
  /// Its closest point to `p` (in double precision).
  internal::Distance_point closest_point(const internal::Distance_point& p) const { return tree_->closest_point(p); }
  /// Its triangles in CGAL's AABB tree.
  const internal::Distance_tree& tree() const { return *tree_; }
  /// The length of the reference's bounding-box diagonal.
  double diagonal() const { return diagonal_; }
  /// The reference's median quad area.
  double median_area() const { return median_area_; }
  /// The reference's folded quads.
  std::size_t folded_quads() const { return folded_; }
  /// The reference's triangles (quads split along 0-2), in double precision.
  const std::vector<internal::Distance_triangle>& triangles() const { return triangles_; }

private:
  std::vector<double> areas_;
  std::vector<Point> centroids_;
  std::vector<Triangle> triangles_;
  std::unique_ptr<Kd_tree> kd_;
  std::unique_ptr<Tree> tree_;
  CGAL::Bbox_3 bbox_;
  double diagonal_ = 0, median_area_ = 0;
  std::size_t folded_ = 0;
};

namespace internal {

// A closest point on the surface of a `Distance_tree` and the triangle it lies on.
typedef Distance_tree::Point_and_primitive_id Distance_hint;

// The largest distance from points of triangle `t` to the surface in `to`, by branch and
// bound. A piece of the triangle is dropped when no point of it can be farther than `known`
// (a distance already reached, or a bound one only wants to know is kept), by either of two
// upper bounds: d + R, the distance d of its centroid c plus the largest distance R from c to
// a corner (the distance to a surface is 1-Lipschitz), and the largest distance from a corner
// to the one triangle closest to c (the distance to a triangle is convex, and the surface is
// no farther than that triangle), which drops pieces that lie on the surface at once. Other
// pieces are split into four, down to R <= `tolerance`. Returns the largest centroid distance
// found (`known` if none exceeds it), so the true largest distance is at most the result +
// `tolerance`. Stops as soon as a distance exceeds `stop`. `hint` is a point of the surface
// near `t` (updated).
inline double triangle_distance_bound(const Distance_triangle& t, const Distance_tree& to, double known,
                                      double tolerance, double stop, Distance_hint& hint)
{
  struct Piece { Distance_point a, b, c; };
  Piece stack[64];
  int n = 0;
  stack[n++] = Piece{t[0], t[1], t[2]};
  double best = known;
  while(n > 0) {
    const Piece q = stack[--n];
    const Distance_point c = CGAL::centroid(q.a, q.b, q.c);
    hint = to.closest_point_and_primitive(c, hint);
    const double d = std::sqrt(CGAL::squared_distance(c, hint.first));
    if(d > best) best = d;
    if(d > stop) return d;
    const Distance_triangle& nearest = *hint.second;
    const double convex = (std::max)({CGAL::squared_distance(q.a, nearest), CGAL::squared_distance(q.b, nearest),
                                      CGAL::squared_distance(q.c, nearest)});
    if(convex <= best * best) continue;
    const double r = std::sqrt((std::max)({CGAL::squared_distance(c, q.a), CGAL::squared_distance(c, q.b),
                                           CGAL::squared_distance(c, q.c)}));
    if(d + r <= best || r <= tolerance || n + 4 > 64) continue;
    const Distance_point ab = CGAL::midpoint(q.a, q.b), bc = CGAL::midpoint(q.b, q.c), ca = CGAL::midpoint(q.c, q.a);
    stack[n++] = Piece{q.a, ab, ca};
    stack[n++] = Piece{ab, q.b, bc};
    stack[n++] = Piece{ca, bc, q.c};
    stack[n++] = Piece{ab, bc, ca};
  }
  return best;
}

// The largest distance from the triangles `from` to the surface `to`, to within `tolerance`
// (see triangle_distance_bound()).
inline double directed_distance(const std::vector<Distance_triangle>& from, const Distance_tree& to, double tolerance)
{
  if(from.empty()) return 0;
  Distance_hint hint = to.closest_point_and_primitive(from.front()[0]);
  double best = 0;
  // A first lower bound from every triangle's centroid, so that the branch and bound prunes
  // from the start (with 0 it split the first triangles down to the tolerance).
  for(const Distance_triangle& t : from) {
    const Distance_point c = CGAL::centroid(t[0], t[1], t[2]);
    hint = to.closest_point_and_primitive(c, hint);
    best = (std::max)(best, std::sqrt(CGAL::squared_distance(c, hint.first)));
  }
  for(const Distance_triangle& t : from)
    best = triangle_distance_bound(t, to, best, tolerance, (std::numeric_limits<double>::infinity)(), hint);
  return best;
}

// numpy's percentile with linear interpolation.
inline double percentile(std::vector<double> v, double q)
{
  if(v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double x = q / 100. * double(v.size() - 1);
  const std::size_t i = std::size_t(std::floor(x));
  if(i + 1 >= v.size()) return v.back();
  return v[i] + (x - double(i)) * (v[i + 1] - v[i]);
}

// The figures of `g` but the distance: its folded quads and size growth against `reference`
// (the optimizer's figures of its input, whose distance is 0).
template <class Point, class FaceGraph>
Quad_mesh_fidelity size_figures(const Fidelity_reference<Point>& reference, const FaceGraph& g)
{
  Quad_mesh_fidelity r;
  std::vector<double> growth;
  for(auto f : faces(g)) {
    if(CGAL::halfedges_around_face(halfedge(f, g), g).size() != 4) continue;
    const auto p = quad_corners(f, g);
    r.folded_quads += is_folded_quad(p) ? 1 : 0;
    growth.push_back(reference.growth(p));
  }
  if(!growth.empty()) {
    r.size_growth_max = *std::max_element(growth.begin(), growth.end());
    r.size_growth_p99 = percentile(growth, 99);
  }
  return r;
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The fidelity figures of the quad mesh `g` against `reference`. The Hausdorff distance is
/// the larger of the two directed distances, each the largest distance from a point of one
/// surface to the other, found by branch and bound over the triangles (the distance to a
/// surface is 1-Lipschitz; pieces are split until they are `spacing` / 2 times the reference's
/// diagonal across, default 1/400, so the result is below the true distance by at most that)
/// with exact point-triangle distances from CGAL's AABB tree (the two directions on two
/// threads if `two_threads`); it agrees with an area-uniform sampling of 300,000 points per surface
/// to within a few 1/10,000 of the diagonal on the shared meshes.
template <class FaceGraph, class Point>
Quad_mesh_fidelity compute_quad_mesh_fidelity(const Fidelity_reference<Point>& reference, const FaceGraph& g,
                                              double spacing = 1. / 400, bool two_threads = false)
{
  Quad_mesh_fidelity r = internal::size_figures(reference, g);
  std::vector<internal::Distance_triangle> tris;
  for(auto f : faces(g))
    if(CGAL::halfedges_around_face(halfedge(f, g), g).size() == 4) {
      const auto p = internal::quad_corners(f, g);
      const auto d0 = internal::to_distance_point(p[0]), d2 = internal::to_distance_point(p[2]);
      tris.emplace_back(d0, internal::to_distance_point(p[1]), d2);
      tris.emplace_back(d0, d2, internal::to_distance_point(p[3]));
    }
  if(tris.empty() || !(reference.diagonal() > 0)) return r;
  internal::Distance_tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  const internal::Distance_tree& reference_tree = reference.tree(); // (built with its search tree: read-only here)
  const double h = 0.5 * spacing * reference.diagonal(); // (the largest distance is found to within h)
  double forward = 0;
  std::thread other;
  if(two_threads)
    other = std::thread([&]() { forward = internal::directed_distance(tris, reference_tree, h); });
  else
    forward = internal::directed_distance(tris, reference_tree, h);
  const double backward = internal::directed_distance(reference.triangles(), tree, h);
  if(other.joinable()) other.join();
  const double d = (std::max)(forward, backward);
  r.hausdorff_relative = d / reference.diagonal();
  return r;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
