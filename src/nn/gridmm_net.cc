// The GridMM-style candidate policy network (architecture "gridmm"; candidate_policy_model.h):
// an instruction-aware egocentric grid memory of image patches, a global branch over
// [cells; STOP; candidates; earlier steps] and a local branch over [STOP; candidates], fused
// by a learned gate.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "candidate_policy_net.h"
#include "safevln/core/check.h"

namespace safevln {
namespace {

namespace nn = torch::nn;
constexpr int kPositionFeatures = 3;  // sin, cos of the heading to the point, distance / 25 m
constexpr float kDistanceScaleM = 25.0f;
constexpr int kMaxStepIds = 64;

// Heading (CCW from the agent heading) and distance of a world point seen from `pose`
// (x, z, yaw) as the position features.
std::array<float, kPositionFeatures> RelativePosition(float x, float z,
                                                      const std::array<float, 3>& pose) {
  const float dx = x - pose[0], dz = z - pose[1];
  const float s = std::sin(pose[2]), c = std::cos(pose[2]);
  const float forward = -dx * s - dz * c, left = -dx * c + dz * s;
  const float angle = std::atan2(left, forward);
  return {std::sin(angle), std::cos(angle), std::hypot(forward, left) / kDistanceScaleM};
}

// The grid-memory inputs of step t of a batch of episodes.
struct GridBatch {
  torch::Tensor patches;        // [B, N, C]
  torch::Tensor patch_cell;     // long [B, N]: cell index
  torch::Tensor patch_valid;    // bool [B, N]
  torch::Tensor cell_pos;       // [B, G^2, 3]
  torch::Tensor visited;        // [B, V, F]
  torch::Tensor visited_pos;    // [B, V, 3]
  torch::Tensor visited_step;   // long [B, V]
  torch::Tensor visited_valid;  // bool [B, V]
};

GridBatch MakeGridBatch(const std::vector<const CandidateEpisodeSample*>& eps, size_t t,
                        const CandidatePolicyConfig& c) {
  const int64_t bsz = static_cast<int64_t>(eps.size());
  const int g = c.grid_size, cells = g * g;
  // The most recent max_patches patches of steps 0..t, per episode.
  std::vector<std::vector<std::pair<const std::vector<float>*, std::array<float, 2>>>> kept(
      eps.size());
  int64_t n = 1, v = 1;
  for (size_t i = 0; i < eps.size(); ++i) {
    if (t >= eps[i]->steps.size()) continue;
    for (size_t s = t + 1; s-- > 0 && static_cast<int>(kept[i].size()) < c.max_patches;) {
      const CandidateStepSample& st = eps[i]->steps[s];
      for (size_t p = st.patch_features.size();
           p-- > 0 && static_cast<int>(kept[i].size()) < c.max_patches;) {
        kept[i].push_back({&st.patch_features[p], st.patch_xz[p]});
      }
    }
    n = std::max<int64_t>(n, static_cast<int64_t>(kept[i].size()));
    v = std::max<int64_t>(v, static_cast<int64_t>(t));
  }
  GridBatch b;
  b.patches = torch::zeros({bsz, n, c.patch_dim});
  b.patch_cell = torch::zeros({bsz, n}, torch::kLong);
  b.patch_valid = torch::zeros({bsz, n}, torch::kBool);
  b.cell_pos = torch::zeros({bsz, cells, kPositionFeatures});
  b.visited = torch::zeros({bsz, v, c.feature_dim});
  b.visited_pos = torch::zeros({bsz, v, kPositionFeatures});
  b.visited_step = torch::zeros({bsz, v}, torch::kLong);
  b.visited_valid = torch::zeros({bsz, v}, torch::kBool);
  auto cell = b.patch_cell.accessor<int64_t, 2>();
  auto pvalid = b.patch_valid.accessor<bool, 2>();
  auto cpos = b.cell_pos.accessor<float, 3>();
  auto vpos = b.visited_pos.accessor<float, 3>();
  auto vstep = b.visited_step.accessor<int64_t, 2>();
  auto vvalid = b.visited_valid.accessor<bool, 2>();
  for (int64_t i = 0; i < bsz; ++i) {
    if (t >= eps[i]->steps.size()) continue;
    const std::array<float, 3>& pose = eps[i]->steps[t].pose;
    const float s = std::sin(pose[2]), co = std::cos(pose[2]);
    // Egocentric (forward, left) of every kept patch; the half width adapts to the extent.
    std::vector<std::array<float, 2>> ego;
    float extent = 0.0f;
    for (const auto& [f, xz] : kept[i]) {
      const float dx = xz[0] - pose[0], dz = xz[1] - pose[1];
      ego.push_back({-dx * s - dz * co, -dx * co + dz * s});
      extent = std::max({extent, std::fabs(ego.back()[0]), std::fabs(ego.back()[1])});
    }
    const float half = std::max(1.0f, 2.0f / 3.0f * extent);
    float* pf = b.patches[i].data_ptr<float>();
    for (size_t p = 0; p < kept[i].size(); ++p) {
      const std::vector<float>& f = *kept[i][p].first;
      SAFEVLN_CHECK(static_cast<int>(f.size()) == c.patch_dim);
      std::memcpy(pf + p * c.patch_dim, f.data(), sizeof(float) * c.patch_dim);
      auto bin = [&](float u) {
        return std::clamp(static_cast<int>(std::floor((u + half) / (2.0f * half) * g)), 0, g - 1);
      };
      cell[i][static_cast<int64_t>(p)] = bin(ego[p][0]) * g + bin(ego[p][1]);
      pvalid[i][static_cast<int64_t>(p)] = true;
    }
    for (int r = 0; r < g; ++r) {
      for (int q = 0; q < g; ++q) {
        const float forward = (r + 0.5f) / g * 2.0f * half - half;
        const float left = (q + 0.5f) / g * 2.0f * half - half;
        const float angle = std::atan2(left, forward);
        cpos[i][r * g + q][0] = std::sin(angle);
        cpos[i][r * g + q][1] = std::cos(angle);
        cpos[i][r * g + q][2] = std::hypot(forward, left) / kDistanceScaleM;
      }
    }
    float* vf = b.visited[i].data_ptr<float>();
    for (size_t k = 0; k < t; ++k) {
      const CandidateStepSample& st = eps[i]->steps[k];
      if (static_cast<int>(st.view_mean.size()) == c.feature_dim) {
        std::memcpy(vf + k * c.feature_dim, st.view_mean.data(), sizeof(float) * c.feature_dim);
      }
      const auto rel = RelativePosition(st.pose[0], st.pose[1], pose);
      for (int d = 0; d < kPositionFeatures; ++d) vpos[i][static_cast<int64_t>(k)][d] = rel[d];
      vstep[i][static_cast<int64_t>(k)] =
          std::min<int64_t>(static_cast<int64_t>(k), kMaxStepIds - 1);
      vvalid[i][static_cast<int64_t>(k)] = true;
    }
  }
  return b;
}

struct GridmmNetImpl : CandidateNetImpl {
  explicit GridmmNetImpl(const CandidatePolicyConfig& c) : CandidateNetImpl(c) {
    const int d = c.d_model;
    tok_emb = register_module("tok_emb", nn::Embedding(c.vocab_size, d));
    tok_pos = register_module("tok_pos", nn::Embedding(c.max_tokens, d));
    text_ln = register_module("text_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
    text = register_module("text",
                           MakeTextTransformer(d, c.num_heads, c.ff_dim, c.dropout, c.text_layers));
    patch_proj = register_module("patch_proj", nn::Linear(c.patch_dim, d));
    word_proj = register_module("word_proj", nn::Linear(d, d));
    cell_pos_proj = register_module("cell_pos_proj", nn::Linear(kPositionFeatures, d));
    feat_proj = register_module("feat_proj", nn::Linear(c.feature_dim, d));
    geom_proj = register_module("geom_proj", nn::Linear(kCandidateGeometry, d));
    visited_pos_proj = register_module("visited_pos_proj", nn::Linear(kPositionFeatures, d));
    step_emb = register_module("step_emb", nn::Embedding(kMaxStepIds, d));
    type_emb = register_module("type_emb", nn::Embedding(4, d));  // cell, STOP, candidate, visited
    stop_token = register_parameter("stop_token", torch::zeros({d}));
    token_ln = register_module("token_ln", nn::LayerNorm(nn::LayerNormOptions({d})));
    PlannerModelConfig layer;
    layer.d_model = d;
    layer.num_heads = c.num_heads;
    layer.ff_dim = c.ff_dim;
    layer.dropout = c.dropout;
    global = register_module("global_layers", nn::ModuleList());
    for (int i = 0; i < c.grid_layers; ++i) global->push_back(GraphLayer(layer));
    local = register_module("local_layers", nn::ModuleList());
    for (int i = 0; i < c.cross_layers; ++i) local->push_back(GraphLayer(layer));
    global_head = register_module("global_head", nn::Linear(d, 1));
    local_head = register_module("local_head", nn::Linear(d, 1));
    gate = register_module("gate", nn::Linear(2 * d, 1));
  }

  std::pair<torch::Tensor, torch::Tensor> Begin(const torch::Tensor& tokens,
                                                const torch::Tensor& valid) override {
    const auto t = EncodeTokens(tok_emb, tok_pos, text_ln, text, tokens, valid);
    return {t, torch::zeros({tokens.size(0), config.d_model})};  // no recurrent state
  }

  std::pair<torch::Tensor, torch::Tensor> Step(
      const torch::Tensor& h, const std::vector<const CandidateEpisodeSample*>& eps, size_t t,
      const torch::Tensor& text_in, const torch::Tensor& text_valid_in) override {
    const CandidateStepBatch cb = MakeCandidateStepBatch(eps, t, config);
    const GridBatch gb = MakeGridBatch(eps, t, config);
    const int64_t bsz = cb.features.size(0), k = cb.features.size(1);
    auto text_t = text_in, text_v = text_valid_in;
    if (text_t.size(0) == 1 && bsz > 1) {
      text_t = text_t.expand({bsz, -1, -1});
      text_v = text_v.expand({bsz, -1});
    }
    const double scale = 1.0 / std::sqrt(static_cast<double>(config.d_model));
    // Instruction-aware cells: patch weight = max over the words of the scaled dot product.
    const auto pp = patch_proj->forward(gb.patches);                                   // [B, N, D]
    auto rel = torch::matmul(pp, word_proj->forward(text_t).transpose(1, 2)) * scale;  // [B, N, L]
    rel = rel.masked_fill(text_v.logical_not().unsqueeze(1), -1e9);
    const auto weight = std::get<0>(rel.max(2));  // [B, N]
    const int64_t cells = config.grid_size * config.grid_size;
    const int64_t n = pp.size(1);
    // Softmax over each cell's patches, by scatter: exp(w - the episode's largest w) summed per
    // cell (the shift cancels within a cell), O(B N D) instead of a dense [B, cells, N] map.
    const auto valid_f = gb.patch_valid.to(torch::kFloat);
    const auto shift =
        std::get<0>(weight.masked_fill(gb.patch_valid.logical_not(), -1e9).max(1, true));
    const auto e = torch::exp((weight - shift).clamp_max(0.0)) * valid_f;  // [B, N]
    const auto flat =
        (gb.patch_cell + torch::arange(bsz, torch::kLong).unsqueeze(1) * cells).view({-1});
    const auto num = torch::zeros({bsz * cells, config.d_model})
                         .index_add(0, flat, (pp * e.unsqueeze(-1)).view({bsz * n, -1}));
    const auto den = torch::zeros({bsz * cells}).index_add(0, flat, e.view({-1}));
    const auto cell_valid =
        torch::zeros({bsz * cells}).index_add(0, flat, valid_f.view({-1})).gt(0).view({bsz, cells});
    const auto cell_feat = (num / den.clamp_min(1e-12).unsqueeze(-1)).view({bsz, cells, -1}) +
                           cell_pos_proj->forward(gb.cell_pos);  // [B, G^2, D]

    const auto cands = feat_proj->forward(cb.features) + geom_proj->forward(cb.geometry);
    const auto stop = stop_token.view({1, 1, -1}).expand({bsz, 1, -1});
    const auto visited = feat_proj->forward(gb.visited) +
                         visited_pos_proj->forward(gb.visited_pos) +
                         step_emb->forward(gb.visited_step);
    auto typed = [&](const torch::Tensor& x, int type) {
      return x + type_emb->forward(torch::full({1}, type, torch::kLong)).view({1, 1, -1});
    };
    const auto ones = torch::ones({bsz, 1}, torch::kBool);
    // Global branch over [cells; STOP; candidates; visited].
    auto xg = token_ln->forward(
        torch::cat({typed(cell_feat, 0), typed(stop, 1), typed(cands, 2), typed(visited, 3)}, 1));
    const auto vg = torch::cat({cell_valid, ones, cb.cand_valid, gb.visited_valid}, 1);
    const int64_t ng = xg.size(1);
    for (const auto& m : *global) {
      xg = m->as<GraphLayer>()->forward(xg, vg, text_t, text_v, torch::zeros({bsz, ng, ng}));
    }
    // Local branch over [STOP; candidates].
    auto xl = token_ln->forward(torch::cat({typed(stop, 1), typed(cands, 2)}, 1));
    const auto vl = torch::cat({ones, cb.cand_valid}, 1);
    for (const auto& m : *local) {
      xl = m->as<GraphLayer>()->forward(xl, vl, text_t, text_v, torch::zeros({bsz, k + 1, k + 1}));
    }
    const auto g_out = xg.narrow(1, cells, k + 1);  // STOP and candidates
    const auto gl = global_head->forward(g_out).squeeze(-1);
    const auto ll = local_head->forward(xl).squeeze(-1);
    const auto g =
        torch::sigmoid(gate->forward(torch::cat({g_out.select(1, 0), xl.select(1, 0)}, 1)));
    auto logits = g * gl + (1 - g) * ll;
    logits = logits.masked_fill(vl.logical_not(), kMaskedLogit);
    return {logits, h};
  }

  nn::Embedding tok_emb{nullptr}, tok_pos{nullptr}, step_emb{nullptr}, type_emb{nullptr};
  nn::LayerNorm text_ln{nullptr}, token_ln{nullptr};
  nn::TransformerEncoder text{nullptr};
  nn::Linear patch_proj{nullptr}, word_proj{nullptr}, cell_pos_proj{nullptr}, feat_proj{nullptr},
      geom_proj{nullptr}, visited_pos_proj{nullptr}, global_head{nullptr}, local_head{nullptr},
      gate{nullptr};
  torch::Tensor stop_token;
  nn::ModuleList global{nullptr}, local{nullptr};
};

}  // namespace

std::shared_ptr<CandidateNetImpl> MakeGridmmNet(const CandidatePolicyConfig& c) {
  return std::make_shared<GridmmNetImpl>(c);
}

}  // namespace safevln
