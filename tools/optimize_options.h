// The options of `quad_mesh_structure optimize`, shared by the command-line tool and the Python
// module: one table of names, kinds and checks, so that `--max-size-growth 2` and
// `optimize(V, F, max_size_growth=2)` are the same run with the same error messages.
#ifndef QMS_TOOLS_OPTIMIZE_OPTIONS_H
#define QMS_TOOLS_OPTIMIZE_OPTIONS_H

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/optimize_base_complex.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>

#include <CGAL/Polygon_mesh_processing/detect_features.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace qms_tools {

namespace QMS = CGAL::Quad_mesh_structure;
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef Mesh::Property_map<Mesh::Edge_index, bool> Edge_flags;

// A wrong option value: the CLI names it and exits with 64 (EX_USAGE); pybind11 turns an
// invalid_argument into Python's ValueError.
struct Usage_error : std::invalid_argument { using std::invalid_argument::invalid_argument; };

// Every option of `optimize` that changes the result, with the CLI's defaults.
struct Optimize_options
{
  bool repair = false;
  std::optional<double> feature_angle;
  bool allow_singularity_merges = false;
  unsigned smoothing_iterations = 2;
  unsigned seed = 0;
  std::size_t max_operations = (std::numeric_limits<std::size_t>::max)();
  double face_loss_weight = 0.0;
  std::optional<std::size_t> min_faces;
  std::optional<unsigned> threads; // none: the cores of this machine
  bool no_coarsening = false;
  bool unbounded = false;
  double max_size_growth = 4.0;
  double max_hausdorff = 0.01;
  std::optional<double> min_face_ratio;
  unsigned starts = 1;
  double time_limit = std::numeric_limits<double>::infinity();
  bool collapse_quad_loops = false;
};

// A value as given on the command line or by Python, before it is stored.
struct Option_value
{
  bool flag = false;
  unsigned long long count = 0;
  double number = 0;
};

enum class Option_kind { flag, count, number };

struct Option_spec
{
  const char* name; // the CLI's spelling without "--"; Python's with '_' for '-'
  Option_kind kind;
  const char* help;
  std::function<void(Optimize_options&, const Option_value&)> set;
};

// The table both front ends read; `optimize`'s usage and the Python docstring come from it.
inline const std::vector<Option_spec>& optimize_option_specs()
{
  typedef Optimize_options O;
  typedef Option_value V;
  static const std::vector<Option_spec> specs = {
    {"repair", Option_kind::flag, "orient flipped faces and drop isolated vertices instead of rejecting the mesh",
     [](O& o, const V& v) { o.repair = v.flag; }},
    {"feature-angle", Option_kind::number, "edges whose dihedral angle exceeds this many degrees are features (never shifted nor merged)",
     [](O& o, const V& v) { o.feature_angle = v.number; }},
    {"allow-singularity-merges", Option_kind::flag, "let operators merge singular vertices",
     [](O& o, const V& v) { o.allow_singularity_merges = v.flag; }},
    {"collapse-quad-loops", Option_kind::flag,
     "after helix removal, collapse the quad loops that lower the patch count within the bounds (merging no singular vertex, collapsing no feature edge)",
     [](O& o, const V& v) { o.collapse_quad_loops = v.flag; }},
    {"smoothing-iterations", Option_kind::count, "tangential smoothing iterations after each operator (default 2)",
     [](O& o, const V& v) { o.smoothing_iterations = unsigned(v.count); }},
    {"seed", Option_kind::count, "random seed (default 0)",
     [](O& o, const V& v) { o.seed = unsigned(v.count); }},
    {"max-operations", Option_kind::count, "stop after this many GP-operators (default: no limit)",
     [](O& o, const V& v) { o.max_operations = std::size_t(v.count); }},
    {"face-loss-weight", Option_kind::number, "weight of lost quads against removed patches (default 0)",
     [](O& o, const V& v) { o.face_loss_weight = v.number; }},
    {"min-faces", Option_kind::count, "keep at least this many quads (instead of the minimum face ratio)",
     [](O& o, const V& v) { o.min_faces = std::size_t(v.count); }},
    {"threads", Option_kind::count, "threads (default: the cores of this machine); the result is the same with any number",
     [](O& o, const V& v) { o.threads = unsigned(v.count); }},
    {"no-coarsening", Option_kind::flag, "optimize a uniform refinement as it is instead of on the mesh it refines",
     [](O& o, const V& v) { o.no_coarsening = v.flag; }},
    {"unbounded", Option_kind::flag, "turn the fidelity bounds off",
     [](O& o, const V& v) { o.unbounded = v.flag; }},
    {"max-size-growth", Option_kind::number, "largest growth of a quad's size (default 4)",
     [](O& o, const V& v) { o.max_size_growth = v.number; }},
    {"max-hausdorff", Option_kind::number, "largest distance to the input, a fraction of its diagonal (default 0.01)",
     [](O& o, const V& v) { o.max_hausdorff = v.number; }},
    {"min-face-ratio", Option_kind::number, "keep at least this fraction of the quads (default 0.7)",
     [](O& o, const V& v) { o.min_face_ratio = v.number; }},
    {"starts", Option_kind::count, "independent greedy runs, the best one kept (default 1)",
     [](O& o, const V& v) { o.starts = unsigned(v.count); }},
    {"time-limit", Option_kind::number, "stop the search after this many seconds with the best state so far (default: none)",
     [](O& o, const V& v) { o.time_limit = v.number; }},
  };
  return specs;
}

