// Trajectories CSV and model JSON.
#include "armature/io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

namespace armature {
namespace {

constexpr std::string_view kHeader = "frame,point,x,y";

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

struct Row {
  int frame, point;
  double x, y;
  size_t line;
};

class RowParser {
 public:
  RowParser(const std::string& source, size_t line) : source_(source), line_(line) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(line_) + ": " + what);
  }

  int parse_id(std::string_view field, const char* name) const {
    field = trim(field);
    int value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec == std::errc::result_out_of_range) fail(std::string(name) + " id out of range: '" + std::string(field) + "'");
    if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
      fail(std::string(name) + " must be an integer id, got '" + std::string(field) + "'");
    }
    if (value < 0) fail(std::string(name) + " id must be ≥ 0, got " + std::to_string(value));
    return value;
  }

  double parse_coordinate(std::string_view field, const char* name) const {
    field = trim(field);
    double value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec != std::errc() || end != field.data() + field.size() || field.empty()) {
      fail(std::string(name) + " must be a number of pixels, got '" + std::string(field) + "'");
    }
    if (!std::isfinite(value)) {
      fail(std::string(name) + " must be finite, got '" + std::string(field) + "'");
    }
    return value;
  }

 private:
  const std::string& source_;
  size_t line_;
};

}  // namespace

Trajectories parse_trajectories_csv(std::string_view text, const std::string& source) {
  std::vector<Row> rows;
  size_t line = 0;
  bool header_seen = false;
  while (!text.empty()) {
    const size_t eol = text.find('\n');
    const std::string_view raw = text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    ++line;
    const std::string_view content = trim(raw);
    if (content.empty()) continue;
    RowParser parser(source, line);
    if (!header_seen) {
      std::string header;
      for (char c : content) {
        if (c != ' ' && c != '\t') header += c;
      }
      if (header != kHeader) {
        parser.fail("expected the header '" + std::string(kHeader) + "', got '" +
                    std::string(content) + "'");
      }
      header_seen = true;
      continue;
    }
    std::string_view fields[4];
    size_t count = 0;
    std::string_view rest = content;
    for (;;) {
      const size_t comma = rest.find(',');
      if (count < 4) fields[count] = rest.substr(0, comma);
      ++count;
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (count != 4) {
      parser.fail("expected 4 fields (frame,point,x,y), got " + std::to_string(count));
    }
    rows.push_back({parser.parse_id(fields[0], "frame"), parser.parse_id(fields[1], "point"),
                    parser.parse_coordinate(fields[2], "x"), parser.parse_coordinate(fields[3], "y"),
                    line});
  }
  if (!header_seen) throw Error(source + ": empty file; expected the header '" + std::string(kHeader) + "'");
  if (rows.empty()) throw Error(source + ": no observations after the header");

  Trajectories tracks;
  int max_frame = 0;
  for (const Row& r : rows) {
    max_frame = std::max(max_frame, r.frame);
    tracks.point_ids.push_back(r.point);
  }
  std::sort(tracks.point_ids.begin(), tracks.point_ids.end());
  tracks.point_ids.erase(std::unique(tracks.point_ids.begin(), tracks.point_ids.end()),
                         tracks.point_ids.end());
  tracks.num_frames = max_frame + 1;
  const size_t n = tracks.point_ids.size();
  const bool dense = tracks.point_ids.back() + 1 == static_cast<int>(n);
  auto index_of = [&](int id) {
    return dense ? id
                 : static_cast<int>(std::lower_bound(tracks.point_ids.begin(),
                                                     tracks.point_ids.end(), id) -
                                    tracks.point_ids.begin());
  };
  tracks.p_image.assign(n * tracks.num_frames, Eigen::Vector2d::Zero());
  std::vector<size_t> line_of(n * tracks.num_frames, 0);
  for (const Row& r : rows) {
    const size_t slot = static_cast<size_t>(r.frame) * n + index_of(r.point);
    if (line_of[slot] != 0) {
      throw Error(source + ":" + std::to_string(r.line) + ": point " + std::to_string(r.point) +
                  " at frame " + std::to_string(r.frame) + " was already given on line " +
                  std::to_string(line_of[slot]));
    }
    line_of[slot] = r.line;
    tracks.p_image[slot] = {r.x, r.y};
  }
  for (size_t slot = 0; slot < line_of.size(); ++slot) {
    if (line_of[slot] == 0) {
      throw Error(source + ": point " + std::to_string(tracks.point_ids[slot % n]) +
                  " has no row for frame " + std::to_string(slot / n) +
                  "; incomplete tracks are not supported: every point needs a row in every frame 0.." +
                  std::to_string(max_frame));
    }
  }
  validate_trajectories(tracks, source);
  return tracks;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return buffer.str();
}

Trajectories read_trajectories_csv(const std::string& path) {
  return parse_trajectories_csv(read_text_file(path), path);
}

std::string trajectories_to_csv(const Trajectories& tracks) {
  std::string out(kHeader);
  out += '\n';
  char buf[128];
  for (int t = 0; t < tracks.num_frames; ++t) {
    for (int i = 0; i < tracks.num_points(); ++i) {
      // to_chars without a precision writes the shortest text that reads back to the same double.
      char* p = buf;
      p = std::to_chars(p, buf + sizeof buf, t).ptr;
      *p++ = ',';
      p = std::to_chars(p, buf + sizeof buf, tracks.point_ids[i]).ptr;
      *p++ = ',';
      p = std::to_chars(p, buf + sizeof buf, tracks.at(t, i).x()).ptr;
      *p++ = ',';
      p = std::to_chars(p, buf + sizeof buf, tracks.at(t, i).y()).ptr;
      *p++ = '\n';
      out.append(buf, p);
    }
  }
  return out;
}

void write_trajectories_csv(const Trajectories& tracks, const std::string& path) {
  write_text_file_atomic(path, trajectories_to_csv(tracks));
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  const std::string temp = path + ".partial";
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::remove(temp.c_str());
      throw Error(path + ": write error");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw Error(path + ": cannot write: " + ec.message());
  }
}

