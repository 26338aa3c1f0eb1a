// The Hopkins 155 .mat reader (matio underneath), on the bytes as a file. Accepted sequences must
// pass validate_trajectories and have one label per point, each a group below `groups`.
#include "armature/trajectories_io.h"
#include "fuzz.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace armature;

namespace {

// One file for the process in the temporary directory, rewritten for each input (matio reads
// only files) and removed when the process ends.
struct Scratch {
  std::string path = (std::filesystem::temp_directory_path() / "fuzz-input-XXXXXX.mat").string();
  Scratch() {
    const int fd = mkstemps(path.data(), 4);
    if (fd < 0) fuzz::fail("cannot create a scratch file like " + path);
    close(fd);
  }
  ~Scratch() { std::remove(path.c_str()); }
};
const std::string& scratch_path() {
  static const Scratch scratch;
  return scratch.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = scratch_path();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(data, 1, size, f) != size || std::fclose(f) != 0) fuzz::fail("cannot write " + path);
  HopkinsMat mat;
  if (!fuzz::accepts([&] { mat = read_hopkins_mat(path); }, {path})) return 0;
  validate_trajectories(mat.tracks, "accepted tracks");
  if (mat.labels.size() != static_cast<size_t>(mat.tracks.num_points()) || mat.groups < 1 ||
      std::any_of(mat.labels.begin(), mat.labels.end(), [&](int l) { return l < 0 || l >= mat.groups; })) {
    fuzz::fail("labels that are not one group per point below `groups`");
  }
  return 0;
}
