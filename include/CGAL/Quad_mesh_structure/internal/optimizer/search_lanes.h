// The lanes a round's GP-operator searches and trial executions run on: lane 0 is the calling
// thread, on the round's mesh; every other lane is a helper thread with its own copy of that
// mesh (searches and trials modify the mesh they run on, and roll back; the copies have the
// same indices, so what a lane finds applies to the original), finder and patch counters.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_SEARCH_LANES_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_SEARCH_LANES_H

#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/helix_corrections.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_settings.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_state.h>
#include <CGAL/Quad_mesh_structure/internal/patch_count.h>

#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <memory>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class Point>
class Search_lanes
{
  typedef CGAL::Surface_mesh<Point> Mesh;

public:
  // Lane 0 works on `m` with `counter` and `incremental`; `loops` are never shifted.
  Search_lanes(Mesh& m, const Optimizer_settings& settings, const std::vector<typename Mesh::Halfedge_index>& loops,
               Patch_counter<Point>& counter, Incremental_patch_counter<Point>& incremental)
    : m_(m), settings_(settings), loops_(loops), counter_(counter), incremental_(incremental) {}

  Mesh& mesh(std::size_t lane) { return lane == 0 ? m_ : *lanes_[lane - 1].mesh; }
  // Every lane builds its finder on its first task, in its own thread, so the lanes build
  // theirs at the same time (only the copies of the mesh must be made before the lanes
  // start: lane 0's trials modify the mesh).
  GP_operator_finder<Mesh>& finder(std::size_t lane)
  {
    std::unique_ptr<GP_operator_finder<Mesh> >& f = lane == 0 ? finder_ : lanes_[lane - 1].finder;
    if(!f) {
      Mesh& m = mesh(lane);
      f.reset(new GP_operator_finder<Mesh>(m, optimizer_gp_parameters(m, settings_.allow_merges)));
      configure(*f, settings_, loops_);
    }
    return *f;
  }
  Patch_counter<Point>& counter(std::size_t lane) { return lane == 0 ? counter_ : lanes_[lane - 1].counter; }
  Incremental_patch_counter<Point>& incremental(std::size_t lane)
  {
    return lane == 0 ? incremental_ : lanes_[lane - 1].incremental;
  }
  // The lanes for `tasks` tasks: the helper lanes get their copies once per round (no
  // operator changes the mesh within a round, and every trial on it is rolled back).
  std::size_t prepare(std::size_t tasks)
  {
    const std::size_t wanted = (std::min)(settings_.threads, tasks);
    while(lanes_.size() + 1 < wanted) {
      Lane lane;
      lane.mesh.reset(new Mesh(m_));
      lanes_.push_back(std::move(lane));
    }
    return (std::max)(std::size_t(1), wanted);
  }

private:
  struct Lane
  {
    std::unique_ptr<Mesh> mesh;
    std::unique_ptr<GP_operator_finder<Mesh> > finder;
    Patch_counter<Point> counter;
    Incremental_patch_counter<Point> incremental;
  };
  Mesh& m_;
  const Optimizer_settings& settings_;
  const std::vector<typename Mesh::Halfedge_index>& loops_;
  Patch_counter<Point>& counter_;
  Incremental_patch_counter<Point>& incremental_;
  std::unique_ptr<GP_operator_finder<Mesh> > finder_; // lane 0's, built on first use
  std::vector<Lane> lanes_;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
