// base_complex_figure: turns the patch-coloured PLY that
//   quad_mesh_structure base-complex MESH OUT.off --patches PATCHES.ply
// writes into one legacy VTK polydata file that f3d 1.3 renders in a single pass:
//   - the quads with their patch colour (cell array "rgb", direct scalars),
//   - every edge of the base complex (separatrices, boundary, and every edge between two
//     faces of different colour, i.e. feature cuts from --feature-angle) as a thick dark tube,
//   - optionally every other mesh edge as a thin grey tube, so the quads stay visible.
// Tubes are real geometry (square prisms lying on the surface), not GL lines, so their
// width does not depend on the renderer or the resolution.
//
// usage: base_complex_figure PATCHES.ply OUT.vtk [--line-width F] [--mesh-line-width F]
//   widths are fractions of the bounding-box diagonal (defaults 0.004 and 0.0012; 0 disables
//   a kind of line), capped at 0.25 and 0.06 of the mean edge length so that lines never
//   hide the quads of a dense mesh
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/base_complex.h>

#include <CGAL/IO/Color.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef K::Vector_3 Vector;
typedef CGAL::Surface_mesh<Point> Mesh;
namespace QMS = CGAL::Quad_mesh_structure;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

struct Vtk
{
  std::vector<Point> points;
  std::vector<std::vector<std::size_t> > cells;
  std::vector<std::array<double, 3> > colors;

  void quad(std::size_t a, std::size_t b, std::size_t c, std::size_t d, const std::array<double, 3>& rgb)
  {
    cells.push_back({a, b, c, d});
    colors.push_back(rgb);
  }

  // A square prism of half-width r along [p, q], lifted by r along n (sits on the surface),
  // extended by r at both ends so that consecutive tubes close their joints.
  void tube(const Point& p, const Point& q, Vector n, double r, const std::array<double, 3>& rgb)
  {
    Vector d = q - p;
    const double len = std::sqrt(d.squared_length());
    if(len <= 0) return;
    d = d / len;
    Vector s = CGAL::cross_product(n, d);
    const double sl = std::sqrt(s.squared_length());
    if(sl < 1e-12) return;
    s = s / sl;
    n = CGAL::cross_product(d, s);
    const Point a = p - r * d + r * n, b = q + r * d + r * n;
    const std::size_t o = points.size();
    const Vector corner[4] = {r * s + r * n, -r * s + r * n, -r * s - r * n, r * s - r * n};
    for(int k = 0; k < 4; ++k) points.push_back(a + corner[k]);
    for(int k = 0; k < 4; ++k) points.push_back(b + corner[k]);
    for(int k = 0; k < 4; ++k) {
      const int l = (k + 1) % 4;
      quad(o + k, o + l, o + 4 + l, o + 4 + k, rgb);
    }
    quad(o + 3, o + 2, o + 1, o + 0, rgb);
    quad(o + 4, o + 5, o + 6, o + 7, rgb);
  }

  bool write(const std::string& file) const
  {
    std::ofstream os(file);
    if(!os) return false;
    os.precision(9);
    os << "# vtk DataFile Version 3.0\nbase complex figure\nASCII\nDATASET POLYDATA\n";
    os << "POINTS " << points.size() << " double\n";
    for(const Point& p : points) os << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    std::size_t size = 0;
    for(const auto& c : cells) size += c.size() + 1;
    os << "POLYGONS " << cells.size() << ' ' << size << '\n';
    for(const auto& c : cells) {
      os << c.size();
      for(std::size_t v : c) os << ' ' << v;
      os << '\n';
    }
    os << "CELL_DATA " << cells.size() << "\nCOLOR_SCALARS rgb 3\n";
    os.precision(4);
    for(const auto& c : colors) os << c[0] << ' ' << c[1] << ' ' << c[2] << '\n';
    return bool(os);
  }
};

double parse_width(const char* s, const char* what)
{
  char* end = nullptr;
  const double d = std::strtod(s, &end);
  if(*end != '\0' || !(d >= 0) || d > 1) {
    std::cerr << "base_complex_figure: " << what << " must be a number in [0, 1]\n";
    std::exit(64);
  }
  return d;
}

} // namespace

