// libFuzzer target: the marker-map JSON reader on arbitrary bytes. Any input must either parse into a valid
// result or throw boneless::InputError; a crash, a sanitizer report, another exception or a
// result that fails validation is a finding.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "meshio/marker_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const boneless::MarkerMap map = boneless::parse_marker_map(bytes, "fuzz.json", 1000);
    for (const auto& m : map.markers)
      if (m.file_vertex >= 1000 || m.name.empty()) __builtin_trap();
  } catch (const boneless::InputError&) {
  }
  return 0;
}
