#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <iostream>

int main()
{
  CGAL::Surface_mesh<CGAL::Epick::Point_3> cube;
  CGAL::Quad_mesh_structure::make_quad_cube(4, cube);
  const auto s = CGAL::Quad_mesh_structure::compute_quad_mesh_statistics(cube);
  std::cout << "faces " << s.faces << " patches " << s.base_complex.number_of_patches << "\n";
  return s.base_complex.number_of_patches == 6 ? 0 : 1;
}
