// The greedy base-complex optimizer (Bommes et al. 2011, Section 3): find the minimal
// q-helices, remove one with a GP-operator, smooth, repeat.
#ifndef CGAL_QUAD_MESH_STRUCTURE_OPTIMIZE_BASE_COMPLEX_H
#define CGAL_QUAD_MESH_STRUCTURE_OPTIMIZE_BASE_COMPLEX_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/parameters.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_fidelity.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/check_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/remove_q_helix.h>
#include <CGAL/Quad_mesh_structure/tangential_smoothing.h>
#include <CGAL/Quad_mesh_structure/internal/fidelity_monitor.h>
#include <CGAL/Quad_mesh_structure/internal/parallel_tasks.h>
#include <CGAL/Quad_mesh_structure/internal/patch_count.h>
#include <CGAL/Quad_mesh_structure/internal/uniform_refinement.h>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <unordered_map>
#include <type_traits>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Thrown by `optimize_base_complex()` for a mesh it cannot work on (not all quads, invalid
/// halfedge structure, empty); the mesh is untouched. `defect()` says which check failed.
class Invalid_quad_mesh : public std::invalid_argument
{
public:
  /// The exception for defect `d`, with message `what`.
  Invalid_quad_mesh(Mesh_defect d, const std::string& what) : std::invalid_argument(what), defect_(d) {}
  /// The check of `check_quad_mesh()` that failed.
  Mesh_defect defect() const { return defect_; }

private:
  Mesh_defect defect_;
};

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// What `optimize_base_complex()` did.
struct Base_complex_optimization_report
{
  /// the figures of the input mesh
  Quad_mesh_statistics input, output;
  /// minimal q-helices of the input mesh
  std::size_t input_q_helices = 0, output_q_helices = 0;
  std::size_t operations = 0;           ///< GP-operators applied (in the returned mesh's history)
  std::size_t rounds = 0;               ///< helix detections
  std::size_t candidates_evaluated = 0; ///< GP-operators found and trial-executed
  std::size_t helices_without_operator = 0; ///< helix attempts where no GP-operator was found
  /// whether the optimizer stopped because of `maximum_number_of_operations`
  bool reached_maximum_number_of_operations = false;
  /// how many times the input was coarsened (see `coarsen_uniform_refinements`): the
  /// operators, rounds, candidates and trajectory operations are those of the coarsest mesh,
  /// the trajectory's faces those of the refined states
  std::size_t refinement_levels = 0;
  /// seconds spent detecting q-helices
  double seconds_detection = 0, seconds_search = 0, seconds_evaluation = 0, seconds_smoothing = 0;
  double seconds = 0;                   ///< total
  /// (operations, faces, patches) of the input and after every round that applied operators
  /// (one, or several along a look-ahead path), up to the returned mesh
  struct Trajectory_point { std::size_t operations, faces, patches; };
  /// (operations, faces, patches) after every applied operator, starting with the input
  std::vector<Trajectory_point> trajectory;
  /// the bound figures of the input against itself (distance 0, size growth at most 1)
  Quad_mesh_fidelity input_fidelity;
  /// the bound figures of the returned mesh against the input
  Quad_mesh_fidelity output_fidelity;
  /// why the search ended: `no_improving_operator`, `maximum_number_of_operations`,
  /// `time_limit`, `visitor` (its `stop_requested()`), the
  /// bound that refused most of the last round's improving candidates (`folded_quads`,
  /// `size_growth`, `hausdorff_distance`, `minimum_face_ratio`), or `final_check` (the whole
  /// result failed the bounds and the input was returned)
  std::string stopped_by;
  /// candidates refused, by bound: [1] folded quads, [2] size growth, [3] Hausdorff distance,
  /// [4] the quad floor (`minimum_face_ratio` or `minimum_number_of_faces`)
  std::array<std::size_t, 5> rejections{};
  /// look-ahead paths dropped because the mesh they led to was outside the bounds
  std::size_t rejected_lookahead_paths = 0;
  /// the greedy runs compared (`number_of_starts`) and the seed of the returned one
  unsigned starts = 1;
  /// the seed of the returned run (`random_seed` itself with one start)
  std::uint32_t seed = 0;
  /// \var output
  /// the figures of the returned mesh
  /// \var output_q_helices
  /// minimal q-helices of the returned mesh
  /// \var seconds_search
  /// seconds spent searching GP-operators (`q_helix_corrections()`)
  /// \var seconds_evaluation
  /// seconds spent trial-executing candidates and counting their patches
  /// \var seconds_smoothing
  /// seconds spent in tangential smoothing
  /// \var Trajectory_point::operations
  /// operators applied so far
  /// \var Trajectory_point::faces
  /// faces of the mesh at that point
  /// \var Trajectory_point::patches
  /// base-complex patches at that point
};

namespace internal {

// Sum of |pitch| x length over the minimal helices: lower when helices lose pitch or
// shrink; orders the lossless operators tried first when the optimizer looks ahead.
template <class Detection>
double helix_potential(const Detection& d)
{
  double phi = 0;
  for(const auto& h : d.helices)
    phi += double(std::abs(h.pitch)) * double(h.length);
  return phi;
}

// Restores `m` to `snapshot` in place, keeping the user's property-map handles valid:
// Surface_mesh assignment would reallocate every property array.
template <class Point>
void restore_in_place(CGAL::Surface_mesh<Point>& m, const CGAL::Surface_mesh<Point>& snapshot)
{
  m.clear_without_removing_property_maps();
  m.join(snapshot);
}

// The optimizer's machinery: expanding a mesh state into its evaluated helix corrections,
// and the lossless look-ahead.
template <class Point, class Visitor>
class Base_complex_optimizer
{
public:
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  typedef typename Mesh::Halfedge_index Halfedge_index;

  struct Evaluated
  {
    GP_operator<Mesh> op;
    Base_complex_optimization_candidate info;
    double score = 0;
    std::shared_ptr<Mesh> child; // the state after `op` (kept for the look-ahead only)
  };

  // The search's settings. Each was chosen by measurements over seeds (what each default won
  // against, with the figures and commits, is in doc/performance_history.md, "The optimizer's
  // settings"); the comments say what each one trades.
  struct Settings
  {
    bool allow_merges = false;
    double face_weight = 0.;
    std::uint32_t seed = 0;
    // New correction columns searched per helix; a changed helix (one continuing a helix the
    // last operator changed) keeps its predecessor's still valid corrections and gets fewer
    // new ones: half the search time, within the spread over seeds.
    std::size_t columns_per_helix = 6;
    std::size_t changed_helix_columns = 2;
    std::size_t improving_helices_per_round = 10; // helices with an improving correction to compare
    std::size_t helices_per_round = 120;         // helices searched at most per round (cost bound)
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
    // Inputs with at least this many faces would be searched goal-directed
    // (GP_operator_finder::set_goal_directed()); the bidirectional closings replaced that on
    // every input (better and faster), so it is off.
    std::size_t goal_directed_from_faces = (std::numeric_limits<std::size_t>::max)();
    bool goal_directed = false; // set from the input's size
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
    // optimize_one_level()'s stop (time limit, visitor): apply_disjoint() asks it before each
    // of its operators, so that a stop comes at the next operator boundary.
    std::function<bool()> stop;
  };

  Base_complex_optimizer(const Settings& s, Visitor& v, Base_complex_optimization_report& r)
    : settings_(s), visitor_(v), report_(r) {}

  static auto features(Mesh& m) { return m.template property_map<Edge_index, bool>("e:qms_optimizer_feature").first; }
  static auto constrained(Mesh& m) { return m.template property_map<Vertex_index, bool>("v:qms_optimizer_constrained").first; }
  auto gp_parameters(Mesh& m) const
  {
    return parameters::edge_is_feature_map(features(m), parameters::allow_singularity_merges(settings_.allow_merges,
             CGAL::parameters::vertex_is_constrained_map(constrained(m))));
  }

  typedef Q_helix<Mesh> Helix;
  typedef Dual_parametric_lines<Mesh> Lines;

  // Helices by decreasing winding number, then length: the paper removes the most wound first.
  static void sort_helices(std::vector<Helix>& helices)
  {
    std::stable_sort(helices.begin(), helices.end(), [](const auto& a, const auto& b) {
      if(a.winding_number != b.winding_number) return a.winding_number > b.winding_number;
      return a.length > b.length;
    });
  }

  // The halfedges no shift may touch in any correction: the sides of pitch-0 loops (also
  // listed in loop_list_).
  std::vector<char> loop_protection(const Mesh& m, const Q_helix_detection_result<Mesh>& d)
  {
    std::vector<char> marks(num_halfedges(m), 0);
    std::vector<std::size_t> list;
    for(const auto& loop : d.pitch_zero_loops)
      internal::mark_side_halfedges(loop, m, marks, nullptr, &list);
    loop_list_.clear();
    for(std::size_t i : list) loop_list_.push_back(Halfedge_index(typename Mesh::size_type(i)));
    return marks;
  }
  // The settings' search options, and no search of `finder` shifts what loop_protection()
  // flagged last.
  void configure(GP_operator_finder<Mesh>& finder) const
  {
    finder.set_collapse_cost(settings_.collapse_cost);
    finder.set_goal_directed(settings_.goal_directed);
    finder.set_bidirectional(settings_.bidirectional);
    finder.set_maximum_number_of_searches(settings_.searches_per_closing);
    for(Halfedge_index h : loop_list_) finder.forbid_shifts_always(h);
  }

  // The bundle of `helix` (flags over faces) and the halfedges its corrections may not shift
  // (flags over halfedges): pitch-0 loops and the helices of two or more windings outside it.
  static void bundle_and_protection(const Mesh& m, const Lines& lines, const std::vector<Helix>& helices,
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
        internal::mark_side_halfedges(other, m, protect, &region, protect_list);
  }

