// The base complex of a quad mesh (Bommes et al. 2011, Section 2.2): the union of the
// parametric lines traced straight through regular vertices from every singular vertex
// until a singular vertex or the boundary (separatrices), plus the boundary edges. Cutting
// the mesh along them leaves the patches of the base complex.
#ifndef CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_H
#define CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_H

#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>
#include <CGAL/property_map.h>
#include <boost/graph/graph_traits.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureBaseComplexRef
/// Figures of a base complex computed by `compute_base_complex()`.
struct Base_complex_statistics
{
  std::size_t number_of_patches = 0;            ///< face components once the cuts are removed
  std::size_t number_of_separatrix_edges = 0;   ///< edges on separatrices or the boundary
  std::size_t number_of_feature_edges = 0;      ///< feature edges (separatrices or not)
  std::size_t number_of_feature_edges_off_separatrices = 0; ///< feature edges that no separatrix covers
  std::size_t number_of_base_complex_vertices = 0; ///< singular vertices and cut-line corners
  /// singular vertices of the mesh (see `is_singular_vertex()`)
  std::size_t number_of_singular_vertices = 0;
};

namespace internal {

// At a regular interior vertex w reached by halfedge h, the halfedge leaving w straight on.
template <class FaceGraph>
typename boost::graph_traits<FaceGraph>::halfedge_descriptor
straight_continuation(typename boost::graph_traits<FaceGraph>::halfedge_descriptor h,
                      const FaceGraph& g)
{
  return next(opposite(next(h, g), g), g);
}

// Singular vertices, and vertices where cut edges meet in other than a straight line.
template <class FaceGraph, class IsCut>
bool is_corner(typename boost::graph_traits<FaceGraph>::vertex_descriptor v, const FaceGraph& g,
               const IsCut& is_cut)
{
  typedef typename boost::graph_traits<FaceGraph>::halfedge_descriptor halfedge_descriptor;
  if(is_singular_vertex(v, g))
    return true;
  std::size_t cuts = 0;
  halfedge_descriptor first{}, second{};
  for(halfedge_descriptor h : halfedges_around_target(v, g))
    if(is_cut(edge(h, g))) {
      (cuts == 0 ? first : second) = h;
      ++cuts;
    }
  if(cuts == 0)
    return false;
  if(cuts != 2)
    return true;
  if(is_border(v, g))
    return !(is_border(edge(first, g), g) && is_border(edge(second, g), g));
  return straight_continuation(first, g) != opposite(second, g);
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureBaseComplexRef
/// Marks in `edge_is_separatrix` every edge of the base complex: the separatrices traced
/// from all singular vertices, and the boundary edges. Every other edge is set to `false`.
/// Runs in time linear in the mesh size. Returns the number of marked edges.
///
/// A separatrix leaves a singular vertex along each of its edges and goes straight on
/// through regular interior vertices until it reaches a singular vertex or the boundary, or
/// joins an edge that is already marked.
///
/// \tparam FaceGraph a model of `FaceListGraph` whose faces are quadrilaterals
/// \tparam EdgeIsSeparatrixMap a model of `ReadWritePropertyMap` with `edge_descriptor` as
///   key type and `bool` as value type
/// \param g the quad mesh
/// \param edge_is_separatrix the property map that receives the result
template <class FaceGraph, class EdgeIsSeparatrixMap>
std::size_t trace_separatrices(const FaceGraph& g, EdgeIsSeparatrixMap edge_is_separatrix)
{
  std::size_t n = 0;
  for(auto e : edges(g)) {
    const bool b = is_border(e, g);
    put(edge_is_separatrix, e, b);
    n += b ? 1 : 0;
  }
  for(auto v : vertices(g)) {
    if(!is_singular_vertex(v, g))
      continue;
    for(auto hin : halfedges_around_target(v, g)) {
      auto h = opposite(hin, g);
      // Walk the parametric line until a singular vertex, the boundary, or an edge that an
      // earlier trace marked: its continuation is marked already, in either direction.
      while(!get(edge_is_separatrix, edge(h, g))) {
        put(edge_is_separatrix, edge(h, g), true);
        ++n;
        const auto w = target(h, g);
        if(is_border(w, g) || is_singular_vertex(w, g))
          break;
        h = internal::straight_continuation(h, g);
      }
    }
  }
  return n;
}

/// \ingroup PkgQuadMeshStructureBaseComplexRef
/// Computes the base complex: marks its edges in `edge_is_separatrix` (see
/// `trace_separatrices()`) and writes into `face_patch_id` the index of the patch of every
/// face, patches numbered 0, 1, ... in the order of their first face.
///
/// The patches are the face components left when the mesh is cut along the separatrices,
/// the boundary and the feature edges. Their number is the paper's measure of structure
/// quality ("#F in BC" in its Table 1).
///
/// \tparam FaceGraph a model of `FaceListGraph` whose faces are quadrilaterals
/// \tparam EdgeIsSeparatrixMap a model of `ReadWritePropertyMap` with `edge_descriptor` as
///   key type and `bool` as value type
/// \tparam FacePatchIdMap a model of `ReadWritePropertyMap` with `face_descriptor` as key
///   type and `std::size_t` as value type
/// \tparam NamedParameters a sequence of named parameters
/// \param g the quad mesh
/// \param edge_is_separatrix receives `true` for the separatrix and boundary edges (feature
///   edges are not written into it)
/// \param face_patch_id receives the patch index of every face
/// \param np optional named parameters among the ones listed below
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges, used as additional patch borders}
///     \cgalParamType{a class model of `ReadablePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class FaceGraph, class EdgeIsSeparatrixMap, class FacePatchIdMap,
          class NamedParameters = parameters::Default>
Base_complex_statistics compute_base_complex(const FaceGraph& g,
                                             EdgeIsSeparatrixMap edge_is_separatrix,
                                             FacePatchIdMap face_patch_id,
                                             const NamedParameters& np = parameters::default_values())
{
  typedef boost::graph_traits<FaceGraph> GT;
  typedef typename GT::edge_descriptor edge_descriptor;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;

  auto is_feature = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, internal_np::edge_is_feature),
    CGAL::Constant_property_map<edge_descriptor, bool>(false));

  Base_complex_statistics stats;
  stats.number_of_separatrix_edges = trace_separatrices(g, edge_is_separatrix);
  for(auto e : edges(g))
    if(get(is_feature, e)) {
      ++stats.number_of_feature_edges;
      stats.number_of_feature_edges_off_separatrices += get(edge_is_separatrix, e) ? 0 : 1;
    }
  auto is_cut = [&](edge_descriptor e) { return get(edge_is_separatrix, e) || get(is_feature, e); };

  // Patches: face components across uncut edges, numbered in face order (deterministic).
  const std::size_t unset = (std::numeric_limits<std::size_t>::max)();
  for(face_descriptor f : faces(g))
    put(face_patch_id, f, unset);
  std::vector<face_descriptor> stack;
  for(face_descriptor f : faces(g)) {
    if(get(face_patch_id, f) != unset)
      continue;
    const std::size_t id = stats.number_of_patches++;
    put(face_patch_id, f, id);
    stack.push_back(f);
    while(!stack.empty()) {
      const face_descriptor c = stack.back();
      stack.pop_back();
      for(halfedge_descriptor h : halfedges_around_face(halfedge(c, g), g)) {
        if(is_cut(edge(h, g)))
          continue;
        const face_descriptor o = face(opposite(h, g), g);
        if(get(face_patch_id, o) == unset) {
          put(face_patch_id, o, id);
          stack.push_back(o);
        }
      }
    }
  }

  for(auto v : vertices(g)) {
    stats.number_of_singular_vertices += is_singular_vertex(v, g) ? 1 : 0;
    stats.number_of_base_complex_vertices += internal::is_corner(v, g, is_cut) ? 1 : 0;
  }
  return stats;
}

