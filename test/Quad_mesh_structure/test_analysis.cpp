// Quad-mesh analysis and the base complex (issue 2): generated meshes with known answers,
// every shared mesh against the independent tracer's reference table, bad input, the CLI.
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/base_complex.h>
#include <CGAL/Quad_mesh_structure/generators.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_quality.h>
#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>
#include <CGAL/Quad_mesh_structure/singular_vertices.h>

#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/compute_normal.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_test::Mesh;

namespace {

QMS::Quad_mesh_statistics stats(const Mesh& m) { return QMS::compute_quad_mesh_statistics(m); }

std::size_t layout_polygons(Mesh& m, std::size_t* skipped = nullptr)
{
  auto sep = m.add_property_map<Mesh::Edge_index, bool>("e:t_sep", false).first;
  auto pid = m.add_property_map<Mesh::Face_index, std::size_t>("f:t_pid", 0).first;
  QMS::compute_base_complex(m, sep, pid);
  std::vector<qms_test::K::Point_3> pts;
  std::vector<std::vector<std::size_t> > polys;
  const auto l = QMS::extract_base_complex_polygons(m, sep, pid, m.points(), pts, polys);
  if(skipped) *skipped = l.number_of_skipped_patches;
  m.remove_property_map(sep);
  m.remove_property_map(pid);
  return l.number_of_polygons;
}

std::filesystem::path temp_dir()
{
  // One folder per process: ctest -j runs the tests of this binary in parallel processes.
  auto d = std::filesystem::temp_directory_path() / ("qms_test_analysis_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

std::string write_file(const std::string& name, const std::string& content)
{
  const auto p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

} // namespace

TEST(Generated, SubdividedCubeHasEightSingularVerticesAndSixPatches)
{
  for(std::size_t n : {1, 2, 5, 8}) {
    Mesh m;
    QMS::make_quad_cube(n, m);
    const auto s = stats(m);
    EXPECT_EQ(s.faces, 6 * n * n);
    EXPECT_EQ(s.singular_vertices, 8u);
    EXPECT_EQ(s.valences.interior.at(3), 8u);
    EXPECT_EQ(s.euler_characteristic, 2);
    EXPECT_EQ(s.base_complex.number_of_patches, 6u) << "n = " << n;
    EXPECT_EQ(s.base_complex.number_of_base_complex_vertices, 8u);
    EXPECT_EQ(layout_polygons(m), 6u);
  }
}

TEST(Generated, RegularTorusIsOnePatchWithoutPolygon)
{
  Mesh m;
  QMS::make_quad_torus(12, 8, m);
  const auto s = stats(m);
  EXPECT_EQ(s.singular_vertices, 0u);
  EXPECT_EQ(s.euler_characteristic, 0);
  EXPECT_EQ(s.base_complex.number_of_patches, 1u);
  EXPECT_EQ(s.base_complex.number_of_separatrix_edges, 0u);
  std::size_t skipped = 0;
  EXPECT_EQ(layout_polygons(m, &skipped), 0u);
  EXPECT_EQ(skipped, 1u); // a torus is no disk: no coarse polygon
}

TEST(Generated, GridWithBoundaryIsOnePatchWithFourCorners)
{
  Mesh m;
  QMS::make_quad_grid(7, 4, m);
  const auto s = stats(m);
  EXPECT_EQ(s.faces, 28u);
  EXPECT_EQ(s.boundary_edges, 2u * (7 + 4));
  EXPECT_EQ(s.singular_vertices, 4u); // the corners: boundary valence 2
  EXPECT_EQ(s.valences.boundary.at(2), 4u);
  EXPECT_EQ(s.base_complex.number_of_patches, 1u);
  EXPECT_EQ(s.base_complex.number_of_base_complex_vertices, 4u);
  EXPECT_EQ(layout_polygons(m), 1u);
}

TEST(Generated, CubeWithShiftedSideBandHasManyPatches)
{
  // Figure 1(b): same singularities, same quads, a dense base complex.
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  const auto s = stats(m);
  EXPECT_EQ(s.faces, 384u);
  EXPECT_EQ(s.singular_vertices, 8u);
  EXPECT_EQ(s.valences.interior.at(3), 8u);
  EXPECT_EQ(s.base_complex.number_of_patches, 160u); // figure of the verified notes
  for(long shift : {2, 3, 4}) {
    Mesh c;
    QMS::make_quad_cube(8, c, shift);
    const auto t = stats(c);
    EXPECT_EQ(t.singular_vertices, 8u);
    EXPECT_GT(t.base_complex.number_of_patches, 6u) << "shift " << shift;
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(c));
  }
}

TEST(Generated, LayoutOfTheBaseComplexIsItsOwnBaseComplex)
{
  // The coarse mesh of a base complex is a quad mesh whose every patch is one quad.
  Mesh m;
  QMS::make_quad_cube(8, m, 1);
  auto sep = m.add_property_map<Mesh::Edge_index, bool>("e:s", false).first;
  auto pid = m.add_property_map<Mesh::Face_index, std::size_t>("f:p", 0).first;
  const auto bc = QMS::compute_base_complex(m, sep, pid);
  std::vector<qms_test::K::Point_3> pts;
  std::vector<std::vector<std::size_t> > polys;
  QMS::extract_base_complex_polygons(m, sep, pid, m.points(), pts, polys);
  Mesh coarse;
  ASSERT_TRUE(CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polys));
  CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, polys, coarse);
  const auto s = stats(coarse);
  EXPECT_TRUE(s.all_quads);
  EXPECT_EQ(s.faces, bc.number_of_patches);
  EXPECT_EQ(s.base_complex.number_of_patches, bc.number_of_patches);
  EXPECT_EQ(s.singular_vertices, 8u);
}

