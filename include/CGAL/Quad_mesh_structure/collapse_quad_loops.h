// Quad-loop reduction (Bommes et al. 2011, Section 4, FANDISK: "we collapsed all face-loops
// that did not lead to singularity merges or collapsing features"): after helix removal,
// greedy poly-chord collapses that lower the base-complex patch count, keep every singular
// vertex with its valence and off the feature lines, collapse no feature edge and keep the
// fidelity bounds against the original input.
#ifndef CGAL_QUAD_MESH_STRUCTURE_COLLAPSE_QUAD_LOOPS_H
#define CGAL_QUAD_MESH_STRUCTURE_COLLAPSE_QUAD_LOOPS_H

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/check_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/dual_halfedge.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/poly_chord_collapse.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>
#include <CGAL/Quad_mesh_structure/internal/fidelity_monitor.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/disjoint_operators.h>
#include <CGAL/Quad_mesh_structure/internal/patch_count.h>

#include <CGAL/Named_function_parameters.h>
#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/property_map.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The closed poly-chords of a mesh that `collapse_quad_loops()` did not collapse, by the
/// first rule or bound that refused each (one per poly-chord, checked in this order).
struct Quad_loop_refusals
{
  std::size_t feature_edge = 0;          ///< it crosses a feature edge (its collapse would collapse it)
  std::size_t singularity_merge = 0;     ///< its collapse merges singular vertices (or changes a valence)
  std::size_t singular_onto_feature = 0; ///< its collapse moves a singular vertex onto a feature line or the boundary
  std::size_t not_executable = 0;        ///< no valid collapse (link condition, two feature lines merged, frozen, ...)
  std::size_t not_improving = 0;         ///< its collapse does not lower the patch count
  std::size_t face_ratio = 0;            ///< it would leave fewer quads than the quad floor
  std::size_t folded_quads = 0;          ///< more folded quads than the input after it (and its smoothing)
  std::size_t size_growth = 0;           ///< a quad grows beyond `maximum_size_growth` of the input's local size
  std::size_t hausdorff_distance = 0;    ///< farther from the input than `maximum_hausdorff_distance`
  std::size_t invariants = 0;            ///< the whole-mesh check after execution failed (a guard; 0 expected)
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// What `collapse_quad_loops()` did.
struct Quad_loop_reduction_report
{
  /// `Mesh_defect::none`, or why the mesh (or the reference mesh) was refused; the mesh is then untouched
  Mesh_defect defect = Mesh_defect::none;
  std::string message;            ///< the defect's explanation (empty without one)
  std::size_t collapses = 0;      ///< poly-chords collapsed (in the returned mesh)
  std::size_t rounds = 0;         ///< greedy rounds (each evaluates every closed poly-chord)
  std::size_t candidates_evaluated = 0; ///< poly-chord collapses trial-executed and counted
  std::size_t bound_checks = 0;   ///< candidates executed on a copy, smoothed and checked against the bounds
  /// base-complex patches before and after (separatrices and boundary: the paper's figure)
  std::size_t patches_before = 0, patches_after = 0;
  /// the same with the feature edges as extra patch borders
  std::size_t patches_with_features_before = 0, patches_with_features_after = 0;
  /// quads before
  std::size_t faces_before = 0, faces_after = 0;
  std::size_t minimum_faces = 0;  ///< the quad floor the collapses kept
  std::size_t singular_vertices = 0; ///< singular vertices (the same before and after)
  std::size_t poly_chords = 0;    ///< closed poly-chords evaluated in the last round
  /// the poly-chords of the last round that were refused, by rule or bound
  Quad_loop_refusals refused;
  /// the bound figures of the mesh against the reference, before and after
  Quad_mesh_fidelity fidelity_before, fidelity_after;
  /// why it ended: `no_improving_collapse`, `maximum_number_of_operations`,
  /// `input_outside_bounds` (the mesh broke the bounds before any collapse: nothing done),
  /// `final_check` (the whole result broke the bounds; fewer collapses were kept), or
  /// `invalid_input`
  std::string stopped_by;
  double seconds = 0;             ///< total
  /// \var patches_after
  /// the same after
  /// \var patches_with_features_after
  /// the same after
  /// \var faces_after
  /// quads after
  /// \var fidelity_after
  /// the same after
};

namespace internal {

// The settings collapse_quad_loops() reads from its named parameters.
struct Quad_loop_settings
{
  bool bounds_enabled = true;
  double maximum_size_growth = 4, maximum_hausdorff_distance = 0.01;
  unsigned int smoothing = 2;
  std::size_t maximum_collapses = (std::numeric_limits<std::size_t>::max)();
  // Whether feature vertices slide along their crease when smoothed (false when the smoothing
  // reference has no creases to slide along: they then stay).
  bool slide_creases = true;
};

// The vertices smoothing must not move: the constrained ones, and the feature vertices when
// they do not slide.
template <class Mesh>
struct Quad_loop_fixed_map
{
  typedef typename Mesh::Vertex_index key_type;
  typedef bool value_type;
  typedef bool reference;
  typedef boost::readable_property_map_tag category;
  const Mesh* m = nullptr;
  typename Mesh::template Property_map<typename Mesh::Edge_index, bool> feature;
  typename Mesh::template Property_map<key_type, bool> constrained;
  bool slide = true;
  friend bool get(const Quad_loop_fixed_map& p, key_type v)
  {
    if(p.constrained[v]) return true;
    if(p.slide) return false;
    for(auto h : halfedges_around_target(p.m->halfedge(v), *p.m))
      if(p.feature[p.m->edge(h)]) return true;
    return false;
  }
};

template <class NamedParameters>
Quad_loop_settings quad_loop_settings(const NamedParameters& np)
{
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  Quad_loop_settings s;
  s.bounds_enabled = choose_parameter(get_parameter(np, internal_np::respect_fidelity_bounds), true);
  s.maximum_size_growth = choose_parameter(get_parameter(np, internal_np::maximum_size_growth), 4.0);
  s.maximum_hausdorff_distance = choose_parameter(get_parameter(np, internal_np::maximum_hausdorff_distance), 0.01);
  s.smoothing = choose_parameter(get_parameter(np, internal_np::number_of_smoothing_iterations), 2u);
  s.maximum_collapses = choose_parameter(get_parameter(np, internal_np::maximum_number_of_operations),
                                         (std::numeric_limits<std::size_t>::max)());
  return s;
}

// The greedy of collapse_quad_loops() on `pm` (garbage-collected, all quads), which carries
// the flags in the properties "e:qms_loop_feature" and "v:qms_loop_constrained".
template <class Point>
class Quad_loop_reducer
{
public:
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index Vertex_index;
  typedef typename Mesh::Halfedge_index Halfedge_index;
  typedef typename Mesh::Edge_index Edge_index;
  typedef Fidelity_monitor<Point> Monitor;

