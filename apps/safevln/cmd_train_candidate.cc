// `safevln train cwp` / `train gridmm`: imitation learning of the CWP-style recurrent policy or
// the GridMM-style grid-memory policy on the view encoders of an existing agent model
// (models/agent by default), validation SR/SPL on a validation split (default val_seen, so that
// val_unseen stays untouched by checkpoint selection), export to models/<agent>/ with a
// manifest.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "command_registry.h"
#include "flag_checks.h"
#include "run_manifest.h"
#include "safevln/agent/candidate_training.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/progress.h"
#include "safevln/data/benchmark.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/metrics.h"
#include "safevln/nn/kernel_dispatch.h"
#include "safevln/nn/waypoint_model.h"
#include "train_inputs.h"

namespace safevln::cli {
namespace {

struct TrainCwpArgs {
  explicit TrainCwpArgs(const std::string& name) : agent(name) {
    train.out_dir = "out/train/" + name;
    train.model.architecture = name;
  }
  std::string agent;  // cwp | gridmm
  std::string data_dir = "data/benchmark";
  std::string encoders;  // default: DefaultAgentModelDir()
  std::string export_dir;
  CandidateTrainConfig train;
  std::string train_splits = "train";
  std::string val_split = "val_seen";
  std::string waypoints = "learned";
  std::string waypoint_model;
  int val_episodes = 90;
  int max_train_episodes = 0;
  bool no_progress = false;
};

std::string EncoderDir(const TrainCwpArgs& a) {
  return a.encoders.empty() ? DefaultAgentModelDir() : a.encoders;
}

CandidateValidator MakeValidator(const TrainCwpArgs& a, const CandidateAgentConfig& agent,
                                 const HeatmapPredictorFactory& waypoints) {
  const std::string file = BenchmarkSplitFile(a.data_dir, a.val_split, ".json.gz");
  auto eps = std::make_shared<EpisodeFile>(ReadEpisodes(file));
  const int n = a.val_episodes;
  const std::string dir = a.data_dir;
  const int threads = a.train.threads;
  return [eps, n, dir, threads, agent, waypoints](const CandidateAgentModels& m) {
    RunConfig rc;
    rc.num_threads = threads;
    rc.max_episodes = n;
    rc.progress = false;
    ConfigureSimForLearnedAgent(m.encoders, &rc.sim);
    const RunResult run = RunEpisodes(
        *eps, nullptr, SceneResolver{dir},
        [agent, m, waypoints] {
          return MakeCandidateAgent(
              agent, m.encoders, std::make_unique<LearnedCandidatePolicy>(m.policy, m.encoders.rgb),
              waypoints);
        },
        rc);
    return ValidationMetrics(run);
  };
}

void Export(const TrainCwpArgs& a, const CandidateTrainResult& r, const std::string& command,
            double seconds, const nlohmann::json& kernels) {
  const std::string d = a.export_dir;
  const std::string enc = EncoderDir(a);
  MakeDirs(d);
  WriteFileAtomic(d + "/" + kCandidatePolicyFile, ReadFileBytes(r.best_path));
  WriteFileAtomic(d + "/" + kRgbEncoderFile, ReadFileBytes(enc + "/" + kRgbEncoderFile));
  WriteFileAtomic(d + "/" + kDepthEncoderFile, ReadFileBytes(enc + "/" + kDepthEncoderFile));
  WriteTrainingVocab(d, a.data_dir, a.train_splits);
  nlohmann::json best_val;
  for (const auto& e : r.log) {
    if (e.value("best", false)) best_val = e.value("val", nlohmann::json());
  }
  const nlohmann::json data = TrainingDataRecord(a.data_dir, a.train_splits, a.val_split);
  nlohmann::json start_models = {{"rgb_encoder", FileRecord(enc + "/" + kRgbEncoderFile)},
                                 {"depth_encoder", FileRecord(enc + "/" + kDepthEncoderFile)}};
  if (a.waypoints == "learned") {
    start_models["waypoint_model"] =
        FileRecord(a.waypoint_model.empty() ? DefaultWaypointModelPath() : a.waypoint_model);
  }
  WriteJsonFile(d + "/manifest.json",
                {{"command", command},
                 {"agent", a.agent},
                 {"data_sha256", data["data_sha256"]},
                 {"start_models_sha256", start_models},
                 {"kernel_dispatch", kernels},
                 {"seed", a.train.seed},
                 {"data", data["data"]},
                 {"git_commit", GitCommit()},
                 {"train", a.train.ToJson()},
                 {"validation",
                  {{"split", a.val_split}, {"episodes", a.val_episodes}, {"metrics", best_val}}},
                 {"train_splits", a.train_splits},
                 {"waypoints", a.waypoints},
                 {"train_seconds", seconds},
                 {"peak_memory_mib", PeakMemoryMiB()},
                 {"log", r.log}});
  std::printf("exported %s/{%s,%s,%s,%s,manifest.json}\n", d.c_str(), kCandidatePolicyFile,
              kRgbEncoderFile, kDepthEncoderFile, kVocabFile);
}

// Every flag, input and output checked before any rollout.
void CheckTrainCwpArgs(const TrainCwpArgs& a) {
  if (a.val_episodes < 0) ThrowInput("", "--val-episodes", "must be >= 0 (0 = none)");
  if (a.max_train_episodes < 0) ThrowInput("", "--max-train-episodes", "must be >= 0 (0 = all)");
  if (a.train.stop_after_rounds < 0) ThrowInput("", "--stop-after-rounds", "must be >= 0");
  CandidateTrainConfig t = a.train;  // vocab and feature size come from the files later
  t.model.vocab_size = std::max(t.model.vocab_size, 2);
  const std::map<std::string, std::string> flags = {
      {"train.rounds", "--rounds"},
      {"train.epochs_per_round", "--epochs-per-round"},
      {"train.episodes_per_round", "--episodes-per-round"},
      {"train.teacher_prob", "--teacher-prob"},
      {"train.teacher_decay", "--teacher-decay"},
      {"train.threads", "--threads"},
      {"train.torch_threads", "--torch-threads"},
      {"train.out_dir", "--out"},
      {"cwp.batch_episodes", "--batch-episodes"},
      {"cwp.lr", "--lr"},
      {"cwp.num_heads", "--d-model"},
      {"cwp.text_layers", "--text-layers"},
      {"cwp.cross_layers", "--cross-layers"},
      {"cwp.feature_dropout", "--feature-dropout"}};
  ValidateAsFlags([&] { t.Validate(); }, flags);
  CheckTrainingSplits(a.data_dir, a.train_splits, a.val_episodes > 0 ? a.val_split : "");
  for (const char* f : {kRgbEncoderFile, kDepthEncoderFile}) {
    const std::string path = EncoderDir(a) + "/" + f;
    if (!FileExists(path)) ThrowInput(path, "--encoders", "not found (an agent model directory)");
  }
  if (a.waypoints != "learned" && a.waypoints != "geometric") {
    ThrowInput("", "--waypoints",
               "unknown value '" + a.waypoints + "' (expected learned or geometric)");
  }
  if (a.waypoints == "learned") {
    const std::string wp = a.waypoint_model.empty() ? DefaultWaypointModelPath() : a.waypoint_model;
    if (!FileExists(wp)) ThrowInput(wp, "--waypoint-model", "not found");
  }
  CheckOutputWritable(a.train.out_dir, OutputKind::kDirectory, "--out");
  if (!a.export_dir.empty()) CheckOutputWritable(a.export_dir, OutputKind::kDirectory, "--export");
}

void AddTrainCandidate(CLI::App& app, const std::string& name, const std::string& what) {
  auto a = std::make_shared<TrainCwpArgs>(name);
  CLI::App* train = GetOrAddSubcommand(app, "train", "Train learned components");
  CLI::App* c = train->add_subcommand(
      name, "Train the " + what +
                " by imitation (DAgger rounds of scheduled sampling) on an agent model's view "
                "encoders");
  c->add_option("--data-dir", a->data_dir, "Benchmark root")->capture_default_str();
  c->add_option("--out", a->train.out_dir, "Output directory")->capture_default_str();
  c->add_option("--export", a->export_dir,
                "Copy the best policy and the encoders to DIR with a manifest.json (e.g. models/" +
                    name + ")");
  c->add_option("--encoders", a->encoders,
                "Agent model directory whose rgb_encoder.ckpt and depth_encoder.ckpt give the "
                "view features (default models/agent)");
  c->add_option("--rounds", a->train.rounds, "DAgger rounds")->capture_default_str();
  c->add_option("--epochs-per-round", a->train.epochs_per_round, "Epochs on the buffer per round")
      ->capture_default_str();
  c->add_option("--episodes-per-round", a->train.episodes_per_round,
                "Rollout episodes per round (0 = all)")
      ->capture_default_str();
  c->add_option("--teacher-prob", a->train.teacher_prob_start, "Teacher probability of round 1")
      ->capture_default_str();
  c->add_option("--teacher-decay", a->train.teacher_prob_decay, "Per-round factor on it")
      ->capture_default_str();
  c->add_option("--batch-episodes", a->train.optim.batch_episodes, "Episodes per optimiser step")
      ->capture_default_str();
  c->add_option("--lr", a->train.optim.lr, "Learning rate")->capture_default_str();
  c->add_option("--d-model", a->train.model.d_model, "Transformer width")->capture_default_str();
  c->add_option("--text-layers", a->train.model.text_layers, "Text transformer layers")
      ->capture_default_str();
  c->add_option("--cross-layers", a->train.model.cross_layers, "Cross-modal layers")
      ->capture_default_str();
  c->add_option("--feature-dropout", a->train.model.feature_dropout,
                "Dropout on the candidate view features")
      ->capture_default_str();
  c->add_option("--val-episodes", a->val_episodes,
                "Validation episodes per round (0 = none); they select best.ckpt")
      ->capture_default_str();
  c->add_option("--val-split", a->val_split, "Validation split")->capture_default_str();
  c->add_option("--train-splits", a->train_splits,
                "Comma-separated training splits, e.g. train,train_aug")
      ->capture_default_str();
  c->add_option("--waypoints", a->waypoints,
                "Waypoint source of rollouts and validation: learned | geometric")
      ->capture_default_str();
  c->add_option("--waypoint-model", a->waypoint_model,
                "Waypoint predictor checkpoint (default: models/waypoint/waypoint.ckpt)");
  c->add_option("--max-train-episodes", a->max_train_episodes,
                "Only the first N train episodes by id (0 = all)")
      ->capture_default_str();
  c->add_option("--seed", a->train.seed, "Seed (weights, rollouts, data order)")
      ->capture_default_str()
      ->check(IntRange(0));
  c->add_option("--threads", a->train.threads, "Rollout and validation workers")
      ->capture_default_str();
  c->add_option("--torch-threads", a->train.torch_threads, "Training threads (0 = --threads)")
      ->capture_default_str();
  c->add_flag("--resume", a->train.resume, "Continue from <out>/state.json");
  c->add_option("--stop-after-rounds", a->train.stop_after_rounds,
                "Stop after N rounds in this call");
  c->add_flag("--no-progress", a->no_progress, "No progress bar");
  c->callback([a, c] {
    const nlohmann::json kernels = PinTrainingKernels();  // before any tensor operation
    Stopwatch watch;
    CheckTrainCwpArgs(*a);
    a->train.progress = !a->no_progress;
    EpisodeFile train_eps = ReadTrainSplits(a->data_dir, a->train_splits);
    if (a->max_train_episodes > 0 &&
        a->max_train_episodes < static_cast<int>(train_eps.episodes.size())) {
      std::sort(train_eps.episodes.begin(), train_eps.episodes.end(),
                [](const Episode& x, const Episode& y) { return x.episode_id < y.episode_id; });
      train_eps.episodes.resize(static_cast<size_t>(a->max_train_episodes));
    }
    a->train.model.vocab_size = std::max(2, train_eps.vocab.num_vocab);
    const LearnedAgentModels enc =
        LoadViewEncoders(EncoderDir(*a), "name an agent model directory");
    CandidateAgentConfig agent;
    agent.track_occupancy = false;
    a->train.waypoints = RolloutWaypoints(a->waypoints, a->waypoint_model);
    a->train.waypoint_source = a->waypoints;
    const CandidateValidator validate =
        a->val_episodes > 0 ? MakeValidator(*a, agent, a->train.waypoints) : nullptr;
    const CandidateTrainResult r =
        TrainCandidatePolicy(train_eps, a->data_dir, enc, agent, SimConfig(), a->train, validate);
    std::printf("%s training: %zu rounds logged, %.0f s, peak memory %.0f MiB; best %s\n",
                a->agent.c_str(), r.log.size(), r.seconds, PeakMemoryMiB(), r.best_path.c_str());
    if (!a->export_dir.empty() && FileExists(r.best_path)) {
      Export(*a, r, CommandLine(c, "safevln train " + a->agent), watch.Seconds(), kernels);
    }
  });
}

const CommandRegistrar kTrainCwp(62, [](CLI::App& app) {
  AddTrainCandidate(app, "cwp", "CWP-style recurrent policy");
});
const CommandRegistrar kTrainGridmm(62, [](CLI::App& app) {
  AddTrainCandidate(app, "gridmm", "GridMM-style grid-memory policy");
});

}  // namespace
}  // namespace safevln::cli
