// libFuzzer target: the OBJ reader on arbitrary bytes. Any input must either parse into a valid
// result or throw boneless::InputError; a crash, a sanitizer report, another exception or a
// result that fails validation is a finding.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "meshio/obj_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    boneless::MeshFileStats stats;
    const boneless::Mesh mesh = boneless::parse_obj(bytes, "fuzz.obj", {}, &stats);
    boneless::validate_mesh(mesh, "fuzz.obj");
    for (std::uint32_t f : stats.file_vertex_of)
      if (f >= stats.file_vertices) __builtin_trap();
  } catch (const boneless::InputError&) {
  }
  return 0;
}
