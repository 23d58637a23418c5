// Dual parametric lines and q-helix detection (issue 3).
#include <CGAL/Quad_mesh_structure/dual_parametric_lines.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <set>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Epick::Point_3 Point;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
typedef QMS::Q_helix<Mesh> Helix;
typedef std::tuple<int, std::size_t, std::size_t> Signature; // (pitch, turn length, length)

namespace {

std::multiset<Signature> signatures(const std::vector<Helix>& hs)
{
  std::multiset<Signature> s;
  for(const auto& h : hs) s.emplace(h.pitch, h.turn_length, h.length);
  return s;
}

std::string describe(const QMS::Q_helix_detection_result<Mesh>& r)
{
  std::ostringstream os;
  os << r.helices.size() << " minimal q-helices {";
  for(const auto& p : r.pitch_histogram()) os << " pitch " << p.first << ": " << p.second;
  os << " }, " << r.number_of_helices_with_winding_at_least(2.) << " with winding >= 2, "
     << r.pitch_zero_loops.size() << " pitch-0 loops, " << r.number_of_candidates
     << " candidates (" << r.rejected_pitch_above_turn << " |h|>tau, "
     << r.rejected_containing_smaller_pitch << " contain smaller pitch), "
     << r.number_of_dual_lines << " dual lines (" << r.number_of_closed_dual_lines << " closed)";
  return os.str();
}

// Every helix: consecutive dual halfedges of one straight line, and |pitch| left (or right)
// side steps through regular vertices from e_i land on e_{i+tau} for the anchored edges.
halfedge_descriptor side_step(halfedge_descriptor e, bool left, const Mesh& m, bool& ok)
{
  const auto v = left ? target(e, m) : source(e, m);
  if(is_border(v, m) || degree(v, m) != 4) { ok = false; return e; }
  return left ? next(opposite(next(e, m), m), m) : prev(opposite(prev(e, m), m), m);
}

void check_helix_property(const Helix& h, const Mesh& m)
{
  ASSERT_EQ(h.dual_halfedges.size(), h.length);
  for(std::size_t i = 0; i + 1 < h.dual_halfedges.size(); ++i)
    ASSERT_EQ(QMS::next_dual_halfedge(h.dual_halfedges[i], QMS::Turn::straight, m),
              h.dual_halfedges[i + 1]);
  if(h.pitch == 0) return;
  ASSERT_GE(h.number_of_anchors, 1u);
  for(std::size_t i = 0; i < h.number_of_anchors; ++i) {
    halfedge_descriptor x = h.dual_halfedges[i];
    bool ok = true;
    for(int k = 0; k < std::abs(h.pitch); ++k) x = side_step(x, h.pitch > 0, m, ok);
    ASSERT_TRUE(ok);
    ASSERT_EQ(x, h.dual_halfedges[(i + h.turn_length) % h.dual_halfedges.size()]);
  }
}

// Rebuild the mesh from a polygon soup with vertices and faces permuted.
Mesh shuffled_copy(const Mesh& m, unsigned seed)
{
  std::vector<Point> pts;
  std::vector<std::size_t> perm(num_vertices(m));
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  pts.resize(perm.size());
  for(auto v : vertices(m)) pts[perm[std::size_t(v)]] = m.point(v);
  std::vector<std::vector<std::size_t> > polys;
  for(auto f : faces(m)) {
    std::vector<std::size_t> p;
    for(auto v : vertices_around_face(halfedge(f, m), m)) p.push_back(perm[std::size_t(v)]);
    std::rotate(p.begin(), p.begin() + (rng() % p.size()), p.end());
    polys.push_back(p);
  }
  std::shuffle(polys.begin(), polys.end(), rng);
  Mesh out;
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, polys, out);
  return out;
}

} // namespace

// ---------------------------------------------------------------- dual lines

