// Checkpoint integrity (docs/reliability.md): every byte of a checkpoint,
// flipped, in each part of the file (header, world settings, disks,
// contacts, counters, run book, trailer, CRC), and every truncation are
// refused before anything is restored; a file from before the CRC is still
// read and keeps the hash `[sample] from` recorded; restored states that
// are inconsistent are refused; every checkpoint committed to the repository
// passes these checks.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "cemcd/crc64.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "cemcd/world.hpp"
#include "checkpoint.hpp"
#include "cli_support.hpp"

namespace cemcd::test {
namespace {
namespace fs = std::filesystem;
using cli::CheckpointError;
using cli::RunBook;

// 25 equal disks on a touching grid, aggregated for 30 steps: contacts,
// bonded, with impulses.
WorldState running_state() {
  SampleDef sd;
  sd.n = 25;
  sd.seed = 5;
  sd.d_min = sd.d_max = sd.spacing = 1.0;
  WorldDef def;
  generate_sample(sd, def);
  World w(def);
  StageSpec spec;
  spec.kind = StageKind::Aggregate;
  ProtocolLaws laws;
  ProtocolState protocol;
  StageProgress p = begin_stage(w, spec, laws, protocol);
  for (int k = 0; k < 30; ++k) advance_stage(w, spec, laws, p);
  return w.state();
}

RunBook some_book() {
  RunBook b;
  b.stage_index = 1;
  b.tally.steps = 30;
  b.history = {{0.005, 1e-4, 0.005, 0.1, 0.02}};
  b.stage_records = {"{\"index\":0}"};
  return b;
}

// The offset of `needle` in `hay` (a test failure if absent).
std::size_t offset_of(const std::string& hay, const void* needle, std::size_t n) {
  const std::size_t at = hay.find(std::string(static_cast<const char*>(needle), n));
  EXPECT_NE(at, std::string::npos);
  return at;
}

// The parts of an encoded checkpoint, by their first byte (the vectors are
// written as a count, then their elements' bytes: found by content).
std::map<std::size_t, std::string> parts_of(const std::string& bytes, const WorldState& s) {
  const std::size_t ids = offset_of(bytes, s.disks.id.data(), s.disks.id.size() * 4) - 8;
  const std::size_t contacts = offset_of(bytes, s.contacts.data(), s.contacts.size() * sizeof(Contact)) - 8;
  const std::size_t counters = contacts + 8 + s.contacts.size() * sizeof(Contact);
  return {{0, "header"},
          {32, "world settings"},
          {ids, "disks"},
          {contacts, "contacts"},
          {counters, "counters"},
          {counters + 64, "run book"},
          {bytes.size() - 16, "trailer"},
          {bytes.size() - 8, "CRC"}};
}

TEST(cli_checkpoint_integrity, EveryFlippedByteInEveryPartIsRefused) {
  const WorldState s = running_state();
  ASSERT_GT(s.contacts.size(), 10u);
  const std::string bytes = cli::encode_checkpoint(7, s, some_book());
  ASSERT_EQ(bytes.substr(0, 8), "CEMCDCK2");
  EXPECT_NO_THROW(cli::decode_checkpoint(bytes));
  const auto parts = parts_of(bytes, s);
  std::map<std::string, int> refused, tried;
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    const std::string& part = std::prev(parts.upper_bound(k))->second;
    for (unsigned char mask : {0x01, 0x80, 0xff}) {  // lowest bit, highest bit, the whole byte
      std::string damaged = bytes;
      damaged[k] = static_cast<char>(damaged[k] ^ mask);
      ++tried[part];
      try {
        cli::decode_checkpoint(damaged);
      } catch (const CheckpointError&) {
        ++refused[part];
      }
    }
  }
  ASSERT_EQ(tried.size(), 8u);
  for (const auto& [part, n] : tried) {
    EXPECT_GT(n, 0) << part;
    EXPECT_EQ(refused[part], n) << part << ": a damaged byte was accepted";
  }
  RecordProperty("flips_refused", std::to_string(3 * bytes.size()));
}

TEST(cli_checkpoint_integrity, EveryTruncationAndExtensionIsRefused) {
  const std::string bytes = cli::encode_checkpoint(7, running_state(), some_book());
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(cli::decode_checkpoint(bytes.substr(0, n)), CheckpointError) << n;
  EXPECT_THROW(cli::decode_checkpoint(bytes + std::string(1, '\0')), CheckpointError);
  EXPECT_THROW(cli::decode_checkpoint(bytes + bytes), CheckpointError);
}

TEST(cli_checkpoint_integrity, TheCrcIsCheckedBeforeTheVersion) {
  std::string bytes = cli::encode_checkpoint(7, running_state(), some_book());
  bytes[8] = 99;  // a version nobody wrote: damage, and said so
  try {
    cli::decode_checkpoint(bytes);
    FAIL() << "accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("damaged"), std::string::npos) << e.what();
  }
}

// The file as cemcd wrote it before the CRC: magic CEMCDCKP, no CRC at the end.
std::string before_crc(const std::string& bytes) { return "CEMCDCKP" + bytes.substr(8, bytes.size() - 16); }

TEST(cli_checkpoint_integrity, AFileFromBeforeTheCrcIsReadUnverifiedWithTheSameHash) {
  const WorldState s = running_state();
  const std::string bytes = cli::encode_checkpoint(7, s, some_book());
  const std::string old = before_crc(bytes);
  const cli::Checkpoint a = cli::decode_checkpoint(bytes), b = cli::decode_checkpoint(old);
  EXPECT_TRUE(a.verified);
  EXPECT_FALSE(b.verified);
  EXPECT_EQ(cli::encode_checkpoint(b.case_hash, b.world, b.book), bytes);  // the same content
  EXPECT_EQ(cli::checkpoint_content_hash(bytes), cli::case_hash(old));
  EXPECT_EQ(cli::checkpoint_content_hash(old), cli::case_hash(old));
  // Its structure is still checked: a truncated old file is refused.
  EXPECT_THROW(cli::decode_checkpoint(old.substr(0, old.size() - 1)), CheckpointError);
}

// The content hash leaves the CRC out, so the hash a `[sample] from` records
// does not depend on the CRC. Pinned at format version 10, whose ruptures by
// cause are part of the sample's content (version 8 wrote 0x617b17822477fe7a):
// a change in the sample's bits or in the format shows here.
TEST(cli_checkpoint_integrity, ASampleMadeNowHasTheHashItsDependentRunsRecorded) {
  TempDir tmp;
  run_ok(case_path("tiny_sample.toml"), tmp / "out", tmp.path());
  const std::string bytes = read_text(tmp / "out" / "checkpoint.bin");
  EXPECT_EQ(bytes.substr(0, 8), "CEMCDCK2");
  EXPECT_EQ(cli::checkpoint_content_hash(bytes), 0xa372495e25b9c891ull);
}

TEST(cli_checkpoint_integrity, EveryCommittedCheckpointPassesTheChecks) {
  int checked = 0;
  for (const char* top : {"tests", "reference", "results"}) {
    for (const auto& e : fs::recursive_directory_iterator(fs::path(CEMCD_SOURCE_DIR) / top)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file() || (name != "checkpoint.bin" && name != "state.bin")) continue;
      if (e.path().string().find("/fuzz/") != std::string::npos) continue;  // the fuzz corpus holds damaged files
      SCOPED_TRACE(e.path().string());
      const cli::Checkpoint c = cli::read_checkpoint(e.path());
      EXPECT_NO_THROW(check_world_state(c.world));
      ++checked;
    }
  }
  EXPECT_GE(checked, 7);  // the six solver fixtures and tests/cli/cases/v4_sample
}

