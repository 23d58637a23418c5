// One greedy run of optimize_base_complex() on the mesh itself (no coarsening, one start):
// its state and its steps, each a method; the loop that calls them is in
// optimize_base_complex.h.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_OPTIMIZATION_RUN_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_OPTIMIZATION_RUN_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_report.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_stop.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/Fidelity_bounds_filter.h>
#include <CGAL/Quad_mesh_structure/Patch_gain_score.h>
#include <CGAL/Quad_mesh_structure/check_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/internal/fidelity_monitor.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/base_complex_optimizer.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/candidate_check.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/erased_policies.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/lookahead.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_settings.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_state.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/stop_rule.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// The optimizer's input check (Invalid_quad_mesh before anything changes), then the garbage
// collection every later step assumes.
template <class Point>
void check_and_collect_garbage(CGAL::Surface_mesh<Point>& pm)
{
  const Mesh_check c = check_quad_mesh(pm);
  if(!c)
    throw Invalid_quad_mesh(c.defect, "optimize_base_complex: " + c.message);
  if(pm.has_garbage())
    pm.collect_garbage();
}

// The stop policy and the visitor a run takes from its named parameters (the score and the
// filter are held erased).
template <class NamedParameters>
struct Run_policies
{
  typedef std::decay_t<decltype(CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(std::declval<const NamedParameters&>(), internal_np::stop_policy),
    No_stop_policy()))> Stop;
  typedef std::remove_reference_t<decltype(CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter_reference(std::declval<const NamedParameters&>(), CGAL::internal_np::visitor),
    std::declval<Base_complex_optimization_visitor_base&>()))> Visitor;
};

template <class Point, class NamedParameters>
class Optimization_run
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef Base_complex_optimization_report Report;
  typedef Run_policies<NamedParameters> Policies;
  typedef typename Policies::Visitor Visitor;
  // The search's parts see the policies and the visitor through erased_policies.h.
  typedef Erased_score Score;
  typedef Erased_filter<Mesh> Filter;
  typedef Base_complex_optimizer<Point, Round_visitor<Mesh>, Score, Report> Optimizer;
  typedef Stop_rule<typename Policies::Stop, Visitor> Stop;

