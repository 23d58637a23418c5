// The quad-loop reduction (issue 28, item 2): the invariants it promises on real meshes after
// helix removal (valid all-quad mesh, Euler characteristic, the singular vertices and their
// valences, no feature edge collapsed, never more patches, the bounds checked whole and
// independently), a synthetic mesh where one known loop must go, and bad input.
// Included by test_optimizer_modes.cpp (one translation unit for the optimizer's modes).
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/collapse_quad_loops.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>

#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/boost/graph/helpers.h>

#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_test::K;
using qms_test::Mesh;
typedef K::Point_3 Point;
typedef Mesh::Property_map<Mesh::Edge_index, bool> Edge_flags;

namespace quad_loop_tests {

// The surface of a union of grid cells (x cells with boundaries xs, ...), one quad per cell
// side between a filled and an empty cell, faces outwards.
template <class Filled>
void make_voxel_surface(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
                        const Filled& filled, Mesh& m)
{
  const long nx = long(xs.size()) - 1, ny = long(ys.size()) - 1, nz = long(zs.size()) - 1;
  auto in = [&](long i, long j, long k) {
    return i >= 0 && j >= 0 && k >= 0 && i < nx && j < ny && k < nz && filled(i, j, k);
  };
  std::vector<std::array<double, 3> > pts;
  std::vector<std::array<std::size_t, 4> > quads;
  std::map<std::tuple<long, long, long>, std::size_t> index;
  auto v = [&](long i, long j, long k) {
    auto it = index.find(std::make_tuple(i, j, k));
    if(it != index.end()) return it->second;
    index.emplace(std::make_tuple(i, j, k), pts.size());
    pts.push_back({xs[std::size_t(i)], ys[std::size_t(j)], zs[std::size_t(k)]});
    return pts.size() - 1;
  };
  for(long i = 0; i < nx; ++i)
    for(long j = 0; j < ny; ++j)
      for(long k = 0; k < nz; ++k) {
        if(!in(i, j, k)) continue;
        if(!in(i + 1, j, k)) quads.push_back({v(i + 1, j, k), v(i + 1, j + 1, k), v(i + 1, j + 1, k + 1), v(i + 1, j, k + 1)});
        if(!in(i - 1, j, k)) quads.push_back({v(i, j, k), v(i, j, k + 1), v(i, j + 1, k + 1), v(i, j + 1, k)});
        if(!in(i, j + 1, k)) quads.push_back({v(i, j + 1, k), v(i, j + 1, k + 1), v(i + 1, j + 1, k + 1), v(i + 1, j + 1, k)});
        if(!in(i, j - 1, k)) quads.push_back({v(i, j, k), v(i + 1, j, k), v(i + 1, j, k + 1), v(i, j, k + 1)});
        if(!in(i, j, k + 1)) quads.push_back({v(i, j, k + 1), v(i + 1, j, k + 1), v(i + 1, j + 1, k + 1), v(i, j + 1, k + 1)});
        if(!in(i, j, k - 1)) quads.push_back({v(i, j, k), v(i, j + 1, k), v(i + 1, j + 1, k), v(i + 1, j, k)});
      }
  QMS::internal::soup_to_mesh(pts, quads, m);
}

// A 6 x 5 x 2 box with two cube bumps on its top, in x cells 1 and 3 and y cells 1 and 3; x
// cell 2 between them is 0.02 wide. Each bump's valence-5 base corners start separatrix rings
// around the box, at the sides of the thin cell: the quad loop through that cell (14 quads,
// 14 edges of length 0.02) holds thin patches, and its collapse, moving two valence-5 corners
// of each bump by 0.02, joins the two rings into one.
void make_two_bumps(Mesh& m)
{
  const std::vector<double> xs = {0, 1, 2, 2.02, 3.02, 4.02, 5.02}, ys = {0, 1, 2, 3, 4, 5}, zs = {0, 1, 2, 3};
  make_voxel_surface(xs, ys, zs, [](long i, long j, long k) {
    return k < 2 || (i == 1 && j == 1) || (i == 3 && j == 3);
  }, m);
}

std::size_t short_edges(const Mesh& m, double length)
{
  std::size_t n = 0;
  for(auto e : m.edges())
    n += std::sqrt(CGAL::squared_distance(m.point(m.source(m.halfedge(e))), m.point(m.target(m.halfedge(e))))) < length;
  return n;
}

// The report's figures, for failure messages.
std::string describe(const QMS::Quad_loop_reduction_report& r)
{
  const auto& x = r.refused;
  std::ostringstream os;
  os << r.collapses << " collapses, " << r.patches_before << " -> " << r.patches_after << " patches, stopped by "
     << r.stopped_by << "; " << r.poly_chords << " closed poly-chords, refused: feature edge " << x.feature_edge
     << ", singularity merge " << x.singularity_merge << ", singular onto feature " << x.singular_onto_feature
     << ", not executable " << x.not_executable << ", not improving " << x.not_improving << ", face ratio "
     << x.face_ratio << ", folded " << x.folded_quads << ", size growth " << x.size_growth << ", Hausdorff "
     << x.hausdorff_distance << ", invariants " << x.invariants;
  return os.str();
}

std::size_t patches(const Mesh& m) { return QMS::compute_quad_mesh_statistics(m).base_complex.number_of_patches; }

std::size_t feature_edges(const Mesh& m, Edge_flags efm)
{
  std::size_t n = 0;
  for(auto e : m.edges()) n += efm[e] ? 1 : 0;
  return n;
}

// Singular vertices with an incident feature edge.
std::size_t singular_on_features(const Mesh& m, Edge_flags efm)
{
  std::size_t n = 0;
  for(auto v : m.vertices()) {
    if(!QMS::is_singular_vertex(v, m)) continue;
    bool on = false;
    for(auto h : CGAL::halfedges_around_target(v, m)) on = on || efm[m.edge(h)];
    n += on ? 1 : 0;
  }
  return n;
}

// The invariants of the mode, checked on `after` against `before` (the mesh it was given) and
// `input` (the original input of the optimization), independently of its own checks.
void expect_invariants(const Mesh& input, const Mesh& before, Edge_flags before_features, const Mesh& after,
                       Edge_flags after_features, const QMS::Quad_loop_reduction_report& r)
{
  ASSERT_TRUE(QMS::check_quad_mesh(after)) << QMS::check_quad_mesh(after).message;
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(after));
  EXPECT_EQ(QMS::compute_quad_mesh_statistics(after).euler_characteristic,
            QMS::compute_quad_mesh_statistics(before).euler_characteristic);
  EXPECT_EQ(QMS::singular_valences(after), QMS::singular_valences(before)) << "the singular vertices and valences";
  EXPECT_EQ(feature_edges(after, after_features), feature_edges(before, before_features)) << "a feature edge collapsed";
  EXPECT_EQ(singular_on_features(after, after_features), singular_on_features(before, before_features))
    << "a singular vertex moved onto a feature line";
  EXPECT_LE(patches(after), patches(before));
  EXPECT_EQ(patches(after), r.patches_after);
  EXPECT_EQ(after.number_of_faces(), r.faces_after);
  EXPECT_EQ(before.number_of_faces() - after.number_of_faces() == 0, r.collapses == 0);
  // The bounds, measured whole against the input.
  const QMS::Fidelity_reference<Point> reference(input);
  const QMS::Quad_mesh_fidelity f = QMS::compute_quad_mesh_fidelity(reference, after);
  EXPECT_LE(f.folded_quads, reference.folded_quads());
  EXPECT_LE(f.size_growth_max, 4.0);
  EXPECT_LE(f.hausdorff_relative, 0.01);
  EXPECT_GE(double(after.number_of_faces()), 0.7 * double(input.number_of_faces()) - 1e-9);
  EXPECT_NEAR(f.hausdorff_relative, r.fidelity_after.hausdorff_relative, 1e-12);
}

