// JSON keys to the option words of the command line.
#include "hquad/batch/option_words.h"

#include <algorithm>

#include "hquad/errors.h"

namespace hquad::batch {

std::string option_name_of_key(const std::string& key) {
  std::string name = key;
  std::replace(name.begin(), name.end(), '_', '-');
  return name;
}

OptionWord json_option_word(const std::string& key, const nlohmann::json& value, const OptionNames& names,
                            const std::string& where, const std::string& keys_hint) {
  const std::string name = option_name_of_key(key);
  const auto has = [&name](const std::vector<std::string>& list) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  if (!has(names.options)) throw OptionError(where + ": unknown key '" + key + "' " + keys_hint);
  if (has(names.flags)) {
    if (!value.is_boolean()) throw OptionError(where + ": '" + key + "' is a flag: true or false");
    return {"--" + name, value.get<bool>() ? "" : "false"};
  }
  if (value.is_string()) return {"--" + name, value.get<std::string>()};
  if (value.is_number()) return {"--" + name, value.dump()};
  throw OptionError(where + ": '" + key + "' must be a string or a number");
}

}  // namespace hquad::batch
