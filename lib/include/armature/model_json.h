// The model JSON (DESIGN.md "Files"): what extract() found, written by `armature extract` and
// read by `score` and `overlay`.
//
// `frames`, `points`, `objects`, `options` (settings_to_json of extract_settings(): every
// setting used, by key), `filter {length_noise, threshold}`, `parts[{id, object, points,
// triangles, seen}]`, `joints[{parts:[a,b], inaccuracy, local:{a:[x,y], b:[x,y]}, track:[[x,y]...],
// seen}]` (`seen`: [first, last] frame intervals; optional when read),
// `tree[[parent, child]]`, `unassigned[...]` and, unless with_timings is false, `timings` in
// seconds (the only field that differs between two runs on the same input).
#pragma once

#include "armature/extract.h"
#include "armature/json.h"

#include <string>

namespace armature {

Json model_to_json(const Model& model, bool with_timings = true);
void write_model_json(const Model& model, const std::string& path, bool with_timings = true);
// Reads what model_to_json() writes (timings optional; options optional, for the models of other
// programs, but complete when given); throws Error naming `source` and field.
Model parse_model_json(const std::string& text, const std::string& source);
Model read_model_json(const std::string& path);
// Throws Error, naming `model_source` and `tracks_source`, unless the model is one of `tracks`:
// their frames and number of points, and every point its parts and triangles name.
void check_model_fits(const Model& model, const Trajectories& tracks, const std::string& model_source,
                      const std::string& tracks_source);

}  // namespace armature
