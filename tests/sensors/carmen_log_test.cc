#include "safevln/sensors/carmen_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "safevln/core/error.h"
#include "safevln/core/math.h"
#include "safevln/safety/occupancy_mask.h"

namespace safevln {
namespace {

const std::string kIntelLog =
    std::string(SAFEVLN_SHARED_DATA) + "/lidar/carmen/intel-corrected.log.gz";

std::string Flaser(const std::string& ranges, int n) {
  return "FLASER " + std::to_string(n) + " " + ranges +
         " 1.5 -2 0.25 1.4 -2.1 0.2 100.5 host 100.7\n";
}

TEST(CarmenLog, IntelLabHas910ScansOf180BeamsOver180Degrees) {
  const std::vector<CarmenLaser> scans = ReadCarmenLog(kIntelLog);
  ASSERT_EQ(scans.size(), 910u);
  size_t no_return = 0, total = 0;
  for (const CarmenLaser& c : scans) {
    const LaserScan& s = c.scan;
    ASSERT_EQ(s.ranges.size(), 180u);
    EXPECT_FALSE(c.robot_laser);
    // CARMEN's SICK assumption: first beam at -90 deg, 1 deg apart, so the 180 beams cover
    // 180 deg (their centres span 179 deg).
    EXPECT_FLOAT_EQ(s.angle_min, static_cast<float>(-kPi / 2));
    EXPECT_NEAR(s.angle_increment * s.ranges.size(), kPi, 1e-5);
    EXPECT_NEAR(s.AngleOf(179) - s.AngleOf(0), 179.0 * kPi / 180.0, 1e-5);
    EXPECT_FLOAT_EQ(s.range_max, 80.0f);
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      const float r = s.ranges[i];
      ASSERT_TRUE(r > 0.0f) << "line " << c.line << " beam " << i;
      // Readings past the stated 80 m are the SICK "no return" code, never an obstacle: the
      // reader stores them as +inf.
      if (!std::isfinite(r)) {
        EXPECT_EQ(ClassifyBeam(s, i), BeamKind::kNoReturn);
        ++no_return;
      } else {
        EXPECT_EQ(ClassifyBeam(s, i), BeamKind::kHit);
      }
      ++total;
    }
    EXPECT_TRUE(std::isfinite(c.laser_pose.x) && std::isfinite(c.robot_pose.theta));
    // The corrected Intel log is not strictly time-ordered (a few scans step back < 1 s).
    ASSERT_TRUE(s.time.has_value() && std::isfinite(*s.time));
  }
  EXPECT_GT(no_return, 0u);
  EXPECT_LT(no_return, total / 20);  // an indoor lab: almost every beam hits a wall
  EXPECT_LT(scans.front().line, scans.back().line);
  EXPECT_LT(*scans.front().scan.time, *scans.back().scan.time);
}

TEST(CarmenLog, RealScansGiveFiniteMasksWithPoInUnitInterval) {
  const std::vector<CarmenLaser> scans = ReadCarmenLog(kIntelLog);
  OccupiedProportionMeter meter;
  int masked_steps = 0;
  for (const CarmenLaser& c : scans) {
    const PolarGrid m = OccupancyMask(c.scan);
    for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
      for (int d = 0; d < PolarGrid::kNumRanges; ++d) {
        const float v = m.at(a, d);
        ASSERT_TRUE(v == 0.0f || v == -1.0f) << v;
        // Rows 31..89 (clockwise 91.5 .. 268.5 deg) lie behind the 180 deg scanner.
        if (a > 30 && a < 90) {
          ASSERT_EQ(v, 0.0f);
        }
      }
    }
    const float po = OccupiedProportion(m);
    ASSERT_GE(po, 0.0f);
    ASSERT_LE(po, 1.0f);
    masked_steps += po > 0.0f;
    meter.Add(m);
  }
  EXPECT_GT(masked_steps, 100);  // corridors within 3 m are common in this log
  EXPECT_GT(meter.Mean(), 0.0);
  EXPECT_LT(meter.Mean(), 61.0 / 120.0);
}

