// The command-line tool's writes and stops (issue 30), run as a user would: a write that fails
// (a full disk, provoked by the tool's test-only QMS_TEST_FAIL_WRITE_AFTER_BYTES, since CI runs
// as root and cannot mount a small file system; a missing directory; no permission) leaves no
// partial file and the old target as it was, exits non-zero and names the file and the reason
// on the last line of stderr. An in-place optimize that fails while writing keeps its input.
// SIGINT / SIGTERM and --time-limit stop a long optimize with a valid output and the reason.
#include "qms_test_support.h"

#include <CGAL/Quad_mesh_structure/read_quad_mesh.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace QMS = CGAL::Quad_mesh_structure;
namespace fs = std::filesystem;
using qms_test::Mesh;

#ifdef QMS_CLI_PATH

namespace {

struct Cli_run
{
  bool exited = false;
  int code = -1;   // exit code if exited
  int signal = 0;  // the signal that ended it otherwise
  std::string out, err;
};

std::string read_file(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary) << text;
}

std::string last_line(const std::string& s)
{
  std::string t = s;
  while(!t.empty() && t.back() == '\n') t.pop_back();
  const auto nl = t.rfind('\n');
  return nl == std::string::npos ? t : t.substr(nl + 1);
}

std::set<std::string> entries(const std::string& dir)
{
  std::set<std::string> e;
  for(const auto& d : fs::directory_iterator(dir)) e.insert(d.path().filename().string());
  return e;
}

// A fresh directory for one test, removed at its end.
struct Scratch
{
  std::string dir;
  Scratch()
  {
    std::string t = (fs::temp_directory_path() / "qms_cli_safety_XXXXXX").string();
    std::vector<char> buf(t.begin(), t.end());
    buf.push_back('\0');
    if(!::mkdtemp(buf.data())) ADD_FAILURE() << "mkdtemp: " << std::strerror(errno);
    dir = buf.data();
  }
  ~Scratch()
  {
    std::error_code ec;
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir, ec);
  }
  std::string operator/(const std::string& name) const { return dir + "/" + name; }
};

// Starts the tool with `args`; stdout and stderr go to files (read by finish()).
struct Child
{
  pid_t pid = -1;
  std::string out_file, err_file;
};

