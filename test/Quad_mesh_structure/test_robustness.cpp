// Robustness on bad input (issue 8): every file of the corpus in data/bad_input (made by
// scripts/make_bad_input_corpus.py) is read by the library and by the CLI, and must give the
// outcome its manifest.tsv row documents: "ok" and a valid mesh, or exactly the named
// Mesh_defect, an empty mesh and a one-line reason. No crash, assertion or hang (ctest's
// timeout and the per-file time limit below catch the latter).
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/quad_mesh_statistics.h>
#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace QMS = CGAL::Quad_mesh_structure;
using qms_test::Mesh;

namespace {

struct Row { std::string file, expected, why; };

std::string corpus_dir() { return std::string(QMS_TEST_DATA_DIR) + "/bad_input"; }

std::vector<Row> manifest()
{
  std::vector<Row> rows;
  std::ifstream in(corpus_dir() + "/manifest.tsv");
  std::string line;
  while(std::getline(in, line)) {
    if(line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    Row r;
    std::getline(ss, r.file, '\t');
    std::getline(ss, r.expected, '\t');
    std::getline(ss, r.why);
    rows.push_back(r);
  }
  return rows;
}

const std::vector<Row>& rows()
{
  static const std::vector<Row> r = manifest();
  return r;
}

const std::vector<QMS::Mesh_defect>& all_defects()
{
  static const std::vector<QMS::Mesh_defect> d = {
    QMS::Mesh_defect::none, QMS::Mesh_defect::unreadable_file, QMS::Mesh_defect::empty_mesh,
    QMS::Mesh_defect::non_finite_coordinate, QMS::Mesh_defect::index_out_of_range,
    QMS::Mesh_defect::degenerate_face, QMS::Mesh_defect::non_quad_face,
    QMS::Mesh_defect::non_manifold_edge, QMS::Mesh_defect::inconsistent_orientation,
    QMS::Mesh_defect::non_manifold_vertex, QMS::Mesh_defect::isolated_vertex,
    QMS::Mesh_defect::invalid_halfedge_structure};
  return d;
}

std::string expected_name(const std::string& e) { return e == "ok" ? "none" : e; }

} // namespace

TEST(BadInputCorpus, ManifestListsEveryFileAndOnlyKnownOutcomes)
{
  ASSERT_GE(rows().size(), 40u) << "manifest missing or short: " << corpus_dir() << "/manifest.tsv";
  std::set<std::string> listed, names;
  for(auto d : all_defects()) names.insert(QMS::to_string(d));
  for(const Row& r : rows()) {
    EXPECT_TRUE(listed.insert(r.file).second) << "listed twice: " << r.file;
    EXPECT_TRUE(names.count(expected_name(r.expected))) << r.file << ": unknown outcome " << r.expected;
    EXPECT_FALSE(r.why.empty()) << r.file;
    EXPECT_TRUE(std::filesystem::exists(corpus_dir() + "/" + r.file)) << r.file;
  }
  for(const auto& e : std::filesystem::directory_iterator(corpus_dir())) {
    const std::string f = e.path().filename().string();
    if(f != "manifest.tsv") EXPECT_TRUE(listed.count(f)) << "not in the manifest: " << f;
  }
}

TEST(BadInputCorpus, CoversEveryDefectAndEveryFormat)
{
  std::set<std::string> outcomes, extensions;
  for(const Row& r : rows()) {
    outcomes.insert(expected_name(r.expected));
    extensions.insert(std::filesystem::path(r.file).extension().string());
  }
  for(auto d : all_defects())
    if(d != QMS::Mesh_defect::invalid_halfedge_structure) // unreachable once the soup checks pass
      EXPECT_TRUE(outcomes.count(QMS::to_string(d))) << "no corpus file for " << QMS::to_string(d);
  for(const char* e : {".off", ".obj", ".ply"})
    EXPECT_TRUE(extensions.count(e)) << e;
}

class Corpus : public ::testing::TestWithParam<std::size_t> {};

TEST_P(Corpus, ReaderGivesTheDocumentedOutcome)
{
  ASSERT_LT(GetParam(), rows().size()) << "manifest missing or short";
  const Row& r = rows()[GetParam()];
  SCOPED_TRACE(r.file + " (" + r.why + ")");
  Mesh m;
  // Start from a non-empty mesh: a failed read must leave it empty, not half-filled.
  m.add_face(m.add_vertex(qms_test::K::Point_3(0, 0, 0)), m.add_vertex(qms_test::K::Point_3(1, 0, 0)),
             m.add_vertex(qms_test::K::Point_3(1, 1, 0)), m.add_vertex(qms_test::K::Point_3(0, 1, 0)));
  const auto t0 = std::chrono::steady_clock::now();
  QMS::Mesh_check c;
  EXPECT_NO_THROW(c = QMS::read_quad_mesh(corpus_dir() + "/" + r.file, m));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 10.0) << "reading took " << seconds << " s";
  EXPECT_EQ(QMS::to_string(c.defect), expected_name(r.expected)) << c.message;
  EXPECT_EQ(c.message.find('\n'), std::string::npos) << c.message;
  if(r.expected == "ok") {
    EXPECT_TRUE(c) << c.message;
    EXPECT_TRUE(c.message.empty());
    EXPECT_GT(m.number_of_faces(), 0u);
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m));
    EXPECT_TRUE(QMS::check_quad_mesh(m)) << QMS::check_quad_mesh(m).message;
    const auto s = QMS::compute_quad_mesh_statistics(m);
    EXPECT_TRUE(s.all_quads);
    EXPECT_GE(s.base_complex.number_of_patches, 1u);
  } else {
    EXPECT_FALSE(c);
    EXPECT_FALSE(c.message.empty());
    EXPECT_EQ(m.number_of_vertices(), 0u);
    EXPECT_EQ(m.number_of_faces(), 0u);
    EXPECT_EQ(m.number_of_edges(), 0u);
  }
}

