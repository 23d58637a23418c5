// The greedy base-complex optimizer (Bommes et al. 2011, Section 3): find the minimal
// q-helices, remove one with a GP-operator, smooth, repeat. The round loop is here; its
// steps are methods of internal::Optimization_run (internal/optimizer/), the policies
// (score, acceptance filter, stop) are named parameters.
#ifndef CGAL_QUAD_MESH_STRUCTURE_OPTIMIZE_BASE_COMPLEX_H
#define CGAL_QUAD_MESH_STRUCTURE_OPTIMIZE_BASE_COMPLEX_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_report.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_stop.h>
#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/Fidelity_bounds_filter.h>
#include <CGAL/Quad_mesh_structure/Patch_gain_score.h>
#include <CGAL/Quad_mesh_structure/collapse_quad_loops.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/multiple_starts.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimization_run.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/uniform_refinement_run.h>
#include <CGAL/Quad_mesh_structure/parameters.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// optimize_base_complex() on `pm` itself: one greedy run, no coarsening.
template <class Point, class NamedParameters>
Base_complex_optimization_report optimize_one_level(CGAL::Surface_mesh<Point>& pm, const NamedParameters& np)
{
  CGAL::Real_timer total;
  total.start();
  check_and_collect_garbage(pm); // Invalid_quad_mesh before anything changes
  Optimization_run<Point, NamedParameters> run(pm, np, total);
  try {
    run.start();
    // Section 3: detect the minimal q-helices and search their GP-operators; apply the best
    // improving one the acceptance filter takes, smoothed around its path; repeat until the
    // stop rule ends the run or no candidate improves, and then look ahead once more.
    while(!run.stop_requested()) {
      const std::size_t chosen = run.choose_operator();
      if(chosen != run.none) {
        if(!run.apply_operator(chosen))
          break;
      } else if(!run.look_ahead()) {
        break;
      }
      run.end_round();
    }
    run.finish(); // the best state, relaxed everywhere and checked whole
  } catch(...) {
    run.restore_input();
    throw;
  }
  return run.report();
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Optimizes the base complex of the all-quad mesh `pm` without changing its singularities
/// (Section 3 of the paper, with trial evaluation). Each round detects the minimal
/// q-helices and, for every helix not seen in an earlier round (at most 120, or 10 on meshes
/// of 10,000 quads or more), computes its GP-operator corrections (`q_helix_corrections()`:
/// columns across the helix bundle, both shift directions, each column closed by the
/// cheapest cycle with collapse steps costing 3, and in rounds where nothing improves also
/// by the paper's shortest cycle; on meshes of 10,000 quads or more the helices beyond the
/// bound are searched 10 at a time until one improves); a helix
/// that continues one the last operators changed keeps that helix's surviving corrections
/// and gets 2 new columns instead of 6. Pitch-0 quad loops are protected (no shift of an edge
/// beside them), as are helices with at least two windings outside the bundle being
/// repaired. The corrections of all helices form a pool kept across rounds (an operator
/// changes the mesh only along its path; operators that lost an edge are dropped). Each
/// candidate is trial-executed and its base-complex patches counted; the pool is ranked by
/// patches gained per quad removed (plus one) and re-evaluated lazily on the current mesh
/// until the best candidate is current. It is applied if it improves (gains more than
/// `face_loss_weight` patches per removed quad). When nothing improves on a mesh of fewer
/// than 10,000 quads, a bounded depth-first look-ahead over lossless operators (shift rings,
/// worse states allowed) searches for a better state: the cubes with a shifted band need it.
/// After every round
/// the surroundings of its operators are relaxed tangentially (projected onto the input
/// surface); the returned mesh is relaxed everywhere. The mesh
/// with the fewest patches seen is returned.
///
/// The returned mesh is a valid all-quad `Surface_mesh` with the same Euler characteristic
/// and the same singular vertices (valences) as the input; its garbage is collected (indices
/// renumbered). Strong guarantee: if the input is not a valid all-quad mesh,
/// `Invalid_quad_mesh` is thrown before anything changes; if anything throws later (a
/// visitor, `std::bad_alloc`), `pm` is restored exactly and the exception propagates.
/// Deterministic: the same input and seed give the same output.
///
/// If `pm` is a uniform refinement (every quad split into four, as by one step of
/// Catmull-Clark or linear subdivision; recognized from the connectivity, every singular
/// vertex a corner of the coarser mesh), no single GP-operator improves it: every pitch is
/// even. The optimizer then works on the coarsest mesh `pm` refines (its operators are those
/// of two, four, ... units of pitch on `pm`), refines the result back and relaxes it onto the
/// input surface. The visitor hears of the coarsest mesh's helices and operators;
/// `Base_complex_optimization_report::refinement_levels` says how many times it coarsened.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map}
///     \cgalParamDescription{the vertex positions the optimizer reads and writes (it works on
///       `pm`'s own points in between, which it gives back unchanged)}
///     \cgalParamType{a class model of `ReadWritePropertyMap` with `vertex_descriptor` as key and `Point` as value}
///     \cgalParamDefault{`get(CGAL::vertex_point, pm)`}
///   \cgalParamNEnd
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
///     \cgalParamDescription{tangential relaxation sweeps after each round, around its
///       operators (the final mesh gets twice as many, everywhere)}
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
///     \cgalParamDefault{`0.0` (any operator that removes patches improves)}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_number_of_faces}
///     \cgalParamDescription{no GP-operator is applied that would leave fewer faces}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{`0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_number_of_operations}
///     \cgalParamDescription{upper bound on applied GP-operators}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{unlimited}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads}
///     \cgalParamDescription{threads for the GP-operator searches and the first trial
///       executions of each round (`std::thread`; each helper thread works on its own copy of
///       the mesh); the result is the same with any number}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`1`}
///   \cgalParamNEnd
///   \cgalParamNBegin{coarsen_uniform_refinements}
///     \cgalParamDescription{whether a uniform refinement is optimized on the mesh it refines
///       (see above; not with a user `vertex_point_map`)}
///     \cgalParamType{bool}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{respect_fidelity_bounds}
///     \cgalParamDescription{whether every output honours the fidelity bounds (no new folded quads,
///       `maximum_size_growth`, `maximum_hausdorff_distance`, `minimum_face_ratio`); see the
///       manual's Fidelity bounds}
///     \cgalParamType{bool}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_size_growth}
///     \cgalParamDescription{no output quad larger than this times the input's local quad area}
///     \cgalParamType{double}
///     \cgalParamDefault{`4`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_hausdorff_distance}
///     \cgalParamDescription{largest two-sided Hausdorff distance between input and output, over
///       the input's bounding-box diagonal}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.01`}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_face_ratio}
///     \cgalParamDescription{the output keeps at least this fraction of the input's quads
///       (`minimum_number_of_faces` alone replaces it; with both, the larger floor holds)}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.7`}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_starts}
///     \cgalParamDescription{independent greedy runs, each with its own seed derived from
///       `random_seed`, run on copies (on `number_of_threads` threads, one each); the one with the
///       fewest patches (then the most quads, then the smallest distance) is run again on `pm`
///       with the user's maps and visitor. The result does not depend on the number of threads}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`1`}
///   \cgalParamNEnd
///   \cgalParamNBegin{time_limit}
///     \cgalParamDescription{a soft limit in seconds on the search: the first operator boundary
///       after it ends the run with the best state so far, which is then refined back, smoothed
///       and checked whole as usual (`stopped_by` is `time_limit`). With several starts it stops
///       the starts; the winner is then repeated on `pm` up to where it stopped, which takes
///       about as long again}
///     \cgalParamType{double}
///     \cgalParamDefault{no limit}
///   \cgalParamNEnd
///   \cgalParamNBegin{collapse_quad_loops}
///     \cgalParamDescription{after helix removal, the quad-loop reduction of `collapse_quad_loops()`
///       against the input: poly-chords whose collapse merges no singular vertices, moves none
///       onto a feature line, collapses no feature edge and lowers the patch count within the
///       bounds, the most patches removed per quad first (`quad_loops_collapsed` in the report)}
///     \cgalParamType{bool}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
///   \cgalParamNBegin{candidate_score}
///     \cgalParamDescription{how candidates are ranked and which are worth applying (see
///       `BaseComplexOptimizationScore`); called on the threads, so it must be safe to call at once}
///     \cgalParamType{a model of `BaseComplexOptimizationScore`}
///     \cgalParamDefault{`Patch_gain_score(face_loss_weight)`}
///   \cgalParamNEnd
///   \cgalParamNBegin{acceptance_filter}
///     \cgalParamDescription{whether an improving candidate, executed and smoothed on a copy of
///       the mesh, may be applied (see `BaseComplexOptimizationFilter`); called on the calling
///       thread, in the order the candidates would be tried one by one. The whole result is
///       still checked against the bounds at the end while `respect_fidelity_bounds` is `true`}
///     \cgalParamType{a model of `BaseComplexOptimizationFilter`}
///     \cgalParamDefault{`Fidelity_bounds_filter`}
///   \cgalParamNEnd
///   \cgalParamNBegin{stop_policy}
///     \cgalParamDescription{asked at every operator boundary, after the operator budget and the
///       time limit and before the visitor, whether to end the run there with the best state so
///       far (`stopped_by` is `stop_policy`); with several starts each start has its own copy}
///     \cgalParamType{a model of `BaseComplexOptimizationStop`}
///     \cgalParamDefault{`No_stop_policy`}
///   \cgalParamNEnd
///   \cgalParamNBegin{visitor}
///     \cgalParamDescription{told of every detection, candidate and applied operator, and
///       progress; its `stop_requested()` ends the run at an operator boundary as `time_limit` does
///       (`stopped_by` is `visitor`)}
///     \cgalParamType{a class derived from `Base_complex_optimization_visitor_base`}
///     \cgalParamDefault{`Base_complex_optimization_visitor_base`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class Point, class NamedParameters = parameters::Default>
Base_complex_optimization_report optimize_base_complex(CGAL::Surface_mesh<Point>& pm,
                                                       const NamedParameters& np = parameters::default_values())
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  const unsigned starts = choose_parameter(get_parameter(np, internal_np::number_of_starts), 1u);
  auto helix_removal = [&]() {
    return starts <= 1 ? internal::optimize_single_start(pm, np) : internal::optimize_with_starts(pm, np);
  };
  if(!choose_parameter(get_parameter(np, internal_np::collapse_quad_loops), false))
    return helix_removal();
  // The quad-loop reduction (after helix removal) keeps the bounds against the input itself.
  internal::check_and_collect_garbage(pm);
  const Mesh input = pm;
  auto features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                   CGAL::Constant_property_map<Edge_index, bool>(false));
  auto constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                      CGAL::Constant_property_map<Vertex_index, bool>(false));
  std::vector<char> input_feature(input.number_of_edges(), 0);
  for(Edge_index e : input.edges()) input_feature[std::size_t(e)] = get(features, e) ? 1 : 0;
  Base_complex_optimization_report r = helix_removal();
  const auto bounds = internal::fidelity_bounds_of<Point>(np);
  const Quad_loop_reduction_report loops = collapse_quad_loops(pm,
    parameters::reference_mesh(input,
      parameters::reference_edge_is_feature_map(internal::Flag_map<Edge_index>{&input_feature},
        parameters::edge_is_feature_map(features,
          parameters::minimum_number_of_faces(internal::minimum_faces_of(np, input.number_of_faces()),
            parameters::number_of_smoothing_iterations(
              choose_parameter(get_parameter(np, internal_np::number_of_smoothing_iterations), 2u),
              parameters::respect_fidelity_bounds(bounds.enabled,
                parameters::maximum_size_growth(bounds.maximum_size_growth,
                  parameters::maximum_hausdorff_distance(bounds.maximum_hausdorff_distance,
                    CGAL::parameters::vertex_is_constrained_map(constrained))))))))));
  r.quad_loop_reduction = true;
  r.quad_loops_collapsed = loops.collapses;
  r.faces_before_quad_loops = r.output.faces;
  r.patches_before_quad_loops = r.output.base_complex.number_of_patches;
  if(loops.collapses > 0) {
    r.output = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(features));
    r.output_q_helices = detect_q_helices(pm).helices.size();
    r.output_fidelity = loops.fidelity_after;
    r.trajectory.push_back({r.operations, pm.number_of_faces(), r.output.base_complex.number_of_patches});
  }
  r.seconds += loops.seconds;
  return r;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
