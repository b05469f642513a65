// read_mesh / write_mesh: dispatch by file extension to the format readers and writers.
#include "meshio/mesh_io.h"

#include "core/error.h"
#include "meshio/gltf_io.h"
#include "meshio/obj_io.h"
#include "meshio/off_io.h"
#include "meshio/ply_io.h"
#include "core/text_reader.h"

namespace boneless {

Mesh read_mesh(const std::filesystem::path& path) {
  const std::string ext = detail::to_lower(path.extension().string());
  if (ext == ".obj") return read_obj(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".off") return read_off(path);
  if (ext == ".gltf" || ext == ".glb") return read_gltf(path).mesh;
  throw InputError(path.string(), "", "unsupported mesh file extension '" + path.extension().string() +
                                          "' (use .obj, .ply, .off, .gltf or .glb)");
}

void write_mesh(const Mesh& mesh, const std::filesystem::path& path) {
  const std::string ext = detail::to_lower(path.extension().string());
  if (ext == ".obj") return write_obj(mesh, path);
  if (ext == ".ply") return write_ply(mesh, path);
  if (ext == ".gltf" || ext == ".glb") return write_gltf(mesh, path);
  throw InputError(path.string(), "", "cannot write mesh files with extension '" + path.extension().string() +
                                          "' (use .obj, .ply, .gltf or .glb)");
}

}  // namespace boneless
