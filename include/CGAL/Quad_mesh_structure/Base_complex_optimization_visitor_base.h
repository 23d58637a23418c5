// The visitor of `optimize_base_complex()`: a no-op base class to derive from, in the shape
// of CGAL's `Edge_collapse_visitor_base`.
#ifndef CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_OPTIMIZATION_VISITOR_BASE_H
#define CGAL_QUAD_MESH_STRUCTURE_BASE_COMPLEX_OPTIMIZATION_VISITOR_BASE_H

#include <cstddef>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// What the optimizer did in one round, passed to `on_progress()`.
struct Base_complex_optimization_progress
{
  std::size_t round = 0;               ///< detection rounds so far
  std::size_t operations = 0;          ///< GP-operators applied so far
  std::size_t faces = 0;               ///< current number of faces
  std::size_t patches = 0;             ///< current base-complex patches
  std::size_t q_helices = 0;           ///< minimal q-helices found in this round
  std::size_t best_patches = 0;        ///< fewest patches seen so far
  double seconds = 0;                  ///< since the optimizer started
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// One candidate GP-operator evaluated by the optimizer.
struct Base_complex_optimization_candidate
{
  /// signed pitch of the helix the operator corrects
  int helix_pitch = 0;
  /// winding number of that helix
  double helix_winding_number = 0;
  /// base-complex patches before the operator
  std::size_t patches_before = 0, patches_after = 0;
  /// faces before the operator
  std::size_t faces_before = 0, removed_faces = 0;
  bool closed_column = false;   ///< a pure shift ring (no search needed)
  /// \var patches_after
  /// base-complex patches after the operator (from its trial execution)
  /// \var removed_faces
  /// faces the operator removes
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// A visitor with empty callbacks; derive from it and override (by name hiding) what you need.
/// Every callback may throw to abort the optimization: the mesh is then restored exactly.
/// \cgalModels{`BaseComplexOptimizationVisitor`}
struct Base_complex_optimization_visitor_base
{
  /// Called once per round with the detection result (`Q_helix_detection_result`).
  template <class Detection>
  void on_helices_detected(const Detection&) {}
  /// Called for every minimal helix the optimizer tries to remove in a round, once its
  /// GP-operators are searched (a round's searches run in chunks, see
  /// `parameters::number_of_threads()`; every callback runs on the calling thread).
  template <class Helix>
  void on_helix_selected(const Helix&) {}
  /// Called for every GP-operator that was found but not applied (worse than another
  /// candidate, or not improving the base complex enough).
  template <class GPOperator>
  void on_operator_rejected(const GPOperator&, const Base_complex_optimization_candidate&) {}
  /// Called after every GP-operator applied to the mesh.
  template <class GPOperator>
  void on_operator_applied(const GPOperator&, const Base_complex_optimization_candidate&) {}
  /// Called at the end of every round, once its smoothing is done: with more than one
  /// thread that smoothing runs while the next round detects its helices, so the call comes
  /// just before that round's `on_helices_detected()`.
  void on_progress(const Base_complex_optimization_progress&) {}
  /// Called on the calling thread at every operator boundary (before each round and after
  /// each GP-operator applied; a look-ahead path is replayed whole). Returning `true` ends the
  /// run there with the best state so far, which is then finished as usual (refined back,
  /// smoothed, checked whole against the fidelity bounds);
  /// `Base_complex_optimization_report::stopped_by` says `visitor`. Once it returned `true`
  /// it should keep doing so. With `parameters::number_of_starts()` it is polled while the
  /// starts run on other threads.
  bool stop_requested() { return false; }
};

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
