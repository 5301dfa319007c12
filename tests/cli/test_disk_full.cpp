// Disk full and unwritable outputs (docs/reliability.md), on real small
// file systems: a tmpfs of 256 KiB mounted in a private mount namespace
// (unshare; needs root, as the YADE tests do). A run that fills it stops
// with exit 1 and one line saying why and which checkpoint is intact; that
// checkpoint, resumed elsewhere, gives the bytes of an uninterrupted run. A
// read-only --out is refused before any work (exit 2).
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "checkpoint.hpp"
#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;

// Five disks under gravity, a row every step (~0.35 KB each), a checkpoint
// every 200 steps: 3000 steps write ~1 MB of series.csv.
const char* const kCase = R"(
[world]
gravity = [0.0, -9.81]
periodic_width = 0.06
bottom_wall = 0.0
top_wall = 0.08
[contact]
bond = "always"
[solver]
dt = 1e-4
[[disk]]
x = 0.010
y = 0.006
r = 0.006
[[disk]]
x = 0.025
y = 0.020
r = 0.004
vx = -0.2
vy = -0.6
[[disk]]
x = 0.040
y = 0.015
r = 0.005
vx = 0.3
[[disk]]
x = 0.050
y = 0.040
r = 0.007
[[disk]]
x = 0.030
y = 0.060
r = 0.0045
vy = -0.8
[[stage]]
kind = "steps"
steps = 3000
[output]
every = 1
checkpoint_every = 200
)";

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs `script` (sh) in a private mount namespace with $MNT a fresh tmpfs
// mounted with `options`; returns the shell's exit status (-1: no namespace).
int in_tmpfs(const fs::path& mnt, const std::string& options, const std::string& script) {
  fs::create_directories(mnt);
  const std::string inner = "mount -t tmpfs -o " + options + " tmpfs " + quote(mnt.string()) + " || exit 97; " + script;
  const std::string cmd = "MNT=" + quote(mnt.string()) + " EXE=" + quote(CEMCD_EXE) +
                          " unshare --mount --propagation private sh -c " + quote(inner) + " 2>/dev/null";
  const int raw = std::system(cmd.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

bool can_mount(const fs::path& scratch) {
  return geteuid() == 0 && in_tmpfs(scratch / "probe", "size=64k", "exit 0") == 0;
}

TEST(cli_disk_full, AFullDiskStopsWithAnIntactCheckpointThatResumesExactly) {
  TempDir tmp;
  if (!can_mount(tmp.path())) GTEST_SKIP() << "needs root and mount namespaces (unshare --mount)";
  const fs::path case_file = tmp / "case.toml";
  write_text(case_file, kCase);
  run_ok(case_file, tmp / "whole", tmp.path());  // the uninterrupted run

  const fs::path saved = tmp / "saved";
  const int rc = in_tmpfs(tmp / "mnt", "size=256k",
                          "\"$EXE\" run " + quote(case_file.string()) + " --out \"$MNT/out\" >" +
                              quote((tmp / "stdout").string()) + " 2>" + quote((tmp / "stderr").string()) +
                              "; echo $? >" + quote((tmp / "rc").string()) + "; cp -a \"$MNT/out\" " +
                              quote(saved.string()));
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(read_text(tmp / "rc"), "1\n");
  const std::vector<std::string> err = lines_of(read_text(tmp / "stderr"));
  ASSERT_FALSE(err.empty());
  const std::string& last = err.back();
  EXPECT_EQ(last.rfind("cemcd: error: cannot write ", 0), 0u) << last;
  EXPECT_NE(last.find("No space left on device"), std::string::npos) << last;
  EXPECT_NE(last.find("is intact: make room and continue with --resume"), std::string::npos) << last;

  // The checkpoint left: verified, at a checkpoint step, the one the message names.
  const cli::Checkpoint c = cli::read_checkpoint(saved / "checkpoint.bin");
  EXPECT_TRUE(c.verified);
  const std::int64_t step = c.world.counters.step;
  EXPECT_GT(step, 0);
  EXPECT_LT(step, 3000);
  EXPECT_EQ(step % 200, 0);
  EXPECT_NE(last.find("(step " + std::to_string(step) + ")"), std::string::npos) << last;
  EXPECT_FALSE(fs::exists(saved / "checkpoint.bin.tmp"));  // the failed one is removed, not left half-written
  EXPECT_FALSE(fs::exists(saved / "summary.json"));
  EXPECT_FALSE(fs::exists(saved / "series.csv"));

  // Resumed with room: every checkpointed step kept, the same bytes as the uninterrupted run.
  const RunResult r = run_cemcd({"run", case_file.string(), "--out", saved.string(), "--resume"}, tmp.path());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"series.csv", "bodies.csv", "contacts.csv", "summary.json", "case_resolved.toml"})
    EXPECT_EQ(read_text(saved / f), read_text(tmp / "whole" / f)) << f;
}

TEST(cli_disk_full, ADiskFullFromTheStartSaysThereIsNoCheckpoint) {
  TempDir tmp;
  if (!can_mount(tmp.path())) GTEST_SKIP() << "needs root and mount namespaces (unshare --mount)";
  const fs::path case_file = tmp / "case.toml";
  write_text(case_file, kCase);
  const int rc = in_tmpfs(tmp / "mnt", "size=64k",
                          "head -c 65536 /dev/zero > \"$MNT/filler\" 2>/dev/null; \"$EXE\" run " +
                              quote(case_file.string()) + " --out \"$MNT/out\" 2>" +
                              quote((tmp / "stderr").string()) + "; echo $? >" + quote((tmp / "rc").string()) +
                              "; ls -A \"$MNT/out\" >" + quote((tmp / "left").string()));
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(read_text(tmp / "rc"), "1\n");
  const std::string err = read_text(tmp / "stderr");
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_NE(err.find("no checkpoint was written yet: run the case again"), std::string::npos) << err;
  const std::string left = read_text(tmp / "left");  // what --resume would find: no final file, no checkpoint
  EXPECT_EQ(left.find("summary.json"), std::string::npos) << left;
  EXPECT_EQ(left.find("checkpoint.bin"), std::string::npos) << left;
}

TEST(cli_disk_full, AReadOnlyOutputIsRefusedBeforeAnyWork) {
  TempDir tmp;
  if (!can_mount(tmp.path())) GTEST_SKIP() << "needs root and mount namespaces (unshare --mount)";
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = in_tmpfs(tmp / "mnt", "ro,size=64k",
                          "\"$EXE\" run " + quote(case_path("tiny_sample.toml").string()) + " --out \"$MNT/a/b\" 2>" +
                              quote((tmp / "stderr").string()) + "; echo $? >" + quote((tmp / "rc").string()));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(rc, 0);
  EXPECT_EQ(read_text(tmp / "rc"), "2\n");
  const std::vector<std::string> err = lines_of(read_text(tmp / "stderr"));
  ASSERT_EQ(err.size(), 1u);
  EXPECT_NE(err[0].find("--out: cannot write into '" + (tmp / "mnt").string() + "' (Read-only file system)"),
            std::string::npos)
      << err[0];
  EXPECT_LT(seconds, 5.0);
}

}  // namespace
}  // namespace cemcd::test
