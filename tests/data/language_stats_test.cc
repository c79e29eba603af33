#include "safevln/data/language_stats.h"

#include <gtest/gtest.h>

#include "test_paths.h"

namespace safevln {
namespace {

TEST(LanguageStats, AnalyticCounts) {
  const LanguageStats s = ComputeLanguageStats({"Walk left.", "turn right and stop by the sofa."});
  EXPECT_EQ(s.instructions, 2);
  EXPECT_EQ(s.words, 9);  // punctuation is not a word
  EXPECT_EQ(s.vocabulary, 9);
  EXPECT_DOUBLE_EQ(s.length_mean, 4.5);
  EXPECT_DOUBLE_EQ(s.length_sd, 2.5);
  ASSERT_EQ(s.length_quantiles.size(), 5u);
  EXPECT_EQ(s.length_quantiles[0], 2);
  EXPECT_EQ(s.length_quantiles[4], 7);
  // 9 distinct words; 1 + 6 bigrams, 0 + 5 trigrams, 0 + 4 four-grams, all distinct.
  EXPECT_NEAR(s.distinct_ngrams_per_1000[0], 1000.0, 1e-9);
  EXPECT_NEAR(s.distinct_ngrams_per_1000[1], 7000.0 / 9, 1e-9);
  EXPECT_NEAR(s.distinct_ngrams_per_1000[2], 5000.0 / 9, 1e-9);
  EXPECT_NEAR(s.distinct_ngrams_per_1000[3], 4000.0 / 9, 1e-9);
  EXPECT_DOUBLE_EQ(s.share_turn, 1.0);      // left, right
  EXPECT_DOUBLE_EQ(s.share_stop, 0.5);      // stop
  EXPECT_DOUBLE_EQ(s.share_landmark, 0.5);  // sofa
  ASSERT_EQ(s.top_verbs.size(), 3u);        // walk, turn, stop
  ASSERT_EQ(s.top_nouns.size(), 1u);
  EXPECT_EQ(s.top_nouns[0].first, "sofa");
}

TEST(LanguageStats, RepeatsLowerDiversityAndSizeMatchingIsAMeanOfSubsets) {
  const std::vector<std::string> same(10, "walk to the kitchen.");
  const LanguageStats s = ComputeLanguageStats(same);
  EXPECT_EQ(s.vocabulary, 4);
  EXPECT_NEAR(s.distinct_ngrams_per_1000[3], 1000.0 / 40, 1e-9);
  EXPECT_DOUBLE_EQ(s.length_sd, 0.0);
  // Subsets of all instructions are the whole set.
  const SizeMatched all = SizeMatchedStats(same, 10);
  EXPECT_DOUBLE_EQ(all.vocabulary, 4.0);
  std::vector<std::string> mixed = same;
  mixed.push_back("turn left at the red couch.");
  const SizeMatched one = SizeMatchedStats(mixed, 1, 200);
  // One instruction drawn: 4 words (10 of 11 times) or 6 words (1 of 11).
  EXPECT_GT(one.vocabulary, 4.0);
  EXPECT_LT(one.vocabulary, 4.6);
  EXPECT_EQ(SizeMatchedStats(mixed, 3, 20, 5).vocabulary,
            SizeMatchedStats(mixed, 3, 20, 5).vocabulary);  // seeded
}

TEST(LanguageStats, RealR2rValUnseen) {
  const std::vector<std::string> texts =
      ReadInstructionTexts(SAFEVLN_SHARED_DATA "/r2r-ce/val_unseen.json.gz");
  const LanguageStats s = ComputeLanguageStats(texts);
  EXPECT_EQ(s.instructions, 1839);
  // R2R-CE val_unseen: about 1100 distinct words and 26.6 +- 11.5 words per instruction.
  EXPECT_GT(s.vocabulary, 1000);
  EXPECT_LT(s.vocabulary, 1200);
  EXPECT_NEAR(s.length_mean, 26.6, 0.5);
  EXPECT_NEAR(s.length_sd, 11.5, 0.5);
  // Vocabulary grows with the text counted: a 360-instruction subset has far fewer words.
  const SizeMatched m = SizeMatchedStats(texts, 360);
  EXPECT_LT(m.vocabulary, 0.6 * s.vocabulary);
  EXPECT_GT(m.distinct_ngrams_per_1000[3], s.distinct_ngrams_per_1000[3]);
}

}  // namespace
}  // namespace safevln
