// Stopping the optimizer (issue 30): a visitor's stop_requested() and the time_limit named
// parameter end a run at an operator boundary with the best state so far, finished as usual:
// a valid all-quad mesh within the fidelity bounds, with the stop reason in the report. Both
// with one start and with several (number_of_starts).
// Included by test_optimizer_modes.cpp: one translation unit for these modes, since each
// instantiation of the optimizer costs minutes of compilation under the sanitizers.
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/boost/graph/IO/OFF.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>

#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_test::K;
using qms_test::Mesh;
typedef QMS::Base_complex_optimization_report Report;

namespace {

// Asks to stop once `k` operators were applied, and counts what it heard.
struct Stop_after_visitor : QMS::Base_complex_optimization_visitor_base
{
  std::size_t k = 0, applied = 0, polls = 0, detections = 0;
  std::set<std::size_t> rounds_with_operators;
  bool asked = false;
  template <class Detection>
  void on_helices_detected(const Detection&) { ++detections; }
  template <class GPOperator>
  void on_operator_applied(const GPOperator&, const QMS::Base_complex_optimization_candidate&)
  {
    ++applied;
    rounds_with_operators.insert(detections);
    if(asked) ADD_FAILURE() << "an operator was applied after the stop was asked";
  }
  bool stop_requested()
  {
    ++polls;
    if(applied >= k) asked = true;
    return asked;
  }
};

// Never asks to stop: the stoppable code paths with the results of the plain ones.
struct Never_stop_visitor : QMS::Base_complex_optimization_visitor_base
{
  std::size_t polls = 0;
  bool stop_requested() { ++polls; return false; }
};

std::string off_text(const Mesh& m)
{
  std::ostringstream os;
  os.precision(17);
  CGAL::IO::write_OFF(os, m);
  return os.str();
}

// The result is a valid all-quad mesh with the input's singularities, within the default
// bounds (measured here, independently of the optimizer's own checks).
void expect_valid_and_within_bounds(const Mesh& input, const Mesh& m, const std::string& what)
{
  const QMS::Mesh_check c = QMS::check_quad_mesh(m);
  EXPECT_TRUE(bool(c)) << what << ": " << c.message;
  EXPECT_EQ(QMS::singular_valences(m), QMS::singular_valences(input)) << what;
  const QMS::Fidelity_reference<K::Point_3> reference(input);
  const QMS::Quad_mesh_fidelity f = QMS::compute_quad_mesh_fidelity(reference, m);
  EXPECT_LE(f.folded_quads, reference.folded_quads()) << what;
  EXPECT_LE(f.size_growth_max, 4.0) << what;
  EXPECT_LE(f.hausdorff_relative, 0.01) << what;
  EXPECT_GE(double(m.number_of_faces()), 0.7 * double(input.number_of_faces())) << what;
}

} // namespace

TEST(OptimizerStop, VisitorStopAfterKOperatorsAppliesExactlyK)
{
  // Fertility: one operator per round, so the stop comes before a round.
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  for(std::size_t k : {std::size_t(1), std::size_t(3)}) {
    SCOPED_TRACE(k);
    Mesh m = input;
    Stop_after_visitor v;
    v.k = k;
    const Report r = QMS::optimize_base_complex(m, CGAL::parameters::visitor(std::ref(v)));
    EXPECT_EQ(v.applied, k);
    EXPECT_EQ(r.operations, k);
    EXPECT_EQ(r.stopped_by, "visitor");
    EXPECT_FALSE(r.reached_maximum_number_of_operations);
    EXPECT_LT(r.output.base_complex.number_of_patches, r.input.base_complex.number_of_patches);
    expect_valid_and_within_bounds(input, m, "fertility");
    // The same run as one bounded by the number of operators (the same operator boundary).
    Mesh bounded = input;
    const Report rb = QMS::optimize_base_complex(bounded, QMS::parameters::maximum_number_of_operations(k));
    EXPECT_EQ(rb.operations, k);
    EXPECT_EQ(off_text(m), off_text(bounded)) << "the visitor's stop differs from maximum_number_of_operations";
    std::cout << "  fertility, stop after " << k << ": " << r.operations << " operators, "
              << r.output.base_complex.number_of_patches << " patches, " << v.polls << " polls, " << r.seconds
              << " s" << std::endl;
  }
}