TEST(DualParametricLines, RegularTorusHasClosedSimpleRings)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  QMS::Dual_parametric_lines<Mesh> L(m);
  ASSERT_EQ(L.number_of_undirected_lines(), 20u); // 8 rings of 12 quads, 12 rings of 8
  std::multiset<std::size_t> lengths;
  for(std::size_t i = 0; i < L.number_of_lines(); ++i) {
    const auto& l = L.line(i);
    EXPECT_TRUE(l.closed);
    EXPECT_TRUE(l.is_simple_loop());
    EXPECT_EQ(L.line(l.reverse).reverse, i);
    EXPECT_EQ(L.line(l.reverse).undirected_id, l.undirected_id);
    EXPECT_NE(l.reverse, i);
    if(l.reverse > i) lengths.insert(l.length());
    for(std::size_t p = 0; p < l.length(); ++p) {
      EXPECT_EQ(L.line_index(l.halfedges[p]), i);
      EXPECT_EQ(L.position(l.halfedges[p]), p);
      EXPECT_EQ(L.steps_to_next_self_intersection(l.halfedges[p]), L.npos);
      EXPECT_EQ(QMS::next_dual_halfedge(l.halfedges[p], QMS::Turn::straight, m),
                l.halfedges[(p + 1) % l.length()]);
    }
  }
  EXPECT_EQ(lengths.count(12), 8u);
  EXPECT_EQ(lengths.count(8), 12u);
}

TEST(DualParametricLines, GridLinesRunBoundaryToBoundary)
{
  Mesh m;
  QMS::make_quad_grid(5, 3, m);
  QMS::Dual_parametric_lines<Mesh> L(m);
  ASSERT_EQ(L.number_of_undirected_lines(), 8u);
  std::multiset<std::size_t> lengths;
  for(std::size_t i = 0; i < L.number_of_lines(); ++i) {
    const auto& l = L.line(i);
    EXPECT_FALSE(l.closed);
    if(l.reverse > i) lengths.insert(l.length());
    // exits onto the boundary, entered from the boundary
    EXPECT_TRUE(is_border(opposite(l.halfedges.back(), m), m));
    EXPECT_TRUE(is_border(opposite(next(next(l.halfedges.front(), m), m), m), m));
    EXPECT_EQ(QMS::next_dual_halfedge(l.halfedges.back(), QMS::Turn::straight, m),
              boost::graph_traits<Mesh>::null_halfedge());
  }
  EXPECT_EQ(lengths.count(5), 3u);
  EXPECT_EQ(lengths.count(3), 5u);
  // every halfedge with a face is on exactly one directed line
  std::size_t on_lines = 0;
  for(std::size_t i = 0; i < L.number_of_lines(); ++i) on_lines += L.line(i).length();
  EXPECT_EQ(on_lines, 4 * num_faces(m));
}

TEST(DualParametricLines, ShiftedCubeBandHasOneSelfIntersectingChord)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  QMS::Dual_parametric_lines<Mesh> L(m);
  ASSERT_EQ(L.number_of_undirected_lines(), 9u);
  std::size_t rings = 0, chords = 0;
  for(std::size_t i = 0; i < L.number_of_lines(); ++i) {
    const auto& l = L.line(i);
    if(l.reverse < i) continue;
    EXPECT_TRUE(l.closed);
    if(l.length() == 32) { ++rings; EXPECT_TRUE(l.is_simple_loop()); }
    if(l.length() == 512) {
      ++chords;
      // each cap face is crossed twice: 2 x 64 faces, seen once per crossing
      EXPECT_EQ(l.number_of_self_intersections, 256u);
      const auto h = l.halfedges.front();
      const std::size_t k = L.steps_to_next_self_intersection(h);
      ASSERT_NE(k, L.npos);
      EXPECT_TRUE(L.leaves_self_intersection(l.halfedges[(L.position(h) + k) % 512]));
      for(std::size_t j = 0; j < k; ++j)
        EXPECT_FALSE(L.leaves_self_intersection(l.halfedges[(L.position(h) + j) % 512]));
    }
  }
  EXPECT_EQ(rings, 8u);
  EXPECT_EQ(chords, 1u);
}

