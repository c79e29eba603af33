// `safevln data check FILE [--json]`: schema + tokenizer check of an R2R-CE episode file.
// `safevln data stats FILE [--reference FILE] [--json]`: the language of its instructions.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command_registry.h"
#include "flag_checks.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/data_check.h"
#include "safevln/data/language_stats.h"

namespace {

struct DataCheckArgs {
  std::string file;
  bool json = false;
  int max_problems = 5;
  int instruction_length = safevln::kInstructionLength;
  std::string scenes_dir;
};

void RunDataCheck(const DataCheckArgs& a) {
  safevln::DataCheckOptions opt;
  opt.instruction_length = a.instruction_length;
  opt.scenes_dir = a.scenes_dir;
  const safevln::DataCheckReport r = safevln::CheckEpisodeFile(a.file, opt);
  if (a.json) {
    std::printf("%s\n", safevln::CheckReportToJson(r, a.max_problems).dump(2).c_str());
  } else {
    std::fputs(safevln::FormatCheckReport(r, a.max_problems).c_str(), stdout);
  }
  if (!r.ok()) throw CLI::RuntimeError(1);
}

// Where VLN-CE's download puts R2R-CE's val_unseen (relative to the working directory).
constexpr const char* kDefaultReference =
    "data/datasets/R2R_VLNCE_v1-3_preprocessed/val_unseen/val_unseen.json.gz";

struct DataStatsArgs {
  std::string file;
  std::string reference;  // "" = the default when it exists; "none" = no reference
  bool json = false;
};

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string TopList(const std::vector<std::pair<std::string, int>>& v) {
  std::string out;
  for (size_t i = 0; i < v.size() && i < 6; ++i) {
    out += (i ? ", " : "") + v[i].first + " " + std::to_string(v[i].second);
  }
  return out;
}

// Rows of the side-by-side table: {label, value of `s`}; `matched` adds the size-matched rows.
std::vector<std::pair<std::string, std::string>> StatsRows(const safevln::LanguageStats& s,
                                                           const safevln::SizeMatched* matched) {
  std::vector<std::pair<std::string, std::string>> r = {
      {"instructions", std::to_string(s.instructions)},
      {"words", std::to_string(s.words)},
      {"vocabulary (distinct words)", std::to_string(s.vocabulary)},
      {"vocabulary at the same number of instructions",
       matched ? Fixed(matched->vocabulary, 0) : std::to_string(s.vocabulary)},
      {"length mean +- sd (words)", Fixed(s.length_mean, 1) + " +- " + Fixed(s.length_sd, 1)},
      {"length p5 / p25 / p50 / p75 / p95",
       std::to_string(s.length_quantiles[0]) + " / " + std::to_string(s.length_quantiles[1]) +
           " / " + std::to_string(s.length_quantiles[2]) + " / " +
           std::to_string(s.length_quantiles[3]) + " / " + std::to_string(s.length_quantiles[4])}};
  for (int n = 0; n < 4; ++n) {
    r.push_back({"distinct " + std::to_string(n + 1) + "-grams per 1000 words",
                 Fixed(s.distinct_ngrams_per_1000[n], 0)});
    r.push_back(
        {"  at the same number of instructions",
         Fixed(matched ? matched->distinct_ngrams_per_1000[n] : s.distinct_ngrams_per_1000[n], 0)});
  }
  r.push_back({"with a landmark / turn / stop (%)", Fixed(100 * s.share_landmark, 1) + " / " +
                                                        Fixed(100 * s.share_turn, 1) + " / " +
                                                        Fixed(100 * s.share_stop, 1)});
  r.push_back({"top verbs", TopList(s.top_verbs)});
  r.push_back({"top nouns", TopList(s.top_nouns)});
  return r;
}

void RunDataStats(const DataStatsArgs& a) {
  std::string reference = a.reference;
  if (reference.empty() && safevln::FileExists(kDefaultReference)) reference = kDefaultReference;
  if (reference == "none") reference.clear();
  // Both files are read (and so checked) before anything is computed.
  const std::vector<std::string> texts = safevln::ReadInstructionTexts(a.file);
  if (texts.empty()) safevln::ThrowInput(a.file, "episodes", "no instructions to describe");
  std::vector<std::string> ref_texts;
  if (!reference.empty()) ref_texts = safevln::ReadInstructionTexts(reference);
  if (!reference.empty() && ref_texts.empty()) {
    safevln::ThrowInput(reference, "episodes", "no instructions to compare with");
  }
  const safevln::LanguageStats s = safevln::ComputeLanguageStats(texts);
  if (reference.empty()) {
    if (a.json) {
      std::printf("%s\n", nlohmann::ordered_json{{"file", a.file},
                                                 {"stats", safevln::LanguageStatsToJson(s)}}
                              .dump(2)
                              .c_str());
      return;
    }
    std::printf("| %s | |\n|---|---|\n", a.file.c_str());
    for (const auto& [label, value] : StatsRows(s, nullptr)) {
      std::printf("| %s | %s |\n", label.c_str(), value.c_str());
    }
    std::printf("\nNo reference: pass --reference FILE (R2R-CE's val_unseen.json.gz).\n");
    return;
  }
  const safevln::LanguageStats r = safevln::ComputeLanguageStats(ref_texts);
  const safevln::SizeMatched m = safevln::SizeMatchedStats(ref_texts, s.instructions);
  if (a.json) {
    nlohmann::ordered_json j = {{"file", a.file},
                                {"stats", safevln::LanguageStatsToJson(s)},
                                {"reference", reference},
                                {"reference_stats", safevln::LanguageStatsToJson(r)},
                                {"reference_size_matched", safevln::SizeMatchedToJson(m)}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  const auto ours = StatsRows(s, nullptr), theirs = StatsRows(r, &m);
  std::printf("| | %s | %s |\n|---|---|---|\n", a.file.c_str(), reference.c_str());
  for (size_t i = 0; i < ours.size(); ++i) {
    std::printf("| %s | %s | %s |\n", ours[i].first.c_str(), ours[i].second.c_str(),
                theirs[i].second.c_str());
  }
  std::printf(
      "\nThe reference's rows \"at the same number of instructions\" are means over 20 random "
      "subsets of %d of its instructions (seed 1): vocabulary and n-gram diversity depend on how "
      "much text is counted.\n",
      m.count);
}

safevln::cli::CommandRegistrar reg(40, [](CLI::App& app) {
  auto* data = app.add_subcommand("data", "R2R-CE dataset files");
  data->require_subcommand(1);
  auto args = std::make_shared<DataCheckArgs>();
  auto* check = data->add_subcommand(
      "check", "validate an R2R-CE episode file (.json/.json.gz) and re-tokenize its instructions");
  check->add_option("file", args->file, "episode file")->required();
  check->add_flag("--json", args->json, "print the report as JSON");
  check->add_option("--max-problems", args->max_problems, "problems listed per kind")
      ->capture_default_str()
      ->check(safevln::cli::IntRange(0, 1000000));
  check
      ->add_option("--instruction-length", args->instruction_length,
                   "expected length of instruction_tokens")
      ->capture_default_str()
      ->check(safevln::cli::IntRange(1, 100000));
  check->add_option("--scenes-dir", args->scenes_dir,
                    "also check starts and goals against the scenes (scene_id paths relative to "
                    "DIR, as for `eval --scenes-dir`)");
  check->callback([args] { RunDataCheck(*args); });

  auto stats_args = std::make_shared<DataStatsArgs>();
  auto* stats = data->add_subcommand(
      "stats", "language statistics of an episode file's instructions, beside a reference's");
  stats->add_option("file", stats_args->file, "episode file (.json/.json.gz)")->required();
  stats
      ->add_option("--reference", stats_args->reference,
                   std::string("episode file to compare with, or none (default: R2R-CE's "
                               "val_unseen at ") +
                       kDefaultReference + " when it exists)")
      ->default_str("R2R-CE val_unseen");
  stats->add_flag("--json", stats_args->json, "print the statistics as JSON");
  stats->callback([stats_args] { RunDataStats(*stats_args); });
});

}  // namespace
