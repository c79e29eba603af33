#include "safevln/data/ground_truth.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/episode.h"
#include "test_paths.h"

namespace safevln {
namespace {

using nlohmann::json;

const GroundTruth& ValUnseenGt() {
  static const GroundTruth gt = ReadGroundTruth(testing::ValUnseenGtPath());
  return gt;
}

TEST(GroundTruth, RealFileSatisfiesR2rCeInvariants) {
  const GroundTruth& gt = ValUnseenGt();
  ASSERT_EQ(gt.size(), 1839u);
  int locations_equal_actions = 0;
  for (const auto& [id, e] : gt) {
    ASSERT_FALSE(e.actions.empty()) << id;
    EXPECT_EQ(e.actions.back(), static_cast<int>(R2rAction::kStop)) << id;
    EXPECT_EQ(e.forward_steps, CountForwardSteps(e.actions)) << id;
    // One location for the start plus one after every MOVE_FORWARD.
    EXPECT_EQ(e.locations.size(), static_cast<size_t>(e.forward_steps) + 1) << id;
    EXPECT_EQ(GtInvariantProblem(e), "") << id;
    locations_equal_actions += e.locations.size() == e.actions.size();
    for (size_t k = 1; k < e.locations.size(); ++k) {
      // Every forward step advanced the full 0.25 m (never cut short by a collision).
      EXPECT_GE((e.locations[k] - e.locations[k - 1]).norm(), 0.25f - 1e-4f) << id;
    }
  }
  // The locations == actions relationship holds only by coincidence (no turns).
  EXPECT_LT(locations_equal_actions, 100);
}

TEST(GroundTruth, KeysAreTheEpisodeIdsAndStartAtTheEpisodeStart) {
  const EpisodeFile eps = ReadEpisodes(testing::ValUnseenPath());
  std::set<int> ids;
  for (const Episode& e : eps.episodes) {
    ids.insert(e.episode_id);
    const auto it = ValUnseenGt().find(e.episode_id);
    ASSERT_NE(it, ValUnseenGt().end()) << e.episode_id;
    EXPECT_EQ(it->second.locations.front(), e.start_position) << e.episode_id;
  }
  std::set<int> keys;
  for (const auto& kv : ValUnseenGt()) keys.insert(kv.first);
  EXPECT_EQ(keys, ids);
}

TEST(GroundTruth, MustBelongToTheEpisodes) {
  EpisodeFile eps = ReadEpisodes(testing::ValUnseenPath());
  EXPECT_NO_THROW(CheckGroundTruthMatches(eps, "val.json.gz", ValUnseenGt(), "gt.json"));
  auto error = [&](const GroundTruth& gt) {
    try {
      CheckGroundTruthMatches(eps, "val.json.gz", gt, "gt.json");
    } catch (const InputError& e) {
      return e.file() + "|" + e.field();
    }
    return std::string("no error");
  };
  const Episode& e = eps.episodes[5];
  GroundTruth shifted = ValUnseenGt();
  shifted[e.episode_id].locations[0].x() += 2 * kGtStartToleranceM;
  EXPECT_EQ(error(shifted), "gt.json|episode " + std::to_string(e.episode_id) + ": locations[0]");
  shifted[e.episode_id].locations[0].x() -= 1.5 * kGtStartToleranceM;  // within the tolerance
  EXPECT_EQ(error(shifted), "no error");
  GroundTruth missing = ValUnseenGt();
  missing.erase(e.episode_id);
  EXPECT_EQ(error(missing), "gt.json|episode " + std::to_string(e.episode_id));
  // Entries of episodes the file does not hold are fine (a subset of the split).
  eps.episodes.resize(3);
  EXPECT_EQ(error(missing), "no error");
}

TEST(GroundTruth, RoundTripAndDeterministicBytes) {
  const std::string dir = testing::ScratchDir("gt");
  WriteGroundTruth(dir + "/a_gt.json.gz", ValUnseenGt());
  const GroundTruth back = ReadGroundTruth(dir + "/a_gt.json.gz");
  EXPECT_TRUE(back == ValUnseenGt());
  WriteGroundTruth(dir + "/b_gt.json.gz", back);
  EXPECT_EQ(ReadFileBytes(dir + "/a_gt.json.gz"), ReadFileBytes(dir + "/b_gt.json.gz"));
  // Same layout as the original: parsing both gives the same JSON value.
  EXPECT_EQ(json::parse(GroundTruthToText(back)), ReadJsonFile(testing::ValUnseenGtPath()));
}

TEST(GroundTruth, WriterOrdersKeysByEpisodeId) {
  GroundTruth gt;
  gt[10] = {{Vec3f(0, 0, 0)}, {0}, 0};
  gt[9] = {{Vec3f(0, 0, 0), Vec3f(0, 0, -0.25f)}, {1, 0}, 1};
  EXPECT_EQ(GroundTruthToText(gt),
            "{\"9\": {\"locations\": [[0.0, 0.0, 0.0], [0.0, 0.0, -0.25]], \"actions\": [1, 0], "
            "\"forward_steps\": 1}, \"10\": {\"locations\": [[0.0, 0.0, 0.0]], \"actions\": [0], "
            "\"forward_steps\": 0}}");
}

TEST(GroundTruth, InvariantProblemsAreDetected) {
  GtEntry e{{Vec3f::Zero(), Vec3f::Zero()}, {2, 1, 0}, 1};
  EXPECT_EQ(GtInvariantProblem(e), "");
  e.actions = {2, 1};
  EXPECT_EQ(GtInvariantProblem(e), "actions do not end in STOP (0)");
  e.actions = {0, 1, 0};
  EXPECT_EQ(GtInvariantProblem(e), "STOP (0) occurs before the last action");
  e.actions = {1, 1, 0};
  EXPECT_EQ(GtInvariantProblem(e), "forward_steps is 1 but actions contain 2 MOVE_FORWARD");
  e.actions = {1, 0};
  e.locations.push_back(Vec3f::Zero());
  EXPECT_EQ(GtInvariantProblem(e), "expected 2 locations (start + one per MOVE_FORWARD), got 3");
}

std::string GtError(const json& doc) {
  try {
    GroundTruthFromJson(doc, "x_gt.json.gz");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GroundTruth, BadInputsNameEpisodeAndField) {
  const json ok = {{"5", {{"locations", {{0, 0, 0}}}, {"actions", {0}}, {"forward_steps", 0}}}};
  EXPECT_EQ(GtError(ok), "");
  json bad = ok;
  bad["5"]["actions"] = {1, 7, 0};
  EXPECT_EQ(GtError(bad),
            "x_gt.json.gz: episode 5: actions[1]: expected an action id 0..3 (STOP, MOVE_FORWARD, "
            "TURN_LEFT, TURN_RIGHT), got 7");
  bad = ok;
  bad["5"].erase("forward_steps");
  EXPECT_EQ(GtError(bad), "x_gt.json.gz: episode 5: forward_steps: missing field");
  bad = ok;
  bad["5"]["locations"] = {{0, 0}};
  EXPECT_EQ(
      GtError(bad),
      "x_gt.json.gz: episode 5: locations[0]: expected 3 finite numbers [x, y, z], got [0,0]");
  bad = {{"ep5", ok["5"]}};
  EXPECT_EQ(GtError(bad), "x_gt.json.gz: \"ep5\": expected an integer episode id as key");
}

}  // namespace
}  // namespace safevln
