// Which episodes runs are compared on: every run must be a per-episode results.json, and two
// runs are paired only when they hold the same episodes (the same ids, and per id the same
// scene and instruction), so that runs on different splits, scenes or subsets are never
// silently paired or cut to their overlap.
#include <algorithm>
#include <cstdlib>

#include "safevln/core/error.h"
#include "safevln/eval/compare.h"

namespace safevln {
namespace {

// Per-episode fields that say which episode a record is about (EpisodeResultJson).
const char* const kIdentityFields[] = {"scene_id", "instruction_text"};
constexpr size_t kMaxQuotedChars = 60;

bool IsEpisodeId(const std::string& key) {
  if (key.empty() || key.size() > 10) return false;
  const size_t from = key[0] == '-' ? 1 : 0;
  return from < key.size() && std::all_of(key.begin() + static_cast<long>(from), key.end(),
                                          [](char c) { return c >= '0' && c <= '9'; });
}

// A JSON value quoted for a one-line message (escaped, shortened).
std::string Quoted(const nlohmann::json& v) {
  const std::string s = v.dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  return s.size() <= kMaxQuotedChars ? s : s.substr(0, kMaxQuotedChars) + "...";
}

std::vector<std::string> Ids(const nlohmann::json& doc) {
  std::vector<std::string> ids;
  for (const auto& [id, rec] : doc.items()) ids.push_back(id);
  return ids;
}

// The first id of `from` that `other` lacks ("" when none).
std::string FirstMissing(const nlohmann::json& from, const nlohmann::json& other) {
  for (const auto& [id, rec] : from.items()) {
    if (!other.contains(id)) return id;
  }
  return "";
}

void CheckSameEpisode(const NamedResults& a, const NamedResults& b, const std::string& id) {
  const nlohmann::json& ra = a.results[id];
  const nlohmann::json& rb = b.results[id];
  for (const char* field : kIdentityFields) {
    if (!ra.contains(field) || !rb.contains(field) || ra[field] == rb[field]) continue;
    ThrowInput(b.name, "episode " + id + "." + field,
               Quoted(rb[field]) + " differs from " + Quoted(ra[field]) + " in " + a.name +
                   ": the runs are not on the same episodes");
  }
}

}  // namespace

void CheckPerEpisodeResults(const NamedResults& doc) {
  const nlohmann::json& j = doc.results;
  if (!j.is_object()) {
    ThrowInput(doc.name, "results",
               "expected an object keyed by episode id, got a " + std::string(j.type_name()));
  }
  if (j.contains("aggregate") || j.contains("meta")) {
    ThrowInput(doc.name, "aggregate",
               "an aggregate metrics file, not per-episode results; pass the run's "
               "results.json or its directory");
  }
  if (j.empty()) ThrowInput(doc.name, "results", "no episodes");
  for (const auto& [key, rec] : j.items()) {
    if (!IsEpisodeId(key)) {
      ThrowInput(doc.name, Quoted(key),
                 "not an episode id: expected per-episode results keyed by episode id");
    }
    if (!rec.is_object()) {
      ThrowInput(doc.name, "episode " + key,
                 "expected an object of per-episode values, got a " + std::string(rec.type_name()));
    }
  }
}

EpisodeOverlap CountOverlap(const nlohmann::json& a, const nlohmann::json& b) {
  EpisodeOverlap o;
  o.in_a = a.size();
  o.in_b = b.size();
  for (const auto& [id, rec] : a.items()) o.shared += b.contains(id);
  return o;
}

std::vector<std::string> PairedEpisodeIds(const std::vector<const NamedResults*>& docs,
                                          bool common_subset) {
  for (const NamedResults* d : docs) CheckPerEpisodeResults(*d);
  const NamedResults& first = *docs.front();
  std::vector<std::string> ids = Ids(first.results);
  for (size_t k = 1; k < docs.size(); ++k) {
    const NamedResults& d = *docs[k];
    const EpisodeOverlap o = CountOverlap(first.results, d.results);
    if (o.shared == 0) {
      ThrowInput(d.name, "episode ids", "no episode id is shared with " + first.name);
    }
    if (!common_subset && (o.shared != o.in_a || o.shared != o.in_b)) {
      const std::string only_first = FirstMissing(first.results, d.results);
      const std::string example =
          only_first.empty() ? "episode " + FirstMissing(d.results, first.results) + " is only here"
                             : "episode " + only_first + " is only in " + first.name;
      ThrowInput(d.name, "episode ids",
                 "holds " + std::to_string(o.in_b) + " episodes, " + first.name + " " +
                     std::to_string(o.in_a) + ", " + std::to_string(o.shared) + " shared (" +
                     example +
                     "); compare runs on the same episodes (--common-subset compares the "
                     "shared ones)");
    }
    std::vector<std::string> kept;
    for (const std::string& id : ids) {
      if (!d.results.contains(id)) continue;
      CheckSameEpisode(first, d, id);
      kept.push_back(id);
    }
    ids = std::move(kept);
    if (ids.empty()) {
      ThrowInput(d.name, "episode ids", "no episode is shared with all the runs before it");
    }
  }
  return ids;
}

}  // namespace safevln
