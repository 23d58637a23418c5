// What optimize_base_complex() returns (its report) and throws on a mesh it cannot take.
#ifndef CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_OPTIMIZATION_REPORT_H
#define CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_OPTIMIZATION_REPORT_H

#include <CGAL/Quad_mesh_structure/check_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Thrown by `optimize_base_complex()` for a mesh it cannot work on (not all quads, invalid
/// halfedge structure, empty); the mesh is untouched. `defect()` says which check failed.
class Invalid_quad_mesh : public std::invalid_argument
{
public:
  /// The exception for defect `d`, with message `what`.
  Invalid_quad_mesh(Mesh_defect d, const std::string& what) : std::invalid_argument(what), defect_(d) {}
  /// The check of `check_quad_mesh()` that failed.
  Mesh_defect defect() const { return defect_; }

private:
  Mesh_defect defect_;
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// What `optimize_base_complex()` did.
struct Base_complex_optimization_report
{
  /// the figures of the input mesh
  Quad_mesh_statistics input, output;
  /// minimal q-helices of the input mesh
  std::size_t input_q_helices = 0, output_q_helices = 0;
  std::size_t operations = 0;           ///< GP-operators applied (in the returned mesh's history)
  std::size_t rounds = 0;               ///< helix detections
  std::size_t candidates_evaluated = 0; ///< GP-operators found and trial-executed
  std::size_t helices_without_operator = 0; ///< helix attempts where no GP-operator was found
  /// whether the optimizer stopped because of `maximum_number_of_operations`
  bool reached_maximum_number_of_operations = false;
  /// how many times the input was coarsened (see `coarsen_uniform_refinements`): the
  /// operators, rounds, candidates and trajectory operations are those of the coarsest mesh,
  /// the trajectory's faces those of the refined states
  std::size_t refinement_levels = 0;
  /// seconds spent detecting q-helices
  double seconds_detection = 0, seconds_search = 0, seconds_evaluation = 0, seconds_smoothing = 0;
  double seconds = 0;                   ///< total
  /// (operations, faces, patches) of the input and after every round that applied operators
  /// (one, or several along a look-ahead path), up to the returned mesh
  struct Trajectory_point { std::size_t operations, faces, patches; };
  /// (operations, faces, patches) after every applied operator, starting with the input
  std::vector<Trajectory_point> trajectory;
  /// the bound figures of the input against itself (distance 0, size growth at most 1)
  Quad_mesh_fidelity input_fidelity;
  /// the bound figures of the returned mesh against the input
  Quad_mesh_fidelity output_fidelity;
  /// why the search ended: `no_improving_operator`, `maximum_number_of_operations`,
  /// `time_limit`, `visitor` (its `stop_requested()`), `stop_policy`, the
  /// bound that refused most of the last round's improving candidates (`folded_quads`,
  /// `size_growth`, `hausdorff_distance`, `minimum_face_ratio`), or `final_check` (the whole
  /// result failed the bounds and the input was returned)
  std::string stopped_by;
  /// candidates refused, by bound: [1] folded quads, [2] size growth, [3] Hausdorff distance,
  /// [4] the quad floor (`minimum_face_ratio` or `minimum_number_of_faces`); [0] within the
  /// bounds but refused by a user's `acceptance_filter`
  std::array<std::size_t, 5> rejections{};
  /// look-ahead paths dropped because the mesh they led to was outside the bounds
  std::size_t rejected_lookahead_paths = 0;
  /// the greedy runs compared (`number_of_starts`) and the seed of the returned one
  unsigned starts = 1;
  /// the seed of the returned run (`random_seed` itself with one start)
  std::uint32_t seed = 0;
  /// with `collapse_quad_loops(true)`: the quad-loop reduction ran after helix removal
  bool quad_loop_reduction = false;
  /// the poly-chords it collapsed
  std::size_t quad_loops_collapsed = 0;
  /// the quads before it (after helix removal)
  std::size_t faces_before_quad_loops = 0;
  /// the base-complex patches before it (after helix removal)
  std::size_t patches_before_quad_loops = 0;
  /// \var output
  /// the figures of the returned mesh
  /// \var output_q_helices
  /// minimal q-helices of the returned mesh
  /// \var seconds_search
  /// seconds spent searching GP-operators (`q_helix_corrections()`)
  /// \var seconds_evaluation
  /// seconds spent trial-executing candidates and counting their patches
  /// \var seconds_smoothing
  /// seconds spent in tangential smoothing
  /// \var Trajectory_point::operations
  /// operators applied so far
  /// \var Trajectory_point::faces
  /// faces of the mesh at that point
  /// \var Trajectory_point::patches
  /// base-complex patches at that point
};

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
