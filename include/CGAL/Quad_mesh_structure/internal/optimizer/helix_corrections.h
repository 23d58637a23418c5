// The candidate GP-operators of one helix (the corrections that remove one unit of its
// pitch) and what their searches may not shift: pitch-0 loops and wound helices.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_HELIX_CORRECTIONS_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_HELIX_CORRECTIONS_H

#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_settings.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/remove_q_helix.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// Helices by decreasing winding number, then length: the paper removes the most wound first.
template <class Helix>
void sort_helices(std::vector<Helix>& helices)
{
  std::stable_sort(helices.begin(), helices.end(), [](const auto& a, const auto& b) {
    if(a.winding_number != b.winding_number) return a.winding_number > b.winding_number;
    return a.length > b.length;
  });
}

// The halfedges no shift may touch in any correction: the sides of pitch-0 loops, as flags
// and (in `list`) as a list.
template <class Mesh>
std::vector<char> loop_protection(const Mesh& m, const Q_helix_detection_result<Mesh>& d,
                                  std::vector<typename Mesh::Halfedge_index>& list)
{
  std::vector<char> marks(num_halfedges(m), 0);
  std::vector<std::size_t> indices;
  for(const auto& loop : d.pitch_zero_loops)
    mark_side_halfedges(loop, m, marks, nullptr, &indices);
  list.clear();
  for(std::size_t i : indices) list.push_back(typename Mesh::Halfedge_index(typename Mesh::size_type(i)));
  return marks;
}

// The settings' search options, and no search of `finder` shifts the halfedges of `loops`.
template <class Mesh>
void configure(GP_operator_finder<Mesh>& finder, const Optimizer_settings& settings,
               const std::vector<typename Mesh::Halfedge_index>& loops)
{
  finder.set_collapse_cost(settings.collapse_cost);
  finder.set_bidirectional(settings.bidirectional);
  finder.set_maximum_number_of_searches(settings.searches_per_closing);
  for(auto h : loops) finder.forbid_shifts_always(h);
}

// The collapse costs every column is closed with.
inline std::vector<double> closing_costs(const Optimizer_settings& settings)
{
  std::vector<double> costs(1, settings.collapse_cost);
  if(settings.second_collapse_cost >= 0) costs.push_back(settings.second_collapse_cost);
  return costs;
}

// The bundle of `helix` (flags over faces) and the halfedges its corrections may not shift
// (flags over halfedges): pitch-0 loops and the helices of two or more windings outside it.
template <class Mesh, class Lines, class Helix>
void bundle_and_protection(const Mesh& m, const Lines& lines, const std::vector<Helix>& helices,
                           const Helix& helix, const std::vector<char>& protected_loops,
                           std::vector<char>& region, std::vector<char>& protect,
                           std::vector<std::size_t>* protect_list = nullptr)
{
  region.assign(num_faces(m), 0);
  for(const auto& other : helices)
    if(std::abs(other.pitch) == std::abs(helix.pitch) && other.turn_length == helix.turn_length)
      for(auto h : lines.line(other.line).halfedges)
        region[m.face(h)] = 1;
  protect = protected_loops;
  for(const auto& other : helices)
    if(other.winding_number >= 2. && &other != &helix)
      mark_side_halfedges(other, m, protect, &region, protect_list);
}

// Sorts `list` and removes its repetitions.
inline void sorted_protection(std::vector<std::size_t>& list)
{
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
}

// The GP-operators that remove one unit of pitch of `helix`: its correction columns
// inside its bundle (the lines of all helices with this |pitch| and turn length), closed
// by `finder` with each of `costs`, with pitch-0 loops and the helices of two or more
// windings outside the bundle protected. `without` counts the costs for which no column gave
// an operator; `protection`, if given, receives the protected halfedges outside the loops'
// (unsorted). Touches nothing but `finder` (and the mesh it was built on, `m`, which it
// restores): the lanes run it at once, each with its own copy of the mesh.
template <class Mesh, class Lines, class Helix>
std::vector<Helix_correction<Mesh> > helix_corrections(GP_operator_finder<Mesh>& finder, const Mesh& m,
                                                       const Lines& lines, const std::vector<Helix>& helices,
                                                       const Helix& helix, const std::vector<char>& protected_loops,
                                                       std::uint32_t seed, std::size_t columns,
                                                       const std::vector<double>& costs, std::size_t& without,
                                                       std::vector<std::size_t>* protection = nullptr)
{
  typedef typename Mesh::Halfedge_index Halfedge_index;
  std::vector<char> region, protect;
  std::vector<std::size_t> added;
  bundle_and_protection(m, lines, helices, helix, protected_loops, region, protect, &added);
  // The protected halfedges as a list; the loops' ones are excluded in `finder` already
  // (configure()).
  std::vector<Halfedge_index> protect_list(added.size()); // (sized at once: ~8,000 on fertility)
  for(std::size_t k = 0; k < added.size(); ++k) protect_list[k] = Halfedge_index(typename Mesh::size_type(added[k]));
  if(protection) *protection = std::move(added);
  std::vector<std::vector<Helix_correction<Mesh> > > per_cost;
  q_helix_corrections_for_costs(finder, m, helix, region, protect, columns, seed, costs, per_cost, &protect_list);
  std::vector<Helix_correction<Mesh> > out;
  for(auto& v : per_cost) {
    if(v.empty())
      ++without;
    for(auto& c : v) out.push_back(std::move(c));
  }
  return out;
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
