// JSON and text-file helpers shared by every reader and writer: parsing with messages that name
// the file and field, typed fields, per-frame tracks, and writes that leave no half-written file.
//
// Every writer writes to a temporary file beside the target and renames it, so a failure leaves
// no half-written output.
#pragma once

#include "armature/types.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace armature {

using Json = nlohmann::ordered_json;

// The shortest text that reads back to the same double (CSV cells, messages).
std::string shortest_text(double v);
// A whole number's every digit, without exponent (2^64 is 18446744073709551616).
std::string whole_number_text(double v);

// The whole file; "-" is standard input, and a pipe or a device is read to its end. Throws
// Error naming the path.
std::string read_text_file(const std::string& path);
// Every file the tool writes goes through here. A regular file (or none) is replaced whole or
// not at all: the text goes to a temporary beside it, named unpredictably and created
// exclusively (never through a planted link), synced, then renamed over it; on any error the
// temporary is removed, and temporaries that a killed writer left for the same target are
// removed at the next write. A link is followed and the file it names replaced. A device or a
// FIFO is written as it is (never replaced), "-" is standard output, a directory is an error.
// Throws Error naming the path.
void write_text_file_atomic(const std::string& path, const std::string& text);

// The deepest nesting of arrays and objects parse_json() reads; deeper input is refused before
// it is parsed (nothing this tool reads nests beyond a few levels).
constexpr int kMaxJsonDepth = 64;

// Each failure names `where` (file and path within it) and the field. Refused: text that is
// not JSON, numbers beyond a double's range (1e999), nesting deeper than kMaxJsonDepth, and a
// top level that is not an object.
Json parse_json(const std::string& text, const std::string& source);
const Json& json_array(const Json& j, const char* key, const std::string& where);
namespace detail {
template <typename T>
struct is_vector : std::false_type {};
template <typename U>
struct is_vector<std::vector<U>> : std::true_type {};
template <typename T>
struct is_array : std::false_type {};
template <typename U, size_t N>
struct is_array<std::array<U, N>> : std::true_type {};
template <typename T>
struct is_optional : std::false_type {};
template <typename U>
struct is_optional<std::optional<U>> : std::true_type {};
}  // namespace detail

// A JSON value as T, checked: an integer must be a number with no fraction within T's range, a
// real a number, a string a string, arrays element by element (a std::array of exactly its
// size), a std::optional null or its value. Throws Error naming `where` and printing the value as given; nothing is truncated or
// wrapped.
template <typename T>
T json_value(const Json& v, const std::string& where) {
  auto wrong = [&](const std::string& expected) {
    std::string given = v.dump();
    if (given.size() > 60) given = given.substr(0, 57) + "...";
    return Error(where + ": expected " + expected + ", got " + given);
  };
  if constexpr (detail::is_optional<T>::value) {
    if (v.is_null()) return std::nullopt;
    return json_value<typename T::value_type>(v, where);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) throw wrong("true or false");
    return v.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    const std::string range = "an integer in [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                              std::to_string(std::numeric_limits<T>::max()) + "]";
    if (v.is_number_unsigned()) {
      const uint64_t u = v.get<uint64_t>();
      if (u > static_cast<uint64_t>(std::numeric_limits<T>::max())) throw wrong(range);
      return static_cast<T>(u);
    }
    if (v.is_number_integer()) {
      const int64_t i = v.get<int64_t>();
      if ((std::is_unsigned_v<T> && i < 0) ||
          (std::is_signed_v<T> && (i < static_cast<int64_t>(std::numeric_limits<T>::min()) ||
                                   i > static_cast<int64_t>(std::numeric_limits<T>::max())))) {
        throw wrong(range);
      }
      return static_cast<T>(i);
    }
    if (v.is_number_float()) {
      const double d = v.get<double>();
      // Exactly integral and within T (the bounds as doubles: max()+1 is a power of two).
      if (!(d == std::floor(d)) || d < static_cast<double>(std::numeric_limits<T>::min()) ||
          d >= 2.0 * static_cast<double>(std::numeric_limits<T>::max() / 2 + 1)) {
        throw wrong(range);
      }
      return static_cast<T>(d);
    }
    throw wrong(range);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!v.is_number()) throw wrong("a number");
    return v.get<T>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) throw wrong("a string");
    return v.get<std::string>();
  } else if constexpr (detail::is_vector<T>::value) {
    if (!v.is_array()) throw wrong("an array");
    T out;
    out.reserve(v.size());
    for (size_t k = 0; k < v.size(); ++k) {
      out.push_back(json_value<typename T::value_type>(v[k], where + "[" + std::to_string(k) + "]"));
    }
    return out;
  } else if constexpr (detail::is_array<T>::value) {
    T out{};
    if (!v.is_array() || v.size() != out.size()) throw wrong("an array of " + std::to_string(out.size()));
    for (size_t k = 0; k < out.size(); ++k) {
      out[k] = json_value<typename T::value_type>(v[k], where + "[" + std::to_string(k) + "]");
    }
    return out;
  } else {
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      throw wrong("another type");
    }
  }
}

template <typename T>
T json_field(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": missing field \"" + key + "\"");
  return json_value<T>(j.at(key), where + "." + key);
}

// A per-frame track as JSON ([[x, y] per frame], null where a position is not finite: a frame
// in which it is not seen), and back (null as NaN); reading checks that there are `frames`
// positions, naming `where`.key.
Json track_to_json(const std::vector<Eigen::Vector2d>& track);
std::vector<Eigen::Vector2d> json_track(const Json& j, const char* key, int frames, const std::string& where);

}  // namespace armature
