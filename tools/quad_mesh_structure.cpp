// quad_mesh_structure: the package's command-line tool, for people who do not write C++.
//
//   quad_mesh_structure stats MESH [--json FILE|-] [--helices FILE] [--feature-angle DEG] [--repair]
//   quad_mesh_structure base-complex MESH OUT [--patches OUT.ply] [--feature-angle DEG] [--repair]
//   quad_mesh_structure optimize IN OUT [--json FILE|-] [--quiet] [the options of optimize_options.h]
//   quad_mesh_structure demo [--output-dir DIR]
//   quad_mesh_structure [COMMAND] --help
//
// CLI11 parses the arguments (exit 64 on a usage error), nlohmann-json writes the reports
// (report_json.h). Every file is written through Atomic_file_writer (a complete file or the
// old one, never a partial one). SIGINT / SIGTERM during optimize stop the search at its next
// operator boundary and write the best state (exit 130 / 143); a second one ends the process
// at once.
#include "atomic_file_writer.h"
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

#include <CLI/CLI.hpp>

#include <algorithm>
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
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_tools::K;
using qms_tools::Mesh;
using qms_tools::Json;
using qms_tools::Optimize_options;
using qms_tools::Usage_error;
using qms_tools::Write_error;

namespace {

struct Input_error : std::runtime_error { using std::runtime_error::runtime_error; };

// The texts of --help beside the options CLI11 lists.
const char* tool_description =
  "The global structure of all-quad meshes: statistics, the base complex, and its optimization\n"
  "(q-helix removal with GP-operators, Bommes et al. 2011). `quad_mesh_structure COMMAND --help`\n"
  "shows one command.";
const char* tool_footer =
  "MESH: an all-quad OFF, OBJ or PLY file. Files are written to a temporary file in the\n"
  "target's directory and renamed over the target when complete, so OUT may be IN. Exit codes:\n"
  "0 done, 2 unreadable or non-quad input, 64 a usage error, 74 a failed write (the target is\n"
  "left as it was), 130 / 143 optimize stopped by SIGINT / SIGTERM.";
const char* stats_footer =
  "--helices writes the minimal q-helices as polylines (CGAL .polylines.txt) and lists them\n"
  "(pitch, turn length, length, winding number) on stdout. With --json - the report goes to\n"
  "stdout instead of the table.";
const char* optimize_footer =
  "A uniform refinement (each quad of a coarser mesh split into four, as by Catmull-Clark\n"
  "subdivision) is optimized on the coarsest mesh it refines and refined back; --no-coarsening\n"
  "optimizes it as it is. --time-limit stops the search after that many seconds and writes the\n"
  "best state so far (exit 0); SIGINT or SIGTERM (Ctrl-C) does the same once (exit 130 / 143,\n"
  "stopped_by \"interrupted\"), a second one ends at once without writing.";

// Options of the table (optimize_options.h) as options of `cmd`, all of them or those named in
// `only`. The values are read by parse_count() and parse_double(), not by CLI11, whose
// integers are in base 0 (010 is eight) and whose numbers may be "inf": a count stays decimal
// and a number finite, as they have always been.
void add_table_options(CLI::App& cmd, Optimize_options& o, const std::vector<std::string>& only = {})
{
  for(const auto& spec : qms_tools::optimize_option_specs()) {
    if(!only.empty() && std::find(only.begin(), only.end(), spec.name) == only.end()) continue;
    const std::string flag = std::string("--") + spec.name;
    // A bad value is CLI11's ValidationError, reported as every other usage error.
    auto set = [&o, &spec, flag](const std::function<void(qms_tools::Option_value&)>& read) {
      qms_tools::Option_value v;
      try {
        read(v);
      } catch(const Usage_error& e) {
        throw CLI::ValidationError(e.what());
      }
      spec.set(o, v);
    };
    switch(spec.kind) {
      case qms_tools::Option_kind::flag:
        cmd.add_flag_callback(flag, [set] { set([](qms_tools::Option_value& v) { v.flag = true; }); }, spec.help);
        break;
      case qms_tools::Option_kind::count:
        cmd.add_option_function<std::string>(flag, [set, flag](const std::string& s) {
          set([&](qms_tools::Option_value& v) { v.count = qms_tools::parse_count(s, flag); });
        }, spec.help)->type_name("N");
        break;
      case qms_tools::Option_kind::number:
        cmd.add_option_function<std::string>(flag, [set, flag](const std::string& s) {
          set([&](qms_tools::Option_value& v) { v.number = qms_tools::parse_double(s, flag); });
        }, spec.help)->type_name("X");
        break;
    }
  }
}

// `--json FILE|-`: a report to FILE, or to stdout instead of the table.
void add_json_option(CLI::App& cmd, std::optional<std::string>& json, const std::string& what)
{
  cmd.add_option_function<std::string>("--json", [&json](const std::string& s) { json = s; },
                                       "write " + what + " as JSON to FILE (- for stdout, instead of the table)")
    ->type_name("FILE|-");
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

void read_mesh(const std::string& file, Mesh& m, bool repair)
{
  const QMS::Mesh_check c = QMS::read_quad_mesh(file, m, QMS::parameters::repair_polygon_soup(repair));
  if(!c)
    throw Input_error(file + ": " + c.message + " [" + QMS::to_string(c.defect) + "]");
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

// Indented by two, one key per line, as the reports have always been laid out.
void write_json(const Json& j, const std::string& target)
{
  if(target == "-") { std::cout << j.dump(2) << "\n"; return; }
  qms_tools::write_file_atomically(target, [&](std::ostream& os) {
    os << j.dump(2) << "\n";
    return bool(os);
  });
}

// The arguments of each command, filled by CLI11 (main()).
struct Stats_args
{
  std::string mesh;
  std::optional<std::string> json, helices;
  Optimize_options input; // --repair and --feature-angle
};

struct Base_complex_args
{
  std::string mesh, out, patches;
  Optimize_options input; // --repair and --feature-angle
};

struct Optimize_args
{
  std::string in, out;
  std::optional<std::string> json;
  bool quiet = false;
  Optimize_options options;
};

struct Demo_args
{
  std::string output_dir = ".";
};

int cmd_stats(const Stats_args& a)
{
  qms_tools::check_feature_angle(a.input.feature_angle, "--feature-angle");
  Mesh m;
  read_mesh(a.mesh, m, a.input.repair);
  auto efm = qms_tools::add_feature_map(m, a.input.feature_angle);
  const auto s = QMS::compute_quad_mesh_statistics(m, QMS::parameters::edge_is_feature_map(efm));
  const auto helices = QMS::detect_q_helices(m);
  const long nh = long(helices.helices.size());
  const bool with_features = bool(a.input.feature_angle);
  const bool json_to_stdout = a.json == "-";
  if(!json_to_stdout)
    print_stats(std::cout, a.mesh, s, with_features, nh);
  if(a.helices) {
    qms_tools::write_file_atomically(*a.helices, [&](std::ostream& os) {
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
  if(a.json)
    write_json(qms_tools::stats_report_json(s, helices, with_features, bool(a.helices)), *a.json);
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

int cmd_base_complex(const Base_complex_args& a)
{
  qms_tools::check_feature_angle(a.input.feature_angle, "--feature-angle");
  check_mesh_format(a.out);
  Mesh m;
  read_mesh(a.mesh, m, a.input.repair);
  auto efm = qms_tools::add_feature_map(m, a.input.feature_angle);
  const Layout_files r = write_base_complex(m, efm, a.out, a.patches);
  std::cout << a.mesh << ": " << r.stats.number_of_patches << " patches, "
            << r.layout.number_of_polygons << " written to " << a.out;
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

Optimize_result optimize_mesh(Mesh& m, Mesh::Property_map<Mesh::Edge_index, bool> efm,
                              const Optimize_options& o, bool quiet)
{
  Progress_visitor visitor;
  visitor.quiet = quiet;
  Optimize_result r = qms_tools::run_optimize(m, efm, o, visitor);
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

int cmd_optimize(const Optimize_args& a)
{
  // The checks across options before anything else, then the outputs' directories before a
  // long run, not after it.
  qms_tools::check_optimize_options(a.options, [](const char* name) { return std::string("--") + name; });
  check_mesh_format(a.out);
  qms_tools::check_target_directory(a.out);
  if(a.json && *a.json != "-") qms_tools::check_target_directory(*a.json);
  install_signal_handlers(on_stop_signal);
  Mesh m;
  read_mesh(a.in, m, a.options.repair);
  auto efm = qms_tools::add_feature_map(m, a.options.feature_angle);
  const Optimize_result r = optimize_mesh(m, efm, a.options, a.quiet);
  m.remove_property_map(efm);
  if(interrupted_by != 0)
    std::cerr << "optimize: " << (interrupted_by == SIGINT ? "SIGINT" : "SIGTERM")
              << ", writing the best state so far (another signal ends at once, without writing)\n";
  write_mesh_file(a.out, m);
  if(a.json != "-") {
    std::cout << a.in << " -> " << a.out << "\n";
    print_optimize(std::cout, r);
  }
  if(a.json)
    write_json(qms_tools::optimize_json(r, bool(a.options.feature_angle)), *a.json);
  return interrupted_by != 0 ? 128 + int(interrupted_by) : 0;
}

int cmd_demo(const Demo_args& a)
{
  const std::string dir = a.output_dir;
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
  // The sheared band cuts the cube's corners: the straightened cube lies up to a few percent
  // of the diagonal from it, so the demo turns the distance bound off (the other bounds stay).
  Optimize_options o;
  o.max_hausdorff = 1;
  const Optimize_result r = optimize_mesh(m, efm, o, true);
  print_optimize(std::cout, r);
  const std::string out = dir + "/demo_cube_shift1_optimized";
  write_mesh_file(out + ".off", m);
  write_base_complex(m, efm, out + "_base_complex.off", out + "_patches.ply");
  std::cout << "wrote " << out << ".off, " << out << "_base_complex.off, " << out << "_patches.ply\n";
  return 0;
}

// A command of the tool, with its own --help (the top level's prints every command).
CLI::App* add_command(CLI::App& app, const std::string& name, const std::string& description,
                      const std::string& footer = std::string())
{
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->set_help_all_flag();
  cmd->set_help_flag("-h,--help", "print this command's options and exit");
  if(!footer.empty()) cmd->footer(footer);
  return cmd;
}

void add_positional(CLI::App& cmd, const std::string& name, std::string& value, const std::string& description)
{
  cmd.add_option(name, value, description)->required()->type_name("");
}

// A usage error: what is wrong, and where the options are explained.
int usage_failure(const std::string& command, const std::string& message)
{
  const std::string tool = "quad_mesh_structure" + (command.empty() ? std::string() : " " + command);
  std::cerr << tool << ": " << message << "\nRun '" << tool << " --help' for the options.\n";
  return 64; // EX_USAGE
}

} // namespace

int main(int argc, char** argv)
{
  install_signal_handlers(on_exit_signal); // (optimize installs its own)
  CLI::App app(tool_description, "quad_mesh_structure");
  app.footer(tool_footer);
  // An option given twice takes its last value, as it always has (CLI11 would refuse it).
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // Before the commands, which copy the top level's help flags.
  app.set_help_flag();
  app.set_help_all_flag("-h,--help", "print every command with its options and exit");
  app.require_subcommand(1);

  Stats_args stats;
  CLI::App* stats_cmd = add_command(app, "stats", "Prints the mesh's figures (valences, base complex, q-helices).",
                                    stats_footer);
  add_positional(*stats_cmd, "MESH", stats.mesh, "the quad mesh");
  add_json_option(*stats_cmd, stats.json, "the figures");
  stats_cmd->add_option_function<std::string>("--helices", [&](const std::string& s) { stats.helices = s; },
                                              "write the minimal q-helices as polylines to FILE")
    ->type_name("FILE");
  add_table_options(*stats_cmd, stats.input, {"feature-angle", "repair"});

  Base_complex_args bc;
  CLI::App* bc_cmd = add_command(app, "base-complex", "Writes the base complex's coarse layout mesh.");
  add_positional(*bc_cmd, "MESH", bc.mesh, "the quad mesh");
  add_positional(*bc_cmd, "OUT", bc.out, "the layout (OFF, OBJ or PLY by the extension)");
  bc_cmd->add_option("--patches", bc.patches, "write the input with its faces coloured by patch to this PLY file")
    ->type_name("OUT.ply");
  add_table_options(*bc_cmd, bc.input, {"feature-angle", "repair"});

  Optimize_args opt;
  CLI::App* opt_cmd = add_command(app, "optimize",
                                  "Removes q-helices with GP-operators within the fidelity bounds; progress on stderr.",
                                  optimize_footer);
  add_positional(*opt_cmd, "IN", opt.in, "the quad mesh");
  add_positional(*opt_cmd, "OUT", opt.out, "the optimized mesh (OFF, OBJ or PLY by the extension; may be IN)");
  add_json_option(*opt_cmd, opt.json, "the report");
  opt_cmd->add_flag("--quiet", opt.quiet, "no progress on stderr");
  add_table_options(*opt_cmd, opt.options);

  Demo_args demo;
  CLI::App* demo_cmd = add_command(app, "demo",
                                   "Generates the paper's shifted-band cube (Figure 1(b)), optimizes it and writes both.");
  demo_cmd->add_option("--output-dir", demo.output_dir, "where the files go (default: the current directory)")
    ->type_name("DIR");

  // `quad_mesh_structure help`, as it has always worked; CLI11 takes the arguments reversed.
  std::vector<std::string> given(argv + 1, argv + argc);
  if(given.size() == 1 && given[0] == "help") given[0] = "--help";
  std::vector<std::string> args(given.rbegin(), given.rend());
  std::string command;
  try {
    app.parse(args);
    command = app.get_subcommands().front()->get_name();
  } catch(const CLI::ParseError& e) {
    if(e.get_exit_code() == 0) return app.exit(e); // --help
    const auto parsed = app.get_subcommands();
    if(!parsed.empty()) return usage_failure(parsed.front()->get_name(), e.what());
    // CLI11 only says that a command is missing; name what stood in its place.
    const std::string first = given.empty() ? std::string() : given.front();
    return usage_failure("", first.empty() ? std::string("missing command") :
                             (first[0] == '-' ? "unknown option " + first : "unknown command '" + first + "'") +
                             " (the commands are stats, base-complex, optimize and demo)");
  }

  try {
    if(stats_cmd->parsed()) return cmd_stats(stats);
    if(bc_cmd->parsed()) return cmd_base_complex(bc);
    if(opt_cmd->parsed()) return cmd_optimize(opt);
    return cmd_demo(demo);
  } catch(const Usage_error& e) {
    return usage_failure(command, e.what());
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
