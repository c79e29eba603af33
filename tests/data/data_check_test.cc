#include "safevln/data/data_check.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "test_paths.h"

namespace safevln {
namespace {

using nlohmann::json;

json SmallDoc(int n) {
  json doc = ReadJsonFile(testing::ValUnseenPath());
  doc["episodes"].erase(doc["episodes"].begin() + n, doc["episodes"].end());
  return doc;
}

TEST(DataCheck, RealValUnseenIsClean) {
  const DataCheckReport r = CheckEpisodeFile(testing::ValUnseenPath());
  EXPECT_TRUE(r.ok()) << FormatCheckReport(r);
  EXPECT_EQ(r.num_episodes, 1839);
  EXPECT_EQ(r.num_tokenized, 1839);
  EXPECT_EQ(FormatCheckReport(r), testing::ValUnseenPath() +
                                      ": 1839 episodes, 0 schema errors, 0 token mismatches "
                                      "(1839 instructions re-tokenized): OK\n");
}

TEST(DataCheck, ReportsTokenMismatchesAtTheirPosition) {
  json doc = SmallDoc(6);
  doc["episodes"][2]["instruction"]["instruction_tokens"][4] = 1;    // a word made <unk>
  doc["episodes"][5]["instruction"]["instruction_tokens"].erase(0);  // shifted by one
  const DataCheckReport r = CheckEpisodeDocument(doc, "t.json");
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.schema_errors.empty());
  ASSERT_EQ(r.token_mismatches.size(), 2u);
  EXPECT_EQ(r.token_mismatches[0].episode_index, 2);
  EXPECT_EQ(r.token_mismatches[0].episode_id, doc["episodes"][2]["episode_id"].get<int>());
  EXPECT_EQ(r.token_mismatches[0].first_difference, 4);
  EXPECT_EQ(r.token_mismatches[1].first_difference, 0);
  const json j = CheckReportToJson(r);
  EXPECT_EQ(j["num_token_mismatches"], 2);
  EXPECT_EQ(j["ok"], false);
  EXPECT_EQ(j["token_mismatches"][0]["first_difference"], 4);
  EXPECT_NE(FormatCheckReport(r).find("t.json: episode " +
                                      std::to_string(r.token_mismatches[0].episode_id) +
                                      " (index 2): instruction.instruction_tokens: differ"),
            std::string::npos);
}

// The raw R2R-CE release does not pad instruction_tokens (the preprocessed one pads with 0 to
// 200): trailing pads are ignored on both sides, whatever the padding convention.
TEST(DataCheck, UnpaddedTokensMatchTheirTexts) {
  json doc = ReadJsonFile(testing::ValUnseenPath());
  size_t longest = 0;
  for (json& ep : doc["episodes"]) {
    json& t = ep["instruction"]["instruction_tokens"];
    while (!t.empty() && t.back() == 0) t.erase(t.size() - 1);
    longest = std::max(longest, t.size());
  }
  ASSERT_LT(longest, 200u);  // really stripped
  DataCheckReport r = CheckEpisodeDocument(doc, "raw.json");
  EXPECT_TRUE(r.ok()) << FormatCheckReport(r);
  EXPECT_EQ(r.num_tokenized, 1839);
  // Padded to another length, or a real difference after the stripped tokens.
  json& t = doc["episodes"][0]["instruction"]["instruction_tokens"];
  for (int k = 0; k < 300; ++k) t.push_back(0);
  EXPECT_TRUE(CheckEpisodeDocument(doc, "raw.json").ok());
  t.push_back(7);
  r = CheckEpisodeDocument(doc, "raw.json");
  ASSERT_EQ(r.token_mismatches.size(), 1u);
  EXPECT_EQ(r.token_mismatches[0].episode_index, 0);
}

TEST(DataCheck, SchemaErrorsAreListedAndCapped) {
  json doc = SmallDoc(8);
  for (int i = 0; i < 8; ++i) doc["episodes"][i].erase("trajectory_id");
  const DataCheckReport r = CheckEpisodeDocument(doc, "s.json");
  ASSERT_EQ(r.schema_errors.size(), 8u);
  EXPECT_TRUE(r.token_mismatches.empty());  // instructions are still checked and fine
  EXPECT_EQ(r.num_tokenized, 8);
  const std::string text = FormatCheckReport(r, 3);
  EXPECT_NE(text.find("... 5 more schema errors"), std::string::npos) << text;
  EXPECT_EQ(CheckReportToJson(r, 3)["schema_errors"].size(), 3u);
}

TEST(DataCheck, BrokenVocabSkipsTokenComparison) {
  json doc = SmallDoc(3);
  doc["instruction_vocab"].erase("word_list");
  const DataCheckReport r = CheckEpisodeDocument(doc, "v.json");
  EXPECT_EQ(r.num_tokenized, 0);
  ASSERT_FALSE(r.schema_errors.empty());
  EXPECT_EQ(r.schema_errors[0].Message(), "v.json: instruction_vocab.word_list: missing field");
}

TEST(DataCheck, BadFilesGiveOneLineNamingFileEpisodeAndField) {
  const std::string dir = testing::ScratchDir("check");
  json doc = SmallDoc(4);
  doc["episodes"][1].erase("reference_path");
  doc["episodes"][2]["start_position"] = "here";
  WriteJsonFile(dir + "/bad.json.gz", doc, -1);
  const DataCheckReport r = CheckEpisodeFile(dir + "/bad.json.gz");
  ASSERT_EQ(r.schema_errors.size(), 2u);
  const std::string id1 = std::to_string(doc["episodes"][1]["episode_id"].get<int>());
  const std::string id2 = std::to_string(doc["episodes"][2]["episode_id"].get<int>());
  EXPECT_EQ(r.schema_errors[0].Message(),
            dir + "/bad.json.gz: episode " + id1 + " (index 1): reference_path: missing field");
  EXPECT_EQ(r.schema_errors[1].Message(),
            dir + "/bad.json.gz: episode " + id2 +
                " (index 2): start_position: expected 3 numbers [x, y, z], got string");

  const std::string gz = ReadFileBytes(dir + "/bad.json.gz");  // gunzipped text
  const std::string zipped = Gzip(gz);
  {
    std::ofstream out(dir + "/cut.json.gz", std::ios::binary);
    out.write(zipped.data(), static_cast<std::streamsize>(zipped.size() - 20));
  }
  try {
    CheckEpisodeFile(dir + "/cut.json.gz");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), (dir + "/cut.json.gz: gzip: truncated gzip stream").c_str());
  }
}

TEST(DataCheck, OptionsValidate) {
  DataCheckOptions opt;
  opt.instruction_length = 0;
  EXPECT_THROW(opt.Validate(), ConfigError);
}

}  // namespace
}  // namespace safevln