namespace {

nlohmann::ordered_json xy(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

nlohmann::ordered_json options_to_json(const ExtractOptions& o) {
  nlohmann::ordered_json j;
  j["filter"]["max_length_variation"] = o.filter.max_length_variation;
  j["pyramid"]["criterion"] = to_string(o.pyramid.criterion);
  j["pyramid"]["alpha"] = o.pyramid.alpha;
  j["hypotheses"]["min_rotation"] = o.hypotheses.min_rotation;
  j["hypotheses"]["num_windows"] = o.hypotheses.num_windows;
  j["verify"]["max_inaccuracy"] = o.verify.max_inaccuracy;
  return j;
}

nlohmann::ordered_json model_to_json(const Model& model, bool with_timings) {
  nlohmann::ordered_json j;
  j["frames"] = model.frames;
  j["points"] = model.num_points;
  j["objects"] = model.num_objects;
  j["options"] = options_to_json(model.options);
  j["parts"] = nlohmann::ordered_json::array();
  for (const ModelPart& p : model.parts) {
    j["parts"].push_back(
        {{"id", p.id}, {"object", p.object}, {"points", p.points}, {"triangles", p.triangles}});
  }
  j["joints"] = nlohmann::ordered_json::array();
  for (const ModelJoint& joint : model.joints) {
    nlohmann::ordered_json track = nlohmann::ordered_json::array();
    for (const auto& p : joint.track) track.push_back(xy(p));
    j["joints"].push_back({{"parts", joint.parts},
                           {"inaccuracy", joint.inaccuracy},
                           {"local", {{"a", xy(joint.local_a)}, {"b", xy(joint.local_b)}}},
                           {"track", std::move(track)}});
  }
  j["tree"] = model.tree;
  if (model.tree.empty()) j["tree"] = nlohmann::ordered_json::array();
  j["unassigned"] = model.unassigned;
  if (with_timings) {
    const StageTimings& s = model.timings;
    j["timings"] = {{"triangulate", s.triangulate}, {"filter", s.filter},
                    {"orientation", s.orientation}, {"pyramid", s.pyramid},
                    {"parts", s.parts},             {"hypotheses", s.hypotheses},
                    {"verify", s.verify},           {"tree", s.tree},
                    {"total", s.total}};
  }
  return j;
}

void write_model_json(const Model& model, const std::string& path, bool with_timings) {
  write_text_file_atomic(path, model_to_json(model, with_timings).dump(1) + "\n");
}

}  // namespace armature
