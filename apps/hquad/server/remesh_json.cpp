// Remesh options from JSON, through the CLI's option parser.
#include "remesh_json.h"

#include <algorithm>
#include <set>

#include "../remesh_options.h"
#include "hquad/errors.h"

namespace hquad_cli::server {

hquad::api::RemeshRequest remesh_request_from_json(const nlohmann::json& options) {
  if (!options.is_object()) throw hquad::OptionError("options: must be a JSON object");
  CLI::App app("options");
  RemeshOptionArgs args;
  const RemeshOptionSet set = add_remesh_options(&app, args);
  const hquad::batch::OptionNames names = option_names(set);
  static const std::set<std::string> refused = {"constraints", "field", "weld", "strict"};
  std::vector<std::string> words;
  for (const auto& [key, value] : options.items()) {
    const std::string name = hquad::batch::option_name_of_key(key);
    if (refused.count(name))
      throw hquad::OptionError("options: '" + key +
                               "' cannot be set here (constraints go in the request's \"constraints\"; weld and "
                               "strict are options of hquad serve)");
    const hquad::batch::OptionWord w = hquad::batch::json_option_word(
        key, value, names, "options", "(keys: the remesh options of hquad remesh with '_' for '-', e.g. target_vertices)");
    if (w.second == "false" && std::find(names.flags.begin(), names.flags.end(), name) != names.flags.end()) continue;
    words.push_back(w.first);
    if (!w.second.empty()) words.push_back(w.second);
  }
  std::reverse(words.begin(), words.end());  // CLI11 takes them last first
  try {
    app.parse(words);
  } catch (const CLI::ParseError& e) {
    throw hquad::OptionError(std::string("options: ") + e.what());
  }
  hquad::api::RemeshRequest request;
  try {
    request = remesh_request_of(args, set.spacing->count() > 0, set.target_vertices->count() > 0);
  } catch (const UsageError& e) {
    throw hquad::OptionError(std::string("options: ") + e.what());
  }
  if (request.values.size() > 1)
    throw hquad::OptionError("options: one value of spacing or target_vertices at a time, not a list");
  return request;
}

}  // namespace hquad_cli::server
