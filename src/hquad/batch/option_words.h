#pragma once
// Remesh options given as JSON keys (a batch manifest line, the viewer's
// remesh request) to the command-line words `hquad remesh` parses: the one
// spelling of the option list is the CLI's, and JSON keys are its long names
// with '_' for '-' (target_vertices for --target-vertices).
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace hquad::batch {

/// One option of a job as command-line words: {"--target-vertices", "2000"},
/// or {"--conforming", ""} for a flag.
using OptionWord = std::pair<std::string, std::string>;

/// Which options a JSON object may set: long names without "--", and which
/// of them are flags (true/false values).
struct OptionNames {
  std::vector<std::string> options;
  std::vector<std::string> flags;
};

/// The word of `key` = `value`: numbers as JSON writes them ("5000",
/// "0.01"), strings as they are; a flag gives {"--name", ""} for true and
/// {"--name", "false"} for false (the option left out). Throws OptionError
/// prefixed with `where` for a key that is no option (adding `keys_hint`,
/// e.g. "(keys: ...)") or a value of the wrong type.
OptionWord json_option_word(const std::string& key, const nlohmann::json& value, const OptionNames& names,
                            const std::string& where, const std::string& keys_hint);

/// The option name of a JSON key: '_' replaced by '-'.
std::string option_name_of_key(const std::string& key);

}  // namespace hquad::batch
