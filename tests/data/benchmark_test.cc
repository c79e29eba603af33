// Acceptance tests of the benchmark generator on the tiny split, checked against the files as a
// user would read them (PLY labels, the saved .navmesh, the connectivity graph).
#include "safevln/data/benchmark.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "safevln/core/file_io.h"
#include "safevln/data/data_check.h"
#include "safevln/data/episode.h"
#include "safevln/data/ground_truth.h"
#include "safevln/data/instruction_grounding.h"
#include "safevln/data/nav_graph.h"
#include "safevln/data/scene_semantics.h"
#include "safevln/data/vocab.h"
#include "safevln/scene/loader.h"
#include "test_paths.h"

namespace safevln {
namespace {

namespace fs = std::filesystem;

BenchmarkConfig TinyConfig(const std::string& out, uint64_t seed) {
  BenchmarkConfig c;
  c.out_dir = out;
  c.seed = seed;
  c.houses_train = c.houses_val_unseen = c.houses_test = 0;
  c.tiny = true;
  c.paths_tiny = 4;
  c.progress = false;
  return c;
}

// Relative path -> bytes of every file under `root`.
std::map<std::string, std::string> ReadTree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[fs::relative(e.path(), root).string()] =
        std::string(std::istreambuf_iterator<char>(in), {});
  }
  return files;
}

// The tiny benchmark plus one train_aug house with 2 paths.
BenchmarkConfig TinyConfigWithAug(const std::string& out) {
  BenchmarkConfig c = TinyConfig(out, 7);
  c.houses_train_aug = 1;
  c.paths_per_house_train_aug = 2;
  return c;
}

// Every file of `base` except manifest.json exists in `grown` with the same bytes.
void ExpectEveryFileKept(const std::map<std::string, std::string>& base,
                         const std::map<std::string, std::string>& grown,
                         const std::string& added) {
  for (const auto& [name, bytes] : base) {
    if (name == "manifest.json") continue;
    ASSERT_TRUE(grown.count(name)) << name;
    EXPECT_TRUE(bytes == grown.at(name)) << name << " changed when " << added << " was added";
  }
}

class TinyBenchmark : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing::ScratchDir("bench_a"));
    summary_ = new BenchmarkSummary(GenerateBenchmark(TinyConfig(*root_, 7)));
  }
  static void TearDownTestSuite() {
    delete root_;
    delete summary_;
  }
  static std::string Root() { return *root_; }
  static EpisodeFile Episodes() {
    return ReadEpisodes(BenchmarkSplitFile(Root(), "tiny", ".json.gz"));
  }
  static std::string ScenePath(const Episode& e, const std::string& suffix) {
    const std::string name = SceneName(e);
    return Root() + "/scenes/" + name + "/" + name + suffix;
  }
  static std::string* root_;
  static BenchmarkSummary* summary_;
};
std::string* TinyBenchmark::root_ = nullptr;
BenchmarkSummary* TinyBenchmark::summary_ = nullptr;

TEST_F(TinyBenchmark, WritesTheR2rCeLayout) {
  ASSERT_EQ(summary_->splits.size(), 1u);
  EXPECT_EQ(summary_->splits[0].name, "tiny");
  const EpisodeFile f = Episodes();
  EXPECT_GE(f.episodes.size(), 9u);
  EXPECT_TRUE(FileExists(BenchmarkSplitFile(Root(), "tiny", "_gt.json.gz")));
  EXPECT_TRUE(FileExists(Root() + "/manifest.json"));
  for (const Episode& e : f.episodes) {
    EXPECT_EQ(e.scene_id, BenchmarkSceneId(SceneName(e)));
    for (const char* suffix : {".ply", ".navmesh", "_connectivity.json", ".semantic.json"}) {
      EXPECT_TRUE(FileExists(ScenePath(e, suffix))) << ScenePath(e, suffix);
    }
    ASSERT_EQ(e.goals.size(), 1u);
    EXPECT_EQ(e.start_position, e.reference_path.front());
    EXPECT_EQ(e.goals[0].position, e.reference_path.back());
    EXPECT_EQ(e.instruction.instruction_tokens.size(), static_cast<size_t>(kInstructionLength));
    EXPECT_EQ(e.instruction.instruction_tokens,
              InstructionTokens(f.vocab, e.instruction.instruction_text));
  }
  const nlohmann::json m = ReadJsonFile(Root() + "/manifest.json");
  EXPECT_EQ(m["splits"]["tiny"]["episodes"].get<size_t>(), f.episodes.size());
}

