/*!
\ingroup PkgQuadMeshStructureConcepts
\cgalConcept

The concept `BaseComplexOptimizationStop` lets a user end a run of
`CGAL::Quad_mesh_structure::optimize_base_complex()` early (named parameter `stop_policy`). It is
asked at every operator boundary (before each round, and before each further operator a round
applies on a large mesh), after the `maximum_number_of_operations` budget and the `time_limit`
and before the visitor's `stop_requested()`. Once it returns `true` the run ends there with the
best state so far, finished as usual, and `stopped_by` is `stop_policy`. With several starts
every start has its own copy, called on that start's thread.

\cgalHasModel{`CGAL::Quad_mesh_structure::No_stop_policy`}
*/
class BaseComplexOptimizationStop
{
public:
  /// Whether to end the run in state `s` (`CGAL::Quad_mesh_structure::Base_complex_optimization_stop_state`).
  bool operator()(const Base_complex_optimization_stop_state& s) const;
};
