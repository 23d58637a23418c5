// libFuzzer target for the GP-operators (issue 8): the bytes are decoded into a sequence of
// GP-operator starts (2 bytes: a halfedge of the current mesh, 1 byte: the atomic
// operation, and bit 7 of that byte: also execute a second, forged operator that skips a
// step) on make_quad_cube(8, m, 1). Each found operator is executed; after every step the
// mesh must be a valid all-quad mesh with the same Euler characteristic and the same
// multiset of singular valences, with as many faces fewer as predicted. A failed execution
// and every search must leave the mesh exactly as it was (strong guarantee). Any
// violation aborts.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/gp_operator.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;

#define QMS_FUZZ_CHECK(cond, what)                                                      \
  do {                                                                                 \
    if(!(cond)) {                                                                      \
      std::fprintf(stderr, "invariant violated: %s (%s) at %s:%d\n", what, #cond, __FILE__, __LINE__); \
      std::abort();                                                                    \
    }                                                                                  \
  } while(0)

namespace {

// Exact state of the mesh: points (bit-exact) and faces by vertex index, after compaction.
std::string dump(const Mesh& m)
{
  std::ostringstream os;
  os.precision(17);
  for(auto v : m.vertices()) os << 'v' << std::size_t(v) << ' ' << m.point(v) << '\n';
  for(auto f : m.faces()) {
    os << 'f';
    for(auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) os << ' ' << std::size_t(m.target(h));
    os << '\n';
  }
  return os.str();
}

long euler(const Mesh& m)
{
  return long(m.number_of_vertices()) - long(m.number_of_edges()) + long(m.number_of_faces());
}

const Mesh& start_mesh()
{
  static const Mesh m = [] { Mesh c; QMS::make_quad_cube(8, c, 1); return c; }();
  return m;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  Mesh m = start_mesh();
  const long chi = euler(m);
  const auto valences = QMS::singular_valences(m);
  const std::size_t max_ops = 12;
  for(std::size_t i = 0; i + 3 <= size && i / 3 < max_ops; i += 3) {
    m.collect_garbage();
    const std::size_t nh = m.number_of_halfedges();
    if(nh == 0) break;
    const halfedge_descriptor h(Mesh::size_type(((std::size_t(data[i]) << 8) | data[i + 1]) % nh));
    const QMS::Atomic_operation op = QMS::Atomic_operation((data[i + 2] & 0x7f) % 3);
    const std::string before = dump(m);
    const std::size_t faces_before = m.number_of_faces();
    std::optional<QMS::GP_operator<Mesh> > r;
    {
      QMS::GP_operator_finder<Mesh> finder(m);
      r = finder.find(h, op);
      QMS_FUZZ_CHECK(dump(m) == before, "search leaves the mesh unchanged");
      if(r) {
        QMS_FUZZ_CHECK(!r->steps.empty() && r->steps[0].halfedge == h && r->steps[0].operation == op,
                       "the operator starts at its start");
        if(data[i + 2] & 0x80 && r->steps.size() > 2) {
          // A forged operator (a step dropped) must be refused or executed correctly.
          QMS::GP_operator<Mesh> forged = *r;
          forged.steps.erase(forged.steps.begin() + long(forged.steps.size() / 2));
          Mesh c = m;
          const std::string cb = dump(c);
          const QMS::GP_execution_result fr = QMS::execute_gp_operator(c, forged);
          c.collect_garbage();
          if(!fr)
            QMS_FUZZ_CHECK(dump(c) == cb, "a failed execution leaves the mesh exactly as before");
          else {
            QMS_FUZZ_CHECK(CGAL::is_valid_polygon_mesh(c), "forged: valid mesh");
            QMS_FUZZ_CHECK(euler(c) == chi, "forged: Euler characteristic");
            QMS_FUZZ_CHECK(QMS::singular_valences(c) == valences, "forged: singular valences");
          }
        }
      }
    }
    if(!r)
      continue;
    const QMS::GP_execution_result e = QMS::execute_gp_operator(m, *r);
    m.collect_garbage();
    if(!e) {
      QMS_FUZZ_CHECK(dump(m) == before, "a failed execution leaves the mesh exactly as before");
      continue;
    }
    QMS_FUZZ_CHECK(CGAL::is_valid_polygon_mesh(m), "valid mesh");
    for(auto f : m.faces()) QMS_FUZZ_CHECK(m.degree(f) == 4, "all quads");
    std::size_t fan_total = 0;
    for(auto v : m.vertices()) fan_total += m.degree(v);
    QMS_FUZZ_CHECK(fan_total == m.number_of_halfedges(), "manifold vertices");
    QMS_FUZZ_CHECK(euler(m) == chi, "same Euler characteristic");
    QMS_FUZZ_CHECK(QMS::singular_valences(m) == valences, "same singular valences");
    QMS_FUZZ_CHECK(e.removed_faces == r->predicted_removed_faces, "removed faces as predicted");
    QMS_FUZZ_CHECK(m.number_of_faces() + e.removed_faces == faces_before, "face count");
  }
  return 0;
}
