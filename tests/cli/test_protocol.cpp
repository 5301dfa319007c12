// The paper's protocol through `cemcd run` (tests/cli/cases/protocol.toml:
// [sample] of 64 disks, aggregate, densify, confine, shear to gamma 0.25):
// series rows of the four stages, profile.csv, the summary's shear figures,
// VTK frames that parse, byte-identical outputs for the same case, and
// --resume after --stop-after-steps or after a SIGKILL giving the very bytes
// of an uninterrupted run; the default bounds of a stage that sets none
// (a torn sample, a criterion never met).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cemcd/protocol.hpp"
#include "checkpoint.hpp"
#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kSeriesSpecColumns = {
    "step", "time", "stage", "gamma", "p_star", "q_star", "sxx", "syy", "sxy", "eps_p", "eps_q",
    "void_ratio", "y_wall", "x_wall", "n_contacts", "n_bonded", "kappa", "iterations"};
const char* const kProfileHeader =
    "stage,gamma,layer,y_lo,y_hi,y_over_ywall,x_over_xwall,void_ratio,kappa,n_disks,n_contacts,n_bonded,"
    "broken_tension,broken_sliding,broken_rolling,broken_mixed,broken_stuck";
constexpr int kDisks = 64;
constexpr double kGammaMax = 0.25;

fs::path protocol_case() { return case_path("protocol.toml"); }

void run_protocol(const fs::path& out, const fs::path& scratch, const std::vector<std::string>& extra = {}) {
  run_ok(protocol_case(), out, scratch, extra);
}

