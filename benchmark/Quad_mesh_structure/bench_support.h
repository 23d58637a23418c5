// Shared pieces of the benchmark programs: mesh loading (cached), Catmull-Clark copies of
// the dragon, and the peak-memory counter.
#ifndef QMS_BENCH_SUPPORT_H
#define QMS_BENCH_SUPPORT_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <benchmark/benchmark.h>

#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

namespace qms_bench {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

/// A shared mesh, read once per process. Throws (the benchmark errors out) if missing.
inline const Mesh& shared_mesh(const std::string& name)
{
  static std::map<std::string, std::unique_ptr<Mesh> > cache;
  auto& slot = cache[name];
  if(!slot) {
    slot = std::make_unique<Mesh>();
    const std::string path = std::string(QMS_SHARED_MESHES_DIR) + "/" + name;
    const auto c = CGAL::Quad_mesh_structure::read_quad_mesh(path, *slot);
    if(!c)
      throw std::runtime_error(path + ": " + c.message);
  }
  return *slot;
}

/// The dragon after `levels` Catmull-Clark steps (23157 * 4^levels quads), made once.
inline const Mesh& subdivided_dragon(int levels)
{
  static std::map<int, std::unique_ptr<Mesh> > cache;
  auto& slot = cache[levels];
  if(!slot) {
    slot = std::make_unique<Mesh>(shared_mesh("dragon_qex_23157q.obj"));
    if(levels > 0)
      CGAL::Subdivision_method_3::CatmullClark_subdivision(*slot, CGAL::parameters::number_of_iterations(levels));
  }
  return *slot;
}

/// Peak resident memory of the process so far, in MiB (VmHWM), or -1 if unknown.
inline double peak_memory_mib()
{
  std::ifstream in("/proc/self/status");
  std::string key;
  while(in >> key) {
    if(key == "VmHWM:") {
      double kib = 0;
      in >> kib;
      return kib / 1024.;
    }
    std::getline(in, key);
  }
  return -1;
}

} // namespace qms_bench

#endif
