// The optimizer's state on the user's mesh: its own copies of the user's flags and points as
// properties that follow every GP-operator and garbage collection, and the saved states it
// goes back to (the best one, the input).
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_STATE_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_STATE_H

#include <CGAL/Quad_mesh_structure/parameters.h>

#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/named_params_helper.h>
#include <CGAL/property_map.h>

#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class Mesh>
auto optimizer_features(Mesh& m)
{
  return m.template property_map<typename Mesh::Edge_index, bool>("e:qms_optimizer_feature").first;
}
template <class Mesh>
auto optimizer_constrained(Mesh& m)
{
  return m.template property_map<typename Mesh::Vertex_index, bool>("v:qms_optimizer_constrained").first;
}
// The named parameters of every GP-operator search and execution on `m`.
template <class Mesh>
auto optimizer_gp_parameters(Mesh& m, bool allow_merges)
{
  return parameters::edge_is_feature_map(optimizer_features(m), parameters::allow_singularity_merges(allow_merges,
           CGAL::parameters::vertex_is_constrained_map(optimizer_constrained(m))));
}

// Restores `m` to `snapshot` in place, keeping the user's property-map handles valid:
// Surface_mesh assignment would reallocate every property array.
template <class Point>
void restore_in_place(CGAL::Surface_mesh<Point>& m, const CGAL::Surface_mesh<Point>& snapshot)
{
  m.clear_without_removing_property_maps();
  m.join(snapshot);
}

// Collects the garbage of `m`; returns `flags` (by vertex index before) renumbered.
template <class Mesh>
std::vector<char> collect_garbage_keeping_flags(Mesh& m, std::vector<char> flags)
{
  flags.resize(m.num_vertices(), 0);
  for(std::size_t i = 0; i < flags.size(); ++i)
    if(flags[i] && m.is_removed(typename Mesh::Vertex_index(typename Mesh::size_type(i)))) flags[i] = 0;
  std::vector<char> out(m.number_of_vertices(), 0);
  auto remap = [&](const auto& vmap, const auto&, const auto&) {
    for(std::size_t i = 0; i < flags.size(); ++i)
      if(flags[i]) out[std::size_t(vmap[typename Mesh::Vertex_index(typename Mesh::size_type(i))])] = 1;
  };
  m.collect_garbage(remap);
  return out;
}

// Whether `a` and `b` have the same elements and incidences, index for index.
template <class Mesh>
bool same_connectivity(const Mesh& a, const Mesh& b)
{
  if(a.num_vertices() != b.num_vertices() || a.num_halfedges() != b.num_halfedges() || a.num_faces() != b.num_faces() ||
     a.has_garbage() || b.has_garbage())
    return false;
  for(auto h : a.halfedges())
    if(a.target(h) != b.target(h) || a.next(h) != b.next(h) || a.face(h) != b.face(h)) return false;
  return true;
}

// The user's feature and constrained flags of `pm` (named parameters `edge_is_feature_map`,
// `vertex_is_constrained_map`) as plain flags by element index, for runs on copies of `pm`.
template <class Mesh, class NamedParameters>
void user_flags(const Mesh& pm, const NamedParameters& np, std::vector<char>& feature, std::vector<char>& constrained)
{
  auto user_features = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, internal_np::edge_is_feature),
    CGAL::Constant_property_map<typename Mesh::Edge_index, bool>(false));
  auto user_constrained = CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_is_constrained),
    CGAL::Constant_property_map<typename Mesh::Vertex_index, bool>(false));
  feature.assign(pm.number_of_edges(), 0);
  constrained.assign(pm.number_of_vertices(), 0);
  for(auto e : pm.edges()) feature[std::size_t(e)] = get(user_features, e) ? 1 : 0;
  for(auto v : pm.vertices()) constrained[std::size_t(v)] = get(user_constrained, v) ? 1 : 0;
}

// The optimizer's own properties of `pm` for one run: the user's feature and constrained
// flags, and, with a user's vertex_point_map, the user's positions in pm's points (pm's own
// points wait in a property). give_back() hands the results to the user's maps and removes
// what the run added.
template <class Point, class NamedParameters>
class Own_property_maps
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;

public:
  static constexpr bool user_points =
    !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::vertex_point_t>::value;

  Own_property_maps(Mesh& pm, const NamedParameters& np)
    : pm_(pm),
      user_features_(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, internal_np::edge_is_feature),
                                                        CGAL::Constant_property_map<Edge_index, bool>(false))),
      user_vpm_(CGAL::parameters::choose_parameter(CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_point),
                                                   get_property_map(CGAL::vertex_point, pm)))
  {
    if(user_points) {
      own_points_ = pm.template add_property_map<Vertex_index, Point>("v:qms_optimizer_own_point").first;
      for(auto v : pm.vertices()) {
        own_points_[v] = pm.point(v);
        pm.point(v) = get(user_vpm_, v);
      }
    }
  }
  // The flags, added once the input is saved.
  template <class NP>
  void add_flags(const NP& np)
  {
    auto user_constrained = CGAL::parameters::choose_parameter(
      CGAL::parameters::get_parameter(np, CGAL::internal_np::vertex_is_constrained),
      CGAL::Constant_property_map<Vertex_index, bool>(false));
    features_ = pm_.template add_property_map<Edge_index, bool>("e:qms_optimizer_feature", false).first;
    constrained_ = pm_.template add_property_map<Vertex_index, bool>("v:qms_optimizer_constrained", false).first;
    for(auto e : pm_.edges()) features_[e] = bool(get(user_features_, e));
    for(auto v : pm_.vertices()) constrained_[v] = bool(get(user_constrained, v));
  }
  auto features() const { return features_; }
  auto constrained() const { return constrained_; }
  // Hands the updated feature flags back to the user's map.
  void put_features() const
  {
    for(auto e : pm_.edges()) put(user_features_, e, features_[e]);
  }
  void give_back()
  {
    pm_.remove_property_map(features_);
    pm_.remove_property_map(constrained_);
    auto uid = pm_.template property_map<typename Mesh::Face_index, std::uint32_t>("f:qms_fidelity_uid");
    if(uid.second) pm_.remove_property_map(uid.first); // (Fidelity_monitor's)
    if(user_points) { // results to the user's map (which may be pm's own points), own points back
      std::vector<Point> result;
      result.reserve(pm_.number_of_vertices());
      for(auto v : pm_.vertices()) result.push_back(pm_.point(v));
      for(auto v : pm_.vertices()) pm_.point(v) = own_points_[v];
      pm_.remove_property_map(own_points_);
      std::size_t i = 0;
      for(auto v : pm_.vertices()) put(user_vpm_, v, result[i++]);
    }
  }

private:
  Mesh& pm_;
  std::decay_t<decltype(CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(std::declval<const NamedParameters&>(), internal_np::edge_is_feature),
    CGAL::Constant_property_map<Edge_index, bool>(false)))> user_features_;
  std::decay_t<decltype(CGAL::parameters::choose_parameter(
    CGAL::parameters::get_parameter(std::declval<const NamedParameters&>(), CGAL::internal_np::vertex_point),
    get_property_map(CGAL::vertex_point, std::declval<Mesh&>())))> user_vpm_;
  typename Mesh::template Property_map<Vertex_index, Point> own_points_;
  typename Mesh::template Property_map<Edge_index, bool> features_;
  typename Mesh::template Property_map<Vertex_index, bool> constrained_;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