  // The GP-operators that remove one unit of pitch of `helix`: its correction columns
  // inside its bundle (the lines of all helices with this |pitch| and turn length), closed
  // by `finder`, with pitch-0 loops and the helices of two or more windings outside the
  // bundle protected.
  // `without` counts the costs for which no column gave an operator; `protection`, if
  // given, receives the protected halfedges outside the loops' (unsorted, see pooled_round()).
  // Touches nothing but
  // `finder` (and the mesh it was built on, `m`, which it restores): the optimizer runs it
  // on several threads, each with its own copy of the mesh.
  static std::vector<Helix_correction<Mesh> > corrections(GP_operator_finder<Mesh>& finder, const Mesh& m, const Lines& lines,
                                                          const std::vector<Helix>& helices, const Helix& helix,
                                                          const std::vector<char>& protected_loops, std::uint32_t seed,
                                                          std::size_t columns, const std::vector<double>& costs,
                                                          std::size_t& without,
                                                          std::vector<std::size_t>* protection = nullptr)
  {
    std::vector<char> region, protect;
    std::vector<std::size_t> added;
    bundle_and_protection(m, lines, helices, helix, protected_loops, region, protect, &added);
    // The protected halfedges as a list; the loops' ones are excluded in `finder` already
    // (configure()).
    std::vector<Halfedge_index> protect_list(added.size()); // (sized at once: ~8,000 on fertility)
    for(std::size_t k = 0; k < added.size(); ++k) protect_list[k] = Halfedge_index(typename Mesh::size_type(added[k]));
    if(protection) *protection = std::move(added);
    std::vector<std::vector<Helix_correction<Mesh> > > per_cost;
    internal::q_helix_corrections_for_costs(finder, m, helix, region, protect, columns, seed, costs, per_cost,
                                            &protect_list);
    std::vector<Helix_correction<Mesh> > out;
    for(auto& v : per_cost) {
      if(v.empty())
        ++without;
      for(auto& c : v) out.push_back(std::move(c));
    }
    return out;
  }
  // Sorts `list` and removes its repetitions.
  static void sorted_protection(std::vector<std::size_t>& list)
  {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  // The collapse costs every column is closed with.
  std::vector<double> closing_costs() const
  {
    std::vector<double> costs(1, settings_.collapse_cost);
    if(settings_.second_collapse_cost >= 0) costs.push_back(settings_.second_collapse_cost);
    return costs;
  }

  // Trial-executes `e.op` on `m` (`patches` patches) and fills in its figures and score;
  // false if it does not execute. With `keep_child` it runs on a copy, kept in `e.child`;
  // otherwise in place with `finder`'s undo-logged trial (built on `m`), counted before the
  // rollback: what execute_gp_operator() would do on a copy, without the copy.
  bool evaluate(Mesh& m, std::size_t patches, Evaluated& e, bool keep_child, GP_operator_finder<Mesh>& finder)
  {
    CGAL::Real_timer timer;
    timer.start();
    const bool ok = evaluate_on(m, patches, e, keep_child, finder, patch_counter_, nullptr, incremental_counter_);
    ++report_.candidates_evaluated;
    timer.stop();
    report_.seconds_evaluation += timer.time();
    return ok;
  }
  // evaluate() with `counter`, touching nothing else (see corrections()); counts
  // incrementally with `incremental` if `layout` (of `m` before the trial) is given.
  bool evaluate_on(Mesh& m, std::size_t patches, Evaluated& e, bool keep_child, GP_operator_finder<Mesh>& finder,
                   Patch_counter<Point>& counter, const Patch_layout<Point>* layout,
                   Incremental_patch_counter<Point>& incremental) const
  {
    GP_execution_result r;
    std::size_t patches_after = 0;
    std::shared_ptr<Mesh> trial;
    if(keep_child) {
      trial = std::make_shared<Mesh>(m);
      r = execute_gp_operator(*trial, e.op, gp_parameters(*trial));
      if(r)
        patches_after = counter(*trial);
    } else {
      r = finder.trial(e.op.steps, long(e.op.predicted_removed_faces), true);
      if(r) {
        Rollback_guard<> guard{finder};
        patches_after = count_trial(m, finder, counter, layout, incremental);
      }
    }
    if(r) {
      set_figures(e, patches, m.number_of_faces(), patches_after, r.removed_faces);
      if(keep_child) {
        trial->collect_garbage();
        e.child = trial;
      }
    }
    return bool(r);
  }

  static void set_figures(Evaluated& e, std::size_t patches, std::size_t faces, std::size_t patches_after,
                          std::size_t removed_faces)
  {
    e.info.patches_before = patches;
    e.info.faces_before = faces;
    e.info.patches_after = patches_after;
    e.info.removed_faces = removed_faces;
    // Efficiency: patches gained per quad lost (+1, so lossless gains rank by size).
    e.score = patches_after < patches ? double(patches - patches_after) / (1. + double(removed_faces)) : 0.;
  }

  // The patches of `m` after `finder`'s pending successful trial (a GP_operator_finder or a
  // Trial_executor).
  template <class Finder>
  std::size_t count_trial(const Mesh& m, const Finder& finder, Patch_counter<Point>& counter,
                          const Patch_layout<Point>* layout, Incremental_patch_counter<Point>& incremental) const
  {
    auto removed = [&](auto x) { return finder.removed_by_trial(x); };
    if(!layout)
      return counter(m, removed);
    const std::size_t n = incremental(*layout, m, finder.last_trial(), removed);
    if(settings_.check_patch_counts) {
      const std::size_t full = counter(m, removed);
      if(full != n)
        throw std::logic_error("incremental patch count " + std::to_string(n) + " differs from the full count " +
                               std::to_string(full));
    }
    return n;
  }

  // Evaluates the corrections of the helices of `m` (in order of decreasing winding number).
  // Normal mode: stops once `improving_helices_per_round` helices have a correction that
  // improves the score. Lossless mode: only corrections removing no face, children kept.
  std::vector<Evaluated> expand(Mesh& m, std::size_t patches, bool lossless, std::uint32_t round_seed,
                                Q_helix_detection_result<Mesh>* detection_out = nullptr)
  {
    CGAL::Real_timer timer;
    timer.start();
    const Lines lines(m);
    Q_helix_detection_result<Mesh> detection = detect_q_helices(lines);
    timer.stop();
    report_.seconds_detection += timer.time();
    auto& helices = detection.helices;
    sort_helices(helices);
    if(!lossless)
      visitor_.on_helices_detected(detection);
    const std::vector<char> protected_loops = loop_protection(m, detection);

    std::vector<Evaluated> out;
    std::size_t improving_helices = 0;
    GP_operator_finder<Mesh> finder(m, gp_parameters(m));
    configure(finder);
    std::size_t tried = 0;
    const std::size_t bound = m.number_of_faces() >= settings_.several_operators_from_faces
                                ? settings_.large_mesh_helices_per_round : settings_.helices_per_round;
    for(const auto& helix : helices) {
      if(++tried > bound)
        break;
      if(!lossless)
        visitor_.on_helix_selected(helix);
      CGAL::Real_timer timer;
      timer.start();
      auto found = corrections(finder, m, lines, helices, helix, protected_loops, round_seed, settings_.columns_per_helix,
                               std::vector<double>(1, settings_.collapse_cost), report_.helices_without_operator);
      timer.stop();
      report_.seconds_search += timer.time();
      bool improving = false;
      for(auto& c : found) {
        if(lossless && c.gp_operator.predicted_removed_faces != 0)
          continue;
        if(m.number_of_faces() < settings_.minimum_faces + c.gp_operator.predicted_removed_faces)
          continue;
        Evaluated e;
        e.op = std::move(c.gp_operator);
        e.info.helix_pitch = helix.pitch;
        e.info.helix_winding_number = helix.winding_number;
        e.info.closed_column = c.closed_column;
        if(!evaluate(m, patches, e, lossless, finder))
          continue;
        improving = improving || is_improving(e);
        out.push_back(std::move(e));
      }
      if(improving && !lossless && ++improving_helices >= settings_.improving_helices_per_round)
        break;
    }
    if(detection_out)
      *detection_out = std::move(detection);
    return out;
  }

  // --- The candidate pool -------------------------------------------------------------
  // Section 3 evaluates the helices afresh in every round. An operator changes the mesh only
  // along its path, so the corrections found for a helix it leaves untouched stay GP-operators:
  // the pool keeps them across rounds and searches only the helices that are new. Scores
  // (patches gained per quad) are refreshed lazily: the best cached score is re-evaluated on
  // the current mesh until the best one is current.
  // An operator's figures counted during its search (see GP_operator_finder::set_found_observer()).
  struct Trial_count
  {
    std::vector<GP_operator_step<Mesh> > steps;
    std::size_t patches = 0, removed_faces = 0;
    bool used = false;
  };
  static bool same_steps(const std::vector<GP_operator_step<Mesh> >& a, const std::vector<GP_operator_step<Mesh> >& b)
  {
    if(a.size() != b.size()) return false;
    for(std::size_t i = 0; i < a.size(); ++i)
      if(a[i].halfedge != b[i].halfedge || a[i].operation != b[i].operation) return false;
    return true;
  }
  struct Pooled
  {
    Evaluated e;
    std::size_t helix = 0;                                        // index into records_
    std::size_t evaluated_at = (std::numeric_limits<std::size_t>::max)(); // operation count
    bool alive = true;
    // The figures of the trial that validated `e.op` in its search (operation count
    // `counted_at`): its first evaluation, on the same mesh state, reads them instead of
    // executing it again.
    std::size_t counted_at = (std::numeric_limits<std::size_t>::max)();
    std::size_t counted_patches = 0, counted_removed_faces = 0;
  };
  struct Helix_record
  {
    // The helix's dual halfedges as halfedge uids (uid_of_): garbage collections renumber
    // the halfedges, not the uids, so records need no remapping.
    std::vector<std::uint32_t> uids;
    std::uint64_t hash = 0;  // the order-independent hash of `uids` (match_helices())
    bool alive = true;       // a helix of the latest detection
    bool searched = false;   // its corrections are in the pool
    bool changed = false;    // it continues a helix of the previous detection
    bool deepened = false;   // searched again with all columns (see pooled_round())
    bool second_closed = false; // its columns were closed with the second collapse cost too
    std::size_t columns = 0;    // the columns of its last search ...
    std::uint32_t column_seed = 0; // ... and their seed
    std::size_t current = 0; // its index in this round's helices
  };

  // An order-independent hash of a helix's set of dual halfedge uids (splitmix64 of each,
  // summed): matching by sorted copies of the sets was 7 % of dragon's time.
  static std::uint64_t uid_hash(std::uint32_t h)
  {
    std::uint64_t x = std::uint64_t(h) + 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
  }
  static std::uint64_t helix_hash_seed(std::size_t n) { return std::uint64_t(n) * 0x9e3779b97f4a7c15ull; }
  // Whether `a` and [b, b_end) (no repeats) hold the same uids.
  bool same_uids(const std::vector<std::uint32_t>& a, const std::uint32_t* b, const std::uint32_t* b_end)
  {
    if(a.size() != std::size_t(b_end - b)) return false;
    if(++match_epoch_ == 0) { std::fill(match_stamp_.begin(), match_stamp_.end(), 0u); match_epoch_ = 1; }
    for(std::uint32_t h : a) {
      if(h >= match_stamp_.size()) match_stamp_.resize(std::size_t(h) + 1, 0u);
      match_stamp_[h] = match_epoch_;
    }
    for(; b != b_end; ++b)
      if(*b >= match_stamp_.size() || match_stamp_[*b] != match_epoch_) return false;
    return true;
  }
  // Halfedge uids: the halfedge indices of the mesh when the records were started, carried
  // through every garbage collection (collect_garbage()); a removed halfedge's uid is dead.
  void ensure_uids(const Mesh& m)
  {
    if(uids_valid_) return;
    uid_of_.resize(m.num_halfedges());
    for(std::size_t i = 0; i < uid_of_.size(); ++i) uid_of_[i] = std::uint32_t(i);
    uid_dead_.assign(uid_of_.size(), 0);
    uids_valid_ = true;
  }

  // Whether `op` shifts a halfedge flagged in `loops` or listed in `sorted_extra` (what the
  // search forbids).
  static bool shifts_protected(const GP_operator<Mesh>& op, const std::vector<char>& loops,
                               const std::vector<std::size_t>& sorted_extra)
  {
    for(const auto& s : op.steps)
      if(s.operation != Atomic_operation::collapse &&
         (loops[std::size_t(s.halfedge)] ||
          std::binary_search(sorted_extra.begin(), sorted_extra.end(), std::size_t(s.halfedge))))
        return true;
    return false;
  }

  // Matches this round's helices with the records of the previous detection. An unchanged
  // helix keeps its record and its pool entries. A changed one (it shares dual halfedges
  // with a previous helix that did not survive, its predecessor: the one it shares most
  // with) gets a new record that takes over the predecessor's surviving pool entries (first
  // successor in helix order) and is searched with fewer columns. A new one gets a new record.
  void match_helices(const Mesh& m, const Lines& lines, const std::vector<Helix>& helices)
  {
    ensure_uids(m);
    // Every round most of dragon's helices change, and they overlap: about 1.8 million uids
    // in all per round on 92,000 halfedges. A helix is a stretch of a dual line, so this works
    // on each line's uids (twice over for a closed line, so that every stretch is contiguous):
    // a helix's hash is a difference of prefix sums and its votes are counted by runs of
    // equal owners, not uid by uid.
    std::vector<std::pair<std::uint64_t, std::size_t> > known; // (hash, record), ascending
    std::vector<std::size_t> previous;
    previous.swap(alive_records_);
    for(std::size_t r : previous) {
      // (A record that lost a halfedge since cannot match: helices hold live uids only.)
      known.emplace_back(records_[r].hash, r);
      records_[r].alive = false;
    }
    std::sort(known.begin(), known.end());
    const auto& L = lines.lines();
    std::vector<std::size_t> line_begin(L.size() + 1, 0); // into the flat per-line arrays
    for(std::size_t li = 0; li < L.size(); ++li)
      line_begin[li + 1] = line_begin[li] + (L[li].closed ? 2 : 1) * L[li].length();
    std::vector<std::uint32_t> line_uids(line_begin.back());
    std::vector<std::uint64_t> prefix(line_begin.back() + L.size()); // one more entry per line
    for(std::size_t li = 0; li < L.size(); ++li) {
      const std::size_t n = L[li].length(), b0 = line_begin[li], len = line_begin[li + 1] - b0;
      std::uint64_t* P = prefix.data() + b0 + li;
      P[0] = 0;
      for(std::size_t k = 0; k < len; ++k) {
        const std::uint32_t u = uid_of_[std::size_t(L[li].halfedges[k < n ? k : k - n])];
        line_uids[b0 + k] = u;
        P[k + 1] = P[k] + uid_hash(u);
      }
    }
    // Helix i: uids [uids_begin(i), uids_end(i)) of its line, starting at its first position.
    auto uids_begin = [&](std::size_t i) { return line_uids.data() + line_begin[helices[i].line] + helices[i].first_position; };
    auto uids_end = [&](std::size_t i) { return uids_begin(i) + helices[i].dual_halfedges.size(); };
    std::vector<std::uint64_t> helix_hashes(helices.size());
    for(std::size_t i = 0; i < helices.size(); ++i) {
      const Helix& hx = helices[i];
      const std::size_t n = hx.dual_halfedges.size();
      CGAL_assertion(hx.line < L.size() && hx.first_position + n <= line_begin[hx.line + 1] - line_begin[hx.line] &&
                     (n == 0 || hx.dual_halfedges.front() == L[hx.line].halfedges[hx.first_position]));
      const std::uint64_t* P = prefix.data() + line_begin[hx.line] + hx.line + hx.first_position;
      helix_hashes[i] = helix_hash_seed(n) + (P[n] - P[0]);
    }
    std::vector<std::size_t> unmatched;
    for(std::size_t i = 0; i < helices.size(); ++i) {
      std::size_t match = (std::numeric_limits<std::size_t>::max)();
      for(auto it = std::lower_bound(known.begin(), known.end(), std::make_pair(helix_hashes[i], std::size_t(0)));
          it != known.end() && it->first == helix_hashes[i]; ++it)
        if(same_uids(records_[it->second].uids, uids_begin(i), uids_end(i))) { match = it->second; break; }
      if(match != (std::numeric_limits<std::size_t>::max)()) {
        if(!records_[match].alive) alive_records_.push_back(match);
        records_[match].alive = true;
        records_[match].current = i;
      } else unmatched.push_back(i);
    }
    std::sort(alive_records_.begin(), alive_records_.end());
    std::map<std::size_t, std::size_t> heir; // previous record -> the record taking its entries
    if(!unmatched.empty()) {
      const std::uint32_t none = (std::numeric_limits<std::uint32_t>::max)();
      std::vector<std::uint32_t> owner(uid_dead_.size(), none); // by uid: the first previous record
      for(std::size_t r : previous)
        if(!records_[r].alive)
          for(std::uint32_t u : records_[r].uids)
            if(owner[u] == none) owner[u] = std::uint32_t(r); // (a dead uid is on no helix)
      // Along every line: each position's owner, and where its run of equal owners ends.
      std::vector<std::uint32_t> line_owner(line_uids.size()), run_end(line_uids.size());
      for(std::size_t li = 0; li < L.size(); ++li) {
        const std::size_t b0 = line_begin[li], b1 = line_begin[li + 1];
        for(std::size_t k = b0; k < b1; ++k) line_owner[k] = owner[line_uids[k]];
        for(std::size_t k = b1; k-- > b0;)
          run_end[k] = std::uint32_t(k + 1 < b1 && line_owner[k + 1] == line_owner[k] ? run_end[k + 1] : k + 1);
      }
      // Votes in flat counters (a std::map per helix was most of this function's time).
      votes_.resize(records_.size(), 0);
      std::vector<std::uint32_t> voted;
      for(std::size_t i : unmatched) {
        voted.clear();
        const std::size_t b0 = std::size_t(uids_begin(i) - line_uids.data()), b1 = std::size_t(uids_end(i) - line_uids.data());
        for(std::size_t k = b0; k < b1;) {
          const std::size_t e = (std::min)(std::size_t(run_end[k]), b1);
          const std::uint32_t o = line_owner[k];
          if(o != none) {
            if(votes_[o] == 0) voted.push_back(o);
            votes_[o] += std::uint32_t(e - k);
          }
          k = e;
        }
        Helix_record rec;
        std::size_t most = 0, predecessor = 0;
        for(std::uint32_t r : voted) // the most votes, the lowest record among ties
          if(votes_[r] > most || (votes_[r] == most && r < predecessor)) { most = votes_[r]; predecessor = r; }
        for(std::uint32_t r : voted) votes_[r] = 0;
        if(most > 0) {
          rec.changed = true;
          heir.emplace(predecessor, records_.size()); // no-op if an earlier successor took them
        }
        rec.uids.assign(uids_begin(i), uids_end(i));
        rec.hash = helix_hashes[i];
        rec.current = i;
        alive_records_.push_back(records_.size());
        records_.push_back(std::move(rec));
      }
    }
    for(std::size_t r : previous)
      if(!records_[r].alive) std::vector<std::uint32_t>().swap(records_[r].uids);
    std::vector<Pooled> kept;
    for(auto& p : pool_) {
      if(p.alive && !records_[p.helix].alive) {
        auto it = heir.find(p.helix);
        if(it != heir.end()) p.helix = it->second;
      }
      if(p.alive && records_[p.helix].alive) kept.push_back(std::move(p));
    }
    pool_.swap(kept);
  }

  // One round of the pooled greedy on `m` (`patches` patches, `operations` applied so far):
  // returns the pool index of the operator to apply, or `npos` when no candidate improves.
  // `positions_ready` is called once the round has detected and matched its helices and
  // built its layout, before anything reads or writes a position of `m` (the last round's
  // smoothing may run until then: those steps read the connectivity only).
  // `accept(ops)` has the last word on improving candidates (the bounds): given the next
  // candidates in the order they would be tried one by one, it returns the position of the
  // first it accepts (or npos); those before it leave the pool and the next best are taken.
  // The batches hold up to `settings_.threads` candidates, checked at once: the same choice as
  // one at a time.
  std::size_t pooled_round(Mesh& m, std::size_t patches, std::size_t operations, std::uint32_t seed,
                           Q_helix_detection_result<Mesh>& detection,
                           const std::function<void()>& positions_ready,
                           const std::function<std::size_t(const std::vector<const GP_operator<Mesh>*>&)>& accept)
  {
    const std::size_t npos = (std::numeric_limits<std::size_t>::max)();
    CGAL::Real_timer timer;
    timer.start();
    const Lines lines(m);
    detection = detect_q_helices(lines);
    timer.stop();
    report_.seconds_detection += timer.time();
    auto& helices = detection.helices;
    sort_helices(helices);
    const std::vector<char> protected_loops = loop_protection(m, detection);
    match_helices(m, lines, helices);
    // The round's base complex, read by every lane's incremental counts (no operator
    // changes `m` within the lazy selection).
    const Patch_layout<Point>* layout = nullptr;
    if(settings_.incremental_patch_count) {
      CGAL::Real_timer layout_timer;
      layout_timer.start();
      layout_.build(m);
      layout = &layout_;
      layout_timer.stop();
      report_.seconds_evaluation += layout_timer.time();
      if(settings_.check_patch_counts && layout_.number_of_patches() != patches)
        throw std::logic_error("patch layout of the round has " + std::to_string(layout_.number_of_patches()) +
                               " patches, not " + std::to_string(patches));
    }
    if(positions_ready)
      positions_ready();
    visitor_.on_helices_detected(detection); // (the visitor may read the positions)

    std::unique_ptr<GP_operator_finder<Mesh> > finder; // built on first use
    auto the_finder = [&]() -> GP_operator_finder<Mesh>& {
      if(!finder) {
        finder.reset(new GP_operator_finder<Mesh>(m, gp_parameters(m)));
        configure(*finder);
      }
      return *finder;
    };
    // Lane 0 is this thread, on `m`; the others work on copies of `m` (see Lane).
    auto lane_mesh = [&](std::size_t lane) -> Mesh& { return lane == 0 ? m : *lanes_[lane - 1].mesh; };
    // Every lane builds its finder on its first task, in its own thread, so the lanes build
    // theirs at the same time (only the copies of the mesh must be made before the lanes
    // start: lane 0's trials modify `m`).
    auto lane_finder = [&](std::size_t lane) -> GP_operator_finder<Mesh>& {
      if(lane == 0) return the_finder();
      Lane& l = lanes_[lane - 1];
      if(!l.finder) {
        l.finder.reset(new GP_operator_finder<Mesh>(*l.mesh, gp_parameters(*l.mesh)));
        configure(*l.finder);
      }
      return *l.finder;
    };
    auto lane_counter = [&](std::size_t lane) -> Patch_counter<Point>& {
      return lane == 0 ? patch_counter_ : lanes_[lane - 1].counter;
    };
    auto lane_incremental = [&](std::size_t lane) -> Incremental_patch_counter<Point>& {
      return lane == 0 ? incremental_counter_ : lanes_[lane - 1].incremental;
    };
    // The lanes for `tasks` tasks: the helper lanes get their copies once per round (no
    // operator changes `m` within a round, and every trial on it is rolled back).
    lanes_.clear();
    auto prepare_lanes = [&](std::size_t tasks) -> std::size_t {
      const std::size_t wanted = (std::min)(settings_.threads, tasks);
      while(lanes_.size() + 1 < wanted) {
        Lane lane;
        lane.mesh.reset(new Mesh(m));
        lanes_.push_back(std::move(lane));
      }
      return (std::max)(std::size_t(1), wanted);
    };

    // Protection lists, by helix: from the helix's search this round (unsorted), or computed
    // when one of its entries found earlier is evaluated (protect_all(), which sorts them).
    // The entries a search found this round need none: that search never shifted those
    // halfedges. (Sorting every list was 2.6 % of fertility's instructions.)
    enum : char { no_list = 0, unsorted_list = 1, sorted_list = 2 };
    std::vector<std::vector<std::size_t> > protection(helices.size());
    std::vector<char> has_protection(helices.size(), no_list);
    // The sorted protections of the helices `his` (read-only on `m`, so on several threads:
    // serial, they were 8 % of fertility's time).
    auto protect_all = [&](const std::vector<std::size_t>& his) {
      std::vector<std::pair<std::size_t, bool> > todo; // (helix, whether its list is to be computed)
      for(std::size_t hi : his)
        if(has_protection[hi] != sorted_list) {
          todo.emplace_back(hi, has_protection[hi] == no_list);
          has_protection[hi] = sorted_list;
        }
      internal::run_parallel_tasks(todo.size(), settings_.threads, [&](std::size_t k, std::size_t) {
        const std::size_t hi = todo[k].first;
        if(todo[k].second) {
          std::vector<char> region, protect_flags;
          bundle_and_protection(m, lines, helices, helices[hi], protected_loops, region, protect_flags,
                                &protection[hi]);
        }
        sorted_protection(protection[hi]);
      });
    };

    // Helix searches are queued, then run in chunks on the lanes; their corrections enter
    // the pool in queue order, so the pool is the same whatever the number of threads.
    struct Search_task
    {
      std::size_t record, columns;
      std::uint32_t seed;
      std::vector<double> costs;
    };
    std::vector<Search_task> queued;
    auto run_search_chunk = [&](std::size_t begin, std::size_t end, std::size_t n_lanes) {
      CGAL::Real_timer search_timer;
      search_timer.start();
      std::vector<std::vector<Helix_correction<Mesh> > > found(end - begin);
      std::vector<std::vector<Trial_count> > counted(end - begin);
      std::vector<std::vector<std::size_t> > protections(end - begin);
      std::vector<std::size_t> without(end - begin, 0);
      internal::run_parallel_tasks(end - begin, n_lanes, [&](std::size_t k, std::size_t lane) {
        const Search_task& t = queued[begin + k];
        GP_operator_finder<Mesh>& finder = lane_finder(lane);
        // Counts each operator found while the trial that validated it is pending.
        struct Observer_guard
        {
          GP_operator_finder<Mesh>& f;
          ~Observer_guard() { f.set_found_observer(nullptr); }
        } guard{finder};
        finder.set_found_observer([&, lane, k](const std::vector<GP_operator_step<Mesh> >& steps, std::size_t removed) {
          counted[k].push_back(
            Trial_count{steps, count_trial(lane_mesh(lane), finder, lane_counter(lane), layout, lane_incremental(lane)),
                        removed});
        });
        found[k] = corrections(finder, lane_mesh(lane), lines, helices, helices[records_[t.record].current],
                               protected_loops, t.seed, t.columns, t.costs, without[k], &protections[k]);
      });
      search_timer.stop();
      report_.seconds_search += search_timer.time();
      for(std::size_t k = 0; k < end - begin; ++k) {
        const std::size_t i = begin + k;
        const std::size_t r = queued[i].record;
        const Helix& helix = helices[records_[r].current];
        if(has_protection[records_[r].current] == no_list) {
          has_protection[records_[r].current] = unsorted_list;
          protection[records_[r].current] = std::move(protections[k]);
        }
        visitor_.on_helix_selected(helix);
        report_.helices_without_operator += without[k];
        for(auto& c : found[k]) {
          Pooled p;
          p.e.op = std::move(c.gp_operator);
          p.e.info.helix_pitch = helix.pitch;
          p.e.info.helix_winding_number = helix.winding_number;
          p.e.info.closed_column = c.closed_column;
          p.helix = r;
          for(Trial_count& tc : counted[k])
            if(!tc.used && same_steps(tc.steps, p.e.op.steps)) {
              tc.used = true;
              p.counted_at = operations;
              p.counted_patches = tc.patches;
              p.counted_removed_faces = tc.removed_faces;
              break;
            }
          pool_.push_back(std::move(p));
        }
      }
    };
    // In chunks of 64 tasks per lane, so that the visitor hears of the helices searched while
    // a long batch runs (a stuck round on the 92,628-quad dragon queues all 2652 helices).
    // Each chunk ends at a barrier: with 16, fertility's rounds (about 56 tasks) had two, and
    // it took 0.944 s instead of 0.919 s (means of 6 alternated runs, 2 threads).
    auto run_searches = [&]() {
      for(std::size_t begin = 0; begin < queued.size(); ) {
        const std::size_t n_lanes = prepare_lanes(queued.size() - begin);
        const std::size_t end = (std::min)(queued.size(), begin + 64 * n_lanes);
        run_search_chunk(begin, end, n_lanes);
        begin = end;
      }
      queued.clear();
    };
    const std::vector<double> all_costs = closing_costs();
    // Queues record r's helix with its columns (fewer for a changed helix, all when searched again).
    auto search = [&](std::size_t r, bool stuck) {
      Helix_record& rec = records_[r];
      const bool deepen = rec.searched; // a changed helix, searched again with all columns
      rec.searched = true;
      rec.columns = rec.changed && !deepen ? settings_.changed_helix_columns : settings_.columns_per_helix;
      rec.column_seed = seed + std::uint32_t(r) + (deepen ? 0x9e3779b9u : 0u);
      const bool both = stuck || !settings_.second_closing_when_stuck;
      rec.second_closed = both;
      queued.push_back({r, rec.columns, rec.column_seed, both ? all_costs : std::vector<double>(1, all_costs.front())});
    };
    // Queues the closings with the second cost of the columns search() closed with the first only.
    auto close_second = [&](std::size_t r) {
      Helix_record& rec = records_[r];
      rec.second_closed = true;
      if(all_costs.size() > 1)
        queued.push_back({r, rec.columns, rec.column_seed, std::vector<double>(1, all_costs[1])});
    };
    // The helices not searched yet, most wound first. Bounded work per round on large
    // meshes: the helices beyond the bound (the least wound) wait for a later round.
    std::vector<std::size_t> pending;
    for(std::size_t r : alive_records_)
      if(!records_[r].searched) pending.push_back(r);
    std::sort(pending.begin(), pending.end(),
              [&](std::size_t a, std::size_t b) { return records_[a].current < records_[b].current; });
    const std::size_t bound = m.number_of_faces() >= settings_.several_operators_from_faces
                                ? settings_.large_mesh_helices_per_round : settings_.helices_per_round;
    for(std::size_t k = 0; k < pending.size() && k < bound; ++k)
      search(pending[k], false);
    run_searches();

    // Lazy selection (below). Protections are those of the current helices: the loops' (one
    // mask) and, per helix, a list of the sides of the wound helices outside its bundle. (A
    // mask per helix is 2652 x 370 KB, about 1 GB, on the 92,628-quad dragon.)
    std::vector<std::size_t> below_face_floor; // by lane: entries dropped for the quad floor
    // Re-evaluates `p` on the current mesh (in `lane`; its protection sorted already unless
    // this round's search found it).
    auto refresh_on = [&](Pooled& p, std::size_t lane, std::size_t& evaluations) {
      const std::size_t hi = records_[p.helix].current;
      p.evaluated_at = operations;
      p.alive = p.counted_at == operations || !shifts_protected(p.e.op, protected_loops, protection[hi]);
      if(p.alive && lane_mesh(lane).number_of_faces() < settings_.minimum_faces + p.e.op.predicted_removed_faces) {
        p.alive = false;
        ++below_face_floor[lane];
      }
      if(p.alive && p.counted_at == operations) { // counted by its search, on this state
        ++evaluations;
        p.counted_at = npos;
        set_figures(p.e, patches, lane_mesh(lane).number_of_faces(), p.counted_patches, p.counted_removed_faces);
      } else if(p.alive) {
        ++evaluations;
        p.alive = evaluate_on(lane_mesh(lane), patches, p.e, false, lane_finder(lane), lane_counter(lane), layout,
                              lane_incremental(lane));
      }
    };
    // Refreshes the entries `todo` (ascending) in parallel; lists those still alive in `evaluated`.
    std::vector<std::size_t> evaluated;
    auto refresh_all = [&](const std::vector<std::size_t>& todo) {
      if(todo.empty()) return;
      CGAL::Real_timer evaluation_timer;
      evaluation_timer.start();
      std::vector<std::size_t> his;
      for(std::size_t i : todo)
        if(pool_[i].counted_at != operations) his.push_back(records_[pool_[i].helix].current);
      protect_all(his);
      const std::size_t n_lanes = prepare_lanes(todo.size());
      std::vector<std::size_t> evaluations(n_lanes, 0);
      below_face_floor.assign(n_lanes, 0);
      internal::run_parallel_tasks(todo.size(), n_lanes, [&](std::size_t k, std::size_t lane) {
        refresh_on(pool_[todo[k]], lane, evaluations[lane]);
      });
      for(std::size_t e : evaluations) report_.candidates_evaluated += e;
      for(std::size_t e : below_face_floor) face_floor_rejections_ += e;
      for(std::size_t i : todo)
        if(pool_[i].alive) evaluated.push_back(i);
      evaluation_timer.stop();
      report_.seconds_evaluation += evaluation_timer.time();
    };
    typedef std::pair<double, std::size_t> Key; // (score, npos - index: lower index first)
    auto key = [&](std::size_t i) { return Key(pool_[i].e.score, npos - i); };
    std::size_t chosen = npos;
    auto select = [&]() {
      // The entries never evaluated first, all at once (the heap would take them first, in
      // index order: they are unknown, their key infinite), then the best cached score is
      // re-evaluated until the best one is current.
      std::vector<std::size_t> fresh;
      for(std::size_t i = 0; i < pool_.size(); ++i)
        if(pool_[i].alive && pool_[i].evaluated_at == npos) fresh.push_back(i);
      refresh_all(fresh);
      std::priority_queue<Key> heap;
      for(std::size_t i = 0; i < pool_.size(); ++i)
        if(pool_[i].alive) heap.push(key(i));
      // The batch: current improving entries in heap order, up to the first stale one (a
      // refresh is done only when the entries before it were refused, as one by one).
      std::vector<std::size_t> batch;
      std::vector<const GP_operator<Mesh>*> ops;
      bool last = false;
      auto try_batch = [&]() {
        if(batch.empty()) return false;
        ops.clear();
        for(std::size_t b : batch) ops.push_back(&pool_[b].e.op);
        const std::size_t k = accept(ops);
        for(std::size_t j = 0; j < batch.size() && j < k; ++j) pool_[batch[j]].alive = false; // outside the bounds
        if(k != npos) { chosen = batch[k]; return true; }
        batch.clear();
        return false;
      };
      while(!heap.empty() && !last) {
        const std::size_t i = npos - heap.top().second;
        Pooled& p = pool_[i];
        if(!p.alive) { heap.pop(); continue; }
        if(p.evaluated_at != operations) {
          if(try_batch()) return;
          heap.pop();
          refresh_all(std::vector<std::size_t>(1, i));
          if(p.alive) heap.push(key(i));
          continue;
        }
        heap.pop();
        if(!is_improving(p.e)) { last = true; break; }
        batch.push_back(i);
        if(batch.size() >= (std::max)(std::size_t(1), settings_.threads) && try_batch()) return;
      }
      try_batch();
    };
    select();
    // Large meshes: the helices beyond the bound, `bound` at a time, until one improves.
    // Searching them all at once (as below) kept the 92,628-quad dragon in its first round
    // for more than 20 minutes.
    if(m.number_of_faces() >= settings_.several_operators_from_faces)
      for(std::size_t k = bound; chosen == npos && k < pending.size(); ) {
        for(const std::size_t end = (std::min)(pending.size(), k + bound); k < end; ++k)
          search(pending[k], false);
        run_searches();
        select();
      }
    if(chosen == npos) {
      // Nothing current improves: search the helices left, close the columns searched with
      // the first cost only with the second cost too, search the changed helices again with
      // all columns (not on large meshes: there it cost dragon 30 % more time for a result
      // no better), and refresh what is stale before giving up.
      const bool deepen = m.number_of_faces() < settings_.several_operators_from_faces;
      for(std::size_t r : alive_records_) {
        if(records_[r].searched && !records_[r].second_closed) close_second(r);
        if(!records_[r].searched || (deepen && records_[r].changed && !records_[r].deepened)) {
          if(records_[r].searched) records_[r].deepened = true;
          search(r, true);
        }
      }
      run_searches();
      std::vector<std::size_t> stale;
      for(std::size_t i = 0; i < pool_.size(); ++i)
        if(pool_[i].alive && pool_[i].evaluated_at != operations) stale.push_back(i);
      refresh_all(stale);
      std::vector<std::size_t> improving;
      for(std::size_t i = 0; i < pool_.size(); ++i)
        if(pool_[i].alive && is_improving(pool_[i].e)) improving.push_back(i);
      std::stable_sort(improving.begin(), improving.end(),
                       [&](std::size_t a, std::size_t b) { return pool_[a].e.score > pool_[b].e.score; });
      const std::size_t per_batch = (std::max)(std::size_t(1), settings_.threads);
      for(std::size_t b = 0; b < improving.size() && chosen == npos; b += per_batch) {
        std::vector<const GP_operator<Mesh>*> ops;
        for(std::size_t j = b; j < improving.size() && j < b + per_batch; ++j) ops.push_back(&pool_[improving[j]].e.op);
        const std::size_t k = accept(ops);
        for(std::size_t j = 0; j < ops.size() && j < k; ++j) pool_[improving[b + j]].alive = false;
        if(k != npos) chosen = improving[b + k];
      }
    }
    lanes_.clear(); // the copies describe this round's mesh only
    for(std::size_t i : evaluated)
      if(i != chosen && pool_[i].alive)
        visitor_.on_operator_rejected(pool_[i].e.op, pool_[i].e.info);
    return chosen;
  }

  Pooled& pooled(std::size_t i) { return pool_[i]; }

  // Flags (by vertex index) the corners of the faces `op` walks through and their
  // neighbours in incident faces: what executing it may change or read.
  static void block_around(const Mesh& m, const GP_operator<Mesh>& op, std::vector<char>& blocked)
  {
    for_around(m, op, [&](std::size_t w) { blocked[w] = 1; });
  }
  template <class F>
  static void for_around(const Mesh& m, const GP_operator<Mesh>& op, const F& f_of_vertex)
  {
    for(const auto& s : op.steps)
      for(auto h : {s.halfedge, m.opposite(s.halfedge)}) {
        if(m.is_border(h)) continue;
        for(auto v : vertices_around_face(h, m))
          for(auto f : faces_around_target(m.halfedge(v), m))
            if(f != Mesh::null_face())
              for(auto w : vertices_around_face(m.halfedge(f), m))
                f_of_vertex(std::size_t(w));
      }
  }
  static bool is_blocked(const Mesh& m, const GP_operator<Mesh>& op, const std::vector<char>& blocked)
  {
    for(const auto& s : op.steps)
      for(auto h : {s.halfedge, m.opposite(s.halfedge)}) {
        if(m.is_removed(m.edge(h))) return true;
        if(m.is_border(h)) continue;
        if(m.is_removed(m.face(h))) return true;
        for(auto v : vertices_around_face(h, m))
          if(blocked[std::size_t(v)]) return true;
      }
    return false;
  }

  // Applies pool entry `i` to `m` (garbage is collected by collect_garbage()). On a large
  // mesh it first flags the surroundings of the operator for apply_disjoint().
  GP_execution_result apply_pooled(Mesh& m, std::size_t i)
  {
    blocked_.clear();
    if(m.number_of_faces() >= settings_.several_operators_from_faces) {
      blocked_.assign(m.num_vertices(), 0);
      block_around(m, pool_[i].e.op, blocked_);
    }
    const GP_execution_result r = execute_gp_operator(m, pool_[i].e.op, gp_parameters(m));
    if(r) pool_[i].alive = false;
    return r;
  }

  // On large meshes, after the round's best operator (applied and garbage-collected): the
  // other improving candidates of the pool, best cached score first, that lie away from
  // everything applied this round (so the round's helices still describe their
  // surroundings), trial-executed on the current mesh and applied if they still improve.
  // `applied(i)` is called after each, on the garbage-collected mesh.
  // `accept(op)` has the last word, as in pooled_round().
  template <class Applied, class Accept>
  void apply_disjoint(Mesh& m, std::size_t& patches, std::size_t operations, std::size_t max_ops,
                      const Applied& applied, const Accept& accept)
  {
    if(blocked_.empty()) // a small mesh (see apply_pooled())
      return;
    std::vector<std::size_t> order;
    for(std::size_t i = 0; i < pool_.size(); ++i)
      if(pool_[i].alive && pool_[i].evaluated_at != (std::numeric_limits<std::size_t>::max)() &&
         is_improving(pool_[i].e))
        order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return pool_[a].e.score > pool_[b].e.score;
    });
    std::unique_ptr<Trial_executor> finder;
    std::vector<std::size_t> around; // what block_around() would flag, as a list
    for(std::size_t i : order) {
      if(operations >= max_ops || (settings_.stop && settings_.stop())) break;
      if(!pool_[i].alive) continue; // lost an edge to an operator of this round
      Evaluated& c = pool_[i].e;
      if(m.number_of_faces() < settings_.minimum_faces + c.op.predicted_removed_faces) continue;
      if(is_blocked(m, c.op, blocked_)) continue;
      CGAL::Real_timer timer;
      timer.start();
      if(!finder) finder.reset(new Trial_executor(m, gp_parameters(m)));
      // Its surroundings on the mesh before it (the trial below, if it improves, is kept).
      around.clear();
      for_around(m, c.op, [&](std::size_t w) { around.push_back(w); });
      const GP_execution_result r = finder->trial(c.op.steps, long(c.op.predicted_removed_faces), true);
      ++report_.candidates_evaluated;
      std::size_t after = 0;
      if(r) {
        try {
          after = count_trial(m, *finder, patch_counter_, nullptr, incremental_counter_);
        } catch(...) {
          finder->rollback();
          throw;
        }
      }
      timer.stop();
      report_.seconds_evaluation += timer.time();
      if(!r) continue;
      c.info.patches_before = patches;
      c.info.faces_before = m.number_of_faces();
      c.info.patches_after = after;
      c.info.removed_faces = r.removed_faces;
      finder->rollback();
      if(!is_improving(c))
        continue;
      if(accept(std::vector<const GP_operator<Mesh>*>(1, &c.op)) != 0) {
        pool_[i].alive = false;
        continue;
      }
      // Executed again (accept() worked on a copy), as execute_gp_operator() would (same
      // mesh, flags and checks).
      if(!finder->trial(c.op.steps, long(c.op.predicted_removed_faces), true))
        throw std::logic_error("optimize_base_complex: an accepted operator did not execute again");
      for(std::size_t w : around) blocked_[w] = 1;
      finder->commit(m);
      finder.reset(); // its flags describe the mesh before the operator
      pool_[i].alive = false;
      patches = after;
      ++operations;
      const GP_operator<Mesh> op = c.op;
      const Base_complex_optimization_candidate info = c.info;
      collect_garbage(m);
      applied(op, info);
    }
  }

