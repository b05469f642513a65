// OFF reader, ASCII and binary (see off_io.h).
#include "meshio/off_io.h"

#include <optional>

#include "core/byte_reader.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "meshio/triangulate.h"

namespace boneless {

namespace {

using detail::ByteCursor;
using detail::TextCursor;

struct Header {
  bool st = false, colour = false, normals = false;
};

// Parses "[ST][C][N]OFF"; nullopt when the keyword is not an OFF header.
std::optional<Header> parse_keyword(std::string_view kw) {
  Header h;
  if (kw.substr(0, 2) == "ST") {
    h.st = true;
    kw.remove_prefix(2);
  }
  if (kw.substr(0, 1) == "C") {
    h.colour = true;
    kw.remove_prefix(1);
  }
  if (kw.substr(0, 1) == "N") {
    h.normals = true;
    kw.remove_prefix(1);
  }
  if (kw != "OFF") return std::nullopt;
  return h;
}

std::string count_text(std::size_t done, std::size_t declared, const char* what) {
  return std::to_string(done) + " of " + std::to_string(declared) + " " + what + " declared in the header";
}

// Binary faces: count + indices [+ colour count (0) when `colour_word`]. Throws on any defect.
void read_binary_faces(ByteCursor& b, std::size_t nv, std::size_t nf, bool colour_word, Mesh& mesh,
                       MeshFileStats& stats) {
  std::vector<std::uint32_t> poly;
  detail::PolygonSink sink(stats);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t at = b.offset();
    if (b.remaining() < 4) b.fail("file ends after " + count_text(f, nf, "faces"));
    const std::int32_t n = b.read_unchecked<std::int32_t>();
    if (n < 3) b.fail_at(at, "face " + std::to_string(f) + " has " + std::to_string(n) + " corners; at least 3 are needed");
    if (std::size_t(n) > b.remaining() / 4)
      b.fail_at(at, "face " + std::to_string(f) + " declares " + std::to_string(n) +
                        " corners but the file ends first (after " + count_text(f, nf, "faces") + ")");
    poly.resize(std::size_t(n));
    for (std::int32_t k = 0; k < n; ++k) {
      const std::size_t iat = b.offset();
      const std::int32_t i = b.read_unchecked<std::int32_t>();
      if (i < 0 || std::size_t(i) >= nv)
        b.fail_at(iat, "face " + std::to_string(f) + " uses vertex " + std::to_string(i) + " but the file declares " +
                           std::to_string(nv) + " vertices");
      poly[std::size_t(k)] = std::uint32_t(i);
    }
    if (colour_word) {
      const std::int32_t nc = b.read<std::int32_t>("the colour count of a face");
      if (nc < 0 || nc > 4) b.fail("face " + std::to_string(f) + " has a colour of " + std::to_string(nc) + " components");
      b.skip(std::size_t(nc) * 4, "a face colour");
    }
    sink.add(mesh.positions, poly, mesh.triangles);
  }
}

Mesh parse_binary(std::string_view bytes, const std::string& name, std::size_t offset, const Header& h,
                  MeshFileStats& stats) {
  if (h.colour || h.normals || h.st)
    throw InputError(name, at_byte(0), "binary OFF with colours, normals or texture coordinates is not supported");
  const std::size_t left = bytes.size() > offset ? bytes.size() - offset : 0;
  auto plausible = [&](bool little) {
    ByteCursor t(bytes, name, offset, little);
    if (t.remaining() < 12) return false;
    std::int64_t nv = t.read_unchecked<std::int32_t>(), nf = t.read_unchecked<std::int32_t>();
    return nv >= 0 && nf >= 0 && std::uint64_t(nv) * 12 + std::uint64_t(nf) * 16 <= left - 12;
  };
  bool little = true;
  if (!plausible(true)) {
    if (plausible(false)) {
      little = false;
    } else {
      if (left < 12) throw InputError(name, at_byte(offset), "file ends inside the vertex/face/edge counts");
      ByteCursor t(bytes, name, offset, true);
      std::int32_t nv = t.read_unchecked<std::int32_t>(), nf = t.read_unchecked<std::int32_t>();
      throw InputError(name, at_byte(offset),
                       "header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                           " faces, which cannot fit in the " + std::to_string(left) + " bytes that follow");
    }
  }
  ByteCursor b(bytes, name, offset, little);
  const std::size_t nv = std::size_t(b.read_unchecked<std::int32_t>());
  const std::size_t nf = std::size_t(b.read_unchecked<std::int32_t>());
  b.read_unchecked<std::int32_t>();  // edge count: unused
  Mesh mesh;
  mesh.positions.resize(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    if (b.remaining() < 12) b.fail("file ends after " + count_text(i, nv, "vertices"));
    const std::size_t at = b.offset();
    for (int k = 0; k < 3; ++k) mesh.positions[i][k] = b.read_unchecked<float>();
    if (!mesh.positions[i].allFinite()) b.fail_at(at, "vertex " + std::to_string(i) + " is not finite (NaN or infinity)");
  }
  const std::size_t faces_at = b.offset();
  MeshFileStats face_stats = stats;
  try {
    read_binary_faces(b, nv, nf, false, mesh, face_stats);
    if (b.remaining() != 0) {
      // Perhaps the Geomview layout (a colour count after each face's indices).
      ByteCursor g(bytes, name, faces_at, little);
      Mesh alt;
      alt.positions = mesh.positions;
      MeshFileStats alt_stats = stats;
      try {
        read_binary_faces(g, nv, nf, true, alt, alt_stats);
        if (g.remaining() == 0) {
          stats = std::move(alt_stats);
          return alt;
        }
      } catch (const InputError&) {
      }
      face_stats.warnings.push_back(std::to_string(b.remaining()) + " bytes after the last face ignored");
    }
  } catch (const InputError&) {
    ByteCursor g(bytes, name, faces_at, little);
    Mesh alt;
    alt.positions = mesh.positions;
    MeshFileStats alt_stats = stats;
    bool ok = false;
    try {
      read_binary_faces(g, nv, nf, true, alt, alt_stats);
      ok = g.remaining() == 0;
    } catch (const InputError&) {
    }
    if (!ok) throw;
    stats = std::move(alt_stats);
    return alt;
  }
  stats = std::move(face_stats);
  return mesh;
}

}  // namespace

Mesh parse_off(std::string_view bytes, const std::string& name, MeshFileStats* stats_out) {
  MeshFileStats stats;
  TextCursor c(bytes, name);
  if (!c.skip_to_token()) throw InputError(name, at_line(1), "file is empty");
  const std::string_view kw = c.token(true);
  std::optional<Header> header = parse_keyword(kw);
  if (!header) {
    if (kw.find("OFF") != std::string_view::npos)
      c.fail("OFF variant '" + std::string(kw.substr(0, 16)) + "' is not supported (4OFF / nOFF)");
    c.fail("not an OFF file: it does not start with OFF, COFF, NOFF or STOFF");
  }
  const Header h = *header;
  if (!c.line_done()) {
    const std::string_view second = c.token(false);
    if (second == "BINARY") {
      c.next_line();
      Mesh mesh = parse_binary(bytes, name, c.offset(), h, stats);
      stats.set_identity_vertex_map(mesh.positions.size());
      validate_mesh(mesh, name);
      if (stats_out) *stats_out = std::move(stats);
      return mesh;
    }
    // Otherwise the counts follow on the header line ("OFF 8 6 12"): re-read from here.
    c = TextCursor(bytes, name, c.offset() - second.size(), c.line());
  }
  std::int64_t nv, nf, ne;
  if (!c.next_int(true, nv)) c.fail_expected("the vertex count");
  if (!c.next_int(true, nf)) c.fail_expected("the face count");
  if (!c.next_int(true, ne)) c.fail_expected("the edge count");
  if (nv < 0 || nf < 0) c.fail("negative vertex or face count in the header");
  const std::size_t left = bytes.size() - c.offset();
  // Each vertex takes at least "0 0 0\n", each face at least "3 0 1 2\n".
  if (nv >= 0xffffffffll || nf >= 0xffffffffll ||
      std::uint64_t(nv) * 6 + std::uint64_t(nf) * 8 > std::uint64_t(left) + 1)
    c.fail("header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
           " faces, which cannot fit in the " + std::to_string(left) + " bytes that follow");
  c.next_line();

  Mesh mesh;
  mesh.positions.resize(std::size_t(nv));
  if (h.normals) mesh.normals.resize(std::size_t(nv));
  if (h.st) mesh.uvs.resize(std::size_t(nv));
  std::vector<std::string_view> extra;
  for (std::int64_t i = 0; i < nv; ++i) {
    if (!c.skip_to_token()) c.fail("file ends after " + count_text(std::size_t(i), std::size_t(nv), "vertices"));
    Vec3f& p = mesh.positions[std::size_t(i)];
    for (int k = 0; k < 3; ++k)
      if (!c.next_float(false, p[k])) c.fail_expected(std::string(1, "xyz"[k]) + " of vertex " + std::to_string(i));
    if (h.normals) {
      Vec3f& n = mesh.normals[std::size_t(i)];
      for (int k = 0; k < 3; ++k)
        if (!c.next_float(false, n[k]))
          c.fail_expected(std::string("n") + "xyz"[k] + " of vertex " + std::to_string(i));
    }
    if (h.st) {
      extra.clear();
      while (!c.line_done()) extra.push_back(c.token(false));
      float s, t;
      if (extra.size() < 2 || !detail::parse_float(extra[extra.size() - 2], s) ||
          !detail::parse_float(extra.back(), t))
        c.fail("vertex " + std::to_string(i) + " lacks its texture coordinates s t");
      mesh.uvs[std::size_t(i)] = Vec2f(s, 1.0f - t);
    }
    c.next_line();  // colour (C), if any, is ignored
  }
  mesh.triangles.reserve(std::size_t(nf));
  std::vector<std::uint32_t> poly;
  detail::PolygonSink sink(stats);
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!c.skip_to_token()) c.fail("file ends after " + count_text(std::size_t(f), std::size_t(nf), "faces"));
    std::int64_t n;
    if (!c.next_int(false, n)) c.fail_expected("the corner count of face " + std::to_string(f));
    if (n < 3) c.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " corners; at least 3 are needed");
    if (std::uint64_t(n) > bytes.size() - c.offset())
      c.fail("face " + std::to_string(f) + " declares " + std::to_string(n) + " corners, more than the file can hold");
    poly.resize(std::size_t(n));
    for (std::int64_t k = 0; k < n; ++k) {
      std::int64_t idx;
      if (!c.next_int(false, idx)) c.fail_expected("corner " + std::to_string(k) + " of face " + std::to_string(f));
      if (idx < 0 || idx >= nv)
        c.fail("face " + std::to_string(f) + " uses vertex " + std::to_string(idx) + " but the file declares " +
               std::to_string(nv) + " vertices");
      poly[std::size_t(k)] = std::uint32_t(idx);
    }
    sink.add(mesh.positions, poly, mesh.triangles);
    c.next_line();  // face colour, if any, is ignored
  }
  sink.finish();
  if (c.skip_to_token()) stats.warnings.push_back("text after the last face (" + at_line(c.line()) + ") ignored");
  if (stats.degenerate_faces)
    stats.warnings.push_back(std::to_string(stats.degenerate_faces) + " faces with a repeated vertex dropped");
  stats.set_identity_vertex_map(std::size_t(nv));
  validate_mesh(mesh, name);
  if (stats_out) *stats_out = std::move(stats);
  return mesh;
}

Mesh read_off(const std::filesystem::path& path, MeshFileStats* stats) {
  const detail::FileBytes bytes(path);
  return parse_off(bytes.view(), path.string(), stats);
}

}  // namespace boneless
