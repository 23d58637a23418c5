// The optimizer's bound check for one candidate operator: folded quads, size growth and the
// two-sided Hausdorff distance, measured on the region the operator (and its smoothing)
// changed only, against figures kept for the rest of the mesh.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_FIDELITY_MONITOR_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_FIDELITY_MONITOR_H

#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/named_params_helper.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <set>
#include <utility>
#include <vector>
#include <cstdint>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

/// Which bound a candidate broke (none: within all of them).
enum class Fidelity_bound { none, folded_quads, size_growth, hausdorff_distance, face_ratio };

inline const char* fidelity_bound_name(Fidelity_bound b)
{
  switch(b) {
    case Fidelity_bound::folded_quads: return "folded_quads";
    case Fidelity_bound::size_growth: return "size_growth";
    case Fidelity_bound::hausdorff_distance: return "hausdorff_distance";
    case Fidelity_bound::face_ratio: return "minimum_face_ratio";
    default: return "none";
  }
}

// The current mesh's distance to the input is kept as two halves: from the input, one figure
// per input sample point (with the closest point of the current mesh), updated where an
// operator changed the mesh; towards the input, only the changed faces are measured (every
// other face was within the bound before and did not move).
// Adds `rings` rings of faces around the vertices flagged in `flags` (by vertex index).
template <class Mesh>
void grow_vertex_flags(const Mesh& m, std::vector<char>& flags, std::size_t rings)
{
  flags.resize(m.num_vertices(), 0);
  for(std::size_t k = 0; k < rings; ++k) {
    std::vector<char> grown = flags;
    for(auto f : m.faces()) {
      bool touches = false;
      for(auto x : vertices_around_face(m.halfedge(f), m)) touches = touches || flags[std::size_t(x)];
      if(touches)
        for(auto x : vertices_around_face(m.halfedge(f), m)) grown[std::size_t(x)] = 1;
    }
    flags.swap(grown);
  }
}

template <class Point>
class Fidelity_monitor
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index Vertex_index;
  typedef typename Mesh::Face_index Face_index;
  typedef Distance_triangle Triangle;
  typedef Distance_tree Tree;
  typedef Distance_point DPoint;

