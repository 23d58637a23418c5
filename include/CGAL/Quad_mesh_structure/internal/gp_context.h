// Per-mesh data shared by the GP-operator search and execution: index maps, the
// state-machine graph and per-vertex / per-halfedge flags read once from the named
// parameters, so that searches and trial executions never touch the property maps again
// and cost what they visit.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_GP_CONTEXT_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_GP_CONTEXT_H

#include <CGAL/Quad_mesh_structure/State_machine_graph.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

enum Gp_vertex_flag : std::uint8_t {
  gp_v_singular = 1,
  gp_v_border = 2,
  gp_v_feature = 4,  // on a feature edge
  gp_v_frozen = 8    // vertex_is_constrained_map
};

enum Gp_halfedge_flag : std::uint8_t {
  gp_h_feature = 1, // the edge is a feature edge
  gp_h_frozen = 2   // the edge is user-frozen
};

template <class FaceGraph, class VertexPointMap>
struct Gp_context
{
  typedef boost::graph_traits<FaceGraph> GT;
  typedef typename GT::halfedge_descriptor halfedge_descriptor;
  typedef typename GT::vertex_descriptor vertex_descriptor;
  typedef typename GT::face_descriptor face_descriptor;
  typedef typename GT::edge_descriptor edge_descriptor;
  typedef typename CGAL::GetInitializedVertexIndexMap<FaceGraph>::const_type Vertex_index_map;
  typedef typename CGAL::GetInitializedFaceIndexMap<FaceGraph>::const_type Face_index_map;

  FaceGraph* g;
  VertexPointMap vpm;
  State_machine_graph<FaceGraph> smg;
  Vertex_index_map vidx;
  Face_index_map fidx;
  std::size_t nh = 0, nv = 0, nf = 0; // index space sizes
  std::vector<std::uint8_t> vflags;
  std::vector<std::uint16_t> vdegree; // valence in the mesh the context was built for
  std::vector<std::uint8_t> hflags;
  bool allow_singularity_merges = false;

  // Without `transitions` the state-machine graph has no edges: for executions only.
  template <class NamedParameters>
  Gp_context(FaceGraph& mesh, VertexPointMap vpm_, const NamedParameters& np, bool transitions = true)
    : g(&mesh), vpm(vpm_),
      smg(transitions ? State_machine_graph<FaceGraph>(mesh)
                      : State_machine_graph<FaceGraph>(mesh, typename State_machine_graph<FaceGraph>::Without_transitions())),
      vidx(CGAL::get_initialized_vertex_index_map(std::as_const(mesh))),
      fidx(CGAL::get_initialized_face_index_map(std::as_const(mesh)))
  {
    using CGAL::parameters::choose_parameter;
    using CGAL::parameters::get_parameter;
    auto is_feature = choose_parameter(get_parameter(np, Quad_mesh_structure::internal_np::edge_is_feature),
                                       CGAL::Constant_property_map<edge_descriptor, bool>(false));
    auto is_frozen = choose_parameter(get_parameter(np, Quad_mesh_structure::internal_np::edge_is_frozen),
                                      CGAL::Constant_property_map<edge_descriptor, bool>(false));
    auto is_constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                           CGAL::Constant_property_map<vertex_descriptor, bool>(false));
    allow_singularity_merges = choose_parameter(
      get_parameter(np, Quad_mesh_structure::internal_np::allow_singularity_merges), false);

    nh = smg.number_of_halfedge_indices();
    for(vertex_descriptor v : vertices(mesh))
      nv = (std::max)(nv, std::size_t(get(vidx, v)) + 1);
    for(face_descriptor f : faces(mesh))
      nf = (std::max)(nf, std::size_t(get(fidx, f)) + 1);

    hflags.assign(nh, 0);
    vflags.assign(nv, 0);
    vdegree.assign(nv, 0);
    for(edge_descriptor e : edges(mesh)) {
      std::uint8_t f = 0;
      if(get(is_feature, e)) f |= gp_h_feature;
      if(get(is_frozen, e)) f |= gp_h_frozen;
      const halfedge_descriptor h = halfedge(e, mesh);
      hflags[hi(h)] = f;
      hflags[hi(opposite(h, mesh))] = f;
      if(f & gp_h_feature) {
        vflags[vi(target(h, mesh))] |= gp_v_feature;
        vflags[vi(source(h, mesh))] |= gp_v_feature;
      }
    }
    for(vertex_descriptor v : vertices(mesh)) {
      const std::size_t i = vi(v);
      const std::size_t d = degree(v, mesh);
      const bool b = bool(is_border(v, mesh));
      vdegree[i] = std::uint16_t((std::min)(d, std::size_t(0xffff)));
      if(b) vflags[i] |= gp_v_border;
      if(d != (b ? 3u : 4u)) vflags[i] |= gp_v_singular;
      if(get(is_constrained, v)) vflags[i] |= gp_v_frozen;
    }
  }

  std::size_t hi(halfedge_descriptor h) const { return smg.index(h); }
  std::size_t vi(vertex_descriptor v) const { return std::size_t(get(vidx, v)); }
  std::size_t fi(face_descriptor f) const { return std::size_t(get(fidx, f)); }
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