// ---------------------------------------------------------------- generated helices

TEST(QHelices, RegularTorusHasOnlyPitchZeroLoops)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  const auto r = QMS::detect_q_helices(m);
  EXPECT_TRUE(r.helices.empty()) << describe(r);
  EXPECT_EQ(r.number_of_candidates, 0u);
  ASSERT_EQ(r.pitch_zero_loops.size(), 20u); // all rings, both directions of the grid
  for(const auto& z : r.pitch_zero_loops) {
    EXPECT_EQ(z.pitch, 0);
    EXPECT_EQ(z.turn_length, z.length);
    check_helix_property(z, m);
  }
}

TEST(QHelices, ShiftedToriHaveHelicesOfThatPitch)
{
  // nu = 12 quads around the axis (the turn), nv rows; shift s with s | nv gives s
  // interleaved helices of pitch s, turn 12, length 12 nv / s. The 12 rings around the
  // tube stay pitch-0 loops.
  const std::size_t nu = 12;
  for(std::size_t nv : {8u, 9u})
    for(long s : {1L, 2L, 3L, -1L, -2L}) {
      if(nv % std::size_t(std::abs(s)) != 0) continue;
      Mesh m;
      QMS::make_quad_torus(nu, nv, m, s);
      const auto r = QMS::detect_q_helices(m);
      SCOPED_TRACE("torus " + std::to_string(nu) + "x" + std::to_string(nv) + " shift " +
                   std::to_string(s) + ": " + describe(r));
      ASSERT_EQ(r.helices.size(), std::size_t(std::abs(s)));
      for(const auto& h : r.helices) {
        EXPECT_EQ(h.pitch, int(s));
        EXPECT_EQ(h.turn_length, nu);
        EXPECT_EQ(h.length, nu * nv / std::size_t(std::abs(s)));
        EXPECT_DOUBLE_EQ(h.winding_number, double(nv) / double(std::abs(s)));
        check_helix_property(h, m);
      }
      EXPECT_EQ(r.pitch_zero_loops.size(), nu);
      // the orthogonal helices (pitch 12, turn |s|) are found and rejected as |h| > tau
      EXPECT_EQ(r.rejected_pitch_above_turn, nu);
    }
}

TEST(QHelices, ShiftNotDividingRowsGivesTheSmallerPitchSubHelix)
{
  // 12x8 torus glued with shift 3: one line of 96 edges; one side step already lands on
  // it 36 steps ahead (3 * 36 = 108 = 12 + 96 ... rows 3k = 1 mod 8 at k = 3), so the
  // minimal helix has pitch 1 and turn 36, not pitch 3 and turn 12.
  Mesh m;
  QMS::make_quad_torus(12, 8, m, 3);
  const auto r = QMS::detect_q_helices(m);
  ASSERT_EQ(r.helices.size(), 1u) << describe(r);
  EXPECT_EQ(r.helices[0].pitch, 1);
  EXPECT_EQ(r.helices[0].turn_length, 36u);
  EXPECT_EQ(r.helices[0].length, 96u);
  check_helix_property(r.helices[0], m);
  // shift 7 = shift -1 modulo 8 rows: the shorter turn reads as a left-handed pitch-1 helix
  QMS::make_quad_torus(12, 8, m, 7);
  const auto r7 = QMS::detect_q_helices(m);
  ASSERT_EQ(r7.helices.size(), 1u) << describe(r7);
  EXPECT_EQ(r7.helices[0].pitch, -1);
  EXPECT_EQ(r7.helices[0].turn_length, 12u);
}

