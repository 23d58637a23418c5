// The greedy base-complex optimizer (Bommes et al. 2011, Section 3): find the minimal
// q-helices, remove one with a GP-operator, smooth, repeat.
#ifndef CGAL_QUAD_MESH_STRUCTURE_OPTIMIZE_BASE_COMPLEX_H
#define CGAL_QUAD_MESH_STRUCTURE_OPTIMIZE_BASE_COMPLEX_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/remove_q_helix.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// Thrown by `optimize_base_complex()` for a mesh it cannot work on (not all quads, invalid
/// halfedge structure, empty); the mesh is untouched. `defect()` says which check failed.
class Invalid_quad_mesh : public std::invalid_argument
{
public:
  Invalid_quad_mesh(Mesh_defect d, const std::string& what) : std::invalid_argument(what), defect_(d) {}
  Mesh_defect defect() const { return defect_; }

private:
  Mesh_defect defect_;
};

/// What `optimize_base_complex()` did.
struct Base_complex_optimization_report
{
  Quad_mesh_statistics input, output;
  std::size_t input_q_helices = 0, output_q_helices = 0;
  std::size_t operations = 0;           ///< GP-operators applied (in the returned mesh's history)
  std::size_t rounds = 0;               ///< helix detections
  std::size_t candidates_evaluated = 0; ///< GP-operators found and trial-executed
  std::size_t helices_without_operator = 0; ///< helix attempts where no GP-operator was found
  bool reached_maximum_number_of_operations = false;
  double seconds_detection = 0, seconds_search = 0, seconds_evaluation = 0, seconds_smoothing = 0;
  double seconds = 0;                   ///< total
  /// (operations, faces, patches) after every applied operator, starting with the input
  struct Trajectory_point { std::size_t operations, faces, patches; };
  std::vector<Trajectory_point> trajectory;
};

namespace internal {

template <class Mesh>
std::size_t count_patches(const Mesh& m)
{
  std::vector<char> sep(num_edges(m), 0);
  std::vector<std::size_t> patch(num_faces(m), 0);
  return compute_base_complex(m, boost::make_iterator_property_map(sep.begin(), get(CGAL::edge_index, m)),
                              boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, m)))
    .number_of_patches;
}

// Sum of |pitch| x length over the minimal helices: lower when helices lose pitch or
// shrink; used to rank lossless operators that do not improve the base complex.
template <class Detection>
double helix_potential(const Detection& d)
{
  double phi = 0;
  for(const auto& h : d.helices)
    phi += double(std::abs(h.pitch)) * double(h.length);
  return phi;
}

// Restores `m` to `snapshot` in place, keeping the user's property-map handles valid:
// Surface_mesh assignment would reallocate every property array.
template <class Point>
void restore_in_place(CGAL::Surface_mesh<Point>& m, const CGAL::Surface_mesh<Point>& snapshot)
{
  m.clear_without_removing_property_maps();
  m.join(snapshot);
}

} // namespace internal

