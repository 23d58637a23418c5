// The optimizer's policies (issue 27): a user's score, acceptance filter and stop policy,
// passed as named parameters, change what it does; each test also runs the defaults, so that
// it fails if a policy were ignored.
// Included by test_optimizer_modes.cpp after optimizer_stop_tests.h (whose off_text() it uses): one
// translation unit for the optimizer's instantiations.
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_stop.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/Fidelity_bounds_filter.h>
#include <CGAL/Quad_mesh_structure/Patch_gain_score.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/boost/graph/IO/OFF.h>

#include <sstream>
#include <string>

namespace {

namespace QMSP = CGAL::Quad_mesh_structure;

// The improving candidates that remove the most quads first (the default takes the most
// patches per quad): improving ones always rank above the others, which end a round's search.
struct Largest_removal_first_score
{
  QMSP::Patch_gain_score test;
  double operator()(const QMSP::Base_complex_optimization_candidate& c) const
  {
    return test.is_improving(c) ? 1. + double(c.removed_faces) : 0.;
  }
  bool is_improving(const QMSP::Base_complex_optimization_candidate& c) const { return test.is_improving(c); }
};

// The bounds, and at most `max_removed` quads removed per operator.
struct Small_operator_filter
{
  std::size_t max_removed = 0;
  QMSP::Fidelity_bounds_filter bounds;
  template <class M>
  bool operator()(const QMSP::Base_complex_optimization_check<M>& c) const
  {
    return bounds(c) && c.candidate.removed_faces <= max_removed && c.after.number_of_faces() + max_removed >= c.before.number_of_faces();
  }
};

// Stops after `k` operators.
struct Stop_after_operations
{
  std::size_t k = 0;
  bool operator()(const QMSP::Base_complex_optimization_stop_state& s) const { return s.operations >= k; }
};

// The largest number of quads an applied operator removed.
struct Largest_removal_visitor : QMSP::Base_complex_optimization_visitor_base
{
  std::size_t largest = 0, applied = 0;
  template <class GPOperator>
  void on_operator_applied(const GPOperator&, const QMSP::Base_complex_optimization_candidate& c)
  {
    ++applied;
    largest = (std::max)(largest, c.removed_faces);
  }
};

// Fertility and the default's first operator on it (in `by_default`, with its visitor `vd`).
void first_default_operator_on_fertility(qms_test::Mesh& input, qms_test::Mesh& by_default, Largest_removal_visitor& vd)
{
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  by_default = input;
  QMSP::optimize_base_complex(by_default, QMSP::parameters::maximum_number_of_operations(std::size_t(1),
                                            CGAL::parameters::visitor(std::ref(vd))));
  ASSERT_EQ(vd.applied, 1u);
}

} // namespace

TEST(OptimizerPolicies, ScoreChangesWhichOperatorIsApplied)
{
  qms_test::Mesh input, by_default;
  Largest_removal_visitor vd, vl;
  ASSERT_NO_FATAL_FAILURE(first_default_operator_on_fertility(input, by_default, vd));
  qms_test::Mesh largest = input;
  const auto r = QMSP::optimize_base_complex(largest, QMSP::parameters::maximum_number_of_operations(std::size_t(1),
                                                        QMSP::parameters::candidate_score(Largest_removal_first_score(),
                                                          CGAL::parameters::visitor(std::ref(vl)))));
  ASSERT_EQ(vl.applied, 1u);
  EXPECT_GT(vl.largest, vd.largest) << "the score took an operator removing more quads than the default's";
  EXPECT_LT(r.output.base_complex.number_of_patches, r.input.base_complex.number_of_patches);
  EXPECT_LE(r.output_fidelity.hausdorff_relative, 0.01);
  EXPECT_EQ(QMSP::singular_valences(largest), QMSP::singular_valences(input));
}

TEST(OptimizerPolicies, FilterWrappingTheBoundsRefusesWhatTheDefaultTakes)
{
  qms_test::Mesh input, by_default;
  Largest_removal_visitor vd, vf;
  ASSERT_NO_FATAL_FAILURE(first_default_operator_on_fertility(input, by_default, vd));
  qms_test::Mesh filtered = input;
  ASSERT_GT(vd.largest, 0u) << "the default's first operator removes quads";
  Small_operator_filter filter; // refuses the default's first choice, which is within the bounds
  filter.max_removed = vd.largest - 1;
  const auto r = QMSP::optimize_base_complex(filtered, QMSP::parameters::maximum_number_of_operations(std::size_t(1),
                                                         QMSP::parameters::acceptance_filter(filter,
                                                           CGAL::parameters::visitor(std::ref(vf)))));
  EXPECT_GE(r.rejections[0], 1u) << "candidates within the bounds were refused by the filter alone";
  if(vf.applied > 0) EXPECT_LE(vf.largest, filter.max_removed);
  EXPECT_NE(off_text(filtered), off_text(by_default));
  EXPECT_LE(r.output_fidelity.hausdorff_relative, 0.01) << "the wrapped bounds still hold";
  EXPECT_EQ(QMSP::singular_valences(filtered), QMSP::singular_valences(input));
}

TEST(OptimizerPolicies, StopPolicyEndsTheRunAsTheOperatorBudgetWould)
{
  qms_test::Mesh input;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", input));
  for(unsigned starts : {1u, 2u}) {
    qms_test::Mesh budget = input, stopped = input;
    const auto b = QMSP::optimize_base_complex(budget, QMSP::parameters::maximum_number_of_operations(std::size_t(3),
                                                         QMSP::parameters::number_of_starts(starts)));
    Stop_after_operations stop;
    stop.k = 3;
    const auto s = QMSP::optimize_base_complex(stopped, QMSP::parameters::stop_policy(stop,
                                                          QMSP::parameters::number_of_starts(starts)));
    EXPECT_EQ(s.stopped_by, "stop_policy") << starts << " starts";
    EXPECT_EQ(s.operations, 3u) << starts << " starts";
    EXPECT_EQ(b.stopped_by, "maximum_number_of_operations");
    EXPECT_EQ(off_text(stopped), off_text(budget)) << starts << " starts";
    EXPECT_EQ(s.output.base_complex.number_of_patches, b.output.base_complex.number_of_patches);
  }
}
