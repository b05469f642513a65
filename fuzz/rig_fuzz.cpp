// libFuzzer target: the rig file reader on arbitrary bytes. Any input must either parse into a valid
// result or throw boneless::InputError; a crash, a sanitizer report, another exception or a
// result that fails validation is a finding.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "solver/rig_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const boneless::solver::Rig rig = boneless::solver::parse_rig(bytes, "fuzz.rig");
    boneless::validate_mesh(rig.mesh, "fuzz.rig");
    if (rig.file_to_welded.size() != rig.mesh.vertex_count()) __builtin_trap();
  } catch (const boneless::InputError&) {
  }
  return 0;
}
