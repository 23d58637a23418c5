// The JSON reports of `stats --json` and `optimize --json`, shared by the command-line tool and
// the Python module (which converts them into its dicts), so both report the same keys and
// the same figures.
#ifndef QMS_TOOLS_REPORT_JSON_H
#define QMS_TOOLS_REPORT_JSON_H

#include "optimize_options.h"

#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <map>
#include <string>

namespace qms_tools {

// Ordered: the keys come out in the order they are set, as a reader of the report expects.
typedef nlohmann::ordered_json Json;

// A double as the reports give it: ten significant digits (the last digits of a double are the
// noise of floating-point sums, and reports are compared across runs and versions), null when
// not finite. std::to_chars and from_chars do not depend on the locale (Blender sets one).
inline Json json_number(double v)
{
  if(!std::isfinite(v)) return nullptr;
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10).ptr;
  double rounded = v;
  std::from_chars(buf, end, rounded);
  return rounded;
}

inline Json histogram_json(const std::map<unsigned int, std::size_t>& h)
{
  Json j = Json::object();
  for(const auto& kv : h) j[std::to_string(kv.first)] = kv.second;
  return j;
}

inline Json stats_json(const QMS::Quad_mesh_statistics& s, bool with_features, long q_helices = -1)
{
  Json j = Json::object();
  j["vertices"] = s.vertices;
  j["edges"] = s.edges;
  j["faces"] = s.faces;
  j["boundary_edges"] = s.boundary_edges;
  j["euler_characteristic"] = s.euler_characteristic;
  j["all_quads"] = s.all_quads;
  j["singular_vertices"] = s.singular_vertices;
  j["valence_histogram"] = histogram_json(s.valences.interior);
  j["boundary_valence_histogram"] = histogram_json(s.valences.boundary);
  j["base_complex_patches"] = s.base_complex.number_of_patches;
  j["separatrix_edges"] = s.base_complex.number_of_separatrix_edges;
  j["base_complex_vertices"] = s.base_complex.number_of_base_complex_vertices;
  if(q_helices >= 0)
    j["q_helices"] = q_helices;
  if(with_features) {
    j["feature_edges"] = s.base_complex_with_features.number_of_feature_edges;
    j["base_complex_patches_with_features"] = s.base_complex_with_features.number_of_patches;
  }
  return j;
}

// `stats --json`: the statistics, the number of minimal q-helices and of pitch-0 loops, and
// with `with_helices` the list of helices.
inline Json stats_report_json(const QMS::Quad_mesh_statistics& s, const QMS::Q_helix_detection_result<Mesh>& helices,
                              bool with_features, bool with_helices)
{
  Json j = stats_json(s, with_features, long(helices.helices.size()));
  j["pitch_zero_loops"] = helices.pitch_zero_loops.size();
  if(with_helices) {
    Json list = Json::array();
    for(const auto& h : helices.helices)
      list.push_back({{"pitch", h.pitch}, {"turn_length", h.turn_length}, {"length", h.length},
                      {"winding_number", json_number(h.winding_number)}});
    j["helices"] = list;
  }
  return j;
}

// `optimize --json`.
inline Json optimize_json(const Optimize_result& r, bool with_features)
{
  const auto& rep = r.report;
  Json j = Json::object();
  j["input"] = stats_json(rep.input, with_features, long(rep.input_q_helices));
  j["output"] = stats_json(rep.output, with_features, long(rep.output_q_helices));
  j["operations"] = rep.operations;
  j["reached_maximum_number_of_operations"] = rep.reached_maximum_number_of_operations;
  j["rounds"] = rep.rounds;
  j["candidates_evaluated"] = rep.candidates_evaluated;
  j["refinement_levels"] = rep.refinement_levels;
  if(rep.quad_loop_reduction)
    j["quad_loop_reduction"] = {{"collapses", rep.quad_loops_collapsed},
                                {"faces_before", rep.faces_before_quad_loops},
                                {"patches_before", rep.patches_before_quad_loops}};
  j["seconds"] = json_number(rep.seconds);
  j["seconds_by_phase"] = {{"detection", json_number(rep.seconds_detection)},
                           {"search", json_number(rep.seconds_search)},
                           {"evaluation", json_number(rep.seconds_evaluation)},
                           {"smoothing", json_number(rep.seconds_smoothing)}};
  j["hausdorff_relative"] = json_number(r.hausdorff_relative);
  j["min_scaled_jacobian"] = json_number(r.jacobian.minimum);
  j["mean_scaled_jacobian"] = json_number(r.jacobian.mean);
  j["inverted_quads"] = r.jacobian.inverted;
  auto fidelity = [](const QMS::Quad_mesh_fidelity& f) {
    return Json{{"folded_quads", f.folded_quads}, {"size_growth_max", json_number(f.size_growth_max)},
                {"size_growth_p99", json_number(f.size_growth_p99)},
                {"hausdorff_relative", json_number(f.hausdorff_relative)}};
  };
  j["fidelity"] = {{"input", fidelity(rep.input_fidelity)}, {"output", fidelity(rep.output_fidelity)}};
  j["stopped_by"] = rep.stopped_by;
  j["starts"] = std::size_t(rep.starts);
  j["seed"] = std::size_t(rep.seed);
  j["rejected_by"] = {{"folded_quads", rep.rejections[1]}, {"size_growth", rep.rejections[2]},
                      {"hausdorff_distance", rep.rejections[3]}, {"minimum_face_ratio", rep.rejections[4]},
                      {"lookahead_paths", rep.rejected_lookahead_paths}};
  Json trajectory = Json::array();
  for(const auto& t : rep.trajectory)
    trajectory.push_back({{"operations", t.operations}, {"faces", t.faces}, {"patches", t.patches}});
  j["trajectory"] = trajectory;
  return j;
}

} // namespace qms_tools

#endif
