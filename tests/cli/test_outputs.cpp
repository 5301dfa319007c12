// `cemcd run` on valid cases: the four files a run writes (README) with their exact
// header lines, row counts, finite numbers, wall ids, normals from i to j;
// determinism; --set changing the result.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;

const char* const kBodiesHeader = "id,x,y,theta,vx,vy,w,r";
const char* const kContactsHeader = "i,j,nx,ny,fn,ft,m,bonded,gap";
const std::vector<std::string> kSeriesSpecColumns = {
    "step", "time", "stage", "gamma", "p_star", "q_star", "sxx", "syy", "sxy", "eps_p", "eps_q",
    "void_ratio", "y_wall", "x_wall", "n_contacts", "n_bonded", "kappa", "iterations"};

bool finite_number(const std::string& cell) {
  try {
    size_t used = 0;
    const double v = std::stod(cell, &used);
    return used == cell.size() && std::isfinite(v);
  } catch (...) {
    return false;
  }
}

// Rows of a CSV file as maps column -> cell, after checking the header.
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file, std::vector<std::string>* header_out = nullptr) {
  const auto lines = lines_of(read_text(file));
  EXPECT_FALSE(lines.empty()) << file;
  std::vector<std::map<std::string, std::string>> rows;
  if (lines.empty()) return rows;
  const auto header = split_csv(lines[0]);
  if (header_out) *header_out = header;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto cells = split_csv(lines[k]);
    EXPECT_EQ(cells.size(), header.size()) << file << " line " << k + 1 << ": " << lines[k];
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

std::string first_line(const fs::path& file) {
  const auto lines = lines_of(read_text(file));
  return lines.empty() ? std::string() : lines[0];
}

TEST(cli_outputs, StackWritesTheFourFiles) {
  TempDir tmp;
  const auto out = tmp / "out";
  run_ok(case_path("stack.toml"), out, tmp.path());
  // The four files of a run, the case as run, and (added, the format allows more
  // files) the last checkpoint and the VTK frames; no temporary left.
  EXPECT_EQ(entries(out), (std::vector<std::string>{"bodies.csv", "case_resolved.toml", "checkpoint.bin",
                                                    "contacts.csv", "series.csv", "summary.json", "vtk"}));

  // bodies.csv
  EXPECT_EQ(first_line(out / "bodies.csv"), kBodiesHeader);
  const auto bodies = read_csv(out / "bodies.csv");
  ASSERT_EQ(bodies.size(), 2u);
  std::map<int, std::pair<double, double>> centre;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    EXPECT_EQ(bodies[k].at("id"), std::to_string(k));
    for (const auto& [col, cell] : bodies[k]) EXPECT_TRUE(finite_number(cell)) << col << " = " << cell;
    EXPECT_DOUBLE_EQ(number(bodies[k].at("r")), 0.005);
    centre[static_cast<int>(k)] = {number(bodies[k].at("x")), number(bodies[k].at("y"))};
  }

  // contacts.csv: disk 0 - bottom wall, disk 0 - disk 1, disk 1 - top wall.
  EXPECT_EQ(first_line(out / "contacts.csv"), kContactsHeader);
  const auto contacts = read_csv(out / "contacts.csv");
  std::set<std::pair<int, int>> pairs;
  for (const auto& c : contacts) {
    for (const auto& [col, cell] : c) EXPECT_TRUE(finite_number(cell)) << col << " = " << cell;
    const int i = std::stoi(c.at("i")), j = std::stoi(c.at("j"));
    pairs.insert({i, j});
    const double nx = number(c.at("nx")), ny = number(c.at("ny"));
    EXPECT_NEAR(std::hypot(nx, ny), 1.0, 1e-12);
    EXPECT_TRUE(c.at("bonded") == "0" || c.at("bonded") == "1") << c.at("bonded");
    if (j == -1) {  // bottom wall: below i
      EXPECT_NEAR(nx, 0.0, 1e-12);
      EXPECT_NEAR(ny, -1.0, 1e-12);
    } else if (j == -2) {  // top wall: above i
      EXPECT_NEAR(nx, 0.0, 1e-12);
      EXPECT_NEAR(ny, 1.0, 1e-12);
    } else {  // from i's centre towards j's
      const double dx = centre[j].first - centre[i].first, dy = centre[j].second - centre[i].second;
      EXPECT_NEAR(nx, dx / std::hypot(dx, dy), 1e-9);
      EXPECT_NEAR(ny, dy / std::hypot(dx, dy), 1e-9);
    }
  }
  EXPECT_EQ(pairs, (std::set<std::pair<int, int>>{{0, -1}, {0, 1}, {1, -2}}));
  EXPECT_EQ(contacts.size(), 3u);
  // At rest, each disk in equilibrium under its weight (compression positive;
  // the bonded top wall may pull, so the split between the walls is open).
  const double weight = 2600.0 * M_PI * 0.005 * 0.005 * 9.81;  // N/m, one disk
  std::map<int, double> fn_with;  // j -> fn
  for (const auto& c : contacts) fn_with[std::stoi(c.at("j"))] = number(c.at("fn"));
  EXPECT_NEAR(fn_with[-1] - fn_with[1], weight, 1e-3 * weight);  // disk 0
  EXPECT_NEAR(fn_with[1] - fn_with[-2], weight, 1e-3 * weight);  // disk 1

  // series.csv: the fixed columns first, in order; a row per step; all defined.
  std::vector<std::string> header;
  const auto series = read_csv(out / "series.csv", &header);
  ASSERT_GE(header.size(), kSeriesSpecColumns.size());
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + kSeriesSpecColumns.size()), kSeriesSpecColumns);
  ASSERT_EQ(series.size(), 20u);
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& row = series[k];
    for (const auto& col : kSeriesSpecColumns) {
      if (col == "stage") continue;
      EXPECT_TRUE(finite_number(row.at(col))) << "row " << k << " " << col << " = '" << row.at(col) << "'";
    }
    EXPECT_EQ(row.at("stage"), "steps");
    EXPECT_EQ(row.at("step"), std::to_string(k + 1));
    EXPECT_NEAR(number(row.at("time")), 1e-4 * static_cast<double>(k + 1), 1e-15);
    EXPECT_EQ(row.at("n_contacts"), "3");
    EXPECT_DOUBLE_EQ(number(row.at("y_wall")), 0.02);
    EXPECT_DOUBLE_EQ(number(row.at("x_wall")), 0.0);
    EXPECT_DOUBLE_EQ(number(row.at("gamma")), 0.0);
    EXPECT_NEAR(number(row.at("void_ratio")), 0.03 * 0.02 / (2.0 * M_PI * 0.005 * 0.005) - 1.0, 1e-12);
  }
  // Weight carried by the walls: syy > 0 (compression), p* > 0.
  EXPECT_GT(number(series.back().at("syy")), 0.0);
  EXPECT_GT(number(series.back().at("p_star")), 0.0);

  // summary.json: every value with its unit.
  const auto summary = nlohmann::json::parse(read_text(out / "summary.json"));
  EXPECT_EQ(summary.at("steps").at("value"), 20);
  EXPECT_EQ(summary.at("steps").at("unit"), "dimensionless");
  EXPECT_EQ(summary.at("time").at("unit"), "s");
  EXPECT_NEAR(summary.at("time").at("value").get<double>(), 20 * 1e-4, 1e-15);
  EXPECT_EQ(summary.at("n_contacts").at("value"), 3);
  EXPECT_EQ(summary.at("unconverged_steps").at("value"), 0);
  for (const auto& [name, value] : summary.items()) {
    if (name == "cemcd_version" || name == "stages") continue;
    ASSERT_TRUE(value.is_object()) << name;
    EXPECT_TRUE(value.contains("value")) << name;
    ASSERT_TRUE(value.contains("unit")) << name;
    EXPECT_FALSE(value.at("unit").get<std::string>().empty()) << name;
  }
  ASSERT_EQ(summary.at("stages").size(), 1u);
  EXPECT_EQ(summary.at("stages")[0].at("kind"), "steps");
}

