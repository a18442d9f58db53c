#ifndef TAGFLEET_METHOD_CONFIG_SCHEMA_H_
#define TAGFLEET_METHOD_CONFIG_SCHEMA_H_

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

// A configuration schema: every field of a configuration struct once, with its key (the JSON
// key, the name in "differs from the stored config" messages and in the set of flags given), its
// command-line flag, help (unit included) and check, and how it reads and writes. The JSON form,
// the differences, the merge of given fields and the flags all derive from the one table.
namespace tagfleet::method {

template <typename Config>
struct ConfigField {
  std::string key;
  std::string flag;  // "--theta-s"; empty: no single-value flag
  std::string help;
  CLI::Validator check;              // applied to the flag's text
  std::vector<std::string> choices;  // the names of an enumeration, else empty
  std::function<nlohmann::ordered_json(const Config&)> to_json;
  // Throws (nlohmann::json::exception, std::invalid_argument) on a value of the wrong form.
  std::function<void(const nlohmann::json&, Config&)> from_json;
  // Adds the flag `name` writing into `config` (which must outlive parsing).
  std::function<CLI::Option*(CLI::App&, const std::string& name, Config&)> add_flag;
  // The value as messages show it; empty: derived from to_json.
  std::function<std::string(const Config&)> text;
  // May be absent from a stored file (written before the field existed); the default then stays,
  // which must be what those files' writers did.
  bool optional_in_file = false;
};

template <typename Config>
using ConfigSchema = std::vector<ConfigField<Config>>;

// A JSON value as messages show it: strings bare, numbers in their shortest exact form.
std::string JsonText(const nlohmann::ordered_json& value);

template <typename Config>
std::string FieldText(const ConfigField<Config>& field, const Config& config) {
  return field.text ? field.text(config) : JsonText(field.to_json(config));
}

template <typename Config>
void WriteJsonFields(const ConfigSchema<Config>& schema, const Config& config,
                     nlohmann::ordered_json& out) {
  for (const auto& f : schema) out[f.key] = f.to_json(config);
}

// Every field must be present, except those optional in a file; throws like from_json.
template <typename Config>
void ReadJsonFields(const ConfigSchema<Config>& schema, const nlohmann::json& in, Config& config) {
  for (const auto& f : schema) {
    if (f.optional_in_file && !in.contains(f.key)) continue;
    f.from_json(in.at(f.key), config);
  }
}

// "theta_s: 0.5 (stored) vs 0.3 (given)" for every field that differs; empty if none does.
template <typename Config>
std::vector<std::string> FieldDifferences(const ConfigSchema<Config>& schema, const Config& stored,
                                          const Config& given) {
  std::vector<std::string> out;
  for (const auto& f : schema) {
    const std::string a = FieldText(f, stored), b = FieldText(f, given);
    if (a != b) out.push_back(f.key + ": " + a + " (stored) vs " + b + " (given)");
  }
  return out;
}

// `base` with the fields named in `keys` taken from `from`.
template <typename Config>
Config MergeFields(const ConfigSchema<Config>& schema, Config base, const Config& from,
                   const std::set<std::string>& keys) {
  for (const auto& f : schema)
    if (keys.count(f.key) != 0) f.from_json(f.to_json(from), base);
  return base;
}

// The flags of a schema as added to one command, by key.
struct AddedFlags {
  std::vector<std::pair<std::string, CLI::Option*>> options;
  // Keys of the flags given on the command line (after parsing).
  std::set<std::string> Given() const;
};

// Adds every field's flag writing into `config`; `renamed` maps a key to the flag a front end
// has always called it.
template <typename Config>
void AddFlags(CLI::App& app, const ConfigSchema<Config>& schema, Config& config, AddedFlags& added,
              const std::vector<std::pair<std::string, std::string>>& renamed = {}) {
  for (const auto& f : schema) {
    if (!f.add_flag || f.flag.empty()) continue;
    std::string name = f.flag;
    for (const auto& [key, flag] : renamed)
      if (key == f.key) name = flag;
    added.options.emplace_back(f.key, f.add_flag(app, name, config));
  }
}

// The value of `j` as a T, refusing (std::invalid_argument naming `key`) a JSON value of another
// type or out of T's range: nlohmann's get<int>() of 1e300 would be an undefined conversion.
template <typename T>
T JsonValue(const nlohmann::json& j, const std::string& key) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) throw std::invalid_argument(key + " must be true or false");
    return j.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!j.is_number_integer()) throw std::invalid_argument(key + " must be an integer");
    const bool in_range = j.is_number_unsigned() ? std::in_range<T>(j.get<uint64_t>())
                                                 : std::in_range<T>(j.get<int64_t>());
    if (!in_range) throw std::invalid_argument(key + " is out of range");
    return j.is_number_unsigned() ? static_cast<T>(j.get<uint64_t>())
                                  : static_cast<T>(j.get<int64_t>());
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) throw std::invalid_argument(key + " must be a number");
    return j.get<T>();
  } else {
    return j.get<T>();
  }
}

