// Helix identity across rounds: which helices of this round's detection are those of the last
// one, unchanged, or continue one the last operators changed. The candidate pool keeps the
// corrections of an unchanged helix and hands a changed helix its predecessor's.
#ifndef CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_HELIX_TRACKING_H
#define CGAL_QUAD_MESH_STRUCTURE_INTERNAL_OPTIMIZER_HELIX_TRACKING_H

#include <CGAL/Quad_mesh_structure/dual_parametric_lines.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>

#include <CGAL/assertions.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace CGAL {
namespace Quad_mesh_structure {
namespace internal {

// What the tracker knows of one helix, across rounds.
struct Helix_record
{
  // The helix's dual halfedges as halfedge uids: garbage collections renumber the halfedges,
  // not the uids, so records need no remapping.
  std::vector<std::uint32_t> uids;
  std::uint64_t hash = 0;  // the order-independent hash of `uids`
  bool alive = true;       // a helix of the latest detection
  bool searched = false;   // its corrections are in the pool
  bool changed = false;    // it continues a helix of the previous detection
  bool deepened = false;   // searched again with all columns (see Base_complex_optimizer::round())
  bool second_closed = false; // its columns were closed with the second collapse cost too
  std::size_t columns = 0;    // the columns of its last search ...
  std::uint32_t column_seed = 0; // ... and their seed
  std::size_t current = 0; // its index in this round's helices
};

template <class Mesh>
class Helix_tracker
{
  typedef typename Mesh::Halfedge_index Halfedge_index;
  typedef Q_helix<Mesh> Helix;
  typedef Dual_parametric_lines<Mesh> Lines;

public:
  Helix_record& record(std::size_t r) { return records_[r]; }
  const Helix_record& record(std::size_t r) const { return records_[r]; }
  // The records of the latest detection, ascending.
  const std::vector<std::size_t>& alive_records() const { return alive_records_; }

  // Matches this round's helices with the records of the previous detection. An unchanged
  // helix keeps its record. A changed one (it shares dual halfedges with a previous helix
  // that did not survive, its predecessor: the one it shares most with) gets a new record,
  // and `heir` maps the predecessor to it (the first successor in helix order), so that it
  // takes over the predecessor's pool entries. A new one gets a new record.
  void match(const Mesh& m, const Lines& lines, const std::vector<Helix>& helices,
             std::map<std::size_t, std::size_t>& heir)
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
  }

  // Before a garbage collection of `m`: the uids of removed halfedges die (the records keep
  // them; match() skips them). Returns the halfedges removed, by index.
  std::vector<char> mark_removed(const Mesh& m)
  {
    std::vector<char> removed_h;
    if(uids_valid_) {
      removed_h.assign(uid_of_.size(), 0);
      for(std::size_t i = 0; i < uid_of_.size(); ++i)
        if(m.is_removed(Halfedge_index(typename Mesh::size_type(i)))) { removed_h[i] = 1; uid_dead_[uid_of_[i]] = 1; }
    }
    return removed_h;
  }
  // During the garbage collection (`hmap`: old halfedge index -> new): the uids follow.
  template <class HalfedgeMap>
  void renumber(const std::vector<char>& removed_h, const HalfedgeMap& hmap)
  {
    if(!uids_valid_) return;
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

  // Forgets every record (the mesh was changed outside the pool's operators).
  void clear() { records_.clear(); alive_records_.clear(); uids_valid_ = false; }

private:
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
  // through every garbage collection; a removed halfedge's uid is dead.
  void ensure_uids(const Mesh& m)
  {
    if(uids_valid_) return;
    uid_of_.resize(m.num_halfedges());
    for(std::size_t i = 0; i < uid_of_.size(); ++i) uid_of_[i] = std::uint32_t(i);
    uid_dead_.assign(uid_of_.size(), 0);
    uids_valid_ = true;
  }

  std::vector<Helix_record> records_;
  std::vector<std::size_t> alive_records_;
  std::vector<unsigned> match_stamp_; // same_uids()
  unsigned match_epoch_ = 0;
  std::vector<std::uint32_t> uid_of_; // halfedge index -> uid
  std::vector<char> uid_dead_;        // uid -> removed
  bool uids_valid_ = false;
  std::vector<std::uint32_t> votes_;  // match(), by record
};

} // namespace internal
} // namespace Quad_mesh_structure
} // namespace CGAL

#endif
