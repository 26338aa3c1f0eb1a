// Settings described once: each options struct has one table of them, and the command-line
// flags, the model JSON's `options`, sweep method keys, sweep CSV columns, the gate's --set and
// validate() are all made from that table.
//
// A setting has one name, its key: `eps_r` in JSON, sweep configs, CSV columns and messages,
// `--eps-r` on the command line (underscores become dashes). Its value is carried as JSON: a
// number (real or integer), a boolean (a flag) or a string (one of a list of choices).
#pragma once

#include "armature/json.h"
#include "armature/types.h"

#include <functional>
#include <type_traits>
#include <string>
#include <vector>

namespace armature {

enum class SettingType { kReal, kInteger, kFlag, kChoice };

// The allowed values of a number setting: [lo, hi], either end open.
struct Range {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
  bool contains(long double v) const;  // exact for every 64-bit integer
  std::string text() const;  // "(0, inf)", "[1, 10000]"
};

template <typename Options>
struct Setting {
  std::string key;
  SettingType type = SettingType::kReal;
  std::string unit;  // "px", "rad", ...; empty for counts, flags and choices
  std::string help;  // what it means, one line
  Range range;                       // kReal, kInteger
  std::vector<std::string> choices;  // kChoice
  // false for how a result is computed rather than what it is (thread counts): such a setting
  // is no sweep key, no CSV column, and is left out of the model JSON.
  bool changes_result = true;
  std::function<Json(const Options&)> get;
  std::function<void(Options&, const Json&)> set;  // of a value that check_setting accepted

