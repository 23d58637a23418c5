// The generators of quad meshes with known structure, and the figures each must have.
//
//   generated_meshes [OUTPUT_DIR]
//
// Prints, for every generated mesh, its size, singular vertices and base-complex patches, and
// checks them against what is known by construction. With OUTPUT_DIR it also writes every mesh
// there as OFF (e.g. to render them with scripts/render_figures.sh).
// Exit status: 0 if every figure is the expected one, 1 otherwise.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>

#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cstddef>
#include <functional>
#include <iomanip>
#include <iostream>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace QMS = CGAL::Quad_mesh_structure;

namespace {

// What is known about a generated mesh by construction; -1 = not checked (the Euler
// characteristic is always checked).
struct Expected
{
  long faces, singular, boundary_edges, euler, patches;
};

int failures = 0;

void check(const std::string& name, const Mesh& m, const Expected& e, const std::string& output_dir)
{
  const QMS::Quad_mesh_statistics s = QMS::compute_quad_mesh_statistics(m);
  auto agree = [](long expected, std::size_t got) { return expected < 0 || std::size_t(expected) == got; };
  const bool ok = s.all_quads && agree(e.faces, s.faces) && agree(e.singular, s.singular_vertices)
               && agree(e.boundary_edges, s.boundary_edges)
               && e.euler == s.euler_characteristic
               && agree(e.patches, s.base_complex.number_of_patches);
  std::cout << std::left << std::setw(26) << name << std::right << std::setw(6) << s.faces << " quads "
            << std::setw(3) << s.singular_vertices << " singular  chi " << std::setw(2) << s.euler_characteristic
            << "  " << std::setw(4) << s.base_complex.number_of_patches << " patches  " << (ok ? "ok" : "WRONG")
            << "\n";
  if(!ok) ++failures;
  if(!output_dir.empty()) {
    const std::string file = output_dir + "/" + name + ".off";
    if(!CGAL::IO::write_polygon_mesh(file, m, CGAL::parameters::stream_precision(17))) {
      std::cerr << "cannot write " << file << "\n";
      ++failures;
    }
  }
}

} // namespace

int main(int argc, char** argv)
{
  const std::string out = argc > 1 ? argv[1] : "";
  Mesh m;
  std::cout << "mesh                        size   singular     base complex\n";

  // A planar 6 x 4 grid: the four corners have boundary valence 2 (singular), and the
  // separatrices from them run along the boundary, so the base complex is one patch.
  QMS::make_quad_grid(6, 4, m);
  check("grid_6x4", m, {24, 4, 20, 1, 1}, out);

  // A regular torus: every vertex has valence 4, no separatrix, one (annular) patch.
  QMS::make_quad_torus(12, 8, m);
  check("torus_12x8", m, {96, 0, 0, 0, 1}, out);

  // The torus glued with a shift of 2 rows: the 8 rings around the tube become q-helices of
  // pitch 2, but there is still no singular vertex and one patch. (The helices only show in
  // the base complex once singular vertices are near, as on the shifted cube below.)
  QMS::make_quad_torus(12, 8, m, 2);
  check("torus_12x8_shift2", m, {96, 0, 0, 0, 1}, out);

  // An open cylinder, 10 around and 5 rows: two boundary loops, no singular vertex
  // (boundary valence 3 everywhere), one patch.
  QMS::make_quad_cylinder(10, 5, m);
  check("cylinder_10x5", m, {50, 0, 20, 0, 1}, out);

  // Glued with a shift of 1: the seam column loses |shift| quads and the boundary is
  // stepped, with one boundary vertex of valence 2 and one of valence 4 at each end.
  QMS::make_quad_cylinder(10, 5, m, 1);
  check("cylinder_10x5_shift1", m, {49, 4, -1, 0, -1}, out);

  // The subdivided cube: 8 valence-3 corners, 6 patches (one per side), for every n.
  for(std::size_t n : {1, 2, 8}) {
    QMS::make_quad_cube(n, m);
    check("cube_" + std::to_string(n), m, {long(6 * n * n), 8, 0, 2, 6}, out);
  }

  // The paper's Figure 1(b): the side band cut at half height and glued rotated by one quad.
  // Same quads, same 8 valence-3 vertices, but the vertical quad loops form one helical
  // poly-chord and the base complex is fine: 160 patches for n = 8 (the demo's figure).
  QMS::make_quad_cube(8, m, 1);
  check("cube_8_shift1", m, {384, 8, 0, 2, 160}, out);
  // With a shift of n (a quarter turn) the band fits again: back to 6 patches.
  QMS::make_quad_cube(8, m, 8);
  check("cube_8_shift8", m, {384, 8, 0, 2, 6}, out);

  std::cout << (failures == 0 ? "OK" : "FAILED") << "\n";
  return failures == 0 ? 0 : 1;
}