// The CLI's conversions of a value (CLI11's own would read "010" as eight and accept "inf").
inline double parse_double(const std::string& s, const std::string& what)
{
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if(s.empty() || *end != '\0' || !std::isfinite(d))
    throw Usage_error(what + " must be a number, got '" + s + "'");
  return d;
}

inline unsigned long parse_count(const std::string& s, const std::string& what)
{
  char* end = nullptr;
  const unsigned long v = std::strtoul(s.c_str(), &end, 10);
  if(s.empty() || *end != '\0' || s[0] == '-')
    throw Usage_error(what + " must be a non-negative integer, got '" + s + "'");
  return v;
}

inline void check_feature_angle(const std::optional<double>& angle, const std::string& what)
{
  if(angle && !(*angle > 0 && *angle < 180)) throw Usage_error(what + " must lie in (0, 180)");
}

// The checks the parsers cannot make on one value alone; `what` spells an option's name
// ("--threads" for the CLI, "threads" for Python).
inline void check_optimize_options(const Optimize_options& o,
                                   const std::function<std::string(const char*)>& what)
{
  check_feature_angle(o.feature_angle, what("feature-angle"));
  if(o.starts == 0) throw Usage_error(what("starts") + " takes a positive number");
  if(!o.min_faces && o.min_face_ratio && !(*o.min_face_ratio >= 0 && *o.min_face_ratio <= 1))
    throw Usage_error(what("min-face-ratio") + " takes a number in [0, 1]");
  if(!(o.max_size_growth > 0)) throw Usage_error(what("max-size-growth") + " takes a positive number");
  if(!(o.max_hausdorff >= 0)) throw Usage_error(what("max-hausdorff") + " takes a number >= 0");
  if(o.threads && *o.threads == 0) throw Usage_error(what("threads") + " takes a positive number");
  if(!(o.time_limit >= 0)) throw Usage_error(what("time-limit") + " takes a number of seconds >= 0");
}

// Feature edges from the dihedral angle, or none: the map `optimize_base_complex()` and the
// statistics take.
inline Edge_flags add_feature_map(Mesh& m, const std::optional<double>& angle)
{
  auto efm = m.add_property_map<Mesh::Edge_index, bool>("e:is_feature", false).first;
  if(angle) {
    check_feature_angle(angle, "the feature angle");
    CGAL::Polygon_mesh_processing::detect_sharp_edges(m, *angle, efm);
  }
  return efm;
}

struct Optimize_result
{
  QMS::Base_complex_optimization_report report;
  double hausdorff_relative = 0;
  QMS::Scaled_jacobian_statistics jacobian;
};

// The options turned into the library's named parameters: `optimize_base_complex()` on `m`.
template <class Visitor>
Optimize_result run_optimize(Mesh& m, Edge_flags efm, const Optimize_options& o, Visitor& visitor)
{
  // min_faces replaces the ratio (the library takes the larger of the two when both are given).
  const double min_ratio = o.min_faces ? 0.0 : o.min_face_ratio ? *o.min_face_ratio : 0.7;
  const unsigned threads = o.threads ? *o.threads : (std::max)(1u, std::thread::hardware_concurrency());
  Optimize_result r;
  r.report = QMS::optimize_base_complex(m,
    QMS::parameters::edge_is_feature_map(efm,
    QMS::parameters::allow_singularity_merges(o.allow_singularity_merges,
    QMS::parameters::collapse_quad_loops(o.collapse_quad_loops,
    QMS::parameters::number_of_smoothing_iterations(o.smoothing_iterations,
    QMS::parameters::maximum_number_of_operations(o.max_operations,
    QMS::parameters::face_loss_weight(o.face_loss_weight,
    QMS::parameters::minimum_number_of_faces(o.min_faces ? *o.min_faces : std::size_t(0),
    QMS::parameters::number_of_threads(threads,
    QMS::parameters::coarsen_uniform_refinements(!o.no_coarsening,
    QMS::parameters::respect_fidelity_bounds(!o.unbounded,
    QMS::parameters::minimum_face_ratio(min_ratio,
    QMS::parameters::maximum_size_growth(o.max_size_growth,
    QMS::parameters::maximum_hausdorff_distance(o.max_hausdorff,
    QMS::parameters::number_of_starts(o.starts,
    QMS::parameters::time_limit(o.time_limit,
    CGAL::parameters::random_seed(o.seed).visitor(std::ref(visitor))))))))))))))))));
  r.hausdorff_relative = r.report.output_fidelity.hausdorff_relative;
  r.jacobian = QMS::scaled_jacobian_statistics(m);
  return r;
}

} // namespace qms_tools

#endif
