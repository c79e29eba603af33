// `safevln train agent`: RGB encoder pretraining + imitation learning of the learned planner,
// validation SR/SPL on a validation split (default val_seen, so that val_unseen stays untouched
// by checkpoint selection), export to models/agent/ with a manifest.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <set>

#include "command_registry.h"
#include "flag_checks.h"
#include "run_manifest.h"
#include "safevln/agent/planner_training.h"
#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/output_path.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/progress.h"
#include "safevln/data/benchmark.h"
#include "safevln/data/episode.h"
#include "safevln/eval/episode_runner.h"
#include "safevln/eval/metrics.h"
#include "safevln/eval/waypoint_eval.h"
#include "safevln/nn/kernel_dispatch.h"
#include "safevln/nn/rgb_data.h"
#include "safevln/nn/waypoint_model.h"
#include "train_inputs.h"

namespace safevln::cli {
namespace {

struct TrainAgentArgs {
  std::string data_dir = "data/benchmark";
  std::string depth_encoder;  // default: DefaultWaypointModelPath()
  std::string rgb_encoder;    // default: pretrain into <out>/rgb_encoder.ckpt
  std::string export_dir;
  RgbDataConfig rgb_data;
  RgbTrainConfig rgb_train;
  PlannerTrainConfig train;
  std::string train_splits = "train";  // comma-separated, e.g. train,train_aug
  std::string val_split = "val_seen";
  std::string waypoints = "learned";  // rollout and validation waypoint source
  std::string waypoint_model;         // default: DefaultWaypointModelPath()
  int val_episodes = 60;
  int max_train_episodes = 0;  // 0 = all (smaller for smoke runs)
  int rgb_max_houses = 0;
  bool no_reselect_loss = false;
  bool no_progress = false;
};

// The RGB pretraining houses: every house of the training splits, at most `max_houses` (0 =
// all) in split order.
std::vector<RgbHouse> LoadRgbTrainHouses(const TrainAgentArgs& a) {
  std::vector<RgbHouse> houses;
  for (const std::string& split : SplitList(a.train_splits)) {
    const int left = a.rgb_max_houses > 0 ? a.rgb_max_houses - static_cast<int>(houses.size()) : 0;
    if (a.rgb_max_houses > 0 && left <= 0) break;
    for (RgbHouse& h : LoadRgbHouses(a.data_dir, split, left)) houses.push_back(std::move(h));
  }
  return houses;
}

std::shared_ptr<const RgbEncoder> PretrainRgb(const TrainAgentArgs& a) {
  const std::string path = a.train.out_dir + "/rgb_encoder.ckpt";
  if (a.train.resume && FileExists(path)) {
    return std::make_shared<const RgbEncoder>(RgbEncoder::Load(path));
  }
  Stopwatch watch;
  const auto train_houses = LoadRgbTrainHouses(a);
  const auto val_houses = LoadRgbHouses(a.data_dir, "val_unseen", 3);
  RgbEncoderConfig cfg;
  cfg.input_resolution = a.rgb_data.resolution;
  CollectRgbLabels(train_houses, &cfg.object_classes, &cfg.room_types);
  const auto train = BuildRgbDataset(train_houses, cfg, a.rgb_data, 2, !a.no_progress);
  RgbDataConfig vc = a.rgb_data;
  vc.seed = DeriveSeed(a.rgb_data.seed, 99);
  const auto val = BuildRgbDataset(val_houses, cfg, vc, 2, !a.no_progress);
  SetTorchThreads(a.train.torch_threads > 0 ? a.train.torch_threads : a.train.threads);
  RgbEncoder enc = RgbEncoder::Create(cfg, a.rgb_train.seed);
  RgbTrainConfig tc = a.rgb_train;
  tc.progress = !a.no_progress;
  const nlohmann::json log = TrainRgbEncoder(&enc, train, val, tc);
  MakeDirs(a.train.out_dir);
  const nlohmann::json meta = {{"train_views", train.size()},
                               {"val_views", val.size()},
                               {"epochs", tc.epochs},
                               {"seed", tc.seed},
                               {"val", log.empty() ? nlohmann::json() : log.back()},
                               {"seconds", watch.Seconds()}};
  enc.Save(path, meta);
  WriteJsonFile(a.train.out_dir + "/rgb_log.json", {{"log", log}, {"meta", meta}});
  std::fprintf(stderr, "rgb encoder: %zu train views, %s\n", train.size(),
               meta["val"].dump().c_str());
  return std::make_shared<const RgbEncoder>(std::move(enc));
}

// SR/SPL (and the other metrics) of the learned agent on the first `n` validation episodes.
PlannerValidator MakeValidator(const TrainAgentArgs& a, const EtpNavConfig& agent,
                               const HeatmapPredictorFactory& waypoints) {
  const std::string file = BenchmarkSplitFile(a.data_dir, a.val_split, ".json.gz");
  if (!FileExists(file)) ThrowInput(file, "--val-split", "split not found under --data-dir");
  auto eps = std::make_shared<EpisodeFile>(ReadEpisodes(file));
  const int n = a.val_episodes;
  const std::string dir = a.data_dir;
  const int threads = a.train.threads;
  return [eps, n, dir, threads, agent, waypoints](const LearnedAgentModels& m) {
    RunConfig rc;
    rc.num_threads = threads;
    rc.max_episodes = n;
    rc.progress = false;
    ConfigureSimForLearnedAgent(m, &rc.sim);
    const RunResult run = RunEpisodes(
        *eps, nullptr, SceneResolver{dir},
        [agent, m, waypoints] { return MakeLearnedEtpNavAgent(agent, m, waypoints); }, rc);
    return ValidationMetrics(run);
  };
}

void Export(const TrainAgentArgs& a, const PlannerTrainResult& r, const std::string& rgb_path,
            const std::string& depth_path, const std::string& command, double seconds,
            const nlohmann::json& kernels) {
  const std::string d = a.export_dir;
  MakeDirs(d);
  WriteFileAtomic(d + "/" + kPlannerFile, ReadFileBytes(r.best_path));
  WriteFileAtomic(d + "/" + kRgbEncoderFile, ReadFileBytes(rgb_path));
  WriteFileAtomic(d + "/" + kDepthEncoderFile, ReadFileBytes(depth_path));
  // The words the planner's token ids stand for, so that eval can refuse episodes that
  // number them differently.
  WriteTrainingVocab(d, a.data_dir, a.train_splits);
  nlohmann::json best_val;
  for (const auto& e : r.log) {
    if (e.value("best", false)) best_val = e.value("val", nlohmann::json());
  }
  const nlohmann::json data = TrainingDataRecord(a.data_dir, a.train_splits, a.val_split);
  nlohmann::json start_models = {{"depth_encoder", FileRecord(depth_path)}};
  if (!a.rgb_encoder.empty()) start_models["rgb_encoder"] = FileRecord(a.rgb_encoder);
  if (a.waypoints == "learned") {
    start_models["waypoint_model"] =
        FileRecord(a.waypoint_model.empty() ? DefaultWaypointModelPath() : a.waypoint_model);
  }
  WriteJsonFile(d + "/manifest.json",
                {{"command", command},
                 {"data_sha256", data["data_sha256"]},
                 {"start_models_sha256", start_models},
                 {"kernel_dispatch", kernels},
                 {"seed", a.train.seed},
                 {"data", data["data"]},
                 {"git_commit", GitCommit()},
                 {"train", a.train.ToJson()},
                 {"depth_encoder_source", RecordedPath(depth_path)},
                 {"validation",
                  {{"split", a.val_split}, {"episodes", a.val_episodes}, {"metrics", best_val}}},
                 {"train_splits", a.train_splits},
                 {"waypoints", a.waypoints},
                 {"train_seconds", seconds},
                 {"ranks", Cluster::Get().size()},
                 {"peak_memory_mib", PeakMemoryMiB()},
                 {"log", r.log}});
  std::printf("exported %s/{%s,%s,%s,%s,manifest.json}\n", d.c_str(), kPlannerFile, kRgbEncoderFile,
              kDepthEncoderFile, kVocabFile);
}

void CheckInputFile(const std::string& path, const char* flag) {
  if (!path.empty() && !FileExists(path)) ThrowInput(path, flag, "not found");
}

// The whole configuration of `train agent`, checked before any encoder is trained or file
// written: every numeric flag (through the configs' Validate, reported by flag), the names, the
// input files and the output paths.
void CheckTrainAgentArgs(const TrainAgentArgs& a) {
  if (a.val_episodes < 0) ThrowInput("", "--val-episodes", "must be >= 0 (0 = none)");
  if (a.max_train_episodes < 0) ThrowInput("", "--max-train-episodes", "must be >= 0 (0 = all)");
  if (a.rgb_max_houses < 0) ThrowInput("", "--rgb-max-houses", "must be >= 0 (0 = all)");
  if (a.train.stop_after_rounds < 0) ThrowInput("", "--stop-after-rounds", "must be >= 0");
  if (a.waypoints != "learned" && a.waypoints != "geometric") {
    ThrowInput("", "--waypoints",
               "unknown value '" + a.waypoints + "' (expected learned or geometric)");
  }
  // The embedding size and vocabulary come from the encoders and the episodes later; stand-ins
  // that pass let every flag be checked now (the feature slice is checked again then).
  PlannerTrainConfig t = a.train;
  t.model.vocab_size = std::max(t.model.vocab_size, 2);
  t.model.embedding_dim =
      std::max(t.model.embedding_dim, t.model.feature_offset + std::max(1, t.model.feature_count));
  const std::map<std::string, std::string> flags = {
      {"train.rounds", "--rounds"},
      {"train.epochs_per_round", "--epochs-per-round"},
      {"train.first_round_epochs", "--first-round-epochs"},
      {"train.episodes_per_round", "--episodes-per-round"},
      {"train.teacher_prob", "--teacher-prob"},
      {"train.teacher_decay", "--teacher-decay"},
      {"train.dynamic", "--dynamic"},
      {"train.threads", "--threads"},
      {"train.torch_threads", "--torch-threads"},
      {"train.out_dir", "--out"},
      {"train.batch_size", "--batch-size"},
      {"train.lr", "--lr"},
      {"loss.lambda1", "--lambda1"},
      {"loss.lambda2", "--lambda2"},
      {"planner.feature_offset", "--feature-offset"},
      {"planner.input_dropout", "--input-dropout"},
      {"planner.num_heads", "--d-model"},
      {"planner.text_layers", "--text-layers"},
      {"planner.graph_layers", "--graph-layers"},
      {"planner.dropout", "--dropout"},
      {"rgb_data.panoramas_per_viewpoint", "--rgb-panoramas"},
      {"rgb_data.views_per_viewpoint", "--rgb-views"},
      {"rgb_train.epochs", "--rgb-epochs"}};
  ValidateAsFlags(
      [&] {
        t.Validate();
        a.rgb_data.Validate();
        if (a.rgb_encoder.empty()) a.rgb_train.Validate();
      },
      flags);
  CheckTrainingSplits(a.data_dir, a.train_splits, a.val_episodes > 0 ? a.val_split : "");
  const std::string depth = a.depth_encoder.empty() ? DefaultWaypointModelPath() : a.depth_encoder;
  if (!FileExists(depth)) {
    ThrowInput(depth, "--depth-encoder", "not found; run `safevln train waypoint` first");
  }
  CheckInputFile(a.rgb_encoder, "--rgb-encoder");
  if (a.waypoints == "learned") {
    CheckInputFile(a.waypoint_model.empty() ? DefaultWaypointModelPath() : a.waypoint_model,
                   "--waypoint-model");
  }
  if (!a.train.reuse_buffers_dir.empty() && !FileExists(a.train.reuse_buffers_dir)) {
    ThrowInput(a.train.reuse_buffers_dir, "--reuse-buffers", "directory not found");
  }
  CheckOutputWritable(a.train.out_dir, OutputKind::kDirectory, "--out");
  if (!a.export_dir.empty()) CheckOutputWritable(a.export_dir, OutputKind::kDirectory, "--export");
}

void AddTrainAgent(CLI::App& app) {
  auto a = std::make_shared<TrainAgentArgs>();
  CLI::App* train = GetOrAddSubcommand(app, "train", "Train learned components");
  CLI::App* c = train->add_subcommand(
      "agent", "Pretrain the RGB encoder and train the planner by imitation (DAgger rounds)");
  c->add_option("--data-dir", a->data_dir, "Benchmark root")->capture_default_str();
  c->add_option("--out", a->train.out_dir, "Output directory")->capture_default_str();
  c->add_option("--export", a->export_dir, "Copy the best models to DIR with a manifest.json");
  c->add_option("--depth-encoder", a->depth_encoder,
                "Waypoint predictor checkpoint whose depth CNN gives the depth features "
                "(default: models/waypoint/waypoint.ckpt)");
  c->add_option("--rgb-encoder", a->rgb_encoder,
                "RGB encoder checkpoint or TorchScript module (default: pretrain one)");
  c->add_option("--rgb-epochs", a->rgb_train.epochs, "RGB pretraining epochs")
      ->capture_default_str();
  c->add_option("--rounds", a->train.rounds, "DAgger rounds")->capture_default_str();
  c->add_option("--epochs-per-round", a->train.epochs_per_round, "Epochs on the buffer per round")
      ->capture_default_str();
  c->add_option("--episodes-per-round", a->train.episodes_per_round,
                "Rollout episodes in rounds after the first (0 = all)")
      ->capture_default_str();
  c->add_option("--teacher-prob", a->train.teacher_prob_start, "Teacher probability of round 1")
      ->capture_default_str();
  c->add_option("--teacher-decay", a->train.teacher_prob_decay, "Per-round factor on it")
      ->capture_default_str();
  c->add_option("--lambda1", a->train.optim.loss.lambda1, "Weight of log p(best)")
      ->capture_default_str();
  c->add_option("--lambda2", a->train.optim.loss.lambda2, "Weight of log p(second)")
      ->capture_default_str();
  c->add_flag("--no-reselect-loss", a->no_reselect_loss, "lambda2 = 0 (ablation)");
  c->add_flag("--mask", a->train.mask, "Roll out with the occupancy mask fused (Safe-VLN mask)");
  c->add_option("--dynamic", a->train.dynamic_probability,
                "Roll out with physical dynamic obstacles at this probability per selected "
                "waypoint (teacher labels see them; validation stays without)")
      ->capture_default_str();
  c->add_option("--batch-size", a->train.optim.batch_size, "Samples per optimiser step")
      ->capture_default_str();
  c->add_option("--lr", a->train.optim.lr, "Learning rate")->capture_default_str();
  c->add_option("--d-model", a->train.model.d_model, "Planner transformer width")
      ->capture_default_str();
  c->add_option("--graph-layers", a->train.model.graph_layers, "Graph transformer layers")
      ->capture_default_str();
  c->add_option("--text-layers", a->train.model.text_layers, "Text transformer layers")
      ->capture_default_str();
  c->add_option("--feature-offset", a->train.model.feature_offset,
                "First node feature the planner reads (view feature = [depth emb, RGB emb, "
                "object probs, room probs])")
      ->capture_default_str();
  c->add_option("--feature-count", a->train.model.feature_count, "Node features read (0 = all)")
      ->capture_default_str();
  c->add_option("--input-dropout", a->train.model.input_dropout, "Dropout on node features")
      ->capture_default_str();
  c->add_option("--dropout", a->train.model.dropout,
                "Dropout inside the text and graph transformers (costs ~30 % per step)")
      ->capture_default_str();
  c->add_option("--reuse-buffers", a->train.reuse_buffers_dir,
                "Load buffer_<round>.bin from DIR instead of rolling out (same encoders)");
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
  c->add_option("--first-round-epochs", a->train.first_round_epochs,
                "Epochs of round 1 (0 = --epochs-per-round)")
      ->capture_default_str();
  c->add_option("--max-train-episodes", a->max_train_episodes,
                "Only the first N train episodes by id (0 = all)")
      ->capture_default_str();
  c->add_option("--rgb-max-houses", a->rgb_max_houses,
                "RGB pretraining houses from the training splits (0 = all)")
      ->capture_default_str();
  c->add_option("--rgb-panoramas", a->rgb_data.panoramas_per_viewpoint,
                "RGB pretraining panoramas per viewpoint (random yaws)")
      ->capture_default_str();
  c->add_option("--rgb-views", a->rgb_data.views_per_viewpoint,
                "RGB pretraining views kept per panorama")
      ->capture_default_str();
  c->add_option("--seed", a->train.seed, "Seed (weights, rollouts, data order)")
      ->capture_default_str()
      ->check(IntRange(0));
  c->add_option("--threads", a->train.threads, "Rollout and validation workers")
      ->capture_default_str();
  c->add_option("--torch-threads", a->train.torch_threads,
                "Training threads (0 = --threads; use 1 while the cores are shared)")
      ->capture_default_str();
  c->add_flag("--resume", a->train.resume, "Continue from <out>/state.json");
  c->add_option("--stop-after-rounds", a->train.stop_after_rounds,
                "Stop after N rounds in this call");
  c->add_flag("--no-progress", a->no_progress, "No progress bar");
  c->callback([a, c] {
    const nlohmann::json kernels = PinTrainingKernels();  // before any tensor operation
    Stopwatch watch;
    if (a->no_reselect_loss) a->train.optim.loss.lambda2 = 0.0f;
    CheckTrainAgentArgs(*a);
    a->train.progress = !a->no_progress;
    a->rgb_train.seed = a->train.seed;
    a->rgb_data.seed = a->train.seed;
    EpisodeFile train_eps = ReadTrainSplits(a->data_dir, a->train_splits);
    if (a->max_train_episodes > 0 &&
        a->max_train_episodes < static_cast<int>(train_eps.episodes.size())) {
      std::sort(train_eps.episodes.begin(), train_eps.episodes.end(),
                [](const Episode& x, const Episode& y) { return x.episode_id < y.episode_id; });
      train_eps.episodes.resize(static_cast<size_t>(a->max_train_episodes));
    }
    a->train.model.vocab_size = std::max(2, train_eps.vocab.num_vocab);
    const std::string depth_path =
        a->depth_encoder.empty() ? DefaultWaypointModelPath() : a->depth_encoder;
    if (!FileExists(depth_path)) {
      ThrowInput(depth_path, "--depth-encoder", "not found; run `safevln train waypoint` first");
    }
    LearnedAgentModels enc;
    enc.depth = std::make_shared<const WaypointPredictor>(WaypointPredictor::Load(depth_path));
    std::string rgb_path = a->rgb_encoder;
    // Under mpirun the planner trains data-parallel (rollouts by scene, batches split); rank 0
    // pretrains the RGB encoder alone (the others wait, then read it), validates and writes.
    const Cluster& cluster = Cluster::Get();
    a->train.ranks = &cluster;
    if (rgb_path.empty()) {
      rgb_path = a->train.out_dir + "/rgb_encoder.ckpt";
      if (cluster.is_root()) enc.rgb = PretrainRgb(*a);
      cluster.Broadcast("");  // rgb_encoder.ckpt is written from here on
      if (!cluster.is_root())
        enc.rgb = std::make_shared<const RgbEncoder>(RgbEncoder::Load(rgb_path));
    } else {
      enc.rgb = std::make_shared<const RgbEncoder>(RgbEncoder::Load(rgb_path));
    }
    EtpNavConfig agent;
    agent.track_occupancy = false;
    a->train.waypoints = RolloutWaypoints(a->waypoints, a->waypoint_model);
    a->train.waypoint_source = a->waypoints;
    const PlannerValidator validate =
        a->val_episodes > 0 ? MakeValidator(*a, agent, a->train.waypoints) : nullptr;
    const PlannerTrainResult r =
        TrainLearnedPlanner(train_eps, a->data_dir, enc, agent, SimConfig(), a->train, validate);
    if (!cluster.is_root()) return;
    std::printf("planner training: %zu rounds logged, %.0f s, peak memory %.0f MiB; best %s\n",
                r.log.size(), r.seconds, PeakMemoryMiB(), r.best_path.c_str());
    if (!a->export_dir.empty() && FileExists(r.best_path)) {
      Export(*a, r, rgb_path, depth_path, CommandLine(c, "safevln train agent"), watch.Seconds(),
             kernels);
    }
  });
}

const CommandRegistrar kTrainAgent(61, AddTrainAgent);

}  // namespace
}  // namespace safevln::cli
