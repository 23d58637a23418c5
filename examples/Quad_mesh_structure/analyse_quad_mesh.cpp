// Analyse the global structure of a quad mesh: singular vertices, valence histogram, base
// complex, and the base-complex layout as its own coarse polygon mesh.
//
//   analyse_quad_mesh [MESH.off|obj|ply] [LAYOUT.off]
//
// Without MESH it analyses a generated mesh of known structure: the 4x4-per-side cube whose
// side band is glued with a shift of one quad (the paper's Figure 1(b)), and checks its
// figures. With LAYOUT it also writes the coarse layout there.
// Exit status: 0 if the figures are consistent (and, for the generated mesh, the expected
// ones), 1 otherwise, 2 if the file cannot be read.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/IO/polygon_soup_io.h>

#include <cstddef>
#include <iostream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace QMS = CGAL::Quad_mesh_structure;

int main(int argc, char** argv)
{
  // 1. Get a quad mesh: from a file, or generated in code.
  Mesh mesh;
  const bool generated = argc < 2;
  if(generated) {
    QMS::make_quad_cube(4, mesh, /*band_shift=*/1);
    std::cout << "generated: 4x4-per-side cube, side band glued with a shift of 1\n";
  } else {
    // read_quad_mesh() rejects non-quad, non-manifold or inconsistently oriented input and
    // says why in one line.
    const QMS::Mesh_check check = QMS::read_quad_mesh(argv[1], mesh);
    if(!check) {
      std::cerr << argv[1] << ": " << check.message << " [" << QMS::to_string(check.defect) << "]\n";
      return 2;
    }
    std::cout << argv[1] << "\n";
  }
  std::cout << "  " << num_vertices(mesh) << " vertices, " << num_faces(mesh) << " quads\n";

  // 2. Singular vertices: interior valence != 4, boundary valence != 3. Every property map
  //    keyed by vertex_descriptor with value bool works; here a Surface_mesh property.
  auto is_singular = mesh.add_property_map<Mesh::Vertex_index, bool>("v:is_singular", false).first;
  const std::size_t nb_singular = QMS::mark_singular_vertices(mesh, is_singular);
  std::cout << "  singular vertices: " << nb_singular << "\n";
  std::size_t listed = 0;
  for(Mesh::Vertex_index v : mesh.vertices()) {
    if(!is_singular[v]) continue;
    if(listed++ < 10)
      std::cout << "    " << v << " valence " << degree(v, mesh) << (is_border(v, mesh) ? " (boundary)" : "")
                << " at " << mesh.point(v) << "\n";
  }
  if(listed > 10) std::cout << "    ... and " << (listed - 10) << " more\n";

  // 3. The valence histogram, interior and boundary vertices apart.
  const QMS::Valence_histogram hist = QMS::valence_histogram(mesh);
  std::cout << "  interior valences:";
  for(const auto& kv : hist.interior) std::cout << " v" << kv.first << ":" << kv.second;
  std::cout << "\n  boundary valences:";
  for(const auto& kv : hist.boundary) std::cout << " v" << kv.first << ":" << kv.second;
  std::cout << (hist.boundary.empty() ? " -" : "") << "\n";

  // 4. The base complex: separatrix edges and a patch id per face.
  auto is_separatrix = mesh.add_property_map<Mesh::Edge_index, bool>("e:is_separatrix", false).first;
  auto patch_id = mesh.add_property_map<Mesh::Face_index, std::size_t>("f:patch_id", 0).first;
  const QMS::Base_complex_statistics bc = QMS::compute_base_complex(mesh, is_separatrix, patch_id);
  std::cout << "  base complex: " << bc.number_of_patches << " patches, "
            << bc.number_of_separatrix_edges << " separatrix edges, "
            << bc.number_of_base_complex_vertices << " base-complex vertices\n";

  // 5. The layout as a coarse polygon mesh: one polygon per disk-shaped patch, with the
  //    base-complex vertices as corners. Without feature edges the cut edges are the
  //    separatrices themselves.
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t> > polygons;
  const QMS::Base_complex_layout layout =
    QMS::extract_base_complex_polygons(mesh, is_separatrix, patch_id, mesh.points(), points, polygons);
  std::size_t quads = 0;
  for(const auto& p : polygons) quads += p.size() == 4 ? 1 : 0;
  std::cout << "  layout: " << layout.number_of_polygons << " polygons (" << quads << " quads) on "
            << points.size() << " corners, " << layout.number_of_skipped_patches << " patches skipped\n";
  if(argc > 2) {
    if(!CGAL::IO::write_polygon_soup(argv[2], points, polygons)) {
      std::cerr << "cannot write " << argv[2] << "\n";
      return 2;
    }
    std::cout << "  layout written to " << argv[2] << "\n";
  }

  // 6. Check the figures: they must agree with each other, and for the generated mesh with
  //    what is known about it.
  bool ok = bc.number_of_singular_vertices == nb_singular
         && layout.number_of_polygons + layout.number_of_skipped_patches == bc.number_of_patches
         && polygons.size() == layout.number_of_polygons;
  std::size_t patch_sum = 0;
  for(Mesh::Face_index f : mesh.faces()) patch_sum += patch_id[f] < bc.number_of_patches ? 1 : 0;
  ok = ok && patch_sum == num_faces(mesh);
  if(generated) {
    // 8 valence-3 corners and 386 - 8 regular vertices; the shift turns the vertical quad
    // loops into one helical poly-chord, so the base complex is much finer than the 6
    // patches of the plain cube: 4 x 4 x 6 = 96 quads, and every layout polygon a quad.
    ok = ok && nb_singular == 8 && hist.interior.at(3) == 8 && hist.boundary.empty()
            && num_faces(mesh) == 96 && bc.number_of_patches > 6
            && quads == layout.number_of_polygons && layout.number_of_skipped_patches == 0;
    // The same cube without the shift: the clean 6-patch base complex of the paper's Figure 1(c).
    Mesh cube;
    QMS::make_quad_cube(4, cube);
    auto sep = cube.add_property_map<Mesh::Edge_index, bool>("e:sep", false).first;
    auto pid = cube.add_property_map<Mesh::Face_index, std::size_t>("f:pid", 0).first;
    const std::size_t clean = QMS::compute_base_complex(cube, sep, pid).number_of_patches;
    std::cout << "  the same cube without the shift: " << clean << " patches\n";
    ok = ok && clean == 6;
  }
  std::cout << (ok ? "OK" : "FAILED: inconsistent figures") << "\n";
  return ok ? 0 : 1;
}
