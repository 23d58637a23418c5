// quad_mesh_structure: the package's command-line tool, for people who do not write C++.
//
//   quad_mesh_structure stats MESH [--json FILE|-] [--feature-angle DEG] [--repair]
//   quad_mesh_structure base-complex MESH OUT [--patches OUT.ply] [--feature-angle DEG] [--repair]
//   quad_mesh_structure demo [--output-dir DIR]
#include "json_writer.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <CGAL/IO/Color.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
using qms_tools::Json;

namespace {

struct Usage_error : std::runtime_error { using std::runtime_error::runtime_error; };
struct Input_error : std::runtime_error { using std::runtime_error::runtime_error; };

const char* usage_text =
  "usage:\n"
  "  quad_mesh_structure stats MESH [--json FILE|-] [--feature-angle DEG] [--repair]\n"
  "  quad_mesh_structure base-complex MESH OUT [--patches OUT.ply] [--feature-angle DEG] [--repair]\n"
  "  quad_mesh_structure demo [--output-dir DIR]\n"
  "MESH: an all-quad OFF, OBJ or PLY file. --repair orients flipped faces and drops isolated\n"
  "vertices instead of rejecting the file. --feature-angle marks edges whose dihedral angle\n"
  "exceeds DEG degrees as features (extra patch borders, reported beside the plain figures).\n";

// Command-line arguments: positionals and --options with or without a value.
struct Args
{
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  bool has(const std::string& k) const { return options.count(k) != 0; }
  std::string get(const std::string& k, const std::string& d = "") const
  {
    auto it = options.find(k);
    return it == options.end() ? d : it->second;
  }
};

Args parse(int argc, char** argv, int first, const std::vector<std::string>& flags,
           const std::vector<std::string>& valued)
{
  Args a;
  for(int i = first; i < argc; ++i) {
    const std::string s = argv[i];
    if(s.size() > 2 && s.compare(0, 2, "--") == 0) {
      if(std::find(flags.begin(), flags.end(), s) != flags.end())
        a.options[s] = "1";
      else if(std::find(valued.begin(), valued.end(), s) != valued.end()) {
        if(i + 1 >= argc) throw Usage_error("option " + s + " needs a value");
        a.options[s] = argv[++i];
      } else
        throw Usage_error("unknown option " + s);
    } else
      a.positional.push_back(s);
  }
  return a;
}

double parse_double(const std::string& s, const std::string& what)
{
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if(s.empty() || *end != '\0' || !std::isfinite(d))
    throw Usage_error(what + " must be a number, got '" + s + "'");
  return d;
}

void read_mesh(const std::string& file, Mesh& m, bool repair)
{
  const QMS::Mesh_check c = QMS::read_quad_mesh(file, m, QMS::parameters::repair_polygon_soup(repair));
  if(!c)
    throw Input_error(file + ": " + c.message + " [" + QMS::to_string(c.defect) + "]");
}

// Feature edges from the dihedral angle, or none.
Mesh::Property_map<Mesh::Edge_index, bool> feature_map(Mesh& m, const Args& a)
{
  auto efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  if(a.has("--feature-angle")) {
    const double angle = parse_double(a.get("--feature-angle"), "--feature-angle");
    if(angle <= 0 || angle >= 180) throw Usage_error("--feature-angle must lie in (0, 180)");
    CGAL::Polygon_mesh_processing::detect_sharp_edges(m, angle, efm);
  }
  return efm;
}

Json histogram_json(const std::map<unsigned int, std::size_t>& h) { return Json::object_of(h); }

Json stats_json(const QMS::Quad_mesh_statistics& s, bool with_features)
{
  Json j = Json::object();
  j.set("vertices", s.vertices).set("edges", s.edges).set("faces", s.faces)
   .set("boundary_edges", s.boundary_edges).set("euler_characteristic", s.euler_characteristic)
   .set("all_quads", s.all_quads).set("singular_vertices", s.singular_vertices)
   .set("valence_histogram", histogram_json(s.valences.interior))
   .set("boundary_valence_histogram", histogram_json(s.valences.boundary))
   .set("base_complex_patches", s.base_complex.number_of_patches)
   .set("separatrix_edges", s.base_complex.number_of_separatrix_edges)
   .set("base_complex_vertices", s.base_complex.number_of_base_complex_vertices);
  if(with_features)
    j.set("feature_edges", s.base_complex_with_features.number_of_feature_edges)
     .set("base_complex_patches_with_features", s.base_complex_with_features.number_of_patches);
  return j;
}

std::string histogram_text(const std::map<unsigned int, std::size_t>& h)
{
  std::string t;
  for(const auto& kv : h) t += (t.empty() ? "" : " ") + ("v" + std::to_string(kv.first)) + ":" + std::to_string(kv.second);
  return t.empty() ? "-" : t;
}

void print_stats(std::ostream& os, const std::string& name, const QMS::Quad_mesh_statistics& s,
                 bool with_features)
{
  os << name << "\n"
     << "  vertices / edges / faces   " << s.vertices << " / " << s.edges << " / " << s.faces
     << (s.all_quads ? " (all quads)" : " (NOT all quads)") << "\n"
     << "  Euler characteristic       " << s.euler_characteristic << "\n"
     << "  boundary edges             " << s.boundary_edges << "\n"
     << "  singular vertices          " << s.singular_vertices << "\n"
     << "  interior valences          " << histogram_text(s.valences.interior) << "\n"
     << "  boundary valences          " << histogram_text(s.valences.boundary) << "\n"
     << "  base-complex patches       " << s.base_complex.number_of_patches << "\n"
     << "  separatrix edges           " << s.base_complex.number_of_separatrix_edges << "\n"
     << "  base-complex vertices      " << s.base_complex.number_of_base_complex_vertices << "\n";
  if(with_features)
    os << "  feature edges              " << s.base_complex_with_features.number_of_feature_edges << "\n"
       << "  patches with features      " << s.base_complex_with_features.number_of_patches << "\n";
}

void write_json(const Json& j, const std::string& target)
{
  if(target == "-") { j.write(std::cout); std::cout << "\n"; return; }
  std::ofstream os(target);
  if(!os) throw Input_error("cannot write '" + target + "'");
  j.write(os);
  os << "\n";
}

int cmd_stats(int argc, char** argv)
{
  const Args a = parse(argc, argv, 2, {"--repair"}, {"--json", "--feature-angle"});
  if(a.positional.size() != 1) throw Usage_error("stats takes exactly one MESH");
  Mesh m;
  read_mesh(a.positional[0], m, a.has("--repair"));
  auto efm = feature_map(m, a);
  const auto s = QMS::compute_quad_mesh_statistics(m, QMS::parameters::edge_is_feature_map(efm));
  const bool with_features = a.has("--feature-angle");
  if(a.get("--json") != "-")
    print_stats(std::cout, a.positional[0], s, with_features);
  if(a.has("--json")) {
    Json j = stats_json(s, with_features);
    write_json(j, a.get("--json"));
  }
  return 0;
}

// A colour per patch, spread around the hue circle by the golden ratio so that
// neighbouring ids differ clearly; deterministic.
CGAL::IO::Color patch_color(std::size_t id)
{
  const double h = std::fmod(double(id) * 0.618033988749895, 1.0) * 6.0;
  const double s = 0.65, v = 0.95, c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
  double r = 0, g = 0, b = 0;
  switch(int(h)) {
    case 0: r = c; g = x; break;
    case 1: r = x; g = c; break;
    case 2: g = c; b = x; break;
    case 3: g = x; b = c; break;
    case 4: r = x; b = c; break;
    default: r = c; b = x; break;
  }
  auto u = [&](double t) { return static_cast<unsigned char>(std::lround((t + m) * 255)); };
  return CGAL::IO::Color(u(r), u(g), u(b));
}

struct Layout_files
{
  QMS::Base_complex_layout layout;
  QMS::Base_complex_statistics stats;
};

// Writes the coarse base-complex layout to `out` and, if `patches_ply` is not empty, the
// input mesh with its faces coloured by patch.
Layout_files write_base_complex(Mesh& m, Mesh::Property_map<Mesh::Edge_index, bool> efm,
                                const std::string& out, const std::string& patches_ply)
{
  auto sep = m.add_property_map<Mesh::Edge_index, bool>("e:is_separatrix", false).first;
  auto pid = m.add_property_map<Mesh::Face_index, std::size_t>("f:patch_id", 0).first;
  Layout_files r;
  r.stats = QMS::compute_base_complex(m, sep, pid, QMS::parameters::edge_is_feature_map(efm));
  auto cut = m.add_property_map<Mesh::Edge_index, bool>("e:is_cut", false).first;
  for(auto e : m.edges()) cut[e] = sep[e] || efm[e];
  std::vector<K::Point_3> points;
  std::vector<std::vector<std::size_t> > polygons;
  r.layout = QMS::extract_base_complex_polygons(m, cut, pid, m.points(), points, polygons);
  m.remove_property_map(cut);
  if(!out.empty() && !CGAL::IO::write_polygon_soup(out, points, polygons, CGAL::parameters::stream_precision(17)))
    throw Input_error("cannot write '" + out + "'");
  if(!patches_ply.empty()) {
    auto color = m.add_property_map<Mesh::Face_index, CGAL::IO::Color>("f:color").first;
    for(auto f : m.faces()) color[f] = patch_color(pid[f]);
    // Keep the PLY to what viewers read: positions and face colours.
    m.remove_property_map(sep);
    m.remove_property_map(pid);
    std::ofstream os(patches_ply, std::ios::binary);
    if(!os || !CGAL::IO::write_PLY(os, m, CGAL::parameters::stream_precision(17)))
      throw Input_error("cannot write '" + patches_ply + "'");
    m.remove_property_map(color);
  } else {
    m.remove_property_map(sep);
    m.remove_property_map(pid);
  }
  return r;
}

int cmd_base_complex(int argc, char** argv)
{
  const Args a = parse(argc, argv, 2, {"--repair"}, {"--patches", "--feature-angle"});
  if(a.positional.size() != 2) throw Usage_error("base-complex takes MESH and OUT");
  Mesh m;
  read_mesh(a.positional[0], m, a.has("--repair"));
  auto efm = feature_map(m, a);
  const Layout_files r = write_base_complex(m, efm, a.positional[1], a.get("--patches"));
  std::cout << a.positional[0] << ": " << r.stats.number_of_patches << " patches, "
            << r.layout.number_of_polygons << " written to " << a.positional[1];
  if(r.layout.number_of_skipped_patches)
    std::cout << " (" << r.layout.number_of_skipped_patches << " patches are not disks with 3+ corners and have no polygon)";
  std::cout << "\n";
  return 0;
}

int cmd_demo(int argc, char** argv)
{
  const Args a = parse(argc, argv, 2, {}, {"--output-dir"});
  if(!a.positional.empty()) throw Usage_error("demo takes no positional argument");
  const std::string dir = a.get("--output-dir", ".");
  const std::string prefix = dir + "/demo_cube_shift1";
  // The paper's Figure 1(b): a cube whose side band is glued with a shift of one quad.
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  const auto s = QMS::compute_quad_mesh_statistics(m);
  std::cout << "demo: 8x8-per-side cube, side band glued with a shift of 1 (Figure 1(b))\n";
  print_stats(std::cout, "generated mesh", s, false);
  if(!CGAL::IO::write_polygon_mesh(prefix + ".off", m, CGAL::parameters::stream_precision(17)))
    throw Input_error("cannot write '" + prefix + ".off'");
  auto efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  write_base_complex(m, efm, prefix + "_base_complex.off", prefix + "_patches.ply");
  std::cout << "wrote " << prefix << ".off, " << prefix << "_base_complex.off, " << prefix << "_patches.ply\n";
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  try {
    if(argc < 2) throw Usage_error("missing command");
    const std::string cmd = argv[1];
    if(cmd == "stats") return cmd_stats(argc, argv);
    if(cmd == "base-complex") return cmd_base_complex(argc, argv);
    if(cmd == "demo") return cmd_demo(argc, argv);
    if(cmd == "-h" || cmd == "--help" || cmd == "help") { std::cout << usage_text; return 0; }
    throw Usage_error("unknown command '" + cmd + "'");
  } catch(const Usage_error& e) {
    std::cerr << "quad_mesh_structure: " << e.what() << "\n" << usage_text;
    return 64;
  } catch(const Input_error& e) {
    std::cerr << "quad_mesh_structure: " << e.what() << "\n";
    return 2;
  } catch(const std::exception& e) {
    std::cerr << "quad_mesh_structure: internal error: " << e.what() << "\n";
    return 70;
  }
}