/// \ingroup PkgQuadMeshStructureBaseComplexRef
/// `true` for the base-complex vertices: singular vertices and the vertices where cut
/// lines (separatrices, boundary, features; `true` in `is_cut`) meet or bend.
///
/// \tparam FaceGraph a model of `FaceGraph`
/// \tparam EdgeIsCutMap a model of `ReadablePropertyMap` with `edge_descriptor` as key type
///   and a value type convertible to `bool`
/// \param v a vertex of `g`
/// \param g the quad mesh
/// \param is_cut `true` for the edges that bound patches
template <class FaceGraph, class EdgeIsCutMap>
bool is_base_complex_vertex(typename boost::graph_traits<FaceGraph>::vertex_descriptor v,
                            const FaceGraph& g, EdgeIsCutMap is_cut)
{
  return internal::is_corner(v, g, [&](auto e) { return bool(get(is_cut, e)); });
}

/// \ingroup PkgQuadMeshStructureBaseComplexRef
/// Result of `extract_base_complex_polygons()`.
struct Base_complex_layout
{
  std::size_t number_of_polygons = 0;       ///< one per disk-shaped patch
  std::size_t number_of_skipped_patches = 0; ///< patches that are not disks bounded by >= 3 corners
};

/// \ingroup PkgQuadMeshStructureBaseComplexRef
/// Writes the base complex as its own coarse polygon soup: one polygon per patch, whose
/// corners are the base-complex vertices met along the patch border (in the orientation of
/// the input). Patches that are not topological disks with at least three corners (a
/// torus without singularities, an annulus between two helices) have no such polygon
/// and are counted as skipped. Uses the cut edges and patch ids of `compute_base_complex()`.
///
/// The result is the coarse layout of the paper's Section 2.2. On a closed mesh without
/// feature edges whose patches are all disks every polygon is a quadrilateral, and the soup
/// is the base complex as a quad mesh whose vertices are the base-complex vertices.
///
/// \tparam FaceGraph a model of `FaceListGraph` with internal vertex and halfedge indices
/// \tparam EdgeIsCutMap a model of `ReadablePropertyMap` with `edge_descriptor` as key type
///   and a value type convertible to `bool`
/// \tparam FacePatchIdMap a model of `ReadablePropertyMap` with `face_descriptor` as key type
///   and an integer value type
/// \tparam VertexPointMap a model of `ReadablePropertyMap` with `vertex_descriptor` as key
///   type and `Point` as value type
/// \tparam Point the point type of the output soup
/// \tparam Polygon a container of `std::size_t` with `push_back()`, e.g.
///   `std::vector<std::size_t>`
/// \param g the quad mesh
/// \param is_cut `true` for the edges that bound patches: the separatrices, and the feature
///   edges if `compute_base_complex()` was given some
/// \param face_patch_id the patch ids written by `compute_base_complex()`
/// \param vpm the vertex positions, e.g. `get(CGAL::vertex_point, g)`
/// \param points receives the corners of the polygons (appended)
/// \param polygons receives one polygon per disk-shaped patch, indices into `points` (appended)
template <class FaceGraph, class EdgeIsCutMap, class FacePatchIdMap, class VertexPointMap,
          class Point, class Polygon>