// Helix removal with default parameters, then the loop mode on its output against the input.
void helix_removal_then_loops(const std::string& name, double feature_angle)
{
  Mesh m;
  ASSERT_TRUE(qms_test::read_shared_mesh(name, m));
  Edge_flags efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  if(feature_angle > 0) CGAL::Polygon_mesh_processing::detect_sharp_edges(m, feature_angle, efm);
  const Mesh input = m; // (with its own copy of the flags)
  const Edge_flags input_features = input.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
  QMS::optimize_base_complex(m, QMS::parameters::edge_is_feature_map(efm));
  const Mesh helix_removed = m;
  const Edge_flags helix_features = helix_removed.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
  const auto r = QMS::collapse_quad_loops(m, QMS::parameters::edge_is_feature_map(efm,
                   QMS::parameters::reference_mesh(input, QMS::parameters::reference_edge_is_feature_map(input_features))));
  EXPECT_EQ(r.defect, QMS::Mesh_defect::none) << r.message;
  EXPECT_EQ(r.patches_before, patches(helix_removed));
  EXPECT_EQ(r.refused.invariants, 0u);
  expect_invariants(input, helix_removed, helix_features, m, efm, r);
  std::cout << name << ": " << r.faces_before << " -> " << r.faces_after << " quads, " << describe(r) << "\n";
}

} // namespace quad_loop_tests
using namespace quad_loop_tests;

