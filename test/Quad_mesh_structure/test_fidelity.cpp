// The fidelity figures the optimizer's bounds are stated in (issue 26): the fold rule, the
// quad area and local size, and the two-sided Hausdorff distance, on cases whose answer is
// known, and the bounds on the optimizer's output.
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>

#include <array>
#include <cmath>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_test::K;
using qms_test::Mesh;
typedef K::Point_3 Point;

TEST(FidelityRule, FoldedQuadsAreThoseWithANonPositiveCorner)
{
  const std::array<Point, 4> square = {Point(0, 0, 0), Point(1, 0, 0), Point(1, 1, 0), Point(0, 1, 0)};
  EXPECT_FALSE(QMS::internal::is_folded_quad(square));
  // A bow-tie (two corners swapped) and a degenerate corner (a repeated point) are folded.
  const std::array<Point, 4> bowtie = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(1, 1, 0)};
  EXPECT_TRUE(QMS::internal::is_folded_quad(bowtie));
  const std::array<Point, 4> degenerate = {Point(0, 0, 0), Point(1, 0, 0), Point(1, 0, 0), Point(0, 1, 0)};
  EXPECT_TRUE(QMS::internal::is_folded_quad(degenerate));
  // A dart (one reflex corner) is folded too: its reflex corner's cross product opposes the sum.
  const std::array<Point, 4> dart = {Point(0, 0, 0), Point(2, 0, 0), Point(0.5, 0.5, 0), Point(0, 2, 0)};
  EXPECT_TRUE(QMS::internal::is_folded_quad(dart));
  EXPECT_DOUBLE_EQ(QMS::internal::quad_area(square), 1.0);
}

TEST(FidelityRule, UnchangedMeshHasGrowthAtMostOneAndNoDistance)
{
  Mesh m;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", m));
  const QMS::Fidelity_reference<Point> reference(m);
  const QMS::Quad_mesh_fidelity f = QMS::compute_quad_mesh_fidelity(reference, m);
  EXPECT_EQ(f.folded_quads, reference.folded_quads());
  EXPECT_LE(f.size_growth_max, 1.0 + 1e-12);
  EXPECT_LT(f.hausdorff_relative, 1e-12);
}

// A translated copy: every point is exactly |t| from the other surface where the surface is
// flat across the translation; on a closed cube moved along its axis the distance is |t|.
TEST(FidelityRule, HausdorffOfATranslatedCubeIsTheTranslation)
{
  Mesh cube;
  QMS::make_quad_cube(6, cube);
  Mesh moved = cube;
  const double t = 0.02;
  for(auto v : moved.vertices()) moved.point(v) = moved.point(v) + K::Vector_3(t, 0, 0);
  const QMS::Fidelity_reference<Point> reference(cube);
  const QMS::Quad_mesh_fidelity f = QMS::compute_quad_mesh_fidelity(reference, moved);
  EXPECT_NEAR(f.hausdorff_relative * reference.diagonal(), t, 1e-9);
  EXPECT_EQ(f.folded_quads, 0u);
}

// Doubling every quad's area (a cube scaled by sqrt 2 about its centre) gives growth 2 on
// every quad; the median input area is the floor of the local area.
TEST(FidelityRule, SizeGrowthOfAScaledCube)
{
  Mesh cube;
  QMS::make_quad_cube(6, cube);
  Mesh big = cube;
  const double s = std::sqrt(2.0);
  for(auto v : big.vertices()) big.point(v) = CGAL::ORIGIN + (big.point(v) - CGAL::ORIGIN) * s;
  const QMS::Fidelity_reference<Point> reference(cube);
  const QMS::Quad_mesh_fidelity f = QMS::compute_quad_mesh_fidelity(reference, big);
  EXPECT_NEAR(f.size_growth_max, 2.0, 1e-9);
  EXPECT_NEAR(f.size_growth_p99, 2.0, 1e-9);
}

