#include "safevln/data/language_stats.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>

#include "safevln/core/rng.h"
#include "safevln/data/episode.h"
#include "safevln/data/vocab.h"

namespace safevln {
namespace {

std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> out;
  for (std::string& t : Tokenize(text)) {
    if (std::any_of(t.begin(), t.end(), [](unsigned char c) { return std::isalnum(c); })) {
      out.push_back(std::move(t));
    }
  }
  return out;
}

// The motion and stop verbs of navigation instructions (R2R's most frequent ones and their
// forms), and the nouns of places and landmarks; what `top_verbs` and `top_nouns` count.
const std::set<std::string>& Verbs() {
  static const std::set<std::string> k = {
      "walk",  "walking", "go",     "going", "turn",     "turning", "stop",    "wait",
      "exit",  "enter",   "take",   "head",  "continue", "make",    "pass",    "passing",
      "leave", "move",    "follow", "get",   "reach",    "stand",   "cross",   "climb",
      "step",  "veer",    "bear",   "face",  "facing",   "keep",    "proceed", "approach",
      "halt",  "hang",    "curve",  "come",  "pause"};
  return k;
}

const std::set<std::string>& TurnWords() {
  static const std::set<std::string> k = {"left", "right", "around", "u-turn"};
  return k;
}

const std::set<std::string>& StopWords() {
  static const std::set<std::string> k = {"stop",  "wait",   "halt", "stand", "goal",
                                          "pause", "remain", "stay", "done",  "destination"};
  return k;
}

// Landmark and place nouns: furniture and fixtures, architecture, rooms.
const std::set<std::string>& Nouns() {
  static const std::set<std::string> k = {
      "room",         "stairs",     "staircase", "stairway", "steps",      "door",      "doors",
      "doorway",      "doorways",   "hallway",   "hall",     "corridor",   "table",     "bedroom",
      "kitchen",      "bathroom",   "bed",       "couch",    "sofa",       "chairs",    "chair",
      "closet",       "sink",       "rug",       "carpet",   "counter",    "fireplace", "mirror",
      "painting",     "picture",    "plant",     "plants",   "lamp",       "desk",      "dresser",
      "cabinet",      "cabinets",   "shelf",     "shelves",  "bookcase",   "bookshelf", "fridge",
      "refrigerator", "stove",      "oven",      "toilet",   "tub",        "bathtub",   "piano",
      "tv",           "television", "window",    "windows",  "wall",       "archway",   "entrance",
      "entryway",     "island",     "bench",     "statue",   "vase",       "clock",     "office",
      "study",        "lounge",     "area",      "landing",  "patio",      "balcony",   "pool",
      "bar",          "stool",      "ottoman",   "armchair", "nightstand", "wardrobe",  "towel",
      "radiator",     "aquarium",   "chest",     "opening",  "passage",    "den",       "washer",
      "laundry",      "basin",      "trash",     "bin"};
  return k;
}

std::vector<std::pair<std::string, int>> Top(const std::map<std::string, int>& counts, int n) {
  std::vector<std::pair<std::string, int>> v(counts.begin(), counts.end());
  std::stable_sort(v.begin(), v.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  if (static_cast<int>(v.size()) > n) v.resize(static_cast<size_t>(n));
  return v;
}

std::vector<double> DistinctNgramsPer1000(const std::vector<std::vector<std::string>>& texts,
                                          int words) {
  std::vector<double> out;
  for (size_t n = 1; n <= 4; ++n) {
    std::set<std::vector<std::string>> seen;
    for (const auto& t : texts) {
      for (size_t i = 0; i + n <= t.size(); ++i) seen.insert({t.begin() + i, t.begin() + i + n});
    }
    out.push_back(words > 0 ? 1000.0 * static_cast<double>(seen.size()) / words : 0.0);
  }
  return out;
}

}  // namespace

LanguageStats ComputeLanguageStats(const std::vector<std::string>& texts) {
  LanguageStats s;
  std::vector<std::vector<std::string>> tokens;
  for (const std::string& t : texts) tokens.push_back(Words(t));
  s.instructions = static_cast<int>(texts.size());
  std::set<std::string> vocab;
  std::map<std::string, int> verbs, nouns;
  std::vector<int> lengths;
  int landmark = 0, turn = 0, stop = 0;
  for (const auto& t : tokens) {
    lengths.push_back(static_cast<int>(t.size()));
    s.words += static_cast<int>(t.size());
    bool has_landmark = false, has_turn = false, has_stop = false;
    for (const std::string& w : t) {
      vocab.insert(w);
      if (Verbs().count(w)) ++verbs[w];
      if (Nouns().count(w)) ++nouns[w], has_landmark = true;
      has_turn |= TurnWords().count(w) > 0;
      has_stop |= StopWords().count(w) > 0;
    }
    landmark += has_landmark, turn += has_turn, stop += has_stop;
  }
  s.vocabulary = static_cast<int>(vocab.size());
  if (!lengths.empty()) {
    const double n = static_cast<double>(lengths.size());
    s.length_mean = s.words / n;
    double var = 0;
    for (int l : lengths) var += (l - s.length_mean) * (l - s.length_mean);
    s.length_sd = std::sqrt(var / n);
    std::vector<int> sorted = lengths;
    std::sort(sorted.begin(), sorted.end());
    for (double q : {0.05, 0.25, 0.5, 0.75, 0.95}) {
      const size_t rank = static_cast<size_t>(std::ceil(q * n));
      s.length_quantiles.push_back(sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1]);
    }
    s.share_landmark = landmark / n;
    s.share_turn = turn / n;
    s.share_stop = stop / n;
  }
  s.distinct_ngrams_per_1000 = DistinctNgramsPer1000(tokens, s.words);
  s.top_verbs = Top(verbs, 10);
  s.top_nouns = Top(nouns, 10);
  return s;
}