std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file, std::vector<std::string>* header) {
  const auto lines = lines_of(read_text(file));
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  *header = split_csv(lines[0]);
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto cells = split_csv(lines[k]);
    EXPECT_EQ(cells.size(), header->size()) << file << " line " << k + 1;
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header->size() && c < cells.size(); ++c) row[(*header)[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

// Every regular file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = read_text(e.path());
  return files;
}

void expect_same_tree(const fs::path& a, const fs::path& b) {
  const auto ta = tree(a), tb = tree(b);
  std::vector<std::string> na, nb;
  for (const auto& [n, _] : ta) na.push_back(n);
  for (const auto& [n, _] : tb) nb.push_back(n);
  ASSERT_EQ(na, nb) << "different files in " << a << " and " << b;
  for (const auto& [name, bytes] : ta) EXPECT_TRUE(bytes == tb.at(name)) << name << " differs";
}

// The stage end steps of a finished run, from its summary.
std::vector<std::int64_t> stage_end_steps(const fs::path& out) {
  const json s = json::parse(read_text(out / "summary.json"));
  std::vector<std::int64_t> ends;
  for (const auto& st : s.at("stages")) ends.push_back(st.at("end_step").at("value").get<std::int64_t>());
  return ends;
}

TEST(cli_protocol, FullProtocolWritesRowsProfileSummaryAndVtk) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  run_protocol(out, tmp.path());
  for (const auto& name : entries(out)) EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));

  // --- series.csv ---
  std::vector<std::string> header;
  const auto rows = read_csv(out / "series.csv", &header);
  ASSERT_GE(header.size(), kSeriesSpecColumns.size());
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + kSeriesSpecColumns.size()),
            kSeriesSpecColumns);
  const std::set<std::string> columns(header.begin(), header.end());
  for (const char* c : {"sigma_star", "v_wall", "wall_force_y", "inertia_number", "band_thickness_d",
                        "band_void_ratio", "band_kappa"})
    EXPECT_TRUE(columns.count(c)) << c;
  // The four stages in order, each with rows.
  std::vector<std::string> order;
  for (const auto& r : rows)
    if (order.empty() || order.back() != r.at("stage")) order.push_back(r.at("stage"));
  EXPECT_EQ(order, (std::vector<std::string>{"aggregate", "densify", "confine", "shear"}));
  const auto ends = stage_end_steps(out);
  ASSERT_EQ(ends.size(), 4u);

  std::vector<const std::map<std::string, std::string>*> shear;
  std::int64_t previous_step = 0;
  for (const auto& r : rows) {
    const std::int64_t step = std::stoll(r.at("step"));
    EXPECT_GT(step, previous_step);
    previous_step = step;
    const std::string& kind = r.at("stage");
    if (!r.at("kappa").empty()) {
      EXPECT_GE(number(r.at("kappa")), 0.0);
      EXPECT_LE(number(r.at("kappa")), 1.0);
    }
    EXPECT_GT(number(r.at("void_ratio")), 0.0);
    if (kind == "aggregate") {
      EXPECT_EQ(r.at("sigma_star"), "");  // the wall is held
      EXPECT_EQ(r.at("inertia_number"), "");
      EXPECT_TRUE(step % 100 == 0 || step == ends[0]) << step;
    } else if (kind == "densify") {
      EXPECT_DOUBLE_EQ(number(r.at("sigma_star")), 0.01);
      EXPECT_TRUE((step - ends[0]) % 100 == 0 || step == ends[1]) << step;
    } else if (kind == "confine") {
      EXPECT_DOUBLE_EQ(number(r.at("sigma_star")), 0.02);
    } else {
      EXPECT_DOUBLE_EQ(number(r.at("sigma_star")), 0.02);
      shear.push_back(&r);
    }
  }
  // Shear rows at every 0.005 of gamma from the shear start, and at the end.
  ASSERT_GE(shear.size(), 49u);
  EXPECT_LE(shear.size(), 51u);
  for (std::size_t k = 0; k < shear.size(); ++k) {
    const auto& r = *shear[k];
    const double gamma = number(r.at("gamma"));
    if (k + 1 < shear.size()) {
      EXPECT_GE(gamma, 0.005 * static_cast<double>(k + 1) - 1e-12) << k;
      EXPECT_LT(gamma, 0.005 * static_cast<double>(k + 2)) << k;
    } else {
      EXPECT_GE(gamma, kGammaMax);
    }
    // Strains from the stage start: gamma = x_wall / y_wall.
    EXPECT_NEAR(gamma, number(r.at("x_wall")) / number(r.at("y_wall")), 1e-12);
    EXPECT_GT(number(r.at("v_wall")), 0.0);
    const double inertia = number(r.at("inertia_number"));
    EXPECT_GT(inertia, 0.0);
    EXPECT_LT(inertia, 0.1);
    const double band = number(r.at("band_thickness_d"));
    EXPECT_GT(band, 0.0);
    EXPECT_LE(band, number(r.at("y_wall")) / 0.01 + 1e-9);
  }
  EXPECT_LT(std::abs(number(shear.front()->at("eps_p"))), 0.05);

  // --- profile.csv ---
  std::vector<std::string> pheader;
  const auto prows = read_csv(out / "profile.csv", &pheader);
  EXPECT_EQ(lines_of(read_text(out / "profile.csv"))[0], kProfileHeader);
  std::map<std::string, int> disks_per_profile;
  std::vector<std::string> gammas;
  for (const auto& r : prows) {
    EXPECT_EQ(r.at("stage"), "3");
    if (gammas.empty() || gammas.back() != r.at("gamma")) {
      gammas.push_back(r.at("gamma"));
      EXPECT_EQ(r.at("layer"), "0");
    }
    disks_per_profile[r.at("gamma")] += std::stoi(r.at("n_disks"));
    const double y = number(r.at("y_over_ywall"));
    EXPECT_GT(y, 0.0);
    EXPECT_LT(y, 1.0);
    EXPECT_LT(number(r.at("y_lo")), number(r.at("y_hi")));
    if (!r.at("kappa").empty()) {
      EXPECT_LE(number(r.at("kappa")), 1.0);
    }
    (void)number(r.at("x_over_xwall"));
  }
  ASSERT_EQ(gammas.size(), 3u);  // gamma 0.1, 0.2 and the end
  EXPECT_NEAR(number(gammas[0]), 0.1, 0.005);
  EXPECT_NEAR(number(gammas[1]), 0.2, 0.005);
  EXPECT_GE(number(gammas[2]), kGammaMax);
  for (const auto& [g, n] : disks_per_profile) EXPECT_EQ(n, kDisks) << g;

  // --- summary.json ---
  const json s = json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(s.at("disks").at("value"), kDisks);
  EXPECT_EQ(s.at("profiles").at("value"), 3);
  EXPECT_EQ(s.at("series_rows").at("value").get<std::size_t>(), rows.size());
  const auto& stages = s.at("stages");
  ASSERT_EQ(stages.size(), 4u);
  const std::vector<std::string> kinds = {"aggregate", "densify", "confine", "shear"};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& st = stages[i];
    EXPECT_EQ(st.at("kind"), kinds[i]);
    EXPECT_EQ(st.at("index"), i);
    EXPECT_TRUE(st.at("timed_out").is_boolean());
    EXPECT_TRUE(st.at("criterion_met").is_boolean());
    for (const char* k : {"steps", "time", "dt", "void_ratio", "p_star", "q_star", "kappa", "coordination"}) {
      ASSERT_TRUE(st.contains(k)) << kinds[i] << " " << k;
      EXPECT_FALSE(st.at(k).at("unit").get<std::string>().empty());
    }
    EXPECT_GT(st.at("dt").at("value").get<double>(), 0.0);
  }
  for (std::size_t i : {1, 2}) {
    const auto& eq = stages[i].at("equilibrium");
    for (const char* k : {"rms_speed_ratio", "wall_speed_ratio", "force_ratio", "calm_steps"})
      EXPECT_TRUE(eq.at(k).at("value").is_number()) << k;
    if (stages[i].at("criterion_met").get<bool>()) {
      EXPECT_LE(eq.at("rms_speed_ratio").at("value").get<double>(), 1e-2);
    }
  }
  const auto& sh = stages[3];
  for (const char* k : {"peak_q_star", "peak_p_star", "peak_eps_q", "peak_gamma", "d_eps_p", "d_eps_q",
                        "steady_q_star", "steady_p_star", "steady_ratio", "band_thickness_d", "band_void_ratio",
                        "band_kappa", "inertia_number", "v_wall"}) {
    ASSERT_TRUE(sh.contains(k)) << k;
    EXPECT_TRUE(sh.at(k).at("value").is_number()) << k;
    EXPECT_EQ(sh.at(k).at("unit"), k == std::string("v_wall") ? "m/s" : "dimensionless") << k;
  }
  EXPECT_EQ(sh.at("dilatancy_angle").at("unit"), "degrees");
  EXPECT_TRUE(sh.at("band_note").is_string());
  EXPECT_GT(sh.at("peak_q_star").at("value").get<double>(), 0.0);
  EXPECT_GE(sh.at("peak_q_star").at("value").get<double>(), sh.at("steady_q_star").at("value").get<double>());
  EXPECT_GT(sh.at("band_thickness_d").at("value").get<double>(), 0.0);
  EXPECT_GT(sh.at("band_void_ratio").at("value").get<double>(), 0.0);
  const double kappa = sh.at("band_kappa").at("value").get<double>();
  EXPECT_GE(kappa, 0.0);
  EXPECT_LE(kappa, 1.0);
  EXPECT_GT(sh.at("inertia_number").at("value").get<double>(), 0.0);
  EXPECT_GE(sh.at("gamma").at("value").get<double>(), kGammaMax);

  // --- VTK: well-formed XML, sizes right; a frame at each stage's end and every 1000 steps ---
  const fs::path script = fs::path(CEMCD_SOURCE_DIR) / "tests/cli/check_vtk.py";
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + out.string() + "' > '" +
                          (tmp / "vtk.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(tmp / "vtk.txt");
  const auto vtk_lines = lines_of(read_text(tmp / "vtk.txt"));
  ASSERT_FALSE(vtk_lines.empty());
  EXPECT_EQ(vtk_lines.back(), "ok");
  std::map<std::int64_t, std::pair<int, int>> frames;  // step -> (disks, lines)
  for (std::size_t k = 0; k + 1 < vtk_lines.size(); ++k) {
    std::istringstream in(vtk_lines[k]);
    std::int64_t step = 0;
    int disks = 0, lines = 0;
    in >> step >> disks >> lines;
    frames[step] = {disks, lines};
    EXPECT_EQ(disks, kDisks) << step;
  }
  for (std::int64_t e : ends) EXPECT_TRUE(frames.count(e)) << "no frame at the stage end " << e;
  for (std::int64_t k = 1000; k < ends.back(); k += 1000) EXPECT_TRUE(frames.count(k)) << k;
  EXPECT_EQ(frames.size(), ends.size() + static_cast<std::size_t>((ends.back() - 1) / 1000));
  const int final_contacts = static_cast<int>(lines_of(read_text(out / "contacts.csv")).size()) - 1;
  EXPECT_EQ(frames.at(ends.back()).second, final_contacts);
}