  // Collects the garbage of `m`, keeping the pool's halfedges valid: entries that used a
  // removed halfedge are dropped, the others renumbered.
  void collect_garbage(Mesh& m)
  {
    // Dead entries and records keep indices of an earlier numbering: never look them up.
    for(auto& p : pool_)
      if(p.alive)
        for(const auto& s : p.e.op.steps)
          if(m.is_removed(s.halfedge)) { p.alive = false; break; }
    // Removed halfedges' uids die; the records keep them (match_helices() skips them).
    std::vector<char> removed_h;
    if(uids_valid_) {
      removed_h.assign(uid_of_.size(), 0);
      for(std::size_t i = 0; i < uid_of_.size(); ++i)
        if(m.is_removed(Halfedge_index(typename Mesh::size_type(i)))) { removed_h[i] = 1; uid_dead_[uid_of_[i]] = 1; }
    }
    // Inside the visitor the removal flags are already permuted: drop removed vertices first.
    for(std::size_t v = 0; v < blocked_.size(); ++v)
      if(blocked_[v] && m.is_removed(Vertex_index(typename Mesh::size_type(v)))) blocked_[v] = 0;
    std::vector<char> blocked(blocked_.empty() ? 0 : m.number_of_vertices(), 0);
    auto remap = [&](const auto& vmap, const auto& hmap, const auto&) {
      for(auto& p : pool_)
        if(p.alive)
          for(auto& s : p.e.op.steps) s.halfedge = hmap[s.halfedge];
      if(uids_valid_) {
        std::vector<std::uint32_t> uids(uid_of_.size(), 0);
        std::size_t live = 0;
        for(std::size_t i = 0; i < uid_of_.size(); ++i)
          if(!removed_h[i]) {
            uids[std::size_t(hmap[Halfedge_index(typename Mesh::size_type(i))])] = uid_of_[i];
            ++live;
          }
        uids.resize(live);
        uid_of_.swap(uids);
      }
      for(std::size_t v = 0; v < blocked_.size(); ++v)
        if(blocked_[v])
          blocked[std::size_t(vmap[Vertex_index(typename Mesh::size_type(v))])] = 1;
    };
    m.collect_garbage(remap);
    blocked_.swap(blocked);
  }

