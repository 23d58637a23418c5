// The stop rule: every way a run ends before no improving operator is left goes through it,
// asked at every operator boundary: the operator budget, the time limit, the user's stop
// policy and the visitor's request. Once it has said stop (but for the budget, which is
// asked afresh), it keeps saying it.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_STOP_RULE_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_STOP_RULE_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_stop.h>

#include <cstddef>
#include <type_traits>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class StopPolicy, class Visitor>
class Stop_rule
{
public:
  Stop_rule(std::size_t maximum_operations, double time_limit, const StopPolicy& policy, Visitor& visitor)
    : maximum_operations_(maximum_operations), time_limit_(time_limit), policy_(policy), visitor_(visitor) {}

  // nullptr to go on, otherwise why the run ends here (the report's `stopped_by`).
  const char* operator()(const Base_complex_optimization_stop_state& s)
  {
    if(s.operations >= maximum_operations_) return "maximum_number_of_operations";
    if(!cause_) {
      if(s.seconds >= time_limit_) cause_ = "time_limit";
      else if(policy_(s)) cause_ = "stop_policy";
      else if(visitor_.stop_requested()) cause_ = "visitor";
    }
    return cause_;
  }

private:
  std::size_t maximum_operations_;
  double time_limit_;
  StopPolicy policy_;
  Visitor& visitor_;
  const char* cause_ = nullptr;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
