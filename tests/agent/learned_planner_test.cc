// The learned planner adapter: samples from the graph, masking through the agent, a full
// episode with small random models, and deterministic teacher-labelled rollouts.
#include "safevln/agent/learned_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "agent_fixtures.h"
#include "safevln/agent/planner_ensemble.h"
#include "safevln/agent/planner_training.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/data/episode.h"
#include "safevln/navmesh/navmesh.h"
#include "safevln/scene/loader.h"

namespace safevln {
namespace {

using agent_test::AddSolid;
using agent_test::PointGoalEpisode;
using agent_test::RunEpisode;

LearnedAgentModels SmallModels(uint64_t seed) {
  SetTorchThreads(1);
  WaypointModelConfig wc;
  wc.input_resolution = 16;
  wc.encoder_channels = {4, 8};
  wc.embedding_dim = 8;
  wc.d_model = 16;
  wc.num_heads = 2;
  wc.ff_dim = 16;
  RgbEncoderConfig rc;
  rc.input_resolution = 16;
  rc.channels = {4, 8};
  rc.embedding_dim = 8;
  rc.object_classes = {"table"};
  rc.room_types = {"kitchen", "office"};
  LearnedAgentModels m;
  m.depth = std::make_shared<const WaypointPredictor>(WaypointPredictor::Create(wc, seed));
  m.rgb = std::make_shared<const RgbEncoder>(RgbEncoder::Create(rc, seed));
  PlannerModelConfig pc;
  pc.vocab_size = 30;
  pc.embedding_dim = m.view_feature_dim();
  pc.d_model = 16;
  pc.num_heads = 2;
  pc.text_layers = 1;
  pc.graph_layers = 1;
  pc.ff_dim = 32;
  m.planner = std::make_shared<const PlannerModel>(PlannerModel::Create(pc, seed));
  return m;
}

Mesh TwoRooms() {
  Mesh m = agent_test::Room(-4, -3, 4, 3);
  AddSolid(&m, Aabb::Of(-0.1f, 0, -3, 0.1f, 2.5f, 1.5f), "wall");  // a door gap at z in (1.5, 3)
  AddSolid(&m, Aabb::Of(-3, 0, -2.5f, -2.5f, 0.8f, -2), "table");
  return m;
}

Episode WithInstruction(Episode e) {
  e.instruction.instruction_tokens = {4, 9, 2, 17, 5, 0, 0, 0};
  return e;
}

TEST(PlannerSampleFromInput, CopiesTheGraphNodes) {
  TopoGraph g;
  g.UpdateCurrent(Vec3f(0, 0, 0), {1.0f, 2.0f}, 0);
  g.AddCandidates({{Vec3f(2, 0, 0), {3.0f, 4.0f}}, {Vec3f(0, 0, -2), {5.0f, 6.0f}}}, 0);
  g.UpdateCurrent(Vec3f(2.1f, 0, 0), {7.0f, 8.0f}, 1);  // absorbs the first ghost
  g.AddCandidates({{Vec3f(4, 0, 0), {9.0f, 9.0f}}}, 1);
  const int blocked = g.GhostIds().back();
  g.BlockGhost(blocked);
  const std::vector<int> tokens = {3, 4, 0};
  const PlannerInput in = BuildPlannerInput(g, Vec3f(2.1f, 0, 0), 0.0f, 1, &tokens);
  const PlannerSample s = PlannerSampleFromInput(in);
  ASSERT_EQ(s.num_nodes(), static_cast<int>(in.nodes.size()));
  EXPECT_TRUE(s.node_embeddings[0].empty());  // STOP
  for (int i = 1; i < s.num_nodes(); ++i) {
    EXPECT_EQ(s.node_embeddings[i], g.node(in.nodes[i].graph_id).embedding);
    EXPECT_EQ(s.step_ids[i], in.nodes[i].step_id);
    EXPECT_EQ(s.selectable[i] != 0, in.nodes[i].selectable);
    EXPECT_EQ(s.position_features[i], in.nodes[i].position_features);
  }
  EXPECT_EQ(s.pair_distances, in.pair_distances);
  EXPECT_EQ(s.tokens, tokens);
  EXPECT_EQ(s.selectable[in.IndexOfGraphNode(blocked)], 0);
}

TEST(LearnedPlanner, VisitedAndBlockedNodesAreMaskedAndNeverRanked) {
  const LearnedAgentModels m = SmallModels(1);
  TopoGraph g;
  const std::vector<float> emb(m.view_feature_dim(), 0.5f);
  g.UpdateCurrent(Vec3f(0, 0, 0), emb, 0);
  g.AddCandidates({{Vec3f(2, 0, 0), emb}, {Vec3f(0, 0, 2), emb}, {Vec3f(-2, 0, 0), emb}}, 0);
  g.UpdateCurrent(Vec3f(2, 0, 0), emb, 1);
  g.BlockGhost(g.GhostIds().front());
  const std::vector<int> tokens = {4, 5, 6};
  const PlannerInput in = BuildPlannerInput(g, Vec3f(2, 0, 0), 0.0f, 1, &tokens);
  LearnedPlanner p(m.planner);
  const auto logits = p.Score(in);
  ASSERT_EQ(logits.size(), in.nodes.size());
  for (size_t i = 0; i < in.nodes.size(); ++i) {
    if (!in.nodes[i].selectable) {
      EXPECT_EQ(logits[i], kMaskedLogit);
    }
  }
  for (int i : RankSelectable(logits, in)) EXPECT_TRUE(in.nodes[i].selectable);
}

TEST(LearnedEtpNavAgent, RunsAnEpisodeDeterministically) {
  const LearnedAgentModels m = SmallModels(2);
  SimConfig sc;
  ConfigureSimForLearnedAgent(m, &sc);
  EXPECT_EQ(sc.panorama.rgb_resolution, 16);
  EXPECT_TRUE(sc.panorama.modalities & kModalityRgb);
  const Mesh mesh = TwoRooms();
  Simulator sim(mesh, NavMesh::Build(mesh), sc);
  const Episode e = WithInstruction(PointGoalEpisode(Vec3f(-2, 0, 0), 0.0f, Vec3f(2, 0, 0)));
  EtpNavConfig cfg;
  auto a = MakeLearnedEtpNavAgent(cfg, m);
  const auto r1 = RunEpisode(sim, *a, e, 7);
  EXPECT_EQ(r1.stats["planner"], "learned");
  EXPECT_GE(r1.stats["planning_steps"].get<int>(), 1);
  const int view_dim = m.view_feature_dim();
  for (int id : a->graph().VisitedIds()) {
    EXPECT_EQ(static_cast<int>(a->graph().node(id).embedding.size()), view_dim);
  }
  auto b = MakeLearnedEtpNavAgent(cfg, m);
  const auto r2 = RunEpisode(sim, *b, e, 7);
  EXPECT_EQ(r1.positions, r2.positions);
}

TEST(AverageLogProbabilities, IsTheMeanLogSoftmaxOverSelectableNodes) {
  const float m = kMaskedLogit;
  const std::vector<std::vector<float>> logits = {{0.0f, 1.0f, m, 2.0f}, {3.0f, 0.0f, m, 0.0f}};
  const std::vector<float> mean = AverageLogProbabilities(logits);
  ASSERT_EQ(mean.size(), 4u);
  EXPECT_EQ(mean[2], kMaskedLogit);
  for (int i : {0, 1, 3}) {
    double expected = 0.0;
    for (const auto& l : logits) {
      const double z = std::exp(l[0]) + std::exp(l[1]) + std::exp(l[3]);
      expected += 0.5 * (l[i] - std::log(z));
    }
    EXPECT_NEAR(mean[i], expected, 1e-5) << i;
  }
  // One member: its log-softmax, which ranks like the logits.
  const std::vector<float> one = AverageLogProbabilities({logits[0]});
  EXPECT_NEAR(one[3] - one[1], 1.0f, 1e-5);
  EXPECT_NEAR(std::exp(one[0]) + std::exp(one[1]) + std::exp(one[3]), 1.0, 1e-5);
}

PlannerInput SmallGraphInput(const LearnedAgentModels& m, TopoGraph* g) {
  const std::vector<float> emb(m.view_feature_dim(), 0.25f);
  std::vector<float> other = emb;
  other[0] = 0.9f;
  g->UpdateCurrent(Vec3f(0, 0, 0), emb, 0);
  g->AddCandidates({{Vec3f(2, 0, 0), emb}, {Vec3f(0, 0, 2), other}, {Vec3f(-2, 0, 0), emb}}, 0);
  static const std::vector<int> tokens = {4, 5, 6};
  return BuildPlannerInput(*g, Vec3f(0, 0, 0), 0.0f, 0, &tokens);
}

TEST(LearnedPlanner, AnEnsembleScoresTheMeanOfItsMembersLogProbabilities) {
  const LearnedAgentModels a = SmallModels(1);
  LearnedAgentModels b = SmallModels(1);
  b.planner = SmallModels(2).planner;  // another planner on a's encoders (same config)
  TopoGraph g;
  const PlannerInput in = SmallGraphInput(a, &g);
  LearnedPlanner pa(a.planner), pb(b.planner);
  LearnedPlanner both(std::vector<std::shared_ptr<const PlannerModel>>{a.planner, b.planner});
  const std::vector<float> expected = AverageLogProbabilities({pa.Score(in), pb.Score(in)});
  EXPECT_EQ(both.Score(in), expected);
  EXPECT_NE(pa.Score(in), pb.Score(in));  // the members really differ
}

TEST(PlannerEnsemble, WritesLoadsAndRejectsMembersWithOtherEncoders) {
  const std::string root = ::testing::TempDir() + "/planner_ensemble";
  const LearnedAgentModels a = SmallModels(1);
  const auto save = [](const LearnedAgentModels& m, const std::string& dir) {
    MakeDirs(dir);
    m.planner->Save(dir + "/" + kPlannerFile);
    m.rgb->Save(dir + "/" + kRgbEncoderFile);
    m.depth->Save(dir + "/" + kDepthEncoderFile);
  };
  LearnedAgentModels b = a;
  b.planner = SmallModels(2).planner;
  save(a, root + "/a");
  save(b, root + "/b");
  save(SmallModels(3), root + "/other_encoders");
  const std::string out = root + "/ens";
  MakeDirs(out);
  WriteFileAtomic(out + "/" + EnsemblePlannerFile(3), "stale");
  EXPECT_EQ(WritePlannerEnsemble({root + "/a", root + "/b"}, out, {{"command", "test"}}), 2);
  EXPECT_FALSE(FileExists(out + "/" + EnsemblePlannerFile(3)));
  const LearnedAgentModels e = LoadLearnedAgentModels(out);
  ASSERT_EQ(e.ensemble.size(), 1u);
  EXPECT_EQ(e.planners().size(), 2u);
  EXPECT_EQ(e.manifest["planners"], 2);
  EXPECT_EQ(e.manifest["members"].size(), 2u);
  TopoGraph g;
  const PlannerInput in = SmallGraphInput(a, &g);
  LearnedPlanner loaded(e.planners()), pa(a.planner), pb(b.planner);
  EXPECT_EQ(loaded.Score(in), AverageLogProbabilities({pa.Score(in), pb.Score(in)}));

  const std::string bad = root + "/bad";
  try {
    WritePlannerEnsemble({root + "/a", root + "/other_encoders"}, bad, {});
    FAIL() << "members with other encoders were accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("other_encoders/rgb_encoder.ckpt"), std::string::npos)
        << err.what();
  }
  EXPECT_FALSE(FileExists(bad + "/manifest.json"));
  EXPECT_THROW(WritePlannerEnsemble({root + "/missing"}, bad, {}), InputError);
}

// The members' training vocabulary travels with the ensemble; members that read other words
// cannot form one, and a member that never recorded its vocabulary leaves the ensemble without.
TEST(PlannerEnsemble, CarriesTheMembersVocabularyAndRefusesAnother) {
  const std::string root = ::testing::TempDir() + "/planner_ensemble_vocab";
  const LearnedAgentModels a = SmallModels(1);
  const Vocab words = Vocab::FromWordList({"<pad>", "<unk>", "go", "left", "stop"});
  Vocab swapped = Vocab::FromWordList({"<pad>", "<unk>", "left", "go", "stop"});
  const auto save = [&a](const std::string& dir, const Vocab* vocab) {
    MakeDirs(dir);
    a.planner->Save(dir + "/" + kPlannerFile);
    a.rgb->Save(dir + "/" + kRgbEncoderFile);
    a.depth->Save(dir + "/" + kDepthEncoderFile);
    if (vocab) WriteEpisodes(dir + "/" + kVocabFile, EpisodeFile{{}, *vocab});
  };
  save(root + "/a", &words);
  save(root + "/b", &words);
  save(root + "/swapped", &swapped);
  save(root + "/none", nullptr);

  WritePlannerEnsemble({root + "/a", root + "/b"}, root + "/ens", {});
  const LearnedAgentModels e = LoadLearnedAgentModels(root + "/ens");
  ASSERT_TRUE(e.vocab.has_value());
  EXPECT_EQ(*e.vocab, words);
  EXPECT_EQ(VocabDifference(*e.vocab, words), "");

  try {
    WritePlannerEnsemble({root + "/a", root + "/swapped"}, root + "/bad", {});
    FAIL() << "members with other vocabularies were accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("word 2 is"), std::string::npos) << err.what();
  }
  EXPECT_FALSE(FileExists(root + "/bad/manifest.json"));

  WritePlannerEnsemble({root + "/a", root + "/none"}, root + "/ens", {});
  EXPECT_FALSE(FileExists(root + "/ens/" + kVocabFile));
  EXPECT_FALSE(LoadLearnedAgentModels(root + "/ens").vocab.has_value());
}

class RolloutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "/planner_rollout";
    MakeDirs(dir_);
    const Mesh mesh = TwoRooms();
    SavePly(mesh, dir_ + "/two_rooms.ply");
    NavMesh::Build(mesh).Save(dir_ + "/two_rooms.navmesh");
    for (int i = 0; i < 4; ++i) {
      Episode e = WithInstruction(
          PointGoalEpisode(Vec3f(-2.0f, 0, -1.0f + 0.5f * i), 0.3f * i, Vec3f(2.5f, 0, -1.0f), i));
      e.scene_id = "two_rooms.ply";
      episodes_.push_back(e);
    }
    sim_.panorama.render.num_threads = 1;
    ConfigureSimForLearnedAgent(models_, &sim_);
    agent_.track_occupancy = false;
    rollout_.progress = false;
  }
  std::string dir_;
  std::vector<Episode> episodes_;
  SimConfig sim_;
  const LearnedAgentModels models_ = SmallModels(3);
  EtpNavConfig agent_;
  PlannerRolloutConfig rollout_;
};

