// src/scenario_file.hpp — the JSON scenario file of adrc-sim (nlohmann-json), driven by the key
// table adrc::sim::scenario_keys(). Not part of the installed library: the tool's own concern.
//
// File format: one JSON object; optional "name" (string) and "base" (a built-in paper run the
// scenario starts from; default: the library defaults, i.e. fig08 with CVODE), then groups of
// keys, e.g. {"base": "fig09_tracking_d0.01", "plant": {"d": 0.005}, "gains": {"kp2": 5000}}.
// Every error names the origin (file, or --set), the key, the value and the constraint;
// syntax errors give line and column; unknown keys suggest the nearest valid key.
#pragma once

#include <adrc/sim/scenario.hpp>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace adrc_cli {

using adrc::sim::Scenario;
using adrc::sim::ScenarioKey;
using adrc::sim::ScenarioValue;

inline std::string line_column(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return std::to_string(line) + ":" + std::to_string(col);
}

inline const ScenarioKey& lookup(const std::string& key, const std::string& origin) {
  if (const ScenarioKey* k = adrc::sim::find_scenario_key(key)) return *k;
  throw adrc::invalid_argument(origin + ": unknown key '" + key + "' (did you mean '" +
                               adrc::sim::nearest_scenario_key(key) + "'?)");
}

/// Sets one key from a JSON value, checking type and constraint.
inline void set_json(Scenario& s, const ScenarioKey& k, const nlohmann::json& v, const std::string& origin) {
  const std::string where = origin + ": " + k.key;
  auto type_error = [&](const char* want) {
    return adrc::invalid_argument(where + " = " + v.dump() + ": expected " + want);
  };
  ScenarioValue value;
  switch (k.type) {
    case ScenarioKey::Type::Number:
      if (!v.is_number()) throw type_error("a number");
      value = v.get<double>();
      break;
    case ScenarioKey::Type::Integer: {
      if (!v.is_number()) throw type_error("an integer");
      if (v.is_number_integer()) {
        if (v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(LONG_MAX))
          throw type_error("an integer in range");
        value = v.get<long>();
      } else {
        const double x = v.get<double>();
        if (x != std::floor(x) || std::abs(x) > 9e15) throw type_error("an integer");
        value = static_cast<long>(x);
      }
      break;
    }
    case ScenarioKey::Type::Boolean:
      if (!v.is_boolean()) throw type_error("true or false");
      value = v.get<bool>();
      break;
    case ScenarioKey::Type::Choice: {
      if (!v.is_string()) throw type_error(("one of " + k.type_name()).c_str());
      const std::string c = v.get<std::string>();
      bool ok = false;
      for (const auto& x : k.choices) ok = ok || x == c;
      if (!ok) throw type_error(("one of " + k.type_name()).c_str());
      value = c;
      break;
    }
  }
  try {
    k.check(value);
  } catch (const adrc::invalid_argument& e) {
    throw adrc::invalid_argument(origin + ": " + e.what());
  }
  adrc::sim::assign(s, k, value);
}

/// Parses a scenario from JSON text; origin names it in errors (usually the file name).
inline Scenario parse_scenario(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    const auto p = what.find("syntax error");
    throw adrc::invalid_argument(origin + ":" + line_column(text, e.byte == 0 ? 0 : e.byte - 1) +
                                 ": malformed JSON: " + (p == std::string::npos ? what : what.substr(p)));
  } catch (const nlohmann::json::exception& e) {
    // e.g. out_of_range 406 for a number like 1e9999 (found by tests/fuzz/fuzz_scenario).
    std::string what = e.what();
    const auto p = what.find("] ");
    throw adrc::invalid_argument(origin + ": malformed JSON: " +
                                 (p == std::string::npos ? what : what.substr(p + 2)));
  }
  if (!j.is_object()) throw adrc::invalid_argument(origin + ": a scenario file is one JSON object");
  Scenario s;
  if (j.contains("base")) {
    if (!j["base"].is_string()) throw adrc::invalid_argument(origin + ": base = " + j["base"].dump() + ": expected a paper run name");
    try {
      s = adrc::sim::paper_scenario(j["base"].get<std::string>());
    } catch (const adrc::invalid_argument& e) {
      throw adrc::invalid_argument(origin + ": base: " + e.what());
    }
  }
  for (const auto& [group, body] : j.items()) {
    if (group == "base") continue;
    if (group == "name") {
      if (!body.is_string() || body.get<std::string>().empty() ||
          body.get<std::string>().find_first_of("/\\") != std::string::npos)
        throw adrc::invalid_argument(origin + ": name = " + body.dump() +
                                     ": expected a non-empty string without '/' (it names the output files)");
      s.name = body.get<std::string>();
      continue;
    }
    if (!body.is_object()) {
      // A key given at the top level without its group: name the likely one.
      throw adrc::invalid_argument(origin + ": unknown key '" + group + "' (did you mean '" +
                                   adrc::sim::nearest_scenario_key(group) + "'?)");
    }
    for (const auto& [name, value] : body.items())
      set_json(s, lookup(group + "." + name, origin), value, origin);
  }
  try {
    s.validate();
  } catch (const adrc::invalid_argument& e) {
    throw adrc::invalid_argument(origin + ": " + e.what());
  }
  return s;
}