TEST(CarmenLog, SkipsCommentsAndOtherMessagesAndParsesFields) {
  const std::string text =
      "# CARMEN log\n\nPARAM robot_frontlaser_offset 0.0 nohost 0\n"
      "ODOM 0 0 0 0 0 0 0.1 host 0.1\n" +
      Flaser("1.0 nan inf 2.5", 4) + "NEFF 15\n";
  const std::vector<CarmenLaser> scans = ParseCarmenLog(text, "mem.log");
  ASSERT_EQ(scans.size(), 1u);
  const CarmenLaser& c = scans[0];
  EXPECT_EQ(c.line, 5);
  ASSERT_EQ(c.scan.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(c.scan.ranges[0], 1.0f);
  EXPECT_EQ(ClassifyBeam(c.scan, 1), BeamKind::kNoReturn);  // nan
  EXPECT_EQ(ClassifyBeam(c.scan, 2), BeamKind::kNoReturn);  // inf
  EXPECT_NEAR(c.scan.angle_increment, kPi / 3, 1e-6);       // 180 deg / (n - 1)
  EXPECT_DOUBLE_EQ(c.laser_pose.x, 1.5);
  EXPECT_DOUBLE_EQ(c.laser_pose.theta, 0.25);
  EXPECT_DOUBLE_EQ(c.robot_pose.y, -2.1);
  EXPECT_DOUBLE_EQ(*c.scan.time, 100.5);
  EXPECT_DOUBLE_EQ(c.logger_timestamp, 100.7);
}

TEST(CarmenLog, ParsesRobotLaser1WithItsOwnConfiguration) {
  const std::string line =
      "ROBOTLASER1 0 -1.5708 3.14159 0.0174533 50 0.01 0 3 1.0 2.0 3.0 2 7 8 "
      "0.1 0.2 0.3 0.4 0.5 0.6 0 0 0.5 0.3 0 55.5 robot 55.6\n";
  const std::vector<CarmenLaser> scans = ParseCarmenLog(line, "mem.log");
  ASSERT_EQ(scans.size(), 1u);
  const CarmenLaser& c = scans[0];
  EXPECT_TRUE(c.robot_laser);
  EXPECT_FLOAT_EQ(c.scan.angle_min, -1.5708f);
  EXPECT_FLOAT_EQ(c.scan.angle_increment, 0.0174533f);
  EXPECT_FLOAT_EQ(c.scan.range_max, 50.0f);
  EXPECT_EQ(c.scan.ranges, (std::vector<float>{1.0f, 2.0f, 3.0f}));
  EXPECT_DOUBLE_EQ(c.laser_pose.x, 0.1);
  EXPECT_DOUBLE_EQ(c.robot_pose.theta, 0.6);
  EXPECT_DOUBLE_EQ(*c.scan.time, 55.5);
  // Older logs omit turn_axis.
  const std::string old =
      "ROBOTLASER1 0 -1.5708 3.14159 0.0174533 50 0.01 0 1 1.0 0 "
      "0.1 0.2 0.3 0.4 0.5 0.6 0 0 0.5 0.3 55.5 robot 55.6\n";
  EXPECT_EQ(ParseCarmenLog(old, "mem.log").size(), 1u);
}

void ExpectInputError(const std::string& text, const std::string& needle) {
  try {
    ParseCarmenLog(text, "bad.log");
    ADD_FAILURE() << "no InputError for: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.log");
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CarmenLog, MalformedLinesThrowInputErrorWithLineNumber) {
  const std::string ok = Flaser("1 2 3", 3);
  ExpectInputError(ok + "FLASER 3 1 2\n", "line 2");         // truncated
  ExpectInputError(ok + ok + Flaser("1 x 3", 3), "line 3");  // non-numeric
  ExpectInputError(Flaser("1 -2 3", 3), "negative range");   // invalid range
  ExpectInputError(Flaser("1 2 3 4", 3), "extra fields");    // count mismatch
  ExpectInputError("FLASER -3\n", "line 1");                 // bad count
  ExpectInputError("ROBOTLASER1 0 -1.57 3.14 0.017 50 0.01 0 2 1\n", "line 1");
}

// A log whose scanner reports "no return" as 50 m says so in its PARAM lines; those readings
// must not become walls 50 m away, and the resolution / fov set the beam angles.
TEST(CarmenLog, ParamLinesSetTheFlaserConfigurationOfTheLinesAfterThem) {
  const std::string text = Flaser("1 50 60", 3) +
                           "PARAM robot_front_laser_max 50.0 nohost 0\n"
                           "PARAM laser_front_laser_resolution 0.5 nohost 0\n"
                           "PARAM laser_front_laser_fov 100 nohost 0\n" +
                           Flaser("1 50 49.99", 3);
  const std::vector<CarmenLaser> scans = ParseCarmenLog(text, "mem.log");
  ASSERT_EQ(scans.size(), 2u);
  // Before the PARAMs: CARMEN's defaults (80 m; 180 deg / (n - 1) for 3 beams).
  EXPECT_FALSE(scans[0].params_from_log);
  EXPECT_FLOAT_EQ(scans[0].scan.range_max, 80.0f);
  EXPECT_EQ(ClassifyBeam(scans[0].scan, 1), BeamKind::kHit);
  EXPECT_NEAR(scans[0].scan.angle_increment, kPi / 2, 1e-6);
  EXPECT_NEAR(scans[0].scan.angle_min, -kPi / 2, 1e-6);
  // After them: 50 m is the no-return value, 49.99 m a hit; 0.5 deg beams from -50 deg.
  const CarmenLaser& b = scans[1];
  EXPECT_TRUE(b.params_from_log);
  EXPECT_FLOAT_EQ(b.scan.range_max, 50.0f);
  EXPECT_EQ(ClassifyBeam(b.scan, 0), BeamKind::kHit);
  EXPECT_EQ(ClassifyBeam(b.scan, 1), BeamKind::kNoReturn);
  EXPECT_EQ(ClassifyBeam(b.scan, 2), BeamKind::kHit);
  EXPECT_NEAR(b.scan.angle_increment, 0.5 * kPi / 180, 1e-7);
  EXPECT_NEAR(b.scan.angle_min, -50 * kPi / 180, 1e-6);
  // The real Intel log's PARAMs are laser offsets only: its scans keep the defaults.
  for (const CarmenLaser& l : ReadCarmenLog(kIntelLog)) ASSERT_FALSE(l.params_from_log);
}

TEST(CarmenLog, MalformedParamValuesNameTheLineAndTheParameter) {
  ExpectInputError("PARAM robot_front_laser_max -5 nohost 0\n", "robot_front_laser_max");
  ExpectInputError("PARAM robot_front_laser_max fifty nohost 0\n", "line 1");
  ExpectInputError(Flaser("1", 1) + "PARAM laser_front_laser_fov 720 nohost 0\n", "line 2");
  EXPECT_NO_THROW(ParseCarmenLog("PARAM some_other_param x nohost 0\n", "mem.log"));
}

// ROBOTLASER1 marks no return by its own maximum_range: a reading equal to it is not a hit.
TEST(CarmenLog, RobotLaserReadingAtItsMaximumIsNoReturn) {
  const std::string line =
      "ROBOTLASER1 0 -1.57 3.14 0.017 50 0.01 0 2 1 50 0 0 0 0 0 0 0 0 0 0 0 0 1 host 2\n";
  const std::vector<CarmenLaser> scans = ParseCarmenLog(line, "mem.log");
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(ClassifyBeam(scans[0].scan, 0), BeamKind::kHit);
  EXPECT_EQ(ClassifyBeam(scans[0].scan, 1), BeamKind::kNoReturn);
}

TEST(CarmenLog, MissingFileIsInputError) {
  EXPECT_THROW(ReadCarmenLog("/nonexistent/x.log"), InputError);
}

}  // namespace
}  // namespace safevln
