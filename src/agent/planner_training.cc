// DAgger-style imitation learning of the learned planner: mixed-policy rollouts that store
// teacher-labelled samples, epochs on the aggregated buffer, checkpoints and resume.
#include "safevln/agent/planner_training.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>

#include "safevln/agent/scene_rollouts.h"
#include "safevln/core/byte_io.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/data/scene_shards.h"
#include "safevln/nn/train_state.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {
namespace {

// Labels every planning step with the teacher and executes the teacher or the model.
class RecordingPlanner : public Planner {
 public:
  RecordingPlanner(std::shared_ptr<const PlannerModel> model, double teacher_prob, uint64_t seed,
                   std::vector<PlannerSample>* out, int* teacher_steps)
      : model_(std::move(model)),
        p_(teacher_prob),
        rng_(seed),
        out_(out),
        teacher_steps_(teacher_steps) {}

  void Reset(const Simulator& sim, const Episode& episode) override {
    navmesh_ = &sim.navmesh();
    goal_ = episode.goals.front().position;
    if (model_) {
      text_ = std::make_unique<EncodedInstruction>(
          model_->EncodeInstruction(episode.instruction.instruction_tokens));
    }
  }

  std::vector<float> Score(const PlannerInput& input) override {
    const TeacherTargets t = ComputeTeacherTargets(input, *navmesh_, goal_);
    PlannerSample s = PlannerSampleFromInput(input);
    s.best = t.best;
    s.second = t.second;
    const bool teacher = rng_.Uniform() < p_ || !model_;
    std::vector<float> logits = teacher ? TeacherLogits(t, input, goal_) : model_->Score(s, *text_);
    *teacher_steps_ += teacher;
    if (s.best >= 0) out_->push_back(std::move(s));
    return logits;
  }
  std::string Name() const override { return "recording"; }

 private:
  std::shared_ptr<const PlannerModel> model_;
  double p_;
  Rng rng_;
  std::vector<PlannerSample>* out_;
  int* teacher_steps_;
  const NavMesh* navmesh_ = nullptr;
  Vec3f goal_ = Vec3f::Zero();
  std::unique_ptr<EncodedInstruction> text_;
};

struct EpisodeOutcome {
  std::vector<PlannerSample> samples;
  int planning_steps = 0;
  int teacher_steps = 0;
  bool success = false;
};

EpisodeOutcome RollOut(Simulator& sim, const Episode& e, const LearnedAgentModels& models,
                       const EtpNavConfig& agent_cfg, const PlannerRolloutConfig& cfg) {
  EpisodeOutcome out;
  const uint64_t seed = DeriveSeed(cfg.seed, static_cast<uint64_t>(e.episode_id));
  auto agent = MakeEtpNavAgent(
      agent_cfg,
      [&] {
        return std::make_unique<RecordingPlanner>(models.planner, cfg.teacher_prob,
                                                  DeriveSeed(seed, 3), &out.samples,
                                                  &out.teacher_steps);
      },
      LearnedWaypointSource(models, cfg.waypoints));
  sim.Reset(e.start_position, e.start_rotation);
  agent->Reset(sim, {&e, seed});
  while (!sim.episode_over()) sim.Step(agent->Act(sim));
  out.planning_steps = static_cast<int>(agent->decisions().size());
  out.success = RolloutSucceeded(sim, e);
  return out;
}

// The indices of the episodes this rank rolls out: all of them in one process, else the
// episodes of its scenes.
std::vector<size_t> EpisodesOfRank(const std::vector<Episode>& episodes, const RankGroup& ranks) {
  std::vector<size_t> out;
  std::vector<const Episode*> all;
  for (const Episode& e : episodes) all.push_back(&e);
  const std::map<std::string, int> owner = AssignScenesToShards(all, ranks.size());
  for (size_t k = 0; k < episodes.size(); ++k) {
    if (owner.at(episodes[k].scene_id) == ranks.rank()) out.push_back(k);
  }
  return out;
}

// Every rank's outcomes, placed at their episodes' indices. Collective.
std::vector<EpisodeOutcome> GatherOutcomes(const std::vector<size_t>& mine,
                                           const std::vector<EpisodeOutcome>& outcomes,
                                           size_t num_episodes, const RankGroup& ranks) {
  ByteWriter w;
  for (size_t i = 0; i < mine.size(); ++i) {
    const EpisodeOutcome& o = outcomes[i];
    w.Put(static_cast<uint64_t>(mine[i]));
    w.Put(static_cast<int32_t>(o.planning_steps));
    w.Put(static_cast<int32_t>(o.teacher_steps));
    w.Put(static_cast<uint8_t>(o.success));
    w.Str(EncodePlannerSamples(o.samples));
  }
  std::vector<EpisodeOutcome> all(num_episodes);
  for (const std::string& part : ranks.AllGather(w.bytes())) {
    ByteReader r(part, "rank rollouts", "outcomes");
    while (!r.AtEnd()) {
      const uint64_t k = r.Get<uint64_t>();
      SAFEVLN_CHECK(k < num_episodes);
      EpisodeOutcome& o = all[k];
      o.planning_steps = r.Get<int32_t>();
      o.teacher_steps = r.Get<int32_t>();
      o.success = r.Get<uint8_t>() != 0;
      o.samples = DecodePlannerSamples(r.Str(), "rank rollouts");
    }
  }
  return all;
}

}  // namespace