TEST(cli_protocol, SameCaseTwiceIsByteIdentical) {
  TempDir tmp;
  run_protocol(tmp / "a", tmp.path());
  run_protocol(tmp / "b", tmp.path());
  expect_same_tree(tmp / "a", tmp / "b");
}

// Stops as if killed at a mid-aggregate step, at the end of densify, inside
// the shear (not at a checkpoint interval); resumes; every file equal.
TEST(cli_protocol, StopAndResumeGivesTheSameBytes) {
  TempDir tmp;
  const fs::path ref = tmp / "ref";
  run_protocol(ref, tmp.path());
  const auto ends = stage_end_steps(ref);
  ASSERT_EQ(ends.size(), 4u);
  const std::int64_t in_shear = (ends[2] + ends[3]) / 2 / 100 * 100 + 37;
  ASSERT_LT(in_shear, ends[3]);
  for (const std::int64_t stop : {std::int64_t{150}, ends[1], in_shear}) {
    SCOPED_TRACE("stop after step " + std::to_string(stop));
    const fs::path out = tmp / ("stop" + std::to_string(stop));
    const RunResult r = run_cemcd({"run", protocol_case().string(), "--out", out.string(), "--stop-after-steps",
                                   std::to_string(stop)},
                                  tmp.path());
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("stopped after step " + std::to_string(stop)), std::string::npos) << r.err;
    // Not finalized: the streamed files under their temporary names, no summary.
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    EXPECT_FALSE(fs::exists(out / "series.csv"));
    EXPECT_TRUE(fs::exists(out / "series.csv.tmp"));
    EXPECT_TRUE(fs::exists(out / "profile.csv.tmp"));
    const cli::Checkpoint c = cli::read_checkpoint(out / "checkpoint.bin");
    EXPECT_EQ(c.world.counters.step, stop);
    run_protocol(out, tmp.path(), {"--resume"});
    expect_same_tree(ref, out);
  }
  // Resuming a finished run writes the same results again.
  const fs::path last = tmp / ("stop" + std::to_string(in_shear));
  run_protocol(last, tmp.path(), {"--resume"});
  expect_same_tree(ref, last);
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv;
    static std::string exe = CEMCD_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(CEMCD_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

// Sends `sig` to the run `pid` (writing into `out`) once a checkpoint inside
// the shear stage (stage 4) exists, and waits for it to end. False if the run
// ended by itself first or nothing came within 2 minutes. *step: the
// checkpoint's step when the signal was sent.
bool signal_inside_shear(pid_t pid, const fs::path& out, int sig, int* status, std::int64_t* step) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, status, WNOHANG) == pid) return false;  // ended by itself: too late
    if (fs::exists(out / "checkpoint.bin")) {
      try {
        const cli::Checkpoint c = cli::read_checkpoint(out / "checkpoint.bin");
        if (c.book.stage_index == 3 && c.book.stage_begun) {
          *step = c.world.counters.step;
          kill(pid, sig);
          waitpid(pid, status, 0);
          return true;
        }
      } catch (const cli::CheckpointError&) {
        // read while being replaced (rename is atomic, so this should not happen): try again
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// SIGKILL once a checkpoint inside the shear stage exists, then --resume.
TEST(cli_protocol, KillAndResumeGivesTheSameBytes) {
  TempDir tmp;
  const fs::path ref = tmp / "ref", out = tmp / "killed";
  run_protocol(ref, tmp.path());
  const pid_t pid = spawn({"run", protocol_case().string(), "--out", out.string()}, tmp / "killed.log");
  ASSERT_GT(pid, 0);
  int status = 0;
  std::int64_t step = 0;
  const bool killed = signal_inside_shear(pid, out, SIGKILL, &status, &step) && WIFSIGNALED(status) &&
                      WTERMSIG(status) == SIGKILL;
  ASSERT_TRUE(killed) << "the run was not killed inside the shear stage: " << read_text(tmp / "killed.log");
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "series.csv.tmp"));
  run_protocol(out, tmp.path(), {"--resume"});
  expect_same_tree(ref, out);
}

