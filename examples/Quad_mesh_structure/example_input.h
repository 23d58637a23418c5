// The input of the optimizer's examples: the quad mesh named on the command line, or else
// the 8-per-side cube whose side band is glued with a shift of one quad (the paper's
// Figure 1(b)), so that every example also runs, as a test, without a file.
#ifndef QUAD_MESH_STRUCTURE_EXAMPLE_INPUT_H
#define QUAD_MESH_STRUCTURE_EXAMPLE_INPUT_H

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <iostream>

enum class Example_input { generated_cube, file, unreadable };

// Fills `mesh` from argv[1] (printing the reader's message if it cannot) or generates the cube.
template <class Mesh>
Example_input read_example_input(int argc, char** argv, Mesh& mesh)
{
  namespace QMS = CGAL::Quad_mesh_structure;
  if(argc < 2) {
    QMS::make_quad_cube(8, mesh, /*band_shift=*/1);
    return Example_input::generated_cube;
  }
  const QMS::Mesh_check check = QMS::read_quad_mesh(argv[1], mesh);
  if(!check) {
    std::cerr << argv[1] << ": " << check.message << "\n";
    return Example_input::unreadable;
  }
  return Example_input::file;
}

#endif
