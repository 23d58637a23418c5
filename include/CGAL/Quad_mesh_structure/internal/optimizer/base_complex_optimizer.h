// One round of the greedy of Section 3 on the candidate pool: detect the minimal q-helices,
// search the corrections of the new and changed ones on the lanes, and choose the best
// candidate the acceptance filter takes; then apply it (and, on large meshes, more operators
// away from it).
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_BASE_COMPLEX_OPTIMIZER_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_BASE_COMPLEX_OPTIMIZER_H

#include <CGAL/Quad_mesh_structure/Base_complex_optimization_visitor_base.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/candidate_evaluation.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/candidate_pool.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/disjoint_operators.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/helix_corrections.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/helix_tracking.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_settings.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_state.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/search_lanes.h>
#include <CGAL/Quad_mesh_structure/internal/parallel_tasks.h>
#include <CGAL/Quad_mesh_structure/internal/patch_count.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>

#include <CGAL/Real_timer.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

template <class Point, class Visitor, class Score, class Report>
class Base_complex_optimizer
{
public:
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef typename Mesh::Vertex_index Vertex_index;
  typedef typename Mesh::Halfedge_index Halfedge_index;
  typedef Evaluated<Mesh> Candidate;
  typedef Q_helix<Mesh> Helix;
  typedef Dual_parametric_lines<Mesh> Lines;
  // Given the next improving candidates in the order they would be tried one by one, the
  // position of the first the acceptance filter takes (or npos).
  typedef std::function<std::size_t(const std::vector<const Candidate*>&)> Accept;

  static constexpr std::size_t npos = (std::numeric_limits<std::size_t>::max)();

  Base_complex_optimizer(const Optimizer_settings& s, const Score& score, Visitor& v, Report& r)
    : settings_(s), evaluation_(score, s.allow_merges, s.check_patch_counts), visitor_(v), report_(r) {}

  const Candidate_evaluation<Point, Score>& evaluation() const { return evaluation_; }
  Patch_counter<Point>& patch_counter() { return patch_counter_; }
  const Candidate& candidate(std::size_t i) { return pool_[i].e; }
  // Candidates dropped because of the quad floor, so far.
  std::size_t face_floor_rejections() const { return face_floor_rejections_; }

