// Statistics of a set of instructions, for comparing the generated benchmark's language with
// R2R's (`safevln data stats`): vocabulary, lengths, n-gram diversity, the most frequent
// motion verbs and landmark nouns, and the share of instructions that name a landmark, a turn
// and a stop. Words are the tokens of the VLN-CE tokenizer that hold a letter or digit
// (CountWords).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace safevln {

struct LanguageStats {
  int instructions = 0;
  int words = 0;       // tokens
  int vocabulary = 0;  // distinct words
  double length_mean = 0, length_sd = 0;
  // Length quantiles 5, 25, 50, 75, 95 % (nearest rank).
  std::vector<int> length_quantiles;
  // Distinct 1- to 4-grams (within an instruction) per 1000 words.
  std::vector<double> distinct_ngrams_per_1000;
  std::vector<std::pair<std::string, int>> top_verbs, top_nouns;  // 10 each, by count
  double share_landmark = 0, share_turn = 0, share_stop = 0;      // fractions of instructions
};

// Statistics of `texts`.
LanguageStats ComputeLanguageStats(const std::vector<std::string>& texts);

// Vocabulary, and distinct n-grams per 1000 words, depend on how many words are counted; for
// a fair comparison with a smaller set, these are the means over `draws` random subsets of
// `count` instructions of `texts` (seeded, so reproducible).
struct SizeMatched {
  int count = 0;
  double vocabulary = 0;
  std::vector<double> distinct_ngrams_per_1000;
};
SizeMatched SizeMatchedStats(const std::vector<std::string>& texts, int count, int draws = 20,
                             uint64_t seed = 1);

nlohmann::ordered_json LanguageStatsToJson(const LanguageStats& s);
nlohmann::ordered_json SizeMatchedToJson(const SizeMatched& s);

// The instruction texts of an R2R-CE episode file (.json or .json.gz); InputError on a bad file.
std::vector<std::string> ReadInstructionTexts(const std::string& path);

}  // namespace safevln