  static auto features(Mesh& m) { return m.template property_map<Edge_index, bool>("e:qms_loop_feature").first; }
  static auto constrained(Mesh& m) { return m.template property_map<Vertex_index, bool>("v:qms_loop_constrained").first; }
  static auto gp_parameters(Mesh& m)
  {
    return parameters::edge_is_feature_map(features(m), parameters::allow_singularity_merges(false,
             CGAL::parameters::vertex_is_constrained_map(constrained(m))));
  }

  Quad_loop_reducer(Mesh& pm, const Fidelity_reference<Point>& fidelity_reference,
                    const Smoothing_reference<Point>& smoothing_reference, std::size_t minimum_faces,
                    const Quad_loop_settings& settings, Quad_loop_reduction_report& report)
    : pm_(pm), fref_(fidelity_reference), sref_(smoothing_reference), minimum_faces_(minimum_faces),
      settings_(settings), report_(report)
  {
    bounds_.enabled = settings.bounds_enabled;
    bounds_.maximum_size_growth = settings.maximum_size_growth;
    bounds_.maximum_hausdorff_distance = settings.maximum_hausdorff_distance;
  }

  // Runs the greedy; the mesh is always a state that passed every check.
  void run()
  {
    signature_ = singular_valences(pm_);
    singular_on_lines_ = singular_vertices_on_lines(pm_);
    Monitor monitor(fref_, bounds_, pm_, typename Monitor::From_reference());
    monitor_ = &monitor;
    struct Clear { Monitor*& m; ~Clear() { m = nullptr; } } clear{monitor_};
    for(;;) {
      if(report_.collapses >= settings_.maximum_collapses) {
        report_.stopped_by = "maximum_number_of_operations";
        break;
      }
      ++report_.rounds;
      if(!round()) {
        report_.stopped_by = "no_improving_collapse";
        break;
      }
    }
  }

