// Replace the optimizer's policies: a score that only applies operators keeping every quad, an
// acceptance filter that wraps the fidelity bounds and also refuses operators changing more
// than a given number of quads, and a stop policy that ends the run once the base complex has
// halved.
//
//   optimize_with_policies [MESH.off|obj|ply]
//
// Without MESH it optimizes the 8-per-side cube whose side band is glued rotated by one quad
// (the paper's Figure 1(b): 160 patches).
// Exit status: 0 if the result keeps the invariants and what the policies promise, 1
// otherwise, 2 if the file cannot be read.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_stop.h>
#include <CGAL/Quad_mesh_structure/Fidelity_bounds_filter.h>
#include <CGAL/Quad_mesh_structure/Patch_gain_score.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include "example_input.h"

#include <iostream>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace QMS = CGAL::Quad_mesh_structure;

// Score: the default ranking, but only lossless operators (shifts, no quad removed) improve.
struct Lossless_score
{
  QMS::Patch_gain_score rank;
  double operator()(const QMS::Base_complex_optimization_candidate& c) const { return rank(c); }
  bool is_improving(const QMS::Base_complex_optimization_candidate& c) const
  {
    return c.removed_faces == 0 && rank.is_improving(c);
  }
};

// Filter: within the bounds (the default filter), and an operator of at most `max_steps`
// atomic operations (a local change).
struct Local_operator_filter
{
  std::size_t max_steps;
  QMS::Fidelity_bounds_filter bounds;
  template <class M>
  bool operator()(const QMS::Base_complex_optimization_check<M>& c) const
  {
    return bounds(c) && c.gp_operator.steps.size() <= max_steps;
  }
};

// Stop: once the base complex has half the patches of the input's, or fewer.
struct Halved_stop
{
  bool operator()(const QMS::Base_complex_optimization_stop_state& s) const
  {
    return 2 * s.patches <= s.input_patches;
  }
};

int main(int argc, char** argv)
{
  Mesh mesh;
  bool generated = false;
  if(!read_example_input(argc, argv, mesh, generated)) return 2;
  const auto valences = QMS::singular_valences(mesh);
  const std::size_t max_steps = 64;
  // (The generated cube's sheared band cuts its corners: its distance bound is lifted.)
  const QMS::Base_complex_optimization_report report = QMS::optimize_base_complex(mesh,
    QMS::parameters::candidate_score(Lossless_score(),
      QMS::parameters::acceptance_filter(Local_operator_filter{max_steps, {}},
        QMS::parameters::stop_policy(Halved_stop(),
          QMS::parameters::maximum_hausdorff_distance(generated ? 1.0 : 0.01)))));

  const std::size_t in = report.input.base_complex.number_of_patches, out = report.output.base_complex.number_of_patches;
  std::cout << "patches " << in << " -> " << out << ", quads " << report.input.faces << " -> " << report.output.faces
            << ", " << report.operations << " operations, " << report.rejections[0]
            << " candidates refused by the filter alone, stopped by " << report.stopped_by << "\n";

  bool ok = QMS::singular_valences(mesh) == valences && CGAL::is_valid_polygon_mesh(mesh) && CGAL::is_quad_mesh(mesh)
            && out <= in && report.output.faces == report.input.faces; // the score keeps every quad
  if(report.stopped_by == "stop_policy")
    ok = ok && 2 * out <= in;
  if(generated)
    ok = ok && report.stopped_by == "stop_policy";
  std::cout << (ok ? "OK" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