TEST_F(RolloutTest, TeacherRolloutsAreLabelledAndDeterministic) {
  const LearnedAgentModels& m = models_;
  EtpNavConfig& agent = agent_;
  PlannerRolloutConfig& rc = rollout_;
  RolloutStats st;
  const auto a = CollectPlannerSamples(episodes_, dir_, m, agent, sim_, rc, &st);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(st.episodes, 4);
  EXPECT_EQ(st.teacher_steps, 1.0);
  EXPECT_EQ(st.success_rate, 1.0);  // the teacher reaches a goal in the next room
  for (const auto& s : a) {
    ASSERT_GE(s.best, 0);
    EXPECT_TRUE(s.selectable[s.best]);
    EXPECT_EQ(s.tokens, episodes_[0].instruction.instruction_tokens);
  }
  rc.threads = 1;
  const auto b = CollectPlannerSamples(episodes_, dir_, m, agent, sim_, rc);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].node_embeddings, b[i].node_embeddings);
    EXPECT_EQ(a[i].best, b[i].best);
    EXPECT_EQ(a[i].second, b[i].second);
  }
  // The model's own actions still get teacher labels.
  rc.teacher_prob = 0.0;
  const auto c = CollectPlannerSamples(episodes_, dir_, m, agent, sim_, rc, &st);
  EXPECT_EQ(st.teacher_steps, 0.0);
  for (const auto& s : c) EXPECT_GE(s.best, 0);
}

