// The candidate pool: Section 3 evaluates the helices afresh in every round, but an operator
// changes the mesh only along its path, so the corrections found for a helix it leaves
// untouched stay GP-operators. The pool keeps them across rounds (the search then looks only
// at the helices that are new or changed); their scores are refreshed lazily.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_CANDIDATE_POOL_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_CANDIDATE_POOL_H

#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/candidate_evaluation.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/helix_tracking.h>

#include <algorithm>
#include <limits>
#include <map>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// An operator's figures counted during its search (see GP_operator_finder::set_found_observer()).
template <class Mesh>
struct Trial_count
{
  std::vector<GP_operator_step<Mesh> > steps;
  std::size_t patches = 0, removed_faces = 0;
  bool used = false;
};

template <class Mesh>
bool same_steps(const std::vector<GP_operator_step<Mesh> >& a, const std::vector<GP_operator_step<Mesh> >& b)
{
  if(a.size() != b.size()) return false;
  for(std::size_t i = 0; i < a.size(); ++i)
    if(a[i].halfedge != b[i].halfedge || a[i].operation != b[i].operation) return false;
  return true;
}

// Whether `op` shifts a halfedge flagged in `loops` or listed in `sorted_extra` (what the
// search forbids).
template <class Mesh>
bool shifts_protected(const GP_operator<Mesh>& op, const std::vector<char>& loops,
                      const std::vector<std::size_t>& sorted_extra)
{
  for(const auto& s : op.steps)
    if(s.operation != Atomic_operation::collapse &&
       (loops[std::size_t(s.halfedge)] ||
        std::binary_search(sorted_extra.begin(), sorted_extra.end(), std::size_t(s.halfedge))))
      return true;
  return false;
}

// A pool entry.
template <class Mesh>
struct Pooled
{
  Evaluated<Mesh> e;
  std::size_t helix = 0;                                                // its helix's record
  std::size_t evaluated_at = (std::numeric_limits<std::size_t>::max)(); // operation count
  bool alive = true;
  // The figures of the trial that validated `e.op` in its search (operation count
  // `counted_at`): its first evaluation, on the same mesh state, reads them instead of
  // executing it again.
  std::size_t counted_at = (std::numeric_limits<std::size_t>::max)();
  std::size_t counted_patches = 0, counted_removed_faces = 0;
};

template <class Mesh>
class Candidate_pool
{
public:
  Pooled<Mesh>& operator[](std::size_t i) { return entries_[i]; }
  std::size_t size() const { return entries_.size(); }
  void push_back(Pooled<Mesh>&& p) { entries_.push_back(std::move(p)); }
  void clear() { entries_.clear(); }

  // After Helix_tracker::match(): a changed helix takes over its predecessor's entries
  // (`heir`), and the entries of helices that are gone leave.
  void follow_helices(const Helix_tracker<Mesh>& tracker, const std::map<std::size_t, std::size_t>& heir)
  {
    std::vector<Pooled<Mesh> > kept;
    for(auto& p : entries_) {
      if(p.alive && !tracker.record(p.helix).alive) {
        auto it = heir.find(p.helix);
        if(it != heir.end()) p.helix = it->second;
      }
      if(p.alive && tracker.record(p.helix).alive) kept.push_back(std::move(p));
    }
    entries_.swap(kept);
  }
  // Before a garbage collection of `m`: entries that used a removed halfedge die (dead entries
  // keep indices of an earlier numbering: never look them up).
  void drop_removed(const Mesh& m)
  {
    for(auto& p : entries_)
      if(p.alive)
        for(const auto& s : p.e.op.steps)
          if(m.is_removed(s.halfedge)) { p.alive = false; break; }
  }
  // During the garbage collection (`hmap`: old halfedge index -> new).
  template <class HalfedgeMap>
  void renumber(const HalfedgeMap& hmap)
  {
    for(auto& p : entries_)
      if(p.alive)
        for(auto& s : p.e.op.steps) s.halfedge = hmap[s.halfedge];
  }

private:
  std::vector<Pooled<Mesh> > entries_;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
