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

/// \enum Turn
/// \ingroup PkgQuadMeshStructureDualRef
/// The three ways a dual parametric line or dual path may leave a quad it entered: through
/// the opposite edge (`straight`), or through the edge on the walker's left or right.
///
/// \var Turn::straight
/// leave through the edge opposite to the entered one (a step along a dual parametric line)
/// \var Turn::left
/// leave through the edge on the left of the walker (a side step to the left)
/// \var Turn::right
/// leave through the edge on the right of the walker (a side step to the right)
enum class Turn { straight = 0, left = 1, right = 2 };

/// \ingroup PkgQuadMeshStructureDualRef
/// The face a walker on dual halfedge `h` enters, `face(opposite(h, g), g)`; the null face if
/// `h` leads onto the boundary.
///
/// \tparam FaceGraph a model of `FaceGraph`
/// \param h a halfedge of `g`, seen as the dual halfedge leaving `face(h, g)`
/// \param g the quad mesh
template <class FaceGraph>
typename boost::graph_traits<FaceGraph>::face_descriptor
entered_face(typename boost::graph_traits<FaceGraph>::halfedge_descriptor h, const FaceGraph& g)
{
  return face(opposite(h, g), g);
}

/// \ingroup PkgQuadMeshStructureDualRef
/// The dual halfedge that continues `h` through the entered quad with `turn`, or the
/// null halfedge when `h` leads onto the boundary (nothing to enter).
///
/// If the entered quad is <code>B = [L, R, R2, L2]</code> in counter-clockwise order (`L` and
/// `R` the left and right vertices of `h`), `Turn::straight` returns the halfedge from `R2` to
/// `L2`, `Turn::left` the halfedge from `L2` to `L` and `Turn::right` the halfedge from `R` to
/// `R2`, each the dual halfedge that leaves `B`.
///
/// \tparam FaceGraph a model of `FaceGraph` whose faces are quadrilaterals
/// \param h a dual halfedge (a halfedge of the face the walker leaves)
/// \param turn how the walker leaves the entered quad
/// \param g the quad mesh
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

/// \ingroup PkgQuadMeshStructureDualRef
/// Whether the walker on `h` can step at all: neither `h` nor its opposite is a border
/// halfedge, so there is a face to leave and a face to enter.
///
/// \tparam FaceGraph a model of `FaceGraph`
/// \param h a halfedge of `g`
/// \param g the quad mesh
template <class FaceGraph>
bool is_interior_dual_halfedge(typename boost::graph_traits<FaceGraph>::halfedge_descriptor h,
                               const FaceGraph& g)
{
  return !is_border(h, g) && !is_border(opposite(h, g), g);
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
