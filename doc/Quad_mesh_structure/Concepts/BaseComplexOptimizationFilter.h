/*!
\ingroup PkgQuadMeshStructureConcepts
\cgalConcept

The concept `BaseComplexOptimizationFilter` has the last word on which improving candidate
`CGAL::Quad_mesh_structure::optimize_base_complex()` applies (named parameter
`acceptance_filter`). Each candidate, best first, is executed on a copy of the mesh and smoothed
around its path there, its fidelity figures are measured on the region it changed, and the
filter is shown the result; the first candidate it accepts is applied exactly as checked. A
refused candidate leaves the pool. The filter is called on the calling thread.

To add a condition to the fidelity bounds, wrap the default: call a
`CGAL::Quad_mesh_structure::Fidelity_bounds_filter` (or `c.within_bounds()`) and add the test.
To replace them, ignore `within_bounds()`; the returned mesh is still checked whole against the
bounds at the end while `respect_fidelity_bounds` is `true`.

\cgalHasModel{`CGAL::Quad_mesh_structure::Fidelity_bounds_filter`}
*/
class BaseComplexOptimizationFilter
{
public:
  /// Whether the candidate shown in `c` (`CGAL::Quad_mesh_structure::Base_complex_optimization_check`) may be applied.
  template <class Mesh>
  bool operator()(const Base_complex_optimization_check<Mesh>& c) const;
};
