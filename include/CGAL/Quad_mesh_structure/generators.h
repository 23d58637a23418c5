// Quad meshes with known structure, made in code: grids, tori and cylinders glued with a
// shift (q-helices of known pitch), subdivided cubes, and the cube whose side band is
// glued with a shift (the paper's Figure 1(b)). Tests, examples and the `demo` use them.
#ifndef CGAL_QUAD_MESH_STRUCTURE_GENERATORS_H
#define CGAL_QUAD_MESH_STRUCTURE_GENERATORS_H

#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class PolygonMesh>
void soup_to_mesh(const std::vector<std::array<double, 3> >& pts,
                  const std::vector<std::array<std::size_t, 4> >& quads, PolygonMesh& pm)
{
  typedef typename boost::property_traits<typename boost::property_map<
    PolygonMesh, CGAL::vertex_point_t>::type>::value_type Point;
  std::vector<Point> points;
  points.reserve(pts.size());
  for(const auto& p : pts)
    points.emplace_back(p[0], p[1], p[2]);
  clear(pm);
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, quads, pm);
}

inline std::size_t wrap(long i, long n) { return static_cast<std::size_t>(((i % n) + n) % n); }

} // namespace internal

/// \ingroup PkgQuadMeshStructureGeneratorsRef
/// A planar `nu` x `nv` grid of quads in [0,nu]x[0,nv]x{0}, with boundary. Its four corners
/// have boundary valence 2 and are singular; the base complex is one patch.
///
/// \tparam PolygonMesh a model of `MutableFaceGraph` with an internal point property map
/// \param nu number of quads along x, at least 1
/// \param nv number of quads along y, at least 1
/// \param pm the output mesh, cleared first
/// \throws std::invalid_argument if `nu` or `nv` is 0
template <class PolygonMesh>
void make_quad_grid(std::size_t nu, std::size_t nv, PolygonMesh& pm)
{
  if(nu < 1 || nv < 1)
    throw std::invalid_argument("make_quad_grid: nu and nv must be at least 1");
  std::vector<std::array<double, 3> > pts;
  std::vector<std::array<std::size_t, 4> > quads;
  for(std::size_t j = 0; j <= nv; ++j)
    for(std::size_t i = 0; i <= nu; ++i)
      pts.push_back({double(i), double(j), 0.});
  auto id = [&](std::size_t i, std::size_t j) { return j * (nu + 1) + i; };
  for(std::size_t j = 0; j < nv; ++j)
    for(std::size_t i = 0; i < nu; ++i)
      quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  internal::soup_to_mesh(pts, quads, pm);
}

/// \ingroup PkgQuadMeshStructureGeneratorsRef
/// A torus of `nu` x `nv` quads (`nu` around the tube's axis of revolution, `nv` around
/// the tube). With `shift` = 0 it is a regular grid (no singular vertex, one patch); with
/// `shift` = s the last column is glued to the first one `s` rows up, which turns the
/// `nv` rings around the tube into q-helices of pitch s.
///
/// \tparam PolygonMesh a model of `MutableFaceGraph` with an internal point property map
/// \param nu number of quads around the axis of revolution, at least 3
/// \param nv number of quads around the tube, at least 3
/// \param pm the output mesh, cleared first
/// \param shift rows by which the seam is glued out of line
/// \throws std::invalid_argument if `nu` or `nv` is less than 3
template <class PolygonMesh>
void make_quad_torus(std::size_t nu, std::size_t nv, PolygonMesh& pm, long shift = 0)
{
  if(nu < 3 || nv < 3)
    throw std::invalid_argument("make_quad_torus: nu and nv must be at least 3");
  const double R = 3., r = 1., pi = std::acos(-1.);
  std::vector<std::array<double, 3> > pts;
  std::vector<std::array<std::size_t, 4> > quads;
  for(std::size_t i = 0; i < nu; ++i)
    for(std::size_t j = 0; j < nv; ++j) {
      // Rotating the tube angle by the shift spreads the twist over the whole torus.
      const double u = 2 * pi * double(i) / double(nu);
      const double v = 2 * pi * (double(j) + double(shift) * double(i) / double(nu)) / double(nv);
      pts.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                     r * std::sin(v)});
    }
  auto id = [&](long i, long j) {
    // Crossing the seam i = nu -> 0 moves `shift` rows.
    long jj = j;
    if(i >= long(nu)) { jj = j + shift; i -= long(nu); }
    return std::size_t(i) * nv + internal::wrap(jj, long(nv));
  };
  for(long i = 0; i < long(nu); ++i)
    for(long j = 0; j < long(nv); ++j)
      quads.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  internal::soup_to_mesh(pts, quads, pm);
}

