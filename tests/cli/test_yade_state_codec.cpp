// The YADE plugin's saved state (yade_plugin/src/bridge.cpp, no YADE header:
// built here): it round-trips, and a damaged, truncated or inconsistent save
// is refused before anything is restored; a save of the raw formats 1-2 is
// refused with one line that says what to do.
#include <gtest/gtest.h>

#include <string>

#include "bridge.hpp"
#include "cemcd/crc64.hpp"
#include "cemcd/protocol.hpp"
#include "cemcd/sample.hpp"
#include "cemcd/state_codec.hpp"

namespace cemcd::test {
namespace {
using yade_bridge::EngineSnapshot;

std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out.push_back(digits[c >> 4]);
    out.push_back(digits[c & 15]);
  }
  return out;
}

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
  EXPECT_EQ(text.rfind("cemcd-yade-3:", 0), 0u);
  ASSERT_GT(text.size(), 17u);
  EXPECT_EQ(text[text.size() - 17], '~');
  const EngineSnapshot back = yade_bridge::decode(text);
  EXPECT_EQ(yade_bridge::encode(back), text);
  EXPECT_EQ(back.state.contacts.size(), s.state.contacts.size());
  EXPECT_EQ(back.ref_height, 0.05);
  // The state part is the core's codec, the bytes of a checkpoint's state.
  EXPECT_NE(text.find(hex(encode_world_state(s.state, kStateVersion))), std::string::npos);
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

TEST(cli_yade_state_codec, ARawSaveOfFormatsOneAndTwoIsRefusedInOneLine) {
  const std::string text = yade_bridge::encode(snapshot());
  for (const char* raw : {"cemcd-yade-1:", "cemcd-yade-2:"}) {
    try {
      yade_bridge::decode(raw + text.substr(13));
      FAIL() << "accepted " << raw;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("format ") + raw[11]), std::string::npos) << what;
      EXPECT_NE(what.find("rebuild it from its script"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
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
