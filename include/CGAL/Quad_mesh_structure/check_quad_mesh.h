// What keeps a mesh or a polygon soup from being an all-quad, oriented, manifold surface:
// the checks the reader, the optimizer and the Python module share (the reader's own
// parsers are in read_quad_mesh.h).
#ifndef CGAL_QUAD_MESH_STRUCTURE_CHECK_QUAD_MESH_H
#define CGAL_QUAD_MESH_STRUCTURE_CHECK_QUAD_MESH_H

#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cstddef>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {


/// \ingroup PkgQuadMeshStructureIORef
/// Why a mesh cannot be used as an all-quad mesh, in the order the checks run.
enum class Mesh_defect {
  none = 0,                ///< no defect: the mesh is usable
  unreadable_file,         ///< missing file, unknown extension or a parse error
  empty_mesh,              ///< no face
  non_finite_coordinate,   ///< NaN or infinite vertex coordinate
  index_out_of_range,      ///< a face names a vertex that does not exist
  degenerate_face,         ///< a face repeats a vertex
  non_quad_face,           ///< a face with other than four corners
  non_manifold_edge,       ///< an edge shared by more than two faces
  inconsistent_orientation,///< two faces use an edge in the same direction
  non_manifold_vertex,     ///< the faces around a vertex form more than one fan
  isolated_vertex,         ///< a vertex used by no face
  invalid_halfedge_structure ///< the built mesh fails `CGAL::is_valid_polygon_mesh()`
};

/// \ingroup PkgQuadMeshStructureIORef
/// The name of the enumerator `d` as a string, e.g. `"non_quad_face"`.
inline const char* to_string(Mesh_defect d)
{
  switch(d) {
    case Mesh_defect::none: return "none";
    case Mesh_defect::unreadable_file: return "unreadable_file";
    case Mesh_defect::empty_mesh: return "empty_mesh";
    case Mesh_defect::non_finite_coordinate: return "non_finite_coordinate";
    case Mesh_defect::index_out_of_range: return "index_out_of_range";
    case Mesh_defect::degenerate_face: return "degenerate_face";
    case Mesh_defect::non_quad_face: return "non_quad_face";
    case Mesh_defect::non_manifold_edge: return "non_manifold_edge";
    case Mesh_defect::inconsistent_orientation: return "inconsistent_orientation";
    case Mesh_defect::non_manifold_vertex: return "non_manifold_vertex";
    case Mesh_defect::isolated_vertex: return "isolated_vertex";
    case Mesh_defect::invalid_halfedge_structure: return "invalid_halfedge_structure";
  }
  return "unknown";
}

/// \ingroup PkgQuadMeshStructureIORef
/// The verdict of a check: the first defect found and a one-line human explanation.
struct Mesh_check
{
  /// \var defect
  /// the first defect found, `Mesh_defect::none` if there is none
  /// \var message
  /// a one-line explanation for people, naming the first offending face, edge or vertex;
  /// empty if there is no defect
  /// \fn operator bool() const
  /// `true` if the mesh has no defect
  Mesh_defect defect = Mesh_defect::none;
  std::string message;
  explicit operator bool() const { return defect == Mesh_defect::none; }
};

