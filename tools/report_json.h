// The JSON reports of `stats --json` and `optimize --json`, shared by the command-line tool and
// the Python module (which parses this text into its dicts), so both report the same keys and
// the same figures.
#ifndef QMS_TOOLS_REPORT_JSON_H
#define QMS_TOOLS_REPORT_JSON_H

#include "json_writer.h"
#include "optimize_options.h"

#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>

#include <map>

namespace qms_tools {

inline Json histogram_json(const std::map<unsigned int, std::size_t>& h) { return Json::object_of(h); }

inline Json stats_json(const QMS::Quad_mesh_statistics& s, bool with_features, long q_helices = -1)
{
  Json j = Json::object();
  j.set("vertices", s.vertices).set("edges", s.edges).set("faces", s.faces)
   .set("boundary_edges", s.boundary_edges).set("euler_characteristic", s.euler_characteristic)
   .set("all_quads", s.all_quads).set("singular_vertices", s.singular_vertices)
   .set("valence_histogram", histogram_json(s.valences.interior))
   .set("boundary_valence_histogram", histogram_json(s.valences.boundary))
   .set("base_complex_patches", s.base_complex.number_of_patches)
   .set("separatrix_edges", s.base_complex.number_of_separatrix_edges)
   .set("base_complex_vertices", s.base_complex.number_of_base_complex_vertices);
  if(q_helices >= 0)
    j.set("q_helices", q_helices);
  if(with_features)
    j.set("feature_edges", s.base_complex_with_features.number_of_feature_edges)
     .set("base_complex_patches_with_features", s.base_complex_with_features.number_of_patches);
  return j;
}

// `stats --json`: the statistics, the number of minimal q-helices and of pitch-0 loops, and
// with `with_helices` the list of helices.
inline Json stats_report_json(const QMS::Quad_mesh_statistics& s, const QMS::Q_helix_detection_result<Mesh>& helices,
                              bool with_features, bool with_helices)
{
  Json j = stats_json(s, with_features, long(helices.helices.size()));
  j.set("pitch_zero_loops", helices.pitch_zero_loops.size());
  if(with_helices) {
    Json list = Json::array();
    for(const auto& h : helices.helices)
      list.push(Json::object().set("pitch", h.pitch).set("turn_length", h.turn_length)
                  .set("length", h.length).set("winding_number", h.winding_number));
    j.set("helices", list);
  }
  return j;
}

// `optimize --json`.
inline Json optimize_json(const Optimize_result& r, bool with_features)
{
  const auto& rep = r.report;
  Json j = Json::object();
  j.set("input", stats_json(rep.input, with_features, long(rep.input_q_helices)))
   .set("output", stats_json(rep.output, with_features, long(rep.output_q_helices)))
   .set("operations", rep.operations)
   .set("reached_maximum_number_of_operations", rep.reached_maximum_number_of_operations)
   .set("rounds", rep.rounds)
   .set("candidates_evaluated", rep.candidates_evaluated)
   .set("refinement_levels", rep.refinement_levels)
   .set("seconds", rep.seconds)
   .set("seconds_by_phase", Json::object().set("detection", rep.seconds_detection).set("search", rep.seconds_search)
                              .set("evaluation", rep.seconds_evaluation).set("smoothing", rep.seconds_smoothing))
   .set("hausdorff_relative", r.hausdorff_relative)
   .set("min_scaled_jacobian", r.jacobian.minimum)
   .set("mean_scaled_jacobian", r.jacobian.mean)
   .set("inverted_quads", r.jacobian.inverted);
  auto fidelity = [](const QMS::Quad_mesh_fidelity& f) {
    return Json::object().set("folded_quads", f.folded_quads).set("size_growth_max", f.size_growth_max)
                         .set("size_growth_p99", f.size_growth_p99).set("hausdorff_relative", f.hausdorff_relative);
  };
  j.set("fidelity", Json::object().set("input", fidelity(rep.input_fidelity)).set("output", fidelity(rep.output_fidelity)));
  j.set("stopped_by", rep.stopped_by);
  j.set("starts", std::size_t(rep.starts)).set("seed", std::size_t(rep.seed));
  j.set("rejected_by", Json::object().set("folded_quads", rep.rejections[1]).set("size_growth", rep.rejections[2])
                         .set("hausdorff_distance", rep.rejections[3]).set("minimum_face_ratio", rep.rejections[4])
                         .set("lookahead_paths", rep.rejected_lookahead_paths));
  Json traj = Json::array();
  for(const auto& t : rep.trajectory)
    traj.push(Json::object().set("operations", t.operations).set("faces", t.faces).set("patches", t.patches));
  j.set("trajectory", traj);
  return j;
}

} // namespace qms_tools

#endif
