// libFuzzer target: the C3D reader on arbitrary bytes. Any input must either open (then every
// frame it reports must read) or throw boneless::InputError; anything else is a finding.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "mocap_io/c3d_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace boneless::mocap;
  try {
    C3dReader r(memory_source(std::vector<std::uint8_t>(data, data + size), "fuzz.c3d"));
    const C3dInfo& info = r.info();
    for (const auto& p : r.parameters()) (void)p.strings();
    C3dFrame f;
    const std::int64_t n = std::min<std::int64_t>(info.frames, 64);
    for (std::int64_t k = 0; k < n; ++k) r.read_frame(k, f);
    if (info.frames > 0) r.read_frame(info.frames - 1, f);
    for (std::uint32_t c = 0; c < info.analog_channels && c < f.analog_raw.size(); ++c) (void)r.analog_value(c, f.analog_raw[c]);
  } catch (const boneless::InputError&) {
  }
  return 0;
}
