// Optimize the base complex of a mesh with sharp features: feature edges are detected by
// dihedral angle, never shifted, two feature lines are never merged, and the features are
// extra patch borders in the "with features" figures.
//
//   optimize_with_features [MESH.off|obj|ply] [ANGLE]
//
// Without MESH it uses the 8-per-side cube whose side band is glued rotated by one quad
// (the paper's Figure 1(b)); its sharp edges are the 12 edges of the cube. ANGLE (default
// 60) is the dihedral angle in degrees above which an edge is a feature (e.g. try
// ../shared/meshes/fandisk_qex_897q.obj).
// Exit status: 0 if the result keeps the singularities, does not increase the base complex
// with features, and keeps every feature edge on the input's feature lines; 1 otherwise;
// 2 if the file cannot be read.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/Polygon_mesh_processing/detect_features.h>

#include "example_input.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef Mesh::Edge_index Edge_index;
namespace QMS = CGAL::Quad_mesh_structure;
namespace PMP = CGAL::Polygon_mesh_processing;

int main(int argc, char** argv)
{
  Mesh mesh;
  bool generated = false;
  if(!read_example_input(argc, argv, mesh, generated)) return 2;
  std::cout << (generated ? "generated: 8-per-side cube, side band glued with a shift of 1" : argv[1]) << "\n";
  const double angle = argc > 2 ? std::atof(argv[2]) : 60.;

  // 1. Feature edges as a Surface_mesh property: the optimizer updates it in place (edges
  //    glued by a collapse keep the flag) and the handle stays valid.
  auto is_feature = mesh.add_property_map<Edge_index, bool>("e:feature", false).first;
  PMP::detect_sharp_edges(mesh, angle, is_feature);
  std::vector<K::Segment_3> feature_lines;
  for(Edge_index e : mesh.edges())
    if(is_feature[e])
      feature_lines.emplace_back(mesh.point(source(e, mesh)), mesh.point(target(e, mesh)));
  std::cout << "  " << feature_lines.size() << " feature edges (dihedral angle > " << angle << " degrees)\n";
  const auto valences = QMS::singular_valences(mesh);

  // 2. Optimize.
  const QMS::Base_complex_optimization_report r =
    QMS::optimize_base_complex(mesh, QMS::parameters::edge_is_feature_map(is_feature));

  // 3. The report: the plain base complex (the paper's figure) and the one that also cuts
  //    along the features.
  std::cout << "  quads              " << r.input.faces << " -> " << r.output.faces << "\n"
            << "  patches            " << r.input.base_complex.number_of_patches << " -> "
            << r.output.base_complex.number_of_patches << "\n"
            << "  with features      " << r.input.base_complex_with_features.number_of_patches << " -> "
            << r.output.base_complex_with_features.number_of_patches << "\n"
            << "  feature edges      " << r.input.base_complex_with_features.number_of_feature_edges << " -> "
            << r.output.base_complex_with_features.number_of_feature_edges << " ("
            << r.output.base_complex_with_features.number_of_feature_edges_off_separatrices
            << " off separatrices)\n"
            << "  q-helices          " << r.input_q_helices << " -> " << r.output_q_helices << "\n"
            << "  singular vertices  " << r.input.singular_vertices << " -> " << r.output.singular_vertices << "\n"
            << "  " << r.operations << " operations, " << r.candidates_evaluated << " candidates, "
            << r.seconds << " s\n";

  // 4. Check: singularities kept, no more patches, feature edges still on the feature lines.
  double drift = 0;
  for(Edge_index e : mesh.edges()) {
    if(!is_feature[e]) continue;
    for(auto v : {source(e, mesh), target(e, mesh)}) {
      double d = (std::numeric_limits<double>::max)();
      for(const auto& s : feature_lines) d = (std::min)(d, CGAL::squared_distance(mesh.point(v), s));
      drift = (std::max)(drift, std::sqrt(d));
    }
  }
  std::cout << "  feature drift      " << drift / QMS::bounding_box_diagonal(mesh) << " of the diagonal\n";
  const bool ok = QMS::singular_valences(mesh) == valences && CGAL::is_valid_polygon_mesh(mesh)
                  && CGAL::is_quad_mesh(mesh)
                  && r.output.base_complex_with_features.number_of_patches
                       <= r.input.base_complex_with_features.number_of_patches
                  && drift <= 1e-6 * QMS::bounding_box_diagonal(mesh);
  std::cout << (ok ? "OK" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
