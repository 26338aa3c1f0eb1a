// The Hopkins 155 folder: its sequences, each read by read_hopkins_mat().
#include "armature/eval/hopkins.h"

#include <algorithm>
#include <filesystem>

namespace armature::eval {

synth::Truth hopkins_truth(const HopkinsMat& mat, const std::string& name) {
  synth::Truth t;
  t.scene = name;
  t.frames = mat.tracks.num_frames;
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

}  // namespace armature::eval