  // The collapses applied, in order (each on the state the one before it left), for replay().
  const std::vector<GP_operator<Mesh> >& history() const { return history_; }

  // Applies `op` to `pm_` as the greedy does (execution, garbage collection, smoothing around
  // it), without the checks: reproduces an accepted state from the one before it.
  bool replay(const GP_operator<Mesh>& op)
  {
    Trial t;
    if(!execute_and_smooth(op, t)) return false;
    commit_copy(*t.mesh);
    return true;
  }

  // Singular vertices on a feature line or the boundary.
  static std::size_t singular_vertices_on_lines(Mesh& m)
  {
    auto f = features(m);
    std::size_t n = 0;
    for(Vertex_index v : m.vertices())
      n += (is_singular_vertex(v, m) && on_line(v, m, f)) ? 1 : 0;
    return n;
  }
  static std::size_t number_of_feature_edges(Mesh& m)
  {
    auto f = features(m);
    std::size_t n = 0;
    for(Edge_index e : m.edges()) n += f[e] ? 1 : 0;
    return n;
  }

private:
  struct Candidate
  {
    GP_operator<Mesh> op;
    std::size_t patches_after = 0, removed_faces = 0, order = 0;
    double score = 0;
  };
  struct Trial
  {
    std::unique_ptr<Mesh> mesh;
    std::vector<char> region, region_after;
  };

  template <class FeatureMap>
  static bool on_line(Vertex_index v, const Mesh& m, const FeatureMap& f)
  {
    for(Halfedge_index h : halfedges_around_target(m.halfedge(v), m))
      if(f[m.edge(h)] || m.is_border(m.edge(h))) return true;
    return false;
  }

  // The edges of the poly-chord through `h` in both directions up to the boundary (an open one)
  // or around (a closed one), so that every poly-chord is visited once.
  static void mark_poly_chord(const Mesh& m, Halfedge_index h, std::vector<char>& seen)
  {
    for(Halfedge_index start : {h, m.opposite(h)}) {
      Halfedge_index x = start;
      std::size_t guard = 0;
      while(x != Mesh::null_halfedge() && !m.is_border(x) && guard++ <= m.num_halfedges()) {
        seen[std::size_t(m.edge(x))] = 1;
        x = next_dual_halfedge(x, Turn::straight, m);
        if(x == start) return;
      }
    }
  }

  // The rules a collapse must keep that the poly-chord alone decides: which of them refuses
  // `loop` (nullptr: none). Each step collapses the edge it crosses and merges its two ends.
  const char* static_refusal(const std::vector<Halfedge_index>& loop)
  {
    auto f = features(pm_);
    for(Halfedge_index h : loop)
      if(f[pm_.edge(h)]) return "feature_edge";
    for(Halfedge_index h : loop) {
      const Vertex_index a = pm_.source(h), b = pm_.target(h);
      const bool sa = is_singular_vertex(a, pm_), sb = is_singular_vertex(b, pm_);
      if(sa && sb) return "singularity_merge";
      // The executor keeps the vertex on a line where it is: a singular vertex off the lines
      // merged with one on a line would end on it.
      if((sa && !on_line(a, pm_, f) && on_line(b, pm_, f)) || (sb && !on_line(b, pm_, f) && on_line(a, pm_, f)))
        return "singular_onto_feature";
    }
    return nullptr;
  }

  void refuse(const char* rule)
  {
    Quad_loop_refusals& r = report_.refused;
    const std::string s(rule);
    if(s == "feature_edge") ++r.feature_edge;
    else if(s == "singularity_merge") ++r.singularity_merge;
    else if(s == "singular_onto_feature") ++r.singular_onto_feature;
    else if(s == "not_executable") ++r.not_executable;
    else if(s == "not_improving") ++r.not_improving;
    else if(s == "face_ratio") ++r.face_ratio;
    else if(s == "invariants") ++r.invariants;
  }
  void refuse(Fidelity_bound b)
  {
    Quad_loop_refusals& r = report_.refused;
    if(b == Fidelity_bound::folded_quads) ++r.folded_quads;
    else if(b == Fidelity_bound::size_growth) ++r.size_growth;
    else if(b == Fidelity_bound::hausdorff_distance) ++r.hausdorff_distance;
    else if(b == Fidelity_bound::face_ratio) ++r.face_ratio;
  }

