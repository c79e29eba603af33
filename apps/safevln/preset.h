// `--preset paper|released|cspace`: named sets of the Safe-VLN flags of the agents (eval, viz,
// demo, experiments). `paper` is the paper's text and the defaults; `released` is the authors'
// released code (references.md section 12); `cspace` is the paper's agent with the
// configuration-space mask that cuts W-C. A flag given on the command line overrides its
// preset value; the run's metadata records the preset, the values it set and the flags that
// overrode it.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval_args.h"

namespace safevln::cli {

inline constexpr const char* kDefaultPreset = "paper";

// One value of a preset: the flag it stands for and its text as on the command line.
struct PresetValue {
  std::string flag;
  std::string value;
};

// The values of preset `name`; throws InputError("--preset") for an unknown name.
std::vector<PresetValue> PresetValues(const std::string& name);

// The text of `flag`'s value in preset `name`.
std::string PresetFlagValue(const std::string& name, const std::string& flag);

// Adds --preset (into e->preset) to `c`.
void AddPresetFlag(CLI::App* c, EtpNavArgs* e);

// Sets in `e` every value of e->preset whose flag `c` does not have or was not given, and
// records what it did in e->preset_record ({"preset", "set": {flag: value}, "overridden":
// [flag]}). Call it first in the command's callback.
void ApplyPreset(const CLI::App* c, EtpNavArgs* e);

// Whether ApplyPreset set `flag` from the preset (rather than the user giving it).
bool PresetSet(const EtpNavArgs& e, const std::string& flag);

// --reselect-after as `agent` runs it: cwp and gridmm re-select after a stall whatever a preset
// says (the released code's trapped trigger is ETPNav's).
std::string EffectiveReselectAfter(const std::string& agent, const EtpNavArgs& e);

// `name` for a default output directory: itself under the default preset, else name-<preset>.
std::string PresetDirName(const std::string& name, const EtpNavArgs& e);

}  // namespace safevln::cli