/// Optimizes the base complex of the all-quad mesh `pm` without changing its singularities:
/// repeatedly detects the minimal q-helices, and for the helices in order of decreasing
/// winding number computes their GP-operator corrections (`q_helix_corrections()`, both shift
/// directions, several columns), trial-executes each on a copy and applies the one with the
/// fewest base-complex patches — counting each removed quad as one more patch, so that an
/// operator must gain more patches than it loses quads —, provided it lowers that score.
/// Pitch-0 quad loops are protected (no shift of an edge beside them), as are helices with
/// at least two windings outside the bundle being repaired. After every operator the mesh is
/// relaxed tangentially (projected onto the input surface). Stops when no helix has an
/// improving operator or after `maximum_number_of_operations`.
///
/// The returned mesh is a valid all-quad `Surface_mesh` with the same Euler characteristic
/// and the same singular vertices (valences) as the input; its garbage is collected (indices
/// renumbered). Strong guarantee: if the input is not a valid all-quad mesh,
/// `Invalid_quad_mesh` is thrown before anything changes; if anything throws later (a
/// visitor, `std::bad_alloc`), `pm` is restored exactly and the exception propagates.
/// Deterministic: the same input and seed give the same output.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges: never shifted, two feature lines never merged,
///       feature vertices slide along their lines when smoothing; updated where edges are glued}
///     \cgalParamType{a class model of `ReadWritePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
///   \cgalParamNBegin{vertex_is_constrained_map}
///     \cgalParamDescription{vertices never merged or moved}
///     \cgalParamType{a class model of `ReadablePropertyMap` with `vertex_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no constrained vertex}
///   \cgalParamNEnd
///   \cgalParamNBegin{allow_singularity_merges}
///     \cgalParamDescription{whether a GP-operator may merge singular vertices (the valences then change)}
///     \cgalParamType{Boolean}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_smoothing_iterations}
///     \cgalParamDescription{tangential relaxation sweeps after each operator (the final
///       mesh gets twice as many)}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`2`}
///   \cgalParamNEnd
///   \cgalParamNBegin{random_seed}
///     \cgalParamDescription{seed of the order in which correction columns are tried}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{face_loss_weight}
///     \cgalParamDescription{how many patches a removed quad costs when operators are ranked:
///       an operator is applied only if it gains more patches than this times the quads it removes}
///     \cgalParamType{double}
///     \cgalParamDefault{`2.0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_number_of_operations}
///     \cgalParamDescription{upper bound on applied GP-operators}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{unlimited}
///   \cgalParamNEnd
///   \cgalParamNBegin{visitor}
///     \cgalParamDescription{told of every detection, candidate and applied operator, and progress}
///     \cgalParamType{a class derived from `Base_complex_optimization_visitor_base`}
///     \cgalParamDefault{`Base_complex_optimization_visitor_base`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class Point, class NamedParameters = parameters::Default>
Base_complex_optimization_report optimize_base_complex(CGAL::Surface_mesh<Point>& pm,
                                                       const NamedParameters& np = parameters::default_values())
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;

  CGAL::Real_timer total;
  total.start();
  {
    const Mesh_check c = check_quad_mesh(pm);
    if(!c)
      throw Invalid_quad_mesh(c.defect, "optimize_base_complex: " + c.message);
  }
  if(pm.has_garbage())
    pm.collect_garbage();

  const unsigned int smoothing = choose_parameter(get_parameter(np, internal_np::number_of_smoothing_iterations), 2u);
  const std::uint32_t seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  const std::size_t max_ops = choose_parameter(get_parameter(np, internal_np::maximum_number_of_operations),
                                               (std::numeric_limits<std::size_t>::max)());
  const bool allow_merges = choose_parameter(get_parameter(np, internal_np::allow_singularity_merges), false);
  Base_complex_optimization_visitor_base default_visitor;
  auto&& visitor = choose_parameter(CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);

  // Our own copies of the user's flags, as properties of pm: they follow every GP-operator
  // (glued feature edges stay features) and every garbage collection.
  auto user_features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                        CGAL::Constant_property_map<Edge_index, bool>(false));
  auto user_constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                           CGAL::Constant_property_map<Vertex_index, bool>(false));
  const Mesh input_snapshot = pm;
  auto features = pm.template add_property_map<Edge_index, bool>("e:qms_optimizer_feature", false).first;
  auto constrained = pm.template add_property_map<Vertex_index, bool>("v:qms_optimizer_constrained", false).first;
  for(auto e : pm.edges()) features[e] = bool(get(user_features, e));
  for(auto v : pm.vertices()) constrained[v] = bool(get(user_constrained, v));
  auto remove_own_maps = [&]() {
    pm.remove_property_map(features);
    pm.remove_property_map(constrained);
  };

  Base_complex_optimization_report report;
  try {
    report.input = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(features));
    const auto gp_np = parameters::edge_is_feature_map(features,
                         parameters::allow_singularity_merges(allow_merges,
                           CGAL::parameters::vertex_is_constrained_map(constrained)));
    const auto smooth_np = parameters::edge_is_feature_map(features,
                             CGAL::parameters::vertex_is_constrained_map(constrained));
    const Smoothing_reference<Point> reference(input_snapshot, features);

    std::size_t patches = report.input.base_complex.number_of_patches;
    Mesh best = pm;
    std::size_t best_patches = patches, best_operations = 0;
    report.trajectory.push_back({0, pm.number_of_faces(), patches});
    CGAL::Real_timer timer;
    // Quads lost count as this many extra patches when candidates are ranked.
    const double face_weight = choose_parameter(get_parameter(np, internal_np::face_loss_weight), 2.0);
    // Consecutive lossless non-improving operators allowed before the optimizer must improve.
    const std::size_t maximum_detours = 3;
    std::size_t detours_left = maximum_detours;

    for(;;) {
      timer.reset(); timer.start();
      const Dual_parametric_lines<Mesh> lines(pm);
      Q_helix_detection_result<Mesh> detection = detect_q_helices(lines);
      timer.stop();
      report.seconds_detection += timer.time();
      if(report.rounds == 0)
        report.input_q_helices = detection.helices.size();
      ++report.rounds;
      visitor.on_helices_detected(detection);
      if(report.operations >= max_ops) {
        report.reached_maximum_number_of_operations = !detection.helices.empty();
        break;
      }

      auto& helices = detection.helices;
      const double current_potential = internal::helix_potential(detection);
      std::stable_sort(helices.begin(), helices.end(), [](const auto& a, const auto& b) {
        if(a.winding_number != b.winding_number) return a.winding_number > b.winding_number;
        return a.length > b.length;
      });
      // Shifts beside pitch-0 loops are never allowed.
      std::vector<char> protected_loops(num_halfedges(pm), 0);
      for(const auto& loop : detection.pitch_zero_loops)
        internal::mark_side_halfedges(loop, pm, protected_loops);

      GP_operator_finder<Mesh> finder(pm, gp_np);
      bool applied = false;
      for(const auto& helix : helices) {
        visitor.on_helix_selected(helix);
        // The bundle: the lines of all helices with this |pitch| and turn length.
        std::vector<char> region(num_faces(pm), 0);
        for(const auto& other : helices)
          if(std::abs(other.pitch) == std::abs(helix.pitch) && other.turn_length == helix.turn_length)
            for(auto h : lines.line(other.line).halfedges)
              region[pm.face(h)] = 1;
        // Helices with two or more windings outside the bundle keep their pitch.
        std::vector<char> protect = protected_loops;
        for(const auto& other : helices)
          if(other.winding_number >= 2. && &other != &helix)
            internal::mark_side_halfedges(other, pm, protect, &region);

        timer.reset(); timer.start();
        auto corrections = q_helix_corrections(finder, pm, helix, region, protect, 6,
                                               seed + std::uint32_t(report.rounds));
        timer.stop();
        report.seconds_search += timer.time();
        if(corrections.empty()) {
          ++report.helices_without_operator;
          continue;
        }
        // Trial-execute every correction on a copy and score it.
        timer.reset(); timer.start();
        std::size_t best_index = corrections.size(), detour_index = corrections.size();
        double best_score = (std::numeric_limits<double>::max)();
        double best_detour_potential = current_potential;
        std::vector<Base_complex_optimization_candidate> cand(corrections.size());
        for(std::size_t i = 0; i < corrections.size(); ++i) {
          Mesh trial = pm;
          auto trial_features = trial.template property_map<Edge_index, bool>("e:qms_optimizer_feature").first;
          auto trial_constrained = trial.template property_map<Vertex_index, bool>("v:qms_optimizer_constrained").first;
          const GP_execution_result r = execute_gp_operator(trial, corrections[i].gp_operator,
            parameters::edge_is_feature_map(trial_features, parameters::allow_singularity_merges(allow_merges,
              CGAL::parameters::vertex_is_constrained_map(trial_constrained))));
          ++report.candidates_evaluated;
          cand[i].helix_pitch = helix.pitch;
          cand[i].helix_winding_number = helix.winding_number;
          cand[i].patches_before = patches;
          cand[i].faces_before = pm.number_of_faces();
          cand[i].closed_column = corrections[i].closed_column;
          if(!r) {
            cand[i].patches_after = patches;
            continue;
          }
          cand[i].patches_after = internal::count_patches(trial);
          cand[i].removed_faces = r.removed_faces;
          const double score = double(cand[i].patches_after) + face_weight * double(r.removed_faces);
          if(cand[i].patches_after < patches && score < double(patches) && score < best_score) {
            best_score = score;
            best_index = i;
          }
          // A lossless operator that leaves the base complex no better may still be the way
          // out (the shift-2 cube needs a worse state first): rank it by the helices left.
          if(best_index == corrections.size() && r.removed_faces == 0 && detours_left > 0) {
            const double phi = internal::helix_potential(detect_q_helices(trial));
            if(phi < best_detour_potential) {
              best_detour_potential = phi;
              detour_index = i;
            }
          }
        }
        if(best_index == corrections.size() && detour_index < corrections.size()) {
          best_index = detour_index;
          --detours_left;
        }
        timer.stop();
        report.seconds_evaluation += timer.time();
        for(std::size_t i = 0; i < corrections.size(); ++i)
          if(i != best_index)
            visitor.on_operator_rejected(corrections[i].gp_operator, cand[i]);
        if(best_index == corrections.size())
          continue;
        const GP_execution_result r = execute_gp_operator(pm, corrections[best_index].gp_operator, gp_np);
        if(!r)
          continue; // cannot differ from the trial; kept as a guard
        pm.collect_garbage();
        ++report.operations;
        patches = cand[best_index].patches_after;
        visitor.on_operator_applied(corrections[best_index].gp_operator, cand[best_index]);
        applied = true;
        break;
      }
      if(!applied)
        break;
      timer.reset(); timer.start();
      if(smoothing > 0)
        smooth_tangentially(pm, reference, parameters::edge_is_feature_map(features,
                              CGAL::parameters::vertex_is_constrained_map(constrained)
                                .number_of_iterations(smoothing)));
      timer.stop();
      report.seconds_smoothing += timer.time();
      report.trajectory.push_back({report.operations, pm.number_of_faces(), patches});
      if(patches < best_patches) {
        detours_left = maximum_detours; // detours are budgeted between new bests only
        best = pm;
        best_patches = patches;
        best_operations = report.operations;
      }
      Base_complex_optimization_progress progress;
      progress.round = report.rounds;
      progress.operations = report.operations;
      progress.faces = pm.number_of_faces();
      progress.patches = patches;
      progress.q_helices = detection.helices.size();
      progress.best_patches = best_patches;
      progress.seconds = total.time();
      visitor.on_progress(progress);
    }
    if(best_operations != report.operations) {
      internal::restore_in_place(pm, best);
      report.operations = best_operations;
      report.trajectory.resize(best_operations + 1);
    }
    (void)smooth_np;
    timer.reset(); timer.start();
    if(smoothing > 0 && report.operations > 0)
      smooth_tangentially(pm, reference, parameters::edge_is_feature_map(features,
                            CGAL::parameters::vertex_is_constrained_map(constrained)
                              .number_of_iterations(2 * smoothing)));
    timer.stop();
    report.seconds_smoothing += timer.time();
    report.output = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(features));
    report.output_q_helices = detect_q_helices(pm).helices.size();
    // Hand the updated feature flags back to the user's map.
    for(auto e : pm.edges())
      put(user_features, e, features[e]);
  } catch(...) {
    internal::restore_in_place(pm, input_snapshot);
    throw;
  }
  remove_own_maps();
  report.seconds = total.time();
  return report;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
