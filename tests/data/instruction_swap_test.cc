#include "safevln/data/instruction_swap.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace safevln {
namespace {

Episode MakeEpisode(int id, int trajectory, const std::string& scene) {
  Episode e;
  e.episode_id = id;
  e.trajectory_id = trajectory;
  e.scene_id = scene;
  e.instruction.instruction_text =
      "path " + std::to_string(trajectory) + " text " + std::to_string(id);
  e.instruction.instruction_tokens = {id + 1, trajectory + 1, 0, 0};
  return e;
}

// Scene a: paths 1 (three instructions, as R2R), 2 (one) and 3 (two); scene b: path 7 only.
EpisodeFile MakeFile() {
  EpisodeFile f;
  int id = 0;
  for (auto [trajectory, count, scene] : std::vector<std::tuple<int, int, std::string>>{
           {1, 3, "a"}, {2, 1, "a"}, {3, 2, "a"}, {7, 2, "b"}}) {
    for (int k = 0; k < count; ++k) f.episodes.push_back(MakeEpisode(id++, trajectory, scene));
  }
  return f;
}

TEST(InstructionSwapTest, ShuffledNeverKeepsOwnPathAndStaysInScene) {
  const EpisodeFile original = MakeFile();
  EpisodeFile f = original;
  const InstructionSwapStats stats = ShuffleInstructionsWithinScenes(&f);
  EXPECT_EQ(stats.changed, 6);
  EXPECT_EQ(stats.unchanged, 2);  // scene b has one path
  std::map<std::string, std::string> scene_of_text;
  std::map<std::string, int> path_of_text;
  for (const Episode& e : original.episodes) {
    scene_of_text[e.instruction.instruction_text] = e.scene_id;
    path_of_text[e.instruction.instruction_text] = e.trajectory_id;
  }
  std::set<std::string> used;
  for (size_t i = 0; i < f.episodes.size(); ++i) {
    const Episode& e = f.episodes[i];
    const std::string& text = e.instruction.instruction_text;
    ASSERT_TRUE(scene_of_text.count(text)) << text;
    EXPECT_EQ(scene_of_text[text], e.scene_id);
    if (e.scene_id == "a") {
      EXPECT_NE(path_of_text[text], e.trajectory_id) << text;
    }
    // Tokens travel with their text.
    const Episode& source =
        *std::find_if(original.episodes.begin(), original.episodes.end(),
                      [&](const Episode& o) { return o.instruction.instruction_text == text; });
    EXPECT_EQ(e.instruction.instruction_tokens, source.instruction.instruction_tokens);
    used.insert(text);
    // Everything else of the episode is untouched.
    EXPECT_EQ(e.episode_id, original.episodes[i].episode_id);
    EXPECT_EQ(e.trajectory_id, original.episodes[i].trajectory_id);
  }
  // Every path of scene a gives at least its first instruction to another path.
  EXPECT_TRUE(used.count("path 2 text 3"));
  EXPECT_TRUE(used.count("path 3 text 4"));
  EXPECT_TRUE(used.count("path 1 text 0"));
  // Deterministic.
  EpisodeFile again = original;
  ShuffleInstructionsWithinScenes(&again);
  for (size_t i = 0; i < f.episodes.size(); ++i) {
    EXPECT_EQ(again.episodes[i].instruction, f.episodes[i].instruction);
  }
}

TEST(InstructionSwapTest, BlankClearsTextAndTokensKeepsLength) {
  EpisodeFile f = MakeFile();
  const InstructionSwapStats stats = BlankInstructions(&f);
  EXPECT_EQ(stats.changed, 8);
  for (const Episode& e : f.episodes) {
    EXPECT_TRUE(e.instruction.instruction_text.empty());
    EXPECT_EQ(e.instruction.instruction_tokens, std::vector<int>(4, 0));
  }
}

TEST(InstructionSwapTest, ParseNames) {
  for (const char* name : {"original", "shuffled", "blank"}) {
    ASSERT_TRUE(ParseInstructionSource(name));
    EXPECT_STREQ(InstructionSourceName(*ParseInstructionSource(name)), name);
  }
  EXPECT_FALSE(ParseInstructionSource("Shuffled"));
  EpisodeFile f = MakeFile();
  EXPECT_EQ(ApplyInstructionSource(InstructionSource::kOriginal, &f).unchanged, 8);
}

}  // namespace
}  // namespace safevln