/// \ingroup PkgQuadMeshStructureGeneratorsRef
/// An open cylinder of `nu` quads around and `nv` rows, glued with `shift` rows along
/// its seam (shift 0: a regular cylinder whose rings are closed quad loops).
///
/// With a shift, only the rows that exist on both sides of the seam are glued, so the
/// cylinder has `nu` x `nv` - |`shift`| quads and its two boundaries are stepped.
///
/// \tparam PolygonMesh a model of `MutableFaceGraph` with an internal point property map
/// \param nu number of quads around, at least 3
/// \param nv number of rows, at least 1
/// \param pm the output mesh, cleared first
/// \param shift rows by which the seam is glued out of line
/// \throws std::invalid_argument if `nu` < 3 or `nv` < 1
template <class PolygonMesh>
void make_quad_cylinder(std::size_t nu, std::size_t nv, PolygonMesh& pm, long shift = 0)
{
  if(nu < 3 || nv < 1)
    throw std::invalid_argument("make_quad_cylinder: nu >= 3 and nv >= 1 required");
  const double pi = std::acos(-1.);
  std::vector<std::array<double, 3> > pts;
  std::vector<std::array<std::size_t, 4> > quads;
  for(std::size_t i = 0; i < nu; ++i)
    for(std::size_t j = 0; j <= nv; ++j) {
      const double u = 2 * pi * double(i) / double(nu);
      const double z = double(j) + double(shift) * double(i) / double(nu);
      pts.push_back({std::cos(u) * double(nu) / (2 * pi), std::sin(u) * double(nu) / (2 * pi), z});
    }
  // Along the seam rows are offset, so only rows that exist on both sides are glued.
  auto id = [&](long i, long j) -> long {
    if(i >= long(nu)) { i -= long(nu); j += shift; }
    if(j < 0 || j > long(nv)) return -1;
    return i * long(nv + 1) + j;
  };
  for(long i = 0; i < long(nu); ++i)
    for(long j = 0; j < long(nv); ++j) {
      const long a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if(a < 0 || b < 0 || c < 0 || d < 0) continue;
      quads.push_back({std::size_t(a), std::size_t(b), std::size_t(c), std::size_t(d)});
    }
  internal::soup_to_mesh(pts, quads, pm);
}

/// \ingroup PkgQuadMeshStructureGeneratorsRef
/// The surface of the cube [0,n]^3 with n x n quads per side: 8 valence-3 vertices, a
/// 6-patch base complex.
///
/// With `band_shift` = s != 0, the band of the four side faces is cut along the height
/// `n/2` and glued again rotated by s quads (the paper's Figure 1(b)): the vertical quad
/// loops become one long helical poly-chord and the base complex fine, with the same
/// 8 valence-3 vertices and the same number of quads.
///
/// \tparam PolygonMesh a model of `MutableFaceGraph` with an internal point property map
/// \param n quads along each edge of the cube, at least 1 (at least 2 with a shift)
/// \param pm the output mesh, cleared first
/// \param band_shift quads by which the upper half of the side band is rotated
/// \throws std::invalid_argument if `n` is too small
template <class PolygonMesh>
void make_quad_cube(std::size_t n, PolygonMesh& pm, long band_shift = 0)
{
  if(n < 1)
    throw std::invalid_argument("make_quad_cube: n must be at least 1");
  if(band_shift != 0 && n < 2)
    throw std::invalid_argument("make_quad_cube: a shifted band needs n >= 2");
  std::vector<std::array<double, 3> > pts;
  std::vector<std::array<std::size_t, 4> > quads;
  std::map<std::tuple<long, long, long>, std::size_t> index;
  auto vid = [&](long x, long y, long z) {
    auto it = index.find(std::make_tuple(x, y, z));
    if(it != index.end()) return it->second;
    const std::size_t k = pts.size();
    pts.push_back({double(x), double(y), double(z)});
    index.emplace(std::make_tuple(x, y, z), k);
    return k;
  };
  const long N = long(n);
  // Position on the band perimeter (counter-clockwise seen from +z) -> (x, y).
  auto perimeter = [&](long p) {
    p = long(internal::wrap(p, 4 * N));
    if(p < N) return std::make_pair(p, 0L);
    if(p < 2 * N) return std::make_pair(N, p - N);
    if(p < 3 * N) return std::make_pair(3 * N - p, N);
    return std::make_pair(0L, 4 * N - p);
  };
  auto band = [&](long p, long z) {
    const auto xy = perimeter(p);
    return vid(xy.first, xy.second, z);
  };
  // Bottom (z = 0, normal -z) and top (z = N, normal +z) caps.
  for(long i = 0; i < N; ++i)
    for(long j = 0; j < N; ++j) {
      quads.push_back({vid(i, j, 0), vid(i, j + 1, 0), vid(i + 1, j + 1, 0), vid(i + 1, j, 0)});
      quads.push_back({vid(i, j, N), vid(i + 1, j, N), vid(i + 1, j + 1, N), vid(i, j + 1, N)});
    }
  // The band; the row just below the cut connects to the upper half rotated by the shift.
  const long cut = N / 2;
  for(long z = 0; z < N; ++z)
    for(long p = 0; p < 4 * N; ++p) {
      const long s = (z + 1 == cut) ? band_shift : 0;
      quads.push_back({band(p, z), band(p + 1, z), band(p + 1 + s, z + 1), band(p + s, z + 1)});
    }
  internal::soup_to_mesh(pts, quads, pm);
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
