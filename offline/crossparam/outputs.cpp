// Files written by `boneless crossparam` (issue 16): the two vertex maps as JSON, the compatible
// meshes as OBJ. Everything is written atomically (core/atomic_file.h).
#include <cstdio>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "meshio/mesh_io.h"
#include "offline/crossparam/crossparam.h"

namespace boneless::crossparam {
namespace {

std::string map_json(const std::vector<SurfacePoint>& map) {
  std::string out = "{\"map\": [";
  char buf[96];
  for (std::size_t i = 0; i < map.size(); ++i) {
    const SurfacePoint& p = map[i];
    std::snprintf(buf, sizeof buf, "%s[%u, %.7g, %.7g, %.7g]", i ? ",\n" : "\n", p.triangle, double(p.w[0]),
                  double(p.w[1]), double(p.w[2]));
    out += buf;
  }
  out += "\n]}\n";
  return out;
}

}  // namespace

void write_outputs(const Result& result, const std::filesystem::path& outdir) {
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) throw InputError(outdir.string(), "", "cannot create output folder: " + ec.message());
  write_file_atomically(outdir / "a_to_b.json", map_json(result.a_to_b));
  write_file_atomically(outdir / "b_to_a.json", map_json(result.b_to_a));
  write_mesh(result.a_compatible, outdir / "a_compatible.obj");
  write_mesh(result.b_compatible, outdir / "b_compatible.obj");
}

}  // namespace boneless::crossparam
