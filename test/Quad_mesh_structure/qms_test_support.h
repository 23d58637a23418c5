// Shared helpers of the test programs: the mesh type, the shared meshes and their
// reference figures (parsed from ../shared/meshes/README.md, the independent tracer's
// table), and the invariants every operation must keep.
#ifndef QMS_TEST_SUPPORT_H
#define QMS_TEST_SUPPORT_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace qms_test {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

inline std::string shared_mesh_path(const std::string& name)
{
  return std::string(QMS_SHARED_MESHES_DIR) + "/" + name;
}

/// Reads a shared mesh; a missing or unreadable file fails the calling test (never skips).
inline ::testing::AssertionResult read_shared_mesh(const std::string& name, Mesh& m)
{
  const std::string path = shared_mesh_path(name);
  if(!std::ifstream(path))
    return ::testing::AssertionFailure() << "shared mesh missing: " << path
                                         << " (tests need ../shared/meshes beside the checkout)";
  const auto c = CGAL::Quad_mesh_structure::read_quad_mesh(path, m);
  if(!c)
    return ::testing::AssertionFailure() << path << ": " << c.message;
  return ::testing::AssertionSuccess();
}

/// One row of the reference table in ../shared/meshes/README.md.
struct Reference
{
  std::string file;
  std::size_t vertices = 0, quads = 0, boundary_edges = 0, singular_vertices = 0, patches = 0;
  long euler_characteristic = 0;
  std::map<unsigned int, std::size_t> interior_valences;
};

/// The reference rows, parsed from the shared README; empty if it cannot be read.
inline std::vector<Reference> reference_figures()
{
  std::vector<Reference> refs;
  std::ifstream in(shared_mesh_path("README.md"));
  std::string line;
  bool in_table = false;
  while(std::getline(in, line)) {
    if(line.find("| file | vertices | quads |") == 0) { in_table = true; continue; }
    if(!in_table) continue;
    if(line.empty() || line[0] != '|') { if(!refs.empty()) break; continue; }
    if(line.find("|---") == 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while(std::getline(ss, cell, '|')) {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
    }
    if(cells.size() < 8) continue;
    Reference r;
    r.file = cells[0];
    r.vertices = std::stoul(cells[1]);
    r.quads = std::stoul(cells[2]);
    r.boundary_edges = std::stoul(cells[3]);
    r.euler_characteristic = std::stol(cells[4]);
    r.singular_vertices = std::stoul(cells[5]);
    std::stringstream vs(cells[6]);
    std::string tok;
    while(vs >> tok) { // "v4:764"
      const auto colon = tok.find(':');
      r.interior_valences[unsigned(std::stoul(tok.substr(1, colon - 1)))] = std::stoul(tok.substr(colon + 1));
    }
    r.patches = std::stoul(cells[7]);
    refs.push_back(r);
  }
  return refs;
}

} // namespace qms_test

#endif
