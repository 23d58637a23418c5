// Dual halfedges of an all-quad mesh and their straight / left / right continuation.
//
// Convention (faces counter-clockwise, a halfedge has its face on its left): the dual
// halfedge `h` is the primal halfedge of the face A that a walker leaves; the walker
// crosses into B = face(opposite(h)). Its left vertex is L = target(h), its right vertex
// R = source(h). In B, t = opposite(h) runs L->R and B = [L, R, R', L'].
#ifndef CGAL_QUAD_MESH_STRUCTURE_DUAL_HALFEDGE_H
#define CGAL_QUAD_MESH_STRUCTURE_DUAL_HALFEDGE_H

#include <CGAL/boost/graph/helpers.h>
#include <CGAL/boost/graph/iterator.h>

namespace CGAL {
namespace Quad_mesh_structure {

/// The three ways a dual parametric line or dual path may leave a quad.
enum class Turn { straight = 0, left = 1, right = 2 };

/// The face a walker on dual halfedge `h` enters; null face if `h` is on the boundary.
template <class FaceGraph>
typename boost::graph_traits<FaceGraph>::face_descriptor
entered_face(typename boost::graph_traits<FaceGraph>::halfedge_descriptor h, const FaceGraph& g)
{
  return face(opposite(h, g), g);
}

/// The dual halfedge that continues `h` through the entered quad with `turn`, or the
/// null halfedge when `h` leads onto the boundary (nothing to enter).
template <class FaceGraph>
typename boost::graph_traits<FaceGraph>::halfedge_descriptor
next_dual_halfedge(typename boost::graph_traits<FaceGraph>::halfedge_descriptor h, Turn turn,
                   const FaceGraph& g)
{
  typedef boost::graph_traits<FaceGraph> GT;
  const typename GT::halfedge_descriptor t = opposite(h, g);
  if(is_border(t, g))
    return GT::null_halfedge();
  switch(turn) {
    case Turn::straight: return next(next(t, g), g);
    case Turn::left: return prev(t, g);
    default: return next(t, g);
  }
}

/// Whether the walker on `h` can step at all (the halfedge is not a boundary one and its
/// face is not the outer face).
template <class FaceGraph>
bool is_interior_dual_halfedge(typename boost::graph_traits<FaceGraph>::halfedge_descriptor h,
                               const FaceGraph& g)
{
  return !is_border(h, g) && !is_border(opposite(h, g), g);
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