Child start(const std::vector<std::string>& args, const std::string& io_prefix,
            const std::vector<std::pair<std::string, std::string> >& env = {})
{
  Child c;
  c.out_file = io_prefix + ".stdout";
  c.err_file = io_prefix + ".stderr";
  std::vector<std::string> argv_s{QMS_CLI_PATH};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  c.pid = ::fork();
  if(c.pid == 0) {
    const int o = ::open(c.out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(c.err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if(o < 0 || e < 0) ::_exit(120);
    ::dup2(o, 1);
    ::dup2(e, 2);
    for(const auto& kv : env) ::setenv(kv.first.c_str(), kv.second.c_str(), 1);
    std::vector<char*> argv;
    for(auto& s : argv_s) argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(121);
  }
  return c;
}

// Waits for the child (killed after `timeout_s`, which fails the test).
Cli_run finish(const Child& c, double timeout_s = 600)
{
  Cli_run r;
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for(;;) {
    const pid_t w = ::waitpid(c.pid, &status, WNOHANG);
    if(w == c.pid) break;
    if(w < 0) { ADD_FAILURE() << "waitpid: " << std::strerror(errno); return r; }
    if(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      ADD_FAILURE() << "the tool ran for more than " << timeout_s << " s";
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.exited = WIFEXITED(status);
  r.code = r.exited ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  r.out = read_file(c.out_file);
  r.err = read_file(c.err_file);
  ::unlink(c.out_file.c_str());
  ::unlink(c.err_file.c_str());
  return r;
}

Cli_run run_cli(const std::vector<std::string>& args, const std::string& io_prefix,
            const std::vector<std::pair<std::string, std::string> >& env = {})
{
  return finish(start(args, io_prefix, env));
}

std::vector<std::pair<std::string, std::string> > fail_after(std::size_t bytes)
{
  return {{"QMS_TEST_FAIL_WRITE_AFTER_BYTES", std::to_string(bytes)}};
}

std::string json_string(const std::string& json, const std::string& key)
{
  const std::string k = "\"" + key + "\": \"";
  const auto p = json.find(k);
  if(p == std::string::npos) return "(no " + key + ")";
  const auto e = json.find('"', p + k.size());
  return json.substr(p + k.size(), e - p - k.size());
}

::testing::AssertionResult valid_quad_mesh(const std::string& file)
{
  Mesh m;
  const QMS::Mesh_check c = QMS::read_quad_mesh(file, m);
  if(!c) return ::testing::AssertionFailure() << file << ": " << c.message;
  if(m.number_of_faces() == 0) return ::testing::AssertionFailure() << file << ": empty";
  return ::testing::AssertionSuccess() << m.number_of_faces() << " quads";
}

// The demo's shifted-band cube (384 quads), which optimize changes in a fraction of a second
// with the distance bound lifted (as the demo does).
std::string demo_cube(const Scratch& s)
{
  const std::string dir = s / "demo";
  const Cli_run r = run_cli({"demo", "--output-dir", dir}, s / "demo_run");
  EXPECT_EQ(r.code, 0) << r.err;
  return dir + "/demo_cube_shift1.off";
}

const std::string no_space = std::strerror(ENOSPC);

} // namespace

TEST(CommandLineSafeWrites, FailedMeshWriteKeepsTheOldTargetAndNamesTheFile)
{
  Scratch s;
  const std::string in = demo_cube(s);
  const std::string out = s / "out.obj", json = s / "out.json";
  write_text(out, "old mesh\n");
  write_text(json, "old json\n");
  const auto before = entries(s.dir);
  const Cli_run r = run_cli({"optimize", in, out, "--json", json, "--max-hausdorff", "1", "--quiet"}, s / "run",
                        fail_after(1000));
  EXPECT_TRUE(r.exited);
  EXPECT_EQ(r.code, 74) << r.err;
  EXPECT_EQ(read_file(out), "old mesh\n");
  EXPECT_EQ(read_file(json), "old json\n") << "nothing is written after a failed write";
  EXPECT_EQ(entries(s.dir), before) << "a temporary file was left behind";
  const std::string last = last_line(r.err);
  EXPECT_NE(last.find(out), std::string::npos) << last;
  EXPECT_NE(last.find(no_space), std::string::npos) << last;
}

TEST(CommandLineSafeWrites, EveryWriterFailsCleanly)
{
  // Every kind of file the tool writes, each made to fail in its turn: the stats JSON, the
  // helices, the layout, the patch PLY (after the layout was written whole), the demo's files.
  Scratch s;
  const std::string duck = qms_test::shared_mesh_path("duck_miq8_qex_267q.obj");
  // The sizes of a normal run, to make the patch PLY fail after the layout.
  {
    const Cli_run r = run_cli({"base-complex", duck, s / "l.off", "--patches", s / "p.ply"}, s / "sizes");
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const std::size_t layout_size = fs::file_size(s / "l.off"), patches_size = fs::file_size(s / "p.ply");
  ASSERT_LT(layout_size, patches_size);
  const std::string fresh_layout = read_file(s / "l.off");
  fs::remove(s / "l.off");
  fs::remove(s / "p.ply");
  struct Case
  {
    std::vector<std::string> args;
    std::string failing;      // the target that fails (it exists before, with old content)
    std::size_t fail_after;
  };
  const std::vector<Case> cases = {
    {{"stats", duck, "--json", s / "s.json"}, s / "s.json", 10},
    {{"stats", duck, "--helices", s / "h.polylines.txt"}, s / "h.polylines.txt", 10},
    {{"base-complex", duck, s / "l.obj"}, s / "l.obj", 10},
    {{"base-complex", duck, s / "l.off", "--patches", s / "p.ply"}, s / "p.ply", layout_size},
    {{"demo", "--output-dir", s / "d"}, s / "d/demo_cube_shift1.off", 10},
  };
  fs::create_directory(s / "d");
  for(const Case& c : cases) {
    SCOPED_TRACE(c.failing);
    write_text(c.failing, "old\n");
    const auto before = entries(s.dir);
    const auto before_d = entries(s / "d");
    const Cli_run r = run_cli(c.args, s / "run", fail_after(c.fail_after));
    EXPECT_EQ(r.code, 74) << r.err;
    EXPECT_EQ(read_file(c.failing), "old\n");
    const std::string last = last_line(r.err);
    EXPECT_NE(last.find("'" + c.failing + "'"), std::string::npos) << last;
    EXPECT_NE(last.find(no_space), std::string::npos) << last;
    auto after = entries(s.dir);
    if(c.failing == s / "p.ply") { // the layout before it was written whole
      EXPECT_EQ(read_file(s / "l.off"), fresh_layout);
      after.erase("l.off");
    }
    EXPECT_EQ(after, before) << "a temporary file was left behind";
    EXPECT_EQ(entries(s / "d"), before_d);
  }
}

TEST(CommandLineSafeWrites, InPlaceOptimizeFailingDuringItsWriteLeavesTheInputUnchanged)
{
  Scratch s;
  const std::string cube = demo_cube(s);
  const std::string m = s / "m.off";
  fs::copy_file(cube, m);
  const std::string original = read_file(m);
  const std::vector<std::string> args = {"optimize", m, m, "--max-hausdorff", "1", "--quiet"};
  const Cli_run failed = run_cli(args, s / "run", fail_after(4096));
  EXPECT_EQ(failed.code, 74) << failed.err;
  EXPECT_EQ(read_file(m), original) << "the input was damaged";
  EXPECT_EQ(entries(s.dir), (std::set<std::string>{"demo", "m.off"}));
  EXPECT_NE(last_line(failed.err).find(m), std::string::npos) << failed.err;
  // Without the failure: the input is replaced by the same result a separate output gets.
  const Cli_run separate = run_cli({"optimize", m, s / "separate.off", "--max-hausdorff", "1", "--quiet"}, s / "run");
  ASSERT_EQ(separate.code, 0) << separate.err;
  const Cli_run in_place = run_cli(args, s / "run");
  ASSERT_EQ(in_place.code, 0) << in_place.err;
  EXPECT_NE(read_file(m), original);
  EXPECT_EQ(read_file(m), read_file(s / "separate.off"));
  EXPECT_TRUE(valid_quad_mesh(m));
  EXPECT_EQ(entries(s.dir), (std::set<std::string>{"demo", "m.off", "separate.off"}));
}

TEST(CommandLineSafeWrites, MissingDirectoryFailsAtOnceAndNamesIt)
{
  Scratch s;
  const std::string duck = qms_test::shared_mesh_path("duck_miq8_qex_267q.obj");
  const std::string missing = std::strerror(ENOENT);
  for(const auto& args : std::vector<std::vector<std::string> >{
        {"optimize", duck, s / "no/out.obj"},
        {"optimize", duck, s / "out.obj", "--json", s / "no/out.json"},
        {"stats", duck, "--json", s / "no/s.json"},
        {"base-complex", duck, s / "no/l.off"}}) {
    const Cli_run r = run_cli(args, s / "run");
    EXPECT_EQ(r.code, 74) << r.err;
    const std::string last = last_line(r.err);
    EXPECT_NE(last.find(s / "no/"), std::string::npos) << last;
    EXPECT_NE(last.find(missing), std::string::npos) << last;
    EXPECT_EQ(entries(s.dir), std::set<std::string>{}) << "(optimize checks before its run and writes nothing)";
  }
}

TEST(CommandLineSafeWrites, UnknownOutputFormatIsNamed)
{
  Scratch s;
  const Cli_run r = run_cli({"optimize", qms_test::shared_mesh_path("duck_miq8_qex_267q.obj"), s / "out.stl"}, s / "run");
  EXPECT_EQ(r.code, 74) << r.err;
  EXPECT_NE(last_line(r.err).find(s / "out.stl"), std::string::npos) << r.err;
  EXPECT_EQ(entries(s.dir), std::set<std::string>{});
}

TEST(CommandLineSafeWrites, DirectoryWithoutWritePermission)
{
  if(::geteuid() == 0)
    GTEST_SKIP() << "running as root, which ignores directory permissions: the failure cannot be provoked";
  Scratch s;
  const std::string dir = s / "ro";
  fs::create_directory(dir);
  write_text(dir + "/out.json", "old\n");
  ::chmod(dir.c_str(), 0555);
  const Cli_run r = run_cli({"stats", qms_test::shared_mesh_path("duck_miq8_qex_267q.obj"), "--json", dir + "/out.json"},
                        s / "run");
  ::chmod(dir.c_str(), 0755);
  EXPECT_EQ(r.code, 74) << r.err;
  EXPECT_EQ(read_file(dir + "/out.json"), "old\n");
  EXPECT_NE(last_line(r.err).find(std::strerror(EACCES)), std::string::npos) << r.err;
  EXPECT_EQ(entries(dir), std::set<std::string>{"out.json"});
}

// The long run of the stop tests: dragon (23,157 quads) on one thread, whose whole
// optimization takes several seconds in Release, every round an operator boundary.
std::vector<std::string> long_optimize(const std::string& out, const std::string& json)
{
  return {"optimize", qms_test::shared_mesh_path("dragon_qex_23157q.obj"), out, "--json", json, "--threads", "1", "--quiet"};
}

class CommandLineStop : public ::testing::TestWithParam<int> {};

TEST_P(CommandLineStop, SignalWritesTheBestStateAndExitsWith128PlusIt)
{
  const int sig = GetParam();
  Scratch s;
  const std::string out = s / "out.obj", json = s / "out.json";
  ASSERT_TRUE(std::ifstream(qms_test::shared_mesh_path("dragon_qex_23157q.obj"))) << "shared mesh missing";
  const Child c = start(long_optimize(out, json), s / "run");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ::kill(c.pid, sig);
  const Cli_run r = finish(c);
  EXPECT_TRUE(r.exited) << "killed by signal " << r.signal;
  EXPECT_EQ(r.code, 128 + sig) << r.err;
  const std::string report = read_file(json);
  EXPECT_EQ(json_string(report, "stopped_by"), "interrupted") << "the run ended before the signal?";
  EXPECT_TRUE(valid_quad_mesh(out));
  EXPECT_EQ(entries(s.dir), (std::set<std::string>{"out.obj", "out.json"}));
  EXPECT_NE(r.err.find(sig == SIGINT ? "SIGINT" : "SIGTERM"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(IntAndTerm, CommandLineStop, ::testing::Values(int(SIGINT), int(SIGTERM)),
                         [](const ::testing::TestParamInfo<int>& i) { return i.param == SIGINT ? "SIGINT" : "SIGTERM"; });

TEST(CommandLineStopTwice, SecondSignalEndsWithoutWriting)
{
  Scratch s;
  const std::string out = s / "out.obj", json = s / "out.json";
  write_text(out, "old mesh\n");
  ASSERT_TRUE(std::ifstream(qms_test::shared_mesh_path("dragon_qex_23157q.obj"))) << "shared mesh missing";
  const Child c = start(long_optimize(out, json), s / "run");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ::kill(c.pid, SIGINT);
  // (Finishing dragon's stopped run, its smoothing, checks and statistics, takes far longer.)
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(c.pid, SIGINT);
  const Cli_run r = finish(c);
  EXPECT_TRUE(r.exited) << "killed by signal " << r.signal;
  EXPECT_EQ(r.code, 130);
  EXPECT_EQ(read_file(out), "old mesh\n");
  EXPECT_EQ(entries(s.dir), (std::set<std::string>{"out.obj"})) << "nothing written, no temporary file";
}

TEST(CommandLineTimeLimit, StopsTheSearchAndExitsZero)
{
  Scratch s;
  const std::string out = s / "out.obj", json = s / "out.json";
  auto args = long_optimize(out, json);
  args.push_back("--time-limit");
  args.push_back("1");
  const auto t0 = std::chrono::steady_clock::now();
  const Cli_run r = run_cli(args, s / "run");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_string(read_file(json), "stopped_by"), "time_limit");
  EXPECT_TRUE(valid_quad_mesh(out));
  EXPECT_EQ(entries(s.dir), (std::set<std::string>{"out.obj", "out.json"}));
  std::cout << "  dragon --time-limit 1: " << seconds << " s in all" << std::endl;
  // A bad value is a usage error, before any work.
  const Cli_run bad = run_cli({"optimize", qms_test::shared_mesh_path("duck_miq8_qex_267q.obj"), s / "x.obj",
                           "--time-limit", "-1"}, s / "run");
  EXPECT_EQ(bad.code, 64);
  EXPECT_FALSE(fs::exists(s / "x.obj"));
}

#endif // QMS_CLI_PATH
