// The search's settings of optimize_base_complex(). Each default was chosen by measurements
// over seeds (what it won against is in doc/performance_history.md, "The optimizer's
// settings"); the comments say what each one trades.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_SETTINGS_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_SETTINGS_H

#include <cstddef>
#include <cstdint>
#include <functional>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

struct Optimizer_settings
{
  bool allow_merges = false;
  std::uint32_t seed = 0;
  // New correction columns searched per helix; a changed helix (one continuing a helix the
  // last operator changed) keeps its predecessor's still valid corrections and gets fewer
  // new ones: half the search time, within the spread over seeds.
  std::size_t columns_per_helix = 6;
  std::size_t changed_helix_columns = 2;
  std::size_t helices_per_round = 120; // helices searched at most per round (cost bound)
  // The look-ahead, when nothing improves: deep and narrow, for local minima that only
  // chains of lossless operators through worse or equal states leave (the shifted cubes);
  // the node budget bounds its cost. Not on large inputs (the input's size decides), where
  // it found nothing and took a large share of the time.
  std::size_t lookahead_depth = 10;
  std::size_t lookahead_nodes = 40;
  std::size_t lookahead_below_faces = 10000;
  // Columns are closed twice, preferring fewer collapses (cost 2, see
  // GP_operator_finder::set_collapse_cost()) and by the paper's shortest cycle (cost 0):
  // the union of both finds better operators than either; the second closing only in
  // rounds where the first found nothing improving (the same results, less time).
  double collapse_cost = 2;
  double second_collapse_cost = 0; // < 0: no second search
  bool second_closing_when_stuck = true;
  // Restarts of one closing (GP_operator_finder::set_maximum_number_of_searches(); the
  // finder's default is 64): 16 gives the same results at less cost, 8 changes them.
  std::size_t searches_per_closing = 16;
  std::size_t minimum_faces = 0;
  // Meshes with at least this many faces apply several disjoint operators per round
  // (apply_disjoint()) and search at most `large_mesh_helices_per_round` new or changed
  // helices per round: large meshes need it to finish, smaller ones lose quality with it.
  std::size_t several_operators_from_faces = 10000;
  std::size_t large_mesh_helices_per_round = 10;
  // Closings search from both ends (GP_operator_finder::set_bidirectional()): the same
  // costs, about half the state-graph vertices reached.
  bool bidirectional = true;
  // Candidates are counted incrementally (internal/patch_count.h): only the separatrix
  // lines through the vertices a trial changed and the patches around changed cuts are
  // traced and flooded again. `check_patch_counts` also counts each from scratch and
  // throws std::logic_error if they differ (for tests).
  bool incremental_patch_count = true;
#ifdef CGAL_QUAD_MESH_STRUCTURE_CHECK_PATCH_COUNTS
  bool check_patch_counts = true;
#else
  bool check_patch_counts = false;
#endif
  // Threads for the helix searches and the first evaluations of a round (the same result
  // with any number).
  std::size_t threads = 1;
  // The stop rule (Stop_rule), asked at every operator boundary, apply_disjoint()'s included.
  std::function<bool()> stop;

  // Helices searched at most per round on a mesh of `faces` faces.
  std::size_t helices_per_round_of(std::size_t faces) const
  {
    return faces >= several_operators_from_faces ? large_mesh_helices_per_round : helices_per_round;
  }
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