TEST(SharedMeshes, ReferenceTableIsReadable)
{
  const auto refs = qms_test::reference_figures();
  ASSERT_GE(refs.size(), 12u) << "cannot parse the reference table of " << qms_test::shared_mesh_path("README.md");
}

TEST(SharedMeshes, FiguresEqualTheIndependentTracer)
{
  const auto refs = qms_test::reference_figures();
  ASSERT_FALSE(refs.empty());
  for(const auto& r : refs) {
    SCOPED_TRACE(r.file);
    Mesh m;
    ASSERT_TRUE(qms_test::read_shared_mesh(r.file, m));
    const auto s = stats(m);
    EXPECT_TRUE(s.all_quads);
    EXPECT_EQ(s.vertices, r.vertices);
    EXPECT_EQ(s.faces, r.quads);
    EXPECT_EQ(s.boundary_edges, r.boundary_edges);
    EXPECT_EQ(s.euler_characteristic, r.euler_characteristic);
    EXPECT_EQ(s.singular_vertices, r.singular_vertices);
    EXPECT_EQ(s.valences.interior, r.interior_valences);
    EXPECT_EQ(s.base_complex.number_of_patches, r.patches);
    std::printf("  %-32s V %6zu  F %6zu  singular %4zu  patches %6zu (reference %zu)\n", r.file.c_str(),
                s.vertices, s.faces, s.singular_vertices, s.base_complex.number_of_patches, r.patches);
  }
}

TEST(SharedMeshes, FertilityIsThePapersInput)
{
  Mesh m;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", m));
  const auto s = stats(m);
  EXPECT_EQ(s.faces, 3357u);
  EXPECT_EQ(s.singular_vertices, 48u);
  EXPECT_EQ(s.base_complex.number_of_patches, 2271u);
}

// CGAL 5.5 samples inside triangles and on edges with its global default generator whatever
// the seed: before relative_Hausdorff_distance() seeded it, these three calls gave 0.0110,
// 0.0108 and 0.0114.
TEST(SharedMeshes, HausdorffDistanceIsDeterministicAndLeavesTheDefaultRandomAlone)
{
  Mesh a;
  ASSERT_TRUE(qms_test::read_shared_mesh("fertility_3357q.off", a));
  Mesh b = a;
  const double diag = CGAL::Quad_mesh_structure::bounding_box_diagonal(a);
  for(auto v : vertices(b)) { // along the normals, by up to 1 % of the diagonal
    const auto n = CGAL::Polygon_mesh_processing::compute_vertex_normal(v, a);
    b.point(v) = a.point(v) + (0.01 * diag * std::sin(0.37 * double(v.idx()))) * n;
  }
  CGAL::Random expected = CGAL::get_default_random();
  const double d0 = CGAL::Quad_mesh_structure::relative_Hausdorff_distance(a, b);
  EXPECT_EQ(CGAL::get_default_random().get_int(0, 1 << 30), expected.get_int(0, 1 << 30));
  EXPECT_EQ(CGAL::Quad_mesh_structure::relative_Hausdorff_distance(a, b), d0);
  EXPECT_EQ(CGAL::Quad_mesh_structure::relative_Hausdorff_distance(a, b), d0);
  EXPECT_GT(d0, 0.005);
  EXPECT_LT(d0, 0.0125); // (between the vertices, the triangulations differ)
}