TEST_P(Corpus, ReaderGivesTheSameOutcomeWithRepair)
{
  ASSERT_LT(GetParam(), rows().size());
  const Row& r = rows()[GetParam()];
  SCOPED_TRACE(r.file);
  Mesh m;
  QMS::Mesh_check c;
  EXPECT_NO_THROW(c = QMS::read_quad_mesh(corpus_dir() + "/" + r.file, m,
                                          QMS::parameters::repair_polygon_soup(true)));
  // Repair lets flipped faces and isolated vertices through; the rest is rejected the same way.
  const std::string e = expected_name(r.expected);
  if(e == "isolated_vertex" || (e == "inconsistent_orientation" && r.file.find("moebius") == std::string::npos)) {
    EXPECT_TRUE(c) << c.message;
    EXPECT_TRUE(CGAL::is_valid_polygon_mesh(m));
  } else if(e == "none") {
    EXPECT_TRUE(c) << c.message;
  } else {
    EXPECT_EQ(QMS::to_string(c.defect), e) << c.message;
    EXPECT_EQ(m.number_of_faces(), 0u);
  }
  // CGAL's own named parameter is the same one: a user passing it is not ignored.
  Mesh same;
  const QMS::Mesh_check cgal = QMS::read_quad_mesh(corpus_dir() + "/" + r.file, same,
                                                   CGAL::parameters::repair_polygon_soup(true));
  EXPECT_EQ(bool(cgal), bool(c));
  EXPECT_EQ(cgal.defect, c.defect);
  EXPECT_EQ(same.number_of_faces(), m.number_of_faces());
}