TEST(OptimizerStop, VisitorStopBetweenTheOperatorsOfARound)
{
  // Dragon (23,157 quads) applies several disjoint operators per round: the stop is asked
  // between them too (asked only before rounds, it would let a round run past the third).
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("dragon_qex_23157q.obj", input));
  Mesh m = input;
  Stop_after_visitor v;
  v.k = 3;
  const Report r = QMS::optimize_base_complex(m, CGAL::parameters::visitor(std::ref(v)));
  EXPECT_EQ(v.applied, 3u);
  EXPECT_EQ(r.operations, 3u);
  EXPECT_LT(v.rounds_with_operators.size(), 3u) << "no round applied two operators: the test would not cover the stop inside a round";
  EXPECT_EQ(r.stopped_by, "visitor");
  EXPECT_LT(r.output.base_complex.number_of_patches, r.input.base_complex.number_of_patches);
  expect_valid_and_within_bounds(input, m, "dragon");
  std::cout << "  dragon, stop after 3: operators in " << v.rounds_with_operators.size() << " rounds, " << r.output.base_complex.number_of_patches
            << " patches, " << r.seconds << " s" << std::endl;
}

TEST(OptimizerStop, TimeLimitZeroStopsAtTheFirstBoundary)
{
  // A shifted-band cube that takes 5 operators (the distance bound lifted, as for every cube).
  Mesh input;
  QMS::make_quad_cube(8, input, 3);
  Mesh m = input;
  Stop_after_visitor v;
  v.k = (std::numeric_limits<std::size_t>::max)(); // counts only
  const Report r = QMS::optimize_base_complex(m, QMS::parameters::time_limit(0.0,
                                                   QMS::parameters::maximum_hausdorff_distance(1.0,
                                                     CGAL::parameters::visitor(std::ref(v)))));
  // The first boundary is before the first round: nothing is applied.
  EXPECT_LE(v.applied, 1u);
  EXPECT_EQ(r.operations, 0u);
  EXPECT_EQ(r.stopped_by, "time_limit");
  EXPECT_EQ(off_text(m), off_text(input)) << "the input, unchanged";
}

TEST(OptimizerStop, TimeLimitEndsALongRunEarlyWithinTheBounds)
{
  // Fertility's whole run applies about 20 operators in over a second (Release; it ends by
  // the quad floor); a tenth of a second stops it long before.
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  Mesh m = input;
  const Report r = QMS::optimize_base_complex(m, QMS::parameters::time_limit(0.1));
  EXPECT_EQ(r.stopped_by, "time_limit");
  expect_valid_and_within_bounds(input, m, "fertility");
  std::cout << "  fertility, 0.1 s limit: " << r.operations << " operators, " << r.seconds << " s" << std::endl;
}

TEST(OptimizerStop, UniformRefinementStopsOnTheCoarseMeshAndIsRefinedBack)
{
  // A subdivided shifted-band cube is optimized on the cube it refines: the user's visitor is
  // asked there, and the stopped result is refined back to the input's size.
  Mesh cube;
  QMS::make_quad_cube(8, cube, 3); // (5 operators to the end)
  Mesh input = cube;
  CGAL::Subdivision_method_3::CatmullClark_subdivision(input, CGAL::parameters::number_of_iterations(1));
  // (The distance bound lifted, as in every test of the shifted-band cubes: the straightened
  // cube lies a few percent of the diagonal from the sheared one.)
  const auto lifted = QMS::parameters::maximum_hausdorff_distance(1.0);
  Mesh whole = input;
  const Report full = QMS::optimize_base_complex(whole, lifted);
  ASSERT_GE(full.operations, 2u) << "the test needs a run of several operators";
  Mesh m = input;
  Stop_after_visitor v;
  v.k = 1;
  const Report r = QMS::optimize_base_complex(m, QMS::parameters::maximum_hausdorff_distance(1.0,
                                                   CGAL::parameters::visitor(std::ref(v))));
  EXPECT_EQ(r.refinement_levels, 1u);
  EXPECT_EQ(v.applied, 1u);
  EXPECT_EQ(r.operations, 1u);
  EXPECT_EQ(r.stopped_by, "visitor");
  EXPECT_EQ(r.output.faces, m.number_of_faces());
  EXPECT_EQ(m.number_of_faces() % 4, 0u) << "refined back";
  EXPECT_GT(r.output.base_complex.number_of_patches, full.output.base_complex.number_of_patches)
    << "stopped before the whole run's end";
  EXPECT_LT(r.output.base_complex.number_of_patches, r.input.base_complex.number_of_patches);
  const QMS::Mesh_check c = QMS::check_quad_mesh(m);
  EXPECT_TRUE(bool(c)) << c.message;
  EXPECT_EQ(QMS::singular_valences(m), QMS::singular_valences(input));
}