TEST(SharedMeshes, FeatureEdgesOnlyAddPatchBorders)
{
  Mesh m;
  ASSERT_TRUE(qms_test::read_shared_mesh("fandisk_qex_897q.obj", m));
  // Features cut more: the count with features is never below the plain count.
  auto efm = m.add_property_map<Mesh::Edge_index, bool>("e:f", false).first;
  std::size_t n = 0;
  for(auto e : m.edges())
    if(n++ % 7 == 0) efm[e] = true;
  const auto s = QMS::compute_quad_mesh_statistics(m, QMS::parameters::edge_is_feature_map(efm));
  EXPECT_EQ(s.base_complex.number_of_patches, 330u);
  EXPECT_GT(s.base_complex_with_features.number_of_patches, s.base_complex.number_of_patches);
  EXPECT_GT(s.base_complex_with_features.number_of_feature_edges, 0u);
}

// --- bad input: each is rejected with its reason, and the mesh is left empty ----------------

struct Bad_input { const char* name; const char* content; QMS::Mesh_defect defect; };

void PrintTo(const Bad_input& b, std::ostream* os) { *os << b.name; }

class BadInput : public ::testing::TestWithParam<Bad_input> {};

TEST_P(BadInput, IsRejectedWithItsReason)
{
  const Bad_input& b = GetParam();
  const std::string path = write_file(b.name, b.content);
  Mesh m;
  const auto c = QMS::read_quad_mesh(path, m);
  EXPECT_FALSE(c);
  EXPECT_EQ(c.defect, b.defect) << c.message;
  EXPECT_FALSE(c.message.empty());
  EXPECT_EQ(m.number_of_faces(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
  Files, BadInput,
  ::testing::Values(
    Bad_input{"triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", QMS::Mesh_defect::non_quad_face},
    Bad_input{"mixed.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n4 0 1 2 3\n3 1 4 2\n",
              QMS::Mesh_defect::non_quad_face},
    // three quads on the edge 0-1
    Bad_input{"non_manifold_edge.off",
              "OFF\n8 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n1 -1 0\n0 -1 0\n1 0 1\n0 0 1\n"
              "4 0 1 2 3\n4 1 0 5 4\n4 0 1 6 7\n",
              QMS::Mesh_defect::non_manifold_edge},
    Bad_input{"truncated.off", "OFF\n6 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n4 0 1 4 3\n",
              QMS::Mesh_defect::unreadable_file},
    Bad_input{"flipped_neighbour.off", "OFF\n6 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n4 0 1 4 3\n4 1 4 5 2\n",
              QMS::Mesh_defect::inconsistent_orientation},
    // two quads touching at vertex 0 only: a bow tie
    Bad_input{"non_manifold_vertex.off",
              "OFF\n7 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 0 0\n-1 -1 0\n0 -1 0\n4 0 1 2 3\n4 0 4 5 6\n",
              QMS::Mesh_defect::non_manifold_vertex},
    Bad_input{"isolated_vertex.off", "OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n9 9 9\n4 0 1 2 3\n",
              QMS::Mesh_defect::isolated_vertex},
    Bad_input{"repeated_vertex.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 1 3\n",
              QMS::Mesh_defect::degenerate_face},
    Bad_input{"nan.off", "OFF\n4 1 0\n0 0 0\n1 nan 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
              QMS::Mesh_defect::unreadable_file},
    Bad_input{"garbage.off", "\x7f" "ELF\x01\x02\x03 garbage \xff\xfe bytes", QMS::Mesh_defect::unreadable_file},
    Bad_input{"garbage.obj", "\x89PNG\r\n\x1a\n\x00\x00 not a mesh", QMS::Mesh_defect::unreadable_file},
    Bad_input{"empty.off", "", QMS::Mesh_defect::unreadable_file},
    Bad_input{"no_faces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", QMS::Mesh_defect::empty_mesh},
    Bad_input{"unknown.xyz", "1 2 3\n", QMS::Mesh_defect::unreadable_file}));

TEST(BadInput, FlippedFaceIsRepairedOnRequest)
{
  const std::string path = write_file("flipped_repair.off",
    "OFF\n6 2 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n4 0 1 4 3\n4 1 4 5 2\n");
  Mesh m;
  EXPECT_FALSE(QMS::read_quad_mesh(path, m));
  const auto c = QMS::read_quad_mesh(path, m, QMS::parameters::repair_polygon_soup(true));
  EXPECT_TRUE(c) << c.message;
  EXPECT_EQ(m.number_of_faces(), 2u);
  EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m));
}

