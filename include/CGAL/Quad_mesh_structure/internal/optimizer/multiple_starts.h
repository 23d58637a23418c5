// Several independent greedy starts, on the threads, the best one kept: each start has its
// own seed, the winner is run again on the user's mesh with the user's maps and visitor, so
// the result does not depend on the number of threads.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_MULTIPLE_STARTS_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_MULTIPLE_STARTS_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_report.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_stop.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/uniform_refinement_run.h>
#include <CGAL/Quad_mesh_structure/internal/parallel_tasks.h>
#include <CGAL/Quad_mesh_structure/parameters.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <system_error>
#include <thread>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// The user's visitor for the repetition of the winning start (several starts): with
// `stop_forwarded` false its stop is not asked (it stopped the starts already; the repetition
// ends where the winner did, by its number of operators).
template <class Inner>
struct Start_replay_visitor : Refined_figures_visitor<Inner>
{
  bool stop_forwarded = true;
  bool stop_requested() { return stop_forwarded && this->inner->stop_requested(); }
};

// A start's visitor (several starts): it stops when the caller, who polls the user's visitor
// and the clock, says so, and counts the operators applied, so that the repetition of the
// winner on pm can stop after the same one.
struct Start_stop_visitor : Base_complex_optimization_visitor_base
{
  const std::atomic<int>* stop = nullptr; // 0: go on; 1: time limit; 2: the user's visitor
  std::size_t applied = 0;
  template <class GPOperator>
  void on_operator_applied(const GPOperator&, const Base_complex_optimization_candidate&) { ++applied; }
  bool stop_requested() { return stop->load() != 0; }
};

