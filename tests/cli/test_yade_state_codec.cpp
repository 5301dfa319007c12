// The YADE plugin's saved state (yade_plugin/src/bridge.cpp, no YADE header:
// built here): it round-trips, and a damaged, truncated or inconsistent save
// is refused before anything is restored; a save from before the CRC
// ("cemcd-yade-1:") is still read.
#include <gtest/gtest.h>

#include <string>

#include "bridge.hpp"
#include "cemcd/crc64.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"

namespace cemcd::test {
namespace {
using yade_bridge::EngineSnapshot;

EngineSnapshot snapshot() {
  SampleDef sd;
  sd.n = 16;
  sd.seed = 2;
  sd.d_min = sd.d_max = sd.spacing = 1.0;
  WorldDef def;
  generate_sample(sd, def);
  World w(def);
  EngineSnapshot s;
  s.spec.kind = StageKind::Aggregate;
  s.progress = begin_stage(w, s.spec, s.laws, s.protocol);
  for (int k = 0; k < 10; ++k) advance_stage(w, s.spec, s.laws, s.progress);
  s.state = w.state();
  s.stage_active = true;
  s.ref_height = 0.05;
  return s;
}

TEST(cli_yade_state_codec, RoundTripsAndEndsWithItsCrc) {
  const EngineSnapshot s = snapshot();
  const std::string text = yade_bridge::encode(s);
  EXPECT_EQ(text.rfind("cemcd-yade-2:", 0), 0u);
  ASSERT_GT(text.size(), 17u);
  EXPECT_EQ(text[text.size() - 17], '~');
  const EngineSnapshot back = yade_bridge::decode(text);
  EXPECT_EQ(yade_bridge::encode(back), text);
  EXPECT_EQ(back.state.contacts.size(), s.state.contacts.size());
  EXPECT_EQ(back.ref_height, 0.05);
}

TEST(cli_yade_state_codec, EveryChangedCharacterAndTruncationIsRefused) {
  const std::string text = yade_bridge::encode(snapshot());
  std::size_t refused = 0;
  for (std::size_t k = 0; k < text.size(); ++k) {
    std::string damaged = text;
    // Another character of the same kind (a hex digit stays a hex digit: only the CRC can tell).
    damaged[k] = (damaged[k] == '0') ? '1' : (damaged[k] == 'f' ? 'e' : static_cast<char>(damaged[k] ^ 1));
    try {
      yade_bridge::decode(damaged);
    } catch (const std::runtime_error&) {
      ++refused;
    }
  }
  EXPECT_EQ(refused, text.size());
  for (std::size_t n = 0; n < text.size(); n += 7) EXPECT_THROW(yade_bridge::decode(text.substr(0, n)), std::runtime_error);
  EXPECT_THROW(yade_bridge::decode(text + "0"), std::runtime_error);
}

TEST(cli_yade_state_codec, ASaveFromBeforeTheCrcIsStillRead) {
  const std::string text = yade_bridge::encode(snapshot());
  const std::string old = "cemcd-yade-1:" + text.substr(13, text.size() - 13 - 17);
  EXPECT_EQ(yade_bridge::encode(yade_bridge::decode(old)), text);
}

TEST(cli_yade_state_codec, AnInconsistentStateWithARightCrcIsRefused) {
  EngineSnapshot s = snapshot();
  ASSERT_FALSE(s.state.contacts.empty());
  s.state.contacts[0].i = 999;
  try {
    yade_bridge::decode(yade_bridge::encode(s));
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("inconsistent"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cemcd::test
