// libFuzzer target: the glTF / GLB reader on arbitrary bytes. Any input must either parse into a valid
// result or throw boneless::InputError; a crash, a sanitizer report, another exception or a
// result that fails validation is a finding.
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "meshio/gltf_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    // No folder: external buffers and images cannot be reached from a fuzz input.
    const boneless::GltfAsset asset = boneless::parse_gltf(bytes, "fuzz.glb", "/nonexistent-fuzz-folder");
    boneless::validate_mesh(asset.mesh, "fuzz.glb");
    for (int root : asset.scene_roots) (void)asset.world_matrix(root);
  } catch (const boneless::InputError&) {
  }
  return 0;
}