// SIGTERM (what the study runner and most batch systems send; Ctrl-C is
// SIGINT, handled alike) inside the shear stage: the run writes a checkpoint
// of the step under way, says so and exits 128 + 15; --resume then gives the
// uninterrupted run's bytes.
TEST(cli_protocol, SigtermCheckpointsAndResumeGivesTheSameBytes) {
  TempDir tmp;
  const fs::path ref = tmp / "ref", out = tmp / "term";
  run_protocol(ref, tmp.path());
  const pid_t pid = spawn({"run", protocol_case().string(), "--out", out.string()}, tmp / "term.log");
  ASSERT_GT(pid, 0);
  int status = 0;
  std::int64_t step_when_sent = 0;
  const bool sent = signal_inside_shear(pid, out, SIGTERM, &status, &step_when_sent);
  const std::string log = read_text(tmp / "term.log");
  ASSERT_TRUE(sent) << "the run ended before the shear stage: " << log;
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping: " << log;
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_NE(log.find("interrupted (SIGTERM) after step"), std::string::npos) << log;
  EXPECT_NE(log.find("--resume"), std::string::npos) << log;
  // The checkpoint is of the last step, not the last periodic one.
  const cli::Checkpoint c = cli::read_checkpoint(out / "checkpoint.bin");
  EXPECT_GE(c.world.counters.step, step_when_sent);
  EXPECT_NE(log.find("after step " + std::to_string(c.world.counters.step) + ";"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "series.csv.tmp"));
  run_protocol(out, tmp.path(), {"--resume"});
  expect_same_tree(ref, out);
}