// optimize_base_complex() with `number_of_starts` of at least 2.
template <class Point, class NamedParameters>
Base_complex_optimization_report optimize_with_starts(CGAL::Surface_mesh<Point>& pm, const NamedParameters& np)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const unsigned starts = choose_parameter(get_parameter(np, internal_np::number_of_starts), 1u);
  const std::uint32_t seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  CGAL::Real_timer total;
  total.start();
  const double time_limit = choose_parameter(get_parameter(np, internal_np::time_limit),
                                             std::numeric_limits<double>::infinity());
  Base_complex_optimization_visitor_base default_visitor;
  auto&& user_visitor =
    choose_parameter(CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);
  check_and_collect_garbage(pm);
  const std::size_t threads =
    (std::max)(1u, unsigned(choose_parameter(get_parameter(np, internal_np::number_of_threads), 1u)));
  // The starts run on copies with the user's flags as plain flags (the user's maps and visitor
  // are pm's; they follow the winner's run on pm below, which repeats the winning start).
  std::vector<char> feature, constrained;
  user_flags(pm, np, feature, constrained);
  auto start_seed = [seed](unsigned k) { return k == 0 ? seed : seed + std::uint32_t(k) * 0x9e3779b9u; };
  std::vector<Base_complex_optimization_report> reports(starts);
  // The starts' stop: set by this thread, which polls the user's visitor and the clock while
  // the starts run (the visitor is only ever called on the calling thread).
  std::atomic<int> stop(0);
  std::vector<Start_stop_visitor> start_visitors(starts);
  for(auto& v : start_visitors) v.stop = &stop;
  auto run_starts = [&]() {
  run_parallel_tasks(starts, threads, [&](std::size_t k, std::size_t) {
    Mesh copy = pm;
    std::vector<char> start_feature = feature, start_constrained = constrained; // (written back by the run)
    constexpr bool user_points =
      !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::vertex_point_t>::value;
    auto start_np = parameters::edge_is_feature_map(Flag_map<Edge_index>{&start_feature},
                      parameters::number_of_starts(1u, parameters::number_of_threads(1u,
                        parameters::time_limit(std::numeric_limits<double>::infinity(), // (the poll's)
                        np.vertex_is_constrained_map(Flag_map<Vertex_index>{&start_constrained})
                          .random_seed(start_seed(unsigned(k))).visitor(std::ref(start_visitors[k]))))));
    if constexpr(user_points) {
      auto user_vpm = get_parameter(np, CGAL::internal_np::vertex_point);
      for(Vertex_index v : copy.vertices()) copy.point(v) = get(user_vpm, v);
      reports[k] = optimize_single_start(copy, start_np.vertex_point_map(get(CGAL::vertex_point, copy)));
    } else {
      reports[k] = optimize_single_start(copy, start_np);
    }
  });
  };
  constexpr bool stoppable =
    !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::visitor_t>::value ||
    !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::time_limit_t>::value;
  if constexpr(stoppable) {
    auto poll = [&]() {
      if(stop.load() != 0) return;
      if(total.time() >= time_limit) stop = 1;
      else if(user_visitor.stop_requested()) stop = 2;
    };
    poll(); // once before the starts: a limit of 0 or a stop asked already holds from their first boundary
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::exception_ptr error;
    std::thread worker;
    try {
      worker = std::thread([&]() {
        try { run_starts(); } catch(...) { error = std::current_exception(); }
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
        finished.notify_all();
      });
    } catch(const std::system_error&) { // no thread: the starts run here, asked only before
      run_starts();
      done = true;
    }
    std::exception_ptr poll_error;
    std::unique_lock<std::mutex> lock(mutex);
    while(!done) {
      if(stop.load() == 0) {
        lock.unlock();
        try {
          poll();
        } catch(...) { // the visitor aborts: the starts stop, then its exception propagates
          poll_error = std::current_exception();
          stop = 2;
        }
        lock.lock();
      }
      finished.wait_for(lock, std::chrono::milliseconds(10), [&]() { return done; });
    }
    lock.unlock();
    if(worker.joinable()) worker.join();
    if(poll_error) std::rethrow_exception(poll_error);
    if(error) std::rethrow_exception(error);
  } else {
    run_starts();
  }
  std::size_t best = 0;
  for(std::size_t k = 1; k < starts; ++k) {
    const auto& a = reports[k].output;
    const auto& b = reports[best].output;
    if(a.base_complex.number_of_patches != b.base_complex.number_of_patches) {
      if(a.base_complex.number_of_patches < b.base_complex.number_of_patches) best = k;
    } else if(a.faces != b.faces) {
      if(a.faces > b.faces) best = k;
    } else if(reports[k].output_fidelity.hausdorff_relative < reports[best].output_fidelity.hausdorff_relative) {
      best = k;
    }
  }
  // The winner again on pm, with the user's maps and visitor, and without the time limit
  // (it repeats work done). Once a stop was asked, the winner is repeated up to its last
  // operator (the run is deterministic up to there) and not stopped again; the report then
  // says what the winner's did.
  const bool asked = stop.load() != 0 || reports[best].stopped_by == "stop_policy";
  Start_replay_visitor<std::remove_reference_t<decltype(user_visitor)> > replay;
  replay.inner = &user_visitor;
  replay.stop_forwarded = !asked;
  const std::size_t max_ops = choose_parameter(get_parameter(np, internal_np::maximum_number_of_operations),
                                               (std::numeric_limits<std::size_t>::max)());
  auto replay_np = parameters::maximum_number_of_operations(asked ? (std::min)(max_ops, start_visitors[best].applied) : max_ops,
      parameters::time_limit(std::numeric_limits<double>::infinity(),
        np.random_seed(start_seed(unsigned(best))).visitor(std::ref(replay))));
  // Once stopped, the repetition ends by the number of operators alone (not by a stop policy
  // that may see other times).
  Base_complex_optimization_report r = asked ? optimize_single_start(pm, parameters::stop_policy(No_stop_policy(), replay_np))
                                             : optimize_single_start(pm, replay_np);
  if(asked) {
    const Base_complex_optimization_report& w = reports[best];
    r.stopped_by = w.stopped_by == "visitor" && stop.load() == 1 ? "time_limit" : w.stopped_by;
    r.reached_maximum_number_of_operations = w.reached_maximum_number_of_operations;
    r.rounds = w.rounds;
    r.candidates_evaluated = w.candidates_evaluated;
    r.helices_without_operator = w.helices_without_operator;
    r.rejections = w.rejections;
    r.rejected_lookahead_paths = w.rejected_lookahead_paths;
  }
  r.starts = starts;
  r.seed = start_seed(unsigned(best));
  return r;
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
