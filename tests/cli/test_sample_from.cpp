// [sample] from = "DIR": a case that starts from the final state of an
// earlier run (DIR/checkpoint.bin). The earlier run is the 64-disk protocol
// case cut to aggregate + densify; a second case `from` it runs a confine and
// a short shear. Checks: it starts where the first ended (same disks, same
// void ratio), its own stages run, --resume of it works (with any spelling
// of the folder's path, and from checkpoints hashed with the path as
// spelled), and a bad `from` (no
// folder, no checkpoint, a damaged one, an unfinished run, other [sample]
// keys or [[disk]] with it, the box in [world]) exits 2 naming the key and
// leaves the output folder untouched.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "case_file.hpp"
#include "checkpoint.hpp"
#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// The source case: a tiny sample, aggregated and densified.
std::string source_text() { return read_text(case_path("tiny_sample.toml")); }

std::string test_case(const std::string& from) {
  return "[sample]\nfrom = \"" + from + "\"\n" + R"(
[solver]
max_iter = 300
[[stage]]
kind = "confine"
step_fraction = 0.05
sigma_star = 0.05
speed_tol = 1e-2
window_steps = 10
max_time = 20.0
[[stage]]
kind = "shear"
step_fraction = 0.002
sigma_star = 0.05
gamma_max = 0.05
[output]
checkpoint_every = 100
)";
}

json summary_of(const fs::path& dir) { return json::parse(read_text(dir / "summary.json")); }

// The source run, made once for the whole suite.
class SampleFrom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir();
    write_text(*tmp_ / "source.toml", source_text());
    const RunResult r = run_cemcd({"run", (*tmp_ / "source.toml").string(), "--out", (*tmp_ / "src").string()},
                                  tmp_->path());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static TempDir* tmp_;
  const fs::path& dir() const { return tmp_->path(); }

  // Writes NAME.toml with `text` and runs it into NAME.out.
  RunResult run(const std::string& name, const std::string& text, const std::vector<std::string>& extra = {}) {
    write_text(dir() / (name + ".toml"), text);
    std::vector<std::string> args = {"run", (dir() / (name + ".toml")).string(), "--out",
                                     (dir() / (name + ".out")).string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_cemcd(args, dir());
  }

  void expect_rejected(const std::string& name, const std::string& text, const std::string& key) {
    const RunResult r = run(name, text);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir() / (name + ".out"))) << "the output folder was touched";
  }
};
TempDir* SampleFrom::tmp_ = nullptr;

TEST_F(SampleFrom, StartsFromTheFinalStateAndRunsItsOwnStages) {
  const RunResult r = run("test", test_case("src"));  // relative to the case file's folder
  ASSERT_EQ(r.status, 0) << r.err;
  const json src = summary_of(dir() / "src");
  const json s = summary_of(dir() / "test.out");
  EXPECT_EQ(s["disks"], src["disks"]);
  ASSERT_EQ(s["stages"].size(), 2u);
  EXPECT_EQ(s["stages"][0]["kind"], "confine");
  EXPECT_EQ(s["stages"][1]["kind"], "shear");
  EXPECT_TRUE(s["stages"][1]["criterion_met"].get<bool>());
  EXPECT_GT(s["stages"][1]["peak_q_star"]["value"].get<double>(), 0.0);
  // The world's step count goes on from the saved state, and the void ratio
  // starts close to the densified one.
  const auto lines = lines_of(read_text(dir() / "test.out" / "series.csv"));
  ASSERT_GE(lines.size(), 2u);
  const auto first = split_csv(lines[1]);
  EXPECT_GT(std::stoll(first[0]), src["steps"]["value"].get<long long>());
  EXPECT_NEAR(std::stod(first[11]), src["void_ratio"]["value"].get<double>(), 0.02);
  // The resolved case records the source checkpoint's hash.
  EXPECT_NE(read_text(dir() / "test.out" / "case_resolved.toml").find("# sample.from"), std::string::npos);
}