TEST(OptimizerStop, SeveralStartsHonourTheVisitorAndTheTimeLimit)
{
  Mesh cube;
  QMS::make_quad_cube(8, cube, 3);
  const auto lifted = QMS::parameters::maximum_hausdorff_distance(1.0);
  {
    Mesh m = cube;
    Stop_after_visitor v;
    v.k = 0; // stop at once
    const Report r = QMS::optimize_base_complex(m, QMS::parameters::number_of_starts(3u,
                                                     QMS::parameters::number_of_threads(2u,
                                                       lifted.visitor(std::ref(v)))));
    EXPECT_EQ(r.starts, 3u);
    EXPECT_EQ(r.operations, 0u);
    EXPECT_EQ(v.applied, 0u);
    EXPECT_EQ(r.stopped_by, "visitor");
    EXPECT_EQ(off_text(m), off_text(cube));
  }
  {
    Mesh m = cube;
    const Report r = QMS::optimize_base_complex(m, QMS::parameters::number_of_starts(3u,
                                                     QMS::parameters::time_limit(0.0, lifted)));
    EXPECT_EQ(r.operations, 0u);
    EXPECT_EQ(r.stopped_by, "time_limit");
    EXPECT_EQ(off_text(m), off_text(cube));
  }
  Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  {
    // Stopped part-way: the winner is repeated on the mesh up to where it stopped, so the
    // result and its report agree whatever the start.
    Mesh m = input;
    Stop_after_visitor v;
    v.k = (std::numeric_limits<std::size_t>::max)();
    const Report r = QMS::optimize_base_complex(m, QMS::parameters::number_of_starts(2u,
                                                     QMS::parameters::time_limit(0.2,
                                                       CGAL::parameters::visitor(std::ref(v)))));
    EXPECT_EQ(r.stopped_by, "time_limit");
    EXPECT_EQ(v.applied, r.operations) << "the repetition on the mesh is the winner's run up to its stop";
    EXPECT_EQ(r.output.faces, m.number_of_faces());
    expect_valid_and_within_bounds(input, m, "fertility, 2 starts, 0.2 s");
    std::cout << "  fertility 2 starts, 0.2 s: " << r.operations << " operators, " << r.seconds << " s" << std::endl;
  }
}

TEST(OptimizerStop, AVisitorThatNeverStopsChangesNothing)
{
  // The stoppable paths (polled starts, the repetition's visitor) give the plain results, on
  // a shifted-band cube that takes 5 operators (distance bound lifted, as for every cube).
  Mesh input;
  QMS::make_quad_cube(8, input, 3);
  for(unsigned starts : {1u, 3u}) {
    SCOPED_TRACE(starts);
    Mesh plain = input, watched = input;
    const Report rp = QMS::optimize_base_complex(plain, QMS::parameters::number_of_starts(starts,
                                                          QMS::parameters::number_of_threads(2u,
                                                            QMS::parameters::maximum_hausdorff_distance(1.0))));
    ASSERT_GE(rp.operations, 2u);
    Never_stop_visitor v;
    const Report rw = QMS::optimize_base_complex(watched, QMS::parameters::number_of_starts(starts,
                                                            QMS::parameters::number_of_threads(2u,
                                                              QMS::parameters::maximum_hausdorff_distance(1.0,
                                                                QMS::parameters::time_limit(1e9,
                                                                  CGAL::parameters::visitor(std::ref(v)))))));
    EXPECT_EQ(off_text(plain), off_text(watched));
    EXPECT_EQ(rp.operations, rw.operations);
    EXPECT_EQ(rp.stopped_by, rw.stopped_by);
    EXPECT_EQ(rp.seed, rw.seed);
    EXPECT_GT(v.polls, 0u);
  }
}