// [output] every, layer_height, checkpoint_every = 0 on a short protocol.
TEST(cli_protocol, OutputKeysSetRowsLayersAndCheckpoints) {
  TempDir tmp;
  write_text(tmp / "case.toml",
             "[sample]\nn = 36\nseed = 5\n"
             "[[stage]]\nkind = \"aggregate\"\nmax_time = 0.5\n"
             "[[stage]]\nkind = \"confine\"\nsigma_star = 0.02\nspeed_tol = 0.05\nwindow_steps = 5\nmax_time = 2\n"
             "[[stage]]\nkind = \"shear\"\nsigma_star = 0.02\ngamma_max = 0.12\n"
             "[output]\nevery = 7\nlayer_height = 0.02\ncheckpoint_every = 0\n");
  const fs::path out = tmp / "out";
  const RunResult r = run_cemcd({"run", (tmp / "case.toml").string(), "--out", out.string()}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));
  const auto ends = stage_end_steps(out);
  ASSERT_EQ(ends.size(), 3u);
  std::vector<std::string> header;
  std::int64_t shear_rows = 0;
  for (const auto& row : read_csv(out / "series.csv", &header)) {
    const std::int64_t step = std::stoll(row.at("step"));
    const std::int64_t start = row.at("stage") == "aggregate" ? 0 : row.at("stage") == "confine" ? ends[0] : ends[1];
    const std::int64_t end = row.at("stage") == "aggregate" ? ends[0] : row.at("stage") == "confine" ? ends[1] : ends[2];
    EXPECT_TRUE((step - start) % 7 == 0 || step == end) << row.at("stage") << " " << step;
    if (row.at("stage") == "shear") ++shear_rows;
  }
  EXPECT_EQ(shear_rows, (ends[2] - ends[1] - 1) / 7 + 1);
  // Layers of 0.02 m: as many as fit in the sample height (rounded up), in each profile.
  const json s = json::parse(read_text(out / "summary.json"));
  std::vector<std::string> pheader;
  std::map<std::string, std::vector<std::map<std::string, std::string>>> profiles;  // gamma -> layers
  for (const auto& row : read_csv(out / "profile.csv", &pheader)) profiles[row.at("gamma")].push_back(row);
  EXPECT_EQ(profiles.size(), 2u);  // gamma 0.1 and the end
  for (const auto& [gamma, layers] : profiles) {
    const double height = number(layers.back().at("y_hi")) - number(layers.front().at("y_lo"));
    EXPECT_EQ(layers.size(), static_cast<std::size_t>(std::ceil(height / 0.02 - 1e-9))) << gamma;
  }
  EXPECT_EQ(s.at("stages")[2].at("layer_height").at("value"), 0.02);
}

