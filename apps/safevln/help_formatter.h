// The --help layout of every command, set once on the root app (subcommands inherit it): a
// flag's names without CLI11's "{false}" default-flag marks, and an option's default only when
// it says something (no "=", "=[]" or "={}" for an empty value). Together with
// always_capture_default() on the root's option defaults, every option shows its default.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace safevln::cli {

class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* opt, bool is_positional) const override {
    if (is_positional) return opt->get_name(true, false);
    std::string names;
    for (const std::string& s : opt->get_snames()) names += (names.empty() ? "-" : ",-") + s;
    for (const std::string& l : opt->get_lnames()) names += (names.empty() ? "--" : ",--") + l;
    return names;
  }

  std::string make_option_opts(const CLI::Option* opt) const override {
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    if (opt->get_type_size() == 0) return "";  // a flag: its name says it all
    std::string out;
    if (!opt->get_type_name().empty()) out += " " + get_label(opt->get_type_name());
    const std::string d = opt->get_default_str();
    if (!d.empty() && d != "[]" && d != "{}" && d != "\"\"") out += "=" + d;
    if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) {
      out += " ...";
    } else if (opt->get_expected_min() > 1) {
      out += " x " + std::to_string(opt->get_expected());
    }
    if (opt->get_required()) out += " " + get_label("REQUIRED");
    return out;
  }
};

}  // namespace safevln::cli
