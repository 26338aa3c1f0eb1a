// The trajectories CSV reader. Accepted tracks must pass validate_trajectories and read back
// bit for bit from the CSV the tool writes of them.
#include "armature/trajectories_io.h"
#include "fuzz.h"

#include <cstring>

using namespace armature;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = fuzz::text_of(data, size);
  Trajectories tracks;
  if (!fuzz::accepts([&] { tracks = parse_trajectories_csv(text, fuzz::kSource, 1); })) return 0;
  validate_trajectories(tracks, "accepted tracks");  // throws (a finding) if the reader let bad ones by
  const Trajectories again = parse_trajectories_csv(trajectories_to_csv(tracks), "written tracks", 1);
  if (again.num_frames != tracks.num_frames || again.point_ids != tracks.point_ids ||
      again.p_image.size() != tracks.p_image.size() ||
      std::memcmp(again.p_image.data(), tracks.p_image.data(), tracks.p_image.size() * sizeof(tracks.p_image[0])) != 0) {
    fuzz::fail("the tracks written do not read back the same");
  }
  return 0;
}