namespace internal {

inline Mesh_check defect(Mesh_defect d, const std::string& m) { return Mesh_check{d, m}; }

template <class Count>
std::string count_faces(Count n, const char* what)
{
  std::ostringstream os;
  os << n << (n == 1 ? " face " : " faces ") << what;
  return os.str();
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureIORef
/// Checks a polygon soup for everything that keeps it from being an all-quad, oriented,
/// manifold surface. `repair` lets inconsistent orientation and isolated vertices pass
/// (the reader then fixes them with CGAL's soup repair).
///
/// The checks run in the order of `Mesh_defect`; the first one that fails is reported.
///
/// \tparam PointRange a random-access range of points with `operator[]` on coordinates
/// \tparam PolygonRange a random-access range of ranges of vertex indices
/// \param points the vertices of the soup
/// \param polygons the faces of the soup, indices into `points`
/// \param repair whether inconsistent orientation and isolated vertices are accepted
template <class PointRange, class PolygonRange>
Mesh_check check_quad_polygon_soup(const PointRange& points, const PolygonRange& polygons,
                                   bool repair = false)
{
  using internal::defect;
  const std::size_t nv = points.size();
  if(polygons.empty())
    return defect(Mesh_defect::empty_mesh, "the mesh has no face");
  for(std::size_t i = 0; i < nv; ++i)
    for(int c = 0; c < 3; ++c)
      if(!std::isfinite(CGAL::to_double(points[i][c]))) {
        std::ostringstream os;
        os << "vertex " << i << " has a non-finite coordinate";
        return defect(Mesh_defect::non_finite_coordinate, os.str());
      }
  for(std::size_t f = 0; f < polygons.size(); ++f)
    for(auto v : polygons[f])
      if(std::size_t(v) >= nv) {
        std::ostringstream os;
        os << "face " << f << " uses vertex ";
        if(std::size_t(v) > std::size_t((std::numeric_limits<std::int64_t>::max)()))
          os << "index " << std::int64_t(std::size_t(v)) << " (negative)";
        else
          os << v;
        os << " but there are only " << nv << " vertices";
        return defect(Mesh_defect::index_out_of_range, os.str());
      }
  {
    std::size_t bad = 0, first = 0;
    for(std::size_t f = 0; f < polygons.size(); ++f) {
      std::vector<std::size_t> c(polygons[f].begin(), polygons[f].end());
      std::sort(c.begin(), c.end());
      if(std::adjacent_find(c.begin(), c.end()) != c.end()) { if(bad++ == 0) first = f; }
    }
    if(bad) {
      std::ostringstream os;
      os << internal::count_faces(bad, "repeat a vertex") << " (first: face " << first << ")";
      return defect(Mesh_defect::degenerate_face, os.str());
    }
  }
  {
    std::size_t bad = 0, first = 0;
    for(std::size_t f = 0; f < polygons.size(); ++f)
      if(polygons[f].size() != 4) { if(bad++ == 0) first = f; }
    if(bad) {
      std::ostringstream os;
      os << internal::count_faces(bad, "are not quads") << " (first: face " << first << " has "
         << polygons[first].size() << " corners)";
      return defect(Mesh_defect::non_quad_face, os.str());
    }
  }
  // Edge uses: (min, max) -> number of uses, and uses in the min->max direction.
  std::map<std::pair<std::size_t, std::size_t>, std::pair<int, int> > uses;
  for(const auto& p : polygons)
    for(std::size_t k = 0; k < p.size(); ++k) {
      const std::size_t a = p[k], b = p[(k + 1) % p.size()];
      auto& u = uses[std::make_pair((std::min)(a, b), (std::max)(a, b))];
      ++u.first;
      u.second += a < b ? 1 : 0;
    }
  {
    std::size_t bad = 0, flipped = 0;
    std::pair<std::size_t, std::size_t> first_bad{}, first_flipped{};
    for(const auto& u : uses) {
      if(u.second.first > 2) { if(bad++ == 0) first_bad = u.first; }
      else if(u.second.first == 2 && u.second.second != 1) { if(flipped++ == 0) first_flipped = u.first; }
    }
    if(bad) {
      std::ostringstream os;
      os << bad << " non-manifold edge" << (bad == 1 ? "" : "s") << " (first: " << first_bad.first
         << "-" << first_bad.second << ", in " << uses[first_bad].first << " faces)";
      return defect(Mesh_defect::non_manifold_edge, os.str());
    }
    if(flipped && !repair) {
      std::ostringstream os;
      os << "inconsistent orientation: " << flipped << " edge" << (flipped == 1 ? " is" : "s are")
         << " used twice in the same direction (first: " << first_flipped.first << "-"
         << first_flipped.second << "); a face is flipped";
      return defect(Mesh_defect::inconsistent_orientation, os.str());
    }
  }
  // Vertex fans: the corners at a vertex, joined when they share an edge at that vertex.
  {
    std::vector<std::vector<std::pair<std::size_t, std::size_t> > > corners(nv);
    for(const auto& p : polygons)
      for(std::size_t k = 0; k < p.size(); ++k)
        corners[p[k]].emplace_back(p[(k + p.size() - 1) % p.size()], p[(k + 1) % p.size()]);
    std::size_t bad = 0, first = 0, isolated = 0, first_isolated = 0;
    std::vector<std::size_t> parent;
    for(std::size_t v = 0; v < nv; ++v) {
      const auto& c = corners[v];
      if(c.empty()) { if(isolated++ == 0) first_isolated = v; continue; }
      parent.resize(c.size());
      std::iota(parent.begin(), parent.end(), 0);
      std::function<std::size_t(std::size_t)> find = [&](std::size_t i) {
        return parent[i] == i ? i : parent[i] = find(parent[i]);
      };
      std::map<std::size_t, std::size_t> by_neighbor;
      for(std::size_t i = 0; i < c.size(); ++i)
        for(std::size_t w : {c[i].first, c[i].second}) {
          auto it = by_neighbor.emplace(w, i);
          if(!it.second) parent[find(i)] = find(it.first->second);
        }
      std::size_t fans = 0;
      for(std::size_t i = 0; i < c.size(); ++i) fans += find(i) == i ? 1 : 0;
      if(fans > 1) { if(bad++ == 0) first = v; }
    }
    if(bad) {
      std::ostringstream os;
      os << bad << " non-manifold vertex" << (bad == 1 ? "" : "es") << " (first: vertex " << first
         << ", where separate fans of faces meet)";
      return defect(Mesh_defect::non_manifold_vertex, os.str());
    }
    if(isolated && !repair) {
      std::ostringstream os;
      os << isolated << " isolated vertex" << (isolated == 1 ? "" : "es") << " (first: vertex "
         << first_isolated << ", used by no face)";
      return defect(Mesh_defect::isolated_vertex, os.str());
    }
  }
  return Mesh_check{};
}

/// \ingroup PkgQuadMeshStructureIORef
/// Checks a mesh already in memory: valid halfedge structure, not empty, all faces quads.
///
/// \tparam PolygonMesh a model of `FaceListGraph`
/// \param pm the mesh to check
template <class PolygonMesh>
Mesh_check check_quad_mesh(const PolygonMesh& pm)
{
  if(!CGAL::is_valid_polygon_mesh(pm))
    return internal::defect(Mesh_defect::invalid_halfedge_structure,
                            "the mesh fails CGAL::is_valid_polygon_mesh()");
  std::size_t nf = 0, bad = 0;
  for(auto f : faces(pm)) {
    ++nf;
    bad += degree(f, pm) == 4 ? 0 : 1;
  }
  if(nf == 0)
    return internal::defect(Mesh_defect::empty_mesh, "the mesh has no face");
  if(bad)
    return internal::defect(Mesh_defect::non_quad_face, internal::count_faces(bad, "are not quads"));
  return Mesh_check{};
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