// A state that decodes (its CRC is right) but does not hold together.
TEST(cli_checkpoint_integrity, InconsistentStatesAreRefusedNamingWhat) {
  const WorldState good = running_state();
  EXPECT_NO_THROW(check_world_state(good));
  const std::size_t n = good.disks.size();
  const auto refused = [](WorldState s, const std::string& what) {
    try {
      World w(std::move(s));
      ADD_FAILURE() << "accepted: " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  WorldState s = good;
  s.contacts[3].j = static_cast<std::int32_t>(n);
  refused(s, "state: contact 3");
  s = good;
  s.contacts[2].i = -5;
  refused(s, "state: contact 2");
  s = good;
  std::swap(s.contacts[4], s.contacts[5]);
  refused(s, "not sorted");
  s = good;
  s.disks.id[1] = s.disks.id[0];
  refused(s, "state: disk 1");
  s = good;
  s.disks.x[7] = std::nan("");
  refused(s, "state: disk 7");
  s = good;
  s.disks.flags[2] = 64;
  refused(s, "unknown flags");
  s = good;
  s.disks.solver[3].iI = -1.0;
  refused(s, "state: disk 3");
  s = good;
  s.disks.r.pop_back();
  refused(s, "different lengths");
  s = good;
  s.contacts[0].impulse[1] = HUGE_VAL;
  refused(s, "state: contact 0");
  s = good;
  s.solver.max_iter = 0;
  refused(s, "solver.max_iter");
  s = good;
  s.density = 1e-320;
  refused(s, "world.density");
  s = good;
  s.disks.loads.push_back({static_cast<std::int32_t>(n), 1.0, 0.0, 0.0});
  refused(s, "state: loads");
  // Found by fuzz_checkpoint (tests/fuzz/regressions/checkpoint/periodic_image_beyond_16_bits):
  // a width of 3e-5 m put disks 3.6 million images apart, and the next
  // neighbour search threw std::overflow_error.
  s = good;
  ASSERT_TRUE(s.periodic);
  s.width = 3.189086914e-05;
  refused(s, "state: width");
  s = good;
  s.disks.x[4] = 16384.0 * s.width;
  refused(s, "periodic widths");
}

// Through the program: a damaged checkpoint is refused by --resume and by
// [sample] from with exit 2 and one line naming the file; nothing is touched.
class cli_damaged_checkpoint : public ::testing::Test {
 protected:
  TempDir tmp;
  fs::path out() const { return tmp / "out"; }
  void SetUp() override {
    // A run stopped mid-way (--stop-after-steps): its checkpoint is what --resume continues.
    const RunResult r = run_cemcd({"run", case_path("tiny_sample.toml").string(), "--out", out().string(),
                                   "--stop-after-steps", "150"},
                                  tmp.path());
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

TEST_F(cli_damaged_checkpoint, ResumeRefusesAFlippedByteAnywhere) {
  const fs::path file = out() / "checkpoint.bin";
  const std::string bytes = read_text(file);
  const std::string series = read_text(out() / "series.csv.tmp");
  for (double at : {0.0, 0.01, 0.3, 0.5, 0.9, 0.999}) {
    const auto k = static_cast<std::size_t>(at * static_cast<double>(bytes.size()));
    std::string damaged = bytes;
    damaged[k] = static_cast<char>(damaged[k] ^ 0x10);
    write_text(file, damaged);
    const RunResult r =
        run_cemcd({"run", case_path("tiny_sample.toml").string(), "--out", out().string(), "--resume"}, tmp.path());
    EXPECT_EQ(r.status, 2) << "byte " << k;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
    const bool said = r.err.find(k < 8 ? "not a cemcd checkpoint" : "damaged") != std::string::npos;
    EXPECT_TRUE(said) << r.err;
    EXPECT_EQ(read_text(file), damaged);  // nothing touched
    EXPECT_EQ(read_text(out() / "series.csv.tmp"), series);
  }
  write_text(file, bytes);  // intact again: resumes
  const RunResult r =
      run_cemcd({"run", case_path("tiny_sample.toml").string(), "--out", out().string(), "--resume"}, tmp.path());
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(cli_damaged_checkpoint, ResumeRefusesAConsistentCrcOverAnInconsistentState) {
  const fs::path file = out() / "checkpoint.bin";
  cli::Checkpoint c = cli::read_checkpoint(file);
  ASSERT_FALSE(c.world.contacts.empty());
  c.world.contacts.back().j = 1000000;  // as a buggy writer might: the CRC is right, the state is not
  write_text(file, cli::encode_checkpoint(c.case_hash, c.world, c.book));
  const RunResult r =
      run_cemcd({"run", case_path("tiny_sample.toml").string(), "--out", out().string(), "--resume"}, tmp.path());
  EXPECT_EQ(r.status, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("inconsistent"), std::string::npos) << r.err;
}

TEST_F(cli_damaged_checkpoint, SampleFromRefusesAFlippedByte) {
  // The finished run is a sample; its checkpoint damaged at 30 %, 50 % and 90 %.
  ASSERT_EQ(run_cemcd({"run", case_path("tiny_sample.toml").string(), "--out", out().string(), "--resume"},
                      tmp.path())
                .status,
            0);
  const fs::path file = out() / "checkpoint.bin";
  const std::string bytes = read_text(file);
  write_text(tmp / "from.toml",
             "[sample]\nfrom = \"out\"\n[[stage]]\nkind = \"confine\"\nsigma_star = 0.01\nmax_time = 0.01\n");
  for (double at : {0.3, 0.5, 0.9}) {
    std::string damaged = bytes;
    const auto k = static_cast<std::size_t>(at * static_cast<double>(bytes.size()));
    damaged[k] = static_cast<char>(damaged[k] ^ 0xff);
    write_text(file, damaged);
    const RunResult r = run_cemcd({"run", (tmp / "from.toml").string(), "--out", (tmp / "o").string()}, tmp.path());
    EXPECT_EQ(r.status, 2) << at;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find("sample.from"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp / "o"));
  }
}

}  // namespace
}  // namespace cemcd::test
