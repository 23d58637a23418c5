// The acceptance check of improving candidates: each is executed on a copy of the mesh and
// smoothed around its path there, the fidelity bounds are measured on the region it changed,
// and the acceptance filter decides. The copy of the accepted one then gives the mesh its
// smoothed positions, so the applied operator is exactly the one checked.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_CANDIDATE_CHECK_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_CANDIDATE_CHECK_H

#include <CGAL/Quad_mesh_structure/Fidelity_bounds_filter.h>
#include <CGAL/Quad_mesh_structure/internal/fidelity_monitor.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/candidate_evaluation.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/disjoint_operators.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_state.h>
#include <CGAL/Quad_mesh_structure/internal/parallel_tasks.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class Point, class Filter>
class Candidate_check
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Fidelity_monitor<Point>::Verdict Verdict;

public:
  Candidate_check(Mesh& pm, const Smoothing_reference<Point>& reference, Fidelity_monitor<Point>& monitor,
                  unsigned int smoothing, std::size_t threads, bool allow_merges, const Filter& filter,
                  double& seconds)
    : pm_(pm), reference_(reference), monitor_(monitor), smoothing_(smoothing), threads_(threads),
      allow_merges_(allow_merges), filter_(filter), seconds_(seconds) {}

  // The local smoothing's parameters on `m` (a copy of the mesh or the mesh itself).
  static auto smoothing_parameters(Mesh& m, unsigned int iterations)
  {
    return parameters::edge_is_feature_map(optimizer_features(m),
             CGAL::parameters::vertex_is_constrained_map(optimizer_constrained(m)).number_of_iterations(iterations));
  }

  // The position of the first of `candidates` (in the order they would be tried one by one)
  // the filter accepts, or npos; they are checked at once on the threads.
  std::size_t operator()(const std::vector<const Evaluated<Mesh>*>& candidates)
  {
    CGAL::Real_timer t;
    t.start();
    std::vector<Checked> checked(candidates.size());
    run_parallel_tasks(candidates.size(), threads_,
                       [&](std::size_t k, std::size_t) { check_one(candidates[k]->op, checked[k]); });
    t.stop();
    seconds_ += t.time();
    for(std::size_t k = 0; k < candidates.size(); ++k) {
      if(!checked[k].executed) continue;
      const Verdict& v = checked[k].verdict;
      const Base_complex_optimization_check<Mesh> c{candidates[k]->op, candidates[k]->info, pm_, *checked[k].mesh,
                                                    v ? nullptr : fidelity_bound_name(v.failed)};
      if(!filter_(c)) {
        ++round_rejections_[std::size_t(v.failed)]; // (index 0: refused by the filter within the bounds)
        continue;
      }
      accepted_ = std::move(checked[k].mesh);
      accepted_verdict_ = std::move(checked[k].verdict);
      return k;
    }
    return (std::numeric_limits<std::size_t>::max)();
  }

  // After the accepted operator was applied to the mesh (and its garbage collected, as on
  // the copy): the mesh takes the copy's smoothed positions, the monitor its figures.
  void take_accepted()
  {
    if(!accepted_ || !same_connectivity(pm_, *accepted_))
      throw std::logic_error("optimize_base_complex: the applied operator differs from the accepted one");
    auto uid = Fidelity_monitor<Point>::uids(pm_), accepted_uid = Fidelity_monitor<Point>::uids(*accepted_);
    for(auto v : pm_.vertices()) pm_.point(v) = accepted_->point(v);
    for(auto f : pm_.faces()) uid[f] = accepted_uid[f];
    if(accepted_verdict_)
      monitor_.commit(accepted_verdict_);
    else
      monitor_.restart(pm_); // a filter took a candidate outside the bounds: measured afresh
    accepted_.reset();
  }

  // Candidates refused this round, by Fidelity_bound.
  void start_round() { round_rejections_.fill(0); }
  const std::array<std::size_t, 5>& round_rejections() const { return round_rejections_; }

private:
  struct Checked
  {
    std::unique_ptr<Mesh> mesh;
    Verdict verdict;
    bool executed = false;
  };
  // One candidate's check, touching nothing shared (several run at once).
  void check_one(const GP_operator<Mesh>& op, Checked& c) const
  {
    std::vector<char> region(pm_.num_vertices(), 0);
    block_around(pm_, op, region);
    grow_vertex_flags(pm_, region, 2);
    c.mesh.reset(new Mesh(pm_));
    c.executed = bool(execute_gp_operator(*c.mesh, op, optimizer_gp_parameters(*c.mesh, allow_merges_)));
    if(!c.executed) return; // (cannot differ from its trial execution; kept as a guard)
    std::vector<char> region_after = collect_garbage_keeping_flags(*c.mesh, region);
    if(smoothing_ > 0)
      smooth_tangentially_some(*c.mesh, reference_, smoothing_parameters(*c.mesh, smoothing_), &region_after);
    c.verdict = monitor_.check(pm_, region, *c.mesh, region_after);
  }

  Mesh& pm_;
  const Smoothing_reference<Point>& reference_;
  Fidelity_monitor<Point>& monitor_;
  unsigned int smoothing_;
  std::size_t threads_;
  bool allow_merges_;
  Filter filter_;
  double& seconds_;
  std::unique_ptr<Mesh> accepted_; // the copy of the last accepted candidate
  Verdict accepted_verdict_;
  std::array<std::size_t, 5> round_rejections_{};
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
