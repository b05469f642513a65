// libFuzzer target: the PLY reader (ASCII and binary) on arbitrary bytes. Any input must either parse into a valid
// result or throw boneless::InputError; a crash, a sanitizer report, another exception or a
// result that fails validation is a finding.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "meshio/ply_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    boneless::MeshFileStats stats;
    const boneless::Mesh mesh = boneless::parse_ply(bytes, "fuzz.ply", &stats);
    boneless::validate_mesh(mesh, "fuzz.ply");
  } catch (const boneless::InputError&) {
  }
  return 0;
}
