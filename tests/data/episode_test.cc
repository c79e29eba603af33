#include "safevln/data/episode.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/schema.h"
#include "test_paths.h"

namespace safevln {
namespace {

using nlohmann::json;

const EpisodeFile& ValUnseen() {
  static const EpisodeFile file = ReadEpisodes(testing::ValUnseenPath());
  return file;
}

const json& ValUnseenJson() {
  static const json doc = ReadJsonFile(testing::ValUnseenPath());
  return doc;
}

// The real vocab with the first `n` episodes: small enough to corrupt and re-validate fast.
json SmallDoc(int n = 10) {
  json doc = ValUnseenJson();
  doc["episodes"].erase(doc["episodes"].begin() + n, doc["episodes"].end());
  return doc;
}

// Drops the array after every "start_rotation" key.
std::string WithoutRotations(const std::string& text) {
  const std::string key = "\"start_rotation\": [";
  std::string out;
  size_t pos = 0;
  for (size_t at; (at = text.find(key, pos)) != std::string::npos;) {
    out.append(text, pos, at - pos);
    pos = text.find(']', at) + 1;
  }
  out.append(text, pos, std::string::npos);
  return out;
}

TEST(ReadEpisodes, RealValUnseenFieldsMirrorTheFile) {
  const EpisodeFile& f = ValUnseen();
  ASSERT_EQ(f.episodes.size(), 1839u);
  const json& raw = ValUnseenJson()["episodes"];
  for (size_t i = 0; i < f.episodes.size(); i += 97) {
    const Episode& e = f.episodes[i];
    const json& r = raw[i];
    EXPECT_EQ(e.episode_id, r["episode_id"].get<int>());
    EXPECT_EQ(e.trajectory_id, r["trajectory_id"].get<int>());
    EXPECT_EQ(e.scene_id, r["scene_id"].get<std::string>());
    // File order [x, y, z, w].
    EXPECT_FLOAT_EQ(e.start_rotation.x(), r["start_rotation"][0].get<float>());
    EXPECT_FLOAT_EQ(e.start_rotation.y(), r["start_rotation"][1].get<float>());
    EXPECT_FLOAT_EQ(e.start_rotation.z(), r["start_rotation"][2].get<float>());
    EXPECT_FLOAT_EQ(e.start_rotation.w(), r["start_rotation"][3].get<float>());
    EXPECT_EQ(e.reference_path.size(), r["reference_path"].size());
    EXPECT_EQ(e.geodesic_distance, r["info"]["geodesic_distance"].get<double>());
  }
  EXPECT_EQ(SceneName(f.episodes[0]), "zsNo4HB9uLZ");
}

TEST(ReadEpisodes, RealEpisodesSatisfyR2rCeInvariants) {
  for (const Episode& e : ValUnseen().episodes) {
    ASSERT_EQ(e.goals.size(), 1u);
    EXPECT_EQ(e.goals[0].radius, 3.0f);
    EXPECT_EQ(e.reference_path.front(), e.start_position) << e.episode_id;
    EXPECT_EQ(e.reference_path.back(), e.goals[0].position) << e.episode_id;
    // The geodesic can never be shorter than the straight line.
    EXPECT_GE(e.geodesic_distance, (e.goals[0].position - e.start_position).norm() - 1e-4);
    // Yaw-only start rotations (q = (0, sin t/2, 0, cos t/2)), unit length.
    EXPECT_NEAR(e.start_rotation.norm(), 1.0f, 1e-6f);
    EXPECT_NEAR(e.start_rotation.x(), 0.0f, 1e-6f);
    EXPECT_NEAR(e.start_rotation.z(), 0.0f, 1e-6f);
  }
  // Episode 1 starts at yaw 60 deg: [x, y, z, w] = [-0, 0.5, 0, 0.866].
  EXPECT_NEAR(YawFromQuat(ValUnseen().episodes[0].start_rotation), DegToRad(60.0), 1e-5);
}

TEST(WriteEpisodes, RoundTripIsIdenticalAndBytesAreDeterministic) {
  const std::string dir = testing::ScratchDir("episodes");
  const std::string a = dir + "/a.json.gz", b = dir + "/b.json.gz";
  WriteEpisodes(a, ValUnseen());
  const EpisodeFile back = ReadEpisodes(a);
  ASSERT_EQ(back.episodes.size(), ValUnseen().episodes.size());
  for (size_t i = 0; i < back.episodes.size(); ++i) {
    ASSERT_EQ(back.episodes[i], ValUnseen().episodes[i]) << "index " << i;
  }
  EXPECT_EQ(back.vocab, ValUnseen().vocab);
  WriteEpisodes(b, back);
  EXPECT_EQ(ReadFileBytes(a), ReadFileBytes(b));
  std::ifstream raw(a, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  raw.read(reinterpret_cast<char*>(magic), 2);
  EXPECT_EQ(magic[0], 0x1f);
  EXPECT_EQ(magic[1], 0x8b);
  WriteEpisodes(dir + "/plain.json", back);
  EXPECT_EQ(ReadFileBytes(dir + "/plain.json"), ReadFileBytes(a));  // a is gunzipped on read
}

TEST(WriteEpisodes, TextEqualsTheOriginalFileExceptDoublePrecisionRotations) {
  // All positions, radii and distances of the real file are float values printed as doubles,
  // so our writer reproduces them byte for byte; only start_rotation was written from doubles
  // (0.49999999999999983) and is stored here as a float quaternion.
  const std::string original = WithoutRotations(ReadFileBytes(testing::ValUnseenPath()));
  const std::string ours = WithoutRotations(EpisodesToText(ValUnseen()));
  ASSERT_EQ(ours.size(), original.size());
  EXPECT_TRUE(ours == original);
}

TEST(WriteEpisodes, NumbersAreWrittenLikePythonRepr) {
  EpisodeFile f;
  f.vocab = Vocab::FromWordList({"<pad>", "<unk>", "caf\u00e9", "\""});
  Episode e;
  e.scene_id = "mp3d/a/a.glb";
  e.start_rotation = QuatFromYaw(0.0f);
  e.goals.push_back({Vec3f(-0.0f, 1e-5f, 100.0f), 3.0f});
  e.reference_path = {e.start_position};
  const std::string expect[] = {"1e-05", "1e+16", "1234567890123456.0", "0.0001", "0.1"};
  const double values[] = {1e-5, 1e16, 1234567890123456.0, 1e-4, 0.1};
  for (int k = 0; k < 5; ++k) {
    e.geodesic_distance = values[k];
    f.episodes = {e};
    const std::string text = EpisodesToText(f);
    EXPECT_NE(text.find("\"info\": {\"geodesic_distance\": " + expect[k] + "}"), std::string::npos)
        << text;
    EXPECT_EQ(EpisodesFromJson(json::parse(text), "t").episodes[0], e);
  }
  const std::string text = EpisodesToText(f);
  // Floats are widened to double exactly as Python printed the float32 values.
  EXPECT_NE(text.find("\"position\": [-0.0, 9.999999747378752e-06, 100.0]"), std::string::npos);
  EXPECT_NE(text.find("\"word_list\": [\"<pad>\", \"<unk>\", \"caf\\u00e9\", \"\\\"\"]"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\"num_vocab\": 4, \"UNK_INDEX\": 1, \"PAD_INDEX\": 0}}"), std::string::npos);
}

TEST(ValidateEpisodes, RealFileHasNoProblems) {
  EXPECT_TRUE(ValidateEpisodes(ValUnseenJson(), "val_unseen.json.gz").empty());
}

TEST(ValidateEpisodes, CollectsEveryProblemWithEpisodeAndField) {
  json doc = SmallDoc();
  json& eps = doc["episodes"];
  const int id7 = eps[7]["episode_id"].get<int>();
  eps[7]["start_rotation"] = {0.0, 0.0, 1.0};
  eps[2].erase("scene_id");
  eps[3]["trajectory_id"] = "15";
  eps[4]["start_position"][1] = std::nan("");
  eps[5]["start_rotation"] = {0.0, 0.0, 0.0, 2.0};
  eps[6]["reference_path"] = json::array();
  eps[8]["goals"] = json::array();
  eps[9]["instruction"]["instruction_tokens"][3] = 99999;
  eps[1].erase("episode_id");
  doc["instruction_vocab"]["num_vocab"] = 7;
  const auto errors = ValidateEpisodes(doc, "val.json.gz");
  std::vector<std::string> messages;
  for (const auto& e : errors) messages.push_back(e.Message());
  ASSERT_EQ(errors.size(), 10u) << ::testing::PrintToString(messages);
  const auto has = [&](const std::string& m) {
    return std::find(messages.begin(), messages.end(), m) != messages.end();
  };
  EXPECT_TRUE(has("val.json.gz: episode " + std::to_string(id7) +
                  " (index 7): start_rotation: expected 4 numbers [x, y, z, w], got 3"));
  const auto id = [&](int i) { return std::to_string(eps[i]["episode_id"].get<int>()); };
  EXPECT_TRUE(has("val.json.gz: episode " + id(2) + " (index 2): scene_id: missing field"));
  EXPECT_TRUE(has("val.json.gz: episode " + id(3) +
                  " (index 3): trajectory_id: expected an integer, got string"));
  EXPECT_TRUE(has("val.json.gz: episode " + id(4) +
                  " (index 4): start_position: non-finite coordinate NaN at [1]"));
  EXPECT_TRUE(has("val.json.gz: episode " + id(5) +
                  " (index 5): start_rotation: expected a unit quaternion [x, y, z, w], got norm "
                  "2.0"));
  EXPECT_TRUE(has("val.json.gz: episode " + id(6) +
                  " (index 6): reference_path: expected at least one point, got an empty array"));
  EXPECT_TRUE(has("val.json.gz: episode " + id(8) +
                  " (index 8): goals: expected at least one goal, got an empty array"));
  EXPECT_TRUE(has("val.json.gz: episode " + id(9) +
                  " (index 9): instruction.instruction_tokens[3]: token id 99999 outside the "
                  "vocab [0, 2504)"));
  EXPECT_TRUE(has("val.json.gz: episode at index 1: episode_id: missing field"));
  EXPECT_TRUE(
      has("val.json.gz: instruction_vocab.num_vocab: expected 2504 (size of word_list), "
          "got 7"));
}

TEST(ValidateEpisodes, QuaternionToleranceIsOneThousandth) {
  json doc = SmallDoc(2);
  doc["episodes"][0]["start_rotation"] = {0.0, 0.0, 0.0, 1.0009};
  doc["episodes"][1]["start_rotation"] = {0.0, 0.0, 0.0, 1.0011};
  const auto errors = ValidateEpisodes(doc, "f");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].episode_index, 1);
}

TEST(ValidateEpisodes, ImpossibleValuesAreProblemsNamingEpisodeAndField) {
  json doc = SmallDoc(4);
  json& eps = doc["episodes"];
  eps[0]["start_position"][0] = 1e30;        // finite, but no place in a building
  eps[1]["goals"][0]["radius"] = -1.0;       // no point can be within it
  eps[2]["info"]["geodesic_distance"] = -3;  // a distance
  eps[3]["reference_path"][1][2] = -2e4;
  std::vector<std::string> fields;
  for (const auto& e : ValidateEpisodes(doc, "f")) {
    fields.push_back(std::to_string(e.episode_index) + " " + e.field);
  }
  EXPECT_EQ(fields, (std::vector<std::string>{"0 start_position", "1 goals[0].radius",
                                              "2 info.geodesic_distance", "3 reference_path[1]"}));
  eps[0]["start_position"][0] = kMaxCoordinateM;  // the bound itself is allowed
  eps[1]["goals"][0]["radius"] = 1e-3;
  eps[2]["info"]["geodesic_distance"] = 0;
  eps[3]["reference_path"][1][2] = -1.0;
  EXPECT_TRUE(ValidateEpisodes(doc, "f").empty());
}

TEST(ValidateEpisodes, TopLevelShapeProblems) {
  EXPECT_EQ(ValidateEpisodes(json::array(), "f")[0].Message(), "f: expected an object, got array");
  const auto e = ValidateEpisodes(json::object({{"episodes", 3}}), "f");
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].Message(), "f: instruction_vocab: missing field");
  EXPECT_EQ(e[1].Message(), "f: episodes: expected an array of episodes, got integer");
}