  // One round on `m` (`patches` patches, `operations` applied so far): returns the pool index
  // of the operator to apply, or npos when no candidate improves. `accept` has the last word
  // on improving candidates: those it refuses leave the pool and the next best are taken. The
  // batches hold up to `settings_.threads` candidates, checked at once: the same choice as
  // one at a time.
  std::size_t round(Mesh& m, std::size_t patches, std::size_t operations, std::uint32_t seed,
                    Q_helix_detection_result<Mesh>& detection, const Accept& accept)
  {
    CGAL::Real_timer timer;
    timer.start();
    const Lines lines(m);
    detection = detect_q_helices(lines);
    timer.stop();
    report_.seconds_detection += timer.time();
    auto& helices = detection.helices;
    sort_helices(helices);
    const std::vector<char> protected_loops = loop_protection(m, detection, loop_list_);
    {
      std::map<std::size_t, std::size_t> heir;
      tracker_.match(m, lines, helices, heir);
      pool_.follow_helices(tracker_, heir);
    }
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
    visitor_.on_helices_detected(detection);

    Search_lanes<Point> lanes(m, settings_, loop_list_, patch_counter_, incremental_counter_);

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
      run_parallel_tasks(todo.size(), settings_.threads, [&](std::size_t k, std::size_t) {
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
      std::vector<std::vector<Trial_count<Mesh> > > counted(end - begin);
      std::vector<std::vector<std::size_t> > protections(end - begin);
      std::vector<std::size_t> without(end - begin, 0);
      run_parallel_tasks(end - begin, n_lanes, [&](std::size_t k, std::size_t lane) {
        const Search_task& t = queued[begin + k];
        GP_operator_finder<Mesh>& finder = lanes.finder(lane);
        // Counts each operator found while the trial that validated it is pending.
        struct Observer_guard
        {
          GP_operator_finder<Mesh>& f;
          ~Observer_guard() { f.set_found_observer(nullptr); }
        } guard{finder};
        finder.set_found_observer([&, lane, k](const std::vector<GP_operator_step<Mesh> >& steps, std::size_t removed) {
          counted[k].push_back(Trial_count<Mesh>{
            steps, evaluation_.count_trial(lanes.mesh(lane), finder, lanes.counter(lane), layout, lanes.incremental(lane)),
            removed});
        });
        found[k] = helix_corrections(finder, lanes.mesh(lane), lines, helices, helices[tracker_.record(t.record).current],
                                     protected_loops, t.seed, t.columns, t.costs, without[k], &protections[k]);
      });
      search_timer.stop();
      report_.seconds_search += search_timer.time();
      for(std::size_t k = 0; k < end - begin; ++k) {
        const std::size_t i = begin + k;
        const std::size_t r = queued[i].record;
        const std::size_t hi = tracker_.record(r).current;
        const Helix& helix = helices[hi];
        if(has_protection[hi] == no_list) {
          has_protection[hi] = unsorted_list;
          protection[hi] = std::move(protections[k]);
        }
        visitor_.on_helix_selected(helix);
        report_.helices_without_operator += without[k];
        for(auto& c : found[k]) {
          Pooled<Mesh> p;
          p.e.op = std::move(c.gp_operator);
          p.e.info.helix_pitch = helix.pitch;
          p.e.info.helix_winding_number = helix.winding_number;
          p.e.info.closed_column = c.closed_column;
          p.helix = r;
          for(Trial_count<Mesh>& tc : counted[k])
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
    // Each chunk ends at a barrier (16 per lane cost fertility 3 % more time).
    auto run_searches = [&]() {
      for(std::size_t begin = 0; begin < queued.size(); ) {
        const std::size_t n_lanes = lanes.prepare(queued.size() - begin);
        const std::size_t end = (std::min)(queued.size(), begin + 64 * n_lanes);
        run_search_chunk(begin, end, n_lanes);
        begin = end;
      }
      queued.clear();
    };
    const std::vector<double> all_costs = closing_costs(settings_);
    // Queues record r's helix with its columns (fewer for a changed helix, all when searched again).
    auto search = [&](std::size_t r, bool stuck) {
      Helix_record& rec = tracker_.record(r);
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
      Helix_record& rec = tracker_.record(r);
      rec.second_closed = true;
      if(all_costs.size() > 1)
        queued.push_back({r, rec.columns, rec.column_seed, std::vector<double>(1, all_costs[1])});
    };
    // The helices not searched yet, most wound first. Bounded work per round on large
    // meshes: the helices beyond the bound (the least wound) wait for a later round.
    std::vector<std::size_t> pending;
    for(std::size_t r : tracker_.alive_records())
      if(!tracker_.record(r).searched) pending.push_back(r);
    std::sort(pending.begin(), pending.end(),
              [&](std::size_t a, std::size_t b) { return tracker_.record(a).current < tracker_.record(b).current; });
    const std::size_t bound = settings_.helices_per_round_of(m.number_of_faces());
    for(std::size_t k = 0; k < pending.size() && k < bound; ++k)
      search(pending[k], false);
    run_searches();

    // Lazy selection (below). Protections are those of the current helices: the loops' (one
    // mask) and, per helix, a list of the sides of the wound helices outside its bundle. (A
    // mask per helix is 2652 x 370 KB, about 1 GB, on the 92,628-quad dragon.)
    std::vector<std::size_t> below_face_floor; // by lane: entries dropped for the quad floor
    // Re-evaluates `p` on the current mesh (in `lane`; its protection sorted already unless
    // this round's search found it).
    auto refresh_on = [&](Pooled<Mesh>& p, std::size_t lane, std::size_t& evaluations) {
      const std::size_t hi = tracker_.record(p.helix).current;
      p.evaluated_at = operations;
      p.alive = p.counted_at == operations || !shifts_protected(p.e.op, protected_loops, protection[hi]);
      if(p.alive && lanes.mesh(lane).number_of_faces() < settings_.minimum_faces + p.e.op.predicted_removed_faces) {
        p.alive = false;
        ++below_face_floor[lane];
      }
      if(p.alive && p.counted_at == operations) { // counted by its search, on this state
        ++evaluations;
        p.counted_at = npos;
        evaluation_.set_figures(p.e, patches, lanes.mesh(lane).number_of_faces(), p.counted_patches,
                                p.counted_removed_faces);
      } else if(p.alive) {
        ++evaluations;
        p.alive = evaluation_.evaluate_on(lanes.mesh(lane), patches, p.e, false, lanes.finder(lane),
                                          lanes.counter(lane), layout, lanes.incremental(lane));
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
        if(pool_[i].counted_at != operations) his.push_back(tracker_.record(pool_[i].helix).current);
      protect_all(his);
      const std::size_t n_lanes = lanes.prepare(todo.size());
      std::vector<std::size_t> evaluations(n_lanes, 0);
      below_face_floor.assign(n_lanes, 0);
      run_parallel_tasks(todo.size(), n_lanes, [&](std::size_t k, std::size_t lane) {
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
      std::vector<const Candidate*> candidates;
      bool last = false;
      auto try_batch = [&]() {
        if(batch.empty()) return false;
        candidates.clear();
        for(std::size_t b : batch) candidates.push_back(&pool_[b].e);
        const std::size_t k = accept(candidates);
        for(std::size_t j = 0; j < batch.size() && j < k; ++j) pool_[batch[j]].alive = false; // refused
        if(k != npos) { chosen = batch[k]; return true; }
        batch.clear();
        return false;
      };
      while(!heap.empty() && !last) {
        const std::size_t i = npos - heap.top().second;
        Pooled<Mesh>& p = pool_[i];
        if(!p.alive) { heap.pop(); continue; }
        if(p.evaluated_at != operations) {
          if(try_batch()) return;
          heap.pop();
          refresh_all(std::vector<std::size_t>(1, i));
          if(p.alive) heap.push(key(i));
          continue;
        }
        heap.pop();
        if(!evaluation_.is_improving(p.e)) { last = true; break; }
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
      for(std::size_t r : tracker_.alive_records()) {
        Helix_record& rec = tracker_.record(r);
        if(rec.searched && !rec.second_closed) close_second(r);
        if(!rec.searched || (deepen && rec.changed && !rec.deepened)) {
          if(rec.searched) rec.deepened = true;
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
        if(pool_[i].alive && evaluation_.is_improving(pool_[i].e)) improving.push_back(i);
      std::stable_sort(improving.begin(), improving.end(),
                       [&](std::size_t a, std::size_t b) { return pool_[a].e.score > pool_[b].e.score; });
      const std::size_t per_batch = (std::max)(std::size_t(1), settings_.threads);
      for(std::size_t b = 0; b < improving.size() && chosen == npos; b += per_batch) {
        std::vector<const Candidate*> candidates;
        for(std::size_t j = b; j < improving.size() && j < b + per_batch; ++j) candidates.push_back(&pool_[improving[j]].e);
        const std::size_t k = accept(candidates);
        for(std::size_t j = 0; j < candidates.size() && j < k; ++j) pool_[improving[b + j]].alive = false;
        if(k != npos) chosen = improving[b + k];
      }
    }
    for(std::size_t i : evaluated)
      if(i != chosen && pool_[i].alive)
        visitor_.on_operator_rejected(pool_[i].e.op, pool_[i].e.info);
    return chosen;
  }

  // Applies pool entry `i` to `m` (garbage is collected by collect_garbage()). On a large
  // mesh it first flags the surroundings of the operator for apply_disjoint().
  GP_execution_result apply(Mesh& m, std::size_t i)
  {
    blocked_.clear();
    if(m.number_of_faces() >= settings_.several_operators_from_faces) {
      blocked_.assign(m.num_vertices(), 0);
      block_around(m, pool_[i].e.op, blocked_);
    }
    const GP_execution_result r = execute_gp_operator(m, pool_[i].e.op, optimizer_gp_parameters(m, settings_.allow_merges));
    if(r) pool_[i].alive = false;
    return r;
  }

  // On large meshes, after the round's best operator (applied and garbage-collected): the
  // other improving candidates of the pool, best cached score first, that lie away from
  // everything applied this round (so the round's helices still describe their
  // surroundings), trial-executed on the current mesh and applied if they still improve and
  // `accept` takes them. `applied(op, info)` is called after each, on the garbage-collected mesh.
  template <class Applied>
  void apply_disjoint(Mesh& m, std::size_t& patches, std::size_t operations, const Applied& applied,
                      const Accept& accept)
  {
    if(blocked_.empty()) // a small mesh (see apply())
      return;
    std::vector<std::size_t> order;
    for(std::size_t i = 0; i < pool_.size(); ++i)
      if(pool_[i].alive && pool_[i].evaluated_at != npos && evaluation_.is_improving(pool_[i].e))
        order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return pool_[a].e.score > pool_[b].e.score;
    });
    std::unique_ptr<Optimizer_trial_executor<Mesh> > executor;
    std::vector<std::size_t> around; // what block_around() would flag, as a list
    for(std::size_t i : order) {
      if(settings_.stop && settings_.stop()) break;
      if(!pool_[i].alive) continue; // lost an edge to an operator of this round
      Candidate& c = pool_[i].e;
      if(m.number_of_faces() < settings_.minimum_faces + c.op.predicted_removed_faces) continue;
      if(is_blocked(m, c.op, blocked_)) continue;
      CGAL::Real_timer timer;
      timer.start();
      if(!executor)
        executor.reset(new Optimizer_trial_executor<Mesh>(m, get(CGAL::vertex_point, m),
                                                          optimizer_gp_parameters(m, settings_.allow_merges)));
      // Its surroundings on the mesh before it (the trial below, if it improves, is kept).
      around.clear();
      for_around(m, c.op, [&](std::size_t w) { around.push_back(w); });
      const GP_execution_result r = executor->trial(c.op.steps, long(c.op.predicted_removed_faces), true);
      ++report_.candidates_evaluated;
      std::size_t after = 0;
      if(r) {
        try {
          after = evaluation_.count_trial(m, *executor, patch_counter_, nullptr, incremental_counter_);
        } catch(...) {
          executor->rollback();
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
      executor->rollback();
      if(!evaluation_.is_improving(c))
        continue;
      if(accept(std::vector<const Candidate*>(1, &c)) != 0) {
        pool_[i].alive = false;
        continue;
      }
      // Executed again (accept() worked on a copy), as execute_gp_operator() would (same
      // mesh, flags and checks).
      if(!executor->trial(c.op.steps, long(c.op.predicted_removed_faces), true))
        throw std::logic_error("optimize_base_complex: an accepted operator did not execute again");
      for(std::size_t w : around) blocked_[w] = 1;
      executor->commit(m, optimizer_features(m));
      executor.reset(); // its flags describe the mesh before the operator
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
    pool_.drop_removed(m);
    const std::vector<char> removed_h = tracker_.mark_removed(m);
    // Inside the visitor the removal flags are already permuted: drop removed vertices first.
    for(std::size_t v = 0; v < blocked_.size(); ++v)
      if(blocked_[v] && m.is_removed(Vertex_index(typename Mesh::size_type(v)))) blocked_[v] = 0;
    std::vector<char> blocked(blocked_.empty() ? 0 : m.number_of_vertices(), 0);
    auto remap = [&](const auto& vmap, const auto& hmap, const auto&) {
      pool_.renumber(hmap);
      tracker_.renumber(removed_h, hmap);
      for(std::size_t v = 0; v < blocked_.size(); ++v)
        if(blocked_[v])
          blocked[std::size_t(vmap[Vertex_index(typename Mesh::size_type(v))])] = 1;
    };
    m.collect_garbage(remap);
    blocked_.swap(blocked);
  }

  // Forgets the pool (the mesh was changed outside apply()).
  void clear_pool() { pool_.clear(); tracker_.clear(); }

private:
  Optimizer_settings settings_;
  Candidate_evaluation<Point, Score> evaluation_;
  Visitor& visitor_;
  Report& report_;
  Candidate_pool<Mesh> pool_;
  Helix_tracker<Mesh> tracker_;
  std::vector<char> blocked_;             // vertices near this round's applied operators
  std::vector<Halfedge_index> loop_list_; // the halfedges loop_protection() flagged
  std::size_t face_floor_rejections_ = 0;
  Patch_counter<Point> patch_counter_;
  Patch_layout<Point> layout_;            // of the round's mesh
  Incremental_patch_counter<Point> incremental_counter_;
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
