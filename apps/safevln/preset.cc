#include "preset.h"

#include <functional>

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
  ThrowInput("", "--preset", "unknown preset '" + name + "' (expected paper or released)");
}

void AddPresetFlag(CLI::App* c, EtpNavArgs* e) {
  c->add_option("--preset", e->preset,
                "etpnav: paper (the paper's text: 2-D LiDAR at 1.0 m, delta 1e-4, re-selection "
                "after a stall) | released (the authors' released code: 0.24 m planar scan, "
                "median binning, unseen rows blocked, delta 1e-5, motion-based Tryout, one "
                "re-selection per decision after a trapped Tryout, tried ghosts consumed); "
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
