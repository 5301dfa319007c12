// The progress line: stage, step, gamma, sweeps, and the time left (shear:
// to gamma_max; a stage with a max_time: an upper bound; otherwise unknown).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <thread>

#include "progress.hpp"

using namespace cemcd::cli;

namespace {

// Two updates some wall time apart; the second line.
std::string second_line(ProgressPoint a, ProgressPoint b) {
  std::ostringstream out;
  Progress p(out, 0.0);
  p.update("stage 1/1 confine", a);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  out.str("");
  p.update("stage 1/1 confine", b);
  return out.str();
}

double seconds_left(const std::string& line) {
  const auto k = line.find('~');
  return k == std::string::npos ? -1.0 : std::stod(line.substr(k + 1));
}

}  // namespace

TEST(Progress, CriterionStageWithMaxTimeGivesAnUpperBound) {
  ProgressPoint a, b;
  a.stage_step = 10;
  a.time_s = 100.0;
  a.iterations = 40;
  b = a;
  b.stage_step = 20;
  b.time_s = 101.0;  // 1 s of simulated time in the interval ...
  a.time_limit_s = b.time_limit_s = 201.0;  // ... and 100 s to go: about 100 intervals
  const std::string line = second_line(a, b);
  EXPECT_NE(line.find("cemcd: stage 1/1 confine: step 20, t = 101 s, 40 sweeps"), std::string::npos) << line;
  EXPECT_NE(line.find("at most ~"), std::string::npos) << line;
  const double left = seconds_left(line);
  // 100 intervals of at least 20 ms (a slow machine: longer, never shorter)
  EXPECT_GE(left, 1.5) << line;
  EXPECT_LT(left, 60.0) << line;
}

TEST(Progress, CriterionStageWithoutMaxTimeIsUnknown) {
  ProgressPoint a, b;
  a.time_s = 1.0;
  b.stage_step = 5;
  b.time_s = 2.0;
  EXPECT_NE(second_line(a, b).find("time left unknown"), std::string::npos);
}

TEST(Progress, ShearStageFromTheRateOfGamma) {
  ProgressPoint a, b;
  a.gamma = 0.1;
  a.gamma_max = 1.1;
  b = a;
  b.gamma = 0.1001;  // 1e-4 per interval, 0.9999 to go: 9999 intervals of at least 20 ms
  b.stage_step = 3;
  a.time_limit_s = b.time_limit_s = 1e9;  // gamma has precedence over max_time
  const std::string line = second_line(a, b);
  EXPECT_NE(line.find("gamma = 0.1001/1.1"), std::string::npos) << line;
  EXPECT_NE(line.find("s left in this stage"), std::string::npos) << line;
  EXPECT_EQ(line.find("at most"), std::string::npos) << line;
  EXPECT_GE(seconds_left(line), 150.0) << line;
  EXPECT_LT(seconds_left(line), 1e5) << line;
}

TEST(Progress, TimeLeftCountsTheSlowIntervalsToo) {
  // A slow interval (>= 200 ms for 1e-4 of gamma), then a fast one (>= 20 ms for
  // 1e-2): the time left is at the rate of both, (t1 + t2) / (1e-4 + 1e-2),
  // not at the last interval's alone (which would give about 20 times less).
  std::ostringstream out;
  Progress p(out, 0.0);
  ProgressPoint a;
  a.gamma = 0.1;
  a.gamma_max = 1.1;
  p.update("stage 1/1 shear", a);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  a.stage_step = 1;
  a.gamma = 0.1001;
  p.update("stage 1/1 shear", a);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  out.str("");
  a.stage_step = 2;
  a.gamma = 0.1101;
  p.update("stage 1/1 shear", a);
  const std::string line = out.str();
  const double rest = 1.1 - 0.1101;
  EXPECT_GE(seconds_left(line), 0.99 * rest * 0.22 / 0.0101) << line;
  EXPECT_LT(seconds_left(line), 1e5) << line;
}