#ifdef QMS_CLI_PATH
namespace {

std::filesystem::path temp_dir()
{
  auto d = std::filesystem::temp_directory_path() / ("qms_test_robustness_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::filesystem::path& p)
{
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

TEST_P(Corpus, CommandLineExitsNonZeroWithOneLineForRejectedFiles)
{
  ASSERT_LT(GetParam(), rows().size());
  const Row& r = rows()[GetParam()];
  SCOPED_TRACE(r.file);
  const auto dir = temp_dir();
  const auto out = dir / (r.file + ".out"), err = dir / (r.file + ".err");
  const std::string cmd = std::string("timeout 60 \"") + QMS_CLI_PATH + "\" stats \"" + corpus_dir() + "/" +
                          r.file + "\" > \"" + out.string() + "\" 2> \"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << "the CLI died from a signal";
  const int rc = WEXITSTATUS(status);
  const std::string e = slurp(err);
  if(r.expected == "ok") {
    EXPECT_EQ(rc, 0) << e;
    EXPECT_TRUE(e.empty()) << e;
    EXPECT_FALSE(slurp(out).empty());
  } else {
    EXPECT_NE(rc, 0);
    EXPECT_NE(rc, 124) << "timed out";
    EXPECT_EQ(rc, 2) << "2 is the CLI's code for bad input; got " << rc << ": " << e;
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    EXPECT_EQ(e.back(), '\n');
    EXPECT_NE(e.find("[" + r.expected + "]"), std::string::npos) << e;
  }
  std::filesystem::remove(out);
  std::filesystem::remove(err);
}
#endif

INSTANTIATE_TEST_SUITE_P(BadInput, Corpus, ::testing::Range<std::size_t>(0, rows().empty() ? 1 : rows().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           std::string n = i.param < rows().size() ? rows()[i.param].file : "manifest_missing";
                           for(char& c : n)
                             if(!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// --- the reader's own guards, beyond the corpus ---------------------------------------------

namespace {

std::string write_temp(const std::string& name, const std::string& content)
{
  const auto d = std::filesystem::temp_directory_path() / ("qms_rob_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  const auto p = d / name;
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

} // namespace

TEST(ReaderGuards, AbsurdCountsAreRejectedQuicklyWhateverTheirSize)
{
  for(const std::string h : {"OFF\n2147483647 2147483647 0\n", "OFF\n1 2147483647 0\n0 0 0\n",
                             "OFF\n2147483647 0 0\n", "COFF 100000000 100000000 1\n"}) {
    Mesh m;
    const auto t0 = std::chrono::steady_clock::now();
    const auto c = QMS::read_quad_mesh(write_temp("absurd.off", h), m);
    EXPECT_EQ(c.defect, QMS::Mesh_defect::unreadable_file) << h;
    EXPECT_NE(c.message.find("truncated"), std::string::npos) << c.message;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
}

TEST(ReaderGuards, FileNameWithNewlineStillGivesOneLine)
{
  Mesh m;
  const auto c = QMS::read_quad_mesh("no\nsuch\nfile.off", m);
  EXPECT_EQ(c.defect, QMS::Mesh_defect::unreadable_file);
  EXPECT_EQ(c.message.find('\n'), std::string::npos) << c.message;
}

TEST(ReaderGuards, UppercaseExtensionIsAccepted)
{
  Mesh m;
  const auto c = QMS::read_quad_mesh(write_temp("quad.OFF", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"), m);
  EXPECT_TRUE(c) << c.message;
  EXPECT_EQ(m.number_of_faces(), 1u);
}

TEST(ReaderGuards, PlyCoordinateOfIntegerTypeIsRejectedNotDereferenced)
{
  // CGAL's PLY reader casts the x property to float/double without a check.
  Mesh m;
  const auto c = QMS::read_quad_mesh(write_temp("int_x.ply",
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty int x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"), m);
  EXPECT_EQ(c.defect, QMS::Mesh_defect::unreadable_file) << c.message;
  EXPECT_NE(c.message.find("'x'"), std::string::npos) << c.message;
}

TEST(ReaderGuards, EverySharedOffAndObjMeshStillReads)
{
  // The parsers replaced CGAL's for OFF and OBJ: every real mesh must still read.
  std::size_t n = 0;
  for(const auto& e : std::filesystem::directory_iterator(QMS_SHARED_MESHES_DIR)) {
    const std::string ext = e.path().extension().string();
    if(ext != ".off" && ext != ".obj" && ext != ".ply") continue;
    Mesh m;
    const auto c = QMS::read_quad_mesh(e.path().string(), m);
    EXPECT_TRUE(c) << e.path() << ": " << c.message;
    EXPECT_GT(m.number_of_faces(), 0u) << e.path();
    ++n;
  }
  EXPECT_GE(n, 10u) << "shared meshes missing: " << QMS_SHARED_MESHES_DIR;
}
