/*!
\ingroup PkgQuadMeshStructureConcepts
\cgalConcept

The concept `BaseComplexOptimizationVisitor` defines what `CGAL::Quad_mesh_structure::optimize_base_complex()`
tells a visitor passed with the named parameter `visitor`: every q-helix detection, every helix
it tries to remove, every GP-operator it evaluates and rejects or applies, and its progress once
per round; and it asks the visitor at every operator boundary whether to stop there. Every
callback may throw to abort the optimization; the mesh is then restored exactly as it was
before the call.

A visitor is passed by value unless wrapped with `std::ref()`; the member functions are called
on the object the optimizer holds.

\cgalHasModel{`CGAL::Quad_mesh_structure::Base_complex_optimization_visitor_base`}
*/
class BaseComplexOptimizationVisitor
{
public:
  /// Called once per round with the `CGAL::Quad_mesh_structure::Q_helix_detection_result` of
  /// the current mesh, before any helix of that round is tried.
  template <class Detection>
  void on_helices_detected(const Detection& detection);

  /// Called for every minimal helix (`CGAL::Quad_mesh_structure::Q_helix`) whose corrections the
  /// optimizer computes in a round, in order of decreasing winding number.
  template <class Helix>
  void on_helix_selected(const Helix& helix);

  /// Called for every GP-operator that was found and trial-executed but not applied.
  template <class GPOperator>
  void on_operator_rejected(const GPOperator& op,
                            const CGAL::Quad_mesh_structure::Base_complex_optimization_candidate& candidate);

  /// Called after every GP-operator applied to the mesh, in order; the mesh is then in the
  /// state `candidate` describes (`patches_after`, `faces_before - removed_faces`).
  template <class GPOperator>
  void on_operator_applied(const GPOperator& op,
                           const CGAL::Quad_mesh_structure::Base_complex_optimization_candidate& candidate);

  /// Called at the end of every round that applied at least one operator.
  void on_progress(const CGAL::Quad_mesh_structure::Base_complex_optimization_progress& progress);

  /// Called on the calling thread at every operator boundary (before each round and after
  /// each applied GP-operator). Returning `true` ends the search there with the best state so
  /// far, which is then finished as usual (refined back, smoothed, checked whole against the
  /// fidelity bounds); the report's `stopped_by` is `visitor`.
  bool stop_requested();
};