TEST(cli_outputs, SameCaseTwiceGivesIdenticalFiles) {
  TempDir tmp;
  run_ok(case_path("column.toml"), tmp / "a", tmp.path());
  run_ok(case_path("column.toml"), tmp / "b", tmp.path());
  for (const char* name : {"bodies.csv", "contacts.csv", "series.csv", "summary.json", "case_resolved.toml"}) {
    const std::string a = read_text(tmp / "a" / name), b = read_text(tmp / "b" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_TRUE(a == b) << name << " differs between two runs of the same case";
  }
}

TEST(cli_outputs, ColumnRowsFollowOutputEveryAndStages) {
  TempDir tmp;
  run_ok(case_path("column.toml"), tmp / "out", tmp.path());
  const auto series = read_csv(tmp / "out" / "series.csv");
  ASSERT_EQ(series.size(), 20u);  // 150/10 + 50/10
  for (std::size_t k = 0; k < series.size(); ++k) EXPECT_EQ(series[k].at("step"), std::to_string(10 * (k + 1)));
  EXPECT_EQ(read_csv(tmp / "out" / "bodies.csv").size(), 5u);
  const auto summary = nlohmann::json::parse(read_text(tmp / "out" / "summary.json"));
  ASSERT_EQ(summary.at("stages").size(), 2u);
  EXPECT_EQ(summary.at("stages")[1].at("end_step").at("value"), 200);
}

TEST(cli_outputs, SetTimeStepChangesTheResult) {
  TempDir tmp;
  run_ok(case_path("column.toml"), tmp / "a", tmp.path());
  run_ok(case_path("column.toml"), tmp / "b", tmp.path(), {"--set", "solver.dt=5e-5"});
  EXPECT_NE(read_text(tmp / "a" / "bodies.csv"), read_text(tmp / "b" / "bodies.csv"));
  const auto summary = nlohmann::json::parse(read_text(tmp / "b" / "summary.json"));
  EXPECT_DOUBLE_EQ(summary.at("dt").at("value").get<double>(), 5e-5);
  EXPECT_NEAR(summary.at("time").at("value").get<double>(), 200 * 5e-5, 1e-12);
}

TEST(cli_outputs, SetStageStepsAndOutputEvery) {
  TempDir tmp;
  run_ok(case_path("stack.toml"), tmp / "out", tmp.path(), {"--set", "output.every=3"});
  auto series = read_csv(tmp / "out" / "series.csv");
  std::vector<std::string> steps;
  for (const auto& row : series) steps.push_back(row.at("step"));
  EXPECT_EQ(steps, (std::vector<std::string>{"3", "6", "9", "12", "15", "18", "20"}));

  // Re-running into the same folder replaces the files.
  run_ok(case_path("stack.toml"), tmp / "out", tmp.path(), {"--set", "stage.0.steps=5"});
  EXPECT_EQ(read_csv(tmp / "out" / "series.csv").size(), 5u);
  EXPECT_EQ(entries(tmp / "out").size(), 7u);  // the files of StackWritesTheFourFiles, no temporary
  EXPECT_EQ(entries(tmp / "out" / "vtk"),
            (std::vector<std::string>{"contacts.pvd", "contacts_5.vtp", "disks.pvd", "disks_5.vtp"}));
}

TEST(cli_outputs, UndefinedQuantitiesAreEmpty) {
  TempDir tmp;
  run_ok(case_path("free_disk.toml"), tmp / "out", tmp.path());
  const auto series = read_csv(tmp / "out" / "series.csv");
  ASSERT_EQ(series.size(), 5u);
  for (const auto& row : series) {
    for (const char* col : {"gamma", "p_star", "q_star", "sxx", "syy", "sxy", "eps_p", "eps_q", "void_ratio",
                            "y_wall", "x_wall", "kappa"})
      EXPECT_EQ(row.at(col), "") << col;
    EXPECT_EQ(row.at("n_contacts"), "0");
    EXPECT_TRUE(finite_number(row.at("time")));
  }
  EXPECT_EQ(read_csv(tmp / "out" / "contacts.csv").size(), 0u);
  const auto summary = nlohmann::json::parse(read_text(tmp / "out" / "summary.json"));
  EXPECT_TRUE(summary.at("p_star").at("value").is_null());
}

TEST(cli_outputs, CreatesNestedOutputFolder) {
  TempDir tmp;
  run_ok(case_path("stack.toml"), tmp / "a" / "b" / "c", tmp.path());
  EXPECT_TRUE(fs::exists(tmp / "a" / "b" / "c" / "summary.json"));
}

// Every example runs: the short ones to their end, the long ones (the
// protocol on hundreds of disks, minutes) for their first 300 steps, stopped
// as by a kill (--stop-after-steps), which leaves a checkpoint to resume from.
TEST(cli_outputs, ExamplesRun) {
  for (const auto& e : fs::directory_iterator(fs::path(CEMCD_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".toml") continue;
    TempDir tmp;
    SCOPED_TRACE(e.path().string());
    run_ok(e.path(), tmp / "out", tmp.path(), {"--stop-after-steps", "300"});
    EXPECT_TRUE(fs::exists(tmp / "out" / "summary.json") || fs::exists(tmp / "out" / "checkpoint.bin"));
  }
}

}  // namespace
}  // namespace cemcd::test
