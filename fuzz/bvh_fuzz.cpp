// libFuzzer target: the BVH reader and forward kinematics on arbitrary bytes. Any input must
// either open (rows then parse or throw InputError naming the line) or throw InputError.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "mocap_io/bvh_kinematics.h"
#include "mocap_io/bvh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace boneless::mocap;
  try {
    BvhReader r(memory_source(std::vector<std::uint8_t>(data, data + size), "fuzz.bvh"));
    std::vector<double> values;
    std::vector<boneless::Vec3d> world;
    const std::int64_t n = std::min<std::int64_t>(r.info().frames, 32);
    for (std::int64_t k = 0; k < n; ++k) {
      try {
        r.read_channels(k, values);
        joint_world_positions(r.info(), values, world);
      } catch (const boneless::InputError&) {
      }
    }
  } catch (const boneless::InputError&) {
  }
  return 0;
}