public:
  struct Bounds
  {
    bool enabled = true;
    double maximum_size_growth = 4;
    double maximum_hausdorff_distance = 0.01; // relative to the input's diagonal
    bool no_new_folded_quads = true;
  };
  // A candidate's verdict and, if it passed, what commit() records.
  struct Verdict
  {
    Fidelity_bound failed = Fidelity_bound::none;
    std::size_t folded_after = 0;
    std::vector<std::size_t> samples; // input samples whose closest face changed ...
    std::vector<double> distances;    // ... their new distances ...
    std::vector<std::uint32_t> owners; // ... and the uids of their new closest faces
    std::uint32_t next_uid = 0;
    explicit operator bool() const { return failed == Fidelity_bound::none; }
  };
  typedef typename Mesh::template Property_map<Face_index, std::uint32_t> Uid_map;
  static Uid_map uids(Mesh& m) { return m.template property_map<Face_index, std::uint32_t>("f:qms_fidelity_uid").first; }
  static Uid_map uids(const Mesh& m) { return uids(const_cast<Mesh&>(m)); }

  // `reference` is the input, `m` the current mesh, the input itself (same face indices):
  // `m` gets a face property, a uid per face that follows every garbage collection, so that
  // the samples of the input know which face of the current mesh is closest to them.
  Fidelity_monitor(const Fidelity_reference<Point>& reference, const Bounds& bounds, Mesh& m)
    : reference_(reference), bounds_(bounds)
  {
    // The checks keep 10 % of the distance bound as a margin against their sampling: the
    // final whole-mesh check (denser) then finds the result within the bound.
    limit_ = 0.9 * bounds_.maximum_hausdorff_distance * reference_.diagonal();
    spacing_ = reference_.diagonal() / 400.;
    auto uid = m.template add_property_map<Face_index, std::uint32_t>("f:qms_fidelity_uid", 0).first;
    // Samples of the input: its vertices, edge midpoints and quad centres, each once, owned by
    // a face it lies on (the final check samples densely; where the input is far from the
    // output is mostly at its corners and creases).
    for(Face_index f : m.faces()) {
      uid[f] = next_uid_++;
      samples_.push_back(to_distance_point(quad_centroid(quad_corners(f, m))));
      owner_.push_back(uid[f]);
    }
    for(auto e : m.edges()) {
      auto h = m.halfedge(e);
      if(m.is_border(h)) h = m.opposite(h);
      samples_.push_back(to_distance_point(CGAL::midpoint(m.point(m.source(h)), m.point(m.target(h)))));
      owner_.push_back(uid[m.face(h)]);
    }
    for(Vertex_index x : m.vertices()) {
      auto h = m.halfedge(x);
      if(m.is_border(h)) h = m.opposite(m.next(h)); // (a halfedge into x with a face)
      if(m.is_border(h)) continue;
      samples_.push_back(to_distance_point(m.point(x)));
      owner_.push_back(uid[m.face(h)]);
    }
    distance_.assign(samples_.size(), 0.);
    folded_ = reference_.folded_quads();
  }
  void remove(Mesh& m) { m.remove_property_map(uids(m)); }
  // The monitor of `m`, a mesh that is not the input itself (the optimizer's output, changed
  // further by the quad-loop reduction): the input's samples (each vertex, edge midpoint and
  // quad centre once) come from `reference`, whose triangles are its quads in pairs, and
  // every figure of `m` is measured afresh.
  struct From_reference {};
  Fidelity_monitor(const Fidelity_reference<Point>& reference, const Bounds& bounds, Mesh& m, From_reference)
    : reference_(reference), bounds_(bounds)
  {
    limit_ = 0.9 * bounds_.maximum_hausdorff_distance * reference_.diagonal();
    spacing_ = reference_.diagonal() / 400.;
    m.template add_property_map<Face_index, std::uint32_t>("f:qms_fidelity_uid", 0);
    typedef std::array<double, 3> Key;
    auto key = [](const DPoint& p) { return Key{{p.x(), p.y(), p.z()}}; };
    std::set<Key> corners;
    std::set<std::pair<Key, Key> > sides;
    const std::vector<Triangle>& t = reference_.triangles();
    for(std::size_t k = 0; k + 1 < t.size(); k += 2) {
      const std::array<DPoint, 4> q = {{t[k][0], t[k][1], t[k][2], t[k + 1][2]}};
      samples_.push_back(DPoint((q[0].x() + q[1].x() + q[2].x() + q[3].x()) / 4, (q[0].y() + q[1].y() + q[2].y() + q[3].y()) / 4,
                                (q[0].z() + q[1].z() + q[2].z() + q[3].z()) / 4));
      for(int i = 0; i < 4; ++i) {
        const Key a = key(q[i]), b = key(q[(i + 1) % 4]);
        if(sides.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a)).second)
          samples_.push_back(CGAL::midpoint(q[i], q[(i + 1) % 4]));
      }
    }
    for(std::size_t k = 0; k + 1 < t.size(); k += 2)
      for(const DPoint& p : {t[k][0], t[k][1], t[k][2], t[k + 1][2]})
        if(corners.insert(key(p)).second) samples_.push_back(p);
    owner_.assign(samples_.size(), 0);
    distance_.assign(samples_.size(), 0.);
    restart(m);
  }

  const Bounds& bounds() const { return bounds_; }

  // Whether the whole-mesh figures `f` (against `reference`) are within `bounds`.
  static bool within(const Bounds& bounds, const Fidelity_reference<Point>& reference, const Quad_mesh_fidelity& f)
  {
    return !bounds.enabled ||
           ((!bounds.no_new_folded_quads || f.folded_quads <= reference.folded_quads()) &&
            f.size_growth_max <= bounds.maximum_size_growth && f.hausdorff_relative <= bounds.maximum_hausdorff_distance);
  }
  bool within(const Quad_mesh_fidelity& f) const { return within(bounds_, reference_, f); }

  // The current mesh is `m` (after changes the checks did not see): every figure afresh.
  void restart(Mesh& m)
  {
    auto uid = uids(m);
    std::vector<Triangle> tris;
    std::vector<std::uint32_t> tri_uid;
    folded_ = 0;
    for(Face_index f : m.faces()) {
      uid[f] = next_uid_++;
      const auto p = quad_corners(f, m);
      folded_ += is_folded_quad(p) ? 1 : 0;
      add_triangles(p, tris);
      tri_uid.insert(tri_uid.end(), 2, uid[f]);
    }
    Tree tree(tris.begin(), tris.end());
    tree.accelerate_distance_queries();
    for(std::size_t i = 0; i < samples_.size(); ++i) {
      const auto c = tree.closest_point_and_primitive(samples_[i]);
      distance_[i] = std::sqrt(CGAL::squared_distance(samples_[i], c.first));
      owner_[i] = tri_uid[std::size_t(c.second - tris.begin())];
    }
  }

  // The verdict on `after`, the current mesh `before` changed on the vertices flagged in
  // `region_before` (by vertex index of `before`), which are those flagged in `region_after`
  // on `after`: every face that changed or moved has a flagged corner. The faces of `after`
  // around the change get new uids.
  Verdict check(const Mesh& before, const std::vector<char>& region_before, Mesh& after,
                const std::vector<char>& region_after) const
  {
    Verdict v;
    v.next_uid = next_uid_;
    auto region_faces = [](const Mesh& m, const std::vector<char>& flags, std::vector<Face_index>& out) {
      std::vector<char> seen(m.num_faces(), 0);
      for(Vertex_index x : m.vertices())
        if(std::size_t(x) < flags.size() && flags[std::size_t(x)])
          for(Face_index f : faces_around_target(m.halfedge(x), m))
            if(f != Mesh::null_face() && !seen[std::size_t(f)]) {
              seen[std::size_t(f)] = 1;
              out.push_back(f);
            }
    };
    std::vector<Face_index> old_faces, new_faces;
    region_faces(before, region_before, old_faces);
    region_faces(after, region_after, new_faces);
    std::size_t folded_before = 0, folded_after = 0;
    for(Face_index f : old_faces) folded_before += is_folded_quad(quad_corners(f, before)) ? 1 : 0;
    std::vector<Triangle> changed;
    bool grown = false;
    for(Face_index f : new_faces) {
      const auto p = quad_corners(f, after);
      folded_after += is_folded_quad(p) ? 1 : 0;
      grown = grown || (bounds_.enabled && reference_.grows_beyond(p, bounds_.maximum_size_growth));
      add_triangles(p, changed);
    }
    v.folded_after = folded_ + folded_after - (std::min)(folded_ + folded_after, folded_before);
    if(bounds_.enabled && bounds_.no_new_folded_quads && v.folded_after > reference_.folded_quads()) {
      v.failed = Fidelity_bound::folded_quads;
      return v;
    }
    if(grown) {
      v.failed = Fidelity_bound::size_growth;
      return v;
    }
    // Towards the input: the changed faces only (every other face was within the bound).
    if(bounds_.enabled && !changed.empty()) {
      Distance_hint hint = reference_.tree().closest_point_and_primitive(changed.front()[0]); // (each query starts from the last)
      for(const Triangle& t : changed) {
        if(triangle_distance_bound(t, reference_.tree(), limit_, 0.5 * spacing_, limit_, hint) > limit_) {
          v.failed = Fidelity_bound::hausdorff_distance;
          return v;
        }
      }
    }
    // From the input: the samples whose closest face was one of the old region's, against
    // the new region and two rings of faces around it (a sample whose closest face did not
    // change keeps it: its distance can only be smaller now).
    auto uid_before = uids(before);
    auto uid_after = uids(after);
    std::vector<std::uint32_t> stale;
    for(Face_index f : old_faces) stale.push_back(uid_before[f]);
    std::sort(stale.begin(), stale.end());
    for(Face_index f : new_faces) uid_after[f] = v.next_uid++;
    std::vector<char> around = region_after;
    grow_vertex_flags(after, around, 2);
    std::vector<Triangle> local;
    std::vector<std::uint32_t> local_uid;
    for(Face_index f : after.faces()) {
      bool touches = false;
      for(Vertex_index x : vertices_around_face(after.halfedge(f), after)) touches = touches || around[std::size_t(x)];
      if(!touches) continue;
      add_triangles(quad_corners(f, after), local);
      local_uid.insert(local_uid.end(), 2, uid_after[f]);
    }
    if(local.empty()) return v;
    Tree tree(local.begin(), local.end());
    tree.accelerate_distance_queries();
    typename Tree::Point_and_primitive_id c;
    for(std::size_t i = 0; i < samples_.size(); ++i) {
      if(!std::binary_search(stale.begin(), stale.end(), owner_[i])) continue;
      c = tree.closest_point_and_primitive(samples_[i]);
      const double d = std::sqrt(CGAL::squared_distance(samples_[i], c.first));
      if(bounds_.enabled && d > limit_) {
        v.failed = Fidelity_bound::hausdorff_distance;
        return v;
      }
      v.samples.push_back(i);
      v.distances.push_back(d);
      v.owners.push_back(local_uid[std::size_t(c.second - local.begin())]);
    }
    return v;
  }

  // Records a passed verdict: the checked mesh is now the current one.
  void commit(const Verdict& v)
  {
    folded_ = v.folded_after;
    next_uid_ = v.next_uid;
    for(std::size_t k = 0; k < v.samples.size(); ++k) {
      distance_[v.samples[k]] = v.distances[k];
      owner_[v.samples[k]] = v.owners[k];
    }
  }