TEST_F(TinyBenchmark, GoalsReachableAndGeodesicMatchesSavedNavmesh) {
  for (const Episode& e : Episodes().episodes) {
    const NavMesh nav = NavMesh::Load(ScenePath(e, ".navmesh"));
    const float geo = nav.GeodesicDistance(e.start_position, e.goals[0].position);
    ASSERT_TRUE(std::isfinite(geo)) << e.episode_id;
    EXPECT_NEAR(e.geodesic_distance, geo, 1e-4 * geo) << e.episode_id;
    EXPECT_GE(geo, 5.0f);
    EXPECT_LE(geo, 20.0f);
    EXPECT_GE(e.reference_path.size(), 5u);  // 4..7 edges
    EXPECT_LE(e.reference_path.size(), 8u);
    for (const Vec3f& p : e.reference_path) EXPECT_TRUE(nav.IsNavigable(p)) << p.transpose();
  }
}

TEST_F(TinyBenchmark, GraphEdgesAreUnobstructedStraightMoves) {
  const Episode e = Episodes().episodes.front();
  const NavMesh nav = NavMesh::Load(ScenePath(e, ".navmesh"));
  const NavGraph g = ReadNavGraph(ScenePath(e, "_connectivity.json"));
  ASSERT_GT(g.NumUnobstructedEdges(), 5);
  for (int i = 0; i < g.size(); ++i) {
    const Viewpoint& v = g.viewpoints[static_cast<size_t>(i)];
    ASSERT_TRUE(v.height.has_value());
    const Vec3f a = v.position - Vec3f(0, static_cast<float>(*v.height), 0);
    EXPECT_TRUE(nav.IsNavigable(a));
    for (int k : v.unobstructed) {
      const Viewpoint& w = g.viewpoints[static_cast<size_t>(k)];
      const Vec3f b = w.position - Vec3f(0, static_cast<float>(*w.height), 0);
      EXPECT_LE((nav.TryStep(a, b, false) - b).norm(), 0.01f) << i << "->" << k;
      EXPECT_LE(std::hypot(a.x() - b.x(), a.z() - b.z()), 3.0f + 1e-4f);
      EXPECT_TRUE(std::binary_search(v.visible.begin(), v.visible.end(), k));
      EXPECT_TRUE(std::binary_search(w.unobstructed.begin(), w.unobstructed.end(), i));
    }
  }
  // Reference paths follow graph edges.
  for (const Episode& ep : Episodes().episodes) {
    for (size_t s = 0; s + 1 < ep.reference_path.size(); ++s) {
      const auto a = NearestViewpoint(g, ep.reference_path[s], 1e-3f);
      const auto b = NearestViewpoint(g, ep.reference_path[s + 1], 1e-3f);
      ASSERT_TRUE(a && b);
      const auto& un = g.viewpoints[static_cast<size_t>(*a)].unobstructed;
      EXPECT_TRUE(std::binary_search(un.begin(), un.end(), *b));
    }
  }
}

// Object footprints per class from the PLY's own labels (not from the generator's sidecar).
std::map<int, std::pair<std::string, Aabb>> InstancesFromPly(const Mesh& mesh) {
  std::map<int, std::pair<std::string, Aabb>> out;
  for (size_t t = 0; t < mesh.NumTriangles(); ++t) {
    const TriangleLabel& l = mesh.triangle_labels[t];
    if (l.instance_id < 0 || l.class_id < 0) continue;
    auto& [name, box] = out[l.instance_id];
    name = mesh.class_names[static_cast<size_t>(l.class_id)];
    for (uint32_t v : mesh.triangles[t]) box.Extend(mesh.vertices[v]);
  }
  return out;
}