TEST(QHelices, ReversedOrientationFlipsHandedness)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m, 2);
  CGAL::Polygon_mesh_processing::reverse_face_orientations(m);
  const auto r = QMS::detect_q_helices(m);
  ASSERT_EQ(r.helices.size(), 2u) << describe(r);
  for(const auto& h : r.helices) {
    EXPECT_EQ(h.pitch, -2);
    EXPECT_EQ(h.turn_length, 12u);
    check_helix_property(h, m);
  }
}

TEST(QHelices, ShiftedCylindersHaveOpenHelices)
{
  // 12 around, 10 rows, shift s: |s| open helices of pitch s, turn 12, each covering its
  // whole line but the last dual halfedge (the exit onto the boundary: the top row cannot
  // side-step further up, so the last anchor lands one edge before the exit).
  for(long s : {1L, 2L, -2L}) {
    Mesh m;
    QMS::make_quad_cylinder(12, 10, m, s);
    QMS::Dual_parametric_lines<Mesh> L(m);
    const auto r = QMS::detect_q_helices(L);
    SCOPED_TRACE("cylinder shift " + std::to_string(s) + ": " + describe(r));
    ASSERT_EQ(r.helices.size(), std::size_t(std::abs(s)));
    for(const auto& h : r.helices) {
      EXPECT_EQ(h.pitch, int(s));
      EXPECT_EQ(h.turn_length, 12u);
      EXPECT_FALSE(L.line(h.line).closed);
      EXPECT_EQ(h.length + 1, L.line(h.line).length());
      EXPECT_EQ(h.dual_halfedges.front(), L.line(h.line).halfedges.front());
      EXPECT_EQ(h.number_of_anchors, h.length - 12);
      check_helix_property(h, m);
    }
    EXPECT_TRUE(r.pitch_zero_loops.empty()); // no closed ring survives the shifted seam
  }
  Mesh m;
  QMS::make_quad_cylinder(12, 10, m, 0);
  const auto r0 = QMS::detect_q_helices(m);
  EXPECT_TRUE(r0.helices.empty()) << describe(r0);
  EXPECT_EQ(r0.pitch_zero_loops.size(), 10u);
}

TEST(QHelices, SubdividedCubeHasNoHelix)
{
  for(std::size_t n : {1u, 4u, 8u}) {
    Mesh m;
    QMS::make_quad_cube(n, m);
    const auto r = QMS::detect_q_helices(m);
    EXPECT_TRUE(r.helices.empty()) << "cube " << n << ": " << describe(r);
    EXPECT_EQ(r.pitch_zero_loops.size(), 3 * n); // the 3n belts
  }
}

TEST(QHelices, ShiftedCubeBandIsAPitchTwoHelixBundle)
{
  // gp-operators.md: 8 closed band rings and one 512-edge chord that is a pitch-2 helix
  // with turn length 32 (its interleaved winding runs the other way). The cube corners
  // cut the helix into runs; the long ones have pitch 2 and turn 32.
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  const auto r = QMS::detect_q_helices(m);
  std::cout << "[q-helices] cube 8 band shift 1: " << describe(r) << std::endl;
  EXPECT_EQ(r.pitch_zero_loops.size(), 8u);
  std::size_t pitch2 = 0;
  for(const auto& h : r.helices) {
    check_helix_property(h, m);
    if(std::abs(h.pitch) == 2 && h.turn_length == 32) {
      ++pitch2;
      EXPECT_GE(h.winding_number, 4.);
    }
  }
  EXPECT_EQ(pitch2, 4u);
  // Read literally, the paper's heuristic (stop at the first crossing, of any orientation)
  // stops at the opposite winding one side step away and misses this helix.
  QMS::Dual_parametric_lines<Mesh> L(m);
  const auto lit = QMS::internal::detect_q_helices_impl(L, CGAL::parameters::default_values(), true);
  for(const auto& h : lit.helices) EXPECT_FALSE(std::abs(h.pitch) == 2 && h.turn_length == 32);
}

