// The quad-loop reduction of issue 28 (item 2) on the four meshes the issue names: helix
// removal alone (optimize_base_complex() with default parameters), then
// collapse_quad_loops() on its output against the original input. Prints, for both, the
// base-complex patches (without and with features), quads, Hausdorff distance and size
// growth against the input (measured whole, by compute_quad_mesh_fidelity()), and seconds;
// and, for comparison, the loop mode alone on the input.
//   quad_loop_reduction [MESH_DIR]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Real_timer.h>
#include <CGAL/Quad_mesh_structure/collapse_quad_loops.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <cstdio>
#include <string>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef Mesh::Property_map<Mesh::Edge_index, bool> Edge_flags;

namespace {

struct Row
{
  std::size_t patches = 0, patches_with_features = 0, quads = 0, singular = 0;
  double hausdorff = 0, growth = 0, seconds = 0;
};

Row figures(const QMS::Fidelity_reference<K::Point_3>& reference, const Mesh& m, Edge_flags efm, double seconds)
{
  const auto s = QMS::compute_quad_mesh_statistics(m, QMS::parameters::edge_is_feature_map(efm));
  const auto f = QMS::compute_quad_mesh_fidelity(reference, m);
  Row r;
  r.patches = s.base_complex.number_of_patches;
  r.patches_with_features = s.base_complex_with_features.number_of_patches;
  r.quads = s.faces;
  r.singular = s.singular_vertices;
  r.hausdorff = f.hausdorff_relative;
  r.growth = f.size_growth_max;
  r.seconds = seconds;
  return r;
}

void print(const char* what, const Row& r)
{
  std::printf("  %-22s patches %5zu (with features %5zu)  quads %5zu  singular %3zu  Hausdorff %.5f  size growth %.3f  %.2f s\n",
              what, r.patches, r.patches_with_features, r.quads, r.singular, r.hausdorff, r.growth, r.seconds);
}

} // namespace

int main(int argc, char** argv)
{
  const std::string dir = argc > 1 ? argv[1] : QMS_SHARED_MESHES_DIR;
  struct Case { const char* file; double feature_angle; };
  const std::vector<Case> cases = {{"fandisk_qex_897q.obj", 40.}, {"drillhole_1948q.off", 0.},
                                   {"fertility_3357q.off", 0.}, {"joint_quadwild_5477q.obj", 0.}};
  int status = 0;
  for(const Case& c : cases) {
    Mesh m;
    const std::string path = dir + "/" + c.file;
    if(const auto check = QMS::read_quad_mesh(path, m); !check) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), check.message.c_str());
      status = 2;
      continue;
    }
    // The tool's --feature-angle (qms_tools::add_feature_map(): CGAL's detect_sharp_edges()).
    Edge_flags efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
    if(c.feature_angle > 0) CGAL::Polygon_mesh_processing::detect_sharp_edges(m, c.feature_angle, efm);
    const Mesh input = m; // (with its own copy of the flags)
    const Edge_flags input_features = input.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
    const QMS::Fidelity_reference<K::Point_3> reference(input);
    std::printf("%s (%zu quads%s)\n", c.file, input.number_of_faces(), c.feature_angle > 0 ? ", features at 40 degrees" : "");
    print("input", figures(reference, input, input_features, 0));

    CGAL::Real_timer t;
    t.start();
    const auto helix = QMS::optimize_base_complex(m, QMS::parameters::edge_is_feature_map(efm));
    t.stop();
    print("helix removal", figures(reference, m, efm, t.time()));

    t.reset();
    t.start();
    const auto loops = QMS::collapse_quad_loops(m, QMS::parameters::edge_is_feature_map(efm,
                         QMS::parameters::reference_mesh(input, QMS::parameters::reference_edge_is_feature_map(input_features))));
    t.stop();
    print("+ quad-loop reduction", figures(reference, m, efm, t.time()));
    const auto& x = loops.refused;
    std::printf("  %zu collapses in %zu rounds (%zu trials, %zu bound checks), stopped by %s (helix removal: %s)\n"
                "  last round: %zu closed poly-chords; refused: feature edge %zu, singularity merge %zu, singular onto "
                "feature %zu, not executable %zu, not improving %zu, face ratio %zu, folded %zu, size growth %zu, "
                "Hausdorff %zu, invariants %zu\n",
                loops.collapses, loops.rounds, loops.candidates_evaluated, loops.bound_checks, loops.stopped_by.c_str(),
                helix.stopped_by.c_str(), loops.poly_chords, x.feature_edge, x.singularity_merge,
                x.singular_onto_feature, x.not_executable, x.not_improving, x.face_ratio, x.folded_quads, x.size_growth,
                x.hausdorff_distance, x.invariants);
    // For comparison: the loop mode alone on the input, with the whole budget of the bounds.
    Mesh alone = input;
    Edge_flags alone_features = alone.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
    t.reset();
    t.start();
    const auto only = QMS::collapse_quad_loops(alone, QMS::parameters::edge_is_feature_map(alone_features));
    t.stop();
    print("loop reduction alone", figures(reference, alone, alone_features, t.time()));
    std::printf("  %zu collapses, stopped by %s\n", only.collapses, only.stopped_by.c_str());
    std::fflush(stdout);
  }
  return status;
}
