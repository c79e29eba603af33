// The CWP-style candidate policy network and its checkpoints (the torch half of
// CandidatePolicyModel, candidate_policy_model.cc).
#include "candidate_policy_net.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "checkpoint.h"
#include "safevln/core/check.h"
#include "safevln/core/file_io.h"
#include "torch_backend_impl.h"

namespace safevln {
namespace {

namespace nn = torch::nn;
constexpr char kCkptMagic[8] = {'S', 'V', 'C', 'P', 'C', 'K', 'P', 'T'};
constexpr uint32_t kCkptVersion = 1;

// The graph layer of the planner, here over [state; STOP; candidates] without distances.
PlannerModelConfig LayerConfig(const CandidatePolicyConfig& c) {
  PlannerModelConfig p;
  p.d_model = c.d_model;
  p.num_heads = c.num_heads;
  p.ff_dim = c.ff_dim;
  p.dropout = c.dropout;
  return p;
}

// Step t's labels [B] (-1 = unlabelled or ended) and which episodes have a step t [B].
std::pair<torch::Tensor, torch::Tensor> StepLabels(
    const std::vector<const CandidateEpisodeSample*>& eps, size_t t) {
  const int64_t bsz = static_cast<int64_t>(eps.size());
  torch::Tensor label = torch::full({bsz}, -1, torch::kLong);
  torch::Tensor active = torch::zeros({bsz}, torch::kBool);
  for (int64_t i = 0; i < bsz; ++i) {
    if (t >= eps[i]->steps.size()) continue;
    label[i] = eps[i]->steps[t].label;
    active[i] = true;
  }
  return {label, active};
}

}  // namespace

CandidateStepBatch MakeCandidateStepBatch(const std::vector<const CandidateEpisodeSample*>& eps,
                                          size_t t, const CandidatePolicyConfig& c) {
  const int64_t bsz = static_cast<int64_t>(eps.size());
  int64_t k = 1;
  for (const auto* e : eps) {
    if (t < e->steps.size()) k = std::max<int64_t>(k, e->steps[t].num_candidates());
  }
  CandidateStepBatch b;
  b.features = torch::zeros({bsz, k, c.feature_dim});
  b.geometry = torch::zeros({bsz, k, kCandidateGeometry});
  b.cand_valid = torch::zeros({bsz, k}, torch::kBool);
  b.heading = torch::zeros({bsz, 2});
  b.label = torch::full({bsz}, -1, torch::kLong);
  b.active = torch::zeros({bsz}, torch::kBool);
  auto valid = b.cand_valid.accessor<bool, 2>();
  auto heading = b.heading.accessor<float, 2>();
  auto label = b.label.accessor<int64_t, 1>();
  auto active = b.active.accessor<bool, 1>();
  for (int64_t i = 0; i < bsz; ++i) {
    if (t >= eps[i]->steps.size()) continue;
    const CandidateStepSample& s = eps[i]->steps[t];
    active[i] = true;
    heading[i][0] = s.heading[0];
    heading[i][1] = s.heading[1];
    label[i] = s.label;
    float* f = b.features[i].data_ptr<float>();
    float* g = b.geometry[i].data_ptr<float>();
    for (int j = 0; j < s.num_candidates(); ++j) {
      const auto& feat = s.candidate_features[j];
      SAFEVLN_CHECK(static_cast<int>(feat.size()) == c.feature_dim);
      std::memcpy(f + j * c.feature_dim, feat.data(), sizeof(float) * c.feature_dim);
      std::memcpy(g + j * kCandidateGeometry, s.candidate_geometry[j].data(),
                  sizeof(float) * kCandidateGeometry);
      valid[i][j] = true;
    }
  }
  return b;
}

std::shared_ptr<CandidateNetImpl> MakeCandidateNet(const CandidatePolicyConfig& c) {
  if (c.architecture == "gridmm") return MakeGridmmNet(c);
  return std::make_shared<CwpNetImpl>(c);
}

CwpNetImpl::CwpNetImpl(const CandidatePolicyConfig& c) : CandidateNetImpl(c) {
  const int d = c.d_model;
  tok_emb = register_module("tok_emb", nn::Embedding(c.vocab_size, d));
  tok_pos = register_module("tok_pos", nn::Embedding(c.max_tokens, d));
  text_ln = register_module("text_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  text = register_module("text",
                         MakeTextTransformer(d, c.num_heads, c.ff_dim, c.dropout, c.text_layers));
  pool = register_module("pool", nn::Linear(d, d));
  state_in = register_module("state_in", nn::Linear(d + 2, d));
  state_ln = register_module("state_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  state_out = register_module("state_out", nn::Linear(d, d));
  feat_proj = register_module("feat_proj", nn::Linear(c.feature_dim, d));
  geom_proj = register_module("geom_proj", nn::Linear(kCandidateGeometry, d));
  cand_ln = register_module("cand_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  stop_token = register_parameter("stop_token", torch::zeros({d}));
  type_emb = register_module("type_emb", nn::Embedding(3, d));
  token_ln = register_module("token_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  layers = register_module("layers", nn::ModuleList());
  for (int i = 0; i < c.cross_layers; ++i) layers->push_back(GraphLayer(LayerConfig(c)));
  score_q = register_module("score_q", nn::Linear(d, d));
  score_k = register_module("score_k", nn::Linear(d, d));
}

std::pair<torch::Tensor, torch::Tensor> CwpNetImpl::Begin(const torch::Tensor& tokens,
                                                          const torch::Tensor& valid) {
  const auto t = EncodeTokens(tok_emb, tok_pos, text_ln, text, tokens, valid);
  // h_0: the mean of the word outputs (our [CLS]), through a tanh pooler.
  const auto w = valid.to(torch::kFloat).unsqueeze(-1);
  const auto mean = (t * w).sum(1) / w.sum(1).clamp_min(1.0);
  return {t, torch::tanh(pool->forward(mean))};
}

std::pair<torch::Tensor, torch::Tensor> CwpNetImpl::Step(
    const torch::Tensor& h, const std::vector<const CandidateEpisodeSample*>& eps, size_t t,
    const torch::Tensor& text, const torch::Tensor& text_valid) {
  return StepBatch(h, MakeCandidateStepBatch(eps, t, config), text, text_valid);
}

std::pair<torch::Tensor, torch::Tensor> CwpNetImpl::StepBatch(const torch::Tensor& h,
                                                              const CandidateStepBatch& b,
                                                              const torch::Tensor& text_in,
                                                              const torch::Tensor& text_valid_in) {
  const int64_t bsz = b.features.size(0), k = b.features.size(1);
  auto text_t = text_in;
  auto text_v = text_valid_in;
  if (text_t.size(0) == 1 && bsz > 1) {
    text_t = text_t.expand({bsz, -1, -1});
    text_v = text_v.expand({bsz, -1});
  }
  const auto state =
      state_ln->forward(torch::tanh(state_in->forward(torch::cat({h, b.heading}, 1))));
  auto feats = b.features;
  if (config.feature_dropout > 0)
    feats = torch::dropout(feats, config.feature_dropout, is_training());
  const auto cands = cand_ln->forward(feat_proj->forward(feats) + geom_proj->forward(b.geometry));
  const auto stop = stop_token.view({1, 1, -1}).expand({bsz, 1, -1});
  auto x = torch::cat({state.unsqueeze(1), stop, cands}, 1);  // [B, 2 + K, D]
  const auto types = torch::cat({torch::zeros({1}, torch::kLong), torch::ones({1}, torch::kLong),
                                 torch::full({k}, 2, torch::kLong)});
  x = token_ln->forward(x + type_emb->forward(types).unsqueeze(0));
  const auto ones = torch::ones({bsz, 2}, torch::kBool);
  const auto valid = torch::cat({ones, b.cand_valid}, 1);
  const auto no_dist = torch::zeros({bsz, k + 2, k + 2});
  for (const auto& m : *layers) {
    x = m->as<GraphLayer>()->forward(x, valid, text_t, text_v, no_dist);
  }
  const auto s = x.select(1, 0);  // [B, D]
  const int64_t heads = config.num_heads, dh = config.d_model / heads;
  const auto q = score_q->forward(s).view({bsz, heads, 1, dh});
  const auto keys = score_k->forward(x.narrow(1, 1, k + 1)).view({bsz, k + 1, heads, dh});
  auto logits = torch::matmul(q, keys.permute({0, 2, 3, 1})).squeeze(2).mean(1) /
                std::sqrt(static_cast<double>(dh));  // [B, 1 + K]
  logits = logits.masked_fill(valid.narrow(1, 1, k + 1).logical_not(), kMaskedLogit);
  return {logits, torch::tanh(state_out->forward(s))};
}

CandidateSequenceLoss CandidateSequenceForward(
    CandidateNetImpl& net, const std::vector<const CandidateEpisodeSample*>& eps) {
  std::vector<std::vector<int>> tokens;
  size_t steps = 0;
  for (const auto* e : eps) {
    tokens.push_back(e->tokens);
    steps = std::max(steps, e->steps.size());
  }
  const auto [ids, valid] = TokenBatch(tokens, net.config.vocab_size, net.config.max_tokens);
  auto [text, h] = net.Begin(ids, valid);
  CandidateSequenceLoss out;
  out.loss_sum = torch::zeros({});
  for (size_t t = 0; t < steps; ++t) {
    auto [logits, next] = net.Step(h, eps, t, text, valid);
    const auto [label, active] = StepLabels(eps, t);
    const auto labelled = label.ge(0).logical_and(active);
    const auto logp = torch::log_softmax(logits, 1);
    const auto lp = logp.gather(1, label.clamp_min(0).unsqueeze(1)).squeeze(1);
    out.loss_sum = out.loss_sum - torch::where(labelled, lp, torch::zeros_like(lp)).sum();
    out.steps += labelled.sum().item<int64_t>();
    out.correct += logits.detach().argmax(1).eq(label).logical_and(labelled).sum().item<int64_t>();
    h = torch::where(active.unsqueeze(1), next, h);
  }
  return out;
}

std::unique_ptr<CandidatePolicyModel::Impl> TorchBackendImpl::CreateCandidatePolicy(
    const CandidatePolicyConfig& config, uint64_t seed) const {
  torch::manual_seed(seed);
  auto impl = std::make_unique<TorchCandidatePolicy>();
  impl->config = config;
  impl->net = MakeCandidateNet(config);
  impl->net->eval();
  return impl;
}

std::unique_ptr<CandidatePolicyModel::Impl> TorchBackendImpl::LoadCandidatePolicy(
    const std::string& path) const {
  const std::string bytes = ReadFileBytes(path);
  const nn_internal::CheckpointContents ckpt = nn_internal::ParseCheckpoint(
      path, bytes, kCkptMagic, kCkptVersion, "not a safevln candidate-policy checkpoint");
  auto impl = std::make_unique<TorchCandidatePolicy>();
  impl->config = CandidatePolicyConfig::FromJson(ckpt.config, path);
  impl->meta = ckpt.meta;
  impl->net = MakeCandidateNet(impl->config);
  nn_internal::LoadWeights(path, ckpt.weights, *impl->net);
  impl->net->eval();
  return impl;
}

void TorchCandidatePolicy::Save(const std::string& path, const nlohmann::json& meta) const {
  nn_internal::SaveCheckpoint(path, kCkptMagic, kCkptVersion, config.ToJson(), meta, *net);
}

CandidatePolicyState TorchCandidatePolicy::Begin(const std::vector<int>& tokens) const {
  c10::InferenceMode guard;
  auto state = std::make_shared<CandidatePolicyState::Impl>();
  const auto [ids, valid] = TokenBatch({tokens}, config.vocab_size, config.max_tokens);
  std::tie(state->text, state->h) = net->Begin(ids, valid);
  state->valid = valid;
  return CandidatePolicyState(std::move(state));
}

std::vector<float> TorchCandidatePolicy::Step(const CandidateStepSample& step,
                                              CandidatePolicyState* state) const {
  c10::InferenceMode guard;
  CandidatePolicyState::Impl& s = state->impl();
  s.history.steps.push_back(step);
  auto [logits, next] = net->Step(s.h, {&s.history}, s.history.steps.size() - 1, s.text, s.valid);
  s.h = next;
  return nn_internal::TensorRow(logits, 0, 1 + step.num_candidates());
}

std::vector<std::vector<float>> TorchCandidatePolicy::ScoreEpisode(
    const CandidateEpisodeSample& episode) const {
  CandidatePolicyState state = Begin(episode.tokens);
  std::vector<std::vector<float>> out;
  for (const CandidateStepSample& s : episode.steps) out.push_back(Step(s, &state));
  return out;
}

int64_t TorchCandidatePolicy::NumParameters() const { return nn_internal::CountParameters(*net); }

}  // namespace safevln