TEST(QHelices, PolylinesGoThroughFaceCentroids)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m, 2);
  const auto r = QMS::detect_q_helices(m);
  ASSERT_EQ(r.helices.size(), 2u);
  std::stringstream ss;
  QMS::write_q_helices_polylines(ss, m, r.helices);
  std::string line;
  std::size_t k = 0;
  while(std::getline(ss, line)) {
    std::istringstream ls(line);
    std::size_t n = 0;
    ls >> n;
    EXPECT_EQ(n, r.helices[k].length + 1); // closed: back into the first face
    std::vector<double> c;
    double x;
    while(ls >> x) c.push_back(x);
    ASSERT_EQ(c.size(), 3 * n);
    // first point = centroid of the face the first dual halfedge leaves
    double cx = 0, cy = 0, cz = 0;
    for(auto v : vertices_around_face(r.helices[k].dual_halfedges[0], m)) {
      cx += m.point(v).x() / 4; cy += m.point(v).y() / 4; cz += m.point(v).z() / 4;
    }
    EXPECT_NEAR(c[0], cx, 1e-12); EXPECT_NEAR(c[1], cy, 1e-12); EXPECT_NEAR(c[2], cz, 1e-12);
    EXPECT_NEAR(c[3 * n - 3], cx, 1e-12);
    ++k;
  }
  EXPECT_EQ(k, 2u);
}

TEST(QHelices, StableUnderRenumberingOnGeneratedMeshes)
{
  Mesh m;
  QMS::make_quad_cube(8, m, 2);
  const auto r = QMS::detect_q_helices(m);
  for(unsigned seed : {1u, 2u, 3u}) {
    const Mesh s = shuffled_copy(m, seed);
    const auto rs = QMS::detect_q_helices(s);
    EXPECT_EQ(signatures(rs.helices), signatures(r.helices));
    EXPECT_EQ(signatures(rs.pitch_zero_loops), signatures(r.pitch_zero_loops));
  }
}

// ---------------------------------------------------------------- shared meshes

TEST(QHelices, SharedMeshes)
{
  const char* names[] = {"aquadom_827q_bnd.obj", "botijo_miq_qex_1056q.obj", "bunny_qex_2071q.obj",
                         "dragon_qex_23157q.obj", "duck_miq8_qex_267q.obj", "fandisk_qex_897q.obj",
                         "gargoyle_quadriflow_4115q.obj", "joint_quadwild_5477q.obj",
                         "drillhole_1948q.off", "fertility_3357q.off", "halftunnel_784q_bnd.off",
                         "torus_regular_288q.off"};
  for(const char* name : names) {
    const std::string path = std::string(QMS_SHARED_MESHES_DIR) + "/" + name;
    Mesh m;
    const QMS::Mesh_check c = QMS::read_quad_mesh(path, m);
    ASSERT_TRUE(bool(c)) << "shared mesh missing or unreadable: " << path << ": " << c.message;
    const auto r = QMS::detect_q_helices(m);
    std::cout << "[q-helices] " << name << ": " << describe(r) << std::endl;
    for(const auto& h : r.helices) check_helix_property(h, m);
    for(const auto& h : r.pitch_zero_loops) check_helix_property(h, m);
    for(const auto& h : r.helices) {
      EXPECT_NE(h.pitch, 0);
      EXPECT_LE(std::size_t(std::abs(h.pitch)), h.turn_length);
      EXPECT_EQ(h.length, std::min(h.number_of_anchors + h.turn_length,
                                   h.dual_halfedges.size()));
    }
    // Renumbering: shuffle vertex and face order (and each face's first corner).
    for(unsigned seed : {7u, 11u}) {
      const Mesh s = shuffled_copy(m, seed);
      const auto rs = QMS::detect_q_helices(s);
      EXPECT_EQ(signatures(rs.helices), signatures(r.helices)) << name << " seed " << seed;
      EXPECT_EQ(signatures(rs.pitch_zero_loops), signatures(r.pitch_zero_loops)) << name;
    }
  }
}