  // Forgets the pool (the mesh was changed outside apply_pooled()).
  void clear_pool() { pool_.clear(); records_.clear(); alive_records_.clear(); uids_valid_ = false; }

  // An operator worth applying: fewer patches, and more than `face_weight` patches gained
  // per quad removed.
  bool is_improving(const Evaluated& e) const
  {
    return e.info.patches_after < e.info.patches_before &&
           double(e.info.patches_before - e.info.patches_after) > settings_.face_weight * double(e.info.removed_faces);
  }

  // A signature of a mesh state for the look-ahead's visited set.
  static std::vector<long> signature(std::size_t patches, const Mesh& m, const Q_helix_detection_result<Mesh>& d)
  {
    std::vector<long> sig;
    sig.push_back(long(patches));
    sig.push_back(long(m.number_of_faces()));
    std::vector<std::array<long, 3> > hs;
    for(const auto& h : d.helices) hs.push_back({long(h.pitch), long(h.turn_length), long(h.length)});
    std::sort(hs.begin(), hs.end());
    for(const auto& h : hs) sig.insert(sig.end(), h.begin(), h.end());
    return sig;
  }

  // Depth-first search over lossless GP-operators (worse states allowed) for a state with
  // fewer than `target` patches (see Settings::lookahead_depth).
  // Returns the state and the operators leading to it.
  bool lookahead(Mesh& m, std::size_t patches, std::size_t target, std::size_t depth,
                 std::set<std::vector<long> >& visited, std::size_t& nodes,
                 std::vector<Evaluated>& path, std::shared_ptr<Mesh>& found)
  {
    if(depth == 0 || nodes >= settings_.lookahead_nodes)
      return false;
    ++nodes;
    std::vector<Evaluated> children = expand(m, patches, true, settings_.seed + std::uint32_t(nodes));
    // Children with new states only, fewest patches first, then lower helix potential.
    std::vector<std::pair<double, std::size_t> > order;
    std::vector<std::vector<long> > sigs(children.size());
    for(std::size_t i = 0; i < children.size(); ++i) {
      const auto d = detect_q_helices(*children[i].child);
      sigs[i] = signature(children[i].info.patches_after, *children[i].child, d);
      if(visited.count(sigs[i]))
        continue;
      visited.insert(sigs[i]);
      if(children[i].info.patches_after < target) {
        path.push_back(children[i]);
        found = children[i].child;
        return true;
      }
      order.emplace_back(double(children[i].info.patches_after) * 1e9 + helix_potential(d), i);
    }
    std::sort(order.begin(), order.end());
    for(const auto& o : order) {
      Evaluated& c = children[o.second];
      path.push_back(c);
      if(lookahead(*c.child, c.info.patches_after, target, depth - 1, visited, nodes, path, found))
        return true;
      path.pop_back();
    }
    return false;
  }

private:
  // Rolls a pending trial back however the scope is left.
  template <class Finder = GP_operator_finder<Mesh> >
  struct Rollback_guard
  {
    Finder& finder;
    ~Rollback_guard() { finder.rollback(); }
  };
  // Trial executions that need no search (apply_disjoint()): a finder's flags and undo-logged
  // executor without its graph's transitions and search records, which were most of the
  // cost of building one after every operator applied there.
  struct Trial_executor
  {
    typedef typename GP_operator_finder<Mesh>::Context Context;
    typedef typename GP_operator_finder<Mesh>::Executor Executor;
    Context context;
    Executor executor;
    template <class NamedParameters>
    Trial_executor(Mesh& m, const NamedParameters& np)
      : context(m, get(CGAL::vertex_point, m), np, false), executor(context) {}
    Trial_executor(const Trial_executor&) = delete; // the executor refers to the context
    template <class Steps>
    GP_execution_result trial(const Steps& steps, long predicted, bool check_invariants)
    {
      const internal::Gp_walk_result w = executor.run(steps, predicted, check_invariants);
      GP_execution_result r;
      r.status = w.status;
      r.failed_step = w.failed_step;
      if(w.ok()) r.removed_faces = w.removed_faces;
      return r;
    }
    template <class Element>
    bool removed_by_trial(Element x) const { return executor.removed_by_run(x); }
    const Executor& last_trial() const { return executor; }
    void rollback() { executor.rollback(); }
    // Keeps the pending successful trial, as execute_gp_operator() does.
    void commit(Mesh& m) { internal::commit_keeping_features(m, executor, features(m)); }
  };

