// libFuzzer target for the readers and the analysis (issue 8): the bytes after the first one
// become a file whose extension the first byte chooses (.off, .obj, .ply; bit 2: with
// repair_polygon_soup). read_quad_mesh() must either reject it, leaving the mesh empty with
// a one-line reason, or accept it, and then the mesh must be a valid all-quad mesh on which
// the statistics and the base complex run and agree. Any violation aborts.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

#define QMS_FUZZ_CHECK(cond, what)                                                      \
  do {                                                                                 \
    if(!(cond)) {                                                                      \
      std::fprintf(stderr, "invariant violated: %s (%s) at %s:%d\n", what, #cond, __FILE__, __LINE__); \
      std::abort();                                                                    \
    }                                                                                  \
  } while(0)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  if(size < 1)
    return 0;
  static const char* const ext[] = {".off", ".obj", ".ply", ".off"};
  static const std::string dir = [] {
    const char* t = std::getenv("TMPDIR");
    return std::string(t ? t : "/tmp");
  }();
  const std::string path = dir + "/qms_fuzz_" + std::to_string(::getpid()) + ext[data[0] & 3];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  const bool repair = (data[0] & 4) != 0;
  Mesh m;
  m.add_vertex(K::Point_3(0, 0, 0)); // a failed read must leave the mesh empty
  const QMS::Mesh_check c = QMS::read_quad_mesh(path, m, QMS::parameters::repair_polygon_soup(repair));
  std::remove(path.c_str());
  if(!c) {
    QMS_FUZZ_CHECK(c.defect != QMS::Mesh_defect::none, "a failure names a defect");
    QMS_FUZZ_CHECK(!c.message.empty() && c.message.find('\n') == std::string::npos, "one-line message");
    QMS_FUZZ_CHECK(m.number_of_vertices() == 0 && m.number_of_faces() == 0, "empty mesh on failure");
    QMS_FUZZ_CHECK(std::string(QMS::to_string(c.defect)) != "unknown", "known defect");
    return 0;
  }
  QMS_FUZZ_CHECK(CGAL::is_valid_polygon_mesh(m), "valid halfedge structure");
  QMS_FUZZ_CHECK(QMS::check_quad_mesh(m), "check_quad_mesh accepts what read_quad_mesh accepted");
  QMS_FUZZ_CHECK(m.number_of_faces() > 0, "an accepted mesh has faces");
  for(auto v : m.vertices()) {
    const K::Point_3& p = m.point(v);
    QMS_FUZZ_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()), "finite points");
    QMS_FUZZ_CHECK(!m.is_isolated(v), "no isolated vertex");
  }
  const QMS::Quad_mesh_statistics s = QMS::compute_quad_mesh_statistics(m);
  QMS_FUZZ_CHECK(s.all_quads, "all quads");
  QMS_FUZZ_CHECK(s.faces == m.number_of_faces() && s.vertices == m.number_of_vertices(), "counts");
  QMS_FUZZ_CHECK(s.euler_characteristic == long(s.vertices) - long(s.edges) + long(s.faces), "Euler");
  QMS_FUZZ_CHECK(s.edges * 2 == 4 * s.faces + s.boundary_edges, "every quad has 4 halfedges");
  std::size_t valences = 0;
  for(const auto& kv : s.valences.interior) valences += kv.second;
  for(const auto& kv : s.valences.boundary) valences += kv.second;
  QMS_FUZZ_CHECK(valences == s.vertices, "valence histogram covers every vertex");
  auto sep = m.add_property_map<Mesh::Edge_index, bool>("e:fuzz_sep", false).first;
  auto pid = m.add_property_map<Mesh::Face_index, std::size_t>("f:fuzz_pid", 0).first;
  const QMS::Base_complex_statistics b = QMS::compute_base_complex(m, sep, pid);
  QMS_FUZZ_CHECK(b.number_of_patches >= 1 && b.number_of_patches <= s.faces, "patch count");
  QMS_FUZZ_CHECK(b.number_of_patches == s.base_complex.number_of_patches, "statistics agree");
  QMS_FUZZ_CHECK(b.number_of_singular_vertices == s.singular_vertices, "singular vertices agree");
  for(auto f : m.faces())
    QMS_FUZZ_CHECK(pid[f] < b.number_of_patches, "every face has a patch");
  for(auto e : m.edges())
    if(m.is_border(e))
      QMS_FUZZ_CHECK(sep[e], "boundary edges belong to the base complex");
  return 0;
}
