// Find and apply one grid-preserving operator (Bommes et al. 2011, Section 2.3).
//
//   apply_gp_operator
//
// On a regular 12 x 8 torus, a GP-operator started with a collapse on a dual halfedge is
// the shortest cycle of the state-machine graph through that start: a straight column of 8
// collapses, once around the tube. Executing it removes that column of quads, keeps every
// other quad a quad and creates no singular vertex. A start with a shift instead closes as
// a ring of shifts, which moves quads but removes none.
// Exit status: 0 if the operators do exactly that, 1 otherwise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/boost/graph/helpers.h>

#include <cstddef>
#include <iostream>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
namespace QMS = CGAL::Quad_mesh_structure;

namespace {

void print(const std::string& what, const Mesh& m)
{
  const QMS::Quad_mesh_statistics s = QMS::compute_quad_mesh_statistics(m);
  std::cout << "  " << what << ": " << s.faces << " faces, " << s.vertices << " vertices, "
            << s.singular_vertices << " singular, " << (s.all_quads ? "all quads" : "NOT all quads")
            << ", " << s.base_complex.number_of_patches << " patch(es)\n";
}

const char* name(QMS::Atomic_operation op)
{
  switch(op) {
    case QMS::Atomic_operation::shift_left: return "shift-left";
    case QMS::Atomic_operation::collapse: return "collapse";
    default: return "shift-right";
  }
}

} // namespace

int main()
{
  const std::size_t nu = 12, nv = 8; // nv quads around the tube
  Mesh m;
  QMS::make_quad_torus(nu, nv, m);
  print("before", m);

  // A dual halfedge going around the tube: vertex (i, j) has index i * nv + j, and the
  // edge from (1, 0) to (0, 0) is crossed by the dual line that walks along j.
  const halfedge_descriptor h = halfedge(Mesh::Vertex_index(1 * nv), Mesh::Vertex_index(0), m).first;
  if(h == Mesh::null_halfedge()) { std::cerr << "no such edge\n"; return 1; }

  bool ok = true;
  // 1. A shift start: the shortest cycle is a ring of shifts, nothing removed.
  {
    Mesh copy = m;
    const auto op = QMS::find_gp_operator(copy, h, QMS::Atomic_operation::shift_left);
    if(!op) { std::cerr << "no shift operator found\n"; return 1; }
    const QMS::GP_execution_result r = QMS::execute_gp_operator(copy, *op);
    copy.collect_garbage();
    std::cout << "shift-left start: " << op->steps.size() << " steps, predicted removed faces "
              << op->predicted_removed_faces << ", executed: " << QMS::to_string(r.status) << "\n";
    print("after the shift ring", copy);
    ok = ok && r && r.removed_faces == 0 && copy.number_of_faces() == nu * nv;
  }

  // 2. A collapse start: the shortest cycle is one straight column of nv collapses.
  const auto before_valences = QMS::singular_valences(m);
  const auto op = QMS::find_gp_operator(m, h, QMS::Atomic_operation::collapse);
  if(!op) { std::cerr << "no collapse operator found\n"; return 1; }
  std::cout << "collapse start: " << op->steps.size() << " steps (" << op->number_of_collapses()
            << " collapses), predicted removed faces " << op->predicted_removed_faces << ", "
            << op->number_of_searches << " search(es)\n   ";
  for(const auto& s : op->steps) std::cout << ' ' << name(s.operation);
  std::cout << "\n";

  // Execution has the strong guarantee: if any step or final check fails, m is unchanged.
  const QMS::GP_execution_result r = QMS::execute_gp_operator(m, *op);
  std::cout << "executed: " << QMS::to_string(r.status) << ", removed faces " << r.removed_faces << "\n";
  // Removed elements stay as garbage in a Surface_mesh until collected.
  m.collect_garbage();
  print("after", m);

  ok = ok && r && op->steps.size() == nv && r.removed_faces == nv
       && m.number_of_faces() == (nu - 1) * nv           // one column of quads removed
       && QMS::singular_valences(m) == before_valences  // still no singular vertex
       && CGAL::is_valid_polygon_mesh(m) && CGAL::is_quad_mesh(m);
  std::cout << (ok ? "OK" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