TEST_F(RolloutTest, DynamicObstacleRolloutsAreLabelledAndDeterministic) {
  const LearnedAgentModels& m = models_;
  EtpNavConfig& agent = agent_;
  PlannerRolloutConfig& rc = rollout_;
  const auto clean = CollectPlannerSamples(episodes_, dir_, m, agent, sim_, rc);
  // Every selection gets an obstacle (unless it is near the goal or cuts it off).
  agent.dynamic.enabled = true;
  agent.dynamic.probability = 1.0;
  RolloutStats st;
  const auto a = CollectPlannerSamples(episodes_, dir_, m, agent, sim_, rc, &st);
  const auto b = CollectPlannerSamples(episodes_, dir_, m, agent, sim_, rc);
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(st.episodes, 4);
  ASSERT_EQ(a.size(), b.size());
  bool differs = a.size() != clean.size();
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_GE(a[i].best, 0);
    EXPECT_TRUE(a[i].selectable[a[i].best]);
    EXPECT_EQ(a[i].node_embeddings, b[i].node_embeddings);
    EXPECT_EQ(a[i].best, b[i].best);
    differs = differs || i >= clean.size() || a[i].node_embeddings != clean[i].node_embeddings;
  }
  // The person is in the panoramas, so the stored features are not those of the clean rollouts.
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace safevln

