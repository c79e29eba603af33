// DAgger-style imitation learning of the candidate policy: mixed-policy rollouts that store
// teacher-labelled episodes, epochs on the aggregated buffer, checkpoints and resume.
#include "safevln/agent/candidate_training.h"

#include <cmath>
#include <cstdio>
#include <optional>

#include "safevln/agent/candidate_teacher.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/nn/train_state.h"
#include "safevln/nn/waypoint_model.h"

namespace safevln {
namespace {

// Labels every decision with the teacher and executes the teacher or the model. The model
// sees every step (its recurrent state follows the executed trajectory either way).
class RecordingCandidatePolicy : public CandidatePolicy {
 public:
  RecordingCandidatePolicy(std::shared_ptr<const CandidatePolicyModel> model,
                           const RgbEncoder* patches, double teacher_prob, uint64_t seed,
                           CandidateEpisodeSample* out, int* teacher_steps)
      : model_(std::move(model)),
        patches_(patches),
        p_(teacher_prob),
        rng_(seed),
        out_(out),
        teacher_(teacher_steps) {}

  void Reset(const Simulator& sim, const Episode& episode) override {
    sim_ = &sim;
    goal_ = episode.goals.front().position;
    out_->tokens = episode.instruction.instruction_tokens;
    if (model_) state_ = model_->Begin(episode.instruction.instruction_tokens);
  }

  std::vector<float> Score(const DecisionObservation& obs) override {
    CandidateStepSample s = CandidateStepFromObservation(obs, patches_);
    s.label = CandidateTeacherLabel(*sim_, goal_, obs);
    std::vector<float> logits = model_ ? model_->Step(s, &*state_) : std::vector<float>();
    const bool teacher = !model_ || rng_.Uniform() < p_;
    if (teacher) {
      logits.assign(obs.candidates.size() + 1, 0.0f);
      logits[s.label] = 1.0f;
    }
    *teacher_ += teacher;
    out_->steps.push_back(std::move(s));
    return logits;
  }
  std::string Name() const override { return "recording"; }