  // One greedy round: every closed poly-chord is trial-executed and counted, the improving ones
  // are checked best first, and the first within the bounds is applied. False if none was.
  bool round()
  {
    report_.refused = Quad_loop_refusals();
    report_.poly_chords = 0;
    Patch_layout<Point> layout;
    layout.build(pm_);
    const std::size_t patches = layout.number_of_patches();
    const std::size_t faces = pm_.number_of_faces();
    std::vector<Candidate> improving;
    {
      GP_operator_finder<Mesh> finder(pm_, gp_parameters(pm_));
      std::vector<char> seen(pm_.num_edges(), 0);
      for(Halfedge_index h : pm_.halfedges()) {
        if(seen[std::size_t(pm_.edge(h))]) continue;
        mark_poly_chord(pm_, h, seen);
        const std::vector<Halfedge_index> loop = poly_chord(pm_, h);
        if(loop.empty()) continue; // open: no collapse keeps the boundary
        ++report_.poly_chords;
        if(const char* rule = static_refusal(loop)) { refuse(rule); continue; }
        GP_execution_status failure = GP_execution_status::success;
        auto op = internal::poly_chord_collapse_trial(std::as_const(pm_), finder, loop, &failure);
        if(!op) {
          refuse(failure == GP_execution_status::singularity_merge || failure == GP_execution_status::singularities_changed
                   ? "singularity_merge" : "not_executable");
          continue;
        }
        ++report_.candidates_evaluated;
        std::size_t after = 0;
        {
          struct Rollback { GP_operator_finder<Mesh>& f; ~Rollback() { f.rollback(); } } guard{finder};
          auto removed = [&](auto x) { return finder.removed_by_trial(x); };
          after = counter_(layout, pm_, finder.last_trial(), removed);
        }
        const std::size_t lost = op->predicted_removed_faces;
        if(after >= patches) { refuse("not_improving"); continue; }
        if(faces < minimum_faces_ + lost) { refuse("face_ratio"); continue; }
        Candidate c;
        c.op = std::move(*op);
        c.patches_after = after;
        c.removed_faces = lost;
        c.order = improving.size();
        c.score = double(patches - after) / double((std::max)(std::size_t(1), lost));
        improving.push_back(std::move(c));
      }
    }
    // Most patches removed per quad lost first; then fewer quads lost; then mesh order.
    std::sort(improving.begin(), improving.end(), [](const Candidate& a, const Candidate& b) {
      if(a.score != b.score) return a.score > b.score;
      if(a.removed_faces != b.removed_faces) return a.removed_faces < b.removed_faces;
      return a.order < b.order;
    });
    for(std::size_t k = 0; k < improving.size(); ++k) {
      Trial t;
      ++report_.bound_checks;
      if(!execute_and_smooth(improving[k].op, t)) { refuse("not_executable"); continue; }
      if(!whole_invariants(*t.mesh)) { refuse("invariants"); continue; }
      typename Monitor::Verdict v = monitor_->check(pm_, t.region, *t.mesh, t.region_after);
      if(!v) { refuse(v.failed); continue; }
      commit_copy(*t.mesh);
      monitor_->commit(v);
      history_.push_back(improving[k].op);
      ++report_.collapses;
      // The candidates after it were counted on the state before: the next round recounts.
      return true;
    }
    return false;
  }

