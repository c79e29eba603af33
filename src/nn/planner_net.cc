// The planner network (text encoder x graph transformer) and its checkpoints (the torch half
// of PlannerModel, planner_model.cc).
#include "planner_net.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <tuple>

#include "checkpoint.h"
#include "safevln/core/check.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"
#include "torch_backend_impl.h"

namespace safevln {
namespace {

namespace nn = torch::nn;
constexpr char kCkptMagic[8] = {'S', 'V', 'P', 'L', 'C', 'K', 'P', 'T'};
constexpr uint32_t kCkptVersion = 1;
constexpr int kUnk = 1;

}  // namespace

nn::TransformerEncoder MakeTextTransformer(int d_model, int heads, int ff_dim, float dropout,
                                           int layers) {
  nn::TransformerEncoderLayerOptions layer(d_model, heads);
  layer.dim_feedforward(ff_dim).dropout(dropout).activation(torch::kGELU);
  return nn::TransformerEncoder(nn::TransformerEncoderOptions(layer, layers));
}

torch::Tensor EncodeTokens(nn::Embedding& tok_emb, nn::Embedding& tok_pos, nn::LayerNorm& ln,
                           nn::TransformerEncoder& encoder, const torch::Tensor& tokens,
                           const torch::Tensor& valid) {
  const int64_t l = tokens.size(1);
  const auto positions = torch::arange(l, torch::kLong).unsqueeze(0);
  auto x = ln->forward(tok_emb->forward(tokens) + tok_pos->forward(positions));
  x = encoder->forward(x.transpose(0, 1), {}, valid.logical_not());  // [L, B, D]
  return x.transpose(0, 1);
}

std::pair<torch::Tensor, torch::Tensor> TokenBatch(const std::vector<std::vector<int>>& tokens,
                                                   int vocab_size, int max_tokens) {
  std::vector<std::vector<int>> toks;
  int64_t l = 1;
  for (const auto& t : tokens) {
    toks.push_back(TrimTokens(t, max_tokens));
    if (toks.back().empty()) toks.back().push_back(kUnk);
    l = std::max<int64_t>(l, static_cast<int64_t>(toks.back().size()));
  }
  const int64_t bsz = static_cast<int64_t>(toks.size());
  torch::Tensor ids = torch::zeros({bsz, l}, torch::kLong);
  torch::Tensor valid = torch::zeros({bsz, l}, torch::kBool);
  auto id = ids.accessor<int64_t, 2>();
  auto v = valid.accessor<bool, 2>();
  for (int64_t i = 0; i < bsz; ++i) {
    for (size_t k = 0; k < toks[i].size(); ++k) {
      const int t = toks[i][k];
      id[i][static_cast<int64_t>(k)] = t >= 0 && t < vocab_size ? t : kUnk;
      v[i][static_cast<int64_t>(k)] = true;
    }
  }
  return {ids, valid};
}

AttentionImpl::AttentionImpl(int d_model, int h) : heads(h) {
  wq = register_module("wq", nn::Linear(d_model, d_model));
  wk = register_module("wk", nn::Linear(d_model, d_model));
  wv = register_module("wv", nn::Linear(d_model, d_model));
  wo = register_module("wo", nn::Linear(d_model, d_model));
}

torch::Tensor AttentionImpl::forward(const torch::Tensor& q_in, const torch::Tensor& kv,
                                     const torch::Tensor& key_valid, const torch::Tensor& bias) {
  const int64_t b = q_in.size(0), nq = q_in.size(1), nk = kv.size(1), d = q_in.size(2);
  const int64_t dh = d / heads;
  auto split = [&](const torch::Tensor& x, int64_t n) {
    return x.view({b, n, heads, dh}).transpose(1, 2);  // [B, H, n, dh]
  };
  const auto q = split(wq->forward(q_in), nq);
  const auto k = split(wk->forward(kv), nk);
  const auto v = split(wv->forward(kv), nk);
  auto scores = torch::matmul(q, k.transpose(2, 3)) / std::sqrt(static_cast<double>(dh));
  if (bias.defined()) scores = scores + bias;
  scores = scores.masked_fill(key_valid.logical_not().view({b, 1, 1, nk}), -1e9);
  const auto att = torch::softmax(scores, -1);
  const auto out = torch::matmul(att, v).transpose(1, 2).reshape({b, nq, d});
  return wo->forward(out);
}

GraphLayerImpl::GraphLayerImpl(const PlannerModelConfig& c) {
  cross = register_module("cross", Attention(c.d_model, c.num_heads));
  self = register_module("self", Attention(c.d_model, c.num_heads));
  dist_bias = register_module("dist_bias", nn::Linear(1, c.num_heads));
  ff1 = register_module("ff1", nn::Linear(c.d_model, c.ff_dim));
  ff2 = register_module("ff2", nn::Linear(c.ff_dim, c.d_model));
  ln1 = register_module("ln1", nn::LayerNorm(nn::LayerNormOptions({c.d_model})));
  ln2 = register_module("ln2", nn::LayerNorm(nn::LayerNormOptions({c.d_model})));
  ln3 = register_module("ln3", nn::LayerNorm(nn::LayerNormOptions({c.d_model})));
  drop = register_module("drop", nn::Dropout(c.dropout));
}

torch::Tensor GraphLayerImpl::forward(torch::Tensor x, const torch::Tensor& node_valid,
                                      const torch::Tensor& text, const torch::Tensor& text_valid,
                                      const torch::Tensor& dist) {
  x = ln1->forward(x + drop->forward(cross->forward(x, text, text_valid)));
  // [B, N, N, 1] -> [B, N, N, H] -> [B, H, N, N]
  const auto bias = dist_bias->forward((dist / 10.0).unsqueeze(-1)).permute({0, 3, 1, 2});
  x = ln2->forward(x + drop->forward(self->forward(x, x, node_valid, bias)));
  const auto f = ff2->forward(drop->forward(torch::gelu(ff1->forward(x))));
  return ln3->forward(x + drop->forward(f));
}

PlannerNetImpl::PlannerNetImpl(const PlannerModelConfig& c) : config(c) {
  const int d = c.d_model;
  tok_emb = register_module("tok_emb", nn::Embedding(c.vocab_size, d));
  tok_pos = register_module("tok_pos", nn::Embedding(c.max_tokens, d));
  text_ln = register_module("text_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  text = register_module("text",
                         MakeTextTransformer(d, c.num_heads, c.ff_dim, c.dropout, c.text_layers));
  emb_proj = register_module("emb_proj", nn::Linear(c.input_dim(), d));
  emb_ln = register_module("emb_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  pos_proj = register_module("pos_proj", nn::Linear(kPlannerPositionFeatures, d));
  step_emb = register_module("step_emb", nn::Embedding(c.max_step_id + 1, d));
  type_emb = register_module("type_emb", nn::Embedding(3, d));
  node_ln = register_module("node_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
  layers = register_module("layers", nn::ModuleList());
  for (int i = 0; i < c.graph_layers; ++i) layers->push_back(GraphLayer(c));
  head1 = register_module("head1", nn::Linear(d, d));
  head2 = register_module("head2", nn::Linear(d, 1));
}

torch::Tensor PlannerNetImpl::EncodeText(const torch::Tensor& tokens, const torch::Tensor& valid) {
  return EncodeTokens(tok_emb, tok_pos, text_ln, text, tokens, valid);
}

torch::Tensor PlannerNetImpl::ScoreNodes(const PlannerBatch& b, const torch::Tensor& text_in,
                                         const torch::Tensor& text_valid) {
  auto t = text_in;
  auto tv = text_valid;
  if (t.size(0) == 1 && b.emb.size(0) > 1) {
    t = t.expand({b.emb.size(0), -1, -1});
    tv = tv.expand({b.emb.size(0), -1});
  }
  auto emb = b.emb;
  if (config.input_dropout > 0) emb = torch::dropout(emb, config.input_dropout, is_training());
  auto x = emb_ln->forward(emb_proj->forward(emb)) + pos_proj->forward(b.pos) +
           step_emb->forward(b.step) + type_emb->forward(b.type);
  x = node_ln->forward(x);
  for (const auto& m : *layers) {
    x = m->as<GraphLayer>()->forward(x, b.node_valid, t, tv, b.dist);
  }
  auto logits = head2->forward(torch::gelu(head1->forward(x))).squeeze(-1);
  return logits.masked_fill(b.selectable.logical_not(), kMaskedLogit);
}

PlannerBatch MakePlannerBatch(const std::vector<const PlannerSample*>& samples,
                              const PlannerModelConfig& c, bool with_tokens) {
  const int64_t bsz = static_cast<int64_t>(samples.size());
  SAFEVLN_CHECK(bsz > 0);
  int64_t n = 1;
  std::vector<std::vector<int>> toks;
  for (size_t i = 0; i < samples.size(); ++i) {
    samples[i]->CheckConsistent();
    n = std::max<int64_t>(n, samples[i]->num_nodes());
    if (with_tokens) toks.push_back(samples[i]->tokens);
  }
  PlannerBatch b;
  if (with_tokens) {
    std::tie(b.tokens, b.text_valid) = TokenBatch(toks, c.vocab_size, c.max_tokens);
  } else {
    b.tokens = torch::zeros({bsz, 1}, torch::kLong);
    b.text_valid = torch::zeros({bsz, 1}, torch::kBool);
  }
  const int in_dim = c.input_dim();
  b.emb = torch::zeros({bsz, n, in_dim});
  b.pos = torch::zeros({bsz, n, kPlannerPositionFeatures});
  b.step = torch::zeros({bsz, n}, torch::kLong);
  b.type = torch::zeros({bsz, n}, torch::kLong);
  b.node_valid = torch::zeros({bsz, n}, torch::kBool);
  b.selectable = torch::zeros({bsz, n}, torch::kBool);
  b.dist = torch::zeros({bsz, n, n});
  b.best = torch::full({bsz}, -1, torch::kLong);
  b.second = torch::full({bsz}, -1, torch::kLong);
  auto step = b.step.accessor<int64_t, 2>();
  auto type = b.type.accessor<int64_t, 2>();
  auto nv = b.node_valid.accessor<bool, 2>();
  auto sel = b.selectable.accessor<bool, 2>();
  for (int64_t i = 0; i < bsz; ++i) {
    const PlannerSample& s = *samples[static_cast<size_t>(i)];
    const int m = s.num_nodes();
    float* emb = b.emb[i].data_ptr<float>();
    float* pos = b.pos[i].data_ptr<float>();
    float* dist = b.dist[i].data_ptr<float>();
    for (int j = 0; j < m; ++j) {
      const auto& e = s.node_embeddings[j];
      SAFEVLN_CHECK(e.empty() || static_cast<int>(e.size()) == c.embedding_dim);
      if (!e.empty()) {
        std::memcpy(emb + j * in_dim, e.data() + c.feature_offset, sizeof(float) * in_dim);
      }
      std::memcpy(pos + j * kPlannerPositionFeatures, s.position_features[j].data(),
                  sizeof(float) * kPlannerPositionFeatures);
      step[i][j] = std::clamp(s.step_ids[j], 0, c.max_step_id);
      type[i][j] = j == 0 ? 0 : s.step_ids[j] > 0 ? 1 : 2;
      nv[i][j] = true;
      sel[i][j] = s.selectable[j] != 0;
      for (int k = 0; k < m; ++k) {
        const float d = s.pair_distances[static_cast<size_t>(j) * m + k];
        dist[j * n + k] = std::isfinite(d) ? std::min(d, 100.0f) : 100.0f;
      }
    }
    b.best[i] = s.best;
    b.second[i] = s.second;
  }
  return b;
}

torch::Tensor PlannerLossTensor(const torch::Tensor& logits, const PlannerBatch& b,
                                const PlannerLossConfig& c) {
  const auto logp = torch::log_softmax(logits, 1);
  auto term = [&](const torch::Tensor& idx) {
    const auto ok =
        (idx >= 0).logical_and(b.selectable.gather(1, idx.clamp_min(0).unsqueeze(1)).squeeze(1));
    const auto lp = logp.gather(1, idx.clamp_min(0).unsqueeze(1)).squeeze(1);
    return torch::where(ok, lp, torch::zeros_like(lp));
  };
  return -(c.lambda1 * term(b.best) + c.lambda2 * term(b.second));
}

std::unique_ptr<PlannerModel::Impl> TorchBackendImpl::CreatePlannerModel(
    const PlannerModelConfig& config, uint64_t seed) const {
  torch::manual_seed(seed);
  auto impl = std::make_unique<TorchPlannerModel>();
  impl->config = config;
  impl->net = PlannerNet(config);
  impl->net->eval();
  return impl;
}

void TorchPlannerModel::Save(const std::string& path, const nlohmann::json& meta) const {
  nn_internal::SaveCheckpoint(path, kCkptMagic, kCkptVersion, config.ToJson(), meta, *net);
}

std::unique_ptr<PlannerModel::Impl> TorchBackendImpl::LoadPlannerModel(
    const std::string& path) const {
  const std::string bytes = ReadFileBytes(path);
  const nn_internal::CheckpointContents ckpt = nn_internal::ParseCheckpoint(
      path, bytes, kCkptMagic, kCkptVersion, "not a safevln planner checkpoint");
  auto impl = std::make_unique<TorchPlannerModel>();
  impl->config = PlannerModelConfig::FromJson(ckpt.config, path);
  impl->meta = ckpt.meta;
  impl->net = PlannerNet(impl->config);
  nn_internal::LoadWeights(path, ckpt.weights, *impl->net);
  impl->net->eval();
  return impl;
}

EncodedInstruction TorchPlannerModel::EncodeInstruction(const std::vector<int>& tokens) const {
  c10::InferenceMode guard;
  PlannerSample s;
  s.tokens = tokens;
  s.node_embeddings.resize(1);
  s.position_features.resize(1);
  s.step_ids = {0};
  s.selectable = {1};
  s.pair_distances = {0.0f};
  const PlannerBatch b = MakePlannerBatch({&s}, config);
  auto enc = std::make_shared<EncodedInstruction::Impl>();
  enc->text = net->EncodeText(b.tokens, b.text_valid);
  enc->valid = b.text_valid;
  return EncodedInstruction(std::move(enc));
}

std::vector<float> TorchPlannerModel::Score(const PlannerSample& sample,
                                            const EncodedInstruction& text) const {
  c10::InferenceMode guard;
  const PlannerBatch b = MakePlannerBatch({&sample}, config, false);
  const auto logits = net->ScoreNodes(b, text.impl().text, text.impl().valid);
  return nn_internal::TensorRow(logits, 0, sample.num_nodes());
}

std::vector<std::vector<float>> TorchPlannerModel::ScoreBatch(
    const std::vector<const PlannerSample*>& samples) const {
  c10::InferenceMode guard;
  std::vector<std::vector<float>> out;
  if (samples.empty()) return out;
  const PlannerBatch b = MakePlannerBatch(samples, config);
  const auto logits = net->forward(b);
  for (size_t i = 0; i < samples.size(); ++i) {
    out.push_back(nn_internal::TensorRow(logits, static_cast<int64_t>(i), samples[i]->num_nodes()));
  }
  return out;
}

int64_t TorchPlannerModel::NumParameters() const { return nn_internal::CountParameters(*net); }

}  // namespace safevln
