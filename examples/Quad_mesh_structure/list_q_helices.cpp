// Detect the minimal q-helices of a quad mesh (Bommes et al. 2011, Section 2.4), list them
// and write them as polylines.
//
//   list_q_helices [MESH.off|obj|ply] [HELICES.polylines.txt]
//
// Without MESH it runs on two generated meshes whose helices are known by construction: a
// 12 x 8 torus glued with a shift of 2 rows (two interleaved pitch-2 helices, turn 12,
// length 48) and the 8-per-side cube whose side band is glued rotated by one quad (the
// paper's Figure 1(b): four long pitch-2 helices of turn 32). The polylines go to
// HELICES (default: q_helices.polylines.txt in the working directory).
// Exit status: 0 if the helices are the expected ones (or, for a file, could be listed),
// 1 otherwise, 2 if the file cannot be read or written.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <CGAL/Quad_mesh_structure/dual_parametric_lines.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/q_helices.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
namespace QMS = CGAL::Quad_mesh_structure;

namespace {

// Lists the helices of `m` and appends their polylines to `out`; returns the detection.
QMS::Q_helix_detection_result<Mesh> list(const std::string& name, const Mesh& m, std::ostream& out)
{
  // The dual parametric lines are traced once; the detection reads them (both can be
  // reused, e.g. to look up the line a helix lies on).
  const QMS::Dual_parametric_lines<Mesh> lines(m);
  const QMS::Q_helix_detection_result<Mesh> r = QMS::detect_q_helices(lines);
  std::cout << name << ": " << m.number_of_faces() << " quads, " << lines.number_of_undirected_lines()
            << " dual lines (" << r.number_of_closed_dual_lines << " closed), "
            << r.helices.size() << " minimal q-helices, " << r.pitch_zero_loops.size() << " pitch-0 loops\n";
  std::size_t listed = 0;
  for(const auto& h : r.helices) {
    if(listed++ == 12) { std::cout << "    ...\n"; break; }
    // pitch: side steps equivalent to `turn_length` steps along the line; the winding
    // number says how often the helix turns (length / turn_length).
    std::cout << "    pitch " << h.pitch << "  turn " << h.turn_length << "  length " << h.length
              << "  windings " << h.winding_number << "  (line " << h.line << ", "
              << (lines.line(h.line).closed ? "closed" : "open") << ")\n";
  }
  for(const auto& p : r.pitch_histogram())
    std::cout << "    pitch " << p.first << ": " << p.second << " helices\n";
  // One polyline per helix through the centroids of the faces it visits (CGAL's
  // .polylines.txt format, readable by the CGAL Lab / Polyhedron demo).
  QMS::write_q_helices_polylines(out, m, r.helices);
  return r;
}

} // namespace

int main(int argc, char** argv)
{
  const std::string out_file = argc > 2 ? argv[2] : "q_helices.polylines.txt";
  std::ofstream out(out_file);
  if(!out) {
    std::cerr << "cannot write " << out_file << "\n";
    return 2;
  }

  if(argc > 1) {
    Mesh m;
    const QMS::Mesh_check check = QMS::read_quad_mesh(argv[1], m);
    if(!check) {
      std::cerr << argv[1] << ": " << check.message << "\n";
      return 2;
    }
    list(argv[1], m, out);
    std::cout << "polylines written to " << out_file << "\n";
    return out ? 0 : 2;
  }

  bool ok = true;
  {
    // The torus glued with a shift of 2 rows: its 8 rings around the tube become two
    // interleaved helices of pitch 2 (each winds 4 times); the 12 rings the other way stay
    // pitch-0 loops.
    Mesh m;
    QMS::make_quad_torus(12, 8, m, 2);
    const auto r = list("torus 12x8, shift 2", m, out);
    ok = ok && r.helices.size() == 2 && r.pitch_zero_loops.size() == 12;
    for(const auto& h : r.helices)
      ok = ok && h.pitch == 2 && h.turn_length == 12 && h.length == 48;
  }
  {
    // The paper's Figure 1(b): the vertical quad loops of the cube become one helical
    // poly-chord; the cube corners cut it into runs, four of which are long pitch-2 helices.
    Mesh m;
    QMS::make_quad_cube(8, m, 1);
    const auto r = list("cube 8, band shift 1", m, out);
    std::size_t long_pitch2 = 0;
    for(const auto& h : r.helices)
      long_pitch2 += (std::abs(h.pitch) == 2 && h.turn_length == 32 && h.winding_number >= 4.) ? 1 : 0;
    ok = ok && long_pitch2 == 4 && r.pitch_zero_loops.size() == 8;
  }
  {
    // A regular torus has no helix at all.
    Mesh m;
    QMS::make_quad_torus(12, 8, m);
    ok = ok && list("torus 12x8, regular", m, out).helices.empty();
  }
  out.close();
  std::cout << "polylines written to " << out_file << "\n" << (ok ? "OK" : "WRONG") << "\n";
  return ok && out ? 0 : 1;
}