int main(int argc, char** argv)
{
  if(argc < 3) {
    std::cerr << "usage: base_complex_figure PATCHES.ply OUT.vtk [--line-width F] [--mesh-line-width F]\n";
    return 64;
  }
  double line_width = 0.004, mesh_line_width = 0.0012;
  for(int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if(a == "--line-width" && i + 1 < argc) line_width = parse_width(argv[++i], "--line-width");
    else if(a == "--mesh-line-width" && i + 1 < argc) mesh_line_width = parse_width(argv[++i], "--mesh-line-width");
    else { std::cerr << "base_complex_figure: unknown argument " << a << "\n"; return 64; }
  }

  Mesh m;
  std::ifstream is(argv[1], std::ios::binary);
  if(!is || !CGAL::IO::read_PLY(is, m) || m.is_empty()) {
    std::cerr << "base_complex_figure: cannot read '" << argv[1] << "' as a PLY mesh\n";
    return 2;
  }
  auto fcolor = m.property_map<Mesh::Face_index, CGAL::IO::Color>("f:color");
  if(!fcolor.second) {
    std::cerr << "base_complex_figure: '" << argv[1] << "' has no face colours; write it with "
                 "quad_mesh_structure base-complex MESH OUT --patches PATCHES.ply\n";
    return 2;
  }

  // The base complex of the same mesh: separatrices and boundary edges from the library.
  auto sep = m.add_property_map<Mesh::Edge_index, bool>("e:sep", false).first;
  QMS::trace_separatrices(m, sep);

  auto vnormal = m.add_property_map<Mesh::Vertex_index, Vector>("v:n", CGAL::NULL_VECTOR).first;
  PMP::compute_vertex_normals(m, vnormal);
  double mean = 0;
  for(auto e : m.edges()) mean += std::sqrt(CGAL::squared_distance(m.point(m.vertex(e, 0)), m.point(m.vertex(e, 1))));
  mean /= double(m.number_of_edges());
  const CGAL::Bbox_3 box = CGAL::bbox_3(m.points().begin(), m.points().end());
  const double diag = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                CGAL::square(box.zmax() - box.zmin()));
  const double line_r = 0.5 * (std::min)(line_width * diag, 0.25 * mean);
  const double mesh_r = 0.5 * (std::min)(mesh_line_width * diag, 0.06 * mean);

  Vtk vtk;
  std::vector<std::size_t> vid(m.number_of_vertices());
  for(auto v : m.vertices()) {
    vid[v] = vtk.points.size();
    vtk.points.push_back(m.point(v));
  }
  for(auto f : m.faces()) {
    std::vector<std::size_t> c;
    for(auto v : vertices_around_face(m.halfedge(f), m)) c.push_back(vid[v]);
    const CGAL::IO::Color col = fcolor.first[f];
    vtk.cells.push_back(c);
    // Lightened towards white: the renderer's shading darkens them again.
    auto light = [](unsigned char c) { return 1. - 0.6 * (1. - c / 255.); };
    vtk.colors.push_back({light(col.red()), light(col.green()), light(col.blue())});
  }
  std::size_t nb_lines = 0;
  const std::array<double, 3> dark = {0.08, 0.06, 0.06}, grey = {0.35, 0.35, 0.35};
  for(auto e : m.edges()) {
    const auto h = m.halfedge(e);
    bool cut = sep[e];
    if(!cut && !m.is_border(e)) {
      const CGAL::IO::Color a = fcolor.first[m.face(h)], b = fcolor.first[m.face(m.opposite(h))];
      cut = a != b;
    }
    const auto p = m.source(h), q = m.target(h);
    const Vector n = vnormal[p] + vnormal[q];
    if(cut && line_width > 0) {
      vtk.tube(m.point(p), m.point(q), n, line_r, dark);
      ++nb_lines;
    } else if(!cut && mesh_line_width > 0) {
      vtk.tube(m.point(p), m.point(q), n, mesh_r, grey);
    }
  }
  if(!vtk.write(argv[2])) {
    std::cerr << "base_complex_figure: cannot write '" << argv[2] << "'\n";
    return 2;
  }
  std::cout << argv[2] << ": " << m.number_of_faces() << " quads, " << nb_lines
            << " base-complex edges drawn\n";
  return 0;
}
