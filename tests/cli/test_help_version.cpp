// `cemcd --version`, `cemcd --help`, `cemcd run --help`: the version line and
// a line for every key of the registry with its unit and default.
#include <gtest/gtest.h>

#include <string>

#include "cli_support.hpp"
#include "keys.hpp"

namespace cemcd::test {
namespace {

TEST(cli_help, VersionPrintsTheVersion) {
  TempDir tmp;
  const RunResult r = run_cemcd({"--version"}, tmp.path());
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, std::string("cemcd ") + CEMCD_VERSION + "\n");
  EXPECT_EQ(std::string(CEMCD_VERSION), "0.1.0");
}

// Each key has a line "  KEY  TYPE  UNIT  DEFAULT  meaning" under its table.
void expect_every_key(const std::string& help) {
  const auto lines = lines_of(help);
  for (const auto& k : cli::KeyRegistry::get().keys()) {
    const auto& table = cli::KeyRegistry::get().find_table(k.table)->is_array ? "[[" + k.table + "]]"
                                                                             : "[" + k.table + "]";
    bool in_table = false, found = false;
    for (const auto& line : lines) {
      if (line.rfind("[", 0) == 0) in_table = line.rfind(table, 0) == 0;
      if (in_table && line.rfind("  " + k.key + " ", 0) == 0 &&
          line.find(" " + k.unit + " ") != std::string::npos &&
          line.find(" " + k.default_text + " ") != std::string::npos)
        found = true;
    }
    EXPECT_TRUE(found) << k.table << "." << k.key << " (unit " << k.unit << ", default " << k.default_text
                       << ") not listed in:\n" << help;
  }
  for (const auto& s : cli::KeyRegistry::get().stage_kinds())
    EXPECT_NE(help.find("  " + s.name + " "), std::string::npos) << "stage kind " << s.name;
}

TEST(cli_help, HelpListsEveryKey) {
  TempDir tmp;
  const RunResult r = run_cemcd({"--help"}, tmp.path());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("run"), std::string::npos);
  expect_every_key(r.out);
}

TEST(cli_help, RunHelpListsEveryKey) {
  TempDir tmp;
  const RunResult r = run_cemcd({"run", "--help"}, tmp.path());
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--out"), std::string::npos);
  EXPECT_NE(r.out.find("--set"), std::string::npos);
  expect_every_key(r.out);
}

TEST(cli_help, NoSubcommandIsAnError) {
  TempDir tmp;
  const RunResult r = run_cemcd({}, tmp.path());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
}

TEST(cli_help, RunWithoutOutIsAnError) {
  TempDir tmp;
  const RunResult r = run_cemcd({"run", case_path("stack.toml").string()}, tmp.path());
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace cemcd::test
