// JSON and text-file helpers shared by every reader and writer.
#include "armature/json.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <system_error>

namespace armature {

std::string shortest_text(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

namespace {
// The whole file in a buffer that is not zeroed first.
std::pair<std::unique_ptr<char[]>, size_t> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw Error(path + ": cannot open for reading");
  const std::streamsize size = in.tellg();
  if (size < 0) throw Error(path + ": cannot tell its size");
  std::unique_ptr<char[]> buffer(new char[static_cast<size_t>(size) + 1]);
  in.seekg(0);
  if (!in.read(buffer.get(), size)) throw Error(path + ": read error");
  return {std::move(buffer), static_cast<size_t>(size)};
}

}  // namespace

std::string read_text_file(const std::string& path) {
  const auto [buffer, size] = read_file(path);
  return std::string(buffer.get(), size);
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

nlohmann::ordered_json parse_json(const std::string& text, const std::string& source) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(source + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw Error(source + ": expected a JSON object");
  return j;
}

const nlohmann::ordered_json& json_array(const nlohmann::ordered_json& j, const char* key,
                                         const std::string& where) {
  if (!j.contains(key) || !j.at(key).is_array()) {
    throw Error(where + ": \"" + key + "\" must be an array");
  }
  return j.at(key);
}

nlohmann::ordered_json track_to_json(const std::vector<Eigen::Vector2d>& track) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& p : track) out.push_back({p.x(), p.y()});
  return out;
}

std::vector<Eigen::Vector2d> json_track(const nlohmann::ordered_json& j, const char* key, int frames,
                                        const std::string& where) {
  const auto xys = json_field<std::vector<std::array<double, 2>>>(j, key, where);
  if (static_cast<int>(xys.size()) != frames) {
    throw Error(where + "." + key + ": expected " + std::to_string(frames) +
                " positions (one per frame), got " + std::to_string(xys.size()));
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(xys.size());
  for (const auto& xy : xys) out.emplace_back(xy[0], xy[1]);
  return out;
}

}  // namespace armature
