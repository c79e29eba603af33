// Training loop of the waypoint predictor (torch; its configuration is in
// waypoint_train_config.cc).
#include "safevln/nn/waypoint_train.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "data_parallel.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "safevln/core/json_number.h"
#include "safevln/core/progress.h"
#include "safevln/core/rng.h"
#include "torch_backend_impl.h"
#include "waypoint_net.h"

namespace safevln {
namespace {

constexpr int kViews = WaypointPredictor::kNumViews;

struct Tensors {
  torch::Tensor depth;    // uint8 [N, 12, 1, R, R]
  torch::Tensor target;   // float [N, 120, 12]
  torch::Tensor profile;  // float [N, 12, 10]
  torch::Tensor beyond;   // float [N, 120, 12]: 1 beyond the free range (hinge on only)
};

// The cells beyond the free range of sample `s`, as 0/1 into `out` (PolarGrid order).
void FillBeyondMask(const WaypointSample& s, float* out) {
  for (int a = 0; a < PolarGrid::kNumHeadings; ++a) {
    for (int b = 0; b < PolarGrid::kNumRanges; ++b) {
      const bool beyond = BeyondFreeRange(b, s.obstacle_range[static_cast<size_t>(a)]);
      out[a * PolarGrid::kNumRanges + b] = beyond ? 1.0f : 0.0f;
    }
  }
}

Tensors MakeTensors(const WaypointDataset& d, const TargetHeatmapConfig& tc, bool with_beyond) {
  const int64_t n = static_cast<int64_t>(d.samples.size()), r = d.resolution;
  Tensors t;
  t.depth = torch::empty({n, kViews, 1, r, r}, torch::kUInt8);
  t.target = torch::empty({n, PolarGrid::kNumHeadings, PolarGrid::kNumRanges});
  t.profile = torch::empty({n, kViews, WaypointPredictor::kPretrainBins});
  if (with_beyond) t.beyond = torch::empty({n, PolarGrid::kNumHeadings, PolarGrid::kNumRanges});
  for (int64_t i = 0; i < n; ++i) {
    const WaypointSample& s = d.samples[static_cast<size_t>(i)];
    SAFEVLN_CHECK(static_cast<int64_t>(s.depth.size()) == kViews * r * r);
    std::memcpy(t.depth[i].data_ptr<uint8_t>(), s.depth.data(), s.depth.size());
    const PolarGrid g = TargetHeatmap(s.targets, s.obstacle_range, tc);
    std::memcpy(t.target[i].data_ptr<float>(), g.data.data(), sizeof(float) * PolarGrid::kSize);
    if (with_beyond) FillBeyondMask(s, t.beyond[i].data_ptr<float>());
    for (int v = 0; v < kViews; ++v) {
      const auto p = ViewRangeProfile(s, v);
      for (int k = 0; k < WaypointPredictor::kPretrainBins; ++k) t.profile[i][v][k] = p[k];
    }
  }
  return t;
}

struct Batch {
  torch::Tensor depth, target, profile, beyond;
};

Batch MakeBatch(const Tensors& t, const std::vector<int64_t>& idx, const std::vector<int>& roll) {
  std::vector<torch::Tensor> d, g, p, o;
  for (size_t i = 0; i < idx.size(); ++i) {
    const int k = roll.empty() ? 0 : roll[i];
    // Views shifted by k (view'[i] = view[i + k]) = agent yaw turned k * 30 deg clockwise, so
    // the target rows shift by 10 k the same way.
    d.push_back(torch::roll(t.depth[idx[i]], {-k}, {0}));
    g.push_back(torch::roll(t.target[idx[i]], {-10 * k}, {0}));
    p.push_back(torch::roll(t.profile[idx[i]], {-k}, {0}));
    if (t.beyond.defined()) o.push_back(torch::roll(t.beyond[idx[i]], {-10 * k}, {0}));
  }
  return {torch::stack(d).to(torch::kFloat32).div_(255.0f), torch::stack(g), torch::stack(p),
          o.empty() ? torch::Tensor() : torch::stack(o)};
}

using nn_internal::LossTerm;

// The loss as a mean over the batch's samples, or over its samples with target mass
// (kSoftCrossEntropy), with that count.
LossTerm HeatmapLoss(const torch::Tensor& logits, const torch::Tensor& target, WaypointLoss loss) {
  const double n = static_cast<double>(logits.size(0));
  if (loss == WaypointLoss::kMse) return {torch::mse_loss(logits, target), n};
  if (loss == WaypointLoss::kSoftmaxCrossEntropy) {
    const auto p = torch::softmax(target.flatten(1), 1);
    return {-(p * torch::log_softmax(logits.flatten(1), 1)).sum(1).mean(), n};
  }
  const auto flat_t = target.flatten(1);
  const auto sum = flat_t.sum(1, true);
  const auto has = (sum.squeeze(1) > 0).to(torch::kFloat32);
  const auto p = flat_t / sum.clamp_min(1e-6);
  const auto ce = -(p * torch::log_softmax(logits.flatten(1), 1)).sum(1);
  const auto count = has.sum();
  return {(ce * has).sum() / count.clamp_min(1.0), count.item<double>()};
}

// The heatmap loss plus the optional hinge on the cells beyond the free range (a mean over
// those cells).
std::vector<LossTerm> PredictorLoss(const torch::Tensor& logits, const Batch& batch,
                                    const WaypointTrainConfig& config) {
  std::vector<LossTerm> terms = {HeatmapLoss(logits, batch.target, config.loss)};
  if (config.beyond_weight > 0.0f) {
    const auto logp = torch::log_softmax(logits.flatten(1), 1);
    const auto beyond = batch.beyond.flatten(1);
    const auto hinge = torch::relu(logp - std::log(config.beyond_floor)) * beyond;
    const auto cells = beyond.sum();
    terms.push_back(
        {config.beyond_weight * hinge.sum() / cells.clamp_min(1.0), cells.item<double>()});
  }
  return terms;
}

// The loss terms of one batch: the encoder's range-profile regression while pretraining, the
// predictor's loss after.
std::vector<LossTerm> BatchLoss(WaypointNet& net, const Batch& batch, bool pretrain,
                                const WaypointTrainConfig& config) {
  if (!pretrain) return PredictorLoss(net->forward(batch.depth), batch, config);
  const auto n = batch.depth.size(0);
  const auto emb = net->Embed(batch.depth).reshape({n * kViews, -1});
  return {{torch::mse_loss(net->Pretrain(emb), batch.profile.reshape({n * kViews, -1})),
           static_cast<double>(n)}};
}

void SetLr(torch::optim::Optimizer& opt, double lr) {
  for (auto& group : opt.param_groups()) {
    static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
  }
}

std::vector<torch::Tensor> Params(WaypointNet& net, bool pretrain, bool freeze_encoder) {
  std::vector<torch::Tensor> out;
  for (auto& item : net->named_parameters()) {
    const std::string& name = item.key();
    const bool enc = name.rfind("encoder.", 0) == 0;
    const bool pre = name.rfind("pretrain_head.", 0) == 0;
    if (pretrain ? (enc || pre) : (!pre && (!enc || !freeze_encoder))) {
      out.push_back(item.value());
    }
  }
  return out;
}

std::string StreamToString(const std::function<void(std::ostream&)>& f) {
  std::ostringstream s;
  f(s);
  return s.str();
}

}  // namespace

double TorchBackendImpl::HeatmapLossOf(const PolarGrid& logits, const PolarGrid& target,
                                       WaypointLoss loss) const {
  auto tensor = [](const PolarGrid& g) {
    return torch::from_blob(const_cast<float*>(g.data.data()),
                            {1, PolarGrid::kNumHeadings, PolarGrid::kNumRanges})
        .to(torch::kFloat64);
  };
  return HeatmapLoss(tensor(logits), tensor(target), loss).mean.item<double>();
}

WaypointTrainResult TorchBackendImpl::TrainWaypointPredictor(
    const WaypointDataset& train, const WaypointDataset& val, const WaypointTrainConfig& config,
    const WaypointValidator& validate) const {
  config.Validate();
  if (train.samples.empty()) throw ConfigError("train.data", "no training samples");
  if (train.resolution != config.model.input_resolution) {
    throw ConfigError("model.input_resolution",
                      "must equal the data resolution " + std::to_string(train.resolution));
  }
  Stopwatch total;
  torch::set_num_threads(config.threads);
  const RankGroup& ranks = config.ranks ? *config.ranks : OneProcess();
  const bool root = ranks.is_root();
  const std::string dir = config.out_dir;
  WaypointTrainResult result;
  result.best_path = dir + "/best.ckpt";
  result.last_path = dir + "/last.ckpt";
  const std::string log_path = dir + "/train_log.json";
  const TrainStateStore store = WaypointTrainState(config);
  if (root) {
    MakeDirs(dir);
    if (!config.resume) std::remove(store.state_path().c_str());  // an old run is replaced
    WriteJsonFile(dir + "/config.json", config.ToJson());
  }

  WaypointPredictor model = WaypointPredictor::Create(config.model, config.seed);
  nlohmann::json log = {{"config", config.ToJson()}, {"epochs", nlohmann::json::array()}};
  int start = 0;
  double best = std::numeric_limits<double>::infinity();
  std::string saved_phase;
  const std::optional<CommittedTrainState> saved =
      config.resume ? store.Load() : std::optional<CommittedTrainState>();
  if (saved) {
    start = saved->steps_done;
    model = WaypointPredictor::Load(store.PathFor(start, "model.ckpt"));
    best = saved->data.at("best").is_null() ? best : saved->data.at("best").get<double>();
    saved_phase = saved->data.at("phase").get<std::string>();
    log = saved->data.at("log");
    if (root) {
      std::fprintf(stderr, "resuming after epoch %d from %s\n", start, store.state_path().c_str());
    }
  }
  WaypointNet& live = TorchImpl(model).net;

  const bool hinge = config.beyond_weight > 0.0f;
  const Tensors tr = MakeTensors(train, config.target, hinge);
  const Tensors va = MakeTensors(val, config.target, hinge);
  const int total_epochs = config.pretrain_epochs + config.epochs;
  std::unique_ptr<torch::optim::AdamW> opt;
  std::vector<torch::Tensor> params;
  std::string opt_phase;
  for (int epoch = start; epoch < total_epochs; ++epoch) {
    if (config.stop_after_epochs > 0 && epoch - start >= config.stop_after_epochs) break;
    Stopwatch sw;
    const bool pretrain = epoch < config.pretrain_epochs;
    const std::string phase = pretrain ? "pretrain" : "predictor";
    if (opt_phase != phase) {
      params = Params(live, pretrain, config.freeze_encoder);
      opt = std::make_unique<torch::optim::AdamW>(
          params, torch::optim::AdamWOptions(config.lr).weight_decay(config.weight_decay));
      if (saved && epoch == start && saved_phase == phase) {
        std::istringstream in(ReadFileBytes(store.PathFor(start, "optim.pt")));
        torch::serialize::InputArchive a;
        a.load_from(in);
        opt->load(a);
      }
      opt_phase = phase;
    }
    // Cosine decay within each phase.
    const int e0 = pretrain ? 0 : config.pretrain_epochs;
    const int ne = pretrain ? config.pretrain_epochs : config.epochs;
    const double lr = config.lr * 0.5 * (1.0 + std::cos(kPi * (epoch - e0) / std::max(1, ne)));
    SetLr(*opt, lr);
    torch::manual_seed(DeriveSeed(config.seed, 1000 + static_cast<uint64_t>(epoch)));
    // The whole epoch's order and rolls, the same on every rank.
    Rng rng(DeriveSeed(config.seed, static_cast<uint64_t>(epoch)));
    std::vector<int64_t> order(train.samples.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int64_t>(i);
    for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.UniformInt(i)]);
    std::vector<int> rolls(order.size(), 0);
    if (config.rotate_augment) {
      for (int& k : rolls) k = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(kViews)));
    }
    live->train();
    if (!pretrain && config.freeze_encoder) live->encoder->eval();
    const size_t nb = (order.size() + config.batch_size - 1) / config.batch_size;
    ProgressBar bar(
        "epoch " + std::to_string(epoch + 1) + "/" + std::to_string(total_epochs) + " " + phase, nb,
        config.progress && root);
    double loss_sum = 0;
    for (size_t b = 0; b < nb; ++b) {
      const size_t lo = b * config.batch_size, hi = std::min(order.size(), lo + config.batch_size);
      const auto [first, last] = RankShare(hi - lo, ranks.rank(), ranks.size());
      opt->zero_grad();
      std::vector<LossTerm> terms;
      if (first < last) {
        const std::vector<int64_t> idx(order.begin() + lo + first, order.begin() + lo + last);
        const std::vector<int> rl(rolls.begin() + lo + first, rolls.begin() + lo + last);
        terms = BatchLoss(live, MakeBatch(tr, idx, rl), pretrain, config);
      } else {
        terms.resize(pretrain ? 1 : (hinge ? 2 : 1));  // this rank's share is empty
      }
      const torch::Tensor loss = nn_internal::BatchLossShare(terms, ranks);
      if (loss.defined()) loss.backward();
      nn_internal::SumGradients(params, ranks);
      opt->step();
      if (loss.defined()) loss_sum += loss.item<double>();
      char note[64];
      std::snprintf(note, sizeof(note), "loss %.4f", loss_sum / (b + 1));
      bar.Advance(1, ranks.distributed() ? "" : note);
    }
    bar.Finish();
    const double step_seconds = sw.Seconds();
    loss_sum = nn_internal::SumOverRanks({loss_sum}, ranks)[0];
    live->eval();
    double val_loss = 0;
    if (!val.samples.empty()) {
      // Batches of 32 in file order; batch k on rank k % size.
      torch::NoGradGuard ng;
      std::vector<double> sum_count = {0.0, 0.0};
      for (size_t lo = 0, k = 0; lo < val.samples.size(); lo += 32, ++k) {
        if (static_cast<int>(k % static_cast<size_t>(ranks.size())) != ranks.rank()) continue;
        std::vector<int64_t> idx;
        for (size_t i = lo; i < std::min(val.samples.size(), lo + 32); ++i) idx.push_back(i);
        const auto terms = BatchLoss(live, MakeBatch(va, idx, {}), pretrain, config);
        sum_count[0] +=
            nn_internal::BatchLossShare(terms, OneProcess()).item<double>() * idx.size();
        sum_count[1] += static_cast<double>(idx.size());
      }
      sum_count = nn_internal::SumOverRanks(sum_count, ranks);
      val_loss = sum_count[0] / std::max(1.0, sum_count[1]);
    }
    if (!root) continue;  // rank 0 validates, logs and writes
    nlohmann::json entry = {{"epoch", epoch + 1},
                            {"phase", phase},
                            {"train_loss", loss_sum / std::max<size_t>(1, nb)},
                            {"val_loss", val_loss},
                            {"lr", lr},
                            {"train_seconds", step_seconds}};
    double score = val_loss;
    if (!pretrain && validate) {
      entry["metrics"] = validate(model);
      if (entry["metrics"].contains("target_to_prediction_m")) {
        score = entry["metrics"]["target_to_prediction_m"].get<double>();
      }
    }
    entry["seconds"] = sw.Seconds();
    log["epochs"].push_back(entry);
    const nlohmann::json meta = {{"epoch", epoch + 1},
                                 {"phase", phase},
                                 {"val_loss", val_loss},
                                 {"metrics", entry.value("metrics", nlohmann::json())}};
    // The step's files first, then the commit that names them (train_state.h).
    const std::string step_model = store.PathFor(epoch + 1, "model.ckpt");
    model.Save(step_model, meta);
    WriteFileAtomic(store.PathFor(epoch + 1, "optim.pt"), StreamToString([&](std::ostream& s) {
                      torch::serialize::OutputArchive a;
                      opt->save(a);
                      a.save_to(s);
                    }));
    WriteFileAtomic(result.last_path, ReadFileBytes(step_model));
    if (!pretrain && score < best) {
      best = score;
      WriteFileAtomic(result.best_path, ReadFileBytes(step_model));
    }
    WriteJsonFile(log_path, log);
    store.Commit(epoch + 1, {{"best", FiniteOrNull(best)}, {"phase", phase}, {"log", log}});
    std::fprintf(stderr, "epoch %d %s: train %.4f val %.4f%s (%.0f s)\n", epoch + 1, phase.c_str(),
                 entry["train_loss"].get<double>(), val_loss,
                 entry.contains("metrics") ? (" " + entry["metrics"].dump()).c_str() : "",
                 sw.Seconds());
  }
  if (root && !FileExists(result.best_path) && FileExists(result.last_path)) {
    WriteFileAtomic(result.best_path, ReadFileBytes(result.last_path));
  }
  result.log = log;
  result.seconds = total.Seconds();
  for (const auto& e : log["epochs"]) result.epoch_seconds += e.value("seconds", 0.0);
  return result;
}

}  // namespace safevln