TEST_F(TinyBenchmark, InstructionsNameOnlyWhatThePathPasses) {
  const EpisodeFile f = Episodes();
  std::map<int, std::vector<std::string>> by_trajectory;
  for (const Episode& e : f.episodes) {
    const Mesh mesh = LoadMesh(ScenePath(e, ".ply"));
    const SceneSemantics sem = ReadSceneSemantics(ScenePath(e, ".semantic.json"));
    const auto instances = InstancesFromPly(mesh);
    std::vector<std::string> room_types;
    for (const Room& r : sem.rooms) room_types.push_back(r.type);
    const std::vector<LexiconEntry> lexicon = InstructionLexicon(room_types, mesh.class_names);
    // Rooms under the path and object classes within 1.5 m of its segments.
    std::set<std::string> rooms, classes;
    const auto& p = e.reference_path;
    for (size_t s = 0; s + 1 < p.size(); ++s) {
      for (int k = 0; k <= 100; ++k) {
        if (auto r = sem.RoomAt(p[s] + (k / 100.0f) * (p[s + 1] - p[s]))) {
          rooms.insert(sem.rooms[static_cast<size_t>(*r)].type);
        }
      }
      for (const auto& [id, obj] : instances) {
        if (HorizontalSegmentBoxDistance(p[s], p[s + 1], obj.second) <= 1.5f + 1e-3f) {
          classes.insert(obj.first);
        }
      }
    }
    const std::string& text = e.instruction.instruction_text;
    const int words = CountWords(text);
    EXPECT_GE(words, 10) << text;
    EXPECT_LE(words, 40) << text;
    EXPECT_EQ(text, [&] {
      std::string l = text;
      for (char& c : l) c = static_cast<char>(std::tolower(c));
      return l;
    }());
    const auto mentions = FindMentions(text, lexicon);
    EXPECT_FALSE(mentions.empty()) << text;
    for (const LexiconEntry& m : mentions) {
      const auto& allowed = m.is_room ? rooms : classes;
      EXPECT_TRUE(allowed.count(m.canonical)) << "'" << m.phrase << "' in: " << text;
    }
    by_trajectory[e.trajectory_id].push_back(text);
  }
  for (const auto& [id, texts] : by_trajectory) {
    ASSERT_EQ(texts.size(), 3u);
    EXPECT_EQ(std::set<std::string>(texts.begin(), texts.end()).size(), 3u);
  }
}

TEST_F(TinyBenchmark, LexiconCoversEveryRoomTypeAndCatalogueClass) {
  const SceneSemantics sem =
      ReadSceneSemantics(ScenePath(Episodes().episodes.front(), ".semantic.json"));
  std::vector<std::string> rooms, classes;
  for (const Room& r : sem.rooms) rooms.push_back(r.type);
  for (const FurnitureClassInfo& c : FurnitureCatalogue()) classes.push_back(c.name);
  const auto lexicon = InstructionLexicon(rooms, classes);
  for (const auto* names : {&rooms, &classes}) {
    for (const std::string& n : *names) {
      const bool found = std::any_of(lexicon.begin(), lexicon.end(),
                                     [&](const LexiconEntry& e) { return e.canonical == n; });
      EXPECT_TRUE(found) << n;
    }
  }
  // Longest match: "kitchen counter" is an object, not the room "kitchen".
  const auto m = FindMentions("walk past the kitchen counter.", lexicon);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_FALSE(m[0].is_room);
}

TEST_F(TinyBenchmark, OracleGroundTruthReplaysToTheGoal) {
  const EpisodeFile f = Episodes();
  const GroundTruth gt = ReadGroundTruth(BenchmarkSplitFile(Root(), "tiny", "_gt.json.gz"));
  ASSERT_EQ(gt.size(), f.episodes.size());
  const Mesh mesh = LoadMesh(ScenePath(f.episodes.front(), ".ply"));
  Simulator sim(mesh, NavMesh::Load(ScenePath(f.episodes.front(), ".navmesh")));
  int success = 0;
  for (const Episode& e : f.episodes) {
    const GtEntry& g = gt.at(e.episode_id);
    EXPECT_EQ(GtInvariantProblem(g), "") << e.episode_id;
    sim.Reset(e.start_position, e.start_rotation);
    std::vector<Vec3f> locations = {sim.state().position};
    for (int a : g.actions) {
      sim.Step(static_cast<Action>(a));
      if (a == static_cast<int>(Action::kMoveForward)) locations.push_back(sim.state().position);
    }
    EXPECT_TRUE(sim.episode_over());
    ASSERT_EQ(locations.size(), g.locations.size());
    for (size_t i = 0; i < locations.size(); ++i) {
      EXPECT_LE((locations[i] - g.locations[i]).norm(), 1e-4f);
    }
    success += sim.navmesh().GeodesicDistance(sim.state().position, e.goals[0].position) < 3.0f;
  }
  EXPECT_GE(success, 0.95 * static_cast<double>(f.episodes.size()));
}

