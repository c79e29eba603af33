// `safevln train waypoint`, `safevln calibrate waypoint`, `safevln eval waypoint` and
// `safevln viz heatmap`: the learned waypoint predictor (training, logit-scale calibration,
// mask/delta evaluation, heatmap figures).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "command_registry.h"
#include "eval_args.h"
#include "figure_path.h"
#include "run_manifest.h"
#include "safevln/agent/occupancy_sensor.h"
#include "safevln/agent/waypoint_source.h"
#include "safevln/cluster/cluster.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/number_text.h"
#include "safevln/core/output_path.h"
#include "safevln/core/peak_memory.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "safevln/core/sha256.h"
#include "safevln/eval/waypoint_eval.h"
#include "safevln/eval/waypoint_figures.h"
#include "safevln/nn/kernel_dispatch.h"
#include "safevln/nn/waypoint_calibration.h"
#include "safevln/nn/waypoint_data.h"
#include "safevln/nn/waypoint_model.h"
#include "safevln/nn/waypoint_train.h"
#include "safevln/render/panorama.h"
#include "safevln/safety/occupancy_mask.h"

namespace safevln::cli {
namespace {

// Where houses come from: a benchmark split when it exists, else generated houses.
struct HouseArgs {
  std::string data_dir = "data/benchmark";
  bool generate = false;
  int houses_train = 12;
  int houses_val = 4;
  uint64_t house_seed = 1;
  int max_houses = 0;
};

void AddHouseFlags(CLI::App* c, HouseArgs& a) {
  c->add_option("--data-dir", a.data_dir, "Benchmark root (`safevln gen benchmark`)")
      ->capture_default_str();
  c->add_flag("--generate", a.generate,
              "Use generated houses even when the benchmark exists (automatic when it doesn't)");
  c->add_option("--houses-train", a.houses_train, "Generated train houses")->capture_default_str();
  c->add_option("--houses-val", a.houses_val, "Generated val houses")->capture_default_str();
  c->add_option("--house-seed", a.house_seed, "Seed of generated houses")->capture_default_str();
  c->add_option("--max-houses", a.max_houses, "Use only the first N houses of a split (0 = all)");
}

bool UseBenchmark(const HouseArgs& a, const std::string& split) {
  return !a.generate && FileExists(a.data_dir + "/" + split + "/" + split + ".json.gz");
}

// Train houses are generated from DeriveSeed(seed, 1), validation houses from DeriveSeed(seed, 2)
// so they never coincide.
nlohmann::json HouseSource(const HouseArgs& a, const std::string& split) {
  if (UseBenchmark(a, split)) {
    nlohmann::json j = {{"benchmark", a.data_dir}, {"split", split}, {"max_houses", a.max_houses}};
    const std::string manifest = a.data_dir + "/manifest.json";
    if (FileExists(manifest)) {
      const auto m = ReadJsonFile(manifest);
      if (m.contains("seed")) j["benchmark_seed"] = m["seed"];
      if (m.contains("config")) j["benchmark_config"] = m["config"];
    }
    return j;
  }
  const bool train = split == "train";
  return {{"generated", true},
          {"split", train ? "train" : "val"},
          {"count", train ? a.houses_train : a.houses_val},
          {"seed", DeriveSeed(a.house_seed, train ? 1 : 2)},
          {"house_config", "default"}};
}

std::vector<WaypointHouse> LoadHouses(const HouseArgs& a, const std::string& split) {
  if (UseBenchmark(a, split)) return LoadBenchmarkHouses(a.data_dir, split, a.max_houses);
  const nlohmann::json src = HouseSource(a, split);
  GeneratedHousesConfig g;
  g.count = src["count"].get<int>();
  g.seed = src["seed"].get<uint64_t>();
  std::fprintf(stderr, "no benchmark split %s in %s: generating %d houses (seed %llu)\n",
               split.c_str(), a.data_dir.c_str(), g.count, static_cast<unsigned long long>(g.seed));
  return GenerateWaypointHouses(g);
}

std::string HexHash(const std::string& s) {
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016zx", std::hash<std::string>{}(s));
  return buf;
}

// The rendered samples of a split, from `cache_dir` when built before with the same houses and
// data config.
nlohmann::json SampleSource(const HouseArgs& houses, const std::string& split,
                            const WaypointSampleConfig& dc) {
  return {{"houses", HouseSource(houses, split)}, {"data", dc.ToJson()}};
}

std::string SampleCachePath(const HouseArgs& houses, const std::string& cache_dir,
                            const std::string& split, const WaypointSampleConfig& dc) {
  return cache_dir + "/" + split + "_" + HexHash(SampleSource(houses, split, dc).dump()) + ".bin";
}

WaypointDataset SampleCache(const HouseArgs& houses, const std::string& cache_dir,
                            const std::string& split, const WaypointSampleConfig& dc,
                            bool progress) {
  MakeDirs(cache_dir);
  return LoadOrBuildWaypointCache(
      SampleCachePath(houses, cache_dir, split, dc), [&] { return LoadHouses(houses, split); }, dc,
      SampleSource(houses, split, dc), 2, progress);
}

// sha256 of what a split's samples come from (the benchmark's manifest and episode file, when
// the benchmark is used) and of the rendered samples themselves (the cache file): equal hashes
// on two machines mean the same training data.
nlohmann::json SplitHashes(const HouseArgs& houses, const std::string& cache_dir,
                           const std::string& split, const WaypointSampleConfig& dc) {
  nlohmann::json j = {{"samples_cache", FileRecord(SampleCachePath(houses, cache_dir, split, dc))}};
  if (UseBenchmark(houses, split)) {
    j["episodes"] = FileRecord(houses.data_dir + "/" + split + "/" + split + ".json.gz");
    const std::string manifest = houses.data_dir + "/manifest.json";
    if (FileExists(manifest)) j["benchmark_manifest"] = FileRecord(manifest);
  }
  return j;
}

struct TrainArgs {
  HouseArgs houses;
  WaypointTrainConfig train;
  WaypointSampleConfig data;
  std::string cache_dir = "out/cache/waypoint";
  std::string loss = "mse";
  std::string export_dir;
};

void CheckHouseArgs(const HouseArgs& h) {
  if (h.houses_train < 1) ThrowInput("", "--houses-train", "must be >= 1");
  if (h.houses_val < 1) ThrowInput("", "--houses-val", "must be >= 1");
  if (h.max_houses < 0) ThrowInput("", "--max-houses", "must be >= 0 (0 = all)");
}

// The whole configuration of `train waypoint`, checked before anything is rendered or written:
// every numeric flag, the loss name and the output paths. Returns the training config.
WaypointTrainConfig CheckTrainWaypointArgs(const TrainArgs& a) {
  WaypointTrainConfig cfg = a.train;
  if (a.loss == "ce") {
    cfg.loss = WaypointLoss::kSoftCrossEntropy;
  } else if (a.loss == "ce-softmax") {
    cfg.loss = WaypointLoss::kSoftmaxCrossEntropy;
  } else if (a.loss != "mse") {
    ThrowInput("", "--loss", "expected mse, ce or ce-softmax");
  }
  cfg.model.input_resolution = a.data.resolution;
  // best.ckpt is chosen among predictor epochs: without one there is nothing to select.
  if (cfg.epochs < 1) ThrowInput("", "--epochs", "must be >= 1");
  CheckHouseArgs(a.houses);
  const std::map<std::string, std::string> flags = {
      {"model.input_resolution", "--resolution"},
      {"model.encoder_channels", "--encoder-channels"},
      {"model.embedding_dim", "--embedding"},
      {"model.num_heads", "--heads"},
      {"model.num_layers", "--layers"},
      {"model.ff_dim", "--ff"},
      {"model.dropout", "--dropout"},
      {"train.epochs", "--pretrain-epochs"},
      {"train.batch_size", "--batch"},
      {"train.lr", "--lr"},
      {"train.beyond_weight", "--beyond-weight"},
      {"train.beyond_floor", "--beyond-floor"},
      {"train.weight_decay", "--weight-decay"},
      {"train.threads", "--threads"},
      {"train.out_dir", "--out"},
      {"data.resolution", "--resolution"},
      {"data.yaws_per_viewpoint", "--yaws"},
      {"data.jitter_m", "--jitter"}};
  ValidateAsFlags(
      [&] {
        a.data.Validate();
        cfg.Validate();
      },
      flags);
  CheckOutputWritable(cfg.out_dir, OutputKind::kDirectory, "--out");
  if (cfg.resume) WaypointTrainState(cfg).Load();  // a differing recorded run is refused now
  CheckOutputWritable(a.cache_dir, OutputKind::kDirectory, "--cache-dir");
  if (!a.export_dir.empty()) CheckOutputWritable(a.export_dir, OutputKind::kDirectory, "--export");
  return cfg;
}

void AddTrainWaypoint(CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* train = GetOrAddSubcommand(app, "train", "Train learned components");
  CLI::App* c = train->add_subcommand(
      "waypoint", "Train the CWP/ETPNav waypoint predictor on the train houses' nav-graphs");
  AddHouseFlags(c, a->houses);
  WaypointTrainConfig& t = a->train;
  c->add_option("--out", t.out_dir, "Output directory")->capture_default_str();
  c->add_option("--cache-dir", a->cache_dir, "Where sample caches are kept")->capture_default_str();
  c->add_option("--epochs", t.epochs, "Predictor epochs")->capture_default_str();
  c->add_option("--pretrain-epochs", t.pretrain_epochs, "Depth-encoder pretraining epochs")
      ->capture_default_str();
  c->add_option("--batch", t.batch_size, "Panoramas per batch")->capture_default_str();
  c->add_option("--lr", t.lr, "AdamW learning rate (cosine decay)")->capture_default_str();
  c->add_option("--seed", t.seed, "Seed (weights, data order)")->capture_default_str();
  c->add_option("--threads", t.threads, "Torch threads")->capture_default_str();
  c->add_option("--resolution", a->data.resolution, "Depth view resolution")->capture_default_str();
  c->add_option("--yaws", a->data.yaws_per_viewpoint, "Rendered yaws per viewpoint")
      ->capture_default_str();
  c->add_option("--jitter", a->data.jitter_m, "Viewpoint jitter (m) of extra yaws")
      ->capture_default_str();
  c->add_option("--d-model", t.model.d_model, "Transformer width")->capture_default_str();
  c->add_option("--layers", t.model.num_layers, "Transformer layers")->capture_default_str();
  c->add_option("--heads", t.model.num_heads, "Attention heads")->capture_default_str();
  c->add_option("--ff", t.model.ff_dim, "Feed-forward width")->capture_default_str();
  c->add_option("--encoder-channels", t.model.encoder_channels, "Stride-2 conv widths")
      ->capture_default_str();
  c->add_option("--weight-decay", t.weight_decay, "AdamW weight decay")->capture_default_str();
  c->add_option("--dropout", t.model.dropout, "Transformer dropout")->capture_default_str();
  c->add_option("--embedding", t.model.embedding_dim, "Depth embedding size")
      ->capture_default_str();
  c->add_flag("--freeze-encoder", t.freeze_encoder, "Freeze the pretrained depth encoder");
  c->add_flag(
      "--no-rotate", [a](int64_t) { a->train.rotate_augment = false; },
      "No yaw augmentation by whole views");
  c->add_option("--loss", a->loss,
                "mse (reference) | ce (cross-entropy, targets normalised) | ce-softmax "
                "(cross-entropy against softmax(targets))")
      ->capture_default_str();
  c->add_option("--beyond-weight", t.beyond_weight,
                "Weight of a hinge that pushes the probability of cells beyond the free range "
                "below --beyond-floor (0 = off)")
      ->capture_default_str();
  c->add_option("--beyond-floor", t.beyond_floor, "Probability the hinge pushes below")
      ->capture_default_str();
  c->add_flag("--resume", t.resume, "Continue from <out>/state.json");
  c->add_option("--stop-after-epochs", t.stop_after_epochs,
                "Stop after N epochs in this call (0 = run to the end; continue with --resume)")
      ->capture_default_str()
      ->check(IntRange(0));
  c->add_flag(
      "--no-progress", [a](int64_t) { a->train.progress = false; }, "No progress bar");
  c->add_option("--export", a->export_dir,
                "Copy best.ckpt to DIR/waypoint.ckpt and write DIR/manifest.json");
  c->callback([a, c] {
    const nlohmann::json kernels = PinTrainingKernels();  // before any tensor operation
    WaypointTrainConfig cfg = CheckTrainWaypointArgs(*a);
    // Under mpirun the ranks train data-parallel; rank 0 renders the sample caches (the
    // others wait, then read them), validates and writes.
    const Cluster& cluster = Cluster::Get();
    cfg.ranks = &cluster;
    auto cache = [&](const std::string& split, const WaypointSampleConfig& dc) {
      if (cluster.is_root()) SampleCache(a->houses, a->cache_dir, split, dc, cfg.progress);
      cluster.Broadcast("");  // the cache file exists from here on
      return SampleCache(a->houses, a->cache_dir, split, dc, cfg.progress && cluster.is_root());
    };
    const WaypointDataset train_data = cache("train", a->data);
    WaypointSampleConfig vc = a->data;
    vc.yaws_per_viewpoint = 1;
    vc.jitter_m = 0;
    const std::string val_split = "val_unseen";
    const WaypointDataset val_data = cache(val_split, vc);
    const auto val_houses = LoadHouses(a->houses, val_split);
    if (cluster.is_root()) {
      std::fprintf(stderr, "train samples %zu (%zu houses), val samples %zu (%zu houses)%s\n",
                   train_data.samples.size(), train_data.house_names.size(),
                   val_data.samples.size(), val_data.house_names.size(),
                   cluster.distributed()
                       ? (", " + std::to_string(cluster.size()) + " data-parallel ranks").c_str()
                       : "");
    }
    const WaypointValidator validate = [&](const WaypointPredictor& m) {
      return ValidateOnDataset(m, val_data, val_houses).ToJson();
    };
    const WaypointTrainResult r = TrainWaypointPredictor(train_data, val_data, cfg, validate);
    if (!cluster.is_root()) return;
    std::printf(
        "trained in %.0f s, peak memory %.0f MiB; best %s, last %s, log %s/train_log.json\n",
        r.seconds, PeakMemoryMiB(), r.best_path.c_str(), r.last_path.c_str(), cfg.out_dir.c_str());
    if (!a->export_dir.empty()) {
      MakeDirs(a->export_dir);
      const WaypointPredictor best = WaypointPredictor::Load(r.best_path);
      WriteFileAtomic(a->export_dir + "/waypoint.ckpt", ReadFileBytes(r.best_path));
      const nlohmann::json manifest = {
          {"model", "waypoint.ckpt"},
          {"command", CommandLine(c, "safevln train waypoint")},
          {"seed", cfg.seed},
          {"train_config", cfg.ToJson()},
          {"data", {{"train", train_data.source}, {"val", val_data.source}}},
          {"data_sha256",
           {{"train", SplitHashes(a->houses, a->cache_dir, "train", a->data)},
            {"val", SplitHashes(a->houses, a->cache_dir, val_split, vc)}}},
          {"kernel_dispatch", kernels},
          {"train_samples", train_data.samples.size()},
          {"val_samples", val_data.samples.size()},
          {"git_commit", GitCommit()},
          {"best", best.meta()},
          {"train_seconds", r.seconds},
          {"ranks", cluster.size()},
          {"epoch_seconds_total", r.epoch_seconds},
          {"peak_memory_mib", PeakMemoryMiB()},
          {"flags", FlagValues(c)}};
      WriteJsonFile(a->export_dir + "/manifest.json", manifest);
      std::printf("exported %s/waypoint.ckpt and manifest.json\n", a->export_dir.c_str());
    }
  });
}

struct CalibrateArgs {
  HouseArgs houses;
  std::string model;
  std::string out;  // directory: <out>/waypoint.ckpt
  std::string method;
  std::string entropy_reference = "targets";
  std::string split = "train";
  std::string cache_dir = "out/cache/waypoint";
  WaypointSampleConfig data;
  bool progress = true;
};

// The calibrated checkpoint's name inside --out (the shipped model's name, so that --out
// models/waypoint replaces it together with its manifest).
constexpr const char* kCalibratedFile = "waypoint.ckpt";

std::string CalibratedPath(const CalibrateArgs& a) { return a.out + "/" + kCalibratedFile; }

// Checks the flags before anything is rendered or written.
void ValidateCalibrateArgs(const CalibrateArgs& a, bool torchscript) {
  if (a.method != "lsq" && a.method != "entropy") {
    ThrowInput("", "--method", "expected lsq or entropy");
  }
  if (torchscript && !a.out.empty()) {
    ThrowInput(a.out, "--out",
               "a TorchScript module is not rewritten; omit --out and pass the printed scale "
               "as --waypoint-logit-scale (eval, eval waypoint)");
  }
  if (!torchscript && a.out.empty()) {
    ThrowInput("", "--out", "expected the output directory (for waypoint.ckpt)");
  }
  if (!a.out.empty()) CheckOutputWritable(a.out, OutputKind::kDirectory, "--out");
}

// The mean heatmap entropy the entropy method matches: of softmax(targets) (`targets`, the
// samples' CWP targets), or of a reference model's heatmaps (at its own logit scale).
double ReferenceEntropy(const CalibrateArgs& a, const WaypointDataset& data,
                        const std::vector<PolarGrid>& targets) {
  if (a.entropy_reference == "targets") return MeanSoftmaxEntropy(targets);
  const WaypointPredictor ref = WaypointPredictor::Load(a.entropy_reference);
  return MeanSoftmaxEntropy(RawDatasetLogits(ref, data), ref.config().logit_scale);
}

// <out>/manifest.json when it describes <out>/waypoint.ckpt (its "model" is that file name).
std::string ManifestFor(const std::string& out_dir) {
  const std::string path = out_dir + "/manifest.json";
  if (!FileExists(path)) return "";
  const nlohmann::json m = ReadJsonFile(path);
  return m.value("model", std::string()) == kCalibratedFile ? path : "";
}

// Fits the logit scale on rendered samples and writes the model with it (and the fit into the
// checkpoint's metadata and its manifest). A TorchScript module is not rewritten: its scale is
// printed for --waypoint-logit-scale instead.
void RunCalibrateWaypoint(const CalibrateArgs& a, const CLI::App* c) {
  const std::string in = a.model.empty() ? DefaultWaypointModelPath() : a.model;
  WaypointPredictor model = WaypointPredictor::Load(in);
  ValidateCalibrateArgs(a, model.is_torchscript());
  if (!a.out.empty()) MakeDirs(a.out);
  const std::string manifest = a.out.empty() ? "" : ManifestFor(a.out);
  WaypointSampleConfig dc = a.data;
  dc.resolution = model.input_resolution();
  const WaypointDataset data = SampleCache(a.houses, a.cache_dir, a.split, dc, a.progress);
  const std::vector<PolarGrid> raw = RawDatasetLogits(model, data);
  const std::vector<PolarGrid> targets = DatasetTargets(data);
  LogitCalibration fit;
  double entropy_scale = 0, entropy_nats = 0;
  try {
    fit = FitLogitScale(raw, targets);
    entropy_nats = ReferenceEntropy(a, data, targets);
    entropy_scale = EntropyMatchedScale(raw, entropy_nats);
  } catch (const ConfigError& e) {
    ThrowInput(in, "logits", e.what());
  }
  const double scale = a.method == "lsq" ? fit.scale : entropy_scale;
  std::printf(
      "%s on %lld %s panoramas: least-squares scale %.6g (bias %.4g, R^2 %.3f, "
      "reference MSE %.4f raw, %.4f best affine fit); entropy-matched scale %.6g "
      "(mean entropy %.4f nats of %s)\n",
      in.c_str(), static_cast<long long>(fit.samples), a.split.c_str(), fit.scale, fit.bias, fit.r2,
      fit.mse_raw, fit.mse_fit, entropy_scale, entropy_nats, a.entropy_reference.c_str());
  if (model.is_torchscript()) {
    std::printf("%s scale %.6g: pass --waypoint-logit-scale %.6g to eval or eval waypoint\n",
                a.method.c_str(), scale, scale);
    return;
  }
  model.set_logit_scale(static_cast<float>(scale));
  const nlohmann::json calibration = {
      {"method", a.method},
      {"scale", scale},
      {"least_squares", fit.ToJson()},
      {"entropy",
       {{"scale", entropy_scale},
        {"reference", a.entropy_reference},
        {"mean_entropy_nats", entropy_nats}}},
      {"data", data.source},
      {"command", CommandLine(c, "safevln calibrate waypoint")},
      {"input_model", a.model.empty() ? "(default) " + RecordedPath(in) : RecordedPath(a.model)},
      {"input_model_sha256", FileSha256(in)},
      {"git_commit", GitCommit()}};
  nlohmann::json meta = model.meta().is_object() ? model.meta() : nlohmann::json::object();
  meta["calibration"] = calibration;
  nlohmann::json m = manifest.empty() ? nlohmann::json() : ReadJsonFile(manifest);
  model.Save(CalibratedPath(a), meta);
  if (!manifest.empty()) {
    m["calibration"] = calibration;
    WriteJsonFile(manifest, m);
  }
  std::printf("%s scale %.6g; wrote %s%s\n", a.method.c_str(), scale, CalibratedPath(a).c_str(),
              manifest.empty() ? "" : " and its manifest.json");
}

void AddCalibrateWaypoint(CLI::App& app) {
  auto a = std::make_shared<CalibrateArgs>();
  a->data.yaws_per_viewpoint = 1;
  a->data.jitter_m = 0;
  CLI::App* cal = GetOrAddSubcommand(app, "calibrate", "Calibrate learned components");
  CLI::App* c = cal->add_subcommand(
      "waypoint",
      "Fit the predictor's logit scale to the reference heatmap scale (what delta refers to)");
  AddHouseFlags(c, a->houses);
  c->add_option("--waypoint-model", a->model, "Checkpoint to calibrate (default: the shipped one)");
  c->add_option("--out", a->out,
                "Output directory: writes <out>/waypoint.ckpt and updates <out>/manifest.json "
                "when it describes that file (may be the input's directory, e.g. "
                "models/waypoint; not for TorchScript)");
  c->add_option("--method", a->method,
                "lsq: least-squares fit to the CWP targets (the reference's MSE loss); "
                "entropy: match the mean heatmap entropy of --entropy-reference (the two can "
                "disagree: docs/waypoint.md)")
      ->required();
  c->add_option("--entropy-reference", a->entropy_reference,
                "targets (softmax of the CWP targets) or a reference model checkpoint")
      ->capture_default_str();
  c->add_option("--split", a->split, "Benchmark split to fit on")->capture_default_str();
  c->add_option("--cache-dir", a->cache_dir, "Where sample caches are kept")->capture_default_str();
  c->add_option("--yaws", a->data.yaws_per_viewpoint, "Rendered yaws per viewpoint")
      ->capture_default_str();
  c->add_option("--seed", a->data.seed, "Seed of the rendered yaws")->capture_default_str();
  c->add_flag(
      "--no-progress", [a](int64_t) { a->progress = false; }, "No progress bar");
  c->callback([a, c] { RunCalibrateWaypoint(*a, c); });
}

struct EvalWaypointArgs {
  HouseArgs houses;
  std::string split = "val_unseen";
  std::string model;
  std::string predictors = "both";
  std::vector<std::string> masks = {"none"};
  std::vector<std::string> noise = {"none"};
  float delta = 1e-4f;
  bool sweep = false;
  std::string out = "out/eval/waypoint";
  bool json = false;
  int max_viewpoints = 0;
  uint64_t seed = 1;
  float waypoint_logit_scale = 0;
};

void AddEvalWaypoint(CLI::App& app) {
  CLI::App* eval = nullptr;
  for (CLI::App* s : app.get_subcommands({})) {
    if (s->get_name() == "eval") eval = s;
  }
  if (!eval) eval = GetOrAddSubcommand(app, "eval", "Evaluation");
  eval->require_subcommand(0, 1);
  auto a = std::make_shared<EvalWaypointArgs>();
  CLI::App* c = eval->add_subcommand(
      "waypoint", "Waypoint predictor metrics (W-C, open space, target distance, p_o) per mask");
  AddHouseFlags(c, a->houses);
  c->add_option("--split", a->split, "Benchmark split")->capture_default_str();
  c->add_option("--waypoint-model", a->model,
                "Checkpoint (.ckpt) or TorchScript (.pt); default models/waypoint/waypoint.ckpt");
  c->add_option("--predictor", a->predictors, "learned | geometric | both")->capture_default_str();
  c->add_option("--mask", a->masks,
                "none|2d@1.0|2d@1.5|3d@1.0|3d@1.5|2d+3d, optionally with ,c=<clearance m> "
                "(configuration-space mask); repeatable")
      ->capture_default_str();
  c->add_option("--noise", a->noise,
                "Reconstruction noise of the rendered mesh: none|low|"
                "medium|high (repeatable)")
      ->capture_default_str();
  c->add_option("--delta", a->delta, "Mask weight delta")->capture_default_str();
  c->add_flag("--sweep", a->sweep, "Sweep delta over 1e-6 .. 1e-2 (CSV + PNG in --out)");
  c->add_option("--out", a->out, "Output directory (CSV, JSON, PNG)")->capture_default_str();
  c->add_flag("--json", a->json, "Print the result as one JSON object");
  c->add_option("--max-viewpoints", a->max_viewpoints, "Viewpoints per house (0 = all)");
  c->add_option("--seed", a->seed, "Seed of the agent yaws")->capture_default_str();
  c->add_option("--waypoint-logit-scale", a->waypoint_logit_scale,
                "Multiply the learned predictor's raw logits by this (0 = the model's own "
                "scale, see `safevln calibrate waypoint`)")
      ->capture_default_str();
  c->callback([a, c] {
    CheckLogitScaleFlag(a->waypoint_logit_scale, "--waypoint-logit-scale");
    const Stopwatch watch;
    WaypointEvalConfig cfg;
    cfg.masks.clear();
    for (const auto& m : a->masks) cfg.masks.push_back(ParseMaskSpec(m));
    if (a->sweep) {
      cfg.deltas.clear();
      for (int i = 0; i <= 8; ++i)
        cfg.deltas.push_back(static_cast<float>(std::pow(10.0, -6 + 0.5 * i)));
    } else {
      cfg.deltas = {a->delta};
    }
    cfg.max_viewpoints_per_house = a->max_viewpoints;
    cfg.seed = a->seed;
    cfg.progress = !a->json;
    std::shared_ptr<const WaypointPredictor> model;
    std::unique_ptr<HeatmapPredictor> learned, geometric;
    std::vector<NamedPredictor> preds;
    if (a->predictors == "learned" || a->predictors == "both") {
      model = LoadWaypointModel(a->model, a->waypoint_logit_scale);
      cfg.depth_resolution = model->input_resolution();
      learned = std::make_unique<LearnedHeatmapPredictor>(model, false);
      preds.push_back({"learned", learned.get()});
    }
    if (a->predictors == "geometric" || a->predictors == "both") {
      geometric = std::make_unique<GeometricHeatmapPredictor>();
      preds.push_back({"geometric", geometric.get()});
    }
    if (preds.empty()) ThrowInput("", "--predictor", "expected learned, geometric or both");
    const auto houses = LoadHouses(a->houses, a->split);
    std::vector<WaypointEvalRow> rows;
    for (const auto& n : a->noise) {
      cfg.recon_noise = n;
      const auto r = EvaluateWaypoints(houses, preds, cfg);
      rows.insert(rows.end(), r.begin(), r.end());
    }
    MakeDirs(a->out);
    WriteFileAtomic(a->out + "/waypoint_eval.csv", WaypointEvalCsv(rows));
    nlohmann::json j = WaypointEvalJson(rows);
    j["split"] = a->split;
    j["houses"] = houses.size();
    j["model"] = model ? (a->model.empty() ? DefaultWaypointModelPath() : a->model) : "";
    if (model) j["logit_scale"] = model->config().logit_scale;
    if (model) j["model_sha256"] = FileSha256(j["model"].get<std::string>());
    j["flags"] = FlagValues(c);
    j["git_commit"] = GitCommit();
    size_t viewpoints = 0;
    for (const auto& h : houses) {
      viewpoints += a->max_viewpoints > 0
                        ? std::min<size_t>(h.floor.size(), static_cast<size_t>(a->max_viewpoints))
                        : h.floor.size();
    }
    const double seconds = watch.Seconds();
    j["viewpoints"] = viewpoints * a->noise.size();
    j["seconds"] = seconds;
    j["viewpoints_per_second"] = FiniteOrNull(j["viewpoints"].get<double>() / seconds);
    j["peak_memory_mib"] = PeakMemoryMiB();
    WriteJsonFile(a->out + "/waypoint_eval.json", j);
    if (a->sweep) {
      // The paper's delta figure: W-C and target distance against delta, one line per
      // (predictor, mask, noise).
      std::vector<PlotSeries> wc, dist;
      const uint8_t colours[6][3] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                                     {214, 39, 40},  {148, 103, 189}, {140, 86, 75}};
      for (size_t i = 0; i < rows.size(); i += cfg.deltas.size()) {
        PlotSeries s;
        s.label = rows[i].predictor + " " + rows[i].mask +
                  (rows[i].noise == "none" ? "" : " " + rows[i].noise);
        const auto* col = colours[(i / cfg.deltas.size()) % 6];
        std::copy(col, col + 3, s.rgb);
        PlotSeries d = s;
        for (size_t k = 0; k < cfg.deltas.size(); ++k) {
          s.x.push_back(rows[i + k].delta);
          s.y.push_back(100 * rows[i + k].metrics.waypoint_collision);
          d.x.push_back(rows[i + k].delta);
          d.y.push_back(rows[i + k].metrics.target_to_prediction_m);
        }
        wc.push_back(s);
        dist.push_back(d);
      }
      LinePlotConfig pc;
      pc.log_x = true;
      pc.x_label = "delta";
      pc.title = "Waypoint collisions vs delta";
      pc.y_label = "W-C (%)";
      Canvas sweep(2 * pc.width, pc.height);
      DrawLinePlot(sweep, 0, 0, pc, wc);
      pc.title = "Target-to-prediction distance vs delta";
      pc.y_label = "distance (m)";
      DrawLinePlot(sweep, pc.width, 0, pc, dist);
      WriteFigure(a->out + "/delta_sweep.png", sweep, FigureFormat::kPng);
      WriteFigure(a->out + "/delta_sweep.svg", sweep, FigureFormat::kSvg);
      WriteFileAtomic(a->out + "/delta_sweep.csv", WaypointEvalCsv(rows));
    }
    if (a->json) {
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("%s", WaypointEvalTable(rows).c_str());
      std::printf("%zu houses of %s, %s viewpoints/s, peak memory %.0f MiB; wrote %s/\n",
                  houses.size(), a->split.c_str(),
                  TableCell(j["viewpoints_per_second"].is_number()
                                ? j["viewpoints_per_second"].get<double>()
                                : std::nan(""),
                            1)
                      .c_str(),
                  PeakMemoryMiB(), a->out.c_str());
    }
    throw CLI::Success();  // `eval`'s own callback (episodes) must not run after us
  });
}

struct VizHeatmapArgs {
  HouseArgs houses;
  std::string split = "val_unseen";
  std::string model;
  std::string mask = "2d@1.0";
  float delta = 1e-4f;
  int house = 0, viewpoint = 0;
  float yaw_deg = 0;
  std::string out;  // directory; "" = out/viz/heatmap
  std::string format = "png";
  float logit_scale = 0;
};

void AddVizHeatmap(CLI::App& app) {
  auto a = std::make_shared<VizHeatmapArgs>();
  CLI::App* viz = GetOrAddSubcommand(app, "viz", "Pictures of scenes, episodes and heatmaps");
  CLI::App* c = viz->add_subcommand(
      "heatmap",
      "Figure (PNG or SVG) of H, M and H* with the chosen candidates and the targets at one "
      "viewpoint: range rings, colour bars, legend, delta");
  AddHouseFlags(c, a->houses);
  c->add_option("--split", a->split, "Benchmark split")->capture_default_str();
  c->add_option("--waypoint-model", a->model, "Checkpoint or TorchScript module");
  c->add_option("--mask", a->mask, "Mask spec (see eval waypoint)")->capture_default_str();
  c->add_option("--delta", a->delta, "Mask weight delta")->capture_default_str();
  c->add_option("--house", a->house, "House index in the split")->capture_default_str();
  c->add_option("--viewpoint", a->viewpoint, "Viewpoint index")->capture_default_str();
  c->add_option("--yaw-deg", a->yaw_deg, "Agent yaw (deg, CCW)")->capture_default_str();
  c->add_option("--out", a->out,
                "Output directory; the figure is <split>_house<H>_viewpoint<V>.png (.svg) in it "
                "(default out/viz/heatmap/, where a taken name becomes ...-2.png, -3, ...)");
  c->add_option("--format", a->format, "png | svg")->capture_default_str();
  c->add_option("--waypoint-logit-scale", a->logit_scale,
                "Multiply the predictor's raw logits by this (0 = the model's own)")
      ->capture_default_str();
  c->callback([a] {
    CheckLogitScaleFlag(a->logit_scale, "--waypoint-logit-scale");
    const FigureFormat format = ResolveFigureFormat("", a->format, "--format");
    const std::string path = FigurePath(a->out, "out/viz/heatmap",
                                        a->split + "_house" + std::to_string(a->house) +
                                            "_viewpoint" + std::to_string(a->viewpoint),
                                        format == FigureFormat::kSvg ? "svg" : "png");
    CheckOutputWritable(path, OutputKind::kFile, "--out");
    const MaskSpec spec = ParseMaskSpec(a->mask);
    const auto model = LoadWaypointModel(a->model, a->logit_scale);
    HouseArgs ha = a->houses;
    ha.max_houses = a->house + 1;
    const auto houses = LoadHouses(ha, a->split);
    if (a->house < 0 || a->house >= static_cast<int>(houses.size())) {
      ThrowInput("", "--house", "out of range (" + std::to_string(houses.size()) + " houses)");
    }
    const WaypointHouse& h = houses[static_cast<size_t>(a->house)];
    if (a->viewpoint < 0 || a->viewpoint >= static_cast<int>(h.floor.size())) {
      ThrowInput("", "--viewpoint", "out of range (" + std::to_string(h.floor.size()) + ")");
    }
    const Vec3f floor = h.floor[static_cast<size_t>(a->viewpoint)];
    const float yaw = static_cast<float>(DegToRad(a->yaw_deg));
    const RayScene scene(h.mesh);
    PanoramaConfig rig;
    rig.depth_resolution = model->input_resolution();
    const Panorama pano = RenderPanorama(scene, floor, yaw, rig);
    const Heatmap heat = model->Predict(pano.depth);
    PolarGrid mask;
    if (!spec.none()) {
      OccupancySensorConfig oc;
      spec.ApplyTo(&oc);
      mask = OccupancySensor(rig, oc).Sense(scene, floor, yaw);
    }
    const Heatmap fused = spec.none() ? heat : FuseHeatmap(heat, mask, a->delta);
    const auto cands = ExtractCandidates(fused, floor, yaw);
    const auto targets = NeighbourTargets(h, a->viewpoint, floor, yaw, WaypointSampleConfig{});
    MakeDirs(std::filesystem::path(path).parent_path().string());
    WriteFigure(path,
                DrawHeatmapFigure(heat, mask, fused, cands, targets,
                                  {spec.none() ? 0.0 : a->delta, spec.none() ? "" : a->mask}),
                format);
    std::printf("%s viewpoint %d: %zu candidates, %zu targets, p_o %.3f; wrote %s\n",
                h.name.c_str(), a->viewpoint, cands.size(), targets.size(),
                OccupiedProportion(mask), path.c_str());
  });
}

const CommandRegistrar kTrain(60, AddTrainWaypoint);
const CommandRegistrar kCalibrate(63, AddCalibrateWaypoint);
const CommandRegistrar kEvalWaypoint(31, AddEvalWaypoint);
const CommandRegistrar kVizHeatmap(71, AddVizHeatmap);

}  // namespace
}  // namespace safevln::cli
