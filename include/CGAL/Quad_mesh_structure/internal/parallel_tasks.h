// Independent tasks on a few threads (std::thread), for the optimizer's helix searches and
// candidate evaluations. Each task writes only its own result slot, so the results, merged
// in task order afterwards, do not depend on the number of threads or their timing.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_PARALLEL_TASKS_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_PARALLEL_TASKS_H

#include <atomic>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// Runs task(i, lane) for i in [0, n) on `lanes` threads (the calling one is lane 0), each
// thread taking the next task as it becomes free. The first exception thrown by a task is
// rethrown here once every thread has stopped; the tasks not started by then are skipped.
template <class Task>
void run_parallel_tasks(std::size_t n, std::size_t lanes, const Task& task)
{
  if(lanes <= 1 || n <= 1) {
    for(std::size_t i = 0; i < n; ++i) task(i, std::size_t(0));
    return;
  }
  if(lanes > n) lanes = n;
  std::atomic<std::size_t> next(0);
  std::vector<std::exception_ptr> errors(lanes);
  auto work = [&](std::size_t lane) {
    try {
      for(std::size_t i = next++; i < n; i = next++) task(i, lane);
    } catch(...) {
      errors[lane] = std::current_exception();
      next = n; // the others stop after their current task
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(lanes - 1);
  try {
    for(std::size_t lane = 1; lane < lanes; ++lane) threads.emplace_back(work, lane);
  } catch(...) { // no thread for this lane: the ones started and this one do the work
  }
  work(0);
  for(auto& t : threads) t.join();
  for(const auto& e : errors)
    if(e) std::rethrow_exception(e);
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