  // The collapse of `op` on a copy of pm_, garbage-collected and smoothed around its path
  // (as the optimizer smooths a candidate): `t.region` flags the vertices of pm_ it changed,
  // `t.region_after` the same on the copy.
  bool execute_and_smooth(const GP_operator<Mesh>& op, Trial& t)
  {
    t.region.assign(pm_.num_vertices(), 0);
    block_around(pm_, op, t.region);
    grow_vertex_flags(pm_, t.region, 2);
    t.mesh.reset(new Mesh(pm_));
    if(!execute_gp_operator(*t.mesh, op, gp_parameters(*t.mesh))) return false;
    // Garbage collection renumbers the vertices: the flags follow.
    std::vector<char> flags = t.region;
    flags.resize(t.mesh->num_vertices(), 0);
    for(std::size_t i = 0; i < flags.size(); ++i)
      if(flags[i] && t.mesh->is_removed(Vertex_index(typename Mesh::size_type(i)))) flags[i] = 0;
    t.region_after.assign(t.mesh->number_of_vertices(), 0);
    auto remap = [&](const auto& vmap, const auto&, const auto&) {
      for(std::size_t i = 0; i < flags.size(); ++i)
        if(flags[i]) t.region_after[std::size_t(vmap[Vertex_index(typename Mesh::size_type(i))])] = 1;
    };
    t.mesh->collect_garbage(remap);
    if(settings_.smoothing > 0)
      smooth_tangentially_some(*t.mesh, sref_, smoothing_parameters(*t.mesh, settings_.smoothing, settings_.slide_creases),
                               &t.region_after);
    return true;
  }

public:
  static auto smoothing_parameters(Mesh& m, unsigned int iterations, bool slide_creases)
  {
    Quad_loop_fixed_map<Mesh> fixed;
    fixed.m = &m;
    fixed.feature = features(m);
    fixed.constrained = constrained(m);
    fixed.slide = slide_creases;
    return parameters::edge_is_feature_map(features(m),
             CGAL::parameters::vertex_is_constrained_map(fixed).number_of_iterations(iterations));
  }

private:
  // The promises checked on the whole mesh (independent of how the collapse was chosen): the
  // same singular valences, no singular vertex newly on a line, no feature edge lost.
  bool whole_invariants(Mesh& m) const
  {
    return singular_valences(m) == signature_ && singular_vertices_on_lines(m) == singular_on_lines_ &&
           number_of_feature_edges(m) == number_of_feature_edges(pm_);
  }

  // pm_ becomes `m` in place (the user's property-map handles stay valid).
  void commit_copy(const Mesh& m)
  {
    pm_.clear_without_removing_property_maps();
    pm_.join(m);
  }

  Mesh& pm_;
  const Fidelity_reference<Point>& fref_;
  const Smoothing_reference<Point>& sref_;
  std::size_t minimum_faces_;
  Quad_loop_settings settings_;
  Quad_loop_reduction_report& report_;
  typename Monitor::Bounds bounds_;
  Monitor* monitor_ = nullptr;
  std::map<std::pair<bool, unsigned int>, std::size_t> signature_;
  std::size_t singular_on_lines_ = 0;
  Incremental_patch_counter<Point> counter_;
  std::vector<GP_operator<Mesh> > history_;
};

// The patches of `m` without and with its feature edges ("e:qms_loop_feature").
template <class Point>
std::pair<std::size_t, std::size_t> quad_loop_patches(CGAL::Surface_mesh<Point>& m)
{
  std::vector<char> sep(m.num_edges(), 0);
  std::vector<std::size_t> patch(m.num_faces(), 0);
  auto sep_map = boost::make_iterator_property_map(sep.begin(), get(CGAL::edge_index, m));
  auto patch_map = boost::make_iterator_property_map(patch.begin(), get(CGAL::face_index, m));
  const std::size_t plain = compute_base_complex(m, sep_map, patch_map).number_of_patches;
  const std::size_t with = compute_base_complex(m, sep_map, patch_map,
    parameters::edge_is_feature_map(Quad_loop_reducer<Point>::features(m))).number_of_patches;
  return std::make_pair(plain, with);
}

// Why `m` cannot be worked on (an empty message if it can): check_quad_mesh() and finite
// coordinates.
template <class Point>
Mesh_check quad_loop_input_check(const CGAL::Surface_mesh<Point>& m)
{
  Mesh_check c = check_quad_mesh(m);
  if(!c) return c;
  for(auto v : m.vertices()) {
    const Point& p = m.point(v);
    if(!std::isfinite(CGAL::to_double(p.x())) || !std::isfinite(CGAL::to_double(p.y())) ||
       !std::isfinite(CGAL::to_double(p.z())))
      return Mesh_check{Mesh_defect::non_finite_coordinate, "vertex " + std::to_string(std::size_t(v)) +
                                                              " has a non-finite coordinate"};
  }
  return c;
}

/// The quad-loop reduction of `pm` against the original input, given by its fidelity
/// reference and its smoothing reference (both built once from the input, with the input's
/// feature edges for the latter), with the quad floor `minimum_faces`: what
/// `collapse_quad_loops()` does after building them, and what the optimizer calls after its
/// helix removal. Named parameters: `edge_is_feature_map` and `vertex_is_constrained_map`
/// (of `pm`; the feature map is updated where collapses glue edges), `respect_fidelity_bounds`,
/// `maximum_size_growth`, `maximum_hausdorff_distance`, `number_of_smoothing_iterations`,
/// `maximum_number_of_operations` (collapses). `slide_creases`: whether feature vertices
/// slide along the creases of `smoothing_reference` (false if it has none: they stay). On
/// failure (an exception) `pm` is restored.
template <class Point, class NamedParameters = parameters::Default>
Quad_loop_reduction_report collapse_quad_loops_within(CGAL::Surface_mesh<Point>& pm,
                                                      const Fidelity_reference<Point>& fidelity_reference,
                                                      const Smoothing_reference<Point>& smoothing_reference,
                                                      std::size_t minimum_faces,
                                                      const NamedParameters& np = parameters::default_values(),
                                                      bool slide_creases = true)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  typedef typename Mesh::Face_index Face_index;
  typedef Quad_loop_reducer<Point> Reducer;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  CGAL::Real_timer total;
  total.start();
  Quad_loop_reduction_report report;
  report.minimum_faces = minimum_faces;
  const Mesh_check check = quad_loop_input_check(pm);
  if(!check || fidelity_reference.triangles().empty()) {
    report.defect = check ? Mesh_defect::empty_mesh : check.defect;
    report.message = check ? "the reference has no quad" : check.message;
    report.stopped_by = "invalid_input";
    report.faces_before = report.faces_after = pm.number_of_faces();
    return report;
  }
  if(pm.has_garbage()) pm.collect_garbage();
  Quad_loop_settings settings = quad_loop_settings(np);
  settings.slide_creases = slide_creases;