inline Scenario load_scenario_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw adrc::invalid_argument(path + ": cannot read the scenario file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw adrc::invalid_argument(path + ": cannot read the scenario file: " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw adrc::invalid_argument(path + ": cannot read the scenario file");
  return parse_scenario(ss.str(), path);
}

/// JSON text parsed, or `fallback` when it is not valid JSON.
inline nlohmann::json parse_or(const std::string& text, nlohmann::json fallback) {
  try {
    nlohmann::json v = nlohmann::json::parse(text, nullptr, false);
    return v.is_discarded() ? fallback : v;
  } catch (const nlohmann::json::exception&) {
    return fallback;
  }
}

/// Applies "key=value" (from --set); the value is parsed as JSON when it is one, else as a
/// bare string (so --set solver.kind=euler works without quotes).
inline void apply_override(Scenario& s, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw adrc::invalid_argument("--set " + assignment + ": expected key=value");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const std::string origin = "--set " + assignment;
  const ScenarioKey& k = lookup(key, "--set");
  nlohmann::json v;
  if (k.type == ScenarioKey::Type::Choice) {
    v = text;
  } else {
    // Numbers as the user typed them, including nan and inf, which JSON cannot hold.
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (!text.empty() && *end == '\0' && k.type != ScenarioKey::Type::Boolean) {
      if (k.type == ScenarioKey::Type::Number) {
        ScenarioValue value = x;
        try {
          k.check(value);
        } catch (const adrc::invalid_argument& e) {
          throw adrc::invalid_argument("--set: " + std::string(e.what()));
        }
        adrc::sim::assign(s, k, value);
        return;
      }
      v = parse_or(text, nlohmann::json(x));
    } else {
      v = parse_or(text, nlohmann::json(text));
    }
  }
  set_json(s, k, v, "--set");
}

/// The scenario as a JSON file that parse_scenario() reads back to the same scenario: its base
/// paper run, if any (so that the summary keeps the figure and the paper's claim), then every key
/// that takes effect with the scenario's solver, with its value (keys the solver would ignore
/// are left out, so the file never shows a setting that does nothing).
inline std::string scenario_json(const Scenario& s) {
  nlohmann::ordered_json j;
  j["name"] = s.name;
  if (!s.base.empty()) j["base"] = s.base;  // the paper run's figure and claim (every key follows)
  for (const ScenarioKey& k : adrc::sim::scenario_keys()) {
    const auto v = k.get(s);
    if (!v || !adrc::sim::key_applies(k, s)) continue;  // only keys that take effect
    const auto dot = k.key.find('.');
    auto& slot = j[k.key.substr(0, dot)][k.key.substr(dot + 1)];
    std::visit([&](const auto& x) { slot = x; }, *v);
  }
  return j.dump(2) + "\n";
}

inline std::string default_text(const ScenarioKey& k) {
  const Scenario d;
  const auto v = k.get(d);
  if (!v) return "= plant value";
  std::ostringstream os;
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          os << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, double>)
          os << adrc::detail::format_value(x);
        else
          os << x;
      },
      *v);
  return os.str();
}

/// The key reference of docs/cli.md, generated from the table.
inline std::string keys_markdown() {
  std::string out = "| key | type | unit | default | constraint | applies with | meaning |\n"
                    "|---|---|---|---|---|---|---|\n";
  auto cell = [](std::string t) {  // '|' separates choices but also markdown cells
    std::string o;
    for (char c : t) o += c == '|' ? std::string("\\|") : std::string(1, c);
    return o;
  };
  for (const ScenarioKey& k : adrc::sim::scenario_keys())
    out += "| `" + k.key + "` | " + cell(k.type_name()) + " | " + k.unit + " | " + default_text(k) +
           " | " + cell(k.constraint_text()) + " | " + (k.applies_to.empty() ? "any solver" : cell(k.applies_to)) +
           " | " + cell(k.help) + " |\n";
  return out;
}

}  // namespace adrc_cli
