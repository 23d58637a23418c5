// A candidate GP-operator's evaluation: trial-executed, its base-complex patches counted, and
// ranked and tested by the score policy.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_CANDIDATE_EVALUATION_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_CANDIDATE_EVALUATION_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_state.h>
#include <CGAL/Quad_mesh_structure/internal/patch_count.h>

#include <CGAL/Surface_mesh.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class Mesh>
struct Evaluated
{
  GP_operator<Mesh> op;
  Base_complex_optimization_candidate info;
  double score = 0;
  std::shared_ptr<Mesh> child; // the state after `op` (kept for the look-ahead only)
};

// Rolls a pending trial back however the scope is left.
template <class Finder>
struct Rollback_guard
{
  Finder& finder;
  ~Rollback_guard() { finder.rollback(); }
};

// Trial executions that need no search (Base_complex_optimizer::apply_disjoint()).
template <class Mesh>
using Optimizer_trial_executor =
  Gp_trial_executor<Mesh, typename boost::property_map<Mesh, CGAL::vertex_point_t>::type>;

template <class Point, class Score>
class Candidate_evaluation
{
public:
  typedef CGAL::Surface_mesh<Point> Mesh;

  Candidate_evaluation(const Score& score, bool allow_merges, bool check_patch_counts)
    : score_(score), allow_merges_(allow_merges), check_patch_counts_(check_patch_counts) {}

  const Score& score() const { return score_; }
  bool is_improving(const Evaluated<Mesh>& e) const { return score_.is_improving(e.info); }

  void set_figures(Evaluated<Mesh>& e, std::size_t patches, std::size_t faces, std::size_t patches_after,
                   std::size_t removed_faces) const
  {
    e.info.patches_before = patches;
    e.info.faces_before = faces;
    e.info.patches_after = patches_after;
    e.info.removed_faces = removed_faces;
    e.score = score_(e.info);
  }

  // The patches of `m` after `finder`'s pending successful trial (a GP_operator_finder or an
  // Optimizer_trial_executor), incrementally if `layout` (of `m` before the trial) is given.
  template <class Finder>
  std::size_t count_trial(const Mesh& m, const Finder& finder, Patch_counter<Point>& counter,
                          const Patch_layout<Point>* layout, Incremental_patch_counter<Point>& incremental) const
  {
    auto removed = [&](auto x) { return finder.removed_by_trial(x); };
    if(!layout)
      return counter(m, removed);
    const std::size_t n = incremental(*layout, m, finder.last_trial(), removed);
    if(check_patch_counts_) {
      const std::size_t full = counter(m, removed);
      if(full != n)
        throw std::logic_error("incremental patch count " + std::to_string(n) + " differs from the full count " +
                               std::to_string(full));
    }
    return n;
  }

  // Trial-executes `e.op` on `m` (`patches` patches) and fills in its figures and score;
  // false if it does not execute. With `keep_child` it runs on a copy, kept in `e.child`;
  // otherwise in place with `finder`'s undo-logged trial (built on `m`), counted before the
  // rollback: what execute_gp_operator() would do on a copy, without the copy. Touches
  // nothing but its arguments, so lanes run it at once.
  bool evaluate_on(Mesh& m, std::size_t patches, Evaluated<Mesh>& e, bool keep_child, GP_operator_finder<Mesh>& finder,
                   Patch_counter<Point>& counter, const Patch_layout<Point>* layout,
                   Incremental_patch_counter<Point>& incremental) const
  {
    GP_execution_result r;
    std::size_t patches_after = 0;
    std::shared_ptr<Mesh> trial;
    if(keep_child) {
      trial = std::make_shared<Mesh>(m);
      r = execute_gp_operator(*trial, e.op, optimizer_gp_parameters(*trial, allow_merges_));
      if(r)
        patches_after = counter(*trial);
    } else {
      r = finder.trial(e.op.steps, long(e.op.predicted_removed_faces), true);
      if(r) {
        Rollback_guard<GP_operator_finder<Mesh> > guard{finder};
        patches_after = count_trial(m, finder, counter, layout, incremental);
      }
    }
    if(r) {
      set_figures(e, patches, m.number_of_faces(), patches_after, r.removed_faces);
      if(keep_child) {
        trial->collect_garbage();
        e.child = trial;
      }
    }
    return bool(r);
  }

private:
  Score score_;
  bool allow_merges_;
  bool check_patch_counts_;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
