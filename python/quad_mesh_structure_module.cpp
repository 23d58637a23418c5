// The Python module `quad_mesh_structure`: the package's reader, statistics, base complex,
// q-helices and optimizer on numpy arrays. The options and the JSON reports are the
// command-line tool's (tools/optimize_options.h, tools/report_json.h), so a Python call and a
// CLI run with the same options give the same mesh and the same report.
#include "json_to_python.h"
#include "optimize_options.h"
#include "report_json.h"

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

namespace py = pybind11;
namespace QMS = CGAL::Quad_mesh_structure;
using qms_tools::K;
using qms_tools::Mesh;

namespace {

typedef std::vector<K::Point_3> Points;
typedef std::vector<std::vector<std::size_t> > Polygons;

std::string shape_text(const py::array& a)
{
  std::string s = "(";
  for(py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// V as points: a (n, 3) array of floats (any float width; read, never written).
Points points_from(py::handle V)
{
  py::array a = py::module_::import("numpy").attr("asarray")(V);
  if(a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error("V must have shape (n, 3), got " + shape_text(a));
  if(a.dtype().kind() != 'f')
    throw py::value_error("V must hold floating-point coordinates, got dtype " + dtype_text(a));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  auto r = d.unchecked<2>();
  Points points;
  points.reserve(std::size_t(r.shape(0)));
  for(py::ssize_t i = 0; i < r.shape(0); ++i) points.emplace_back(r(i, 0), r(i, 1), r(i, 2));
  return points;
}

// Indices as the package's soup check expects them: a negative one wraps around to a huge
// size_t, which the check reports as "(negative)".
template <class Int>
void rows_from(const py::array& a, Polygons& polygons)
{
  auto d = py::array_t<Int, py::array::c_style | py::array::forcecast>::ensure(a);
  auto r = d.template unchecked<2>();
  polygons.assign(std::size_t(r.shape(0)), std::vector<std::size_t>(std::size_t(r.shape(1))));
  for(py::ssize_t i = 0; i < r.shape(0); ++i)
    for(py::ssize_t k = 0; k < r.shape(1); ++k)
      polygons[std::size_t(i)][std::size_t(k)] = std::size_t(std::int64_t(r(i, k)));
}

// F as polygons: a (m, k) integer array, or a list of index lists of any lengths (a mesh with
// triangles, say), so that non-quad faces are reported by the package's check as for a file.
Polygons polygons_from(py::handle F)
{
  Polygons polygons;
  py::object numpy = py::module_::import("numpy");
  py::array a;
  bool ragged = false;
  try {
    a = numpy.attr("asarray")(F);
    ragged = a.dtype().kind() == 'O';
  } catch(py::error_already_set& e) {
    if(!e.matches(PyExc_ValueError)) throw; // numpy refuses ragged lists with ValueError
    ragged = true;
  }
  if(ragged) {
    if(!py::isinstance<py::sequence>(F))
      throw py::value_error("F must be an (m, 4) integer array or a list of index lists");
    for(py::handle row : F.cast<py::sequence>()) {
      py::array r = numpy.attr("asarray")(row);
      if(r.ndim() != 1 || (r.size() > 0 && r.dtype().kind() != 'i' && r.dtype().kind() != 'u'))
        throw py::value_error("F must be an (m, 4) integer array or a list of index lists");
      auto d = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(r);
      std::vector<std::size_t> face;
      for(py::ssize_t k = 0; k < d.size(); ++k) face.push_back(std::size_t(d.at(k)));
      polygons.push_back(std::move(face));
    }
    return polygons;
  }
  if(a.ndim() != 2)
    throw py::value_error("F must have shape (m, 4), got " + shape_text(a));
  const char kind = a.dtype().kind();
  if(kind == 'i')
    rows_from<std::int64_t>(a, polygons);
  else if(kind == 'u')
    rows_from<std::uint64_t>(a, polygons);
  else
    throw py::value_error("F must hold integer vertex indices, got dtype " + dtype_text(a));
  return polygons;
}

[[noreturn]] void raise_defect(const QMS::Mesh_check& c, const std::string& prefix = std::string())
{
  throw py::value_error(prefix + c.message + " [" + QMS::to_string(c.defect) + "]");
}

// The mesh of (V, F), or ValueError with the package's message for its first defect.
Mesh mesh_from(py::handle V, py::handle F, bool repair = false)
{
  Points points = points_from(V);
  Polygons polygons = polygons_from(F);
  Mesh m;
  QMS::Mesh_check c;
  {
    py::gil_scoped_release nogil;
    c = QMS::polygon_soup_to_quad_mesh(points, polygons, m, QMS::parameters::repair_polygon_soup(repair));
  }
  if(!c) raise_defect(c);
  return m;
}

// (V, F) of a mesh, vertices renumbered in their order (as the CLI's writers do).
py::tuple arrays_of(const Mesh& m)
{
  py::array_t<double> V({py::ssize_t(m.number_of_vertices()), py::ssize_t(3)});
  py::array_t<std::int64_t> F({py::ssize_t(m.number_of_faces()), py::ssize_t(4)});
  auto v = V.mutable_unchecked<2>();
  auto f = F.mutable_unchecked<2>();
  std::vector<std::int64_t> index(m.num_vertices(), -1);
  py::ssize_t i = 0;
  for(auto vd : m.vertices()) {
    index[std::size_t(vd)] = i;
    const auto& p = m.point(vd);
    v(i, 0) = p.x(); v(i, 1) = p.y(); v(i, 2) = p.z();
    ++i;
  }
  py::ssize_t j = 0;
  for(auto fd : m.faces()) {
    py::ssize_t k = 0;
    for(auto vd : CGAL::vertices_around_face(m.halfedge(fd), m)) {
      if(k == 4) throw std::logic_error("the optimized mesh has a face that is not a quad");
      f(j, k++) = index[std::size_t(vd)];
    }
    if(k != 4) throw std::logic_error("the optimized mesh has a face that is not a quad");
    ++j;
  }
  return py::make_tuple(V, F);
}

std::optional<double> feature_angle_from(py::handle angle)
{
  if(angle.is_none()) return std::nullopt;
  if(py::isinstance<py::bool_>(angle) || !(py::isinstance<py::int_>(angle) || py::isinstance<py::float_>(angle)))
    throw py::type_error("feature_angle must be a number or None");
  const std::optional<double> a = angle.cast<double>();
  qms_tools::check_feature_angle(a, "feature_angle");
  return a;
}

py::tuple read_mesh(const std::string& path, bool repair)
{
  Mesh m;
  QMS::Mesh_check c;
  {
    py::gil_scoped_release nogil;
    c = QMS::read_quad_mesh(path, m, QMS::parameters::repair_polygon_soup(repair));
  }
  if(!c) raise_defect(c, path + ": ");
  return arrays_of(m);
}

py::object stats(py::handle V, py::handle F, py::handle feature_angle)
{
  const auto angle = feature_angle_from(feature_angle);
  Mesh m = mesh_from(V, F);
  qms_tools::Json j;
  {
    py::gil_scoped_release nogil;
    auto efm = qms_tools::add_feature_map(m, angle);
    const auto s = QMS::compute_quad_mesh_statistics(m, QMS::parameters::edge_is_feature_map(efm));
    j = qms_tools::stats_report_json(s, QMS::detect_q_helices(m), bool(angle), false);
  }
  return qms_python::json_to_python(j);
}

// The base complex of the mesh (V, F), computed without the GIL; `use(m, efm, sep, pid)`
// reads it (features, separatrices, patch ids).
template <class Use>
void with_base_complex(py::handle V, py::handle F, py::handle feature_angle, const Use& use)
{
  const auto angle = feature_angle_from(feature_angle);
  Mesh m = mesh_from(V, F);
  py::gil_scoped_release nogil;
  auto efm = qms_tools::add_feature_map(m, angle);
  auto sep = m.add_property_map<Mesh::Edge_index, bool>("e:is_separatrix", false).first;
  auto pid = m.add_property_map<Mesh::Face_index, std::size_t>("f:patch_id", 0).first;
  QMS::compute_base_complex(m, sep, pid, QMS::parameters::edge_is_feature_map(efm));
  use(m, efm, sep, pid);
}

py::array_t<std::int64_t> base_complex(py::handle V, py::handle F, py::handle feature_angle)
{
  std::vector<std::int64_t> ids;
  with_base_complex(V, F, feature_angle, [&](const Mesh& m, const auto&, const auto&, const auto& pid) {
    for(auto f : m.faces()) ids.push_back(std::int64_t(pid[f])); // face f is row f of F
  });
  py::array_t<std::int64_t> out(py::ssize_t(ids.size()));
  std::copy(ids.begin(), ids.end(), out.mutable_data());
  return out;
}

py::array_t<std::int64_t> separatrix_edges(py::handle V, py::handle F, py::handle feature_angle)
{
  std::vector<std::int64_t> ends;
  with_base_complex(V, F, feature_angle, [&](const Mesh& m, const auto& efm, const auto& sep, const auto&) {
    for(auto e : m.edges())
      if(sep[e] || efm[e]) {
        ends.push_back(std::int64_t(std::size_t(m.vertex(e, 0))));
        ends.push_back(std::int64_t(std::size_t(m.vertex(e, 1))));
      }
  });
  py::array_t<std::int64_t> out({py::ssize_t(ends.size() / 2), py::ssize_t(2)});
  std::copy(ends.begin(), ends.end(), out.mutable_data());
  return out;
}

py::list q_helices(py::handle V, py::handle F)
{
  Mesh m = mesh_from(V, F);
  QMS::Q_helix_detection_result<Mesh> d;
  {
    py::gil_scoped_release nogil;
    d = QMS::detect_q_helices(m);
  }
  py::list list;
  for(const auto& h : d.helices) {
    py::array_t<std::int64_t> faces(py::ssize_t(h.dual_halfedges.size()));
    auto out = faces.mutable_unchecked<1>();
    for(std::size_t i = 0; i < h.dual_halfedges.size(); ++i)
      out(py::ssize_t(i)) = std::int64_t(std::size_t(m.face(h.dual_halfedges[i])));
    py::dict e;
    e["pitch"] = h.pitch;
    e["turn_length"] = h.turn_length;
    e["length"] = h.length;
    e["winding_number"] = h.winding_number;
    e["faces"] = faces;
    list.append(e);
  }
  return list;
}

std::string python_name(const char* cli_name)
{
  std::string s = cli_name;
  for(char& c : s) if(c == '-') c = '_';
  return s;
}

// The keyword arguments of optimize() through the CLI's option table: same names (with
// underscores), same checks; None leaves an option at its default.
qms_tools::Optimize_options options_from(const py::kwargs& kwargs)
{
  qms_tools::Optimize_options o;
  const auto& specs = qms_tools::optimize_option_specs();
  for(auto item : kwargs) {
    const std::string name = item.first.cast<std::string>();
    auto spec = std::find_if(specs.begin(), specs.end(), [&](const qms_tools::Option_spec& s) { return python_name(s.name) == name; });
    if(spec == specs.end())
      throw py::type_error("optimize() got an unexpected keyword argument '" + name + "'");
    py::handle v = item.second;
    if(v.is_none()) continue;
    qms_tools::Option_value value;
    const bool is_bool = py::isinstance<py::bool_>(v);
    switch(spec->kind) {
      case qms_tools::Option_kind::flag:
        if(!is_bool) throw py::type_error(name + " must be True or False");
        value.flag = v.cast<bool>();
        break;
      case qms_tools::Option_kind::count: {
        if(is_bool || !py::isinstance<py::int_>(v)) throw py::type_error(name + " must be an int");
        if(v.cast<py::int_>() < py::int_(0))
          throw py::value_error(name + " must be a non-negative integer, got " + py::str(v).cast<std::string>());
        try {
          value.count = v.cast<unsigned long long>();
        } catch(const py::cast_error&) {
          throw py::value_error(name + " is too large, got " + py::str(v).cast<std::string>());
        }
        break;
      }
      case qms_tools::Option_kind::number:
        if(is_bool || !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)))
          throw py::type_error(name + " must be a number");
        value.number = v.cast<double>();
        if(!std::isfinite(value.number))
          throw py::value_error(name + " must be a number, got " + py::str(v).cast<std::string>());
        break;
    }
    spec->set(o, value);
  }
  qms_tools::check_optimize_options(o, [](const char* n) { return python_name(n); });
  return o;
}

// The optimizer's visitor in Python: after each applied operator it takes the GIL, lets
// Ctrl-C through and calls `progress`; a false return asks the optimizer to stop.
struct Python_visitor : QMS::Base_complex_optimization_visitor_base
{
  py::object progress;
  std::size_t operations = 0;
  bool stop = false;

  static void check_signals()
  {
    py::gil_scoped_acquire gil;
    if(PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  template <class Helix>
  void on_helix_selected(const Helix&) { check_signals(); }
  template <class GPOperator>
  void on_operator_applied(const GPOperator&, const QMS::Base_complex_optimization_candidate& c)
  {
    ++operations;
    py::gil_scoped_acquire gil;
    if(PyErr_CheckSignals() != 0) throw py::error_already_set();
    if(!progress || progress.is_none()) return;
    py::object r = progress(operations, c.faces_before - c.removed_faces, c.patches_after);
    if(r.is_none()) return;
    const int truth = PyObject_IsTrue(r.ptr());
    if(truth < 0) throw py::error_already_set();
    if(truth == 0) stop = true;
  }
  bool stop_requested() const { return stop; }
};

py::tuple optimize(py::handle V, py::handle F, py::object progress, py::kwargs kwargs)
{
  const qms_tools::Optimize_options o = options_from(kwargs);
  if(!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("progress must be callable or None");
  Mesh m = mesh_from(V, F, o.repair);
  Python_visitor visitor;
  visitor.progress = progress;
  qms_tools::Optimize_result r;
  {
    py::gil_scoped_release nogil;
    auto efm = qms_tools::add_feature_map(m, o.feature_angle);
    r = qms_tools::run_optimize(m, efm, o, visitor);
    m.remove_property_map(efm);
  }
  py::tuple arrays = arrays_of(m);
  return py::make_tuple(arrays[0], arrays[1], qms_python::json_to_python(qms_tools::optimize_json(r, bool(o.feature_angle))));
}

std::string optimize_doc()
{
  std::string d =
    "optimize(V, F, progress=None, **options) -> (V2, F2, report)\n\n"
    "Optimizes the base complex of the quad mesh (V, F) (q-helix removal with GP-operators) and\n"
    "returns the new mesh, V2 float64 (n2, 3) and F2 int64 (m2, 4), with report, the dict that\n"
    "`quad_mesh_structure optimize --json` writes. The inputs are not modified. The options are\n"
    "the command-line tool's, with '_' for '-' (None: the default):\n\n";
  for(const auto& s : qms_tools::optimize_option_specs())
    d += "  " + python_name(s.name) +
         (s.kind == qms_tools::Option_kind::flag ? " (bool): " : s.kind == qms_tools::Option_kind::count ? " (int): " : " (float): ") +
         s.help + "\n";
  d += "\nprogress(operations, faces, patches) is called after every applied GP-operator, on the\n"
       "calling thread with the GIL held (the GIL is released while the optimizer works). If it\n"
       "returns False, the run stops at the next operator boundary and returns its best state;\n"
       "if it raises, optimize() raises that exception. Ctrl-C interrupts the run (KeyboardInterrupt).\n"
       "Raises ValueError for a mesh with a defect (with the package's message) or a bad option value,\n"
       "TypeError for an unknown option or an option of the wrong type.";
  return d;
}

} // namespace

PYBIND11_MODULE(quad_mesh_structure, m)
{
  m.doc() =
    "Global structure of all-quad meshes: base complex, q-helices and their removal with\n"
    "GP-operators (Bommes et al. 2011), on numpy arrays.\n\n"
    "A mesh is a pair (V, F): V a float (n, 3) array of vertex positions, F an integer (m, 4)\n"
    "array of counter-clockwise quads (or a list of index lists; non-quads are reported).\n"
    "Meshes with a defect (non-quad faces, non-manifold edges or vertices, NaN, wrong shapes or\n"
    "dtypes) raise ValueError with the package's message; arrays passed in are never modified.\n\n"
    "    import quad_mesh_structure as q\n"
    "    V, F = q.read_mesh('fertility_3357q.off')\n"
    "    q.stats(V, F)['base_complex_patches']\n"
    "    V2, F2, report = q.optimize(V, F, seed=0)\n";
  m.attr("__version__") = QMS_VERSION;
  // The option names optimize() takes, from the table the CLI reads (the tests check the stubs).
  py::list names;
  for(const auto& spec : qms_tools::optimize_option_specs()) names.append(python_name(spec.name));
  m.attr("OPTIMIZE_OPTIONS") = py::tuple(names);

  m.def("read_mesh", &read_mesh, py::arg("path"), py::arg("repair") = false,
        "read_mesh(path, repair=False) -> (V, F)\n\n"
        "Reads an all-quad OFF, OBJ or PLY file with the package's reader: V float64 (n, 3), F int64\n"
        "(m, 4). repair orients flipped faces and drops isolated vertices instead of rejecting them.\n"
        "Raises ValueError 'PATH: message [defect]' for a file the reader refuses.");
  m.def("stats", &stats, py::arg("V"), py::arg("F"), py::arg("feature_angle") = py::none(),
        "stats(V, F, feature_angle=None) -> dict\n\n"
        "The figures of `quad_mesh_structure stats --json`: counts, valence histograms (keys are\n"
        "valences as strings, as in the JSON), base-complex patches, separatrix edges, q-helices and\n"
        "pitch-0 loops; with feature_angle (degrees), also feature_edges and\n"
        "base_complex_patches_with_features.");
  m.def("base_complex", &base_complex, py::arg("V"), py::arg("F"), py::arg("feature_angle") = py::none(),
        "base_complex(V, F, feature_angle=None) -> int64 array (m,)\n\n"
        "The base-complex patch of every face (row of F), ids 0..patches-1; with feature_angle the\n"
        "feature edges are extra patch borders (as for `quad_mesh_structure base-complex`).");
  m.def("separatrix_edges", &separatrix_edges, py::arg("V"), py::arg("F"), py::arg("feature_angle") = py::none(),
        "separatrix_edges(V, F, feature_angle=None) -> int64 array (k, 2)\n\n"
        "The edges on the base complex's patch borders (separatrices, and feature edges with\n"
        "feature_angle), as pairs of vertex indices.");
  m.def("q_helices", &q_helices, py::arg("V"), py::arg("F"),
        "q_helices(V, F) -> list of dict\n\n"
        "The minimal q-helices: pitch (signed), turn_length, length, winding_number and faces (int64\n"
        "array of the face indices the helix walks through, in order).");
  m.def("optimize", &optimize, py::arg("V"), py::arg("F"), py::kw_only(), py::arg("progress") = py::none(),
        optimize_doc().c_str());
}
