// The command line against tests/bad_cases/*.yaml: `moldfill check FILE` must fail with the message
// that each file's first line announces (`# expect: <substring of stderr>`); and a few commands that
// must succeed.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the moldfill binary with the given arguments (each single-quoted for the shell).
Result run_moldfill(const std::vector<std::string>& args) {
  static int counter = 0;
  // fmt::format rather than string operator+: g++ 12 -O2 gives a false -Wrestrict on the latter
  const fs::path dir = fs::path(testing::TempDir()) / fmt::format("moldfill_cli_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path out = dir / fmt::format("out{}.txt", counter);
  const fs::path err = dir / fmt::format("err{}.txt", counter++);
  std::string cmd = fmt::format("'{}'", MOLDFILL_BINARY);
  for (const auto& a : args) cmd += fmt::format(" '{}'", a);
  cmd += fmt::format(" >'{}' 2>'{}'", out.string(), err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::vector<fs::path> bad_cases() {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(MOLDFILL_SOURCE_DIR) / "tests" / "bad_cases";
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

class BadCase : public testing::TestWithParam<fs::path> {};

/// The longest run of digits in s: numbers in messages are written shortest (%g), never as the
/// hundreds of digits of a %f.
std::size_t longest_digit_run(const std::string& s) {
  std::size_t best = 0, run = 0;
  for (const char c : s) {
    run = std::isdigit(static_cast<unsigned char>(c)) ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

}  // namespace

TEST_P(BadCase, CheckFailsWithTheExpectedMessage) {
  const fs::path file = GetParam();
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  ASSERT_EQ(first.rfind(tag, 0), 0u) << file << ": the first line must be '# expect: <message substring>'";
  const std::string expected = first.substr(tag.size());
  ASSERT_FALSE(expected.empty());
  const Result r = run_moldfill({"check", file.string()});
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(expected), std::string::npos) << "expected: " << expected << "\nstderr: " << r.err;
  EXPECT_LT(longest_digit_run(r.err), 20u) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Files, BadCase, testing::ValuesIn(bad_cases()),
                         [](const testing::TestParamInfo<fs::path>& info) {
                           std::string name = info.param.stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(BadCaseSet, HasAtLeastTwelveFiles) { EXPECT_GE(bad_cases().size(), 12u); }

TEST(CaseCli, CheckValidCasesExitsZeroAndPrintsTheResolvedCase) {
  const Result q = run_moldfill({"check", "quick"});
  EXPECT_EQ(q.exit_code, 0) << q.err;
  EXPECT_NE(q.out.find("name: quick"), std::string::npos) << q.out;
  // stderr holds at most warnings (legal but unwise settings), never an error
  EXPECT_EQ(q.err.find("error"), std::string::npos) << q.err;
  for (const auto& e : fs::directory_iterator(fs::path(MOLDFILL_SOURCE_DIR) / "cases")) {
    if (e.path().extension() != ".yaml") continue;
    const Result r = run_moldfill({"check", e.path().string()});
    EXPECT_EQ(r.exit_code, 0) << e.path() << ": " << r.err;
  }
}

TEST(CaseCli, CasesListsTheBuiltinCases) {
  const Result r = run_moldfill({"cases"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"quick", "paper-newtonian", "paper-carreau"})
    EXPECT_NE(r.out.find(std::string(name) + " "), std::string::npos) << name << "\n" << r.out;
}

TEST(CaseCli, CommandLineErrors) {
  EXPECT_NE(run_moldfill({}).exit_code, 0);
  EXPECT_NE(run_moldfill({"run", "quick", "--threads", "0"}).exit_code, 0);
  EXPECT_NE(run_moldfill({"check"}).exit_code, 0);
  EXPECT_NE(run_moldfill({"frobnicate"}).exit_code, 0);
  const Result bad_set = run_moldfill({"run", "--set", "mesh.nz=3", "quick"});
  EXPECT_NE(bad_set.exit_code, 0);
  EXPECT_NE(bad_set.err.find("error: builtin:quick: mesh.nz: unknown key"), std::string::npos) << bad_set.err;
  const Result missing = run_moldfill({"check", "no-such-case"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("error: 'no-such-case' is neither a built-in case"), std::string::npos)
      << missing.err;
  // analyze on a directory without a run: a clear error naming it, exit 1
  const Result no_analysis = run_moldfill({"analyze", "no/such/run"});
  EXPECT_EQ(no_analysis.exit_code, 1);
  EXPECT_NE(no_analysis.err.find("error: 'no/such/run' does not exist"), std::string::npos)
      << no_analysis.err;
  // a directory given as the case file: say so
  const fs::path dir = fs::path(testing::TempDir()) / fmt::format("moldfill_case_dir_{}", ::getpid());
  fs::create_directories(dir);
  for (const std::string& arg : {dir.string(), dir.string() + "/"}) {
    const Result r = run_moldfill({"check", arg});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("error: '" + arg + "' is a directory, not a case file"), std::string::npos) << r.err;
  }
  fs::remove_all(dir);
  // --set key= (an empty value) is refused, saying how to give an empty list or remove the key
  const fs::path no_dir = fs::path(testing::TempDir()) / fmt::format("moldfill_empty_set_{}", ::getpid());
  const Result empty = run_moldfill({"run", "quick", "-o", no_dir.string(), "--set", "time.end="});
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.err.find("time.end: --set needs a value"), std::string::npos) << empty.err;
  EXPECT_NE(empty.err.find("[]"), std::string::npos) << empty.err;
  EXPECT_NE(empty.err.find("=null"), std::string::npos) << empty.err;
  EXPECT_FALSE(fs::exists(no_dir));
  // figures on a directory without a run: a clear error, exit 1
  const Result no_run = run_moldfill({"figures", "no/such/run", "--compare", "out/y"});
  EXPECT_EQ(no_run.exit_code, 1);
  EXPECT_NE(no_run.err.find("no/such/run"), std::string::npos) << no_run.err;
}

// Parse errors of the command line are said as every other error: "error: moldfill COMMAND: ...",
// exit 1, an unknown option with the nearest of the command's options or the command that has it.
TEST(CaseCli, ParseErrorsNameTheCommandAndTheNearestOption) {
  const Result typo = run_moldfill({"run", "quick", "--restrat", "x"});
  EXPECT_EQ(typo.exit_code, 1);
  EXPECT_NE(typo.err.find("error: moldfill run: unknown option '--restrat'; did you mean --restart?"),
            std::string::npos)
      << typo.err;
  const Result other = run_moldfill({"check", "quick", "--threads", "2"});
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("--threads is an option of moldfill run"), std::string::npos) << other.err;
  // an exact option of another command is named as such, not as a typo of a short one (--at, --set)
  const Result at = run_moldfill({"run", "quick", "--at", "3"});
  EXPECT_NE(at.err.find("'--at'; --at is an option of moldfill analyze"), std::string::npos) << at.err;
  const Result extra = run_moldfill({"cases", "extra"});
  EXPECT_EQ(extra.exit_code, 1);
  EXPECT_NE(extra.err.find("error: moldfill cases: unexpected argument 'extra'"), std::string::npos)
      << extra.err;
  const Result none = run_moldfill({});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("error: a command is required: run, check"), std::string::npos) << none.err;
  const Result convert = run_moldfill({"ensemble", "quick", "--seeds", "abc", "-o", "never"});
  EXPECT_EQ(convert.exit_code, 1);
  EXPECT_EQ(convert.err.rfind("error: moldfill ensemble: ", 0), 0u) << convert.err;
  EXPECT_NE(convert.err.find("--seeds: must be an integer from 1 to 999999, got 'abc'"), std::string::npos)
      << convert.err;
  // an integer option says what it allows the same way for a word, a fraction, a number out of range
  // and another base; a decimal word with a leading zero or '+' is that decimal number
  for (const char* word : {"two", "2.5", "0", "0x10", "65537", "+"}) {
    const Result threads = run_moldfill({"run", "quick", "--threads", word, "-o", "never"});
    EXPECT_EQ(threads.exit_code, 1);
    EXPECT_NE(
        threads.err.find(std::string("--threads: must be an integer from 1 to 65536, got '") + word + "'"),
        std::string::npos)
        << threads.err;
  }
  const fs::path seeds_dir = fs::path(testing::TempDir()) / fmt::format("moldfill_seed_words_{}", ::getpid());
  fs::remove_all(seeds_dir);
  const Result octal =
      run_moldfill({"ensemble", "quick", "--seeds", "+1", "--first-seed", "010", "-o", seeds_dir.string()});
  EXPECT_EQ(octal.exit_code, 0) << octal.err;
  EXPECT_TRUE(fs::exists(seeds_dir / "cases" / "seed-0010.yaml")) << octal.out << octal.err;
  EXPECT_FALSE(fs::exists(seeds_dir / "cases" / "seed-0008.yaml"));
  fs::remove_all(seeds_dir);
  const Result missing = run_moldfill({"check"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("error: moldfill check: CASE is required"), std::string::npos) << missing.err;
  // a model changed by --set: every parameter it lacks, and the --set it comes from
  const Result model = run_moldfill({"check", "quick", "--set", "fluid.model=carreau-yasuda"});
  EXPECT_EQ(model.exit_code, 1);
  EXPECT_NE(model.err.find("fluid.eta0: required for model carreau-yasuda (also missing: lambda, n, a) "
                           "(from --set fluid.model=carreau-yasuda)"),
            std::string::npos)
      << model.err;
  // a word given twice is named once; "--" ends the options
  const Result twice = run_moldfill({"check", "quick", "quick"});
  EXPECT_NE(twice.err.find("unexpected argument 'quick' ("), std::string::npos) << twice.err;
  const Result dashes = run_moldfill({"check", "--", "quick", "extra"});
  EXPECT_EQ(dashes.err.find("unknown option"), std::string::npos) << dashes.err;
  EXPECT_NE(dashes.err.find("unexpected argument 'extra'"), std::string::npos) << dashes.err;
  // a key twice inside a --set value is the value's fault, said so (no case-file lines)
  const Result set_twice = run_moldfill({"check", "quick", "--set", "mesh={nx: 10, nx: 20, ny: 4}"});
  EXPECT_EQ(set_twice.exit_code, 1);
  EXPECT_NE(set_twice.err.find(
                "mesh: the value holds the key 'nx' twice (from --set mesh={nx: 10, nx: 20, ny: 4})"),
            std::string::npos)
      << set_twice.err;
  // the --set of the key itself takes the blame before a --set fluid.model
  const Result blame =
      run_moldfill({"check", "quick", "--set", "fluid.viscosity=-1", "--set", "fluid.model=newtonian"});
  EXPECT_NE(blame.err.find("(from --set fluid.viscosity=-1)"), std::string::npos) << blame.err;
  const Result version = run_moldfill({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("moldfill ", 0), 0u) << version.out;
}

// Files and directories that are not what a command needs: said with the path and the reason, and
// nothing left behind in a directory that was only read or refused.
TEST(CaseCli, PathErrorsSayWhatIsWrongAndLeaveNothingBehind) {
  const fs::path dir = fs::path(testing::TempDir()) / fmt::format("moldfill_paths_{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Result yaml = run_moldfill({"check", "quick.yaml"});
  EXPECT_EQ(yaml.exit_code, 1);
  EXPECT_NE(yaml.err.find("cannot open case file 'quick.yaml': No such file or directory (the built-in case "
                          "is 'quick', without .yaml)"),
            std::string::npos)
      << yaml.err;
  std::ofstream((dir / "a_file").string()) << "x\n";
  const Result through = run_moldfill({"run", "quick", "-o", (dir / "a_file" / "sub").string()});
  EXPECT_EQ(through.exit_code, 1);
  EXPECT_NE(through.err.find("'" + (dir / "a_file").string() + "' is a file, not a directory"),
            std::string::npos)
      << through.err;
  // a directory that holds no run: analyze and figures refuse it and leave it as it was
  const fs::path not_run = dir / "not_run";
  fs::create_directories(not_run);
  std::ofstream((not_run / "summary.json").string()) << "{}\n";
  const Result figures = run_moldfill({"figures", not_run.string()});
  EXPECT_EQ(figures.exit_code, 1);
  EXPECT_NE(figures.err.find("error: figures: nothing to draw in"), std::string::npos) << figures.err;
  const fs::path empty = dir / "empty";
  fs::create_directories(empty);
  EXPECT_EQ(run_moldfill({"analyze", empty.string()}).exit_code, 1);
  // a restart from a directory without a run: refused for its missing checkpoint, no lock left there
  const Result restart = run_moldfill({"run", "quick", "--restart", empty.string()});
  EXPECT_EQ(restart.exit_code, 1);
  EXPECT_NE(restart.err.find("no checkpoint files"), std::string::npos) << restart.err;
  // nor from one whose checkpoints folder is empty
  const fs::path no_checkpoints = dir / "no_checkpoints";
  fs::create_directories(no_checkpoints / "checkpoints");
  const Result restart_empty = run_moldfill({"run", "quick", "--restart", no_checkpoints.string()});
  EXPECT_EQ(restart_empty.exit_code, 1);
  EXPECT_NE(restart_empty.err.find("no checkpoint files"), std::string::npos) << restart_empty.err;
  for (const fs::path& d : {not_run, empty, no_checkpoints}) {
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(d))  // the lock only where a run's summary.json is
      if (e.path().filename() != "summary.json" && e.path().filename() != "checkpoints" &&
          (d != not_run || e.path().filename() != ".moldfill.lock"))
        left.push_back(e.path().filename().string());
    EXPECT_TRUE(left.empty()) << d << " holds " << (left.empty() ? "" : left.front());
  }
  // a previous run is named by the file that marks it
  const Result previous = run_moldfill({"run", "quick", "-o", not_run.string()});
  EXPECT_EQ(previous.exit_code, 1);
  EXPECT_NE(previous.err.find("holds a previous run (summary.json)"), std::string::npos) << previous.err;
  fs::remove_all(dir);
}