TEST_F(TinyBenchmark, SameSeedGivesIdenticalBytesOtherSeedDiffers) {
  const std::string again = testing::ScratchDir("bench_b");
  GenerateBenchmark(TinyConfig(again, 7));
  auto a = ReadTree(Root()), b = ReadTree(again);
  // The only run-dependent bytes: manifest timing.
  auto drop_timing = [](std::map<std::string, std::string>& files) {
    nlohmann::json m = nlohmann::json::parse(files.at("manifest.json"));
    m.erase("timing");
    files["manifest.json"] = m.dump();
  };
  drop_timing(a);
  drop_timing(b);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs between runs with the same seed";
  }
  const std::string other = testing::ScratchDir("bench_c");
  GenerateBenchmark(TinyConfig(other, 8));
  const auto c = ReadTree(other);
  EXPECT_NE(a.at("scenes/tiny_000/tiny_000.ply"), c.at("scenes/tiny_000/tiny_000.ply"));
  EXPECT_NE(a.at("tiny/tiny.json.gz"), c.at("tiny/tiny.json.gz"));
}

TEST_F(TinyBenchmark, TrainAugAddsHousesAndLeavesEverySplitUnchanged) {
  const std::string dir = testing::ScratchDir("bench_aug");
  GenerateBenchmark(TinyConfigWithAug(dir));
  const auto aug = ReadTree(dir);
  ExpectEveryFileKept(ReadTree(Root()), aug, "train_aug");
  EXPECT_TRUE(aug.count("scenes/aug_000/aug_000.navmesh"));
  const EpisodeFile eps = ReadEpisodes(BenchmarkSplitFile(dir, "train_aug", ".json.gz"));
  ASSERT_FALSE(eps.episodes.empty());
  EXPECT_EQ(eps.vocab.word_list, Episodes().vocab.word_list);  // the vocab stays the base one
  int expected_id = kTrainAugFirstEpisodeId;
  for (const Episode& e : eps.episodes) {
    EXPECT_EQ(e.episode_id, expected_id++);
    EXPECT_EQ(SceneName(e), "aug_000");
  }
}

TEST_F(TinyBenchmark, ValSelectHousesAreSeededApartFromTrainAugAndChangeNothingElse) {
  const std::string aug_dir = testing::ScratchDir("bench_sel_aug");
  GenerateBenchmark(TinyConfigWithAug(aug_dir));
  const std::string dir = testing::ScratchDir("bench_sel");
  BenchmarkConfig c = TinyConfigWithAug(dir);
  c.houses_val_select = 1;
  c.paths_per_house_val_select = 2;
  GenerateBenchmark(c);
  const auto with = ReadTree(dir);
  ExpectEveryFileKept(ReadTree(aug_dir), with, "val_select");
  // A different house from aug_000: otherwise a model trained on train_aug would have seen it.
  ASSERT_TRUE(with.count("scenes/select_000/select_000.ply"));
  EXPECT_NE(with.at("scenes/select_000/select_000.ply"), with.at("scenes/aug_000/aug_000.ply"));
  const EpisodeFile eps = ReadEpisodes(BenchmarkSplitFile(dir, "val_select", ".json.gz"));
  ASSERT_FALSE(eps.episodes.empty());
  EXPECT_EQ(eps.vocab.word_list, Episodes().vocab.word_list);
  const GroundTruth gt = ReadGroundTruth(BenchmarkSplitFile(dir, "val_select", "_gt.json.gz"));
  int expected_id = kValSelectFirstEpisodeId;
  for (const Episode& e : eps.episodes) {
    EXPECT_EQ(e.episode_id, expected_id++);
    EXPECT_EQ(SceneName(e), "select_000");
    EXPECT_TRUE(gt.count(e.episode_id)) << e.episode_id;
  }
  const nlohmann::json m = nlohmann::json::parse(with.at("manifest.json"));
  EXPECT_EQ(m["config"]["houses_val_select"], 1);
  EXPECT_EQ(m["splits"]["val_select"]["episodes"], static_cast<int>(eps.episodes.size()));
}