  Settings settings_;
  Visitor& visitor_;
  Base_complex_optimization_report& report_;
  // A helper thread's workspace for one round: GP-operator searches and trial executions
  // modify the mesh they run on (and roll back), so each helper has a copy of the round's
  // mesh (same indices, so what it finds applies to the original) with its own finder and
  // patch counter.
  struct Lane
  {
    std::unique_ptr<Mesh> mesh;
    std::unique_ptr<GP_operator_finder<Mesh> > finder;
    Patch_counter<Point> counter;
    Incremental_patch_counter<Point> incremental;
  };
  std::vector<Lane> lanes_;
  std::vector<Pooled> pool_;
  std::vector<Helix_record> records_;
  std::vector<std::size_t> alive_records_; // the records of the latest detection, ascending
  std::vector<char> blocked_; // vertices near this round's applied operators
  std::vector<Halfedge_index> loop_list_; // the halfedges loop_protection() flagged
  std::vector<unsigned> match_stamp_;     // same_uids()
  std::vector<std::uint32_t> uid_of_;     // halfedge index -> uid (ensure_uids())
  std::vector<char> uid_dead_;            // uid -> removed
  bool uids_valid_ = false;
  std::vector<std::uint32_t> votes_;      // match_helices(), by record
  unsigned match_epoch_ = 0;
public:
  std::size_t face_floor_rejections_ = 0; // candidates dropped because of the quad floor
private:
  Patch_counter<Point> patch_counter_;
  Patch_layout<Point> layout_;                       // of the round's mesh (pooled_round())
  Incremental_patch_counter<Point> incremental_counter_;
};

} // namespace internal

namespace internal {

// The quad floor: `minimum_number_of_faces` alone if only it is given, otherwise the larger of
// it and `minimum_face_ratio` of the input's quads (while the bounds are on).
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

// The optimizer's input check (Invalid_quad_mesh before anything changes), then the garbage
// collection every later step assumes.
template <class Point>
void check_and_collect_garbage(CGAL::Surface_mesh<Point>& pm)
{
  const Mesh_check c = check_quad_mesh(pm);
  if(!c)
    throw Invalid_quad_mesh(c.defect, "optimize_base_complex: " + c.message);
  if(pm.has_garbage())
    pm.collect_garbage();
}

// optimize_base_complex() on `pm` itself (no coarsening).
template <class Point, class NamedParameters>
Base_complex_optimization_report optimize_one_level(CGAL::Surface_mesh<Point>& pm, const NamedParameters& np)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;

  CGAL::Real_timer total;
  total.start();
  check_and_collect_garbage(pm);

  const unsigned int smoothing = choose_parameter(get_parameter(np, internal_np::number_of_smoothing_iterations), 2u);
  const std::uint32_t seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  const std::size_t max_ops = choose_parameter(get_parameter(np, internal_np::maximum_number_of_operations),
                                               (std::numeric_limits<std::size_t>::max)());
  const bool allow_merges = choose_parameter(get_parameter(np, internal_np::allow_singularity_merges), false);
  const double time_limit = choose_parameter(get_parameter(np, internal_np::time_limit),
                                             std::numeric_limits<double>::infinity());
  Base_complex_optimization_visitor_base default_visitor;
  auto&& visitor = choose_parameter(CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);

