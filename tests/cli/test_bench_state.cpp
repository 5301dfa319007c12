// `cemcd bench --state`: the solvers' work-precision benchmark on a saved
// state. A step solved against a reference made by the same method and
// settings has no error at its end (the same bits), a looser solve has one
// that the records show falling, and bad options are refused with one line.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

using namespace cemcd::test;
namespace fs = std::filesystem;

namespace {

// A small saved state: three disks on the bottom wall, the top one sliding
// off the others, after a few steps (its checkpoint.bin is what --state reads).
fs::path stack_state(const TempDir& tmp) {
  write_text(tmp / "stack.toml", R"([world]
gravity = [0.0, -9.81]
bottom_wall = 0.0
[contact]
h = 0.0
sigma_a = 0.0
mu_s = 0.3
mu_r = 0.0
bond = "never"
[solver]
dt = 1e-4
[[disk]]
x = 0.1
y = 0.006
r = 0.006
[[disk]]
x = 0.1
y = 0.016
r = 0.004
[[disk]]
x = 0.1025
y = 0.02464582
r = 0.005
[[stage]]
kind = "steps"
steps = 5
)");
  run_ok(tmp / "stack.toml", tmp / "run", tmp.path());
  return tmp / "run";
}

nlohmann::json bench(const fs::path& state, const TempDir& tmp, std::vector<std::string> extra) {
  std::vector<std::string> args = {"bench", "--state", state.string(), "--json"};
  args.insert(args.end(), extra.begin(), extra.end());
  const RunResult r = run_cemcd(args, tmp.path());
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST(cli_bench_state, ASolveMeasuredAgainstItsOwnReferenceEndsWithoutError) {
  TempDir tmp;
  const fs::path state = stack_state(tmp);
  const std::vector<std::string> tight = {"--method", "nlgs_proximal", "--set", "solver.tol=1e-13", "--set",
                                          "solver.tol_max=1e-12", "--set", "solver.max_iter=100000"};
  std::vector<std::string> make = tight;
  make.push_back("--make-reference");
  const nlohmann::json ref = bench(state, tmp, make);
  ASSERT_TRUE(fs::exists(state / "reference.bin"));
  EXPECT_TRUE(ref["ok"].get<bool>()) << ref.dump();
  EXPECT_LE(ref["a"]["residual"].get<double>(), 1e-10);
  EXPECT_LE(ref["velocity_agreement"].get<double>(), 1e-8);  // from the warm start and from zero

  const nlohmann::json same = bench(state, tmp, tight);
  EXPECT_EQ(same["velocity_error"].get<double>(), 0.0);  // the same bits
  EXPECT_EQ(same["stress_error"].get<double>(), 0.0);

}

TEST(cli_bench_state, TheRecordsFollowASolveToItsReference) {
  // The committed 400-disk fixture, its reference made here with a budget
  // of 20,000 sweeps (ok is then false: not the point), and the same solve
  // measured against it: its records start with an error and end with none
  // (the same bits), the work and the CPU time only grow, and the velocity
  // error is below its first value from half-way on.
  TempDir tmp;
  const fs::path state = tmp / "fixture";
  fs::create_directories(state);
  fs::copy_file(fs::path(CEMCD_SOURCE_DIR) / "reference/solver/fixtures/cem_break_400/state.bin", state / "state.bin");
  const std::vector<std::string> solve = {"--method", "nlgs_proximal", "--set", "solver.tol=1e-13", "--set",
                                          "solver.tol_max=1e-11", "--set", "solver.max_iter=20000"};
  std::vector<std::string> make = solve;
  make.insert(make.end(), {"--make-reference", "--force-reference"});
  bench(state, tmp, make);
  std::vector<std::string> measured = solve;
  measured.insert(measured.end(), {"--record-ratio", "1.5"});
  const nlohmann::json run = bench(state, tmp, measured);
  const auto& recs = run["records"];
  ASSERT_GE(recs.size(), 5u);
  const double first = recs.front()["velocity_error"].get<double>();
  EXPECT_GT(first, 0.0);
  EXPECT_EQ(recs.back()["velocity_error"].get<double>(), 0.0);
  EXPECT_EQ(run["velocity_error"].get<double>(), 0.0);
  double last_cpu = 0.0;
  int last_sweeps = 0;
  for (const auto& r : recs) {
    EXPECT_GE(r["cpu_s"].get<double>(), last_cpu);
    EXPECT_GE(r["sweeps"].get<int>(), last_sweeps);
    if (r["sweeps"].get<int>() >= 10000) {
      EXPECT_LT(r["velocity_error"].get<double>(), first);
    }
    last_cpu = r["cpu_s"].get<double>();
    last_sweeps = r["sweeps"].get<int>();
  }
}

TEST(cli_bench_state, BadOptionsAreRefusedWithOneLine) {
  TempDir tmp;
  const fs::path state = stack_state(tmp);
  const RunResult no_state = run_cemcd({"bench", "--state", (tmp / "nowhere").string()}, tmp.path());
  EXPECT_EQ(no_state.status, 2);
  EXPECT_EQ(no_state.err_lines().size(), 1u) << no_state.err;
  const RunResult bad_key = run_cemcd({"bench", "--state", state.string(), "--set", "solver.tolerance=1"}, tmp.path());
  EXPECT_EQ(bad_key.status, 2);
  EXPECT_NE(bad_key.err.find("solver.tolerance"), std::string::npos) << bad_key.err;
  const RunResult bad_value = run_cemcd({"bench", "--state", state.string(), "--set", "solver.dt=-1"}, tmp.path());
  EXPECT_EQ(bad_value.status, 2);
  EXPECT_NE(bad_value.err.find("solver.dt"), std::string::npos) << bad_value.err;
  const RunResult bad_method = run_cemcd({"bench", "--state", state.string(), "--method", "jacobi"}, tmp.path());
  EXPECT_EQ(bad_method.status, 2);
  EXPECT_NE(bad_method.err.find("--method"), std::string::npos) << bad_method.err;
}

TEST(cli_bench_state, AdmmAtItsDefaultsReachesTheCommittedReferencesWhereSweepsDoNot) {
  // The 400-disk cemented fixtures and their committed references
  // (reference/solver/README.md): solver.method = admm at its default
  // settings, with a budget of 6,000 iterations, ends within 1e-3 of the
  // reference's velocities; the NLGS on the same problem (nlgs_proximal)
  // with 6,000 sweeps is still more than 1e-2 away (docs/solver.md).
  for (const char* name : {"cem_peak_400", "cem_break_400"}) {
    SCOPED_TRACE(name);
    TempDir tmp;
    const fs::path fixture = fs::path(CEMCD_SOURCE_DIR) / "reference/solver/fixtures" / name;
    const std::vector<std::string> budget = {"--set", "solver.tol=1e-9", "--set", "solver.tol_max=1e-7",
                                             "--set", "solver.max_iter=6000"};
    std::vector<std::string> admm = {"--method", "admm"};
    admm.insert(admm.end(), budget.begin(), budget.end());
    std::vector<std::string> sweeps = {"--method", "nlgs_proximal"};
    sweeps.insert(sweeps.end(), budget.begin(), budget.end());
    const nlohmann::json a = bench(fixture, tmp, admm);
    const nlohmann::json s = bench(fixture, tmp, sweeps);
    EXPECT_LE(a["velocity_error"].get<double>(), 1e-3);
    EXPECT_GT(s["velocity_error"].get<double>(), 1e-2);
    EXPECT_LE(a["residual"].get<double>(), s["residual"].get<double>());
  }
}