TEST(BadInput, MissingFile)
{
  Mesh m;
  const auto c = QMS::read_quad_mesh((temp_dir() / "does_not_exist.off").string(), m);
  EXPECT_EQ(c.defect, QMS::Mesh_defect::unreadable_file);
}

// --- the command-line tool, end to end ------------------------------------------------------

#ifdef QMS_CLI_PATH
namespace {

int run(const std::string& args, std::string* out = nullptr)
{
  const auto o = temp_dir() / "cli_out.txt";
  const std::string cmd = std::string("\"") + QMS_CLI_PATH + "\" " + args + " > \"" + o.string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  if(out) {
    std::ifstream in(o);
    std::stringstream ss;
    ss << in.rdbuf();
    *out = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

long json_number(const std::string& json, const std::string& key)
{
  std::smatch m;
  if(!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9]+)")))
    return -999999;
  return std::stol(m[1]);
}

} // namespace

TEST(CommandLine, StatsJsonAgreesWithTheReferenceTable)
{
  const auto refs = qms_test::reference_figures();
  ASSERT_FALSE(refs.empty());
  for(const auto& r : refs) {
    SCOPED_TRACE(r.file);
    std::string out;
    ASSERT_EQ(run("stats \"" + qms_test::shared_mesh_path(r.file) + "\" --json -", &out), 0) << out;
    EXPECT_EQ(json_number(out, "vertices"), long(r.vertices));
    EXPECT_EQ(json_number(out, "faces"), long(r.quads));
    EXPECT_EQ(json_number(out, "singular_vertices"), long(r.singular_vertices));
    EXPECT_EQ(json_number(out, "base_complex_patches"), long(r.patches));
    EXPECT_NE(out.find("\"all_quads\": true"), std::string::npos);
    for(const auto& kv : r.interior_valences)
      EXPECT_NE(out.find("\"" + std::to_string(kv.first) + "\": " + std::to_string(kv.second)), std::string::npos)
        << "valence " << kv.first;
  }
}

// The help lists every option optimize accepts (it is made from the option table; a
// hand-written list had fallen behind the bounds, --starts and --time-limit).
TEST(CommandLine, HelpListsEveryOptimizeOption)
{
  std::string out;
  ASSERT_EQ(run("--help", &out), 0);
  for(const char* option : {"--json", "--quiet", "--feature-angle", "--allow-singularity-merges", "--smoothing-iterations",
                            "--seed", "--max-operations", "--face-loss-weight", "--min-faces", "--threads",
                            "--no-coarsening", "--unbounded", "--max-size-growth", "--max-hausdorff",
                            "--min-face-ratio", "--starts", "--time-limit"})
    EXPECT_NE(out.find(option), std::string::npos) << option << " is missing from:\n" << out;
}

// `COMMAND --help` shows that command's usage and options, not another command's.
TEST(CommandLine, EveryCommandHasItsOwnHelp)
{
  const std::vector<std::pair<std::string, std::vector<std::string> > > commands = {
    {"stats", {"MESH", "--json", "--helices", "--feature-angle", "--repair"}},
    {"base-complex", {"MESH", "OUT", "--patches", "--feature-angle", "--repair"}},
    {"optimize", {"IN", "OUT", "--json", "--quiet", "--feature-angle", "--repair", "--allow-singularity-merges",
                  "--smoothing-iterations", "--seed", "--max-operations", "--face-loss-weight", "--min-faces",
                  "--threads", "--no-coarsening", "--unbounded", "--max-size-growth", "--max-hausdorff",
                  "--min-face-ratio", "--starts", "--time-limit"}},
    {"demo", {"--output-dir"}}};
  for(const auto& c : commands) {
    SCOPED_TRACE(c.first);
    std::string out;
    ASSERT_EQ(run(c.first + " --help", &out), 0) << out;
    EXPECT_NE(out.find("Usage: quad_mesh_structure " + c.first), std::string::npos) << out;
    for(const auto& word : c.second)
      EXPECT_NE(out.find(word), std::string::npos) << word << " is missing from:\n" << out;
    for(const auto& other : commands)
      if(other.first != c.first)
        EXPECT_EQ(out.find("Usage: quad_mesh_structure " + other.first), std::string::npos) << out;
    EXPECT_EQ(c.first == "stats", out.find("--helices") != std::string::npos) << "only stats has --helices";
  }
}

// An unknown flag, a missing value or a bad number is a usage error (64) naming the option,
// before any work: nothing is written.
TEST(CommandLine, UnknownFlagsAndBadValuesAreRefusedByName)
{
  const std::string duck = "\"" + qms_test::shared_mesh_path("duck_miq8_qex_267q.obj") + "\"";
  const auto out_mesh = temp_dir() / "refused_out.obj";
  std::filesystem::remove(out_mesh);
  const std::string out = "\"" + out_mesh.string() + "\"";
  const std::vector<std::pair<std::string, std::string> > cases = {
    {"stats " + duck + " --no-such-flag", "--no-such-flag"},
    {"base-complex " + duck + " " + out + " --no-such-flag", "--no-such-flag"},
    {"optimize " + duck + " " + out + " --no-such-flag", "--no-such-flag"},
    {"optimize " + duck + " " + out + " --helices h.txt", "--helices"}, // (stats's, not optimize's)
    {"demo --no-such-flag", "--no-such-flag"},
    {"--no-such-flag", "--no-such-flag"},
    {"frobnicate", "frobnicate"},
    {"optimize " + duck + " " + out + " --seed", "--seed"},
    {"optimize " + duck + " " + out + " --seed 1x", "--seed"},
    {"optimize " + duck + " " + out + " --seed -1", "--seed"},
    {"optimize " + duck + " " + out + " --max-hausdorff nan", "--max-hausdorff"},
    {"optimize " + duck + " " + out + " --starts 0", "--starts"},
    {"stats " + duck + " --feature-angle abc", "--feature-angle"},
    {"optimize " + duck, "OUT"}};
  for(const auto& c : cases) {
    SCOPED_TRACE(c.first);
    std::string text;
    EXPECT_EQ(run(c.first, &text), 64) << text;
    EXPECT_NE(text.find(c.second), std::string::npos) << text;
    EXPECT_FALSE(std::filesystem::exists(out_mesh));
  }
}

TEST(CommandLine, BadInputGivesOneClearLineAndNonZeroExit)
{
  const std::string tri = write_file("cli_triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  std::string out;
  EXPECT_EQ(run("stats \"" + tri + "\"", &out), 2);
  EXPECT_NE(out.find("not quads"), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
  EXPECT_EQ(run("stats \"" + (temp_dir() / "missing.off").string() + "\"", &out), 2);
  EXPECT_NE(out.find("cannot open"), std::string::npos) << out;
  EXPECT_NE(run("stats", &out), 0);
  EXPECT_NE(run("frobnicate", &out), 0);
}

TEST(CommandLine, BaseComplexWritesTheLayoutAndColouredPatches)
{
  const auto dir = temp_dir();
  const std::string layout = (dir / "fertility_layout.off").string(), ply = (dir / "fertility_patches.ply").string();
  std::string out;
  ASSERT_EQ(run("base-complex \"" + qms_test::shared_mesh_path("fertility_3357q.off") + "\" \"" + layout +
                "\" --patches \"" + ply + "\"", &out), 0) << out;
  std::vector<qms_test::K::Point_3> pts;
  std::vector<std::vector<std::size_t> > polys;
  ASSERT_TRUE(CGAL::IO::read_polygon_soup(layout, pts, polys));
  EXPECT_EQ(polys.size(), 2271u);
  Mesh coloured;
  std::ifstream in(ply);
  ASSERT_TRUE(CGAL::IO::read_PLY(in, coloured));
  EXPECT_EQ(coloured.number_of_faces(), 3357u);
  EXPECT_TRUE((coloured.property_map<Mesh::Face_index, CGAL::IO::Color>("f:color").second));
}

TEST(CommandLine, DemoRunsWithoutArgumentsAndItsOutputReadsBack)
{
  const auto dir = temp_dir() / "demo";
  std::filesystem::create_directories(dir);
  std::string out;
  ASSERT_EQ(run("demo --output-dir \"" + dir.string() + "\"", &out), 0) << out;
  ASSERT_EQ(run("stats \"" + (dir / "demo_cube_shift1.off").string() + "\" --json -", &out), 0) << out;
  EXPECT_EQ(json_number(out, "faces"), 384);
  EXPECT_EQ(json_number(out, "singular_vertices"), 8);
}
#endif
