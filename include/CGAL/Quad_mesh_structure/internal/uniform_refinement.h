// Uniform 1-to-4 refinements of quad meshes (one Catmull-Clark or linear subdivision step):
// recognizing one and recovering the coarser mesh, and refining back.
//
// Every pitch of a refined mesh is even and no single GP-operator improves its base complex
// (one unit of pitch moves the separatrices by half a coarse quad, off the lines they
// shared; doc/measurements.md, Uniform refinements). A GP-operator of the coarse
// mesh, refined, is the operator that removes two units at once. So the optimizer works on
// the coarsest mesh the input refines, and refines the result back.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_UNIFORM_REFINEMENT_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_UNIFORM_REFINEMENT_H

#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/Surface_mesh.h>

#include <array>
#include <cstdint>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// The coarse mesh of a uniform refinement, with what refining it back needs to carry over.
template <class Point>
struct Uniform_coarsening
{
  CGAL::Surface_mesh<Point> coarse;
  std::vector<char> coarse_feature;     // by coarse edge index
  std::vector<char> coarse_constrained; // by coarse vertex index
};

// Whether `fine` (all-quad, no garbage) is the uniform refinement of a quad mesh: its vertices
// split into corners, edge points and face points so that every quad is (corner, edge point,
// face point, edge point), the face points interior of valence 4, the edge points regular
// (valence 4, 3 on the boundary), and every singular vertex a corner. Then `out.coarse` is
// that mesh (corners at their positions). Feature edges must be halves of a coarse edge
// whose other half is a feature too, constrained vertices corners; otherwise false.
template <class Point, class IsFeature, class IsConstrained>
bool coarsen_uniform_refinement(const CGAL::Surface_mesh<Point>& fine, const IsFeature& is_feature,
                                const IsConstrained& is_constrained, Uniform_coarsening<Point>& out)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Halfedge_index H;
  typedef typename Mesh::Face_index F;
  enum : unsigned char { unknown = 0, corner = 1, edge_point = 2, face_point = 3 };
  if(fine.number_of_faces() == 0 || fine.number_of_faces() % 4 != 0 || fine.has_garbage()) return false;
  const std::size_t nv = fine.number_of_vertices();
  std::vector<unsigned char> label(nv, unknown);
  auto lab = [&](V v) -> unsigned char& { return label[std::size_t(v)]; };
  auto singular = [&](V v) { return is_singular_vertex(v, fine); };
  auto other = [](unsigned char l) -> unsigned char { return l == corner ? face_point : l == face_point ? corner : unknown; };
  // Labels the quad of `h` from its labelled corner target(h): the corner and the face point
  // opposite, edge points between. False on a conflict (no refinement).
  auto label_face = [&](H h) -> bool {
    const V c[4] = {fine.target(h), fine.target(fine.next(h)), fine.target(fine.next(fine.next(h))),
                    fine.target(fine.prev(h))};
    unsigned char want[4];
    const unsigned char l = lab(c[0]);
    if(l == edge_point) {
      const unsigned char n = lab(c[1]) != unknown ? lab(c[1]) : other(lab(c[3]));
      if(n != corner && n != face_point) return false;
      want[0] = edge_point; want[1] = n; want[2] = edge_point; want[3] = other(n);
    } else if(l == corner || l == face_point) {
      want[0] = l; want[1] = edge_point; want[2] = other(l); want[3] = edge_point;
    } else {
      return false;
    }
    for(int k = 0; k < 4; ++k) {
      if(lab(c[k]) == unknown) lab(c[k]) = want[k];
      else if(lab(c[k]) != want[k]) return false;
    }
    return true;
  };
  // Flood each connected component from a singular vertex (a corner) or, if it has none,
  // from a vertex taken as a corner.
  std::vector<char> face_done(fine.number_of_faces(), 0);
  std::vector<F> stack;
  std::vector<V> seeds;
  for(V v : fine.vertices())
    if(singular(v)) seeds.push_back(v);
  for(V v : fine.vertices()) seeds.push_back(v);
  for(V s : seeds) {
    if(fine.is_isolated(s)) return false;
    H h0 = fine.halfedge(s); // into s
    if(fine.is_border(h0)) h0 = fine.opposite(fine.next(h0));
    if(face_done[std::size_t(fine.face(h0))]) continue;
    if(lab(s) == unknown) lab(s) = corner;
    if(!label_face(h0)) return false;
    face_done[std::size_t(fine.face(h0))] = 1;
    stack.assign(1, fine.face(h0));
    while(!stack.empty()) {
      const F f = stack.back();
      stack.pop_back();
      for(H h : CGAL::halfedges_around_face(fine.halfedge(f), fine)) {
        const H o = fine.opposite(h);
        if(fine.is_border(o) || face_done[std::size_t(fine.face(o))]) continue;
        if(!label_face(o)) return false; // both ends of the shared edge are labelled
        face_done[std::size_t(fine.face(o))] = 1;
        stack.push_back(fine.face(o));
      }
    }
  }
  std::size_t corners = 0, edge_points = 0;
  for(V v : fine.vertices()) {
    const unsigned char l = lab(v);
    if(l == corner) { ++corners; continue; }
    if(singular(v) || get(is_constrained, v)) return false;
    if(l == edge_point) ++edge_points;
    if(l == face_point && fine.is_border(v)) return false;
  }
  // The coarse mesh: its corners, and one quad per face point. Around face point o, x runs
  // over the halfedges into o (from an edge point); x's quad is (corner, edge point
  // source(x), o, edge point), and the next quad counterclockwise is prev(opposite(x))'s.
  out.coarse.clear();
  std::vector<V> coarse_of(nv, Mesh::null_vertex());
  for(V v : fine.vertices())
    if(lab(v) == corner) coarse_of[std::size_t(v)] = out.coarse.add_vertex(fine.point(v));
  struct Coarse_edge { V a, b; bool feature; };
  std::vector<Coarse_edge> coarse_edges;
  for(V o : fine.vertices()) {
    if(lab(o) != face_point) continue;
    const H x0 = fine.halfedge(o);
    H x = x0;
    std::array<V, 4> cs;
    std::array<bool, 4> feature;
    for(int k = 0; k < 4; ++k) {
      cs[k] = coarse_of[std::size_t(fine.target(fine.next(fine.next(x))))];
      if(cs[k] == Mesh::null_vertex()) return false;
      // The halves of the coarse edge cs[k] -> cs[k+1]: corner -> source(x) -> next corner.
      feature[k] = get(is_feature, fine.edge(fine.prev(x))) && get(is_feature, fine.edge(fine.next(fine.opposite(x))));
      x = fine.prev(fine.opposite(x));
    }
    if(x != x0) return false;
    if(out.coarse.add_face(cs[0], cs[1], cs[2], cs[3]) == Mesh::null_face()) return false;
    for(int k = 0; k < 4; ++k) coarse_edges.push_back({cs[k], cs[(k + 1) % 4], feature[k]});
  }
  if(out.coarse.number_of_faces() * 4 != fine.number_of_faces() || out.coarse.number_of_vertices() != corners ||
     out.coarse.number_of_edges() != edge_points)
    return false;
  // A coarse edge is a feature if both its fine halves are; every fine feature must be such
  // a half.
  out.coarse_feature.assign(out.coarse.number_of_edges(), 0);
  for(const Coarse_edge& ce : coarse_edges)
    if(ce.feature) out.coarse_feature[std::size_t(out.coarse.edge(out.coarse.halfedge(ce.a, ce.b)))] = 1;
  std::size_t fine_features = 0, coarse_features = 0;
  for(auto e : fine.edges())
    if(get(is_feature, e)) ++fine_features;
  for(char c : out.coarse_feature) coarse_features += c ? 1 : 0;
  if(fine_features != 2 * coarse_features) return false;
  out.coarse_constrained.assign(out.coarse.number_of_vertices(), 0);
  for(V v : fine.vertices())
    if(coarse_of[std::size_t(v)] != Mesh::null_vertex() && get(is_constrained, v))
      out.coarse_constrained[std::size_t(coarse_of[std::size_t(v)])] = 1;
  return true;
}

