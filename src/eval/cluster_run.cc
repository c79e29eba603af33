#include "safevln/eval/cluster_run.h"

#include <nlohmann/json.hpp>

#include "safevln/core/progress.h"
#include "safevln/eval/episode_shards.h"
#include "safevln/eval/run_journal.h"

namespace safevln {
namespace {

nlohmann::json Records(const std::vector<EpisodeResult>& episodes) {
  nlohmann::json records = nlohmann::json::array();
  for (const EpisodeResult& r : episodes) records.push_back(EpisodeRecordJson(r));
  return records;
}

std::vector<EpisodeResult> FromRecords(const nlohmann::json& records) {
  std::vector<EpisodeResult> out;
  for (const nlohmann::json& j : records) out.push_back(EpisodeFromRecord(j));
  return out;
}

}  // namespace

RunResult RunEpisodesOnCluster(const Cluster& cluster, const EpisodeFile& episodes,
                               const GroundTruth* gt, const SceneResolver& scenes,
                               const AgentFactory& make_agent, RunConfig config) {
  if (!cluster.distributed()) return RunEpisodes(episodes, gt, scenes, make_agent, config);
  config.Validate();
  CheckSceneFiles(episodes, scenes, config.max_episodes);
  const EpisodeFile mine =
      ShardOfEpisodes(episodes, config.max_episodes, cluster.rank(), cluster.size());
  std::map<int, EpisodeResult> mine_done;
  if (config.done) {
    for (const Episode& e : mine.episodes) {
      const auto it = config.done->find(e.episode_id);
      if (it != config.done->end()) mine_done.emplace(e.episode_id, it->second);
    }
  }
  config.done = &mine_done;
  config.max_episodes = -1;
  config.progress = config.progress && cluster.is_root();
  Stopwatch watch;
  RunResult part;
  if (!mine.episodes.empty()) part = RunEpisodes(mine, gt, scenes, make_agent, config);
  const nlohmann::json summary = {{"threads", part.num_threads},
                                  {"episodes_run", part.episodes_run},
                                  {"records", Records(part.episodes)}};
  const std::vector<std::string> gathered = cluster.GatherToRoot(summary.dump());
  if (!cluster.is_root()) return part;
  RunResult all;
  for (const std::string& s : gathered) {
    const nlohmann::json j = nlohmann::json::parse(s);
    for (EpisodeResult& r : FromRecords(j.at("records"))) {
      all.episodes.push_back(std::move(r));
    }
    all.num_threads += j.at("threads").get<int>();
    all.episodes_run += j.at("episodes_run").get<size_t>();
  }
  all.seconds = watch.Seconds();
  SummariseRun(&all);
  return all;
}

std::map<int, EpisodeResult> BroadcastEpisodes(const Cluster& cluster,
                                               const std::map<int, EpisodeResult>& episodes) {
  if (!cluster.distributed()) return episodes;
  std::vector<EpisodeResult> list;
  for (const auto& [id, r] : episodes) list.push_back(r);
  std::map<int, EpisodeResult> out;
  const std::string payload = cluster.Broadcast(Records(list).dump());
  for (EpisodeResult& r : FromRecords(nlohmann::json::parse(payload))) {
    const int id = r.episode_id;
    out.emplace(id, std::move(r));
  }
  return out;
}

}  // namespace safevln