TEST(QuadLoopReduction, TheLoopBetweenTwoMisalignedBumpsIsCollapsed)
{
  Mesh m;
  make_two_bumps(m);
  ASSERT_TRUE(QMS::check_quad_mesh(m));
  ASSERT_EQ(short_edges(m, 0.05), 14u);
  Edge_flags efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  const Mesh input = m; // (with its own copy of the flags)
  const Edge_flags input_features = input.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
  // Without smoothing: the box's creases are no features here (the loop crosses two), and
  // smoothing would round them off beyond the distance bound.
  const auto r = QMS::collapse_quad_loops(m, QMS::parameters::edge_is_feature_map(efm,
                   QMS::parameters::number_of_smoothing_iterations(0u)));
  EXPECT_EQ(r.defect, QMS::Mesh_defect::none);
  EXPECT_GE(r.collapses, 1u) << describe(r);
  EXPECT_EQ(short_edges(m, 0.05), 0u) << "the thin loop is still there";
  EXPECT_LT(r.patches_after, r.patches_before);
  EXPECT_EQ(r.patches_before, patches(input));
  expect_invariants(input, input, input_features, m, efm, r);
}

// The optimizer's named parameter collapse_quad_loops(true): helix removal, then the same
// reduction against the input; without it the report has no reduction.
TEST(QuadLoopReduction, TheOptimizerRunsItWhenAsked)
{
  Mesh m;
  make_two_bumps(m);
  Mesh plain = m;
  const auto without = QMS::optimize_base_complex(plain, QMS::parameters::number_of_smoothing_iterations(0u));
  EXPECT_FALSE(without.quad_loop_reduction);
  EXPECT_EQ(without.quad_loops_collapsed, 0u);
  const auto r = QMS::optimize_base_complex(m, QMS::parameters::collapse_quad_loops(true,
                   QMS::parameters::number_of_smoothing_iterations(0u)));
  EXPECT_TRUE(r.quad_loop_reduction);
  EXPECT_GE(r.quad_loops_collapsed, 1u);
  EXPECT_EQ(short_edges(m, 0.05), 0u) << "the thin loop is still there";
  EXPECT_EQ(r.patches_before_quad_loops, without.output.base_complex.number_of_patches);
  EXPECT_LT(r.output.base_complex.number_of_patches, r.patches_before_quad_loops);
  EXPECT_EQ(r.output.base_complex.number_of_patches, patches(m));
  EXPECT_EQ(r.output.faces, m.number_of_faces());
  EXPECT_LE(r.output_fidelity.hausdorff_relative, 0.01);
}

TEST(QuadLoopReduction, ALoopAcrossFeatureEdgesStays)
{
  // With the box's creases as features, the thin loop crosses two of them (its edges on the
  // top edges of the front and back): it must not be collapsed.
  Mesh m;
  make_two_bumps(m);
  Edge_flags efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  CGAL::Polygon_mesh_processing::detect_sharp_edges(m, 40., efm);
  const Mesh input = m;
  const Edge_flags input_features = input.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
  const auto r = QMS::collapse_quad_loops(m, QMS::parameters::edge_is_feature_map(efm));
  EXPECT_EQ(short_edges(m, 0.05), 14u);
  EXPECT_GE(r.refused.feature_edge, 1u);
  expect_invariants(input, input, input_features, m, efm, r);
}