// Field makers; `ref` gives the member inside a configuration.
template <typename Config, typename T>
ConfigField<Config> ValueField(std::string key, std::string flag, std::string help,
                               T& (*ref)(Config&), CLI::Validator check = {}) {
  ConfigField<Config> f;
  f.key = std::move(key);
  f.flag = std::move(flag);
  f.help = std::move(help);
  f.check = check;
  f.to_json = [ref](const Config& c) {
    return nlohmann::ordered_json(ref(const_cast<Config&>(c)));
  };
  f.from_json = [ref, key = f.key](const nlohmann::json& j, Config& c) {
    ref(c) = JsonValue<T>(j, key);
  };
  f.add_flag = [ref, help = f.help, check](CLI::App& app, const std::string& name, Config& c) {
    return app.add_option(name, ref(c), help)->check(check)->capture_default_str();
  };
  return f;
}

// An enumeration stored and given by name: `name_of` and `parse` convert.
template <typename Config, typename E>
ConfigField<Config> EnumField(std::string key, std::string flag, std::string help,
                              E& (*ref)(Config&), std::vector<std::string> choices,
                              std::string (*name_of)(E), bool (*parse)(const std::string&, E*)) {
  ConfigField<Config> f;
  f.key = std::move(key);
  f.flag = std::move(flag);
  f.help = std::move(help);
  f.choices = std::move(choices);
  f.check = CLI::IsMember(f.choices);
  f.to_json = [ref, name_of](const Config& c) {
    return nlohmann::ordered_json(name_of(ref(const_cast<Config&>(c))));
  };
  f.from_json = [ref, parse, key = f.key](const nlohmann::json& j, Config& c) {
    const std::string name = j.get<std::string>();
    if (!parse(name, &ref(c))) throw std::invalid_argument("unknown " + key + " '" + name + "'");
  };
  f.add_flag = [ref, name_of, parse, help = f.help, check = f.check](
                   CLI::App& app, const std::string& name, Config& c) {
    return app
        .add_option_function<std::string>(
            name, [ref, parse, &c](const std::string& v) { parse(v, &ref(c)); }, help)
        ->check(check)
        ->default_str(name_of(ref(c)));
  };
  return f;
}

// Every field of `schema` as a field of `Outer`, reached through `inner`.
template <typename Outer, typename Inner>
ConfigSchema<Outer> NestedFields(const ConfigSchema<Inner>& schema, Inner& (*inner)(Outer&)) {
  ConfigSchema<Outer> out;
  for (const ConfigField<Inner>& f : schema) {
    ConfigField<Outer> g;
    g.key = f.key;
    g.flag = f.flag;
    g.help = f.help;
    g.check = f.check;
    g.choices = f.choices;
    g.optional_in_file = f.optional_in_file;
    g.to_json = [f, inner](const Outer& o) { return f.to_json(inner(const_cast<Outer&>(o))); };
    g.from_json = [f, inner](const nlohmann::json& j, Outer& o) { f.from_json(j, inner(o)); };
    if (f.add_flag)
      g.add_flag = [f, inner](CLI::App& app, const std::string& name, Outer& o) {
        return f.add_flag(app, name, inner(o));
      };
    if (f.text)
      g.text = [f, inner](const Outer& o) { return f.text(inner(const_cast<Outer&>(o))); };
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_CONFIG_SCHEMA_H_