  // Our own copies of the user's flags, as properties of pm: they follow every GP-operator
  // (glued feature edges stay features) and every garbage collection.
  auto user_features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                        CGAL::Constant_property_map<Edge_index, bool>(false));
  auto user_constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                           CGAL::Constant_property_map<Vertex_index, bool>(false));
  // A user's vertex_point_map: the optimizer works on pm's own points, so the user's
  // positions go in for the run (pm's own points are kept in a property that follows every
  // operator) and the results go back to the user's map at the end.
  constexpr bool user_points =
    !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::vertex_point_t>::value;
  auto user_vpm = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_point),
                                   get_property_map(CGAL::vertex_point, pm));
  typename Mesh::template Property_map<Vertex_index, Point> own_points;
  if(user_points) {
    own_points = pm.template add_property_map<Vertex_index, Point>("v:qms_optimizer_own_point").first;
    for(auto v : pm.vertices()) {
      own_points[v] = pm.point(v);
      pm.point(v) = get(user_vpm, v);
    }
  }
  const Mesh input_snapshot = pm;
  auto features = pm.template add_property_map<Edge_index, bool>("e:qms_optimizer_feature", false).first;
  auto constrained = pm.template add_property_map<Vertex_index, bool>("v:qms_optimizer_constrained", false).first;
  for(auto e : pm.edges()) features[e] = bool(get(user_features, e));
  for(auto v : pm.vertices()) constrained[v] = bool(get(user_constrained, v));
  auto remove_own_maps = [&]() {
    pm.remove_property_map(features);
    pm.remove_property_map(constrained);
    auto uid = pm.template property_map<typename Mesh::Face_index, std::uint32_t>("f:qms_fidelity_uid");
    if(uid.second) pm.remove_property_map(uid.first); // (Fidelity_monitor's)
    if(user_points) { // results to the user's map (which may be pm's own points), own points back
      std::vector<Point> result;
      result.reserve(pm.number_of_vertices());
      for(auto v : pm.vertices()) result.push_back(pm.point(v));
      for(auto v : pm.vertices()) pm.point(v) = own_points[v];
      pm.remove_property_map(own_points);
      std::size_t i = 0;
      for(auto v : pm.vertices()) put(user_vpm, v, result[i++]);
    }
  };

  Base_complex_optimization_report report;
  report.seed = seed;
  try {
    report.input = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(features));
    const auto gp_np = parameters::edge_is_feature_map(features,
                         parameters::allow_singularity_merges(allow_merges,
                           CGAL::parameters::vertex_is_constrained_map(constrained)));
    const Smoothing_reference<Point> reference(input_snapshot, features);

    std::size_t patches = report.input.base_complex.number_of_patches;
    // The best state so far: `pm` itself while its last round improved (every operator
    // applied outside the look-ahead removes patches), copied only before a look-ahead path
    // may leave it.
    std::unique_ptr<Mesh> best_copy;
    std::size_t best_patches = patches, best_operations = 0;
    report.trajectory.push_back({0, pm.number_of_faces(), patches});
    const std::size_t input_faces = pm.number_of_faces();
    typedef internal::Base_complex_optimizer<Point, std::remove_reference_t<decltype(visitor)> > Optimizer;
    typename Optimizer::Settings settings;
    settings.allow_merges = allow_merges;
    settings.face_weight = choose_parameter(get_parameter(np, internal_np::face_loss_weight), 0.0);
    settings.seed = seed;
    settings.minimum_faces = internal::minimum_faces_of(np, input_faces);
    settings.goal_directed = input_faces >= settings.goal_directed_from_faces;
    settings.threads = (std::max)(std::size_t(1), std::size_t(choose_parameter(get_parameter(np, internal_np::number_of_threads), 1u)));
    // The stop at operator boundaries (below and in apply_disjoint()); once asked, it stays.
    const char* stop_cause = nullptr;
    settings.stop = [&]() {
      if(!stop_cause) {
        if(total.time() >= time_limit) stop_cause = "time_limit";
        else if(visitor.stop_requested()) stop_cause = "visitor";
      }
      return stop_cause != nullptr;
    };

    Optimizer optimizer(settings, visitor, report);
    std::set<std::vector<long> > visited; // states the look-ahead went through

    // The bounds (on by default): every candidate chosen is executed on a copy of the mesh
    // and smoothed around its path there, and applied only if that copy is still within
    // them, measured on the region it changed.
    const auto bounds = internal::fidelity_bounds_of<Point>(np);
    const Fidelity_reference<Point> fidelity_reference(input_snapshot);
    internal::Fidelity_monitor<Point> monitor(fidelity_reference, bounds, pm);
    const auto smoothing_np = [smoothing](Mesh& m) {
      return parameters::edge_is_feature_map(Optimizer::features(m),
               CGAL::parameters::vertex_is_constrained_map(Optimizer::constrained(m)).number_of_iterations(smoothing));
    };
    std::unique_ptr<Mesh> accepted;                       // the copy of the last accepted candidate
    typename internal::Fidelity_monitor<Point>::Verdict accepted_verdict;
    std::array<std::size_t, 5> round_rejections{};        // by internal::Fidelity_bound
    // One candidate's check, touching nothing shared (several run at once, see pooled_round()).
    struct Checked
    {
      std::unique_ptr<Mesh> mesh;
      typename internal::Fidelity_monitor<Point>::Verdict verdict;
      bool executed = false;
    };
    auto check_one = [&](const GP_operator<Mesh>& op, Checked& c) {
      std::vector<char> region(pm.num_vertices(), 0);
      Optimizer::block_around(pm, op, region);
      internal::grow_vertex_flags(pm, region, 2);
      c.mesh.reset(new Mesh(pm));
      c.executed = bool(execute_gp_operator(*c.mesh, op, optimizer.gp_parameters(*c.mesh)));
      if(!c.executed) return; // (cannot differ from its trial execution; kept as a guard)
      std::vector<char> region_after = internal::collect_garbage_keeping_flags(*c.mesh, region);
      if(smoothing > 0)
        internal::smooth_tangentially_some(*c.mesh, reference, smoothing_np(*c.mesh), &region_after);
      c.verdict = monitor.check(pm, region, *c.mesh, region_after);
    };
    auto accept = [&](const std::vector<const GP_operator<Mesh>*>& ops) -> std::size_t {
      CGAL::Real_timer t;
      t.start();
      std::vector<Checked> checked(ops.size());
      internal::run_parallel_tasks(ops.size(), settings.threads,
                                   [&](std::size_t k, std::size_t) { check_one(*ops[k], checked[k]); });
      t.stop();
      report.seconds_smoothing += t.time();
      for(std::size_t k = 0; k < ops.size(); ++k) {
        if(!checked[k].executed) continue;
        if(!checked[k].verdict) {
          ++round_rejections[std::size_t(checked[k].verdict.failed)];
          continue;
        }
        accepted = std::move(checked[k].mesh);
        accepted_verdict = std::move(checked[k].verdict);
        return k;
      }
      return (std::numeric_limits<std::size_t>::max)();
    };
    // After the accepted operator was applied to pm (and its garbage collected, as on the
    // copy): pm takes the copy's smoothed positions, the monitor its figures.
    auto take_accepted = [&]() {
      if(!accepted || !internal::same_connectivity(pm, *accepted))
        throw std::logic_error("optimize_base_complex: the applied operator differs from the accepted one");
      auto uid = internal::Fidelity_monitor<Point>::uids(pm), accepted_uid = internal::Fidelity_monitor<Point>::uids(*accepted);
      for(Vertex_index v : pm.vertices()) pm.point(v) = accepted->point(v);
      for(auto f : pm.faces()) uid[f] = accepted_uid[f];
      monitor.commit(accepted_verdict);
      accepted.reset();
    };
    // A whole-mesh check (after changes made without accept(): the look-ahead).
    auto within_bounds = [&](const Quad_mesh_fidelity& f) { return monitor.within(f); };
    auto applied = [&](const GP_operator<Mesh>& o, const Base_complex_optimization_candidate& c) {
      take_accepted();
      ++report.operations;
      patches = c.patches_after;
      report.trajectory.push_back({report.operations, pm.number_of_faces(), patches});
      visitor.on_operator_applied(o, c);
    };
    std::size_t last_round_floor = 0;
    bool stopped_by_operations = false;
    const char* stopped_by = "maximum_number_of_operations";
    for(;;) {
      Q_helix_detection_result<Mesh> detection;
      const bool at_max_ops = report.operations >= max_ops;
      if(at_max_ops || settings.stop()) {
        // Detection only, for the report.
        detection = detect_q_helices(pm);
        visitor.on_helices_detected(detection);
        if(report.rounds == 0)
          report.input_q_helices = detection.helices.size();
        report.output_q_helices = detection.helices.size();
        ++report.rounds;
        report.reached_maximum_number_of_operations = at_max_ops && !detection.helices.empty();
        if(!at_max_ops) stopped_by = stop_cause;
        stopped_by_operations = true;
        break;
      }
      round_rejections.fill(0);
      const std::size_t floor_before = optimizer.face_floor_rejections_;
      const std::size_t chosen = optimizer.pooled_round(pm, patches, report.operations, seed, detection,
                                                        std::function<void()>(), accept);
      last_round_floor = optimizer.face_floor_rejections_ - floor_before;
      for(std::size_t b = 1; b < round_rejections.size(); ++b) report.rejections[b] += round_rejections[b];
      report.rejections[std::size_t(internal::Fidelity_bound::face_ratio)] += last_round_floor;
      if(report.rounds == 0)
        report.input_q_helices = detection.helices.size();
      report.output_q_helices = detection.helices.size();
      ++report.rounds;
      if(chosen != (std::numeric_limits<std::size_t>::max)()) {
        if(!optimizer.apply_pooled(pm, chosen))
          break; // cannot differ from the trial; kept as a guard
        const GP_operator<Mesh> op = optimizer.pooled(chosen).e.op;
        const Base_complex_optimization_candidate info = optimizer.pooled(chosen).e.info;
        optimizer.collect_garbage(pm);
        applied(op, info);
        // Large meshes: more operators this round, away from those applied (one helix
        // detection for several operators).
        optimizer.apply_disjoint(pm, patches, report.operations, max_ops, applied, accept);
      } else {
        // Stuck: look for lossless operators through worse states to a better one.
        if(input_faces >= settings.lookahead_below_faces)
          break;
        std::vector<typename Optimizer::Evaluated> path;
        std::shared_ptr<Mesh> found;
        std::size_t nodes = 0;
        visited.insert(Optimizer::signature(patches, pm, detection));
        if(!optimizer.lookahead(pm, patches, best_patches, settings.lookahead_depth, visited, nodes, path, found))
          break;
        // Replay the path on pm: every operator was found on the garbage-collected state the
        // one before it left, which the replay reproduces index for index.
        if(best_operations == report.operations && !path.empty())
          best_copy.reset(new Mesh(pm));
        for(const auto& step : path) {
          if(!execute_gp_operator(pm, step.op, gp_np))
            throw std::logic_error("optimize_base_complex: a look-ahead operator did not replay");
          pm.collect_garbage();
          ++report.operations;
          patches = step.info.patches_after;
          report.trajectory.push_back({report.operations, pm.number_of_faces(), patches});
          visitor.on_operator_applied(step.op, step.info);
        }
        optimizer.clear_pool(); // the replay renumbered the mesh
        (void)found;
        CGAL::Real_timer t;
        t.start();
        if(smoothing > 0)
          smooth_tangentially(pm, reference, smoothing_np(pm));
        // The path was not checked step by step: the whole mesh is, and the search stops
        // here (the best state is returned) if it left the bounds.
        if(bounds.enabled) {
          const Quad_mesh_fidelity f = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, settings.threads > 1);
          t.stop();
          report.seconds_smoothing += t.time();
          if(!within_bounds(f)) {
            ++report.rejected_lookahead_paths;
            break;
          }
          monitor.restart(pm);
        }
      }
      Base_complex_optimization_progress progress;
      progress.round = report.rounds;
      progress.operations = report.operations;
      progress.faces = pm.number_of_faces();
      progress.patches = patches;
      progress.q_helices = detection.helices.size();
      if(patches < best_patches) {
        best_copy.reset(); // pm is the best state
        best_patches = patches;
        best_operations = report.operations;
      }
      progress.best_patches = best_patches;
      progress.seconds = total.time();
      visitor.on_progress(progress);
    }
    // Why the search ended: the operator bound, the bound that refused the last round's
    // improving candidates most often, or nothing improving left.
    {
      std::size_t most = 0;
      report.stopped_by = stopped_by_operations ? stopped_by : "no_improving_operator";
      if(!stopped_by_operations) {
        std::array<std::size_t, 5> last = round_rejections;
        last[std::size_t(internal::Fidelity_bound::face_ratio)] = last_round_floor;
        for(std::size_t b = 1; b < last.size(); ++b)
          if(last[b] > most) { most = last[b]; report.stopped_by = internal::fidelity_bound_name(internal::Fidelity_bound(b)); }
      }
    }
    if(best_operations != report.operations) {
      if(!best_copy)
        throw std::logic_error("optimize_base_complex: the best state was not kept");
      internal::restore_in_place(pm, *best_copy);
      report.operations = best_operations;
      while(!report.trajectory.empty() && report.trajectory.back().operations > best_operations)
        report.trajectory.pop_back();
    }
    CGAL::Real_timer timer;
    timer.start();
    if(smoothing > 0 && report.operations > 0) {
      // The final relaxation everywhere, kept only if the whole mesh is still within the
      // bounds; otherwise the state before it, and if even that fails (the region checks
      // sample less densely), the input.
      std::unique_ptr<Mesh> unsmoothed(bounds.enabled ? new Mesh(pm) : nullptr);
      smooth_tangentially(pm, reference, parameters::edge_is_feature_map(features,
                            CGAL::parameters::vertex_is_constrained_map(constrained)
                              .number_of_iterations(2 * smoothing)));
      report.output_fidelity = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, settings.threads > 1);
      if(unsmoothed && !within_bounds(report.output_fidelity)) {
        internal::restore_in_place(pm, *unsmoothed);
        report.output_fidelity = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, settings.threads > 1);
        if(!within_bounds(report.output_fidelity)) {
          internal::restore_in_place(pm, input_snapshot);
          report.operations = 0;
          report.trajectory.resize(1);
          report.stopped_by = "final_check";
          report.output_fidelity = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, settings.threads > 1);
        }
      }
    } else {
      report.output_fidelity = compute_quad_mesh_fidelity(fidelity_reference, pm, 1. / 400, settings.threads > 1);
    }
    report.input_fidelity = internal::size_figures(fidelity_reference, input_snapshot);
    timer.stop();
    report.seconds_smoothing += timer.time();
    report.output = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(features));
    report.output_q_helices = detect_q_helices(pm).helices.size();
    // Hand the updated feature flags back to the user's map.
    for(auto e : pm.edges())
      put(user_features, e, features[e]);
  } catch(...) {
    internal::restore_in_place(pm, input_snapshot); // pm's points now hold the user's input positions
    remove_own_maps();                              // and go back to where they came from
    throw;
  }
  remove_own_maps();
  report.seconds = total.time();
  return report;
}

