// `safevln check retrain`: whether a retrained model's metrics fall within the tolerance its
// shipped manifest states (docs/model-card.md), so a retrain on another machine can be told
// apart from a broken one.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.h"
#include "safevln/core/error.h"
#include "safevln/core/file_io.h"

namespace safevln::cli {
namespace {

// The best checkpoint's record of a training run, chosen as the trainers choose it: a
// waypoint run's first predictor epoch with the lowest target_to_prediction_m (else val_loss);
// a planner run's last round marked best. From <run>/manifest.json ("best") when the run is an
// export, else from <run>/train_log.json.
nlohmann::json BestRecord(const std::string& run) {
  if (FileExists(run + "/manifest.json")) {
    const nlohmann::json m = ReadJsonFile(run + "/manifest.json");
    if (m.contains("best")) return m["best"];
  }
  const std::string log_path = run + "/train_log.json";
  if (!FileExists(log_path))
    ThrowInput(run, "--run", "holds neither manifest.json nor train_log.json");
  const nlohmann::json log = ReadJsonFile(log_path);
  nlohmann::json best;
  if (log.is_array()) {  // planner rounds
    for (const auto& e : log) {
      if (e.value("best", false)) best = e;
    }
  } else {
    double best_score = 0;
    for (const auto& e : log.at("epochs")) {
      if (e.value("phase", "") != "predictor") continue;
      const double score = e.contains("metrics") && e["metrics"].contains("target_to_prediction_m")
                               ? e["metrics"]["target_to_prediction_m"].get<double>()
                               : e.at("val_loss").get<double>();
      if (best.is_null() || score < best_score) {
        best = e;
        best_score = score;
      }
    }
  }
  if (best.is_null()) ThrowInput(log_path, "epochs", "no best epoch or round logged");
  return best;
}

// Exit 1 when any toleranced value is missing or outside [min, max].
int CheckRetrain(const std::string& manifest_path, const std::string& run) {
  const nlohmann::json manifest = ReadJsonFile(manifest_path);
  if (!manifest.contains("retrain_tolerance")) {
    ThrowInput(manifest_path, "retrain_tolerance", "missing: the manifest states no tolerance");
  }
  const nlohmann::json& tol = manifest["retrain_tolerance"];
  const nlohmann::json best = BestRecord(run);
  int outside = 0;
  for (const auto& [pointer, range] : tol.at("values").items()) {
    const double lo = range.at("min").get<double>(), hi = range.at("max").get<double>();
    const nlohmann::json::json_pointer ptr(pointer);
    if (!best.contains(ptr) || !best[ptr].is_number()) {
      std::printf("MISSING %s (the run does not report it)\n", pointer.c_str());
      ++outside;
      continue;
    }
    const double v = best[ptr].get<double>();
    const bool ok = v >= lo && v <= hi;
    std::printf("%-7s %s = %.6g (tolerance [%.6g, %.6g])\n", ok ? "ok" : "OUTSIDE", pointer.c_str(),
                v, lo, hi);
    if (!ok) ++outside;
  }
  std::printf("%s: %d of %zu values outside the tolerance of %s\n", run.c_str(), outside,
              tol.at("values").size(), manifest_path.c_str());
  return outside == 0 ? 0 : 1;
}

void AddCheckRetrain(CLI::App& app) {
  auto manifest = std::make_shared<std::string>();
  auto run = std::make_shared<std::string>();
  CLI::App* check = GetOrAddSubcommand(app, "check", "Checks of trained models");
  CLI::App* c = check->add_subcommand(
      "retrain",
      "Exit 1 unless a retrained run's best checkpoint meets the manifest's retrain_tolerance");
  c->add_option("--manifest", *manifest, "Shipped model manifest (e.g. models/waypoint/...)")
      ->required();
  c->add_option("--run", *run, "Training --out directory or --export directory")->required();
  c->callback([manifest, run] {
    const int rc = CheckRetrain(*manifest, *run);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

const CommandRegistrar kCheckRetrain(64, AddCheckRetrain);

}  // namespace
}  // namespace safevln::cli
