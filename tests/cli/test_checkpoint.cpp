// checkpoint.bin in process: a saved world and book read back to the same
// bytes; a world restored from it continues bit for bit like the original;
// damaged files are refused with CheckpointError.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "cemcd/crc64.hpp"
#include "checkpoint.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "cli_support.hpp"

namespace cemcd::test {
namespace {
using cli::Checkpoint;
using cli::CheckpointError;
using cli::RunBook;

// A small sample, aggregated for a few steps, then sheared for a few.
struct Running {
  World world;
  ProtocolLaws laws;
  ProtocolState protocol;
  StageSpec spec;
  StageProgress progress;
  explicit Running(WorldDef def) : world(def) {}
};

WorldDef small_sample() {
  SampleDef sd;
  sd.n = 25;
  sd.seed = 11;
  WorldDef def;
  generate_sample(sd, def);
  return def;
}

RunBook some_book(const StageProgress& p) {
  RunBook b;
  b.stage_index = 3;
  b.stage_begun = true;
  b.stage_steps_done = 17;
  b.stage_time0_s = 0.25;
  b.tally.steps = 40;
  b.tally.max_iterations = 99;
  b.tally.sum_iterations = 1234.5;
  b.y_wall0_m = 0.08;
  b.last.iterations = 12;
  b.last.wall_force_y = -3.5;
  b.protocol.test_started = true;
  b.progress = p;
  b.next_row_k = 4;
  b.history = {{0.005, 1e-4, 0.005, 0.1, 0.02}, {0.01, 2e-4, 0.01, 0.11, 0.03}};
  b.series_rows = 9;
  b.series_bytes = 4321;
  b.vtk_frames = {{10, 0.1}, {20, 0.2}};
  b.stage_records = {"{\"index\":0}", "{\"index\":1,\"kind\":\"densify\"}"};
  return b;
}

TEST(cli_checkpoint, RoundTripAndBitIdenticalContinuation) {
  WorldDef def = small_sample();
  def.solver.threads = 2;  // format 6 keeps it; the split sweep continues bit for bit too
  Running a(def);
  a.spec.kind = StageKind::Shear;
  a.spec.sigma_star = 0.02;
  a.progress = begin_stage(a.world, a.spec, a.laws, a.protocol);
  for (int k = 0; k < 20; ++k) advance_stage(a.world, a.spec, a.laws, a.progress);
  const RunBook book = some_book(a.progress);
  const std::string bytes = cli::encode_checkpoint(42, a.world.state(), book);
  const Checkpoint c = cli::decode_checkpoint(bytes);
  EXPECT_EQ(c.case_hash, 42u);
  EXPECT_EQ(c.world.solver.threads, 2);
  EXPECT_EQ(cli::encode_checkpoint(c.case_hash, c.world, c.book), bytes);  // every field read back
  EXPECT_EQ(c.book.stage_records, book.stage_records);
  EXPECT_EQ(c.book.progress.x_start, a.progress.x_start);
  ASSERT_TRUE(c.book.y_wall0_m);
  EXPECT_EQ(*c.book.y_wall0_m, 0.08);

  // The restored world goes on exactly like the original.
  World b(c.world);
  StageProgress pb = c.book.progress;
  for (int k = 0; k < 30; ++k) {
    advance_stage(a.world, a.spec, a.laws, a.progress);
    advance_stage(b, a.spec, a.laws, pb);
  }
  EXPECT_EQ(cli::encode_checkpoint(0, a.world.state(), book), cli::encode_checkpoint(0, b.state(), book));
  EXPECT_EQ(a.progress.steps, pb.steps);
}

TEST(cli_checkpoint, WarmStartNeedsVersion8AndTheDefaultWritesVersion7) {
  // solver.warm_start = 1 (the default) is written as version 7, the bytes of
  // the cemcd before it: a sample remade now keeps the hash that the
  // `sample.from` cases and their checkpoints recorded.
  WorldDef def = small_sample();
  World full(def);
  const std::string v7 = cli::encode_checkpoint(1, full.state(), RunBook{});
  EXPECT_EQ(static_cast<unsigned char>(v7[8]), cli::kVersionWithoutWarmStart);
  EXPECT_EQ(cli::decode_checkpoint(v7).world.solver.warm_start, 1.0);
  def.solver.warm_start = 0.9;
  World partial(def);
  const std::string v8 = cli::encode_checkpoint(1, partial.state(), RunBook{});
  EXPECT_EQ(static_cast<unsigned char>(v8[8]), cli::kVersionWithoutMethod);
  EXPECT_EQ(v8.size(), v7.size() + sizeof(double));
  const Checkpoint c = cli::decode_checkpoint(v8);
  EXPECT_EQ(c.world.solver.warm_start, 0.9);
  EXPECT_EQ(cli::encode_checkpoint(1, c.world, c.book), v8);
}

TEST(cli_checkpoint, SolverMethodNeedsVersion9) {
  // Only a state whose method settings differ from the defaults needs
  // version 9; it round-trips field by field.
  WorldDef def = small_sample();
  def.solver.method = SolverMethod::Newton;
  def.solver.velocity_tol = 3e-5;
  def.solver.proximal_stiffness = 1e7;
  def.solver.newton_sweeps = 4;
  def.solver.newton_max_solves = 12;
  World w(def);
  const std::string v9 = cli::encode_checkpoint(1, w.state(), RunBook{});
  EXPECT_EQ(static_cast<unsigned char>(v9[8]), cli::kVersionWithoutBreaks);
  EXPECT_EQ(cli::kVersionWithoutBreaks, 9u);
  const SolverSettings s = cli::decode_checkpoint(v9).world.solver;
  EXPECT_EQ(s.method, SolverMethod::Newton);
  EXPECT_EQ(s.velocity_tol, 3e-5);
  EXPECT_EQ(s.proximal_stiffness, 1e7);
  EXPECT_EQ(s.newton_sweeps, 4);
  EXPECT_EQ(s.newton_max_solves, 12);
}

TEST(cli_checkpoint, DamagedFilesAreRefused) {
  World w(small_sample());
  const std::string bytes = cli::encode_checkpoint(1, w.state(), RunBook{});
  EXPECT_THROW(cli::decode_checkpoint(""), CheckpointError);
  EXPECT_THROW(cli::decode_checkpoint(bytes.substr(0, bytes.size() - 1)), CheckpointError);
  EXPECT_THROW(cli::decode_checkpoint(bytes.substr(0, bytes.size() / 2)), CheckpointError);
  EXPECT_THROW(cli::decode_checkpoint(bytes + "x"), CheckpointError);
  std::string magic = bytes;
  magic[0] = 'X';
  EXPECT_THROW(cli::decode_checkpoint(magic), CheckpointError);
  std::string version = bytes;  // a file of a later cemcd: its CRC is right
  version[8] = static_cast<char>(cli::kCheckpointVersion + 1);
  const std::uint64_t crc = crc64(version.data(), version.size() - 8);
  std::memcpy(version.data() + version.size() - 8, &crc, 8);
  try {
    cli::decode_checkpoint(version);
    ADD_FAILURE() << "another version was accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
  TempDir tmp;
  EXPECT_THROW(cli::read_checkpoint(tmp / "none.bin"), CheckpointError);
  cli::write_checkpoint(tmp / "c.bin", 5, w.state(), RunBook{});
  EXPECT_EQ(cli::read_checkpoint(tmp / "c.bin").case_hash, 5u);
  EXPECT_FALSE(std::filesystem::exists(tmp / "c.bin.tmp"));
}

TEST(cli_checkpoint, CaseHashTellsCasesApart) {
  EXPECT_EQ(cli::case_hash("a = 1\n"), cli::case_hash("a = 1\n"));
  EXPECT_NE(cli::case_hash("a = 1\n"), cli::case_hash("a = 2\n"));
}

}  // namespace
}  // namespace cemcd::test