// A flag per element index, as a readable property map (the coarsening's inputs).
template <class Key>
struct Flag_map
{
  typedef Key key_type;
  typedef bool value_type;
  typedef bool reference;
  typedef boost::read_write_property_map_tag category;
  std::vector<char>* flags = nullptr;
  friend bool get(const Flag_map& m, Key k) { return (*m.flags)[std::size_t(k)] != 0; }
  friend void put(const Flag_map& m, Key k, bool b) { (*m.flags)[std::size_t(k)] = b ? 1 : 0; }
};

// The user's visitor for a run on a coarsened mesh: faces are counted on the refined states
// (times `scale`), as in the report's trajectory; everything else is the coarse mesh's.
template <class Inner>
struct Refined_figures_visitor : Base_complex_optimization_visitor_base
{
  Inner* inner = nullptr;
  std::size_t scale = 1;
  template <class Detection>
  void on_helices_detected(const Detection& d) { inner->on_helices_detected(d); }
  template <class Helix>
  void on_helix_selected(const Helix& h) { inner->on_helix_selected(h); }
  Base_complex_optimization_candidate refined(Base_complex_optimization_candidate c) const
  {
    c.faces_before *= scale;
    c.removed_faces *= scale;
    return c;
  }
  template <class GPOperator>
  void on_operator_rejected(const GPOperator& op, const Base_complex_optimization_candidate& c)
  {
    inner->on_operator_rejected(op, refined(c));
  }
  template <class GPOperator>
  void on_operator_applied(const GPOperator& op, const Base_complex_optimization_candidate& c)
  {
    inner->on_operator_applied(op, refined(c));
  }
  void on_progress(Base_complex_optimization_progress p)
  {
    p.faces *= scale;
    inner->on_progress(p);
  }
  bool stop_requested() { return inner->stop_requested(); }
};

// The user's visitor for the repetition of the winning start (several starts): with
// `stop_forwarded` false its stop is not asked (it stopped the starts already; the repetition
// ends where the winner did, by its number of operators).
template <class Inner>
struct Start_replay_visitor : Refined_figures_visitor<Inner>
{
  bool stop_forwarded = true;
  bool stop_requested() { return stop_forwarded && this->inner->stop_requested(); }
};

// A start's visitor (several starts): it stops when the caller, who polls the user's visitor
// and the clock, says so, and counts the operators applied, so that the repetition of the
// winner on pm can stop after the same one.
struct Start_stop_visitor : Base_complex_optimization_visitor_base
{
  const std::atomic<int>* stop = nullptr; // 0: go on; 1: time limit; 2: the user's visitor
  std::size_t applied = 0;
  template <class GPOperator>
  void on_operator_applied(const GPOperator&, const Base_complex_optimization_candidate&) { ++applied; }
  bool stop_requested() { return stop->load() != 0; }
};

} // namespace internal

namespace internal {

// optimize_base_complex() with one start.
template <class Point, class NamedParameters>
Base_complex_optimization_report optimize_single_start(CGAL::Surface_mesh<Point>& pm, const NamedParameters& np)
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  constexpr bool user_points =
    !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::vertex_point_t>::value;
  if constexpr(user_points) {
    return internal::optimize_one_level(pm, np); // (no coarsening with the user's points)
  } else {
    CGAL::Real_timer total;
    total.start();
    internal::check_and_collect_garbage(pm);
    auto user_features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                          CGAL::Constant_property_map<Edge_index, bool>(false));
    auto user_constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                             CGAL::Constant_property_map<Vertex_index, bool>(false));
    const bool coarsen = choose_parameter(get_parameter(np, internal_np::coarsen_uniform_refinements), true);
    const std::size_t min_faces = internal::minimum_faces_of(np, pm.number_of_faces());
    const unsigned int smoothing =
      choose_parameter(get_parameter(np, internal_np::number_of_smoothing_iterations), 2u);

    // The coarsest mesh the input uniformly refines (each level a quarter of the faces).
    std::vector<char> feature(pm.number_of_edges()), constrained(pm.number_of_vertices());
    for(Edge_index e : pm.edges()) feature[std::size_t(e)] = get(user_features, e) ? 1 : 0;
    for(Vertex_index v : pm.vertices()) constrained[std::size_t(v)] = get(user_constrained, v) ? 1 : 0;
    std::deque<internal::Uniform_coarsening<Point> > levels; // deque: push_back keeps references
    for(const Mesh* fine = &pm; coarsen;) {
      internal::Uniform_coarsening<Point> c;
      if(!internal::coarsen_uniform_refinement(*fine, internal::Flag_map<Edge_index>{&feature},
                                               internal::Flag_map<Vertex_index>{&constrained}, c))
        break;
      feature = c.coarse_feature;
      constrained = c.coarse_constrained;
      levels.push_back(std::move(c));
      fine = &levels.back().coarse;
    }
    Mesh& work = levels.empty() ? pm : levels.back().coarse;
    // Its flags as properties of `work`: they follow every operator.
    auto work_feature = work.template add_property_map<Edge_index, bool>("e:qms_level_feature", false).first;
    auto work_constrained = work.template add_property_map<Vertex_index, bool>("v:qms_level_constrained", false).first;
    for(Edge_index e : work.edges()) work_feature[e] = feature[std::size_t(e)] != 0;
    for(Vertex_index v : work.vertices()) work_constrained[v] = constrained[std::size_t(v)] != 0;
    auto remove_work_maps = [&]() {
      work.remove_property_map(work_feature);
      work.remove_property_map(work_constrained);
    };
    std::size_t scale = 1;
    for(std::size_t k = 0; k < levels.size(); ++k) scale *= 4;
    Base_complex_optimization_visitor_base default_visitor;
    auto&& user_visitor =
      choose_parameter(CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);
    internal::Refined_figures_visitor<std::remove_reference_t<decltype(user_visitor)> > visitor;
    visitor.inner = &user_visitor;
    visitor.scale = scale;
    Base_complex_optimization_report report;
    // The time limit counts from this call, the coarsening included.
    const double remaining = (std::max)(0., choose_parameter(get_parameter(np, internal_np::time_limit),
                                                              std::numeric_limits<double>::infinity()) - total.time());
    try {
      report = internal::optimize_one_level(work,
        parameters::edge_is_feature_map(work_feature,
          parameters::minimum_number_of_faces((min_faces + scale - 1) / scale,
            parameters::time_limit(remaining,
              np.vertex_is_constrained_map(work_constrained).visitor(std::ref(visitor))))));
    } catch(...) {
      remove_work_maps();
      throw;
    }
    if(levels.empty()) {
      for(Edge_index e : pm.edges()) put(user_features, e, bool(work_feature[e]));
      remove_work_maps();
      report.seconds = total.time();
      return report;
    }
    report.refinement_levels = levels.size();
    for(auto& t : report.trajectory) t.faces *= scale;
    if(report.operations == 0) { // nothing applied: pm stays as it is
      report.input_fidelity = report.output_fidelity = internal::size_figures(Fidelity_reference<Point>(pm), pm);
      report.input = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(user_features));
      report.input_q_helices = detect_q_helices(pm).helices.size();
      report.output = report.input;
      report.output_q_helices = report.input_q_helices;
      report.seconds = total.time();
      return report;
    }
    // Refined back level by level, then put onto the input surface by the smoothing (every
    // step projects).
    feature.assign(work.number_of_edges(), 0);
    constrained.assign(work.number_of_vertices(), 0);
    for(Edge_index e : work.edges()) feature[std::size_t(e)] = work_feature[e] ? 1 : 0;
    for(Vertex_index v : work.vertices()) constrained[std::size_t(v)] = work_constrained[v] ? 1 : 0;
    remove_work_maps();
    Mesh refined = work;
    for(std::size_t k = 0; k < levels.size(); ++k) {
      std::vector<char> f, c;
      refined = internal::refine_uniformly(refined, feature, constrained, f, c);
      feature.swap(f);
      constrained.swap(c);
    }
    CGAL::Real_timer timer;
    timer.start();
    if(smoothing > 0) {
      auto rf = refined.template add_property_map<Edge_index, bool>("e:qms_level_feature", false).first;
      auto rc = refined.template add_property_map<Vertex_index, bool>("v:qms_level_constrained", false).first;
      for(Edge_index e : refined.edges()) rf[e] = feature[std::size_t(e)] != 0;
      for(Vertex_index v : refined.vertices()) rc[v] = constrained[std::size_t(v)] != 0;
      const Smoothing_reference<Point> reference(pm, user_features);
      smooth_tangentially(refined, reference, parameters::edge_is_feature_map(rf,
                            CGAL::parameters::vertex_is_constrained_map(rc).number_of_iterations(2 * smoothing)));
      refined.remove_property_map(rf);
      refined.remove_property_map(rc);
    }
    timer.stop();
    report.seconds_smoothing += timer.time();
    // The figures before pm changes: nothing after the copy below can throw but the copy.
    report.input = compute_quad_mesh_statistics(pm, parameters::edge_is_feature_map(user_features));
    report.input_q_helices = detect_q_helices(pm).helices.size();
    // The bounds held on the coarse mesh against the coarse input; the refined result is
    // checked whole against the input itself, and left out if it fails.
    const auto bounds = internal::fidelity_bounds_of<Point>(np);
    const Fidelity_reference<Point> fine_reference(pm);
    report.input_fidelity = internal::size_figures(fine_reference, pm);
    report.output_fidelity = compute_quad_mesh_fidelity(fine_reference, refined, 1. / 400,
      choose_parameter(get_parameter(np, internal_np::number_of_threads), 1u) > 1);
    if(!internal::Fidelity_monitor<Point>::within(bounds, fine_reference, report.output_fidelity)) {
      report.output = report.input;
      report.output_q_helices = report.input_q_helices;
      report.operations = 0;
      report.trajectory.resize(1);
      report.stopped_by = "final_check";
      report.output_fidelity = report.input_fidelity;
      report.seconds = total.time();
      return report;
    }
    report.output = compute_quad_mesh_statistics(refined,
                      parameters::edge_is_feature_map(internal::Flag_map<Edge_index>{&feature}));
    report.output_q_helices = detect_q_helices(refined).helices.size();
    internal::restore_in_place(pm, refined);
    for(Edge_index e : pm.edges()) put(user_features, e, feature[std::size_t(e)] != 0);
    report.seconds = total.time();
    return report;
  }
}

} // namespace internal