// A confinement and a shear pulling at sigma* = -1 (about ten times the
// sample's tensile strength) tear the sample: each stage stops at the first
// step past 1.5 times its start height, flagged torn, its criterion not met,
// long before its max_time. The shear sets max_height_ratio = 1.5; the
// confinement sets none and gets the default bound under tension
// (kDefaultTornHeightRatio, 1.5). The bottom wall is at y = 0, so y_wall is
// the height.
TEST(cli_protocol, TornSampleStopsItsStage) {
  ASSERT_EQ(kDefaultTornHeightRatio, 1.5);
  TempDir tmp;
  const fs::path out = tmp / "out";
  run_protocol(out, tmp.path(),
         {"--set", "stage.2.sigma_star=-1", "--set", "stage.3.sigma_star=-1", "--set", "stage.3.max_height_ratio=1.5",
          "--set", "stage.3.max_time=20"});
  const json s = json::parse(read_text(out / "summary.json"));
  const auto& st = s.at("stages");
  ASSERT_EQ(st.size(), 4u);
  EXPECT_FALSE(st[1].contains("torn"));  // only where max_height_ratio is set
  for (int k : {2, 3}) {
    SCOPED_TRACE(st[k].at("kind").get<std::string>());
    EXPECT_TRUE(st[k].at("torn").get<bool>());
    EXPECT_FALSE(st[k].at("criterion_met").get<bool>());
    EXPECT_FALSE(st[k].at("timed_out").get<bool>());
    EXPECT_DOUBLE_EQ(st[k].at("max_height_ratio").at("value").get<double>(), 1.5);
    const double ratio = st[k].at("y_wall").at("value").get<double>() /
                         st[k - 1].at("y_wall").at("value").get<double>();
    EXPECT_GT(ratio, 1.5);
    EXPECT_LT(ratio, 2.0);
    EXPECT_LT(st[k].at("time").at("value").get<double>(), 1.0);  // of max_time 20 s
  }
}

