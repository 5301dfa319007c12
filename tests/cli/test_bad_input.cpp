// Bad input: `cemcd run` exits with status 2, prints exactly one line on
// stderr naming the offending key or disk, and leaves the output folder absent
// (or, if it existed, exactly as it was).
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include "cli_support.hpp"

namespace cemcd::test {
namespace {

// A valid case in pieces, so that each test changes one of them.
const std::string kWorld =
    "[world]\nperiodic_width = 0.03\nbottom_wall = 0.0\ntop_wall = 0.02\ngravity = [0.0, -9.81]\n";
const std::string kStage = "[[stage]]\nkind = \"steps\"\nsteps = 2\n";
std::string disk(const std::string& x, const std::string& y, const std::string& r) {
  return "[[disk]]\nx = " + x + "\ny = " + y + "\nr = " + r + "\n";
}
const std::string kDisks = disk("0.015", "0.005", "0.005") + disk("0.015", "0.015", "0.005");
std::string valid_case() { return kWorld + kDisks + kStage; }

// Runs the case text with extra arguments; checks the bad-input contract and
// that stderr names `key` (a regular expression).
void expect_rejected(const std::string& case_text, const std::string& key_regex,
                     const std::vector<std::string>& extra_args = {}, const std::string& file_name = "case.toml") {
  TempDir tmp;
  const auto file = tmp / file_name;
  write_text(file, case_text);
  const auto out = tmp / "out";
  std::vector<std::string> args = {"run", file.string(), "--out", out.string()};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const RunResult r = run_cemcd(args, tmp.path());
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("cemcd: error: ", 0), 0u) << lines[0];
  EXPECT_TRUE(std::regex_search(lines[0], std::regex(key_regex))) << "expected /" << key_regex << "/ in: " << lines[0];
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out)) << "the output folder was created";
}

