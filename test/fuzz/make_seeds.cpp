// Writes the seed corpus of fuzz_read_quad_mesh: small generated quad meshes in OFF, OBJ and
// PLY, and the bad-input corpus files given as arguments, each prefixed with the byte that
// selects its format. Run by `bash scripts/fuzz.sh --make-seeds`; the output is committed.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Quad_mesh_structure/generators.h>

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;

static void put(const std::string& dir, const std::string& name, char prefix, const std::string& bytes)
{
  std::ofstream(dir + "/" + name, std::ios::binary) << prefix << bytes;
}

int main(int argc, char** argv)
{
  if(argc < 2) { std::cerr << "usage: make_seeds OUTDIR [CORPUS_FILE...]\n"; return 64; }
  const std::string dir = argv[1];
  struct G { const char* name; Mesh m; };
  G g[5];
  g[0].name = "gen_cube1"; QMS::make_quad_cube(1, g[0].m);
  g[1].name = "gen_cube2_shift"; QMS::make_quad_cube(2, g[1].m, 1);
  g[2].name = "gen_torus6x4"; QMS::make_quad_torus(6, 4, g[2].m, 1);
  g[3].name = "gen_cylinder5x2"; QMS::make_quad_cylinder(5, 2, g[3].m);
  g[4].name = "gen_grid3x2"; QMS::make_quad_grid(3, 2, g[4].m);
  for(auto& x : g) {
    std::ostringstream off, obj, ply, plyb;
    CGAL::IO::write_OFF(off, x.m, CGAL::parameters::stream_precision(6));
    CGAL::IO::write_OBJ(obj, x.m, CGAL::parameters::stream_precision(6));
    CGAL::IO::write_PLY(ply, x.m, CGAL::parameters::use_binary_mode(false));
    put(dir, std::string(x.name) + "_off", 0, off.str());
    put(dir, std::string(x.name) + "_obj", 1, obj.str());
    put(dir, std::string(x.name) + "_ply", 2, ply.str());
    CGAL::IO::write_PLY(plyb, x.m, CGAL::parameters::use_binary_mode(true));
    put(dir, std::string(x.name) + "_plybin", 2, plyb.str());
  }
  for(int i = 2; i < argc; ++i) {
    const std::string f = argv[i];
    const std::string base = f.substr(f.find_last_of('/') + 1);
    const std::string ext = base.substr(base.find_last_of('.') + 1);
    const char prefix = ext == "obj" ? 1 : ext == "ply" ? 2 : 0;
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    put(dir, "bad_" + base, prefix, ss.str());
  }
  return 0;
}
