// quad_mesh_structure: the package's command-line tool, for people who do not write C++.
//
//   quad_mesh_structure stats MESH [--json FILE|-] [--feature-angle DEG] [--repair]
//   quad_mesh_structure base-complex MESH OUT [--patches OUT.ply] [--feature-angle DEG] [--repair]
//   quad_mesh_structure optimize IN OUT [--json FILE|-] [--feature-angle DEG] [--allow-singularity-merges]
//                                [--smoothing-iterations N] [--seed N] [--max-operations N] [--no-coarsening]
//                                [--time-limit SECONDS] [--quiet]
//   quad_mesh_structure demo [--output-dir DIR]
//
// Every file is written through Atomic_file_writer (a complete file or the old one, never a
// partial one). SIGINT / SIGTERM during optimize stop the search at its next operator
// boundary and write the best state (exit 130 / 143); a second one ends the process at once.
#include "atomic_file_writer.h"
#include "json_writer.h"
#include "optimize_options.h"
#include "report_json.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <CGAL/IO/Color.h>
#include <CGAL/Real_timer.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <cctype>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <cstdlib>
#include <functional>
#include <iomanip>
#include <limits>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_tools::K;
using qms_tools::Mesh;
using qms_tools::Json;
using qms_tools::Usage_error;
using qms_tools::parse_double;
using qms_tools::parse_count;
using qms_tools::Write_error;

