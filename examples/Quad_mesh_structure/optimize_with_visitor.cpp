// Follow the base-complex optimizer with a visitor: print every round, every applied
// GP-operator and the progress.
//
//   optimize_with_visitor [MESH.off|obj|ply]
//
// Without MESH it optimizes the 8-per-side cube whose side band is glued rotated by one quad
// (the paper's Figure 1(b): 160 patches); the optimizer must bring it back to the 6 sides
// of the cube with all 384 quads and the 8 valence-3 corners.
// Exit status: 0 if the result keeps the invariants (and, for the cube, is the 6-patch
// cube), 1 otherwise, 2 if the file cannot be read.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include "example_input.h"

#include <cstddef>
#include <functional>
#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace QMS = CGAL::Quad_mesh_structure;

// Derive from the no-op base and hide the callbacks you need (they are templates in the
// base, so any signature that accepts the arguments works).
struct Printing_visitor : QMS::Base_complex_optimization_visitor_base
{
  std::size_t applied = 0, rejected = 0;

  template <class Detection>
  void on_helices_detected(const Detection& d)
  {
    std::cout << "  detection: " << d.helices.size() << " minimal q-helices, "
              << d.pitch_zero_loops.size() << " pitch-0 loops\n";
  }
  template <class GPOperator>
  void on_operator_rejected(const GPOperator&, const QMS::Base_complex_optimization_candidate&)
  {
    ++rejected;
  }
  template <class GPOperator>
  void on_operator_applied(const GPOperator& op, const QMS::Base_complex_optimization_candidate& c)
  {
    ++applied;
    std::cout << "  applied: " << op.steps.size() << " steps against a helix of pitch " << c.helix_pitch
              << " (" << c.helix_winding_number << " windings): patches " << c.patches_before
              << " -> " << c.patches_after << ", " << c.removed_faces << " quads removed\n";
  }
  void on_progress(const QMS::Base_complex_optimization_progress& p)
  {
    std::cout << "  round " << p.round << ": " << p.operations << " operations, " << p.faces
              << " quads, " << p.patches << " patches (best " << p.best_patches << "), " << p.seconds << " s\n";
  }
};

int main(int argc, char** argv)
{
  Mesh mesh;
  bool generated = false;
  if(!read_example_input(argc, argv, mesh, generated)) return 2;
  // The visitor is passed by reference (std::ref), so its counters can be read afterwards.
  Printing_visitor visitor;
  const auto valences = QMS::singular_valences(mesh);
  // The generated cube's sheared band cuts its corners, so its straightened output lies a few
  // percent of the diagonal away: the distance bound (default 1 %) is lifted for it.
  const QMS::Base_complex_optimization_report report =
    QMS::optimize_base_complex(mesh, QMS::parameters::maximum_hausdorff_distance(generated ? 1.0 : 0.01,
                                       CGAL::parameters::visitor(std::ref(visitor))));

  std::cout << "patches " << report.input.base_complex.number_of_patches << " -> "
            << report.output.base_complex.number_of_patches << ", quads " << report.input.faces << " -> "
            << report.output.faces << ", q-helices " << report.input_q_helices << " -> "
            << report.output_q_helices << "\n"
            << report.operations << " operations kept (" << visitor.applied << " applied, "
            << visitor.rejected << " candidates rejected), " << report.seconds << " s\n"
            << "Hausdorff " << report.output_fidelity.hausdorff_relative << " of the diagonal, size growth "
            << report.output_fidelity.size_growth_max << ", folded quads " << report.output_fidelity.folded_quads
            << ", stopped by " << report.stopped_by << "\n";

  // The optimizer keeps the singularities; the returned mesh is the best state seen, whose
  // history is the first `report.operations` applied operators.
  bool ok = QMS::singular_valences(mesh) == valences && CGAL::is_valid_polygon_mesh(mesh)
            && CGAL::is_quad_mesh(mesh) && visitor.applied >= report.operations
            && report.output.base_complex.number_of_patches <= report.input.base_complex.number_of_patches;
  if(generated)
    ok = ok && report.output.base_complex.number_of_patches == 6 && report.output.faces == 384;
  std::cout << (ok ? "OK" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