class BadFile : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::ScratchDir("bad_episodes"); }
  // The message of the InputError thrown by ReadEpisodes, or "" when nothing was thrown.
  static std::string ReadError(const std::string& path) {
    try {
      ReadEpisodes(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
};

TEST_F(BadFile, MissingFieldNamesFileEpisodeAndField) {
  json doc = SmallDoc(5);
  doc["episodes"][3]["goals"][0].erase("position");
  const std::string path = dir_ + "/missing.json.gz";
  WriteJsonFile(path, doc, -1);
  const int id = doc["episodes"][3]["episode_id"].get<int>();
  EXPECT_EQ(ReadError(path), path + ": episode " + std::to_string(id) +
                                 " (index 3): goals[0].position: missing field");
}

TEST_F(BadFile, WrongTypeNamesFileEpisodeAndField) {
  json doc = SmallDoc(5);
  doc["episodes"][4]["instruction"]["instruction_text"] = 12;
  const std::string path = dir_ + "/type.json";
  WriteJsonFile(path, doc, -1);
  const std::string msg = ReadError(path);
  const int id = doc["episodes"][4]["episode_id"].get<int>();
  EXPECT_EQ(msg, path + ": episode " + std::to_string(id) +
                     " (index 4): instruction.instruction_text: expected a string, got integer");
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

// Python's json.dump writes NaN / Infinity as bare words (not JSON): the error names the
// episode and the field instead of a byte offset.
TEST_F(BadFile, PythonNonFiniteWordsNameEpisodeAndField) {
  json doc = SmallDoc(3);
  const std::string rot = doc["episodes"][1]["start_rotation"][2].dump();
  const std::string pos = doc["episodes"][2]["start_position"][0].dump();
  doc["episodes"][1]["start_rotation"][2] = "@ROT@";
  doc["episodes"][2]["start_position"][0] = "@POS@";
  doc["episodes"][0]["instruction"]["instruction_text"] = "NaN Infinity stay words in a string";
  std::string text = doc.dump();
  text.replace(text.find("\"@ROT@\""), 7, "-Infinity");
  text.replace(text.find("\"@POS@\""), 7, "NaN");
  const std::string path = dir_ + "/nan.json";
  WriteFileAtomic(path, text);
  const auto id = [&](int i) {
    return std::to_string(doc["episodes"][i]["episode_id"].get<int>());
  };
  EXPECT_EQ(ReadError(path),
            path + ": episode " + id(1) +
                " (index 1): start_rotation: non-finite coordinate -Infinity at [2]");
  text.replace(text.find("-Infinity"), 9, rot);
  WriteFileAtomic(path, text);
  EXPECT_EQ(ReadError(path), path + ": episode " + id(2) +
                                 " (index 2): start_position: non-finite coordinate NaN at [0]");
  text.replace(text.find("NaN,"), 3, "NaNa");  // only the whole words are numbers
  WriteFileAtomic(path, text);
  EXPECT_NE(ReadError(path).find(": json: malformed JSON at byte"), std::string::npos);
  text.replace(text.find("NaNa,"), 4, pos);
  WriteFileAtomic(path, text);
  EXPECT_EQ(ReadError(path), "");  // the words inside the instruction stay text
}

TEST_F(BadFile, TruncatedGzipAndMalformedJsonAreInputErrors) {
  const std::string bytes = ReadFileBytes(testing::ValUnseenPath());  // gunzipped
  const std::string gz = Gzip(bytes);
  const std::string path = dir_ + "/truncated.json.gz";
  {
    std::ofstream out(path, std::ios::binary);
    out.write(gz.data(), static_cast<std::streamsize>(gz.size() / 2));
  }
  const std::string msg = ReadError(path);
  EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);

  const std::string bad_json = dir_ + "/broken.json";
  WriteFileAtomic(bad_json, bytes.substr(0, 5000));
  const std::string msg2 = ReadError(bad_json);
  EXPECT_EQ(msg2.rfind(bad_json + ": json: malformed JSON", 0), 0u) << msg2;
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

// A fuzzer-found episode file with the number 0.499999E9999999983: it must be an InputError
// naming the file (nlohmann's out_of_range used to escape the Python-JSON reader).
TEST(ReadEpisodes, NumberBeyondDoubleIsAnInputError) {
  const std::string path =
      std::string(SAFEVLN_SOURCE_DIR) + "/tests/data/regress/number_beyond_double.json";
  try {
    ReadEpisodes(path);
    FAIL() << "read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

}  // namespace
}  // namespace safevln
