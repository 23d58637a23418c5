// Soak test (issue 8; not run in CI): N random GP-operators over the shared meshes, with every
// invariant checked after each one. A mesh is read again when it has lost half its quads.
//   soak_gp_operators [N=100000] [SEED=1]
// Prints the count of operators applied and of invariant violations; exits 1 on any violation.
#include "bench_support.h"

#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/Real_timer.h>

#include <cstdlib>
#include <iostream>
#include <random>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_bench::Mesh;

int main(int argc, char** argv)
{
  const std::size_t target = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 100000;
  std::mt19937 rng(argc > 2 ? unsigned(std::strtoul(argv[2], nullptr, 10)) : 1u);
  const char* names[] = {"fertility_3357q.off", "botijo_miq_qex_1056q.obj", "halftunnel_784q_bnd.off",
                         "fandisk_qex_897q.obj", "duck_miq8_qex_267q.obj", "bunny_qex_2071q.obj",
                         "drillhole_1948q.off", "aquadom_827q_bnd.obj", "joint_quadwild_5477q.obj"};
  std::size_t applied = 0, tries = 0, violations = 0, not_found = 0, failed_execution = 0;
  CGAL::Real_timer timer;
  timer.start();
  for(std::size_t round = 0; applied < target; ++round) {
    const char* name = names[round % (sizeof names / sizeof names[0])];
    Mesh m = qms_bench::shared_mesh(name);
    const std::size_t input_faces = m.number_of_faces();
    const long euler = long(m.number_of_vertices()) - long(m.number_of_edges()) + long(input_faces);
    const auto valences = QMS::singular_valences(m);
    while(applied < target && m.number_of_faces() * 2 > input_faces) {
      QMS::GP_operator_finder<Mesh> finder(m);
      std::optional<QMS::GP_operator<Mesh> > op;
      for(int k = 0; k < 64 && !op; ++k, ++tries) {
        const Mesh::Halfedge_index h(Mesh::size_type(rng() % m.number_of_halfedges()));
        op = finder.find(h, QMS::Atomic_operation(rng() % 3));
      }
      if(!op) { ++not_found; break; }
      const std::size_t before = m.number_of_faces();
      const QMS::GP_execution_result r = finder.execute(*op);
      if(!r) { ++failed_execution; break; } // found operators execute: counted, never expected
      m.collect_garbage();
      ++applied;
      bool all_quads = true;
      for(auto f : m.faces()) all_quads = all_quads && degree(f, m) == 4;
      const long e = long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
      if(!CGAL::is_valid_polygon_mesh(m) || !all_quads || e != euler || QMS::singular_valences(m) != valences ||
         before - m.number_of_faces() != op->predicted_removed_faces) {
        ++violations;
        std::cerr << "violation on " << name << " after operator " << applied << "\n";
      }
      if(applied % 10000 == 0)
        std::cerr << "soak: " << applied << " operators, " << violations << " violations, " << timer.time() << " s\n";
    }
  }
  std::cout << "soak: " << applied << " GP-operators applied (" << tries << " random starts, " << not_found
            << " meshes where 64 starts found none, " << failed_execution << " failed executions), "
            << violations << " invariant violations, " << timer.time() << " s\n";
  return violations == 0 && failed_execution == 0 ? 0 : 1;
}