std::vector<PlannerSample> CollectPlannerSamples(const std::vector<Episode>& episodes,
                                                 const std::string& scenes_dir,
                                                 const LearnedAgentModels& models,
                                                 const EtpNavConfig& agent, const SimConfig& sim,
                                                 const PlannerRolloutConfig& config,
                                                 RolloutStats* stats) {
  SAFEVLN_CHECK(models.rgb && models.depth);
  SAFEVLN_CHECK(models.planner || config.teacher_prob >= 1.0);
  Stopwatch watch;
  const RankGroup& ranks = config.ranks ? *config.ranks : OneProcess();
  const std::vector<size_t> mine = EpisodesOfRank(episodes, ranks);
  std::vector<Episode> shard;
  for (size_t k : mine) shard.push_back(episodes[k]);
  std::vector<EpisodeOutcome> outcomes(shard.size());
  // Physical dynamic obstacles are carved into a navmesh built from the mesh.
  ForEachEpisodeByScene(shard, scenes_dir, agent.dynamic.enabled, sim, config.threads,
                        config.progress && ranks.is_root(), [&](Simulator& s, size_t k) {
                          outcomes[k] = RollOut(s, shard[k], models, agent, config);
                        });
  if (ranks.distributed()) outcomes = GatherOutcomes(mine, outcomes, episodes.size(), ranks);
  std::vector<PlannerSample> all;
  RolloutStats st;
  int steps = 0, teacher = 0;
  for (EpisodeOutcome& o : outcomes) {
    ++st.episodes;
    st.success_rate += o.success;
    steps += o.planning_steps;
    teacher += o.teacher_steps;
    for (PlannerSample& s : o.samples) all.push_back(std::move(s));
  }
  st.samples = static_cast<int>(all.size());
  st.success_rate /= std::max(1, st.episodes);
  st.teacher_steps = steps ? static_cast<double>(teacher) / steps : 0.0;
  st.seconds = watch.Seconds();
  if (stats) *stats = st;
  return all;
}

}  // namespace safevln

