// Bounds before work (docs/reliability.md): a case too large for the
// machine, a number that makes the step's arithmetic overflow or underflow,
// a first step that would jump over the smallest disk: refused in a second,
// exit 2, one line naming the key; the memory estimate checked against the
// peak of a real run.
#include <sys/resource.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "case_file.hpp"
#include "case_limits.hpp"
#include "cemcd/sample.hpp"
#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

const std::string kOneDisk = "[[disk]]\nx = 0.0\ny = 0.0\nr = 0.005\n[[stage]]\nkind = \"steps\"\nsteps = 2\n";

// `cemcd run` of `text`: exit 2, one line starting with "cemcd: error: KEY", no output folder.
std::string expect_refused(const std::string& text, const std::string& key, double max_seconds = 2.0) {
  TempDir tmp;
  write_text(tmp / "case.toml", text);
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = run_cemcd({"run", (tmp / "case.toml").string(), "--out", (tmp / "out").string()}, tmp.path());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err.rfind("cemcd: error: " + key + ":", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
  EXPECT_LT(s, max_seconds);
  return r.err;
}

TEST(cli_case_limits, ASampleTooLargeForTheMachineIsRefusedInASecond) {
  const std::string err = expect_refused("[sample]\nn = 2000000000\n[[stage]]\nkind = \"aggregate\"\n", "sample.n");
  EXPECT_NE(err.find("2000000000 disks would need about"), std::string::npos) << err;
  EXPECT_NE(err.find("TiB of memory"), std::string::npos) << err;
  EXPECT_NE(err.find("more than this machine's"), std::string::npos) << err;
  EXPECT_NE(err.find("expected at most about"), std::string::npos) << err;
}

TEST(cli_case_limits, AMarginThatFillsTheMemoryIsBlamedOnTheMargin) {
  const std::string err = expect_refused(
      "[sample]\nn = 100000\n[solver]\nverlet_margin = 1000\n[[stage]]\nkind = \"aggregate\"\n", "solver.verlet_margin");
  EXPECT_NE(err.find("neighbour lists of 100000 disks"), std::string::npos) << err;
}

TEST(cli_case_limits, TheEstimateOfASampleMatchesItsDisks) {
  SampleDef sd;
  sd.n = 20000;
  WorldDef def;
  generate_sample(sd, def);
  const cli::RadiusStats a = cli::radius_stats(sd), b = cli::radius_stats(def.disks);
  EXPECT_EQ(a.n, b.n);
  EXPECT_NEAR(b.r_mean / a.r_mean, 1.0, 0.01);
  EXPECT_NEAR(b.r2_mean / a.r2_mean, 1.0, 0.02);
  EXPECT_GE(b.r_min, a.r_min);
  EXPECT_LE(b.r_max, a.r_max);
  EXPECT_GT(b.r_min, 0.99 * a.r_min);
  // Equal disks with the default margin: reach 2.2 r, 0.45 * 2.2^2 + 1 pairs per disk.
  cli::RadiusStats equal{1000, 0.005, 0.005, 0.005, 0.005 * 0.005};
  const cli::MemoryEstimate e = cli::estimate_memory(equal, StepSettings{}, BondKinetics{});
  EXPECT_NEAR(e.pairs_per_disk, 0.45 * 2.2 * 2.2 + 1.0, 1e-12);
  EXPECT_NEAR(e.bytes, 1000 * (cli::kBytesPerDisk + e.pairs_per_disk * cli::kBytesPerPair), 1e-6);
}

// The estimate against the real peak: 40,000 touching equal disks (all
// bonded), a checkpoint of them, the final files. RSS of the child process.
TEST(cli_case_limits, TheEstimateIsWithinAFactorTwoOfTheMeasuredPeak) {
  if (kSanitized) GTEST_SKIP() << "AddressSanitizer's shadow memory is not the program's";
  TempDir tmp;
  const int n = 40000;
  write_text(tmp / "case.toml", "[sample]\nn = " + std::to_string(n) +
                                    "\nd_min = 1.0\nd_max = 1.0\nspacing = 1.0\n[[stage]]\nkind = \"aggregate\"\n"
                                    "max_time = 1e-9\n[output]\ncheckpoint_every = 1\n");
  run_ok(tmp / "case.toml", tmp / "out", tmp.path());
  rusage usage{};
  ASSERT_EQ(getrusage(RUSAGE_CHILDREN, &usage), 0);
  const double peak = static_cast<double>(usage.ru_maxrss) * 1024.0;  // the largest child: the run
  SampleDef sd;
  sd.n = n;
  sd.d_min = sd.d_max = sd.spacing = 1.0;
  const double estimate = cli::estimate_memory(cli::radius_stats(sd), StepSettings{}, BondKinetics{}).bytes;
  RecordProperty("peak_bytes", std::to_string(peak));
  RecordProperty("estimate_bytes", std::to_string(estimate));
  EXPECT_GE(estimate, peak) << "peak " << peak << " B";
  EXPECT_LE(estimate, 2.0 * peak) << "peak " << peak << " B";
}

TEST(cli_case_limits, TheMachineMemoryIsKnown) {
  const std::uint64_t bytes = cli::machine_memory_bytes();
  EXPECT_GT(bytes, std::uint64_t{256} << 20);
  EXPECT_LT(bytes, std::uint64_t{1} << 50);
}

// --- numbers that make the arithmetic overflow or underflow ---

TEST(cli_case_limits, AHugeRadiusIsRefused) {
  const std::string err = expect_refused("[[disk]]\nx = 0\ny = 0\nr = 1e308\n[[stage]]\nkind = \"steps\"\nsteps = 2\n",
                                         "disk[0].r");
  EXPECT_NE(err.find("mass (rho pi r^2 = inf kg/m)"), std::string::npos) << err;
  EXPECT_NE(err.find("expected a radius in ["), std::string::npos) << err;
}

TEST(cli_case_limits, ATinyRadiusIsRefused) {
  const std::string err = expect_refused("[[disk]]\nx = 0\ny = 0\nr = 1e-200\n[[stage]]\nkind = \"steps\"\nsteps = 2\n",
                                         "disk[0].r");
  EXPECT_NE(err.find("is not a normal double"), std::string::npos) << err;
}

TEST(cli_case_limits, ASubnormalDensityIsRefused) {
  const std::string err = expect_refused("[world]\ndensity = 1e-320\n" + kOneDisk, "world.density");
  EXPECT_NE(err.find("normal double"), std::string::npos) << err;
}

TEST(cli_case_limits, TheRadiusRangeIsTheOneTheMessageGives) {
  // At the default density the check passes at 1e75 m and fails at 1e77 m, and 1e-77 / 1e-79 m below.
  const auto world_of = [](double r) {
    WorldDef def;
    def.disks.push_back(DiskDef{0.0, 0.0, r});
    return def;
  };
  EXPECT_NO_THROW(World{world_of(1e75)});
  EXPECT_THROW(World{world_of(1e77)}, InputError);
  EXPECT_NO_THROW(World{world_of(1e-77)});
  EXPECT_THROW(World{world_of(1e-79)}, InputError);
}

TEST(cli_case_limits, APositionBeyondTheResolutionIsRefused) {
  expect_refused("[[disk]]\nx = 1e9\ny = 0\nr = 0.01\n[[stage]]\nkind = \"steps\"\nsteps = 2\n", "disk[0].x");
  // 2^32 radii of 0.01 m: 4.29e7 m is in, 4.3e7 m is out.
  WorldDef def;
  def.disks.push_back(DiskDef{4.29e7, 0.0, 0.01});
  EXPECT_NO_THROW(World{def});
  def.disks[0].x = 4.3e7;
  EXPECT_THROW(World{def}, InputError);
}

// Contacts count periodic images in 16 bits: two disks 40,000 widths apart
// that the grid pairs ended in std::overflow_error (exit 1) once the world
// was built; now the position is refused (16383 widths, 1638.3 m here).
TEST(cli_case_limits, APositionBeyondThePeriodicImagesIsRefused) {
  const std::string text = "[world]\nperiodic_width = 0.1\n[[disk]]\nx = 0.02\ny = 0\nr = 0.005\n[[disk]]\nx = X\n"
                           "y = 0\nr = 0.005\n[[stage]]\nkind = \"steps\"\nsteps = 2\n";
  const auto with_x = [&](const std::string& x) { return text.substr(0, text.find('X')) + x + text.substr(text.find('X') + 1); };
  const std::string err = expect_refused(with_x("4000.032"), "disk[1].x");
  EXPECT_NE(err.find("within +-1638.3 m"), std::string::npos) << err;
  TempDir tmp;
  write_text(tmp / "case.toml", with_x("1638.232"));
  run_ok(tmp / "case.toml", tmp / "out", tmp.path());
}

TEST(cli_case_limits, AnOverflowingKineticEnergyIsRefused) {
  expect_refused("[[disk]]\nx = 0\ny = 0\nr = 0.01\nvx = 1e160\n[[stage]]\nkind = \"steps\"\nsteps = 2\n"
                 "[solver]\ndt = 1e-300\n",
                 "disk[0].vx");
}

TEST(cli_case_limits, AnOverflowingLoadIsRefused) {
  expect_refused("[world]\ndensity = 1e-290\n[[disk]]\nx = 0\ny = 0\nr = 1e-3\nfx = 1e300\n[[stage]]\nkind = "
                 "\"steps\"\nsteps = 2\n",
                 "disk[0].fx");
}

// --- the first step against the smallest disk ---

cli::LoadedCase parse(const std::string& text) { return cli::parse_case(text, "case.toml"); }

TEST(cli_case_limits, AFirstStepThatJumpsOverTheSmallestDiskIsRefused) {
  // A disk at 10 m/s and a smallest radius of 5 mm: dt <= 5e-4 s.
  const std::string text = "[[disk]]\nx = 0\ny = 0\nr = 0.005\nvx = 10\n[[disk]]\nx = 0.1\ny = 0\nr = 0.01\n"
                           "[[stage]]\nkind = \"steps\"\nsteps = 2\n";
  const std::string err = expect_refused(text + "[solver]\ndt = 1e-3\n", "solver.dt");
  EXPECT_NE(err.find("disk 0 (speed 10 m/s"), std::string::npos) << err;
  EXPECT_NE(err.find("would move 0.01 m in the first step"), std::string::npos) << err;
  EXPECT_NE(err.find("expected dt <= 0.0005 s"), std::string::npos) << err;
  EXPECT_NO_THROW(parse(text + "[solver]\ndt = 4.9e-4\n"));
  EXPECT_THROW(parse(text + "[solver]\ndt = 5.1e-4\n"), InputError);
  // A fixed disk does not move, whatever its speed.
  EXPECT_NO_THROW(parse("[[disk]]\nx = 0\ny = 0\nr = 0.005\nvx = 10\nfixed = true\n"
                        "[[stage]]\nkind = \"steps\"\nsteps = 2\n[solver]\ndt = 1e-3\n"));
}

TEST(cli_case_limits, GravityCountsInTheFirstStep) {
  // From rest under 9.81 m/s^2: 9.81 dt^2 <= 0.005 m, dt <= 0.0226 s.
  const std::string text = "[world]\ngravity = [0, -9.81]\n" + kOneDisk;
  EXPECT_NO_THROW(parse(text + "[solver]\ndt = 0.022\n"));
  try {
    parse(text + "[solver]\ndt = 0.023\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "solver.dt");
    EXPECT_NE(std::string(e.what()).find("expected dt <= 0.0226 s"), std::string::npos) << e.what();
  }
}

TEST(cli_case_limits, AProtocolStageTimeStepIsCheckedToo) {
  const std::string text = "[sample]\nn = 16\nv_max = 100\n[[stage]]\nkind = \"aggregate\"\n";
  EXPECT_NO_THROW(parse(text));  // its rule: step_fraction <d> per step at the initial speed
  try {
    parse(text + "dt = 1e-3\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "stage[0].dt");
  }
}

// Found by fuzz_case_file (regressions/case_file/aggregate_step_fraction_1e28):
// step_fraction = 1e28 made the aggregate's dt 1e28 <d> / v, the disks jumped
// 1e26 m, and the next neighbour search negated LONG_MIN (UBSan).
TEST(cli_case_limits, AStepFractionThatJumpsOverTheSmallestDiskIsRefused) {
  // Diameters 0.4 to 1.6 <d>: a smallest radius of at least 0.2 <d>.
  const std::string text = "[sample]\nn = 16\n[[stage]]\nkind = \"aggregate\"\nstep_fraction = ";
  EXPECT_NO_THROW(parse(text + "0.15\n"));
  try {
    parse(text + "0.3\n");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "stage[0].step_fraction");
    EXPECT_NE(std::string(e.what()).find("more than the smallest radius"), std::string::npos) << e.what();
  }
  expect_refused(text + "9999999999999999999999999991.00\n", "stage[0].step_fraction");
}

// Found by fuzz_case_file (tests/fuzz/regressions/case_file/
// absurd_v_max_overflows_periodic_images): every key within its bounds, but
// initial speeds of 1.7e120 m/s carry the disks out of the periodic images
// in the first step. The run stops with one line saying so, exit 1, and no
// summary (a result of a sample that left the box is not a result).
TEST(cli_case_limits, DisksThatLeaveTheBoxStopTheRunWithAMessage) {
  TempDir tmp;
  const fs::path found =
      fs::path(CEMCD_SOURCE_DIR) / "tests/fuzz/regressions/case_file/absurd_v_max_overflows_periodic_images";
  const RunResult r = run_cemcd(
      {"run", found.string(), "--out", (tmp / "out").string(), "--set", "stage.0.max_time=0.01"}, tmp.path());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("the disks have left the sample"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out" / "summary.json"));
}

}  // namespace
}  // namespace cemcd::test