TEST(SceneSemantics, JsonRoundTripAndGeometry) {
  Mesh m;
  const uint32_t mat = m.AddMaterial("x", Vec3f(0.5f, 0.5f, 0.5f));
  Aabb box;
  box.Extend({1, 0, 1});
  box.Extend({2, 1, 3});
  m.AddBox(box, mat, {0, m.ClassId("bed"), 0});
  Room r{"bedroom", {}};
  r.bounds.Extend({0, 0, 0});
  r.bounds.Extend({4, 2.6f, 4});
  m.rooms.push_back(r);
  const SceneSemantics s = ExtractSemantics(m);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].class_name, "bed");
  EXPECT_EQ(s.objects[0].bounds.max, Vec3f(2, 1, 3));
  const std::string path = testing::ScratchDir("semantics") + "/s.semantic.json";
  WriteSceneSemantics(path, s);
  EXPECT_TRUE(ReadSceneSemantics(path) == s);
  EXPECT_EQ(s.RoomAt({0.05f, 0, 2}), 0);
  EXPECT_FALSE(s.RoomAt({0.05f, 0, 2}, 0.1f).has_value());
  // Segment passing 0.5 m beside the box footprint, and one crossing it.
  EXPECT_NEAR(HorizontalSegmentBoxDistance({2.5f, 0, 0}, {2.5f, 0, 4}, box), 0.5f, 1e-6f);
  EXPECT_EQ(HorizontalSegmentBoxDistance({0, 0, 2}, {4, 0, 2}, box), 0.0f);
  EXPECT_NEAR(HorizontalSegmentBoxDistance({3, 0, 4}, {4, 0, 5}, box), std::hypot(1.0f, 1.0f),
              1e-6f);
}

TEST(ClassifyTurn, ThresholdsAndSign) {
  EXPECT_EQ(ClassifyTurn(DegToRad(10)), TurnKind::kStraight);
  EXPECT_EQ(ClassifyTurn(DegToRad(30)), TurnKind::kSlightLeft);
  EXPECT_EQ(ClassifyTurn(DegToRad(-30)), TurnKind::kSlightRight);
  EXPECT_EQ(ClassifyTurn(DegToRad(90)), TurnKind::kLeft);
  EXPECT_EQ(ClassifyTurn(DegToRad(-90)), TurnKind::kRight);
  EXPECT_EQ(ClassifyTurn(DegToRad(170)), TurnKind::kAround);
  EXPECT_EQ(ClassifyTurn(DegToRad(350)), TurnKind::kStraight);  // wraps
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

// The tiny split with R2R-like language: every claim the text makes (rooms, landmarks, their
// sides, turns, the stop landmark) is checked against the path's geometry, and every
// left / right in the text is one of those claims.
class R2rTinyBenchmark : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new std::string(testing::ScratchDir("bench_r2r"));
    BenchmarkConfig c = TinyConfig(*root_, 7);
    c.paths_tiny = 8;
    c.instructions.language = InstructionLanguage::kR2r;
    c.house.landmarks = HouseConfig::Landmarks::kRich;
    GenerateBenchmark(c);
  }
  static void TearDownTestSuite() { delete root_; }
  static std::string* root_;
};
std::string* R2rTinyBenchmark::root_ = nullptr;

int CountWord(const std::string& text, const std::string& word) {
  int n = 0;
  for (const std::string& t : Tokenize(text)) n += t == word;
  return n;
}

