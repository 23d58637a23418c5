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

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// A model of BaseComplexOptimizationScore holding the user's (called on the threads).
struct Erased_score
{
  std::function<double(const Base_complex_optimization_candidate&)> rank;
  std::function<bool(const Base_complex_optimization_candidate&)> improving;

  template <class Score>
  explicit Erased_score(const Score& s)
    : rank([s](const Base_complex_optimization_candidate& c) { return double(s(c)); }),
      improving([s](const Base_complex_optimization_candidate& c) { return bool(s.is_improving(c)); }) {}
  double operator()(const Base_complex_optimization_candidate& c) const { return rank(c); }
  bool is_improving(const Base_complex_optimization_candidate& c) const { return improving(c); }
};

// A model of BaseComplexOptimizationFilter holding the user's (called on the calling thread).
template <class Mesh>
struct Erased_filter
{
  std::function<bool(const Base_complex_optimization_check<Mesh>&)> accept;

  template <class Filter>
  explicit Erased_filter(const Filter& f)
    : accept([f](const Base_complex_optimization_check<Mesh>& c) { return bool(f(c)); }) {}
  bool operator()(const Base_complex_optimization_check<Mesh>& c) const { return accept(c); }
};

// The callbacks of the user's visitor that the optimizer's round makes.
template <class Mesh>
struct Round_visitor
{
  std::function<void(const Q_helix_detection_result<Mesh>&)> helices_detected;
  std::function<void(const Q_helix<Mesh>&)> helix_selected;
  std::function<void(const GP_operator<Mesh>&, const Base_complex_optimization_candidate&)> operator_rejected;

  template <class Visitor>
  explicit Round_visitor(Visitor& v)
    : helices_detected([&v](const Q_helix_detection_result<Mesh>& d) { v.on_helices_detected(d); }),
      helix_selected([&v](const Q_helix<Mesh>& h) { v.on_helix_selected(h); }),
      operator_rejected([&v](const GP_operator<Mesh>& o, const Base_complex_optimization_candidate& c) {
        v.on_operator_rejected(o, c);
      }) {}
  void on_helices_detected(const Q_helix_detection_result<Mesh>& d) { helices_detected(d); }
  void on_helix_selected(const Q_helix<Mesh>& h) { helix_selected(h); }
  void on_operator_rejected(const GP_operator<Mesh>& o, const Base_complex_optimization_candidate& c)
  {
    operator_rejected(o, c);
  }
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