public:
  static constexpr std::size_t none = Optimizer::npos;

  // Reads the parameters and saves the input; `pm` is checked already.
  Optimization_run(Mesh& pm, const NamedParameters& np, const CGAL::Real_timer& total)
    : pm_(pm), np_(np), total_(total),
      smoothing_(choose(internal_np::number_of_smoothing_iterations, 2u)),
      seed_(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::random_seed), 0u)),
      visitor_(CGAL::parameters::choose_parameter(
        CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor_)),
      round_visitor_(visitor_),
      own_(pm, np), input_snapshot_(pm),
      stop_(choose(internal_np::maximum_number_of_operations, (std::numeric_limits<std::size_t>::max)()),
            choose(internal_np::time_limit, std::numeric_limits<double>::infinity()),
            choose(internal_np::stop_policy, No_stop_policy()), visitor_)
  {
    own_.add_flags(np);
    report_.seed = seed_;
  }

  // The figures of the input, the reference surfaces and the search's parts.
  void start()
  {
    report_.input = compute_quad_mesh_statistics(pm_, parameters::edge_is_feature_map(own_.features()));
    patches_ = best_patches_ = report_.input.base_complex.number_of_patches;
    report_.trajectory.push_back({0, pm_.number_of_faces(), patches_});
    input_faces_ = pm_.number_of_faces();
    settings_.allow_merges = choose(internal_np::allow_singularity_merges, false);
    settings_.seed = seed_;
    settings_.minimum_faces = minimum_faces_of(np_, input_faces_);
    settings_.threads = (std::max)(std::size_t(1), std::size_t(choose(internal_np::number_of_threads, 1u)));
    settings_.stop = [this]() { return stop_(stop_state()) != nullptr; };
    optimizer_.reset(new Optimizer(settings_, Score(choose(internal_np::candidate_score,
                                                           Patch_gain_score(choose(internal_np::face_loss_weight, 0.0)))),
                                   round_visitor_, report_));
    smoothing_reference_.reset(new Smoothing_reference<Point>(input_snapshot_, own_.features()));
    // The bounds (on by default): every candidate chosen is executed on a copy of the mesh
    // and smoothed around its path there, and applied only if that copy is still within
    // them, measured on the region it changed.
    bounds_ = fidelity_bounds_of<Point>(np_);
    fidelity_reference_.reset(new Fidelity_reference<Point>(input_snapshot_));
    monitor_.reset(new Fidelity_monitor<Point>(*fidelity_reference_, bounds_, pm_));
    check_.reset(new Candidate_check<Point, Filter>(pm_, *smoothing_reference_, *monitor_, smoothing_, settings_.threads,
                                                    settings_.allow_merges,
                                                    Filter(choose(internal_np::acceptance_filter, Fidelity_bounds_filter())),
                                                    report_.seconds_smoothing));
  }

  // Whether the stop rule ends the run at this operator boundary; if so, the last helix
  // detection for the report.
  bool stop_requested()
  {
    const char* cause = stop_(stop_state());
    if(!cause) return false;
    const Q_helix_detection_result<Mesh> detection = detect_q_helices(pm_);
    visitor_.on_helices_detected(detection);
    count_round(detection);
    report_.reached_maximum_number_of_operations =
      std::string(cause) == "maximum_number_of_operations" && !detection.helices.empty();
    stopped_by_ = cause;
    return true;
  }

  // Detects the helices, searches their corrections, and returns the best improving candidate
  // the filter accepts (or `none`).
  std::size_t choose_operator()
  {
    check_->start_round();
    const std::size_t floor_before = optimizer_->face_floor_rejections();
    const std::size_t chosen = optimizer_->round(pm_, patches_, report_.operations, seed_, detection_,
                                                 [this](const auto& candidates) { return (*check_)(candidates); });
    last_round_floor_ = optimizer_->face_floor_rejections() - floor_before;
    for(std::size_t b = 1; b < 5; ++b) report_.rejections[b] += check_->round_rejections()[b];
    report_.rejections[0] += check_->round_rejections()[0];
    report_.rejections[std::size_t(Fidelity_bound::face_ratio)] += last_round_floor_;
    count_round(detection_);
    return chosen;
  }

  // Applies candidate `chosen` with the smoothing checked with it; on large meshes, more
  // operators away from it. False if it did not execute (it cannot differ from its check).
  bool apply_operator(std::size_t chosen)
  {
    if(!optimizer_->apply(pm_, chosen))
      return false;
    const GP_operator<Mesh> op = optimizer_->candidate(chosen).op;
    const Base_complex_optimization_candidate info = optimizer_->candidate(chosen).info;
    optimizer_->collect_garbage(pm_);
    applied(op, info);
    optimizer_->apply_disjoint(pm_, patches_, report_.operations,
                               [this](const auto& o, const auto& c) { applied(o, c); },
                               [this](const auto& candidates) { return (*check_)(candidates); });
    return true;
  }

  // Stuck: a chain of lossless operators through worse states to one with fewer patches than
  // the best, applied and smoothed; false if there is none (or the input is too large to
  // look) or the result is outside the bounds.
  bool look_ahead()
  {
    if(input_faces_ >= settings_.lookahead_below_faces)
      return false;
    Lookahead<Point, Score, Report> lookahead(settings_, optimizer_->evaluation(), report_, optimizer_->patch_counter());
    std::vector<Evaluated<Mesh> > path;
    std::shared_ptr<Mesh> found;
    std::size_t nodes = 0;
    visited_.insert(lookahead.signature(patches_, pm_, detection_));
    if(!lookahead.search(pm_, patches_, best_patches_, settings_.lookahead_depth, visited_, nodes, path, found))
      return false;
    // Replay the path on pm: every operator was found on the garbage-collected state the
    // one before it left, which the replay reproduces index for index.
    if(best_operations_ == report_.operations && !path.empty())
      best_copy_.reset(new Mesh(pm_));
    for(const auto& step : path) {
      if(!execute_gp_operator(pm_, step.op, optimizer_gp_parameters(pm_, settings_.allow_merges)))
        throw std::logic_error("optimize_base_complex: a look-ahead operator did not replay");
      pm_.collect_garbage();
      ++report_.operations;
      patches_ = step.info.patches_after;
      report_.trajectory.push_back({report_.operations, pm_.number_of_faces(), patches_});
      visitor_.on_operator_applied(step.op, step.info);
    }
    optimizer_->clear_pool(); // the replay renumbered the mesh
    CGAL::Real_timer t;
    t.start();
    if(smoothing_ > 0)
      smooth_tangentially(pm_, *smoothing_reference_, Candidate_check<Point, Filter>::smoothing_parameters(pm_, smoothing_));
    // The path was not checked step by step: the whole mesh is, and the search stops
    // here (the best state is returned) if it left the bounds.
    if(bounds_.enabled) {
      const Quad_mesh_fidelity f = whole_check();
      t.stop();
      report_.seconds_smoothing += t.time();
      if(!monitor_->within(f)) {
        ++report_.rejected_lookahead_paths;
        return false;
      }
      monitor_->restart(pm_);
    }
    return true;
  }

  // The round's progress to the visitor; the best state so far.
  void end_round()
  {
    Base_complex_optimization_progress progress;
    progress.round = report_.rounds;
    progress.operations = report_.operations;
    progress.faces = pm_.number_of_faces();
    progress.patches = patches_;
    progress.q_helices = detection_.helices.size();
    if(patches_ < best_patches_) {
      best_copy_.reset(); // pm is the best state
      best_patches_ = patches_;
      best_operations_ = report_.operations;
    }
    progress.best_patches = best_patches_;
    progress.seconds = total_.time();
    visitor_.on_progress(progress);
  }

  // Why the search ended; back to the best state; the final smoothing everywhere and the
  // whole check; the output's figures.
  void finish()
  {
    // The stop rule's cause, or else the bound that refused the last round's improving
    // candidates most often, or nothing improving left.
    report_.stopped_by = stopped_by_ ? stopped_by_ : "no_improving_operator";
    if(!stopped_by_) {
      std::array<std::size_t, 5> last = check_->round_rejections();
      last[std::size_t(Fidelity_bound::face_ratio)] = last_round_floor_;
      std::size_t most = 0;
      for(std::size_t b = 1; b < last.size(); ++b)
        if(last[b] > most) { most = last[b]; report_.stopped_by = fidelity_bound_name(Fidelity_bound(b)); }
    }
    if(best_operations_ != report_.operations) {
      if(!best_copy_)
        throw std::logic_error("optimize_base_complex: the best state was not kept");
      restore_in_place(pm_, *best_copy_);
      report_.operations = best_operations_;
      while(!report_.trajectory.empty() && report_.trajectory.back().operations > best_operations_)
        report_.trajectory.pop_back();
    }
    CGAL::Real_timer timer;
    timer.start();
    if(smoothing_ > 0 && report_.operations > 0) {
      // The final relaxation everywhere, kept only if the whole mesh is still within the
      // bounds; otherwise the state before it, and if even that fails (the region checks
      // sample less densely), the input.
      std::unique_ptr<Mesh> unsmoothed(bounds_.enabled ? new Mesh(pm_) : nullptr);
      smooth_tangentially(pm_, *smoothing_reference_, Candidate_check<Point, Filter>::smoothing_parameters(pm_, 2 * smoothing_));
      report_.output_fidelity = whole_check();
      if(unsmoothed && !monitor_->within(report_.output_fidelity)) {
        restore_in_place(pm_, *unsmoothed);
        report_.output_fidelity = whole_check();
        if(!monitor_->within(report_.output_fidelity)) {
          restore_in_place(pm_, input_snapshot_);
          report_.operations = 0;
          report_.trajectory.resize(1);
          report_.stopped_by = "final_check";
          report_.output_fidelity = whole_check();
        }
      }
    } else {
      report_.output_fidelity = whole_check();
    }
    report_.input_fidelity = size_figures(*fidelity_reference_, input_snapshot_);
    timer.stop();
    report_.seconds_smoothing += timer.time();
    report_.output = compute_quad_mesh_statistics(pm_, parameters::edge_is_feature_map(own_.features()));
    report_.output_q_helices = detect_q_helices(pm_).helices.size();
    own_.put_features();
  }

  // After an exception: `pm` exactly as it was, the user's maps too.
  void restore_input()
  {
    restore_in_place(pm_, input_snapshot_); // pm's points now hold the user's input positions
    own_.give_back();                       // and go back to where they came from
  }

  // The report, once the optimizer's own maps are gone.
  Report report()
  {
    own_.give_back();
    report_.seconds = total_.time();
    return report_;
  }

