// One start of optimize_base_complex(): if the mesh is a uniform refinement (every quad of a
// coarser mesh split into four), the greedy run works on the coarsest mesh it refines, and
// the result is refined back and relaxed onto the input.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_UNIFORM_REFINEMENT_RUN_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_UNIFORM_REFINEMENT_RUN_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_report.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/internal/fidelity_monitor.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimization_run.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_state.h>
#include <CGAL/Quad_mesh_structure/internal/uniform_refinement.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/property_map.h>

#include <deque>
#include <functional>
#include <limits>
#include <type_traits>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// One greedy run on `pm` itself (optimize_base_complex.h).
template <class Point, class NamedParameters>
Base_complex_optimization_report optimize_one_level(CGAL::Surface_mesh<Point>& pm, const NamedParameters& np);

// A flag per element index, as a readable property map (the coarsening's inputs).
template <class Key>
struct Flag_map
{
  typedef Key key_type;
  typedef bool value_type;
  typedef bool reference;
  typedef boost::read_write_property_map_tag category;
  std::vector<char>* flags = nullptr;
  friend bool get(const Flag_map& m, Key k) { return (*m.flags)[std::size_t(k)] != 0; }
  friend void put(const Flag_map& m, Key k, bool b) { (*m.flags)[std::size_t(k)] = b ? 1 : 0; }
};

// The user's visitor for a run on a coarsened mesh: faces are counted on the refined states
// (times `scale`), as in the report's trajectory; everything else is the coarse mesh's.
template <class Inner>
struct Refined_figures_visitor : Base_complex_optimization_visitor_base
{
  Inner* inner = nullptr;
  std::size_t scale = 1;
  template <class Detection>
  void on_helices_detected(const Detection& d) { inner->on_helices_detected(d); }
  template <class Helix>
  void on_helix_selected(const Helix& h) { inner->on_helix_selected(h); }
  Base_complex_optimization_candidate refined(Base_complex_optimization_candidate c) const
  {
    c.faces_before *= scale;
    c.removed_faces *= scale;
    return c;
  }
  template <class GPOperator>
  void on_operator_rejected(const GPOperator& op, const Base_complex_optimization_candidate& c)
  {
    inner->on_operator_rejected(op, refined(c));
  }
  template <class GPOperator>
  void on_operator_applied(const GPOperator& op, const Base_complex_optimization_candidate& c)
  {
    inner->on_operator_applied(op, refined(c));
  }
  void on_progress(Base_complex_optimization_progress p)
  {
    p.faces *= scale;
    inner->on_progress(p);
  }
  bool stop_requested() { return inner->stop_requested(); }
};

