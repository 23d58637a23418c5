// The look-ahead, when no operator improves: a bounded depth-first search over lossless
// GP-operators (worse or equal states allowed) for a state with fewer patches than the best
// one. Local minima that only chains of shift rings leave (the cubes with a shifted band,
// Figure 1(b) of the paper) need it.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_LOOKAHEAD_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_LOOKAHEAD_H

#include <CGAL/Quad_mesh_structure/internal/optimizer/candidate_evaluation.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/helix_corrections.h>
#include <CGAL/Quad_mesh_structure/internal/optimizer/optimizer_settings.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>

#include <CGAL/Real_timer.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <memory>
#include <set>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// Sum of |pitch| x length over the minimal helices: lower when helices lose pitch or
// shrink; orders the lossless operators tried first.
template <class Detection>
double helix_potential(const Detection& d)
{
  double phi = 0;
  for(const auto& h : d.helices)
    phi += double(std::abs(h.pitch)) * double(h.length);
  return phi;
}

template <class Point, class Score, class Report>
class Lookahead
{
  typedef CGAL::Surface_mesh<Point> Mesh;
  typedef Evaluated<Mesh> Candidate;

public:
  Lookahead(const Optimizer_settings& settings, const Candidate_evaluation<Point, Score>& evaluation, Report& report,
            Patch_counter<Point>& counter)
    : settings_(settings), evaluation_(evaluation), report_(report), counter_(counter) {}

  // A signature of a mesh state for the visited set.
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

  // Depth-first search from `m` (`patches` patches) for a state with fewer than `target`
  // patches, at most `depth` operators deep, through states not `visited`; `nodes` counts
  // the states expanded (at most Optimizer_settings::lookahead_nodes). Returns the state
  // and the operators leading to it.
  bool search(Mesh& m, std::size_t patches, std::size_t target, std::size_t depth,
              std::set<std::vector<long> >& visited, std::size_t& nodes,
              std::vector<Candidate>& path, std::shared_ptr<Mesh>& found)
  {
    if(depth == 0 || nodes >= settings_.lookahead_nodes)
      return false;
    ++nodes;
    std::vector<Candidate> children = expand(m, patches, settings_.seed + std::uint32_t(nodes));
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
      Candidate& c = children[o.second];
      path.push_back(c);
      if(search(*c.child, c.info.patches_after, target, depth - 1, visited, nodes, path, found))
        return true;
      path.pop_back();
    }
    return false;
  }

private:
  // The lossless corrections of the helices of `m` (in order of decreasing winding number),
  // each executed on a copy kept as its child state.
  std::vector<Candidate> expand(Mesh& m, std::size_t patches, std::uint32_t round_seed)
  {
    CGAL::Real_timer timer;
    timer.start();
    const Dual_parametric_lines<Mesh> lines(m);
    Q_helix_detection_result<Mesh> detection = detect_q_helices(lines);
    timer.stop();
    report_.seconds_detection += timer.time();
    auto& helices = detection.helices;
    sort_helices(helices);
    std::vector<typename Mesh::Halfedge_index> loops;
    const std::vector<char> protected_loops = loop_protection(m, detection, loops);

    std::vector<Candidate> out;
    GP_operator_finder<Mesh> finder(m, optimizer_gp_parameters(m, settings_.allow_merges));
    configure(finder, settings_, loops);
    std::size_t tried = 0;
    const std::size_t bound = settings_.helices_per_round_of(m.number_of_faces());
    for(const auto& helix : helices) {
      if(++tried > bound)
        break;
      CGAL::Real_timer search_timer;
      search_timer.start();
      auto found = helix_corrections(finder, m, lines, helices, helix, protected_loops, round_seed,
                                     settings_.columns_per_helix, std::vector<double>(1, settings_.collapse_cost),
                                     report_.helices_without_operator);
      search_timer.stop();
      report_.seconds_search += search_timer.time();
      for(auto& c : found) {
        if(c.gp_operator.predicted_removed_faces != 0)
          continue;
        if(m.number_of_faces() < settings_.minimum_faces + c.gp_operator.predicted_removed_faces)
          continue;
        Candidate e;
        e.op = std::move(c.gp_operator);
        e.info.helix_pitch = helix.pitch;
        e.info.helix_winding_number = helix.winding_number;
        e.info.closed_column = c.closed_column;
        CGAL::Real_timer evaluation_timer;
        evaluation_timer.start();
        const bool ok = evaluation_.evaluate_on(m, patches, e, true, finder, counter_, nullptr, unused_);
        ++report_.candidates_evaluated;
        evaluation_timer.stop();
        report_.seconds_evaluation += evaluation_timer.time();
        if(!ok)
          continue;
        out.push_back(std::move(e));
      }
    }
    return out;
  }

  const Optimizer_settings& settings_;
  const Candidate_evaluation<Point, Score>& evaluation_;
  Report& report_;
  Patch_counter<Point>& counter_;
  Incremental_patch_counter<Point> unused_; // (children are counted from scratch)
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
