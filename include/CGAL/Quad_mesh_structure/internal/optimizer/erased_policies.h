// The score, the filter and the visitor as the search's parts see them: behind one call each,
// so that the heavy parts (the optimizer's round, the look-ahead, the candidate check) are
// compiled once per point type, whatever the user's policies and visitor are. A call through
// std::function costs nothing next to the trial execution it ranks or the copy it checks.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_ERASED_POLICIES_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_ERASED_POLICIES_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/Fidelity_bounds_filter.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>

#include <functional>
#include <memory>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// A model of BaseComplexOptimizationScore holding one copy of the user's (called on the threads).
struct Erased_score
{
  template <class Score>
  explicit Erased_score(const Score& s)
  {
    auto copy = std::make_shared<const Score>(s);
    rank_ = [copy](const Base_complex_optimization_candidate& c) { return double((*copy)(c)); };
    improving_ = [copy](const Base_complex_optimization_candidate& c) { return bool(copy->is_improving(c)); };
  }
  double operator()(const Base_complex_optimization_candidate& c) const { return rank_(c); }
  bool is_improving(const Base_complex_optimization_candidate& c) const { return improving_(c); }

private:
  std::function<double(const Base_complex_optimization_candidate&)> rank_;
  std::function<bool(const Base_complex_optimization_candidate&)> improving_;
};

// A model of BaseComplexOptimizationFilter holding the user's (called on the calling thread).
template <class Mesh>
struct Erased_filter
{
  template <class Filter>
  explicit Erased_filter(const Filter& f)
    : accept_([f](const Base_complex_optimization_check<Mesh>& c) { return bool(f(c)); }) {}
  bool operator()(const Base_complex_optimization_check<Mesh>& c) const { return accept_(c); }

private:
  std::function<bool(const Base_complex_optimization_check<Mesh>&)> accept_;
};

// The callbacks of the user's visitor that the optimizer's round makes.
template <class Mesh>
struct Round_visitor
{
  template <class Visitor>
  explicit Round_visitor(Visitor& v)
    : helices_detected_([&v](const Q_helix_detection_result<Mesh>& d) { v.on_helices_detected(d); }),
      helix_selected_([&v](const Q_helix<Mesh>& h) { v.on_helix_selected(h); }),
      operator_rejected_([&v](const GP_operator<Mesh>& o, const Base_complex_optimization_candidate& c) {
        v.on_operator_rejected(o, c);
      }) {}
  void on_helices_detected(const Q_helix_detection_result<Mesh>& d) { helices_detected_(d); }
  void on_helix_selected(const Q_helix<Mesh>& h) { helix_selected_(h); }
  void on_operator_rejected(const GP_operator<Mesh>& o, const Base_complex_optimization_candidate& c)
  {
    operator_rejected_(o, c);
  }

private:
  std::function<void(const Q_helix_detection_result<Mesh>&)> helices_detected_;
  std::function<void(const Q_helix<Mesh>&)> helix_selected_;
  std::function<void(const GP_operator<Mesh>&, const Base_complex_optimization_candidate&)> operator_rejected_;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