namespace {

struct Input_error : std::runtime_error { using std::runtime_error::runtime_error; };

const char* usage_text =
  "usage:\n"
  "  quad_mesh_structure stats MESH [--json FILE|-] [--helices FILE] [--feature-angle DEG] [--repair]\n"
  "  quad_mesh_structure base-complex MESH OUT [--patches OUT.ply] [--feature-angle DEG] [--repair]\n"
  "  quad_mesh_structure optimize IN OUT [--json FILE|-] [--quiet] [OPTIONS, listed below]\n"
  "  quad_mesh_structure demo [--output-dir DIR]\n"
  "MESH: an all-quad OFF, OBJ or PLY file. --repair orients flipped faces and drops isolated\n"
  "vertices instead of rejecting the file. --feature-angle marks edges whose dihedral angle\n"
  "exceeds DEG degrees as features (extra patch borders, reported beside the plain figures;\n"
  "never shifted nor merged by optimize). --helices writes the minimal q-helices as polylines\n"
  "(CGAL .polylines.txt) and lists them (pitch, turn length, length, winding number) on stdout.\n"
  "--threads: threads of optimize (default: the cores of this machine); the result is the same\n"
  "with any number. A uniform refinement (each quad of a coarser mesh split into four, as by\n"
  "Catmull-Clark subdivision) is optimized on the coarsest mesh it refines and refined back;\n"
  "--no-coarsening optimizes it as it is.\n"
  "--time-limit stops the search after SECONDS and writes the best state so far (exit 0);\n"
  "SIGINT or SIGTERM (Ctrl-C) does the same once (exit 130 / 143, stopped_by \"interrupted\"),\n"
  "a second one ends at once without writing. Files are written to a temporary file in the\n"
  "target's directory and renamed over the target when complete, so OUT may be IN; on a\n"
  "write failure the target is left as it was and the exit code is 74.\n";

// The usage: the text above, then optimize's options from the table the Python module reads,
// so that the list cannot fall behind the options.
std::string usage()
{
  std::string u = usage_text;
  u += "optimize's options:\n";
  for(const auto& spec : qms_tools::optimize_option_specs()) {
    std::string name = std::string("  --") + spec.name + (spec.kind == qms_tools::Option_kind::flag ? "" : " X");
    if(name.size() < 28) name.resize(28, ' ');
    else name += " ";
    u += name + spec.help + "\n";
  }
  return u;
}

// The first SIGINT / SIGTERM of optimize: the visitor asks the optimizer to stop. Only this
// flag is touched in the handler (async-signal-safe).
volatile std::sig_atomic_t interrupted_by = 0;

extern "C" void on_stop_signal(int sig)
{
  if(interrupted_by != 0) { // the second: no more writing, and no temporary file left behind
    qms_tools::remove_temporary_file_in_progress();
    ::_exit(128 + sig);
  }
  interrupted_by = sig;
}

// Every command but optimize: a signal ends the process as by default, without leaving the
// temporary file of a write in progress.
extern "C" void on_exit_signal(int sig)
{
  qms_tools::remove_temporary_file_in_progress();
  ::_exit(128 + sig);
}

void install_signal_handlers(void (*handler)(int))
{
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// The lower-case extension of `file`, without the dot.
std::string extension_of(const std::string& file)
{
  const std::string::size_type dot = file.rfind('.'), slash = file.rfind('/');
  if(dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::string();
  std::string e = file.substr(dot + 1);
  for(char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The output formats (by extension) of meshes and layouts: those CGAL writes polygons to.
void check_mesh_format(const std::string& file)
{
  const std::string e = extension_of(file);
  if(e != "off" && e != "obj" && e != "ply")
    throw Write_error(file, "unknown format (the extension must be .off, .obj or .ply)");
}

// Writes a mesh (or polygon soup) by extension, as CGAL::IO::write_polygon_mesh() and
// write_polygon_soup() would (binary PLY), but to the writer's stream.
template <class WriteOff, class WriteObj, class WritePly>
void write_by_extension(const std::string& file, const WriteOff& off, const WriteObj& obj, const WritePly& ply)
{
  check_mesh_format(file);
  const std::string e = extension_of(file);
  qms_tools::write_file_atomically(file, [&](std::ostream& os) {
    if(e == "ply") {
      CGAL::IO::set_mode(os, CGAL::IO::BINARY);
      return bool(ply(os));
    }
    CGAL::IO::set_mode(os, CGAL::IO::ASCII);
    return bool(e == "off" ? off(os) : obj(os));
  });
}

void write_mesh_file(const std::string& file, const Mesh& m)
{
  const auto np = CGAL::parameters::stream_precision(17);
  write_by_extension(file, [&](std::ostream& os) { return CGAL::IO::write_OFF(os, m, np); },
                     [&](std::ostream& os) { return CGAL::IO::write_OBJ(os, m, np); },
                     [&](std::ostream& os) { return CGAL::IO::write_PLY(os, m, np); });
}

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

void read_mesh(const std::string& file, Mesh& m, bool repair)
{
  const QMS::Mesh_check c = QMS::read_quad_mesh(file, m, QMS::parameters::repair_polygon_soup(repair));
  if(!c)
    throw Input_error(file + ": " + c.message + " [" + QMS::to_string(c.defect) + "]");
}

// Feature edges from the dihedral angle, or none.
Mesh::Property_map<Mesh::Edge_index, bool> feature_map(Mesh& m, const Args& a)
{
  std::optional<double> angle;
  if(a.has("--feature-angle"))
    angle = parse_double(a.get("--feature-angle"), "--feature-angle");
  qms_tools::check_feature_angle(angle, "--feature-angle");
  return qms_tools::add_feature_map(m, angle);
}

std::string histogram_text(const std::map<unsigned int, std::size_t>& h)
{
  std::string t;
  for(const auto& kv : h) t += (t.empty() ? "" : " ") + ("v" + std::to_string(kv.first)) + ":" + std::to_string(kv.second);
  return t.empty() ? "-" : t;
}

void print_stats(std::ostream& os, const std::string& name, const QMS::Quad_mesh_statistics& s,
                 bool with_features, long q_helices = -1)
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
  if(q_helices >= 0)
    os << "  minimal q-helices          " << q_helices << "\n";
  if(with_features)
    os << "  feature edges              " << s.base_complex_with_features.number_of_feature_edges << "\n"
       << "  patches with features      " << s.base_complex_with_features.number_of_patches << "\n";
}

void write_json(const Json& j, const std::string& target)
{
  if(target == "-") { j.write(std::cout); std::cout << "\n"; return; }
  qms_tools::write_file_atomically(target, [&](std::ostream& os) {
    j.write(os);
    os << "\n";
    return bool(os);
  });
}

int cmd_stats(int argc, char** argv)
{
  const Args a = parse(argc, argv, 2, {"--repair"}, {"--json", "--feature-angle", "--helices"});
  if(a.positional.size() != 1) throw Usage_error("stats takes exactly one MESH");
  Mesh m;
  read_mesh(a.positional[0], m, a.has("--repair"));
  auto efm = feature_map(m, a);
  const auto s = QMS::compute_quad_mesh_statistics(m, QMS::parameters::edge_is_feature_map(efm));
  const auto helices = QMS::detect_q_helices(m);
  const long nh = long(helices.helices.size());
  const bool with_features = a.has("--feature-angle");
  const bool json_to_stdout = a.get("--json") == "-";
  if(!json_to_stdout)
    print_stats(std::cout, a.positional[0], s, with_features, nh);
  if(a.has("--helices")) {
    qms_tools::write_file_atomically(a.get("--helices"), [&](std::ostream& os) {
      os.precision(17);
      QMS::write_q_helices_polylines(os, m, helices.helices);
      return bool(os);
    });
    if(!json_to_stdout) {
      std::cout << "  q-helices (pitch, turn length, length, winding number):\n";
      for(const auto& h : helices.helices)
        std::cout << "    " << h.pitch << " " << h.turn_length << " " << h.length << " " << h.winding_number << "\n";
    }
  }
  if(a.has("--json"))
    write_json(qms_tools::stats_report_json(s, helices, with_features, a.has("--helices")), a.get("--json"));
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
  if(!out.empty()) {
    const auto np = CGAL::parameters::stream_precision(17);
    write_by_extension(out, [&](std::ostream& os) { return CGAL::IO::write_OFF(os, points, polygons, np); },
                       [&](std::ostream& os) { return CGAL::IO::write_OBJ(os, points, polygons, np); },
                       [&](std::ostream& os) { return CGAL::IO::write_PLY(os, points, polygons, np); });
  }
  if(!patches_ply.empty()) {
    auto color = m.add_property_map<Mesh::Face_index, CGAL::IO::Color>("f:color").first;
    for(auto f : m.faces()) color[f] = patch_color(pid[f]);
    // Keep the PLY to what viewers read: positions and face colours.
    m.remove_property_map(sep);
    m.remove_property_map(pid);
    qms_tools::write_file_atomically(patches_ply, [&](std::ostream& os) { // (ASCII PLY, as ever)
      return CGAL::IO::write_PLY(os, m, CGAL::parameters::stream_precision(17));
    });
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
  check_mesh_format(a.positional[1]);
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

// Progress on stderr, a line per report: after a round (at most one every 0.5 s), and inside a
// long round (a large mesh where nothing improves searches helix after helix) every 10 s.
struct Progress_visitor : QMS::Base_complex_optimization_visitor_base
{
  bool quiet = false;
  double last = -1;
  std::size_t detected = 0, searched = 0;
  CGAL::Real_timer timer;
  Progress_visitor() { timer.start(); }
  template <class Detection>
  void on_helices_detected(const Detection& d)
  {
    detected = d.helices.size();
    searched = 0;
  }
  template <class Helix>
  void on_helix_selected(const Helix&)
  {
    ++searched;
    if(quiet || timer.time() - last < 10) return;
    last = timer.time();
    std::cerr << "optimize: round in progress, " << searched << " helix searches (" << detected
              << " helices detected), " << last << " s\n";
  }
  // The first SIGINT / SIGTERM (on_stop_signal()).
  bool stop_requested() { return interrupted_by != 0; }
  void on_progress(const QMS::Base_complex_optimization_progress& p)
  {
    if(quiet || p.seconds - last < 0.5) return;
    last = p.seconds;
    std::cerr << "optimize: " << p.operations << " operators, " << p.faces << " quads, " << p.patches
              << " patches (best " << p.best_patches << "), " << p.q_helices << " helices, "
              << p.seconds << " s\n";
  }
};

using qms_tools::Optimize_result;

// The options of `optimize` from the command line, by the table the Python module reads too.
qms_tools::Optimize_options optimize_options(const Args& a)
{
  qms_tools::Optimize_options o;
  for(const auto& spec : qms_tools::optimize_option_specs()) {
    const std::string flag = std::string("--") + spec.name;
    if(!a.has(flag)) continue;
    qms_tools::Option_value v;
    switch(spec.kind) {
      case qms_tools::Option_kind::flag: v.flag = true; break;
      case qms_tools::Option_kind::count: v.count = parse_count(a.get(flag), flag); break;
      case qms_tools::Option_kind::number: v.number = parse_double(a.get(flag), flag); break;
    }
    spec.set(o, v);
  }
  qms_tools::check_optimize_options(o, [](const char* name) { return std::string("--") + name; });
  return o;
}

// The option names `optimize` accepts: the table's, and the two that shape its output.
void optimize_option_names(std::vector<std::string>& flags, std::vector<std::string>& valued)
{
  flags = {"--quiet"};
  valued = {"--json"};
  for(const auto& spec : qms_tools::optimize_option_specs())
    (spec.kind == qms_tools::Option_kind::flag ? flags : valued).push_back(std::string("--") + spec.name);
}

Optimize_result optimize_mesh(Mesh& m, Mesh::Property_map<Mesh::Edge_index, bool> efm, const Args& a)
{
  Progress_visitor visitor;
  visitor.quiet = a.has("--quiet");
  Optimize_result r = qms_tools::run_optimize(m, efm, optimize_options(a), visitor);
  // The library says `visitor` when ours asked it to stop: here that is a signal.
  if(r.report.stopped_by == "visitor") r.report.stopped_by = "interrupted";
  return r;
}

void print_optimize(std::ostream& os, const Optimize_result& r)
{
  const auto& rep = r.report;
  os << "                       input      output\n"
     << "  quads            " << std::setw(9) << rep.input.faces << "  " << std::setw(9) << rep.output.faces << "\n"
     << "  patches          " << std::setw(9) << rep.input.base_complex.number_of_patches << "  " << std::setw(9) << rep.output.base_complex.number_of_patches << "\n"
     << "  q-helices        " << std::setw(9) << rep.input_q_helices << "  " << std::setw(9) << rep.output_q_helices << "\n"
     << "  singular         " << std::setw(9) << rep.input.singular_vertices << "  " << std::setw(9) << rep.output.singular_vertices << "\n"
     << "  interior valences  " << histogram_text(rep.input.valences.interior) << "  ->  " << histogram_text(rep.output.valences.interior) << "\n"
     << (rep.refinement_levels ? "  optimized on the mesh it refines (" + std::to_string(rep.refinement_levels) +
                                  " times coarsened, " + std::to_string(rep.input.faces >> (2 * rep.refinement_levels)) + " quads)\n"
                                : std::string())
     << "  operations " << rep.operations << ", " << rep.seconds << " s, Hausdorff " << r.hausdorff_relative
     << " of the diagonal, scaled Jacobian min " << r.jacobian.minimum << " mean " << r.jacobian.mean << "\n"
     << "  folded quads     " << std::setw(9) << rep.input_fidelity.folded_quads << "  " << std::setw(9) << rep.output_fidelity.folded_quads << "\n"
     << "  size growth max  " << std::setw(9) << std::setprecision(3) << rep.input_fidelity.size_growth_max << "  " << std::setw(9) << rep.output_fidelity.size_growth_max
     << "   (p99 " << rep.output_fidelity.size_growth_p99 << ")\n" << std::setprecision(6)
     << "  stopped by " << rep.stopped_by << "; candidates refused by the bounds: folded quads " << rep.rejections[1]
     << ", size growth " << rep.rejections[2] << ", distance " << rep.rejections[3] << ", quad floor " << rep.rejections[4] << "\n";
}

int cmd_optimize(int argc, char** argv)
{
  std::vector<std::string> flags, valued;
  optimize_option_names(flags, valued);
  const Args a = parse(argc, argv, 2, flags, valued);
  if(a.positional.size() != 2) throw Usage_error("optimize takes IN and OUT");
  // The outputs' directories before a long run, not after it.
  check_mesh_format(a.positional[1]);
  qms_tools::check_target_directory(a.positional[1]);
  if(a.has("--json") && a.get("--json") != "-") qms_tools::check_target_directory(a.get("--json"));
  install_signal_handlers(on_stop_signal);
  Mesh m;
  read_mesh(a.positional[0], m, a.has("--repair"));
  auto efm = feature_map(m, a);
  const Optimize_result r = optimize_mesh(m, efm, a);
  m.remove_property_map(efm);
  if(interrupted_by != 0)
    std::cerr << "optimize: " << (interrupted_by == SIGINT ? "SIGINT" : "SIGTERM")
              << ", writing the best state so far (another signal ends at once, without writing)\n";
  write_mesh_file(a.positional[1], m);
  if(a.get("--json") != "-") {
    std::cout << a.positional[0] << " -> " << a.positional[1] << "\n";
    print_optimize(std::cout, r);
  }
  if(a.has("--json"))
    write_json(qms_tools::optimize_json(r, a.has("--feature-angle")), a.get("--json"));
  return interrupted_by != 0 ? 128 + int(interrupted_by) : 0;
}

int cmd_demo(int argc, char** argv)
{
  const Args a = parse(argc, argv, 2, {}, {"--output-dir"});
  if(!a.positional.empty()) throw Usage_error("demo takes no positional argument");
  const std::string dir = a.get("--output-dir", ".");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if(ec) throw Input_error("cannot create '" + dir + "': " + ec.message());
  const std::string prefix = dir + "/demo_cube_shift1";
  // The paper's Figure 1(b): a cube whose side band is glued with a shift of one quad.
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  const auto s = QMS::compute_quad_mesh_statistics(m);
  std::cout << "demo: 8x8-per-side cube, side band glued with a shift of 1 (Figure 1(b))\n";
  print_stats(std::cout, "generated mesh", s, false);
  write_mesh_file(prefix + ".off", m);
  auto efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  write_base_complex(m, efm, prefix + "_base_complex.off", prefix + "_patches.ply");
  std::cout << "wrote " << prefix << ".off, " << prefix << "_base_complex.off, " << prefix << "_patches.ply\n\n";

  std::cout << "optimizing its base complex (q-helix removal with GP-operators):\n";
  Args quiet;
  quiet.options["--quiet"] = "1";
  // The sheared band cuts the cube's corners: the straightened cube lies up to a few percent
  // of the diagonal from it, so the demo turns the distance bound off (the other bounds stay).
  quiet.options["--max-hausdorff"] = "1";
  const Optimize_result r = optimize_mesh(m, efm, quiet);
  print_optimize(std::cout, r);
  const std::string out = dir + "/demo_cube_shift1_optimized";
  write_mesh_file(out + ".off", m);
  write_base_complex(m, efm, out + "_base_complex.off", out + "_patches.ply");
  std::cout << "wrote " << out << ".off, " << out << "_base_complex.off, " << out << "_patches.ply\n";
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  try {
    install_signal_handlers(on_exit_signal); // (optimize installs its own)
    if(argc < 2) throw Usage_error("missing command");
    const std::string cmd = argv[1];
    if(cmd == "stats") return cmd_stats(argc, argv);
    if(cmd == "base-complex") return cmd_base_complex(argc, argv);
    if(cmd == "demo") return cmd_demo(argc, argv);
    if(cmd == "optimize") return cmd_optimize(argc, argv);
    if(cmd == "-h" || cmd == "--help" || cmd == "help") { std::cout << usage(); return 0; }
    throw Usage_error("unknown command '" + cmd + "'");
  } catch(const Usage_error& e) {
    std::cerr << "quad_mesh_structure: " << e.what() << "\n" << usage();
    return 64;
  } catch(const QMS::Invalid_quad_mesh& e) {
    std::cerr << "quad_mesh_structure: " << e.what() << "\n";
    return 2;
  } catch(const Input_error& e) {
    std::cerr << "quad_mesh_structure: " << e.what() << "\n";
    return 2;
  } catch(const Write_error& e) { // (the last line on stderr names the file and the reason)
    std::cout.flush();
    std::cerr << "quad_mesh_structure: " << e.what() << "\n";
    return 74; // EX_IOERR
  } catch(const std::exception& e) {
    std::cerr << "quad_mesh_structure: internal error: " << e.what() << "\n";
    return 70;
  }
}
