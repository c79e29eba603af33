// R2R-CE data layer: reading the real val_unseen split and re-tokenizing its instructions.
#include <benchmark/benchmark.h>

#include <nlohmann/json.hpp>

#include "safevln/core/file_io.h"
#include "safevln/data/data_check.h"
#include "safevln/data/episode.h"
#include "safevln/data/vocab.h"

namespace {

const std::string kValUnseen = std::string(SAFEVLN_SHARED_DATA) + "/r2r-ce/val_unseen.json.gz";

void BM_ReadEpisodesValUnseen(benchmark::State& state) {
  for (auto _ : state) {
    const safevln::EpisodeFile f = safevln::ReadEpisodes(kValUnseen);
    benchmark::DoNotOptimize(f.episodes.data());
  }
  state.SetItemsProcessed(state.iterations() * 1839);
}
BENCHMARK(BM_ReadEpisodesValUnseen)->Unit(benchmark::kMillisecond);

void BM_GunzipAndParseOnly(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(safevln::ReadJsonFile(kValUnseen).size());
}
BENCHMARK(BM_GunzipAndParseOnly)->Unit(benchmark::kMillisecond);

void BM_TokenizeValUnseen(benchmark::State& state) {
  const safevln::EpisodeFile f = safevln::ReadEpisodes(kValUnseen);
  for (auto _ : state) {
    for (const auto& e : f.episodes) {
      benchmark::DoNotOptimize(safevln::InstructionTokens(f.vocab, e.instruction.instruction_text));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(f.episodes.size()));
}
BENCHMARK(BM_TokenizeValUnseen)->Unit(benchmark::kMillisecond);

void BM_EpisodesToText(benchmark::State& state) {
  const safevln::EpisodeFile f = safevln::ReadEpisodes(kValUnseen);
  for (auto _ : state) benchmark::DoNotOptimize(safevln::EpisodesToText(f).size());
}
BENCHMARK(BM_EpisodesToText)->Unit(benchmark::kMillisecond);

void BM_CheckEpisodeFile(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(safevln::CheckEpisodeFile(kValUnseen).ok());
}
BENCHMARK(BM_CheckEpisodeFile)->Unit(benchmark::kMillisecond);

}  // namespace
