/*!
\ingroup PkgQuadMeshStructureConcepts
\cgalConcept

The concept `BaseComplexOptimizationScore` defines how `CGAL::Quad_mesh_structure::optimize_base_complex()`
ranks its candidate GP-operators (passed with the named parameter `candidate_score`). Every
candidate is trial-executed and its base-complex patches counted before it is scored; the pool
is tried from the highest score down, and the first candidate that is not improving ends the
round's search (so an improving candidate should not rank below a non-improving one). The
functions are called on several threads at once and must not change shared state.

\cgalHasModel{`CGAL::Quad_mesh_structure::Patch_gain_score`}
*/
class BaseComplexOptimizationScore
{
public:
  /// The rank of candidate `c` (`CGAL::Quad_mesh_structure::Base_complex_optimization_candidate`):
  /// higher is tried first.
  double operator()(const Base_complex_optimization_candidate& c) const;
  /// Whether `c` is worth applying.
  bool is_improving(const Base_complex_optimization_candidate& c) const;
};
