// Bond ruptures by cause and the contact fabric through `cemcd run`: a bond
// pulled apart is counted once, as tension; on the 64-disk protocol
// (tests/cli/cases/protocol.toml) every stage's causes add up to its
// ruptures and the stages to the run's, the shear's ruptures split into
// those inside the final band and outside it, the last profile's per-layer
// counts add up to the shear's, the fabric sectors to its contacts, and
// [output] every_step_to_gamma writes a shear row every step below it.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string> kCauses = {"tension", "sliding", "rolling", "mixed", "stuck"};

std::int64_t value(const json& q) { return q.at("value").get<std::int64_t>(); }

std::int64_t sum_of_causes(const json& breaks) {
  std::int64_t n = 0;
  for (const std::string& c : kCauses) n += value(breaks.at(c));
  return n;
}

void expect_fabric_adds_up(const json& f, std::int64_t n_contacts, const std::string& where) {
  SCOPED_TRACE(where);
  const int sectors = static_cast<int>(value(f.at("sectors")));
  std::int64_t parts = 0;
  for (const char* part : {"bonded", "unbonded", "all"}) {
    const json& p = f.at(part);
    const auto counts = p.at("counts").at("value").get<std::vector<std::int64_t>>();
    ASSERT_EQ(static_cast<int>(counts.size()), sectors) << part;
    std::int64_t n = 0;
    for (std::int64_t c : counts) n += c;
    EXPECT_EQ(n, value(p.at("n"))) << part;
    const double a = p.at("anisotropy").at("value").get<double>();
    EXPECT_GE(a, 0.0) << part;
    EXPECT_LE(a, 2.0 + 1e-12) << part;
    if (std::string(part) != "all") parts += n;
  }
  EXPECT_EQ(parts, value(f.at("all").at("n")));
  EXPECT_LE(value(f.at("all").at("n")), n_contacts) << "disk-disk contacts only";
  EXPECT_GT(value(f.at("all").at("n")), 0);
}

}  // namespace

TEST(cli_breaks, ABondPulledApartIsCountedOnceAsTension) {
  TempDir tmp;
  run_ok(fs::path(CEMCD_SOURCE_DIR) / "examples" / "bonded_pair_pull.toml", tmp / "out", tmp.path());
  const json s = json::parse(read_text(tmp / "out" / "summary.json"));
  EXPECT_EQ(value(s.at("bonds_broken")), 1);
  const json& b = s.at("stages").at(0).at("bond_breaks");
  EXPECT_EQ(value(b.at("tension")), 1);
  EXPECT_EQ(value(b.at("total")), 1);
  EXPECT_EQ(sum_of_causes(b), 1);
}

TEST(cli_breaks, ProtocolCountsAddUpByStageLayerBandAndFabric) {
  TempDir tmp;
  const fs::path out = tmp / "out";
  run_ok(case_path("protocol.toml"), out, tmp.path(), {"--set", "output.every_step_to_gamma=0.01"});
  const json s = json::parse(read_text(out / "summary.json"));
  std::int64_t run_total = 0;
  const json* shear = nullptr;
  for (const json& st : s.at("stages")) {
    SCOPED_TRACE(st.at("kind").get<std::string>());
    const json& b = st.at("bond_breaks");
    EXPECT_EQ(sum_of_causes(b), value(b.at("total")));
    run_total += value(b.at("total"));
    expect_fabric_adds_up(st.at("fabric"), value(st.at("n_contacts")), "end");
    if (st.at("kind") == "shear") shear = &st;
  }
  EXPECT_EQ(run_total, value(s.at("bonds_broken"))) << "every rupture of the run in one stage's count";
  ASSERT_NE(shear, nullptr);
  const json& sh = *shear;
  expect_fabric_adds_up(sh.at("fabric_start"), value(s.at("stages").at(2).at("n_contacts")), "shear start");
  // The shear start is the confinement's end: the same contacts.
  EXPECT_EQ(sh.at("fabric_start"), s.at("stages").at(2).at("fabric"));
  const std::int64_t shear_total = value(sh.at("bond_breaks").at("total"));
  EXPECT_GT(shear_total, 0) << "the shear breaks bonds";
  for (const std::string& c : kCauses)
    EXPECT_EQ(value(sh.at("bond_breaks_in_band").at(c)) + value(sh.at("bond_breaks_outside_band").at(c)),
              value(sh.at("bond_breaks").at(c)))
        << c;
  // The last profile: its layers' counts are the shear's, cause by cause.
  const auto lines = lines_of(read_text(out / "profile.csv"));
  const auto header = split_csv(lines.at(0));
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < header.size(); ++k) col[header[k]] = k;
  const std::string last_gamma = split_csv(lines.back()).at(col.at("gamma"));
  std::map<std::string, std::int64_t> per_cause;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    const auto cells = split_csv(lines[k]);
    if (cells.at(col.at("gamma")) != last_gamma) continue;
    for (const std::string& c : kCauses) per_cause[c] += std::stoll(cells.at(col.at("broken_" + c)));
  }
  for (const std::string& c : kCauses) EXPECT_EQ(per_cause[c], value(sh.at("bond_breaks").at(c))) << c;
  // A row every step while gamma < 0.01, then every 0.005 of gamma.
  const auto series = lines_of(read_text(out / "series.csv"));
  const auto sh_header = split_csv(series.at(0));
  std::size_t step_col = 0, stage_col = 0, gamma_col = 0;
  for (std::size_t k = 0; k < sh_header.size(); ++k) {
    if (sh_header[k] == "step") step_col = k;
    if (sh_header[k] == "stage") stage_col = k;
    if (sh_header[k] == "gamma") gamma_col = k;
  }
  std::vector<std::pair<long, double>> rows;
  for (std::size_t k = 1; k < series.size(); ++k) {
    const auto cells = split_csv(series[k]);
    if (cells.at(stage_col) == "shear") rows.push_back({std::stol(cells.at(step_col)), number(cells.at(gamma_col))});
  }
  ASSERT_GT(rows.size(), 10u);
  int every_step = 0;
  for (std::size_t k = 1; k < rows.size() && rows[k].second < 0.01; ++k) {
    EXPECT_EQ(rows[k].first, rows[k - 1].first + 1) << "gamma " << rows[k].second;
    ++every_step;
  }
  EXPECT_GT(every_step, 20) << "dense rows at small gamma";
  const auto after = std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.second >= 0.011; });
  ASSERT_NE(after, rows.end());
  ASSERT_NE(after + 1, rows.end());
  EXPECT_GT((after + 1)->first - after->first, 1) << "sparse rows beyond it";
}

}  // namespace cemcd::test