private:
  template <class Tag, class Default>
  auto choose(Tag tag, const Default& d) const
  {
    return CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np_, tag), d);
  }
  Base_complex_optimization_stop_state stop_state() const
  {
    Base_complex_optimization_stop_state s;
    s.rounds = report_.rounds;
    s.operations = report_.operations;
    s.faces = pm_.number_of_faces();
    s.patches = patches_;
    s.input_faces = input_snapshot_.number_of_faces();
    s.input_patches = report_.input.base_complex.number_of_patches;
    s.seconds = total_.time();
    return s;
  }
  void count_round(const Q_helix_detection_result<Mesh>& detection)
  {
    if(report_.rounds == 0)
      report_.input_q_helices = detection.helices.size();
    report_.output_q_helices = detection.helices.size();
    ++report_.rounds;
  }
  // After an accepted operator was applied (garbage collected).
  void applied(const GP_operator<Mesh>& o, const Base_complex_optimization_candidate& c)
  {
    check_->take_accepted();
    ++report_.operations;
    patches_ = c.patches_after;
    report_.trajectory.push_back({report_.operations, pm_.number_of_faces(), patches_});
    visitor_.on_operator_applied(o, c);
  }
  Quad_mesh_fidelity whole_check() const
  {
    return compute_quad_mesh_fidelity(*fidelity_reference_, pm_, 1. / 400, settings_.threads > 1);
  }

  Mesh& pm_;
  const NamedParameters& np_;
  const CGAL::Real_timer& total_;
  const unsigned int smoothing_;
  const std::uint32_t seed_;
  Base_complex_optimization_visitor_base default_visitor_;
  Visitor& visitor_;
  Round_visitor<Mesh> round_visitor_;
  Own_property_maps<Point, NamedParameters> own_;
  const Mesh input_snapshot_;
  Stop stop_;
  Report report_;
  Optimizer_settings settings_;
  std::unique_ptr<Optimizer> optimizer_;
  std::unique_ptr<Smoothing_reference<Point> > smoothing_reference_;
  typename Fidelity_monitor<Point>::Bounds bounds_;
  std::unique_ptr<Fidelity_reference<Point> > fidelity_reference_;
  std::unique_ptr<Fidelity_monitor<Point> > monitor_;
  std::unique_ptr<Candidate_check<Point, Filter> > check_;
  std::size_t patches_ = 0, best_patches_ = 0, best_operations_ = 0, input_faces_ = 0;
  std::unique_ptr<Mesh> best_copy_; // the best state, when pm may leave it (a look-ahead path)
  std::set<std::vector<long> > visited_; // states the look-ahead went through
  Q_helix_detection_result<Mesh> detection_; // of the last round
  std::size_t last_round_floor_ = 0;
  const char* stopped_by_ = nullptr;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