  std::string flag() const;  // "--eps-r"
};

template <typename Options>
using SettingsTable = std::vector<Setting<Options>>;

// A setting of a member `T Options::*` (double: real, int: integer, bool: flag).
template <typename Options, typename T>
Setting<Options> member_setting(std::string key, T Options::*member, std::string unit,
                                Range range, std::string help) {
  Setting<Options> s;
  s.key = std::move(key);
  s.unit = std::move(unit);
  s.help = std::move(help);
  s.range = range;
  if constexpr (std::is_same_v<T, bool>) {
    s.type = SettingType::kFlag;
  } else if constexpr (std::is_integral_v<T>) {
    s.type = SettingType::kInteger;
  } else {
    s.type = SettingType::kReal;
  }
  s.get = [member](const Options& o) { return Json(o.*member); };
  s.set = [member](Options& o, const Json& v) { o.*member = v.get<T>(); };
  return s;
}

// A setting of an enum member, named by `names` (index = the enum's value).
template <typename Options, typename E>
Setting<Options> choice_setting(std::string key, E Options::*member, std::vector<std::string> names,
                                std::string help) {
  Setting<Options> s;
  s.key = std::move(key);
  s.type = SettingType::kChoice;
  s.help = std::move(help);
  s.choices = names;
  s.get = [member, names](const Options& o) { return Json(names.at(static_cast<size_t>(o.*member))); };
  s.set = [member, names](Options& o, const Json& v) {
    for (size_t k = 0; k < names.size(); ++k) {
      if (names[k] == v.get<std::string>()) o.*member = static_cast<E>(k);
    }
  };
  return s;
}

// A setting of a string member that must be one of `names`.
template <typename Options>
Setting<Options> string_choice_setting(std::string key, std::string Options::*member,
                                       std::vector<std::string> names, std::string help) {
  Setting<Options> s;
  s.key = std::move(key);
  s.type = SettingType::kChoice;
  s.help = std::move(help);
  s.choices = std::move(names);
  s.get = [member](const Options& o) { return Json(o.*member); };
  s.set = [member](Options& o, const Json& v) { o.*member = v.get<std::string>(); };
  return s;
}

// The settings of a nested struct `Inner Outer::*`, as settings of Outer.
template <typename Outer, typename Inner>
SettingsTable<Outer> nested_settings(const SettingsTable<Inner>& inner, Inner Outer::*member) {
  SettingsTable<Outer> out;
  for (const Setting<Inner>& s : inner) {
    Setting<Outer> t;
    t.key = s.key;
    t.type = s.type;
    t.unit = s.unit;
    t.help = s.help;
    t.range = s.range;
    t.choices = s.choices;
    t.changes_result = s.changes_result;
    t.get = [get = s.get, member](const Outer& o) { return get(o.*member); };
    t.set = [set = s.set, member](Outer& o, const Json& v) { set(o.*member, v); };
    out.push_back(std::move(t));
  }
  return out;
}

// Type-independent halves of the generic functions below (settings.cc).
namespace settings_detail {
std::string check(const std::string& key, SettingType type, const Range& range,
                  const std::vector<std::string>& choices, const Json& value);
Json parse_text(const std::string& where, const std::string& key, SettingType type, const std::string& text);
std::string text(SettingType type, const Json& value);
std::string describe(const std::string& help, SettingType type, const std::string& unit,
                     const Range& range, const std::vector<std::string>& choices);
[[noreturn]] void unknown_key(const std::string& key, const std::vector<std::string>& keys,
                              const std::string& where);
}  // namespace settings_detail

// Empty when `value` is of the setting's type and in its range, else what is wrong, naming the
// key.
template <typename Options>
std::string check_setting(const Setting<Options>& s, const Json& value) {
  return settings_detail::check(s.key, s.type, s.range, s.choices, value);
}

// Empty when every setting of `o` is valid, else every violation, one per line.
template <typename Options>
std::string validate_settings(const SettingsTable<Options>& table, const Options& o) {
  std::string out;
  for (const Setting<Options>& s : table) {
    if (std::string e = check_setting(s, s.get(o)); !e.empty()) out += (out.empty() ? "" : "\n") + e;
  }
  return out;
}

template <typename Options>
const Setting<Options>* find_setting(const SettingsTable<Options>& table, const std::string& key) {
  for (const Setting<Options>& s : table) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

// The keys of the settings that change results, in table order.
template <typename Options>
std::vector<std::string> result_keys(const SettingsTable<Options>& table) {
  std::vector<std::string> keys;
  for (const Setting<Options>& s : table) {
    if (s.changes_result) keys.push_back(s.key);
  }
  return keys;
}

template <typename Options>
const Setting<Options>& known_setting(const SettingsTable<Options>& table, const std::string& key,
                                      const std::string& where) {
  if (const Setting<Options>* s = find_setting(table, key)) return *s;
  std::vector<std::string> keys;
  for (const Setting<Options>& s : table) keys.push_back(s.key);
  settings_detail::unknown_key(key, keys, where);
}

// Sets `key` to `value`; throws Error naming `where` and the key when the key is unknown or the
// value is bad.
template <typename Options>
void apply_setting(const SettingsTable<Options>& table, const std::string& key, const Json& value,
                   const std::string& where, Options* o) {
  const Setting<Options>* s = &known_setting(table, key, where);
  if (const std::string e = check_setting(*s, value); !e.empty()) throw Error(where + ": " + e);
  s->set(*o, value);
}

// The same from text (a flag's argument, --set KEY=VALUE): numbers as written, flags true/false.
template <typename Options>
void apply_setting_text(const SettingsTable<Options>& table, const std::string& key,
                        const std::string& text, const std::string& where, Options* o) {
  const Setting<Options>& s = known_setting(table, key, where);
  apply_setting(table, key, settings_detail::parse_text(where, key, s.type, text), where, o);
}

// {key: value} of every setting that changes results, in table order.
template <typename Options>
Json settings_to_json(const SettingsTable<Options>& table, const Options& o) {
  Json j = Json::object();
  for (const Setting<Options>& s : table) {
    if (s.changes_result) j[s.key] = s.get(o);
  }
  return j;
}

// Applies every key of the object `j` (unknown keys and bad values throw Error naming `where`).
// With `require_all`, every setting that changes results must be present.
template <typename Options>
void settings_from_json(const SettingsTable<Options>& table, const Json& j, const std::string& where,
                        bool require_all, Options* o) {
  if (!j.is_object()) throw Error(where + ": expected an object of settings");
  for (const auto& [key, value] : j.items()) apply_setting(table, key, value, where, o);
  if (!require_all) return;
  for (const std::string& key : result_keys(table)) {
    if (!j.contains(key)) throw Error(where + ": missing setting \"" + key + "\"");
  }
}

// The value as a CSV cell: numbers as the shortest text that reads back the same, flags 1/0.
template <typename Options>
std::string setting_text(const Setting<Options>& s, const Options& o) {
  return settings_detail::text(s.type, s.get(o));
}

// Help text: the setting's help, its unit and range or choices.
template <typename Options>
std::string describe_setting(const Setting<Options>& s) {
  return settings_detail::describe(s.help, s.type, s.unit, s.range, s.choices);
}

template <typename Options>
std::string Setting<Options>::flag() const {
  std::string f = "--" + key;
  for (char& c : f) c = c == '_' ? '-' : c;
  return f;
}

// Worker threads: 0 means every core; any other count is taken as it is.
int thread_count(int requested);

}  // namespace armature