SizeMatched SizeMatchedStats(const std::vector<std::string>& texts, int count, int draws,
                             uint64_t seed) {
  SizeMatched m;
  m.count = std::min<int>(count, static_cast<int>(texts.size()));
  m.distinct_ngrams_per_1000.assign(4, 0.0);
  if (m.count <= 0 || draws <= 0) return m;
  Rng rng(seed);
  std::vector<size_t> order(texts.size());
  for (int d = 0; d < draws; ++d) {
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    for (size_t i = 0; i < static_cast<size_t>(m.count); ++i) {  // partial Fisher-Yates
      std::swap(order[i], order[i + rng.UniformInt(order.size() - i)]);
    }
    std::vector<std::string> subset;
    for (int i = 0; i < m.count; ++i) subset.push_back(texts[order[static_cast<size_t>(i)]]);
    const LanguageStats s = ComputeLanguageStats(subset);
    m.vocabulary += static_cast<double>(s.vocabulary) / draws;
    for (size_t n = 0; n < 4; ++n)
      m.distinct_ngrams_per_1000[n] += s.distinct_ngrams_per_1000[n] / draws;
  }
  return m;
}

nlohmann::ordered_json LanguageStatsToJson(const LanguageStats& s) {
  nlohmann::ordered_json j;
  j["instructions"] = s.instructions;
  j["words"] = s.words;
  j["vocabulary"] = s.vocabulary;
  j["length_mean"] = s.length_mean;
  j["length_sd"] = s.length_sd;
  j["length_quantiles"] = {{"p5", s.length_quantiles.size() > 0 ? s.length_quantiles[0] : 0},
                           {"p25", s.length_quantiles.size() > 1 ? s.length_quantiles[1] : 0},
                           {"p50", s.length_quantiles.size() > 2 ? s.length_quantiles[2] : 0},
                           {"p75", s.length_quantiles.size() > 3 ? s.length_quantiles[3] : 0},
                           {"p95", s.length_quantiles.size() > 4 ? s.length_quantiles[4] : 0}};
  j["distinct_ngrams_per_1000_words"] = s.distinct_ngrams_per_1000;
  auto pairs = [](const std::vector<std::pair<std::string, int>>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (const auto& [w, c] : v) a.push_back({{"word", w}, {"count", c}});
    return a;
  };
  j["top_verbs"] = pairs(s.top_verbs);
  j["top_nouns"] = pairs(s.top_nouns);
  j["share_with_landmark"] = s.share_landmark;
  j["share_with_turn"] = s.share_turn;
  j["share_with_stop"] = s.share_stop;
  return j;
}

nlohmann::ordered_json SizeMatchedToJson(const SizeMatched& s) {
  return {{"instructions", s.count},
          {"vocabulary", s.vocabulary},
          {"distinct_ngrams_per_1000_words", s.distinct_ngrams_per_1000}};
}

std::vector<std::string> ReadInstructionTexts(const std::string& path) {
  std::vector<std::string> out;
  for (const Episode& e : ReadEpisodes(path).episodes)
    out.push_back(e.instruction.instruction_text);
  return out;
}

}  // namespace safevln