// optimize_base_complex() with one start.
template <class Point, class NamedParameters>
Base_complex_optimization_report optimize_single_start(CGAL::Surface_mesh<Point>& pm, const NamedParameters& np)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  constexpr bool user_points =
    !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::vertex_point_t>::value;
  if constexpr(user_points) {
    return optimize_one_level(pm, np); // (no coarsening with the user's points)
  } else {
    CGAL::Real_timer total;
    total.start();
    check_and_collect_garbage(pm);
    auto user_features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                          CGAL::Constant_property_map<Edge_index, bool>(false));
    const bool coarsen = choose_parameter(get_parameter(np, internal_np::coarsen_uniform_refinements), true);
    const std::size_t min_faces = minimum_faces_of(np, pm.number_of_faces());
    const unsigned int smoothing =
      choose_parameter(get_parameter(np, internal_np::number_of_smoothing_iterations), 2u);

    // The coarsest mesh the input uniformly refines (each level a quarter of the faces).
    std::vector<char> feature, constrained;
    user_flags(pm, np, feature, constrained);
    std::deque<Uniform_coarsening<Point> > levels; // deque: push_back keeps references
    for(const Mesh* fine = &pm; coarsen;) {
      Uniform_coarsening<Point> c;
      if(!coarsen_uniform_refinement(*fine, Flag_map<Edge_index>{&feature},
                                               Flag_map<Vertex_index>{&constrained}, c))
        break;
      feature = c.coarse_feature;
      constrained = c.coarse_constrained;
      levels.push_back(std::move(c));
      fine = &levels.back().coarse;
    }
    Mesh& work = levels.empty() ? pm : levels.back().coarse;
    // Its flags as properties of `work`: they follow every operator.
    auto work_feature = work.template add_property_map<Edge_index, bool>("e:qms_level_feature", false).first;
    auto work_constrained = work.template add_property_map<Vertex_index, bool>("v:qms_level_constrained", false).first;
    for(Edge_index e : work.edges()) work_feature[e] = feature[std::size_t(e)] != 0;
    for(Vertex_index v : work.vertices()) work_constrained[v] = constrained[std::size_t(v)] != 0;
    auto remove_work_maps = [&]() {
      work.remove_property_map(work_feature);
      work.remove_property_map(work_constrained);
    };
    std::size_t scale = 1;
    for(std::size_t k = 0; k < levels.size(); ++k) scale *= 4;
    Base_complex_optimization_visitor_base default_visitor;
    auto&& user_visitor =
      choose_parameter(CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);
    Refined_figures_visitor<std::remove_reference_t<decltype(user_visitor)> > visitor;
    visitor.inner = &user_visitor;
    visitor.scale = scale;
    Base_complex_optimization_report report;
    // The time limit counts from this call, the coarsening included.
    const double remaining = (std::max)(0., choose_parameter(get_parameter(np, internal_np::time_limit),
                                                              std::numeric_limits<double>::infinity()) - total.time());
    try {
      report = optimize_one_level(work,
        parameters::edge_is_feature_map(work_feature,
          parameters::minimum_number_of_faces((min_faces + scale - 1) / scale,
            parameters::time_limit(remaining,
              np.vertex_is_constrained_map(work_constrained).visitor(std::ref(visitor))))));
    } catch(...) {
      remove_work_maps();
      throw;
    }
    if(levels.empty()) {
      for(Edge_index e : pm.edges()) put(user_features, e, bool(work_feature[e]));
      remove_work_maps();
      report.seconds = total.time();
      return report;
    }
    report.refinement_levels = levels.size();
    for(auto& t : report.trajectory) t.faces *= scale;
    if(report.operations == 0) { // nothing applied: pm stays as it is
      report.input_fidelity = report.output_fidelity = size_figures(Fidelity_reference<Point>(pm), pm);
      report.input = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(user_features));
      report.input_q_helices = detect_q_helices(pm).helices.size();
      report.output = report.input;
      report.output_q_helices = report.input_q_helices;
      report.seconds = total.time();
      return report;
    }
    // Refined back level by level, then put onto the input surface by the smoothing (every
    // step projects).
    feature.assign(work.number_of_edges(), 0);
    constrained.assign(work.number_of_vertices(), 0);
    for(Edge_index e : work.edges()) feature[std::size_t(e)] = work_feature[e] ? 1 : 0;
    for(Vertex_index v : work.vertices()) constrained[std::size_t(v)] = work_constrained[v] ? 1 : 0;
    remove_work_maps();
    Mesh refined = work;
    for(std::size_t k = 0; k < levels.size(); ++k) {
      std::vector<char> f, c;
      refined = refine_uniformly(refined, feature, constrained, f, c);
      feature.swap(f);
      constrained.swap(c);
    }
    CGAL::Real_timer timer;
    timer.start();
    if(smoothing > 0) {
      auto rf = refined.template add_property_map<Edge_index, bool>("e:qms_level_feature", false).first;
      auto rc = refined.template add_property_map<Vertex_index, bool>("v:qms_level_constrained", false).first;
      for(Edge_index e : refined.edges()) rf[e] = feature[std::size_t(e)] != 0;
      for(Vertex_index v : refined.vertices()) rc[v] = constrained[std::size_t(v)] != 0;
      const Smoothing_reference<Point> reference(pm, user_features);
      smooth_tangentially(refined, reference, parameters::edge_is_feature_map(rf,
                            CGAL::parameters::vertex_is_constrained_map(rc).number_of_iterations(2 * smoothing)));
      refined.remove_property_map(rf);
      refined.remove_property_map(rc);
    }
    timer.stop();
    report.seconds_smoothing += timer.time();
    // The figures before pm changes: nothing after the copy below can throw but the copy.
    report.input = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(user_features));
    report.input_q_helices = detect_q_helices(pm).helices.size();
    // The bounds held on the coarse mesh against the coarse input; the refined result is
    // checked whole against the input itself, and left out if it fails.
    const auto bounds = fidelity_bounds_of<Point>(np);
    const Fidelity_reference<Point> fine_reference(pm);
    report.input_fidelity = size_figures(fine_reference, pm);
    report.output_fidelity = compute_quad_mesh_fidelity(fine_reference, refined, 1. / 400,
      choose_parameter(get_parameter(np, internal_np::number_of_threads), 1u) > 1);
    if(!Fidelity_monitor<Point>::within(bounds, fine_reference, report.output_fidelity)) {
      report.output = report.input;
      report.output_q_helices = report.input_q_helices;
      report.operations = 0;
      report.trajectory.resize(1);
      report.stopped_by = "final_check";
      report.output_fidelity = report.input_fidelity;
      report.seconds = total.time();
      return report;
    }
    report.output = compute_quad_mesh_statistics(refined,
                      parameters::edge_is_feature_map(Flag_map<Edge_index>{&feature}));
    report.output_q_helices = detect_q_helices(refined).helices.size();
    restore_in_place(pm, refined);
    for(Edge_index e : pm.edges()) put(user_features, e, feature[std::size_t(e)] != 0);
    report.seconds = total.time();
    return report;
  }
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