// A confinement whose criterion is never met (tolerances no step can meet),
// with no max_time, stops after the default kDefaultMaxSteps steps, flagged
// timed_out, its bound (that many dt) in summary.json; a confinement under
// compression has no height bound (no `torn` in its summary).
TEST(cli_protocol, EquilibriumStageWithoutMaxTimeStopsAtTheDefaultBound) {
  TempDir tmp;
  write_text(tmp / "never.toml", R"(
[sample]
n = 4
seed = 1
[[stage]]
kind = "aggregate"
max_time = 0.05
[[stage]]
kind = "confine"
sigma_star = 0.02
speed_tol = 1e-300
force_tol = 1e-300
)");
  const fs::path out = tmp / "out";
  const RunResult r = run_cemcd({"run", (tmp / "never.toml").string(), "--out", out.string()}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  const json st = json::parse(read_text(out / "summary.json")).at("stages").at(1);
  EXPECT_EQ(st.at("steps").at("value").get<std::int64_t>(), kDefaultMaxSteps);
  EXPECT_TRUE(st.at("timed_out").get<bool>());
  EXPECT_FALSE(st.at("criterion_met").get<bool>());
  EXPECT_FALSE(st.contains("torn"));
  const double dt = st.at("dt").at("value").get<double>();
  EXPECT_NEAR(st.at("max_time").at("value").get<double>(), static_cast<double>(kDefaultMaxSteps) * dt, 1e-9 * dt);
  EXPECT_NEAR(st.at("time").at("value").get<double>(), static_cast<double>(kDefaultMaxSteps) * dt, 1e-3 * dt);
}

TEST(cli_protocol, ResumeOfAnotherCaseIsRejected) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  const RunResult stop =
      run_cemcd({"run", protocol_case().string(), "--out", out.string(), "--stop-after-steps", "50"}, tmp.path());
  ASSERT_EQ(stop.status, 0) << stop.err;
  const auto before = tree(out);
  const RunResult r = run_cemcd(
      {"run", protocol_case().string(), "--out", out.string(), "--resume", "--set", "stage.3.gamma_max=0.3"},
      tmp.path());
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_TRUE(tree(out) == before) << "the folder changed";
  // A damaged checkpoint: exit 2 naming --resume.
  write_text(out / "checkpoint.bin", read_text(out / "checkpoint.bin").substr(0, 100));
  const RunResult d = run_cemcd({"run", protocol_case().string(), "--out", out.string(), "--resume"}, tmp.path());
  EXPECT_EQ(d.status, 2);
  ASSERT_EQ(d.err_lines().size(), 1u) << d.err;
  EXPECT_NE(d.err.find("--resume"), std::string::npos) << d.err;
}

// The admm method keeps nothing between steps that a checkpoint lacks (its
// factorization's pattern and penalty are rebuilt every step): a run stopped
// and resumed writes the same bytes as one that was not.
TEST(cli_protocol, AdmmStopAndResumeGivesTheSameBytes) {
  TempDir tmp;
  const std::vector<std::string> admm = {"--set", "solver.method=admm", "--set", "solver.max_iter=3000"};
  auto run = [&](const fs::path& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"run", case_path("tiny_sample.toml").string(), "--out", out.string()};
    args.insert(args.end(), admm.begin(), admm.end());
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = run_cemcd(args, tmp.path());
    EXPECT_EQ(r.status, 0) << r.err;
  };
  run(tmp / "ref", {});
  const json s = json::parse(read_text(tmp / "ref" / "summary.json"));
  ASSERT_GT(s.at("steps").at("value").get<std::int64_t>(), 400);
  run(tmp / "stopped", {"--stop-after-steps", "237"});
  EXPECT_FALSE(fs::exists(tmp / "stopped" / "summary.json"));
  run(tmp / "stopped", {"--resume"});
  expect_same_tree(tmp / "ref", tmp / "stopped");
}

}  // namespace
}  // namespace cemcd::test
