// The Hopkins 155 folder: its sequences, each read by read_hopkins_mat().
#include "armature/eval/hopkins.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

namespace armature::eval {

synth::Truth hopkins_truth(const HopkinsMat& mat, const std::string& name) {
  synth::Truth t;
  t.scene = name;
  t.frames = mat.tracks.num_frames;
  t.joints_given = false;  // motion groups, not joints
  for (int g = 0; g < mat.groups; ++g) {
    synth::TruthPart part;
    part.id = part.object = g;
    part.name = "group " + std::to_string(g + 1);
    t.parts.push_back(part);
  }
  for (int i = 0; i < mat.tracks.num_points(); ++i) {
    t.points.push_back({mat.tracks.point_ids[i], synth::PointKind::kLink, mat.labels[i], mat.labels[i]});
  }
  return t;
}

synth::Truth read_truth(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".mat") {
    return hopkins_truth(read_hopkins_mat(path), std::filesystem::path(path).stem().string());
  }
  return synth::read_truth_json(path);
}

std::vector<HopkinsSequence> read_hopkins_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw Error(dir + ": not a directory");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory() && fs::exists(entry.path() / (name + "_truth.mat"))) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) throw Error(dir + ": no <name>/<name>_truth.mat sequences");
  std::vector<HopkinsSequence> out;
  for (const std::string& name : names) {
    HopkinsMat mat = read_hopkins_mat((fs::path(dir) / name / (name + "_truth.mat")).string());
    out.push_back({name, std::move(mat.tracks), std::move(mat.labels), mat.groups});
  }
  return out;
}

std::string hopkins_category(const std::string& name) {
  std::string base = name;
  const size_t g = base.rfind("_g");
  if (g != std::string::npos && g + 4 == base.size() && std::isdigit(static_cast<unsigned char>(base[g + 2])) &&
      std::isdigit(static_cast<unsigned char>(base[g + 3]))) {
    base.resize(g);
  }
  static const std::set<std::string> articulated = {"arm",       "articulated", "dancing", "head",
                                                    "kanatani3", "people1",     "people2", "two_cranes"};
  if (articulated.count(base)) return "articulated";
  if (base.rfind("cars", 0) == 0 || base.rfind("truck", 0) == 0 || base == "kanatani1" || base == "kanatani2") {
    return "traffic";
  }
  return "checkerboard";
}

}  // namespace armature::eval
