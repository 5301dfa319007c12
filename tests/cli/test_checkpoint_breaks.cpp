// checkpoint.bin version 10: the last step's ruptures (WorldState::
// last_breaks) and the book's ruptures by cause, shear ruptures and start
// fabric read back as saved; a state without any is written as version 9 or
// older, to the bytes cemcd wrote before them.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "checkpoint.hpp"
#include "cemcd/sample.hpp"

namespace cemcd::test {
namespace {

WorldState small_state() {
  SampleDef sd;
  sd.n = 16;
  sd.seed = 5;
  WorldDef def;
  generate_sample(sd, def);
  return World(def).state();
}

}  // namespace

TEST(cli_checkpoint_breaks, RupturesAndFabricNeedVersion10AndReadBackAsSaved) {
  WorldState s = small_state();
  const std::string plain = cli::encode_checkpoint(7, s, cli::RunBook{});
  EXPECT_LE(static_cast<unsigned char>(plain[8]), cli::kVersionWithoutBreaks);
  EXPECT_EQ(kStateVersionWithBreaks, 10u);
  EXPECT_EQ(cli::kCheckpointVersion, 11u);

  BondBreak b;
  b.x = 0.0125;
  b.y = -0.5;
  b.nx = 0.6f;
  b.ny = -0.8f;
  b.cause = BreakCause::Mixed;
  s.last_breaks = {b};
  cli::RunBook book;
  book.stage_breaks.by_cause[static_cast<int>(BreakCause::Tension)] = 3;
  book.stage_breaks.by_cause[static_cast<int>(BreakCause::Stuck)] = 2;
  book.shear_breaks = {{0.25f, static_cast<std::uint8_t>(BreakCause::Sliding)},
                       {0.75f, static_cast<std::uint8_t>(BreakCause::Rolling)}};
  book.shear_start_fabric = "{\"sectors\":18}";
  const std::string v10 = cli::encode_checkpoint(7, s, book);
  EXPECT_EQ(static_cast<unsigned char>(v10[8]), kStateVersionWithBreaks);  // the admm settings at their defaults
  const cli::Checkpoint c = cli::decode_checkpoint(v10);
  ASSERT_EQ(c.world.last_breaks.size(), 1u);
  EXPECT_EQ(c.world.last_breaks[0].x, 0.0125);
  EXPECT_EQ(c.world.last_breaks[0].y, -0.5);
  EXPECT_EQ(c.world.last_breaks[0].nx, 0.6f);
  EXPECT_EQ(c.world.last_breaks[0].ny, -0.8f);
  EXPECT_EQ(c.world.last_breaks[0].cause, BreakCause::Mixed);
  EXPECT_EQ(c.book.stage_breaks.by_cause[0], 3);
  EXPECT_EQ(c.book.stage_breaks.by_cause[4], 2);
  EXPECT_EQ(c.book.stage_breaks.total(), 5);
  ASSERT_EQ(c.book.shear_breaks.size(), 2u);
  EXPECT_EQ(c.book.shear_breaks[1].height, 0.75f);
  EXPECT_EQ(c.book.shear_breaks[1].cause, static_cast<std::uint8_t>(BreakCause::Rolling));
  // A non-default setting of version 11 needs version 11, and reads back.
  s.solver.admm_penalty = 0.02;
  const std::string v11 = cli::encode_checkpoint(7, s, book);
  EXPECT_EQ(static_cast<unsigned char>(v11[8]), 11u);
  EXPECT_EQ(cli::decode_checkpoint(v11).world.solver.admm_penalty, 0.02);
  EXPECT_EQ(c.book.shear_start_fabric, "{\"sectors\":18}");
  // Saved again, the same bytes.
  EXPECT_EQ(cli::encode_checkpoint(7, c.world, c.book), v10);
  // Only the book's tally in use: version 10 too (it is not in older formats).
  s.last_breaks.clear();
  cli::RunBook tally_only;
  tally_only.stage_breaks.by_cause[1] = 1;
  EXPECT_EQ(static_cast<unsigned char>(cli::encode_checkpoint(7, s, tally_only)[8]), cli::kCheckpointVersion);
}

}  // namespace cemcd::test
