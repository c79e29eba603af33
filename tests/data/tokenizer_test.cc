#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "safevln/data/episode.h"
#include "safevln/data/vocab.h"
#include "test_paths.h"

namespace safevln {
namespace {

using ::testing::ElementsAre;

const EpisodeFile& ValUnseen() {
  static const EpisodeFile file = ReadEpisodes(testing::ValUnseenPath());
  return file;
}

// Expected outputs were produced by habitat-lab's tokenize() (Python 3 re, keep=["'s"],
// remove=[",", "?"]) on the same strings.
TEST(Tokenize, MatchesPythonReferenceOnAscii) {
  EXPECT_THAT(
      Tokenize("Exit the bedroom and turn left. Walk straight. "),
      ElementsAre("exit", "the", "bedroom", "and", "turn", "left", ".", "walk", "straight", "."));
  EXPECT_THAT(Tokenize("Go up the stairs,  then \"wait\" (near the x-ray)?? ok..."),
              ElementsAre("go", "up", "the", "stairs", "then", "\"", "wait", "\" (", "near", "the",
                          "x-ray", ")", "ok", "..."));
  // keep=["'s"] inserts a space before "'s", which survives inside a separator run.
  EXPECT_THAT(Tokenize("tab\there\nnew  line 's  .'s"),
              ElementsAre("tab", "here", "new", "line", "'", "s", ". '", "s"));
  EXPECT_THAT(Tokenize("snake_case -1 T-intersection"),
              ElementsAre("snake_case", "-1", "t-intersection"));
  EXPECT_TRUE(Tokenize("  ,,, ?? ").empty());
}

TEST(Tokenize, MatchesPythonReferenceOnUnicode) {
  EXPECT_THAT(Tokenize("Walk past the CAF\u00c9's table \u2014 then turn RIGHT\u2026 stop."),
              ElementsAre("walk", "past", "the", "caf\u00e9", "'", "s", "table", "\u2014", "then",
                          "turn", "right", "\u2026", "stop", "."));
  EXPECT_THAT(Tokenize("na\u00efve \u00c0\u00c9\u00ce \u00bd \u00b2 \u00b5 \u00d7 \u00f7 \u00b7 "
                       "\u00abquoted\u00bb \u02bc x\u00a0y"),
              ElementsAre("na\u00efve", "\u00e0\u00e9\u00ee", "\u00bd", "\u00b2", "\u00b5",
                          "\u00d7 \u00f7 \u00b7 \u00ab", "quoted", "\u00bb", "\u02bc", "x", "y"));
  EXPECT_THAT(Tokenize("\u013f \u0178 \u0138 \u03a3 \u03a9 \u0416 \u0401"),
              ElementsAre("\u0140", "\u00ff", "\u0138", "\u03c3", "\u03c9", "\u0436", "\u0451"));
  EXPECT_THAT(
      Tokenize("\u0130stanbul snake_case \U0001F44D now \u2460\u2461"),
      ElementsAre("i", "\u0307", "stanbul", "snake_case", "\U0001F44D", "now", "\u2460\u2461"));
  EXPECT_THAT(
      Tokenize("Stra\u00dfe \u00c6\u00d8\u00c5 \u2192 \u2122 \u2103 5\u20ac"),
      ElementsAre("stra\u00dfe", "\u00e6\u00f8\u00e5", "\u2192 \u2122 \u2103", "5", "\u20ac"));
  EXPECT_THAT(Tokenize("\u00ab\u00dcber\u00bb\u2003the\u3000stairs\u3002"),
              ElementsAre("\u00ab", "\u00fcber", "\u00bb", "the", "stairs", "\u3002"));
}

TEST(Tokenize, InvalidUtf8ByteIsReadAsLatin1) {
  // 0xE9 alone is not UTF-8; read as U+00E9 (a word character) it stays in the word.
  EXPECT_THAT(Tokenize("caf\xe9 ok"), ElementsAre("caf\u00e9", "ok"));
}

TEST(Tokenize, ReproducesEveryInstructionTokensArrayOfValUnseen) {
  const EpisodeFile& f = ValUnseen();
  ASSERT_EQ(f.episodes.size(), 1839u);
  int mismatches = 0;
  for (const Episode& e : f.episodes) {
    const std::vector<int> ours = InstructionTokens(f.vocab, e.instruction.instruction_text);
    if (ours == e.instruction.instruction_tokens) continue;
    if (mismatches++ == 0) {
      const auto d =
          std::mismatch(ours.begin(), ours.end(), e.instruction.instruction_tokens.begin(),
                        e.instruction.instruction_tokens.end());
      const size_t at = static_cast<size_t>(d.first - ours.begin());
      const auto words = Tokenize(e.instruction.instruction_text);
      ADD_FAILURE() << "first mismatch: episode " << e.episode_id << " at token " << at << ": ours "
                    << (at < ours.size() ? ours[at] : -1) << " ("
                    << (at < words.size() ? words[at] : "<pad>") << "), file "
                    << (at < e.instruction.instruction_tokens.size()
                            ? e.instruction.instruction_tokens[at]
                            : -1)
                    << "; text: \"" << e.instruction.instruction_text << "\"";
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(Tokenize, ValUnseenArraysAreRightPaddedToTheSameLength) {
  int max_used = 0, with_unk = 0;
  for (const Episode& e : ValUnseen().episodes) {
    const auto& t = e.instruction.instruction_tokens;
    ASSERT_EQ(static_cast<int>(t.size()), kInstructionLength) << e.episode_id;
    const auto first_pad = std::find(t.begin(), t.end(), 0);
    EXPECT_TRUE(std::all_of(first_pad, t.end(), [](int v) { return v == 0; })) << e.episode_id;
    const int used = static_cast<int>(first_pad - t.begin());
    EXPECT_EQ(used, static_cast<int>(Tokenize(e.instruction.instruction_text).size()));
    max_used = std::max(max_used, used);
    with_unk += std::count(t.begin(), t.end(), 1) > 0;
  }
  // No instruction reaches the padded length, so truncation never happens in this split; some
  // words (typos) are out of the train-built vocab and map to <unk>.
  EXPECT_LT(max_used, kInstructionLength);
  EXPECT_GT(with_unk, 0);
}

TEST(PadTokens, PadsAndTruncates) {
  EXPECT_THAT(PadTokens({5, 6}, 4), ElementsAre(5, 6, 0, 0));
  EXPECT_THAT(PadTokens({5, 6, 7}, 2), ElementsAre(5, 6));
  EXPECT_THAT(PadTokens({5}, 3, 9), ElementsAre(5, 9, 9));
}

TEST(Vocab, FromWordListPrependsUnkLikeVocabDict) {
  const Vocab v = Vocab::FromWordList({"<pad>", "a", "b"});
  EXPECT_THAT(v.word_list, ElementsAre("<unk>", "<pad>", "a", "b"));
  EXPECT_EQ(v.unk_index, 0);
  EXPECT_EQ(v.pad_index, 1);
  EXPECT_EQ(v.WordToIndex("b"), 3);
  EXPECT_EQ(v.WordToIndex("zebra"), 0);
}

TEST(Vocab, DifferenceNamesTheFirstWordOrTheSizes) {
  const Vocab a = Vocab::FromWordList({"<pad>", "<unk>", "go", "left"});
  EXPECT_EQ(VocabDifference(a, a), "");
  EXPECT_EQ(VocabDifference(a, Vocab::FromWordList({"<pad>", "<unk>", "go", "right"})),
            "word 3 is \"left\" here but \"right\" in the other");
  EXPECT_EQ(VocabDifference(a, Vocab::FromWordList({"<pad>", "<unk>", "go"})),
            "4 words here but 3 in the other");
  Vocab other_pad = a;
  other_pad.pad_index = -1;
  EXPECT_NE(VocabDifference(a, other_pad), "");
}

TEST(Vocab, RealVocabHasVlnCeSpecialIndices) {
  const Vocab& v = ValUnseen().vocab;
  EXPECT_EQ(v.num_vocab, 2504);
  EXPECT_EQ(v.word_list[0], "<pad>");
  EXPECT_EQ(v.word_list[1], "<unk>");
  EXPECT_EQ(v.pad_index, 0);
  EXPECT_EQ(v.unk_index, 1);
  EXPECT_TRUE(std::is_sorted(v.word_list.begin() + 2, v.word_list.end()));
}

TEST(BuildVocab, OrdersLikeR2rCeAndAppliesMinCount) {
  std::vector<std::string> texts;
  for (const Episode& e : ValUnseen().episodes) texts.push_back(e.instruction.instruction_text);
  const Vocab v = BuildVocab(texts, 3);
  ASSERT_GE(v.num_vocab, 3);
  EXPECT_EQ(v.word_list[0], "<pad>");
  EXPECT_EQ(v.word_list[1], "<unk>");
  EXPECT_TRUE(std::is_sorted(v.word_list.begin() + 2, v.word_list.end()));
  std::map<std::string, int> counts;
  for (const auto& t : texts) {
    for (const auto& w : Tokenize(t)) ++counts[w];
  }
  int expected = 2;
  for (const auto& [w, n] : counts) expected += n >= 3;
  EXPECT_EQ(v.num_vocab, expected);
  for (int i = 2; i < v.num_vocab; ++i) EXPECT_GE(counts.at(v.word_list[i]), 3);

  // Same order as the real vocab on the shared words (both sorted after the two specials).
  const Vocab& real = ValUnseen().vocab;
  int last = 1;
  for (int i = 2; i < v.num_vocab; ++i) {
    const auto it = real.word2idx.find(v.word_list[i]);
    if (it == real.word2idx.end()) continue;
    EXPECT_GT(it->second, last) << v.word_list[i];
    last = it->second;
  }

  std::vector<std::string> reversed(texts.rbegin(), texts.rend());
  EXPECT_EQ(BuildVocab(reversed, 3), v);
  // min_count 1 keeps every distinct token.
  const Vocab all = BuildVocab(texts, 1);
  EXPECT_EQ(all.num_vocab, static_cast<int>(counts.size()) + 2);
}

}  // namespace
}  // namespace safevln
