// The type-independent part of the settings tables: checking, parsing and printing values.
#include "armature/settings.h"

#include <omp.h>

#include <charconv>
#include <cmath>
#include <limits>

namespace armature {
namespace {

std::string bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == M_PI) return "pi";
  if (v == std::floor(v) && std::abs(v) <= 0x1p64) return whole_number_text(v);
  return shortest_text(v);
}

std::string shown(const Json& value) {
  if (value.is_number_float()) return shortest_text(value.get<double>());
  return value.dump();
}

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

}  // namespace

static_assert(std::numeric_limits<long double>::digits >= 64, "Range::contains needs a 64-bit mantissa");

bool Range::contains(long double v) const {
  return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::text() const {
  return std::string(lo_open ? "(" : "[") + bound(lo) + ", " + bound(hi) + (hi_open ? ")" : "]");
}

namespace settings_detail {

std::string check(const std::string& key, SettingType type, const Range& range,
                  const std::vector<std::string>& choices, const Json& value) {
  switch (type) {
    case SettingType::kFlag:
      if (!value.is_boolean()) return key + ": expected true or false, got " + shown(value);
      return {};
    case SettingType::kChoice:
      if (!value.is_string()) return key + ": expected one of " + join(choices, ", ") + ", got " + shown(value);
      for (const std::string& c : choices) {
        if (value.get<std::string>() == c) return {};
      }
      return key + ": expected one of " + join(choices, ", ") + ", got " + shown(value);
    case SettingType::kInteger:
      if (!value.is_number_integer()) return key + ": expected an integer in " + range.text() + ", got " + shown(value);
      break;
    case SettingType::kReal:
      if (!value.is_number() || !std::isfinite(value.get<double>())) {
        return key + ": expected a finite number in " + range.text() + ", got " + shown(value);
      }
      break;
  }
  // An integer is compared exactly: a long double holds every 64-bit integer (x86-64's 80-bit
  // format), where a double would round 2^64 − 1 up to 2^64.
  const long double v = value.is_number_unsigned() ? static_cast<long double>(value.get<uint64_t>())
                      : value.is_number_integer()  ? static_cast<long double>(value.get<int64_t>())
                                                   : value.get<double>();
  if (!range.contains(v)) return key + ": must be in " + range.text() + ", got " + shown(value);
  return {};
}

Json parse_text(const std::string& where, const std::string& k, SettingType type, const std::string& text) {
  const std::string key = where + ": " + k;
  const char* begin = text.data();
  const char* end = begin + text.size();
  switch (type) {
    case SettingType::kFlag:
      if (text == "true" || text == "1") return true;
      if (text == "false" || text == "0") return false;
      throw Error(key + ": expected true or false, got '" + text + "'");
    case SettingType::kChoice:
      return text;
    case SettingType::kInteger: {
      long long v = 0;
      const auto [p, ec] = std::from_chars(begin, end, v);
      if (ec != std::errc() || p != end || text.empty()) {
        throw Error(key + ": expected an integer, got '" + text + "'");
      }
      return v;
    }
    case SettingType::kReal: {
      double v = 0;
      const auto [p, ec] = std::from_chars(begin, end, v);
      if (ec != std::errc() || p != end || text.empty()) {
        throw Error(key + ": expected a number, got '" + text + "'");
      }
      return v;
    }
  }
  return {};
}

std::string text(SettingType type, const Json& value) {
  switch (type) {
    case SettingType::kFlag:
      return value.get<bool>() ? "1" : "0";
    case SettingType::kChoice:
      return value.get<std::string>();
    case SettingType::kInteger:
      return std::to_string(value.get<long long>());
    case SettingType::kReal:
      return shortest_text(value.get<double>());
  }
  return {};
}

std::string describe(const std::string& help, SettingType type, const std::string& unit,
                     const Range& range, const std::vector<std::string>& choices) {
  switch (type) {
    case SettingType::kFlag:
      return help;
    case SettingType::kChoice:
      return help + "; one of " + join(choices, ", ");
    case SettingType::kInteger:
    case SettingType::kReal:
      return help + (unit.empty() ? "" : ", " + unit) + ", in " + range.text();
  }
  return help;
}

void unknown_key(const std::string& key, const std::vector<std::string>& keys, const std::string& where) {
  throw Error(where + ": unknown setting \"" + key + "\" (expected one of: " + join(keys, ", ") + ")");
}

}  // namespace settings_detail

int thread_count(int requested) { return requested > 0 ? requested : omp_get_num_procs(); }

}  // namespace armature