TEST(QuadLoopReduction, InternalEntryGivesThePublicResult)
{
  Mesh a, b;
  make_two_bumps(a);
  b = a;
  const Mesh input = a;
  const auto np = QMS::parameters::number_of_smoothing_iterations(0u);
  const auto ra = QMS::collapse_quad_loops(a, QMS::parameters::reference_mesh(input, np));
  const QMS::Fidelity_reference<Point> fref(input);
  const QMS::Smoothing_reference<Point> sref(input, CGAL::Constant_property_map<Mesh::Edge_index, bool>(false));
  const auto rb = QMS::internal::collapse_quad_loops_within(b, fref, sref, std::size_t(std::ceil(0.7 * input.number_of_faces())), np);
  EXPECT_EQ(ra.collapses, 1u);
  EXPECT_EQ(ra.collapses, rb.collapses);
  ASSERT_EQ(a.number_of_vertices(), b.number_of_vertices());
  for(auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v));
}

TEST(QuadLoopReduction, TheQuadFloorHolds)
{
  Mesh m;
  make_two_bumps(m);
  const std::size_t n = m.number_of_faces();
  const auto r = QMS::collapse_quad_loops(m, QMS::parameters::minimum_number_of_faces(n - 13,
                   QMS::parameters::number_of_smoothing_iterations(0u)));
  EXPECT_EQ(r.collapses, 0u);
  EXPECT_GE(r.refused.face_ratio, 1u);
  EXPECT_EQ(m.number_of_faces(), n);
}

TEST(QuadLoopReduction, BadInputIsReportedAndLeftAlone)
{
  Mesh tri;
  const auto a = tri.add_vertex(Point(0, 0, 0)), b = tri.add_vertex(Point(1, 0, 0)), c = tri.add_vertex(Point(0, 1, 0));
  tri.add_face(a, b, c);
  const auto r = QMS::collapse_quad_loops(tri);
  EXPECT_EQ(r.defect, QMS::Mesh_defect::non_quad_face);
  EXPECT_EQ(r.stopped_by, "invalid_input");
  EXPECT_EQ(tri.number_of_faces(), 1u);
  Mesh empty;
  EXPECT_EQ(QMS::collapse_quad_loops(empty).defect, QMS::Mesh_defect::empty_mesh);
  Mesh cube, bad_reference;
  QMS::make_quad_cube(3, cube);
  const std::size_t faces = cube.number_of_faces();
  const auto rr = QMS::collapse_quad_loops(cube, QMS::parameters::reference_mesh(bad_reference));
  EXPECT_EQ(rr.defect, QMS::Mesh_defect::empty_mesh);
  EXPECT_EQ(cube.number_of_faces(), faces);
  Mesh nan_cube = cube;
  nan_cube.point(*nan_cube.vertices().begin()) = Point(std::nan(""), 0, 0);
  EXPECT_EQ(QMS::collapse_quad_loops(nan_cube).defect, QMS::Mesh_defect::non_finite_coordinate);
}

TEST(QuadLoopReduction, IsDeterministic)
{
  Mesh a, b;
  ASSERT_TRUE(qms_test::read_shared_mesh("duck_miq8_qex_267q.obj", a));
  b = a;
  const auto ra = QMS::collapse_quad_loops(a);
  const auto rb = QMS::collapse_quad_loops(b);
  EXPECT_EQ(ra.collapses, rb.collapses);
  ASSERT_EQ(a.number_of_vertices(), b.number_of_vertices());
  for(auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v));
}

TEST(QuadLoopReduction, InvariantsAfterHelixRemovalOnFandiskWithFeatures) { helix_removal_then_loops("fandisk_qex_897q.obj", 40.); }
TEST(QuadLoopReduction, InvariantsAfterHelixRemovalOnDrillhole) { helix_removal_then_loops("drillhole_1948q.off", 0.); }
TEST(QuadLoopReduction, InvariantsAfterHelixRemovalOnFertility) { helix_removal_then_loops("fertility_3357q.off", 0.); }

// On fertility's input one loop goes (with smoothing and every bound): the invariants hold
// where collapses happen on a real mesh.
TEST(QuadLoopReduction, InvariantsWhereALoopGoesOnFertility)
{
  Mesh m;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", m));
  Edge_flags efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  const Mesh input = m;
  const Edge_flags input_features = input.property_map<Mesh::Edge_index, bool>("e:is_feature").first;
  const auto r = QMS::collapse_quad_loops(m, QMS::parameters::edge_is_feature_map(efm));
  EXPECT_GE(r.collapses, 1u) << describe(r);
  EXPECT_LT(r.patches_after, r.patches_before);
  expect_invariants(input, input, input_features, m, efm, r);
}