TEST_F(SampleFrom, AbsolutePathAndResumeGiveTheSameResults) {
  const std::string text = test_case((dir() / "src").string());
  ASSERT_EQ(run("whole", text).status, 0);
  // Stop a few hundred steps into the case (the world's step index goes on from the source's).
  const long long start = summary_of(dir() / "src")["steps"]["value"].get<long long>();
  const RunResult stopped = run("parts", text, {"--stop-after-steps", std::to_string(start + 150)});
  ASSERT_EQ(stopped.status, 0) << stopped.err;
  EXPECT_FALSE(fs::exists(dir() / "parts.out" / "summary.json"));
  // Resumed with another spelling of the same folder (relative, through ".."): the same case.
  const RunResult resumed = run("parts", test_case("./src/../src"), {"--resume"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(read_text(dir() / "parts.out" / "summary.json"), read_text(dir() / "whole.out" / "summary.json"));
  EXPECT_EQ(read_text(dir() / "parts.out" / "series.csv"), read_text(dir() / "whole.out" / "series.csv"));
}

TEST_F(SampleFrom, ResumeAcceptsACheckpointHashedWithThePathAsSpelled) {
  // Checkpoints of `from` cases written before the path was left out of the
  // case hash carry the hash of the case as spelled: they still resume, to
  // the results of an uninterrupted run; a hash of neither form is refused.
  const std::string text = test_case("src");
  ASSERT_EQ(run("whole_rel", text).status, 0);
  const long long start = summary_of(dir() / "src")["steps"]["value"].get<long long>();
  ASSERT_EQ(run("legacy", text, {"--stop-after-steps", std::to_string(start + 150)}).status, 0);
  const cli::LoadedCase loaded = cli::load_case(dir() / "legacy.toml");
  ASSERT_NE(loaded.case_hash, loaded.case_hash_as_spelled);
  const fs::path ckpt = dir() / "legacy.out" / "checkpoint.bin";
  const cli::Checkpoint c = cli::read_checkpoint(ckpt);
  EXPECT_EQ(c.case_hash, loaded.case_hash);  // what this version writes
  cli::write_checkpoint(ckpt, loaded.case_hash ^ 1u, c.world, c.book);
  const RunResult refused = run("legacy", text, {"--resume"});
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_NE(refused.err.find("--resume"), std::string::npos) << refused.err;
  cli::write_checkpoint(ckpt, loaded.case_hash_as_spelled, c.world, c.book);
  const RunResult resumed = run("legacy", text, {"--resume"});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(read_text(dir() / "legacy.out" / "summary.json"), read_text(dir() / "whole_rel.out" / "summary.json"));
  EXPECT_EQ(read_text(dir() / "legacy.out" / "series.csv"), read_text(dir() / "whole_rel.out" / "series.csv"));
}

TEST_F(SampleFrom, TheCaseOwnSolverSettingsApply) {
  // The source ran with the default creep correction (0.2); a `from` case's
  // own value must be the one its test stages use (it was the source's,
  // whatever the case said), and so must its solver.extrapolate.
  std::string text = test_case("src");
  const std::string solver = "[solver]\nmax_iter = 300\n";
  ASSERT_NE(text.find(solver), std::string::npos);
  auto with = [&](const std::string& extra) {
    std::string t = text;
    t.replace(t.find(solver), solver.size(), solver + extra);
    return t;
  };
  ASSERT_EQ(run("creep_default", with("")).status, 0);
  ASSERT_EQ(run("creep_explicit", with("creep_correction = 0.2\n")).status, 0);
  ASSERT_EQ(run("creep_one", with("creep_correction = 1.0\n")).status, 0);
  ASSERT_EQ(run("drift", with("extrapolate = 200\n")).status, 0);
  const std::string series = "series.csv";
  EXPECT_EQ(read_text(dir() / "creep_explicit.out" / series), read_text(dir() / "creep_default.out" / series));
  EXPECT_NE(read_text(dir() / "creep_one.out" / series), read_text(dir() / "creep_default.out" / series));
  EXPECT_NE(read_text(dir() / "drift.out" / series), read_text(dir() / "creep_default.out" / series));
}

TEST_F(SampleFrom, ReadsAVersion4Checkpoint) {
  // tests/cli/cases/v4_sample: written before solver.extrapolate (format 4).
  const fs::path v4 = fs::path(CEMCD_SOURCE_DIR) / "tests" / "cli" / "cases" / "v4_sample";
  ASSERT_TRUE(fs::exists(v4 / "checkpoint.bin"));
  const RunResult r = run("from_v4", test_case(v4.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const json s = summary_of(dir() / "from_v4.out");
  EXPECT_EQ(s["disks"]["value"].get<int>(), 64);
  EXPECT_TRUE(s["stages"][1]["criterion_met"].get<bool>());
}

TEST_F(SampleFrom, BadFromExits2NamingTheKey) {
  expect_rejected("missing", test_case("no_such_run"), "sample.from");
  fs::create_directories(dir() / "empty_run");
  expect_rejected("nockpt", test_case("empty_run"), "sample.from");
  // A damaged checkpoint.
  fs::create_directories(dir() / "damaged");
  write_text(dir() / "damaged" / "summary.json", "{}");
  std::string bytes = read_text(dir() / "src" / "checkpoint.bin");
  write_text(dir() / "damaged" / "checkpoint.bin", bytes.substr(0, bytes.size() / 2));
  expect_rejected("damaged", test_case("damaged"), "sample.from");
  // An unfinished run: a checkpoint but no summary.json.
  fs::create_directories(dir() / "unfinished");
  fs::copy_file(dir() / "src" / "checkpoint.bin", dir() / "unfinished" / "checkpoint.bin");
  expect_rejected("unfinished", test_case("unfinished"), "sample.from");
  // Other keys with it.
  std::string with_n = test_case("src");
  with_n.insert(with_n.find('\n') + 1, "n = 10\n");
  expect_rejected("with_n", with_n, "sample.n");
  expect_rejected("with_disk", test_case("src") + "\n[[disk]]\nx = 0.0\ny = 0.0\nr = 0.005\n", "sample.from");
  expect_rejected("with_wall", test_case("src") + "\n[world]\ntop_wall = 1.0\n", "world.top_wall");
}

TEST_F(SampleFrom, ResumeRefusesAChangedSource) {
  // A copy of the source, so that changing it leaves the others alone.
  fs::create_directories(dir() / "src2");
  for (const char* f : {"checkpoint.bin", "summary.json"})
    fs::copy_file(dir() / "src" / f, dir() / "src2" / f);
  const std::string text = test_case("src2");
  const long long start = summary_of(dir() / "src")["steps"]["value"].get<long long>();
  ASSERT_EQ(run("changed", text, {"--stop-after-steps", std::to_string(start + 50)}).status, 0);
  // Another valid final state in its place: the source case with another seed.
  std::string other = source_text();
  other.replace(other.find("seed = 3"), 8, "seed = 4");
  write_text(dir() / "other.toml", other);
  ASSERT_EQ(run_cemcd({"run", (dir() / "other.toml").string(), "--out", (dir() / "other").string()}, dir()).status,
            0);
  fs::copy_file(dir() / "other" / "checkpoint.bin", dir() / "src2" / "checkpoint.bin",
                fs::copy_options::overwrite_existing);
  const RunResult r = run("changed", text, {"--resume"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cemcd::test