Base_complex_layout extract_base_complex_polygons(const FaceGraph& g, EdgeIsCutMap is_cut,
                                                  FacePatchIdMap face_patch_id,
                                                  VertexPointMap vpm,
                                                  std::vector<Point>& points,
                                                  std::vector<Polygon>& polygons)
{
  typedef boost::graph_traits<FaceGraph> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;

  std::size_t nb_patches = 0;
  for(auto f : faces(g))
    nb_patches = (std::max)(nb_patches, std::size_t(get(face_patch_id, f)) + 1);

  // Euler characteristic of each patch (V - E + F over its closure) and its border loops.
  std::vector<long> chi(nb_patches, 0);
  std::vector<std::size_t> loops(nb_patches, 0);
  std::vector<halfedge_descriptor> loop_start(nb_patches, GT::null_halfedge());
  auto patch_of = [&](halfedge_descriptor h) -> std::size_t {
    return is_border(h, g) ? nb_patches : std::size_t(get(face_patch_id, face(h, g)));
  };
  for(auto f : faces(g))
    ++chi[get(face_patch_id, f)];
  for(auto e : edges(g)) {
    const std::size_t a = patch_of(halfedge(e, g)), b = patch_of(opposite(halfedge(e, g), g));
    if(a < nb_patches) --chi[a];
    if(b < nb_patches && b != a) --chi[b];
  }
  std::vector<std::size_t> seen;
  for(vertex_descriptor v : vertices(g)) {
    seen.clear();
    for(halfedge_descriptor h : halfedges_around_target(v, g)) {
      const std::size_t p = patch_of(h);
      if(p < nb_patches && std::find(seen.begin(), seen.end(), p) == seen.end()) {
        seen.push_back(p);
        ++chi[p];
      }
    }
  }
  // Border halfedges of a patch: its halfedges on a cut edge. Walk each loop once.
  auto on_cut = [&](halfedge_descriptor h) { return bool(get(is_cut, edge(h, g))); };
  auto next_on_border = [&](halfedge_descriptor h) {
    halfedge_descriptor n = next(h, g);
    while(!on_cut(n))
      n = next(opposite(n, g), g);
    return n;
  };
  std::vector<bool> visited(num_halfedges(g), false);
  auto hid = [&](halfedge_descriptor h) { return std::size_t(get(CGAL::halfedge_index, g, h)); };
  for(halfedge_descriptor h : halfedges(g)) {
    if(is_border(h, g) || !on_cut(h) || visited[hid(h)])
      continue;
    const std::size_t p = patch_of(h);
    ++loops[p];
    loop_start[p] = h;
    halfedge_descriptor c = h;
    do {
      visited[hid(c)] = true;
      c = next_on_border(c);
    } while(c != h);
  }

  std::vector<std::size_t> point_id(num_vertices(g), (std::numeric_limits<std::size_t>::max)());
  auto vid = [&](vertex_descriptor v) { return std::size_t(get(CGAL::vertex_index, g, v)); };
  Base_complex_layout layout;
  for(std::size_t p = 0; p < nb_patches; ++p) {
    Polygon polygon;
    if(chi[p] == 1 && loops[p] == 1) {
      halfedge_descriptor c = loop_start[p];
      do {
        const vertex_descriptor v = target(c, g);
        if(internal::is_corner(v, g, [&](auto e) { return bool(get(is_cut, e)); })) {
          if(point_id[vid(v)] == (std::numeric_limits<std::size_t>::max)()) {
            point_id[vid(v)] = points.size();
            points.push_back(get(vpm, v));
          }
          polygon.push_back(point_id[vid(v)]);
        }
        c = next_on_border(c);
      } while(c != loop_start[p]);
    }
    if(polygon.size() >= 3) {
      polygons.push_back(polygon);
      ++layout.number_of_polygons;
    } else {
      ++layout.number_of_skipped_patches;
    }
  }
  return layout;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