// The uniform refinement of `coarse` (no garbage): edge midpoints and face centroids, each
// quad split into four. `feature` (by coarse edge index) gives both halves of an edge;
// `constrained` (by coarse vertex index) the corner. Returns the refined mesh.
template <class Point>
CGAL::Surface_mesh<Point> refine_uniformly(const CGAL::Surface_mesh<Point>& coarse, const std::vector<char>& feature,
                                           const std::vector<char>& constrained, std::vector<char>& fine_feature,
                                           std::vector<char>& fine_constrained)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index V;
  typedef typename Mesh::Halfedge_index H;
  Mesh fine;
  fine.reserve(coarse.number_of_vertices() + coarse.number_of_edges() + coarse.number_of_faces(),
               2 * coarse.number_of_edges() + 4 * coarse.number_of_faces(), 4 * coarse.number_of_faces());
  for(V v : coarse.vertices()) fine.add_vertex(coarse.point(v)); // same indices (no garbage)
  std::vector<V> mid(coarse.number_of_edges());
  for(auto e : coarse.edges()) {
    const H h = coarse.halfedge(e);
    mid[std::size_t(e)] = fine.add_vertex(CGAL::midpoint(coarse.point(coarse.source(h)), coarse.point(coarse.target(h))));
  }
  for(auto f : coarse.faces()) {
    std::vector<V> cs, ms;
    double x = 0, y = 0, z = 0;
    for(H h : CGAL::halfedges_around_face(coarse.halfedge(f), coarse)) {
      cs.push_back(coarse.target(h)); // fine vertex index = coarse vertex index
      ms.push_back(mid[std::size_t(coarse.edge(coarse.next(h)))]); // after the corner
      const Point& p = coarse.point(coarse.target(h));
      x += p.x(); y += p.y(); z += p.z();
    }
    const double n = double(cs.size());
    const V o = fine.add_vertex(Point(x / n, y / n, z / n));
    for(std::size_t k = 0; k < cs.size(); ++k) {
      const std::size_t before = (k + cs.size() - 1) % cs.size();
      fine.add_face(cs[k], ms[k], o, ms[before]);
    }
  }
  fine_feature.assign(fine.number_of_edges(), 0);
  for(auto e : coarse.edges())
    if(feature[std::size_t(e)]) {
      const H h = coarse.halfedge(e);
      fine_feature[std::size_t(fine.edge(fine.halfedge(coarse.source(h), mid[std::size_t(e)])))] = 1;
      fine_feature[std::size_t(fine.edge(fine.halfedge(mid[std::size_t(e)], coarse.target(h))))] = 1;
    }
  fine_constrained.assign(fine.number_of_vertices(), 0);
  for(V v : coarse.vertices()) fine_constrained[std::size_t(v)] = constrained[std::size_t(v)];
  return fine;
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