/// \ingroup PkgQuadMeshStructureOptimizerRef
/// Optimizes the base complex of the all-quad mesh `pm` without changing its singularities
/// (Section 3 of the paper, with trial evaluation). Each round detects the minimal
/// q-helices and, for every helix not seen in an earlier round (at most 120, or 10 on meshes
/// of 10,000 quads or more), computes its GP-operator corrections (`q_helix_corrections()`:
/// columns across the helix bundle, both shift directions, each column closed by the
/// cheapest cycle with collapse steps costing 3, and in rounds where nothing improves also
/// by the paper's shortest cycle; on meshes of 10,000 quads or more the helices beyond the
/// bound are searched 10 at a time until one improves); a helix
/// that continues one the last operators changed keeps that helix's surviving corrections
/// and gets 2 new columns instead of 6. Pitch-0 quad loops are protected (no shift of an edge
/// beside them), as are helices with at least two windings outside the bundle being
/// repaired. The corrections of all helices form a pool kept across rounds (an operator
/// changes the mesh only along its path; operators that lost an edge are dropped). Each
/// candidate is trial-executed and its base-complex patches counted; the pool is ranked by
/// patches gained per quad removed (plus one) and re-evaluated lazily on the current mesh
/// until the best candidate is current. It is applied if it improves (gains more than
/// `face_loss_weight` patches per removed quad). When nothing improves on a mesh of fewer
/// than 10,000 quads, a bounded depth-first look-ahead over lossless operators (shift rings,
/// worse states allowed) searches for a better state: the cubes with a shifted band need it.
/// After every round
/// the surroundings of its operators are relaxed tangentially (projected onto the input
/// surface); the returned mesh is relaxed everywhere. The mesh
/// with the fewest patches seen is returned.
///
/// The returned mesh is a valid all-quad `Surface_mesh` with the same Euler characteristic
/// and the same singular vertices (valences) as the input; its garbage is collected (indices
/// renumbered). Strong guarantee: if the input is not a valid all-quad mesh,
/// `Invalid_quad_mesh` is thrown before anything changes; if anything throws later (a
/// visitor, `std::bad_alloc`), `pm` is restored exactly and the exception propagates.
/// Deterministic: the same input and seed give the same output.
///
/// If `pm` is a uniform refinement (every quad split into four, as by one step of
/// Catmull-Clark or linear subdivision; recognized from the connectivity, every singular
/// vertex a corner of the coarser mesh), no single GP-operator improves it: every pitch is
/// even. The optimizer then works on the coarsest mesh `pm` refines (its operators are those
/// of two, four, ... units of pitch on `pm`), refines the result back and relaxes it onto the
/// input surface. The visitor hears of the coarsest mesh's helices and operators;
/// `Base_complex_optimization_report::refinement_levels` says how many times it coarsened.
///
/// \cgalNamedParamsBegin
///   \cgalParamNBegin{vertex_point_map}
///     \cgalParamDescription{the vertex positions the optimizer reads and writes (it works on
///       `pm`'s own points in between, which it gives back unchanged)}
///     \cgalParamType{a class model of `ReadWritePropertyMap` with `vertex_descriptor` as key and `Point` as value}
///     \cgalParamDefault{`get(CGAL::vertex_point, pm)`}
///   \cgalParamNEnd
///   \cgalParamNBegin{edge_is_feature_map}
///     \cgalParamDescription{feature edges: never shifted, two feature lines never merged,
///       feature vertices slide along their lines when smoothing; updated where edges are glued}
///     \cgalParamType{a class model of `ReadWritePropertyMap` with `edge_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no feature edges}
///   \cgalParamNEnd
///   \cgalParamNBegin{vertex_is_constrained_map}
///     \cgalParamDescription{vertices never merged or moved}
///     \cgalParamType{a class model of `ReadablePropertyMap` with `vertex_descriptor` as key and `bool` as value}
///     \cgalParamDefault{no constrained vertex}
///   \cgalParamNEnd
///   \cgalParamNBegin{allow_singularity_merges}
///     \cgalParamDescription{whether a GP-operator may merge singular vertices (the valences then change)}
///     \cgalParamType{Boolean}
///     \cgalParamDefault{`false`}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_smoothing_iterations}
///     \cgalParamDescription{tangential relaxation sweeps after each round, around its
///       operators (the final mesh gets twice as many, everywhere)}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`2`}
///   \cgalParamNEnd
///   \cgalParamNBegin{random_seed}
///     \cgalParamDescription{seed of the order in which correction columns are tried}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{face_loss_weight}
///     \cgalParamDescription{how many patches a removed quad costs when operators are ranked:
///       an operator is applied only if it gains more patches than this times the quads it removes}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.0` (any operator that removes patches improves)}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_number_of_faces}
///     \cgalParamDescription{no GP-operator is applied that would leave fewer faces}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{`0`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_number_of_operations}
///     \cgalParamDescription{upper bound on applied GP-operators}
///     \cgalParamType{std::size_t}
///     \cgalParamDefault{unlimited}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_threads}
///     \cgalParamDescription{threads for the GP-operator searches and the first trial
///       executions of each round (`std::thread`; each helper thread works on its own copy of
///       the mesh); the result is the same with any number}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`1`}
///   \cgalParamNEnd
///   \cgalParamNBegin{coarsen_uniform_refinements}
///     \cgalParamDescription{whether a uniform refinement is optimized on the mesh it refines
///       (see above; not with a user `vertex_point_map`)}
///     \cgalParamType{bool}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{respect_fidelity_bounds}
///     \cgalParamDescription{whether every output honours the fidelity bounds (no new folded quads,
///       `maximum_size_growth`, `maximum_hausdorff_distance`, `minimum_face_ratio`); see the
///       manual's Fidelity bounds}
///     \cgalParamType{bool}
///     \cgalParamDefault{`true`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_size_growth}
///     \cgalParamDescription{no output quad larger than this times the input's local quad area}
///     \cgalParamType{double}
///     \cgalParamDefault{`4`}
///   \cgalParamNEnd
///   \cgalParamNBegin{maximum_hausdorff_distance}
///     \cgalParamDescription{largest two-sided Hausdorff distance between input and output, over
///       the input's bounding-box diagonal}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.01`}
///   \cgalParamNEnd
///   \cgalParamNBegin{minimum_face_ratio}
///     \cgalParamDescription{the output keeps at least this fraction of the input's quads
///       (`minimum_number_of_faces` alone replaces it; with both, the larger floor holds)}
///     \cgalParamType{double}
///     \cgalParamDefault{`0.7`}
///   \cgalParamNEnd
///   \cgalParamNBegin{number_of_starts}
///     \cgalParamDescription{independent greedy runs, each with its own seed derived from
///       `random_seed`, run on copies (on `number_of_threads` threads, one each); the one with the
///       fewest patches (then the most quads, then the smallest distance) is run again on `pm`
///       with the user's maps and visitor. The result does not depend on the number of threads}
///     \cgalParamType{unsigned int}
///     \cgalParamDefault{`1`}
///   \cgalParamNEnd
///   \cgalParamNBegin{time_limit}
///     \cgalParamDescription{a soft limit in seconds on the search: the first operator boundary
///       after it ends the run with the best state so far, which is then refined back, smoothed
///       and checked whole as usual (`stopped_by` is `time_limit`). With several starts it stops
///       the starts; the winner is then repeated on `pm` up to where it stopped, which takes
///       about as long again}
///     \cgalParamType{double}
///     \cgalParamDefault{no limit}
///   \cgalParamNEnd
///   \cgalParamNBegin{visitor}
///     \cgalParamDescription{told of every detection, candidate and applied operator, and
///       progress; its `stop_requested()` ends the run at an operator boundary as `time_limit` does
///       (`stopped_by` is `visitor`)}
///     \cgalParamType{a class derived from `Base_complex_optimization_visitor_base`}
///     \cgalParamDefault{`Base_complex_optimization_visitor_base`}
///   \cgalParamNEnd
/// \cgalNamedParamsEnd
template <class Point, class NamedParameters = parameters::Default>
Base_complex_optimization_report optimize_base_complex(CGAL::Surface_mesh<Point>& pm,
                                                       const NamedParameters& np = parameters::default_values())
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Edge_index Edge_index;
  typedef typename Mesh::Vertex_index Vertex_index;
  using CGAL::parameters::choose_parameter;
  using CGAL::parameters::get_parameter;
  const unsigned starts = choose_parameter(get_parameter(np, internal_np::number_of_starts), 1u);
  const std::uint32_t seed = choose_parameter(get_parameter(np, CGAL::internal_np::random_seed), 0u);
  if(starts <= 1)
    return internal::optimize_single_start(pm, np);
  CGAL::Real_timer total;
  total.start();
  const double time_limit = choose_parameter(get_parameter(np, internal_np::time_limit),
                                             std::numeric_limits<double>::infinity());
  Base_complex_optimization_visitor_base default_visitor;
  auto&& user_visitor =
    choose_parameter(CGAL::parameters::get_parameter_reference(np, CGAL::internal_np::visitor), default_visitor);
  internal::check_and_collect_garbage(pm);
  const std::size_t threads =
    (std::max)(1u, unsigned(choose_parameter(get_parameter(np, internal_np::number_of_threads), 1u)));
  // The starts run on copies with the user's flags as plain flags (the user's maps and visitor
  // are pm's; they follow the winner's run on pm below, which repeats the winning start).
  auto user_features = choose_parameter(get_parameter(np, internal_np::edge_is_feature),
                                        CGAL::Constant_property_map<Edge_index, bool>(false));
  auto user_constrained = choose_parameter(get_parameter(np, CGAL::internal_np::vertex_is_constrained),
                                           CGAL::Constant_property_map<Vertex_index, bool>(false));
  std::vector<char> feature(pm.number_of_edges()), constrained(pm.number_of_vertices());
  for(Edge_index e : pm.edges()) feature[std::size_t(e)] = get(user_features, e) ? 1 : 0;
  for(Vertex_index v : pm.vertices()) constrained[std::size_t(v)] = get(user_constrained, v) ? 1 : 0;
  auto start_seed = [seed](unsigned k) { return k == 0 ? seed : seed + std::uint32_t(k) * 0x9e3779b9u; };
  std::vector<Base_complex_optimization_report> reports(starts);
  // The starts' stop: set by this thread, which polls the user's visitor and the clock while
  // the starts run (the visitor is only ever called on the calling thread).
  std::atomic<int> stop(0);
  std::vector<internal::Start_stop_visitor> start_visitors(starts);
  for(auto& v : start_visitors) v.stop = &stop;
  auto run_starts = [&]() {
  internal::run_parallel_tasks(starts, threads, [&](std::size_t k, std::size_t) {
    Mesh copy = pm;
    std::vector<char> start_feature = feature, start_constrained = constrained; // (written back by the run)
    constexpr bool user_points =
      !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::vertex_point_t>::value;
    auto start_np = parameters::edge_is_feature_map(internal::Flag_map<Edge_index>{&start_feature},
                      parameters::number_of_starts(1u, parameters::number_of_threads(1u,
                        parameters::time_limit(std::numeric_limits<double>::infinity(), // (the poll's)
                        np.vertex_is_constrained_map(internal::Flag_map<Vertex_index>{&start_constrained})
                          .random_seed(start_seed(unsigned(k))).visitor(std::ref(start_visitors[k]))))));
    if constexpr(user_points) {
      auto user_vpm = get_parameter(np, CGAL::internal_np::vertex_point);
      for(Vertex_index v : copy.vertices()) copy.point(v) = get(user_vpm, v);
      reports[k] = internal::optimize_single_start(copy, start_np.vertex_point_map(get(CGAL::vertex_point, copy)));
    } else {
      reports[k] = internal::optimize_single_start(copy, start_np);
    }
  });
  };
  constexpr bool stoppable =
    !CGAL::parameters::is_default_parameter<NamedParameters, CGAL::internal_np::visitor_t>::value ||
    !CGAL::parameters::is_default_parameter<NamedParameters, internal_np::time_limit_t>::value;
  if constexpr(stoppable) {
    auto poll = [&]() {
      if(stop.load() != 0) return;
      if(total.time() >= time_limit) stop = 1;
      else if(user_visitor.stop_requested()) stop = 2;
    };
    poll(); // once before the starts: a limit of 0 or a stop asked already holds from their first boundary
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::exception_ptr error;
    std::thread worker;
    try {
      worker = std::thread([&]() {
        try { run_starts(); } catch(...) { error = std::current_exception(); }
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
        finished.notify_all();
      });
    } catch(const std::system_error&) { // no thread: the starts run here, asked only before
      run_starts();
      done = true;
    }
    std::exception_ptr poll_error;
    std::unique_lock<std::mutex> lock(mutex);
    while(!done) {
      if(stop.load() == 0) {
        lock.unlock();
        try {
          poll();
        } catch(...) { // the visitor aborts: the starts stop, then its exception propagates
          poll_error = std::current_exception();
          stop = 2;
        }
        lock.lock();
      }
      finished.wait_for(lock, std::chrono::milliseconds(10), [&]() { return done; });
    }
    lock.unlock();
    if(worker.joinable()) worker.join();
    if(poll_error) std::rethrow_exception(poll_error);
    if(error) std::rethrow_exception(error);
  } else {
    run_starts();
  }
  std::size_t best = 0;
  for(std::size_t k = 1; k < starts; ++k) {
    const auto& a = reports[k].output;
    const auto& b = reports[best].output;
    if(a.base_complex.number_of_patches != b.base_complex.number_of_patches) {
      if(a.base_complex.number_of_patches < b.base_complex.number_of_patches) best = k;
    } else if(a.faces != b.faces) {
      if(a.faces > b.faces) best = k;
    } else if(reports[k].output_fidelity.hausdorff_relative < reports[best].output_fidelity.hausdorff_relative) {
      best = k;
    }
  }
  // The winner again on pm, with the user's maps and visitor, and without the time limit
  // (it repeats work done). Once a stop was asked, the winner is repeated up to its last
  // operator (the run is deterministic up to there) and not stopped again; the report then
  // says what the winner's did.
  const bool asked = stop.load() != 0;
  internal::Start_replay_visitor<std::remove_reference_t<decltype(user_visitor)> > replay;
  replay.inner = &user_visitor;
  replay.stop_forwarded = !asked;
  const std::size_t max_ops = choose_parameter(get_parameter(np, internal_np::maximum_number_of_operations),
                                               (std::numeric_limits<std::size_t>::max)());
  Base_complex_optimization_report r = internal::optimize_single_start(pm,
    parameters::maximum_number_of_operations(asked ? (std::min)(max_ops, start_visitors[best].applied) : max_ops,
      parameters::time_limit(std::numeric_limits<double>::infinity(),
        np.random_seed(start_seed(unsigned(best))).visitor(std::ref(replay)))));
  if(asked) {
    const Base_complex_optimization_report& w = reports[best];
    r.stopped_by = w.stopped_by == "visitor" && stop.load() == 1 ? "time_limit" : w.stopped_by;
    r.reached_maximum_number_of_operations = w.reached_maximum_number_of_operations;
    r.rounds = w.rounds;
    r.candidates_evaluated = w.candidates_evaluated;
    r.helices_without_operator = w.helices_without_operator;
    r.rejections = w.rejections;
    r.rejected_lookahead_paths = w.rejected_lookahead_paths;
  }
  r.starts = starts;
  r.seed = start_seed(unsigned(best));
  return r;
}

} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