 private:
  std::shared_ptr<const CandidatePolicyModel> model_;
  const RgbEncoder* patches_;  // null: no grid-memory inputs
  double p_;
  Rng rng_;
  CandidateEpisodeSample* out_;
  int* teacher_;
  const Simulator* sim_ = nullptr;
  Vec3f goal_ = Vec3f::Zero();
  std::optional<CandidatePolicyState> state_;
};

struct EpisodeOutcome {
  CandidateEpisodeSample sample;
  int teacher_steps = 0;
  bool success = false;
};

std::pair<double, double> Score(const nlohmann::json& val) {
  return {val.value("success", 0.0), val.value("spl", 0.0)};
}

std::string BufferPath(const std::string& dir, int round) {
  return dir + "/buffer_" + std::to_string(round) + ".bin";
}

}  // namespace

std::vector<CandidateEpisodeSample> CollectCandidateEpisodes(
    const std::vector<Episode>& episodes, const std::string& scenes_dir,
    const CandidateAgentModels& models, const CandidateAgentConfig& agent_in, const SimConfig& sim,
    const CandidateRolloutConfig& config, RolloutStats* stats) {
  SAFEVLN_CHECK(models.encoders.rgb && models.encoders.depth);
  SAFEVLN_CHECK(models.policy || config.teacher_prob >= 1.0);
  Stopwatch watch;
  CandidateAgentConfig agent_cfg = agent_in;
  agent_cfg.safe_vln = SafeVlnMode::kOff;
  agent_cfg.track_occupancy = false;  // p_o is not needed while collecting
  std::vector<EpisodeOutcome> outcomes(episodes.size());
  ForEachEpisodeByScene(
      episodes, scenes_dir, agent_cfg.dynamic.enabled, sim, config.threads, config.progress,
      [&](Simulator& s, size_t k) {
        const Episode& e = episodes[k];
        EpisodeOutcome& out = outcomes[k];
        const uint64_t seed = DeriveSeed(config.seed, static_cast<uint64_t>(e.episode_id));
        auto agent = MakeCandidateAgent(
            agent_cfg, models.encoders,
            std::make_unique<RecordingCandidatePolicy>(
                models.policy, config.grid_memory ? models.encoders.rgb.get() : nullptr,
                config.teacher_prob, DeriveSeed(seed, 3), &out.sample, &out.teacher_steps),
            config.waypoints);
        s.Reset(e.start_position, e.start_rotation);
        agent->Reset(s, {&e, seed});
        while (!s.episode_over()) s.Step(agent->Act(s));
        out.success = RolloutSucceeded(s, e);
      });
  std::vector<CandidateEpisodeSample> all;
  RolloutStats st;
  int steps = 0, teacher = 0;
  for (EpisodeOutcome& o : outcomes) {
    ++st.episodes;
    st.success_rate += o.success;
    steps += static_cast<int>(o.sample.steps.size());
    teacher += o.teacher_steps;
    all.push_back(std::move(o.sample));
  }
  st.samples = steps;
  st.success_rate /= std::max(1, st.episodes);
  st.teacher_steps = steps ? static_cast<double>(teacher) / steps : 0.0;
  st.seconds = watch.Seconds();
  if (stats) *stats = st;
  return all;
}

void CandidateTrainConfig::Validate() const {
  model.Validate();
  optim.Validate();
  if (rounds < 1) throw ConfigError("train.rounds", ">= 1");
  if (epochs_per_round < 1) throw ConfigError("train.epochs_per_round", ">= 1");
  if (episodes_per_round < 0) throw ConfigError("train.episodes_per_round", ">= 0");
  if (!(teacher_prob_start >= 0 && teacher_prob_start <= 1)) {
    throw ConfigError("train.teacher_prob", "[0, 1]");
  }
  if (!(teacher_prob_decay >= 0 && teacher_prob_decay <= 1)) {
    throw ConfigError("train.teacher_decay", "[0, 1]");
  }
  if (threads < 1) throw ConfigError("train.threads", ">= 1");
  if (torch_threads < 0) throw ConfigError("train.torch_threads", ">= 0");
  if (out_dir.empty()) throw ConfigError("train.out_dir", "non-empty");
}

nlohmann::json CandidateTrainConfig::ToJson() const {
  return {{"model", model.ToJson()},
          {"batch_episodes", optim.batch_episodes},
          {"lr", optim.lr},
          {"weight_decay", optim.weight_decay},
          {"grad_clip", optim.grad_clip},
          {"rounds", rounds},
          {"epochs_per_round", epochs_per_round},
          {"episodes_per_round", episodes_per_round},
          {"teacher_prob_start", teacher_prob_start},
          {"teacher_prob_decay", teacher_prob_decay},
          {"waypoints", waypoint_source},
          {"seed", seed},
          {"threads", threads},
          {"torch_threads", torch_threads}};
}

CandidateTrainResult TrainCandidatePolicy(const EpisodeFile& train, const std::string& scenes_dir,
                                          const LearnedAgentModels& encoders,
                                          const CandidateAgentConfig& agent,
                                          const SimConfig& sim_in,
                                          const CandidateTrainConfig& config_in,
                                          const CandidateValidator& validate) {
  CandidateTrainConfig config = config_in;
  config.model.feature_dim = encoders.view_feature_dim();
  config.Validate();
  Stopwatch watch;
  MakeDirs(config.out_dir);
  const std::string dir = config.out_dir;
  CandidateTrainResult result;
  result.best_path = dir + "/best.ckpt";
  result.last_path = dir + "/last.ckpt";
  SimConfig sim = sim_in;
  ConfigureSimForLearnedAgent(encoders, &sim);
  const TrainStateStore store(dir, config.ToJson(), {"rounds"});
  if (!config.resume) std::remove(store.state_path().c_str());  // an old run is replaced
  WriteJsonFile(dir + "/config.json", config.ToJson());

  int start_round = 0;
  nlohmann::json log = nlohmann::json::array();
  std::pair<double, double> best{-1.0, -1.0};
  std::shared_ptr<CandidatePolicyModel> model;
  std::vector<CandidateEpisodeSample> buffer;
  const std::optional<CommittedTrainState> saved =
      config.resume ? store.Load() : std::optional<CommittedTrainState>();
  if (saved) {
    start_round = saved->steps_done;
    log = saved->data.at("log");
    best = {saved->data.at("best_success").get<double>(), saved->data.at("best_spl").get<double>()};
    model = std::make_shared<CandidatePolicyModel>(
        CandidatePolicyModel::Load(store.PathFor(start_round, "model.ckpt")));
    for (int r = 0; r < start_round; ++r) {
      for (CandidateEpisodeSample& e : LoadCandidateEpisodes(BufferPath(dir, r))) {
        buffer.push_back(std::move(e));
      }
    }
  } else {
    model = std::make_shared<CandidatePolicyModel>(
        CandidatePolicyModel::Create(config.model, config.seed));
  }
  CandidatePolicyTrainer trainer(model.get(), config.optim);
  if (saved && start_round > 0) trainer.LoadState(store.PathFor(start_round, "optim.pt"));

  int rounds_this_call = 0;
  for (int round = start_round; round < config.rounds; ++round) {
    if (config.stop_after_rounds > 0 && rounds_this_call >= config.stop_after_rounds) break;
    Stopwatch round_watch;
    const double p = config.teacher_prob_start * std::pow(config.teacher_prob_decay, round);
    CandidateAgentModels m;
    m.encoders = encoders;
    m.policy =
        round == 0 && p >= 1.0 ? nullptr : std::shared_ptr<const CandidatePolicyModel>(model);
    CandidateRolloutConfig rc;
    rc.teacher_prob = m.policy ? p : 1.0;
    rc.seed = DeriveSeed(config.seed, 100 + static_cast<uint64_t>(round));
    rc.threads = config.threads;
    rc.progress = config.progress;
    rc.waypoints = config.waypoints;
    rc.grid_memory = config.model.architecture == "gridmm";
    const auto eps = RoundEpisodes(train, config.episodes_per_round,
                                   DeriveSeed(config.seed, 200 + static_cast<uint64_t>(round)));
    SetTorchThreads(1);
    RolloutStats rs;
    std::vector<CandidateEpisodeSample> fresh =
        CollectCandidateEpisodes(eps, scenes_dir, m, agent, sim, rc, &rs);
    SaveCandidateEpisodes(BufferPath(dir, round), fresh);
    for (CandidateEpisodeSample& e : fresh) buffer.push_back(std::move(e));

    SetTorchThreads(config.torch_threads > 0 ? config.torch_threads : config.threads);
    nlohmann::json epochs = nlohmann::json::array();
    for (int e = 0; e < config.epochs_per_round; ++e) {
      const uint64_t seed = DeriveSeed(config.seed, 1000 + 100 * static_cast<uint64_t>(round) + e);
      const CandidatePolicyEpochStats es = trainer.TrainEpoch(buffer, seed, config.progress);
      epochs.push_back({{"loss", es.loss}, {"accuracy", es.accuracy}, {"steps", es.steps}});
    }
    nlohmann::json entry = {{"round", round + 1},
                            {"teacher_prob", rc.teacher_prob},
                            {"rollout_episodes", rs.episodes},
                            {"rollout_steps", rs.samples},
                            {"rollout_success", rs.success_rate},
                            {"rollout_teacher_steps", rs.teacher_steps},
                            {"rollout_seconds", rs.seconds},
                            {"buffer_episodes", buffer.size()},
                            {"epochs", epochs}};
    const std::string step_model = store.PathFor(round + 1, "model.ckpt");
    model->Save(step_model, {{"round", round + 1}, {"train", config.ToJson()}});
    trainer.SaveState(store.PathFor(round + 1, "optim.pt"));
    WriteFileAtomic(result.last_path, ReadFileBytes(step_model));
    if (validate) {
      SetTorchThreads(1);
      CandidateAgentModels vm;
      vm.encoders = encoders;
      vm.policy = model;
      entry["val"] = validate(vm);
    }
    const auto score = validate ? Score(entry["val"]) : std::make_pair(1.0 * round, 0.0);
    if (score > best) {
      best = score;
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
    if (config.progress) {
      std::fprintf(stderr, "%s round %s\n", config.model.architecture.c_str(),
                   entry.dump().c_str());
    }
    WriteJsonFile(dir + "/train_log.json", log);
    store.Commit(round + 1,
                 {{"log", log}, {"best_success", best.first}, {"best_spl", best.second}});
    ++rounds_this_call;
  }
  SetTorchThreads(config.threads);
  result.log = log;
  result.seconds = watch.Seconds();
  return result;
}

}  // namespace safevln