TEST(cli_bad_input, ValidBaseCaseRuns) {
  TempDir tmp;
  write_text(tmp / "case.toml", valid_case());
  const RunResult r = run_cemcd({"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string()}, tmp.path());
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(cli_bad_input, UnknownTable) { expect_rejected(valid_case() + "[wrld]\ndensity = 1.0\n", "wrld"); }

TEST(cli_bad_input, UnknownKey) { expect_rejected(valid_case() + "[contact]\nmu = 0.3\n", R"(contact\.mu\b)"); }

TEST(cli_bad_input, UnknownDiskKey) {
  expect_rejected(kWorld + kDisks + "radius = 0.1\n" + kStage, R"(disk\[1\]\.radius)");
}

TEST(cli_bad_input, TopLevelKey) { expect_rejected("dt = 1e-4\n" + valid_case(), R"(\bdt\b)"); }

TEST(cli_bad_input, StringForNumber) {
  expect_rejected(valid_case() + "[solver]\ndt = \"fast\"\n", R"(solver\.dt.*string)");
}

TEST(cli_bad_input, BooleanForNumber) {
  expect_rejected(valid_case() + "[contact]\nmu_s = true\n", R"(contact\.mu_s)");
}

TEST(cli_bad_input, FloatForInteger) {
  expect_rejected(valid_case() + "[solver]\nmax_iter = 10.5\n", R"(solver\.max_iter.*integer)");
}

TEST(cli_bad_input, GravityNotTwoNumbers) {
  expect_rejected(
      "[world]\nperiodic_width = 0.03\nbottom_wall = 0.0\ntop_wall = 0.02\ngravity = [0.0, -9.81, 1.0]\n" +
          kDisks + kStage,
      R"(world\.gravity)");
}

TEST(cli_bad_input, NegativeRadius) {
  expect_rejected(kWorld + disk("0.015", "0.005", "0.005") + disk("0.015", "0.015", "-0.005") + kStage,
                  R"(disk\[1\]\.r.*-0\.005)");
}

TEST(cli_bad_input, ZeroRadius) {
  expect_rejected(kWorld + disk("0.015", "0.005", "0") + disk("0.015", "0.015", "0.005") + kStage,
                  R"(disk\[0\]\.r)");
}

TEST(cli_bad_input, MissingRadius) {
  expect_rejected(kWorld + "[[disk]]\nx = 0.015\ny = 0.005\n" + kStage, R"(disk\[0\]\.r.*missing)");
}

TEST(cli_bad_input, OverlapAtStart) {
  // 1e-6 m of overlap (allowed: 1e-9 m).
  expect_rejected(kWorld + disk("0.015", "0.005", "0.005") + disk("0.015", "0.014999", "0.005") + kStage,
                  R"(disk\[[01]\])");
}

TEST(cli_bad_input, OverlapWithinToleranceIsAccepted) {
  TempDir tmp;
  write_text(tmp / "case.toml",
             kWorld + disk("0.015", "0.005", "0.005") + disk("0.015", "0.0149999995", "0.005") + kStage);
  const RunResult r = run_cemcd({"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string()}, tmp.path());
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(cli_bad_input, DiskBelowBottomWall) {
  expect_rejected(kWorld + disk("0.015", "0.004", "0.005") + kStage, R"(disk\[0\])");
}

TEST(cli_bad_input, DiskAboveTopWall) {
  expect_rejected(kWorld + disk("0.015", "0.005", "0.005") + disk("0.015", "0.0175", "0.005") + kStage,
                  R"(disk\[1\])");
}

TEST(cli_bad_input, ZeroTimeStep) { expect_rejected(valid_case() + "[solver]\ndt = 0.0\n", R"(solver\.dt)"); }

TEST(cli_bad_input, NegativeTimeStep) {
  expect_rejected(valid_case() + "[solver]\ndt = -1e-4\n", R"(solver\.dt.*-0\.0001)");
}

TEST(cli_bad_input, ZeroTolerance) { expect_rejected(valid_case() + "[solver]\ntol = 0\n", R"(solver\.tol\b)"); }

TEST(cli_bad_input, ZeroMaxIter) {
  expect_rejected(valid_case() + "[solver]\nmax_iter = 0\n", R"(solver\.max_iter)");
}

TEST(cli_bad_input, ZeroThreads) {
  expect_rejected(valid_case() + "[solver]\nthreads = 0\n", R"(solver\.threads.*\b0\b)");
}

TEST(cli_bad_input, NegativeSlidingFriction) {
  expect_rejected(valid_case() + "[contact]\nmu_s = -0.1\n", R"(contact\.mu_s)");
}

TEST(cli_bad_input, NegativeRollingFriction) {
  expect_rejected(valid_case() + "[contact]\nmu_r = -0.1\n", R"(contact\.mu_r)");
}

TEST(cli_bad_input, NegativeBondWidth) { expect_rejected(valid_case() + "[contact]\nh = -0.1\n", R"(contact\.h\b)"); }

TEST(cli_bad_input, NegativeStrength) {
  expect_rejected(valid_case() + "[contact]\nsigma_a = -1\n", R"(contact\.sigma_a)");
}

TEST(cli_bad_input, BadBondString) {
  expect_rejected(valid_case() + "[contact]\nbond = \"sometimes\"\n", R"(contact\.bond.*touching.*sometimes)");
  expect_rejected(valid_case() + "[contact]\nrupture = \"creep\"\n", R"(contact\.rupture.*displacement.*plastic.*creep)");
}

TEST(cli_bad_input, ZeroDensity) {
  expect_rejected("[world]\ndensity = 0\n" + disk("0", "0", "0.005") + kStage,
                  R"(world\.density)");
}

TEST(cli_bad_input, NegativeSteps) {
  expect_rejected(kWorld + kDisks + "[[stage]]\nkind = \"steps\"\nsteps = -1\n", R"(stage\[0\]\.steps)");
}

TEST(cli_bad_input, FloatSteps) {
  expect_rejected(kWorld + kDisks + "[[stage]]\nkind = \"steps\"\nsteps = 1e3\n", R"(stage\[0\]\.steps)");
}

TEST(cli_bad_input, UnknownStageKind) {
  expect_rejected(kWorld + kDisks + kStage + "[[stage]]\nkind = \"wiggle\"\nsteps = 1\n",
                  R"(stage\[1\]\.kind.*wiggle)");
}

TEST(cli_bad_input, StageWithoutKind) {
  expect_rejected(kWorld + kDisks + "[[stage]]\nsteps = 1\n", R"(stage\[0\]\.kind)");
}

TEST(cli_bad_input, NoStage) { expect_rejected(kWorld + kDisks, R"(\bstage\b)"); }

TEST(cli_bad_input, NoDisk) { expect_rejected(kWorld + kStage, R"(\bdisk\b)"); }

TEST(cli_bad_input, ZeroOutputInterval) {
  expect_rejected(valid_case() + "[output]\nevery = 0\n", R"(output\.every)");
}

TEST(cli_bad_input, WallsInWrongOrder) {
  expect_rejected("[world]\nbottom_wall = 0.02\ntop_wall = 0.0\n" + disk("0", "0.01", "0.001") + kStage,
                  R"(world\.(top|bottom)_wall)");
}

TEST(cli_bad_input, MalformedToml) {
  expect_rejected(kWorld + "[solver\ndt = 1e-4\n" + kDisks + kStage, R"(bad\.toml:6:[0-9]+)", {}, "bad.toml");
}

TEST(cli_bad_input, DuplicateKey) {
  expect_rejected("[solver]\ndt = 1e-4\ndt = 2e-4\n" + valid_case(), R"(case\.toml:3:[0-9]+)");
}

TEST(cli_bad_input, MissingCaseFile) {
  TempDir tmp;
  const auto out = tmp / "out";
  const RunResult r = run_cemcd({"run", (tmp / "nothere.toml").string(), "--out", out.string()}, tmp.path());
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("nothere.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(cli_bad_input, SetUnknownKey) { expect_rejected(valid_case(), R"(solver\.foo)", {"--set", "solver.foo=1"}); }

TEST(cli_bad_input, SetUnknownTable) { expect_rejected(valid_case(), R"(solvr)", {"--set", "solvr.dt=1"}); }

TEST(cli_bad_input, SetWithoutEquals) { expect_rejected(valid_case(), R"(--set.*solver\.dt)", {"--set", "solver.dt"}); }

TEST(cli_bad_input, SetNotAValue) {
  expect_rejected(valid_case(), R"(solver\.dt.*abc)", {"--set", "solver.dt=abc"});
}

TEST(cli_bad_input, SetOutOfRange) { expect_rejected(valid_case(), R"(solver\.dt)", {"--set", "solver.dt=-1"}); }
TEST(cli_bad_input, WarmStartAboveOne) {
  expect_rejected(valid_case(), R"(solver\.warm_start: .*\[0, 1\].*got .*1\.5.*--set solver\.warm_start=1\.5)", {"--set", "solver.warm_start=1.5"});
}
TEST(cli_bad_input, CreepCorrectionAboveOne) {
  expect_rejected(valid_case(), R"(solver\.creep_correction: .*\[0, 1\].*got .*1\.2.*--set solver\.creep_correction=1\.2)",
                  {"--set", "solver.creep_correction=1.2"});
}
TEST(cli_bad_input, RelaxOfTwo) {
  expect_rejected(valid_case(), R"(solver\.relax: .*\(0, 2\).*got .*2.*--set solver\.relax=2)", {"--set", "solver.relax=2"});
}

TEST(cli_bad_input, SetNegativeRadius) {
  expect_rejected(valid_case(), R"(disk\[1\]\.r)", {"--set", "disk.1.r=-0.001"});
}

TEST(cli_bad_input, SetNoSuchDisk) { expect_rejected(valid_case(), R"(disk\[7\])", {"--set", "disk.7.r=0.001"}); }

TEST(cli_bad_input, SetArrayWithoutIndex) { expect_rejected(valid_case(), R"(disk\.r)", {"--set", "disk.r=0.001"}); }

TEST(cli_bad_input, SetBadBond) {
  expect_rejected(valid_case(), R"(contact\.bond.*sticky)", {"--set", "contact.bond=sticky"});
}

TEST(cli_bad_input, UnknownOption) { expect_rejected(valid_case(), R"(--frobnicate)", {"--frobnicate"}); }

TEST(cli_bad_input, OutIsAFile) {
  TempDir tmp;
  write_text(tmp / "case.toml", valid_case());
  write_text(tmp / "out", "not a folder\n");
  const RunResult r = run_cemcd({"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string()}, tmp.path());
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(tmp / "out"), "not a folder\n");
}

TEST(cli_bad_input, ExistingOutputFolderLeftAsItWas) {
  TempDir tmp;
  write_text(tmp / "case.toml", valid_case() + "[contact]\nmu_s = -1\n");
  std::filesystem::create_directory(tmp / "out");
  write_text(tmp / "out" / "bodies.csv", "old results\n");
  const RunResult r = run_cemcd({"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string()}, tmp.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(entries(tmp / "out"), std::vector<std::string>{"bodies.csv"});
  EXPECT_EQ(read_text(tmp / "out" / "bodies.csv"), "old results\n");
}

// An output folder another cemcd run holds (its lock, taken here as that run
// would): refused with one line naming --out and the holder's pid, the
// folder left exactly as it was; once released, the same command runs and
// leaves no lock file behind.
TEST(cli_bad_input, OutputFolderInUseByAnotherRun) {
  TempDir tmp;
  write_text(tmp / "case.toml", valid_case());
  std::filesystem::create_directory(tmp / "out");
  write_text(tmp / "out" / "series.csv", "the other run's rows\n");
  const std::string lock_file = (tmp / "out" / ".cemcd.lock").string();
  const int fd = open(lock_file.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string pid = std::to_string(getpid());
  ASSERT_EQ(write(fd, pid.data(), pid.size()), static_cast<ssize_t>(pid.size()));
  const std::vector<std::string> args = {"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string()};
  const RunResult r = run_cemcd(args, tmp.path());
  EXPECT_EQ(r.status, 2) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex("--out.*in use by another cemcd run \\(pid " + pid + "\\)")))
      << r.err;
  EXPECT_EQ(entries(tmp / "out"), (std::vector<std::string>{".cemcd.lock", "series.csv"}));
  EXPECT_EQ(read_text(tmp / "out" / "series.csv"), "the other run's rows\n");
  close(fd);  // released, as when the other run ends (or is killed: the file stays, unlocked)
  const RunResult again = run_cemcd(args, tmp.path());
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out" / ".cemcd.lock"));
  EXPECT_TRUE(std::filesystem::exists(tmp / "out" / "summary.json"));
}

// --- the protocol: [sample], law tables, protocol stages ---
const std::string kSample = "[sample]\nn = 16\n";
std::string protocol_stage(const std::string& kind, const std::string& keys = "") {
  return "[[stage]]\nkind = \"" + kind + "\"\n" + keys;
}

TEST(cli_bad_input, ProtocolCaseIsValid) {
  // The base of the tests below: stopped after one step, nothing wrong in it.
  TempDir tmp;
  write_text(tmp / "case.toml", kSample + protocol_stage("aggregate") + protocol_stage("densify", "sigma_star = 0.01\n"));
  const RunResult r = run_cemcd(
      {"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string(), "--stop-after-steps", "1"}, tmp.path());
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(cli_bad_input, SigmaStarMissing) {
  expect_rejected(kSample + protocol_stage("aggregate") + protocol_stage("aggregate") + protocol_stage("densify"),
                  R"(stage\[2\]\.sigma_star.*missing)");
}

TEST(cli_bad_input, SigmaStarMissingOnShear) {
  expect_rejected(kSample + protocol_stage("shear", "gamma_max = 0.1\n"), R"(stage\[0\]\.sigma_star)");
}

TEST(cli_bad_input, GammaMaxNotPositive) {
  expect_rejected(kSample + protocol_stage("shear", "sigma_star = 0.02\ngamma_max = 0.0\n"),
                  R"(stage\[0\]\.gamma_max)");
  expect_rejected(kSample + protocol_stage("shear", "sigma_star = 0.02\ngamma_max = -1\n"),
                  R"(stage\[0\]\.gamma_max)");
}

TEST(cli_bad_input, SampleAndDisks) {
  expect_rejected(kSample + kDisks + protocol_stage("aggregate"), R"(\bsample\b.*disk)");
}

TEST(cli_bad_input, SampleAndWorldBox) {
  expect_rejected("[world]\nperiodic_width = 0.1\n" + kSample + protocol_stage("aggregate"),
                  R"(world\.periodic_width)");
}

TEST(cli_bad_input, UnknownKeyInInitial) {
  expect_rejected(kSample + "[initial]\nmu = 0.3\n" + protocol_stage("aggregate"), R"(initial\.mu\b)");
}

TEST(cli_bad_input, NegativeResidualFriction) {
  expect_rejected(kSample + "[residual]\nmu_s = -0.3\n" + protocol_stage("aggregate"), R"(residual\.mu_s)");
}

TEST(cli_bad_input, DensifyKeyOnShearStage) {
  expect_rejected(kSample + protocol_stage("shear", "sigma_star = 0.02\nwindow_steps = 10\n"),
                  R"(stage\[0\]\.window_steps.*shear)");
}

TEST(cli_bad_input, ShearKeyOnAggregateStage) {
  expect_rejected(kSample + protocol_stage("aggregate", "gamma_max = 1\n"), R"(stage\[0\]\.gamma_max)");
}

TEST(cli_bad_input, SampleWithoutDisks) {
  expect_rejected("[sample]\nn = 0\n" + protocol_stage("aggregate"), R"(sample\.n\b)");
}

TEST(cli_bad_input, SampleSpacingBelowLargestDiameter) {
  expect_rejected("[sample]\nn = 16\nspacing = 1.2\n" + protocol_stage("aggregate"), R"(sample\.spacing)");
}

TEST(cli_bad_input, ProtocolStageWithoutBox) {
  expect_rejected(disk("0", "0", "0.005") + protocol_stage("aggregate"), R"(stage\[0\]\.kind)");
}

TEST(cli_bad_input, ProtocolWithoutStressScale) {
  expect_rejected("[world]\nstress_scale = 0\n" + kSample + protocol_stage("aggregate"), R"(world\.stress_scale)");
}

TEST(cli_bad_input, ResumeWithoutCheckpoint) {
  expect_rejected(valid_case(), R"(--resume.*checkpoint)", {"--resume"});
}

}  // namespace
}  // namespace cemcd::test