TEST_F(R2rTinyBenchmark, EveryClaimMatchesThePathGeometry) {
  const EpisodeFile f = ReadEpisodes(BenchmarkSplitFile(*root_, "tiny", ".json.gz"));
  const nlohmann::json meta = ReadJsonFile(BenchmarkSplitFile(*root_, "tiny", "_meta.json.gz"));
  ASSERT_FALSE(f.episodes.empty());
  const InstructionConfig cfg;
  int landmarks = 0, turns = 0, sides = 0;
  for (const Episode& e : f.episodes) {
    const std::string name = SceneName(e);
    const SceneSemantics sem =
        ReadSceneSemantics(*root_ + "/scenes/" + name + "/" + name + ".semantic.json");
    std::map<int, const SceneObject*> by_instance;
    for (const SceneObject& o : sem.objects) by_instance[o.instance_id] = &o;
    const nlohmann::json& m = meta.at(std::to_string(e.episode_id));
    const std::string& text = e.instruction.instruction_text;
    const auto& p = e.reference_path;
    auto near_path = [&](const SceneObject& o) {
      float best = INFINITY;
      for (size_t s = 0; s + 1 < p.size(); ++s) {
        best = std::min(best, HorizontalSegmentBoxDistance(p[s], p[s + 1], o.bounds));
      }
      return best;
    };
    for (const auto& o : m.at("objects_named")) {
      const SceneObject& obj = *by_instance.at(o.at("instance_id").get<int>());
      EXPECT_LE(near_path(obj), cfg.landmark_radius_m + 1e-3f) << obj.class_name << ": " << text;
      ++landmarks;
    }
    if (!m.at("stop_object").is_null()) {
      const SceneObject& obj = *by_instance.at(m.at("stop_object").get<int>());
      EXPECT_LE(HorizontalDistanceToBox(p.back(), obj.bounds), cfg.stop_radius_m + 1e-3f) << text;
    }
    int left = 0, right = 0;
    for (const auto& t : m.at("turns_named")) {
      const int v = t.at("vertex").get<int>();
      ASSERT_LT(v + 1, static_cast<int>(p.size()));
      const double before = v == 0 ? YawFromQuat(e.start_rotation) : YawTowards(p[v - 1], p[v]);
      const TurnKind k = ClassifyTurn(YawTowards(p[v], p[v + 1]) - before);
      const std::string d = t.at("direction").get<std::string>();
      const bool ok = d == "around" ? k == TurnKind::kAround
                      : d == "left" ? (k == TurnKind::kLeft || k == TurnKind::kSlightLeft)
                                    : (k == TurnKind::kRight || k == TurnKind::kSlightRight);
      EXPECT_TRUE(ok) << "turn " << d << " at vertex " << v << ": " << text;
      left += d == "left", right += d == "right";
      ++turns;
    }
    for (const auto& s : m.at("sides_named")) {
      const SceneObject& obj = *by_instance.at(s.at("instance_id").get<int>());
      const Vec3f c = (obj.bounds.min + obj.bounds.max) / 2;
      // The side at the path segment closest to the object.
      size_t seg = 0;
      float best = INFINITY;
      for (size_t k = 0; k + 1 < p.size(); ++k) {
        const float d = HorizontalSegmentBoxDistance(p[k], p[k + 1], obj.bounds);
        if (d < best) best = d, seg = k;
      }
      const Vec3f u = p[seg + 1] - p[seg], w = c - p[seg];
      const bool is_left = u.z() * w.x() - u.x() * w.z() > 0;  // left of the heading
      EXPECT_EQ(s.at("side").get<std::string>(), is_left ? "left" : "right") << text;
      left += s.at("side") == "left", right += s.at("side") == "right";
      ++sides;
    }
    EXPECT_EQ(CountWord(text, "left"), left) << text;
    EXPECT_EQ(CountWord(text, "right"), right) << text;
    EXPECT_GE(CountWords(text), cfg.min_words) << text;
  }
  EXPECT_GT(landmarks, 0);
  EXPECT_GT(turns, 0);
}

