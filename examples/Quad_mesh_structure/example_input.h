// The input of the optimizer's examples: the quad mesh named on the command line, or else
// the 8-per-side cube whose side band is glued with a shift of one quad (the paper's
// Figure 1(b)), so that every example also runs, as a test, without a file.
#ifndef QUAD_MESH_STRUCTURE_EXAMPLE_INPUT_H
#define QUAD_MESH_STRUCTURE_EXAMPLE_INPUT_H

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <iostream>

// Fills `mesh` from argv[1], or generates the cube (then `generated` is true); false, with the
// reader's message printed, if the file cannot be read.
template <class Mesh>
bool read_example_input(int argc, char** argv, Mesh& mesh, bool& generated)
{
  namespace QMS = CGAL::Quad_mesh_structure;
  generated = argc < 2;
  if(generated) {
    QMS::make_quad_cube(8, mesh, /*band_shift=*/1);
    return true;
  }
  const QMS::Mesh_check check = QMS::read_quad_mesh(argv[1], mesh);
  if(!check)
    std::cerr << argv[1] << ": " << check.message << "\n";
  return bool(check);
}

#endif