namespace safevln {
namespace {

// The committed models are what `safevln demo` loads: they must load together (the planner's
// input size matches the encoders) and carry the manifest the brief asks for. An ensemble's
// manifest carries each member's training manifest.
void ExpectTrainingManifest(const nlohmann::json& m) {
  for (const char* key : {"command", "seed", "data", "git_commit", "validation"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_TRUE(m["validation"].contains("metrics"));
  EXPECT_NE(m["command"].get<std::string>().find("safevln train agent"), std::string::npos);
}

TEST(ShippedAgentModels, LoadTogetherAndCarryAManifest) {
  const std::string dir = std::string(SAFEVLN_SOURCE_DIR) + "/models/agent";
  ASSERT_TRUE(LearnedAgentModelsExist(dir)) << dir;
  const LearnedAgentModels m = LoadLearnedAgentModels(dir);
  for (const auto& p : m.planners()) {
    EXPECT_EQ(p->config().embedding_dim, m.view_feature_dim());
  }
  if (!m.manifest.contains("members")) {
    ExpectTrainingManifest(m.manifest);
    return;
  }
  EXPECT_NE(m.manifest["command"].get<std::string>().find("safevln train ensemble"),
            std::string::npos);
  EXPECT_TRUE(m.manifest.contains("git_commit"));
  ASSERT_TRUE(m.manifest.contains("validation"));  // the run that selected the ensemble
  for (const auto& v : m.manifest["validation"]) EXPECT_TRUE(v["metrics"].contains("success"));
  EXPECT_EQ(m.manifest["planners"].get<size_t>(), m.planners().size());
  for (const auto& member : m.manifest["members"]) ExpectTrainingManifest(member["manifest"]);
}

}  // namespace
}  // namespace safevln
