// Writes the generated test cubes used by scripts/make_results_table.py:
// DIR/cube_shift{1..4}.off, 8x8 quads per side, side band glued with a shift of 1..4 quads
// (the paper's Figure 1(b) family). Usage: tool_make_cubes [DIR] (default: current directory).
#include <CGAL/Quad_mesh_structure/generators.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <iostream>
#include <string>

int main(int argc, char** argv)
{
  typedef CGAL::Surface_mesh<CGAL::Epick::Point_3> Mesh;
  const std::string dir = argc > 1 ? argv[1] : ".";
  for(long shift = 1; shift <= 4; ++shift) {
    Mesh m;
    CGAL::Quad_mesh_structure::make_quad_cube(8, m, shift);
    const std::string path = dir + "/cube_shift" + std::to_string(shift) + ".off";
    if(!CGAL::IO::write_polygon_mesh(path, m, CGAL::parameters::stream_precision(17))) {
      std::cerr << "cannot write " << path << "\n";
      return 1;
    }
    std::cout << path << ": " << num_faces(m) << " quads\n";
  }
  return 0;
}
