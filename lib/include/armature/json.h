// JSON and text-file helpers shared by every reader and writer: parsing with messages that name
// the file and field, typed fields, per-frame tracks, and writes that leave no half-written file.
//
// Every writer writes to a temporary file beside the target and renames it, so a failure leaves
// no half-written output.
#pragma once

#include "armature/types.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace armature {

using Json = nlohmann::ordered_json;

// The shortest text that reads back to the same double (CSV cells, messages).
std::string shortest_text(double v);

std::string read_text_file(const std::string& path);
// Every file the tool writes goes through here. A regular file (or none) is replaced whole or
// not at all: the text goes to a temporary beside it, named unpredictably and created
// exclusively (never through a planted link), synced, then renamed over it; on any error the
// temporary is removed, and temporaries that a killed writer left for the same target are
// removed at the next write. A link is followed and the file it names replaced. A device or a
// FIFO is written as it is (never replaced), "-" is standard output, a directory is an error.
// Throws Error naming the path.
void write_text_file_atomic(const std::string& path, const std::string& text);

// Each failure names `where` (file and path within it) and the field.
Json parse_json(const std::string& text, const std::string& source);
const Json& json_array(const Json& j, const char* key, const std::string& where);
template <typename T>
T json_field(const Json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": missing field \"" + key + "\"");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(where + "." + key + ": wrong type (" + j.at(key).type_name() + ")");
  }
}

// A per-frame track as JSON ([[x, y] per frame]), and back; reading checks that there are
// `frames` positions, naming `where`.key.
Json track_to_json(const std::vector<Eigen::Vector2d>& track);
std::vector<Eigen::Vector2d> json_track(const Json& j, const char* key, int frames, const std::string& where);

}  // namespace armature
