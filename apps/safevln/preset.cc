#include "preset.h"

#include <functional>
#include <string>

#include "flag_checks.h"
#include "safevln/core/error.h"

namespace safevln::cli {
namespace {

// The paper's configuration (section 9 and the paper's text): 2-D LiDAR at 1.0 m, delta 1e-4,
// Tryout only without sliding, re-selection after a stall.
std::vector<PresetValue> PaperValues() {
  return {{"--mask", kDefaultAgentMask},
          {"--delta", "0.0001"},
          {"--tryout", "auto"},
          {"--reselect-after", "stall"},
          {"--reselections-per-step", std::to_string(ReselectionConfig().max_per_planning_step)}};
}

// references.md section 12: a 0.24 m planar scan binned by the median with unseen rows
// blocked, delta 1e-5, a motion-based Tryout (so it works with sliding on) and one
// re-selection per decision after a trapped Tryout, the tried ghost consumed.
std::vector<PresetValue> ReleasedValues() {
  return {{"--mask", "2d@0.24,bin=median,unseen=blocked"},
          {"--delta", "1e-05"},
          {"--tryout", "motion"},
          {"--reselect-after", "trapped"},
          {"--reselections-per-step", "1"}};
}

// The paper's agent with a configuration-space mask from a low planar scan: the released
// scan (0.24 m, median binning, unseen bins blocked) with every cell within 0.25 m of a hit
// masked, fused with delta 1e-2; chosen on val_seen among the masks that cut W-C by >= 30 %
// (docs/results.md, "Cutting W-C").
std::vector<PresetValue> CspaceValues() {
  std::vector<PresetValue> v = PaperValues();
  v[0].value = "2d@0.24,bin=median,unseen=blocked,c=0.25";
  v[1].value = "0.01";
  return v;
}

// Writes `v` (its text as on the command line) into the field of `e` its flag names.
void SetValue(const PresetValue& v, EtpNavArgs* e) {
  if (v.flag == "--mask") {
    e->mask = v.value;
  } else if (v.flag == "--delta") {
    e->delta = std::stof(v.value);
  } else if (v.flag == "--tryout") {
    e->tryout = v.value;
  } else if (v.flag == "--reselect-after") {
    e->reselect_after = v.value;
  } else if (v.flag == "--reselections-per-step") {
    e->reselections_per_step = std::stoi(v.value);
  }
}

}  // namespace

std::vector<PresetValue> PresetValues(const std::string& name) {
  if (name == "paper") return PaperValues();
  if (name == "released") return ReleasedValues();
  if (name == "cspace") return CspaceValues();
  ThrowInput("", "--preset", "unknown preset '" + name + "' (expected paper, released or cspace)");
}

void AddPresetFlag(CLI::App* c, EtpNavArgs* e) {
  c->add_option("--preset", e->preset,
                "etpnav: paper (the paper's text: 2-D LiDAR at 1.0 m, delta 1e-4, re-selection "
                "after a stall) | released (the authors' released code: 0.24 m planar scan, "
                "median binning, unseen rows blocked, delta 1e-5, motion-based Tryout, one "
                "re-selection per decision after a trapped Tryout, tried ghosts consumed) | "
                "cspace (paper, but a configuration-space mask from the released scan: "
                "2d@0.24,bin=median,unseen=blocked,c=0.25, delta 1e-2; cuts W-C the most); "
                "flags given explicitly override the preset's values")
      ->capture_default_str();
}

void ApplyPreset(const CLI::App* c, EtpNavArgs* e) {
  nlohmann::json set = nlohmann::json::object();
  nlohmann::json overridden = nlohmann::json::array();
  for (const PresetValue& v : PresetValues(e->preset)) {
    const CLI::Option* given = c->get_option_no_throw(v.flag);
    if (given != nullptr && given->count() > 0) {
      overridden.push_back(v.flag);
      continue;
    }
    SetValue(v, e);
    set[v.flag] = v.value;
  }
  e->preset_record = {{"preset", e->preset}, {"set", set}, {"overridden", overridden}};
}

std::string PresetFlagValue(const std::string& name, const std::string& flag) {
  for (const auto& v : PresetValues(name)) {
    if (v.flag == flag) return v.value;
  }
  ThrowInput("", "--preset", "preset '" + name + "' sets no " + flag);
}

bool PresetSet(const EtpNavArgs& e, const std::string& flag) {
  return e.preset_record.is_object() && e.preset_record.contains("set") &&
         e.preset_record["set"].contains(flag);
}

std::string EffectiveReselectAfter(const std::string& agent, const EtpNavArgs& e) {
  return IsCandidateAgent(agent) ? "stall" : e.reselect_after;
}

std::string PresetDirName(const std::string& name, const EtpNavArgs& e) {
  return e.preset == kDefaultPreset ? name : name + "-" + e.preset;
}

}  // namespace safevln::cli