namespace safevln {

void PlannerTrainConfig::Validate() const {
  model.Validate();
  optim.Validate();
  if (rounds < 1) throw ConfigError("train.rounds", ">= 1");
  if (epochs_per_round < 1) throw ConfigError("train.epochs_per_round", ">= 1");
  if (first_round_epochs < 0) throw ConfigError("train.first_round_epochs", ">= 0");
  if (episodes_per_round < 0) throw ConfigError("train.episodes_per_round", ">= 0");
  if (!(teacher_prob_start >= 0 && teacher_prob_start <= 1)) {
    throw ConfigError("train.teacher_prob", "[0, 1]");
  }
  if (!(teacher_prob_decay >= 0 && teacher_prob_decay <= 1)) {
    throw ConfigError("train.teacher_decay", "[0, 1]");
  }
  if (!(dynamic_probability >= 0 && dynamic_probability <= 1)) {
    throw ConfigError("train.dynamic", "[0, 1]");
  }
  if (threads < 1) throw ConfigError("train.threads", ">= 1");
  if (torch_threads < 0) throw ConfigError("train.torch_threads", ">= 0");
  if (out_dir.empty()) throw ConfigError("train.out_dir", "non-empty");
}

nlohmann::json PlannerTrainConfig::ToJson() const {
  return {{"model", model.ToJson()},
          {"lambda1", optim.loss.lambda1},
          {"lambda2", optim.loss.lambda2},
          {"batch_size", optim.batch_size},
          {"lr", optim.lr},
          {"weight_decay", optim.weight_decay},
          {"grad_clip", optim.grad_clip},
          {"rounds", rounds},
          {"epochs_per_round", epochs_per_round},
          {"first_round_epochs", first_round_epochs},
          {"waypoints", waypoint_source},
          {"episodes_per_round", episodes_per_round},
          {"teacher_prob_start", teacher_prob_start},
          {"teacher_prob_decay", teacher_prob_decay},
          {"mask", mask},
          {"dynamic", dynamic_probability},
          {"seed", seed},
          {"threads", threads},
          {"reuse_buffers", reuse_buffers_dir},
          {"torch_threads", torch_threads}};
}

namespace {

// (SR, SPL) for best-checkpoint selection; higher is better.
std::pair<double, double> Score(const nlohmann::json& val) {
  return {val.value("success", 0.0), val.value("spl", 0.0)};
}

std::string BufferPath(const std::string& dir, int round) {
  return dir + "/buffer_" + std::to_string(round) + ".bin";
}

}  // namespace

PlannerTrainResult TrainLearnedPlanner(const EpisodeFile& train, const std::string& scenes_dir,
                                       const LearnedAgentModels& encoders,
                                       const EtpNavConfig& agent_in, const SimConfig& sim_in,
                                       const PlannerTrainConfig& config_in,
                                       const PlannerValidator& validate) {
  PlannerTrainConfig config = config_in;
  config.model.embedding_dim = encoders.view_feature_dim();
  config.Validate();
  Stopwatch watch;
  MakeDirs(config.out_dir);
  const std::string dir = config.out_dir;
  PlannerTrainResult result;
  result.best_path = dir + "/best.ckpt";
  result.last_path = dir + "/last.ckpt";
  EtpNavConfig agent = agent_in;
  agent.safe_vln = config.mask ? SafeVlnMode::kMask : SafeVlnMode::kOff;
  agent.track_occupancy = config.mask;  // p_o is not needed while collecting
  if (config.dynamic_probability > 0) {
    agent.dynamic.enabled = true;
    agent.dynamic.probability = config.dynamic_probability;
    agent.dynamic.mode = DynamicMode::kPhysical;
  }
  SimConfig sim = sim_in;
  ConfigureSimForLearnedAgent(encoders, &sim);
  // A resume with fewer or more rounds is allowed (a finished round does not depend on the
  // total); everything else must match, thread counts too (training threads change the bits).
  const TrainStateStore store(dir, config.ToJson(), {"rounds"});
  const RankGroup& ranks = config.ranks ? *config.ranks : OneProcess();
  const bool root = ranks.is_root();  // rank 0 validates and writes
  if (root && !config.resume) std::remove(store.state_path().c_str());  // an old run is replaced
  if (root) WriteJsonFile(dir + "/config.json", config.ToJson());

  int start_round = 0;
  nlohmann::json log = nlohmann::json::array();
  std::pair<double, double> best{-1.0, -1.0};
  std::shared_ptr<PlannerModel> model;
  std::vector<PlannerSample> buffer;
  const std::optional<CommittedTrainState> saved =
      config.resume ? store.Load() : std::optional<CommittedTrainState>();
  if (saved) {
    start_round = saved->steps_done;
    log = saved->data.at("log");
    best = {saved->data.at("best_success").get<double>(), saved->data.at("best_spl").get<double>()};
    model = std::make_shared<PlannerModel>(
        PlannerModel::Load(store.PathFor(start_round, "model.ckpt")));
    for (int r = 0; r < start_round; ++r) {
      for (PlannerSample& s : LoadPlannerSamples(BufferPath(dir, r)))
        buffer.push_back(std::move(s));
    }
  } else {
    model = std::make_shared<PlannerModel>(PlannerModel::Create(config.model, config.seed));
  }
  PlannerOptimConfig optim = config.optim;
  optim.ranks = &ranks;
  PlannerTrainer trainer(model.get(), optim);
  if (saved && start_round > 0) trainer.LoadState(store.PathFor(start_round, "optim.pt"));

  int rounds_this_call = 0;
  for (int round = start_round; round < config.rounds; ++round) {
    if (config.stop_after_rounds > 0 && rounds_this_call >= config.stop_after_rounds) break;
    Stopwatch round_watch;
    const double p = config.teacher_prob_start * std::pow(config.teacher_prob_decay, round);
    LearnedAgentModels m = encoders;
    m.planner = round == 0 && p >= 1.0 ? nullptr : std::shared_ptr<const PlannerModel>(model);
    PlannerRolloutConfig rc;
    rc.teacher_prob = m.planner ? p : 1.0;
    rc.seed = DeriveSeed(config.seed, 100 + static_cast<uint64_t>(round));
    rc.threads = config.threads;
    rc.progress = config.progress;
    rc.waypoints = config.waypoints;
    rc.ranks = &ranks;
    const auto eps = RoundEpisodes(train, round == 0 ? 0 : config.episodes_per_round,
                                   DeriveSeed(config.seed, 200 + static_cast<uint64_t>(round)));
    SetTorchThreads(1);
    RolloutStats rs;
    const std::string reuse =
        config.reuse_buffers_dir.empty() ? "" : BufferPath(config.reuse_buffers_dir, round);
    std::vector<PlannerSample> fresh =
        !reuse.empty() && FileExists(reuse)
            ? LoadPlannerSamples(reuse)
            : CollectPlannerSamples(eps, scenes_dir, m, agent, sim, rc, &rs);
    if (rs.episodes == 0) rs.samples = static_cast<int>(fresh.size());
    if (root) SavePlannerSamples(BufferPath(dir, round), fresh);
    for (PlannerSample& s : fresh) buffer.push_back(std::move(s));

    SetTorchThreads(config.torch_threads > 0 ? config.torch_threads : config.threads);
    nlohmann::json epochs = nlohmann::json::array();
    const int num_epochs = round == 0 && config.first_round_epochs > 0 ? config.first_round_epochs
                                                                       : config.epochs_per_round;
    for (int e = 0; e < num_epochs; ++e) {
      const uint64_t seed = DeriveSeed(config.seed, 1000 + 100 * static_cast<uint64_t>(round) + e);
      const PlannerEpochStats es = trainer.TrainEpoch(buffer, seed, config.progress);
      epochs.push_back({{"loss", es.loss},
                        {"accuracy", es.accuracy},
                        {"samples", es.samples},
                        {"seconds", es.seconds}});
    }
    ++rounds_this_call;
    if (!root) continue;
    nlohmann::json entry = {{"round", round + 1},
                            {"teacher_prob", rc.teacher_prob},
                            {"rollout_episodes", rs.episodes},
                            {"rollout_samples", rs.samples},
                            {"rollout_success", rs.success_rate},
                            {"rollout_teacher_steps", rs.teacher_steps},
                            {"rollout_seconds", rs.seconds},
                            {"buffer", buffer.size()},
                            {"epochs", epochs}};
    // The round's files first, then the commit that names them (train_state.h).
    const std::string step_model = store.PathFor(round + 1, "model.ckpt");
    model->Save(step_model, {{"round", round + 1}, {"train", config.ToJson()}});
    trainer.SaveState(store.PathFor(round + 1, "optim.pt"));
    WriteFileAtomic(result.last_path, ReadFileBytes(step_model));
    if (validate) {
      SetTorchThreads(1);
      LearnedAgentModels vm = encoders;
      vm.planner = model;
      entry["val"] = validate(vm);
    }
    const auto score = validate ? Score(entry["val"]) : std::make_pair(1.0 * round, 0.0);
    if (score > best) {
      best = score;
      // Without the validation's wall-clock fields (they stay in the log): the checkpoint's
      // bytes depend on the training only, so a resumed run's equal an uninterrupted one's.
      nlohmann::json val = entry.value("val", nlohmann::json());
      if (val.is_object()) {
        val.erase("seconds");
        val.erase("decision_ms");
      }
      model->Save(result.best_path,
                  {{"round", round + 1}, {"train", config.ToJson()}, {"val", val}});
      entry["best"] = true;
    }
    entry["seconds"] = round_watch.Seconds();
    log.push_back(entry);
    if (config.progress) std::fprintf(stderr, "planner round %s\n", entry.dump().c_str());
    WriteJsonFile(dir + "/train_log.json", log);
    store.Commit(round + 1,
                 {{"log", log}, {"best_success", best.first}, {"best_spl", best.second}});
  }
  SetTorchThreads(config.threads);
  result.log = log;
  result.seconds = watch.Seconds();
  return result;
}

}  // namespace safevln