// The grounding checker (`data check --scenes-dir`) passes every instruction of the split and
// finds each kind of false claim planted in its meta file.
TEST_F(R2rTinyBenchmark, GroundingCheckerPassesTheSplitAndCatchesFalseClaims) {
  const std::string episodes = BenchmarkSplitFile(*root_, "tiny", ".json.gz");
  const std::string meta_file = BenchmarkSplitFile(*root_, "tiny", "_meta.json.gz");
  const EpisodeFile f = ReadEpisodes(episodes);
  const nlohmann::json meta = ReadJsonFile(meta_file);
  const GroundingReport ok = CheckInstructionGrounding(f, meta, meta_file, *root_);
  EXPECT_EQ(ok.instructions, static_cast<int>(f.episodes.size()));
  EXPECT_EQ(ok.instructions_grounded, ok.instructions);
  EXPECT_TRUE(ok.problems.empty()) << ok.problems.front();
  EXPECT_GT(ok.claims, ok.instructions);
  DataCheckOptions opt;
  opt.scenes_dir = *root_;
  const DataCheckReport report = CheckEpisodeFile(episodes, opt);
  EXPECT_TRUE(report.grounding_checked);
  EXPECT_TRUE(report.ok());

  // A turn said the wrong way, a landmark that is not a claim, a claimed side flipped.
  for (const Episode& e : f.episodes) {
    const std::string id = std::to_string(e.episode_id);
    nlohmann::json bad = meta;
    nlohmann::json& m = bad[id];
    std::string expected;
    if (!m["turns_named"].empty()) {
      std::string& d = m["turns_named"][0]["direction"].get_ref<std::string&>();
      d = d == "left" ? "right" : "left";
      expected = "where the path does not";
    } else if (!m["sides_named"].empty()) {
      std::string& d = m["sides_named"][0]["side"].get_ref<std::string&>();
      d = d == "left" ? "right" : "left";
      expected = "it is on the other side";
    } else {
      continue;
    }
    const GroundingReport r = CheckInstructionGrounding(f, bad, meta_file, *root_);
    ASSERT_FALSE(r.problems.empty()) << e.instruction.instruction_text;
    EXPECT_NE(r.problems.front().find(expected), std::string::npos) << r.problems.front();
    EXPECT_EQ(r.problems.front().rfind("episode " + id + ":", 0), 0u) << r.problems.front();
  }
  for (const Episode& e : f.episodes) {
    nlohmann::json bad = meta;
    nlohmann::json& m = bad[std::to_string(e.episode_id)];
    if (m["objects_named"].empty()) continue;
    m["objects_named"].erase(m["objects_named"].begin());
    if (!m["stop_object"].is_null()) m["stop_object"] = nullptr;
    const GroundingReport r = CheckInstructionGrounding(f, bad, meta_file, *root_);
    ASSERT_FALSE(r.problems.empty()) << e.instruction.instruction_text;
    EXPECT_NE(r.problems.back().find("not a claim"), std::string::npos) << r.problems.back();
    break;
  }
}

TEST_F(R2rTinyBenchmark, ObjectsCarryColoursAndTheHousesRichLandmarks) {
  const EpisodeFile f = ReadEpisodes(BenchmarkSplitFile(*root_, "tiny", ".json.gz"));
  const std::string name = SceneName(f.episodes.front());
  const SceneSemantics sem =
      ReadSceneSemantics(*root_ + "/scenes/" + name + "/" + name + ".semantic.json");
  std::set<std::string> classes;
  for (const SceneObject& o : sem.objects) {
    if (IsStructuralClass(o.class_name)) continue;
    EXPECT_FALSE(o.colour.empty()) << o.class_name;
    classes.insert(o.class_name);
  }
  const std::set<std::string> rich = {"painting", "mirror",    "fireplace", "staircase", "vase",
                                      "clock",    "trash can", "radiator",  "television"};
  EXPECT_TRUE(std::any_of(rich.begin(), rich.end(),
                          [&](const std::string& c) { return classes.count(c) > 0; }));
}

TEST(ColourName, NearestNamedColour) {
  EXPECT_EQ(ColourName(Vec3f(0.95f, 0.95f, 0.95f)), "white");
  EXPECT_EQ(ColourName(Vec3f(0.05f, 0.05f, 0.05f)), "black");
  EXPECT_EQ(ColourName(Vec3f(0.8f, 0.15f, 0.1f)), "red");
  EXPECT_EQ(ColourName(Vec3f(0.55f, 0.38f, 0.22f)), "wooden");
}

}  // namespace
}  // namespace safevln