// The bounds are enforced with their defaults and can be set: a tighter distance bound gives
// a result within it, and --unbounded semantics (respect_fidelity_bounds(false)) may leave them.
TEST(FidelityBounds, TighterDistanceBoundIsHonoured)
{
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("bunny_qex_2071q.obj", input));
  const QMS::Fidelity_reference<Point> reference(input);
  for(double bound : {0.004, 0.01}) {
    Mesh m = input;
    const auto r = QMS::optimize_base_complex(m, QMS::parameters::maximum_hausdorff_distance(bound));
    const QMS::Quad_mesh_fidelity f = QMS::compute_quad_mesh_fidelity(reference, m);
    EXPECT_LE(f.hausdorff_relative, bound) << bound;
    EXPECT_LE(f.size_growth_max, 4.0) << bound;
    EXPECT_LE(f.folded_quads, reference.folded_quads()) << bound;
    EXPECT_GE(double(m.number_of_faces()), 0.7 * double(input.number_of_faces()));
    EXPECT_LT(r.output.base_complex.number_of_patches, r.input.base_complex.number_of_patches) << bound;
    std::cout << "  bunny, Hausdorff bound " << bound << ": " << r.output.faces << " quads, "
              << r.output.base_complex.number_of_patches << " patches, Hausdorff " << f.hausdorff_relative
              << ", growth " << f.size_growth_max << ", stopped by " << r.stopped_by << std::endl;
  }
  Mesh m = input;
  const auto r = QMS::optimize_base_complex(m, QMS::parameters::respect_fidelity_bounds(false));
  EXPECT_EQ(r.rejections[1] + r.rejections[2] + r.rejections[3] + r.rejections[4], 0u);
  EXPECT_LT(double(m.number_of_faces()), 0.7 * double(input.number_of_faces()))
    << "unbounded, the optimizer deletes more than 30 % of the bunny's quads (it did before the bounds)";
}

TEST(FidelityBounds, MinimumFaceRatioAndMinimumFacesReplaceEachOther)
{
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  Mesh a = input;
  const auto ra = QMS::optimize_base_complex(a, QMS::parameters::minimum_face_ratio(0.9));
  EXPECT_GE(double(a.number_of_faces()), 0.9 * 3357);
  Mesh b = input;
  const auto rb = QMS::optimize_base_complex(b, QMS::parameters::minimum_number_of_faces(std::size_t(3000)));
  EXPECT_GE(b.number_of_faces(), 3000u);
  EXPECT_LT(rb.output.base_complex.number_of_patches, rb.input.base_complex.number_of_patches);
  (void)ra;
}

// Several starts: the first has the user's seed, so the best of them has at most the patches
// of the one-start run; the result does not depend on the number of threads.
TEST(FidelityBounds, SeveralStartsKeepTheBestAndAreDeterministic)
{
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  auto np = [](unsigned starts, unsigned threads) {
    return QMS::parameters::number_of_starts(starts, QMS::parameters::number_of_threads(threads,
             QMS::parameters::maximum_number_of_operations(std::size_t(8), CGAL::parameters::random_seed(5))));
  };
  Mesh one = input, a = input, b = input;
  const auto r1 = QMS::optimize_base_complex(one, np(1, 2));
  const auto ra = QMS::optimize_base_complex(a, np(3, 1));
  const auto rb = QMS::optimize_base_complex(b, np(3, 2));
  EXPECT_LE(ra.output.base_complex.number_of_patches, r1.output.base_complex.number_of_patches);
  EXPECT_EQ(ra.starts, 3u);
  EXPECT_EQ(ra.seed, rb.seed);
  ASSERT_EQ(a.number_of_vertices(), b.number_of_vertices());
  ASSERT_EQ(a.number_of_faces(), b.number_of_faces());
  for(auto v : a.vertices()) ASSERT_EQ(a.point(v), b.point(v));
  std::cout << "  fertility, 8 operators, seed 5: one start " << r1.output.base_complex.number_of_patches
            << " patches, three starts " << ra.output.base_complex.number_of_patches << " (seed " << ra.seed << ")\n";
}
