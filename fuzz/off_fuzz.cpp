// libFuzzer target: the OFF reader on arbitrary bytes. Any input must either parse into a valid
// result or throw boneless::InputError; a crash, a sanitizer report, another exception or a
// result that fails validation is a finding.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "meshio/off_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    boneless::MeshFileStats stats;
    const boneless::Mesh mesh = boneless::parse_off(bytes, "fuzz.off", &stats);
    boneless::validate_mesh(mesh, "fuzz.off");
  } catch (const boneless::InputError&) {
  }
  return 0;
}