  // Our own copies of the user's flags, as properties of pm: they follow every collapse
  // (a glued feature edge stays a feature) and every garbage collection.
  auto user_features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                        CGAL::Constant_property_map<Edge_index, bool>(false));
  auto user_constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                           CGAL::Constant_property_map<Vertex_index, bool>(false));
  const Mesh entry = pm; // the state to restore on failure
  auto features = pm.template add_property_map<Edge_index, bool>("e:qms_loop_feature", false).first;
  auto constrained = pm.template add_property_map<Vertex_index, bool>("v:qms_loop_constrained", false).first;
  const bool had_uids = pm.template property_map<Face_index, std::uint32_t>("f:qms_fidelity_uid").second;
  for(Edge_index e : pm.edges()) features[e] = bool(get(user_features, e));
  for(Vertex_index v : pm.vertices()) constrained[v] = bool(get(user_constrained, v));
  auto remove_own_maps = [&]() {
    pm.remove_property_map(features);
    pm.remove_property_map(constrained);
    auto uid = pm.template property_map<Face_index, std::uint32_t>("f:qms_fidelity_uid");
    if(uid.second && !had_uids) pm.remove_property_map(uid.first);
  };
  auto restore = [&](const Mesh& state) {
    pm.clear_without_removing_property_maps();
    pm.join(state);
  };
  try {
    report.faces_before = pm.number_of_faces();
    const auto before = quad_loop_patches(pm);
    report.patches_before = before.first;
    report.patches_with_features_before = before.second;
    for(Vertex_index v : pm.vertices()) report.singular_vertices += is_singular_vertex(v, pm) ? 1 : 0;
    const bool two_threads = false; // (deterministic and on the caller's core)
    report.fidelity_before = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, two_threads);
    typename Fidelity_monitor<Point>::Bounds bounds;
    bounds.enabled = settings.bounds_enabled;
    bounds.maximum_size_growth = settings.maximum_size_growth;
    bounds.maximum_hausdorff_distance = settings.maximum_hausdorff_distance;
    auto within = [&](const Quad_mesh_fidelity& f) {
      return Fidelity_monitor<Point>::within(bounds, fidelity_reference, f) &&
             (!settings.bounds_enabled || pm.number_of_faces() >= minimum_faces);
    };
    if(!within(report.fidelity_before)) {
      report.stopped_by = "input_outside_bounds";
      report.fidelity_after = report.fidelity_before;
    } else {
      const Mesh start = pm; // (with our flags: the replays start here)
      Reducer reducer(pm, fidelity_reference, smoothing_reference, minimum_faces, settings, report);
      reducer.run();
      report.fidelity_after = report.fidelity_before;
      if(report.collapses > 0) {
        // The final relaxation everywhere (as the optimizer's), kept only if the whole mesh is
        // still within the bounds; otherwise the state before it. If even that fails (the
        // per-collapse checks sample less densely), fewer collapses, replayed from the start.
        const Mesh unsmoothed = pm;
        if(settings.smoothing > 0)
          smooth_tangentially(pm, smoothing_reference, Reducer::smoothing_parameters(pm, 2 * settings.smoothing, settings.slide_creases));
        report.fidelity_after = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, two_threads);
        if(!within(report.fidelity_after)) {
          restore(unsmoothed);
          report.fidelity_after = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, two_threads);
        }
        std::size_t kept = report.collapses;
        while(!within(report.fidelity_after) && kept > 0) {
          --kept;
          restore(start);
          Reducer replay(pm, fidelity_reference, smoothing_reference, minimum_faces, settings, report);
          for(std::size_t k = 0; k < kept; ++k)
            if(!replay.replay(reducer.history()[k]))
              throw std::logic_error("collapse_quad_loops: an accepted collapse did not replay");
          report.fidelity_after = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, two_threads);
        }
        if(kept != report.collapses) {
          report.collapses = kept;
          report.stopped_by = "final_check";
        }
      }
    }
    report.faces_after = pm.number_of_faces();
    const auto after = quad_loop_patches(pm);
    report.patches_after = after.first;
    report.patches_with_features_after = after.second;
    // Hand the updated feature flags back to the user's map.
    for(Edge_index e : pm.edges()) put(user_features, e, bool(features[e]));
  } catch(...) {
    restore(entry);
    remove_own_maps();
    throw;
  }
  remove_own_maps();
  report.seconds = total.time();
  return report;
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// The quad-loop reduction of the paper's FANDISK experiment (Section 4), meant for the
/// output of `optimize_base_complex()`: collapses closed poly-chords (quad loops, see
/// `collapse_poly_chord()`) greedily, the most base-complex patches removed per quad lost
/// first, until no collapse is left that
/// - lowers the number of patches (separatrices and boundary, as `compute_base_complex()`
///   without features counts them),
/// - merges no singular vertices: every singular vertex keeps its valence (only positions change),
/// - moves no singular vertex onto a feature line or the boundary, and collapses no feature edge,
/// - keeps the fidelity bounds against the reference mesh (by default `pm` as it is at the
///   call; pass the original input of the optimization): no more folded quads than it,
///   no quad larger than `maximum_size_growth` times its local quad area, a two-sided
///   Hausdorff distance of at most `maximum_hausdorff_distance` of its diagonal, and at least
///   the quad floor (`minimum_face_ratio` of the reference's quads, or `minimum_number_of_faces`).
///
/// Every poly-chord of every round is trial-executed and its patches counted; the best ones
/// are executed on a copy, smoothed around their path (feature vertices slide along their
/// crease) and checked against the bounds on the region they changed; the first within them
/// is applied. A final relaxation everywhere is kept if the whole result is within the bounds,
/// which are checked on the whole result (fewer collapses are kept if it is not).
/// Deterministic. A mesh that is not a valid all-quad mesh (`check_quad_mesh()`, finite
/// coordinates) is not changed: the report says why. If an exception leaves the function,
/// `pm` is as it was. `pm`'s own points are used (no `vertex_point_map`).
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges of `pm`: never collapsed, singular vertices are kept off
///       them; updated where collapses glue edges}
///     \cgalParamType{a model of `ReadWritePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
///   \cgalParamNBegin{vertex_is_constrained_map}
///     \cgalParamDescription{vertices that are never merged or moved}
///     \cgalParamType{a model of `ReadablePropertyMap` with `vertex_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no constrained vertex}
///   \cgalParamNEnd
///   \cgalParamNBegin{reference_mesh}
///     \cgalParamDescription{the mesh the bounds are measured against and smoothing projects onto
///       (the optimizer's input), held by reference}
///     \cgalParamType{`CGAL::Surface_mesh<Point>`}
///     \cgalParamDefault{a copy of `pm` at the call}
///   \cgalParamNEnd
///   \cgalParamNBegin{reference_edge_is_feature_map}
///     \cgalParamDescription{feature edges of `reference_mesh`, the creases feature vertices
///       slide along; without it, and with features on `pm`, feature vertices are not moved
///       by the smoothing}
///     \cgalParamType{a model of `ReadablePropertyMap` with the reference's `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{`edge_is_feature_map` without `reference_mesh`, else none}
///   \cgalParamNEnd
///   \cgalParamNBegin{respect_fidelity_bounds}
///     \cgalParamDescription{whether the bounds (and the quad floor of `minimum_face_ratio`) apply}
///     \cgalParamType{bool}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_size_growth}
///     \cgalParamDescription{largest quad area over the reference's local quad area}
///     \cgalParamType{double}
///     \cgalParamDefault{`4`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_hausdorff_distance}
///     \cgalParamDescription{largest two-sided Hausdorff distance, over the reference's bounding-box diagonal}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.01`}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_face_ratio}
///     \cgalParamDescription{the fraction of the reference's quads that must remain}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.7`}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_number_of_faces}
///     \cgalParamDescription{quads that must remain (replaces `minimum_face_ratio` when given alone)}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{`0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_smoothing_iterations}
///     \cgalParamDescription{tangential smoothing iterations around each collapse (twice as many
///       in the final relaxation)}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`2`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_number_of_operations}
///     \cgalParamDescription{upper bound on the collapses}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{unlimited}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class Point, class NamedParameters = parameters::Default>
Quad_loop_reduction_report collapse_quad_loops(CGAL::Surface_mesh<Point>& pm,
                                               const NamedParameters& np = parameters::default_values())
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  constexpr bool has_reference =
    !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::reference_mesh_t>::value;
  constexpr bool has_reference_features =
    !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::reference_edge_is_feature_t>::value;
  constexpr bool has_features =
    !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::edge_is_feature_t>::value;
  auto refuse = [&](const Mesh_check& c, const std::string& what) {
    Quad_loop_reduction_report r;
    r.defect = c.defect;
    r.message = what + c.message;
    r.stopped_by = "invalid_input";
    r.faces_before = r.faces_after = pm.number_of_faces();
    return r;
  };
  const Mesh_check check = internal::quad_loop_input_check(pm);
  if(!check) return refuse(check, "");
  std::unique_ptr<Mesh> own; // the reference when none is given: pm as it is now
  const Mesh* reference = nullptr;
  if constexpr(has_reference) {
    reference = &get_parameter(np, internal_np::reference_mesh).get();
    const Mesh_check c = internal::quad_loop_input_check(*reference);
    if(!c) return refuse(c, "reference mesh: ");
  } else {
    if(pm.has_garbage()) pm.collect_garbage();
    own.reset(new Mesh(pm));
    reference = own.get();
  }
  const Fidelity_reference<Point> fidelity_reference(*reference);
  const std::size_t floor = internal::minimum_faces_of(np, reference->number_of_faces());
  // The creases of the reference. Without them (a reference given without its features while
  // pm has some), pm's feature vertices stay where they are: projected onto no crease, they
  // would land on the boundary or anywhere on the surface.
  if constexpr(has_reference && has_features && !has_reference_features) {
    const Smoothing_reference<Point> smoothing_reference(*reference, CGAL::Constant_property_map<Edge_index, bool>(false));
    return internal::collapse_quad_loops_within(pm, fidelity_reference, smoothing_reference, floor, np, false);
  } else if constexpr(has_reference_features) {
    const Smoothing_reference<Point> smoothing_reference(*reference,
                                                         get_parameter(np, internal_np::reference_edge_is_feature));
    return internal::collapse_quad_loops_within(pm, fidelity_reference, smoothing_reference, floor, np);
  } else if constexpr(!has_reference) {
    const Smoothing_reference<Point> smoothing_reference(*reference,
      choose_parameter(get_parameter(np, internal_np::edge_is_feature), CGAL::Constant_property_map<Edge_index, bool>(false)));
    return internal::collapse_quad_loops_within(pm, fidelity_reference, smoothing_reference, floor, np);
  } else {
    const Smoothing_reference<Point> smoothing_reference(*reference, CGAL::Constant_property_map<Edge_index, bool>(false));
    return internal::collapse_quad_loops_within(pm, fidelity_reference, smoothing_reference, floor, np);
  }
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
