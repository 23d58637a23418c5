// Poly-chord collapse (Daniels et al. 2008), the GP-operator made of collapses only: every
// edge a closed dual loop crosses is collapsed and its quads disappear.
//
//   poly_chord_collapse
//
// On the 4-per-side cube (96 quads) each of the 12 belts is a closed poly-chord of 16 quads;
// collapsing one leaves 80 quads, the same 8 valence-3 corners and the 6-patch base complex.
// On a planar grid every poly-chord runs from boundary to boundary: it is open, and no
// GP-operator can collapse it (the mesh stays as it was).
// Exit status: 0 if both behave so, 1 otherwise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/poly_chord_collapse.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/boost/graph/helpers.h>

#include <cstddef>
#include <iostream>
#include <iterator>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
namespace QMS = CGAL::Quad_mesh_structure;

namespace {

QMS::Quad_mesh_statistics print(const std::string& what, const Mesh& m)
{
  const QMS::Quad_mesh_statistics s = QMS::compute_quad_mesh_statistics(m);
  std::cout << "  " << what << ": " << s.faces << " quads, " << s.singular_vertices << " singular, "
            << s.base_complex.number_of_patches << " patches\n";
  return s;
}

} // namespace

int main()
{
  bool ok = true;
  {
    Mesh m;
    QMS::make_quad_cube(4, m);
    const QMS::Quad_mesh_statistics before = print("cube 4 before", m);
    const auto valences = QMS::singular_valences(m);

    // The poly-chord through a dual halfedge: walk straight until back at the start. Take a
    // halfedge in the middle of the mesh's index range (any interior one would do).
    halfedge_descriptor h = *std::next(halfedges(m).begin(), long(num_halfedges(m) / 2));
    if(is_border(h, m)) h = opposite(h, m);
    const auto loop = QMS::poly_chord(m, h);
    std::cout << "  poly-chord through " << h << ": " << loop.size() << " quads (closed: "
              << (loop.empty() ? "no" : "yes") << ")\n";

    // collapse_poly_chord() builds the operator (all steps collapses), checks it by a trial
    // execution, then executes it with the strong guarantee.
    const QMS::GP_execution_result r = QMS::collapse_poly_chord(m, h);
    std::cout << "  collapse: " << QMS::to_string(r.status) << ", " << r.removed_faces << " quads removed\n";
    m.collect_garbage();
    const QMS::Quad_mesh_statistics after = print("cube 4 after", m);
    ok = ok && loop.size() == 16 && r && r.removed_faces == 16 && after.faces == before.faces - 16
         && QMS::singular_valences(m) == valences && after.base_complex.number_of_patches == 6
         && CGAL::is_valid_polygon_mesh(m) && CGAL::is_quad_mesh(m);
  }
  {
    // An open poly-chord cannot be collapsed: the grid stays unchanged.
    Mesh m;
    QMS::make_quad_grid(4, 4, m);
    halfedge_descriptor h = *halfedges(m).begin();
    if(is_border(h, m)) h = opposite(h, m);
    const QMS::GP_execution_result r = QMS::collapse_poly_chord(m, h);
    std::cout << "  grid 4x4: poly-chord " << (QMS::poly_chord(m, h).empty() ? "open" : "closed")
              << ", collapse: " << QMS::to_string(r.status) << "\n";
    print("grid 4x4 after", m);
    ok = ok && !r && m.number_of_faces() == 16 && !m.has_garbage();
  }
  std::cout << (ok ? "OK" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