private:
  static void add_triangles(const std::array<Point, 4>& p, std::vector<Triangle>& out)
  {
    const DPoint d0 = to_distance_point(p[0]), d1 = to_distance_point(p[1]), d2 = to_distance_point(p[2]),
                 d3 = to_distance_point(p[3]);
    out.emplace_back(d0, d1, d2);
    out.emplace_back(d0, d2, d3);
  }
  const Fidelity_reference<Point>& reference_;
  Bounds bounds_;
  double limit_ = 0, spacing_ = 0;
  std::vector<DPoint> samples_;
  std::vector<double> distance_;
  std::vector<std::uint32_t> owner_;
  std::uint32_t next_uid_ = 0;
  std::size_t folded_ = 0;
};

// The quad floor: `minimum_number_of_faces` alone if only it is given, otherwise the larger of
// it and `minimum_face_ratio` of the input's quads (while the bounds are on). With
// fidelity_bounds_of(), what the optimizer and the quad-loop reduction read of the bounds.
template <class NamedParameters>
std::size_t minimum_faces_of(const NamedParameters& np, std::size_t input_faces)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const std::size_t given = choose_parameter(get_parameter(np, internal_np::minimum_number_of_faces), std::size_t(0));
  const bool has_given = !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::minimum_number_of_faces_t>::value;
  const bool has_ratio = !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::minimum_face_ratio_t>::value;
  if((has_given && !has_ratio) || !choose_parameter(get_parameter(np, internal_np::respect_fidelity_bounds), true))
    return given;
  const double ratio = choose_parameter(get_parameter(np, internal_np::minimum_face_ratio), 0.7);
  return (std::max)(given, std::size_t(std::ceil((std::max)(0., ratio) * double(input_faces) - 1e-9)));
}

template <class Point, class NamedParameters>
typename Fidelity_monitor<Point>::Bounds fidelity_bounds_of(const NamedParameters& np)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  typename Fidelity_monitor<Point>::Bounds b;
  b.enabled = choose_parameter(get_parameter(np, internal_np::respect_fidelity_bounds), true);
  b.maximum_size_growth = choose_parameter(get_parameter(np, internal_np::maximum_size_growth), 4.0);
  b.maximum_hausdorff_distance = choose_parameter(get_parameter(np, internal_np::maximum_hausdorff_distance), 0.01);
  return b;
}

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
