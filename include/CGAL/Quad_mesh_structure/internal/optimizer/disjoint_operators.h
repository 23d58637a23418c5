// On large meshes a round applies several operators that lie apart, so that one helix
// detection serves them all: what executing an operator may change or read, as vertex flags.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_DISJOINT_OPERATORS_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_DISJOINT_OPERATORS_H

#include <CGAL/Quad_mesh_structure/gp_operator.h>

#include <CGAL/boost/graph/iterator.h>

#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// Calls `f_of_vertex(index)` for the corners of the faces `op` walks through and their
// neighbours in incident faces (with repetitions).
template <class Mesh, class F>
void for_around(const Mesh& m, const GP_operator<Mesh>& op, const F& f_of_vertex)
{
  for(const auto& s : op.steps)
    for(auto h : {s.halfedge, m.opposite(s.halfedge)}) {
      if(m.is_border(h)) continue;
      for(auto v : vertices_around_face(h, m))
        for(auto f : faces_around_target(m.halfedge(v), m))
          if(f != Mesh::null_face())
            for(auto w : vertices_around_face(m.halfedge(f), m))
              f_of_vertex(std::size_t(w));
    }
}

// Flags (by vertex index) what executing `op` may change or read.
template <class Mesh>
void block_around(const Mesh& m, const GP_operator<Mesh>& op, std::vector<char>& blocked)
{
  for_around(m, op, [&](std::size_t w) { blocked[w] = 1; });
}

// Whether `op` lost an edge or a face, or walks through a face with a flagged corner.
template <class Mesh>
bool is_blocked(const Mesh& m, const GP_operator<Mesh>& op, const std::vector<char>& blocked)
{
  for(const auto& s : op.steps)
    for(auto h : {s.halfedge, m.opposite(s.halfedge)}) {
      if(m.is_removed(m.edge(h))) return true;
      if(m.is_border(h)) continue;
      if(m.is_removed(m.face(h))) return true;
      for(auto v : vertices_around_face(h, m))
        if(blocked[std::size_t(v)]) return true;
    }
  return false;
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
