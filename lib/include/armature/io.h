// Reading and writing the file formats of DESIGN.md ("Files").
//
// Trajectories CSV: a header `frame,point,x,y`, then one row per observation; frame and point are
// integer ids ≥ 0, x and y pixels; rows in any order. Every point needs a row in every frame
// 0..F−1 (incomplete tracks are not supported yet). Blank lines and CRLF line ends are accepted.
//
// Model JSON: see model_to_json().
//
// Every reader throws Error naming the file, the line and what was expected; every writer
// writes to a temporary file beside the target and renames it, so a failure leaves no
// half-written output.
#pragma once

#include "armature/extract.h"
#include "armature/types.h"

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>

namespace armature {

// `source` names the text in messages (usually the file's path). Large texts are parsed by
// `threads` threads (0: every core); the result, and the error reported (the first in the
// file), do not depend on it.
Trajectories parse_trajectories_csv(std::string_view text, const std::string& source, int threads = 0);
Trajectories read_trajectories_csv(const std::string& path, int threads = 0);

std::string trajectories_to_csv(const Trajectories& tracks);
void write_trajectories_csv(const Trajectories& tracks, const std::string& path);

// `frames`, `points`, `objects`, `options`, `parts[{id, object, points, triangles}]`,
// `joints[{parts:[a,b], inaccuracy, local:{a:[x,y], b:[x,y]}, track:[[x,y]...]}]`, `tree[[parent,
// child]]`, `unassigned[...]` and, unless with_timings is false, `timings` in seconds (the only
// field that differs between two runs on the same input).
nlohmann::ordered_json model_to_json(const Model& model, bool with_timings = true);
void write_model_json(const Model& model, const std::string& path, bool with_timings = true);
// Reads what model_to_json() writes (timings optional); throws Error naming `source` and field.
Model parse_model_json(const std::string& text, const std::string& source);
Model read_model_json(const std::string& path);

std::string read_text_file(const std::string& path);

// JSON readers' helpers: each failure names `where` (file and path within it) and the field.
nlohmann::ordered_json parse_json(const std::string& text, const std::string& source);
const nlohmann::ordered_json& json_array(const nlohmann::ordered_json& j, const char* key,
                                         const std::string& where);
// A per-frame track as JSON ([[x, y] per frame]), and back; reading checks that there are
// `frames` positions, naming `where`.key.
nlohmann::ordered_json track_to_json(const std::vector<Eigen::Vector2d>& track);
std::vector<Eigen::Vector2d> json_track(const nlohmann::ordered_json& j, const char* key, int frames,
                                        const std::string& where);
template <typename T>
T json_field(const nlohmann::ordered_json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": missing field \"" + key + "\"");
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(where + "." + key + ": wrong type (" + j.at(key).type_name() + ")");
  }
}
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace armature
