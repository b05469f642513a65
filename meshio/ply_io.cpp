// PLY reader (ascii and binary, either byte order) and binary little-endian writer
// (see ply_io.h).
#include "meshio/ply_io.h"

#include <optional>

#include "core/atomic_file.h"
#include "core/byte_reader.h"
#include "core/error.h"
#include "core/text_reader.h"
#include "meshio/triangulate.h"

namespace boneless {

namespace {

using detail::ByteCursor;
using detail::TextCursor;

enum class Type : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };

std::size_t type_size(Type t) {
  switch (t) {
    case Type::I8: case Type::U8: return 1;
    case Type::I16: case Type::U16: return 2;
    case Type::I32: case Type::U32: case Type::F32: return 4;
    case Type::F64: return 8;
  }
  return 0;
}

bool is_integer(Type t) { return t != Type::F32 && t != Type::F64; }

std::optional<Type> parse_type(std::string_view s) {
  if (s == "char" || s == "int8") return Type::I8;
  if (s == "uchar" || s == "uint8") return Type::U8;
  if (s == "short" || s == "int16") return Type::I16;
  if (s == "ushort" || s == "uint16") return Type::U16;
  if (s == "int" || s == "int32") return Type::I32;
  if (s == "uint" || s == "uint32") return Type::U32;
  if (s == "float" || s == "float32") return Type::F32;
  if (s == "double" || s == "float64") return Type::F64;
  return std::nullopt;
}

struct Property {
  std::string name;
  bool list = false;
  Type type = Type::F32;        // value type (list: index type)
  Type count_type = Type::U8;   // list only
};

struct Element {
  std::string name;
  std::int64_t line = 0;  // of its header line
  std::uint64_t count = 0;
  std::vector<Property> props;
};

enum class Format { Ascii, BinaryLittle, BinaryBig };

std::string item_text(const Element& e, std::uint64_t i, const Property& p) {
  return "property '" + p.name + "' of " + e.name + " " + std::to_string(i);
}

std::string count_text(std::uint64_t done, const Element& e) {
  return std::to_string(done) + " of " + std::to_string(e.count) + " " + e.name + " elements declared in the header";
}

// Body readers: one value at a time, every read checked.
struct AsciiSource {
  TextCursor c;
  bool at_end() { return !c.skip_to_token(); }
  double scalar(Type, const Element& e, std::uint64_t i, const Property& p) {
    std::string_view tok = c.token(true);
    double v;
    if (tok.empty()) c.fail("file ends where " + item_text(e, i, p) + " was expected (after " + count_text(i, e) + ")");
    if (!detail::parse_double(tok, v))
      c.fail(item_text(e, i, p) + " is not a number: '" + std::string(tok.substr(0, 40)) + "'");
    return v;
  }
  std::int64_t integer(Type, const Element& e, std::uint64_t i, const Property& p, const char* part) {
    std::string_view tok = c.token(true);
    std::int64_t v;
    if (tok.empty())
      c.fail("file ends where the " + std::string(part) + " of " + item_text(e, i, p) + " was expected (after " +
             count_text(i, e) + ")");
    if (!detail::parse_int(tok, v))
      c.fail("the " + std::string(part) + " of " + item_text(e, i, p) + " is not an integer: '" +
             std::string(tok.substr(0, 40)) + "'");
    return v;
  }
  std::size_t remaining_estimate() const { return 0; }
  [[noreturn]] void fail(const std::string& reason) const { c.fail(reason); }
};

struct BinarySource {
  ByteCursor b;
  bool at_end() const { return b.remaining() == 0; }
  [[noreturn]] [[gnu::noinline]] void fail_truncated(const Element& e, std::uint64_t i, const Property& p) const {
    b.fail("file ends inside " + item_text(e, i, p) + " (after " + count_text(i, e) + ")");
  }
  template <class T>
  T get(const Element& e, std::uint64_t i, const Property& p) {
    if (b.remaining() < sizeof(T)) [[unlikely]]
      fail_truncated(e, i, p);
    return b.read_unchecked<T>();
  }
  double scalar(Type t, const Element& e, std::uint64_t i, const Property& p) {
    switch (t) {
      case Type::I8: return get<std::int8_t>(e, i, p);
      case Type::U8: return get<std::uint8_t>(e, i, p);
      case Type::I16: return get<std::int16_t>(e, i, p);
      case Type::U16: return get<std::uint16_t>(e, i, p);
      case Type::I32: return get<std::int32_t>(e, i, p);
      case Type::U32: return get<std::uint32_t>(e, i, p);
      case Type::F32: return get<float>(e, i, p);
      case Type::F64: return get<double>(e, i, p);
    }
    return 0;
  }
  std::int64_t integer(Type t, const Element& e, std::uint64_t i, const Property& p, const char*) {
    switch (t) {
      case Type::I8: return get<std::int8_t>(e, i, p);
      case Type::U8: return get<std::uint8_t>(e, i, p);
      case Type::I16: return get<std::int16_t>(e, i, p);
      case Type::U16: return get<std::uint16_t>(e, i, p);
      case Type::I32: return get<std::int32_t>(e, i, p);
      case Type::U32: return get<std::uint32_t>(e, i, p);
      case Type::F32: return std::int64_t(get<float>(e, i, p));
      case Type::F64: return std::int64_t(get<double>(e, i, p));
    }
    return 0;
  }
  [[noreturn]] void fail(const std::string& reason) const { b.fail(reason); }
};

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;
  std::int64_t body_line = 1;
  std::int64_t end_header_line = 1;
};

Header parse_header(std::string_view bytes, const std::string& name) {
  Header h;
  TextCursor c(bytes, name);
  if (c.token(false) != "ply") c.fail("not a PLY file: it does not start with 'ply'");
  c.next_line();
  bool have_format = false;
  for (;;) {
    if (c.at_end()) c.fail("file ends inside the header (no end_header line)");
    if (c.line_done() && c.token(false).empty()) {
      c.next_line();
      continue;
    }
    const std::string_view kw = c.token(false);
    if (kw == "end_header") {
      h.end_header_line = c.line();
      c.next_line();
      break;
    }
    if (kw == "format") {
      const std::string_view f = c.token(false);
      if (f == "ascii") h.format = Format::Ascii;
      else if (f == "binary_little_endian") h.format = Format::BinaryLittle;
      else if (f == "binary_big_endian") h.format = Format::BinaryBig;
      else c.fail("PLY format '" + std::string(f) + "' unknown (ascii, binary_little_endian, binary_big_endian)");
      have_format = true;
    } else if (kw == "comment" || kw == "obj_info") {
      // ignored
    } else if (kw == "element") {
      Element e;
      e.line = c.line();
      e.name = std::string(c.token(false));
      std::int64_t n;
      if (e.name.empty() || !c.next_int(false, n)) c.fail_expected("the count of element '" + e.name + "'");
      if (n < 0) c.fail("element '" + e.name + "' has a negative count");
      e.count = std::uint64_t(n);
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) c.fail("property before any element");
      Property p;
      std::string_view t = c.token(false);
      if (t == "list") {
        p.list = true;
        std::string_view ct = c.token(false), it = c.token(false);
        auto cty = parse_type(ct), ity = parse_type(it);
        if (!cty) c.fail("PLY property type '" + std::string(ct) + "' unknown");
        if (!ity) c.fail("PLY property type '" + std::string(it) + "' unknown");
        if (!is_integer(*cty)) c.fail("PLY list count type '" + std::string(ct) + "' is not an integer type");
        p.count_type = *cty;
        p.type = *ity;
      } else {
        auto ty = parse_type(t);
        if (!ty) c.fail("PLY property type '" + std::string(t) + "' unknown");
        p.type = *ty;
      }
      p.name = std::string(c.token(false));
      if (p.name.empty()) c.fail("property without a name");
      h.elements.back().props.push_back(std::move(p));
    } else {
      c.fail("unknown PLY header line '" + std::string(kw.substr(0, 40)) + "'");
    }
    c.next_line();
  }
  if (!have_format) c.fail("PLY header has no format line");
  h.body_offset = c.offset();
  h.body_line = c.line();
  return h;
}

int find_prop(const Element& e, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (std::size_t i = 0; i < e.props.size(); ++i)
      if (!e.props[i].list && e.props[i].name == n) return int(i);
  return -1;
}

template <class Src>
Mesh read_body(Src& src, const Header& h, const std::string& name, MeshFileStats& stats) {
  Mesh mesh;
  std::uint64_t nv = 0;
  const Element* vertex_el = nullptr;
  for (const Element& e : h.elements)
    if (e.name == "vertex") {
      vertex_el = &e;
      nv = e.count;
    }
  if (!vertex_el) throw InputError(name, at_line(h.end_header_line), "PLY file has no vertex element");
  int ix = find_prop(*vertex_el, {"x"}), iy = find_prop(*vertex_el, {"y"}), iz = find_prop(*vertex_el, {"z"});
  if (ix < 0 || iy < 0 || iz < 0)
    throw InputError(name, at_line(vertex_el->line), "PLY vertex element lacks x, y or z");
  int inx = find_prop(*vertex_el, {"nx"}), iny = find_prop(*vertex_el, {"ny"}), inz = find_prop(*vertex_el, {"nz"});
  int iu = find_prop(*vertex_el, {"u", "s", "texture_u", "texture_s"});
  int iv = find_prop(*vertex_el, {"v", "t", "texture_v", "texture_t"});
  const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
  const bool uvs = iu >= 0 && iv >= 0;

  std::vector<std::uint32_t> corners, face_start{0};
  std::vector<double> values;
  std::vector<std::uint32_t> poly;
  detail::PolygonSink sink(stats);
  // Faces after the vertices (the usual order) are triangulated as they are read; faces
  // before them are buffered until the positions are known.
  bool vertices_read = false;
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == vertex_el;
    const bool is_face = e.name == "face";
    int list_prop = -1;
    if (is_face) {
      for (std::size_t i = 0; i < e.props.size(); ++i)
        if (e.props[i].list && (e.props[i].name == "vertex_indices" || e.props[i].name == "vertex_index"))
          list_prop = int(i);
      if (list_prop < 0) throw InputError(name, at_line(e.line), "PLY face element has no vertex_indices list");
    }
    if (is_face) {
      if (vertices_read) {
        mesh.triangles.reserve(std::size_t(e.count));
      } else {
        corners.reserve(std::size_t(e.count) * 3);
        face_start.reserve(std::size_t(e.count) + 1);
      }
    }
    if (is_vertex) {
      mesh.positions.resize(std::size_t(e.count));
      if (normals) mesh.normals.resize(std::size_t(e.count));
      if (uvs) mesh.uvs.resize(std::size_t(e.count));
    }
    values.resize(e.props.size());
    for (std::uint64_t i = 0; i < e.count; ++i) {
      if (src.at_end()) src.fail("file ends after " + count_text(i, e));
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& p = e.props[k];
        if (!p.list) {
          values[k] = src.scalar(p.type, e, i, p);
          continue;
        }
        const std::int64_t n = src.integer(p.count_type, e, i, p, "length");
        if (n < 0) src.fail("negative list length in " + item_text(e, i, p));
        const bool take = int(k) == list_prop;
        if (take) {
          if (n < 3) src.fail("face " + std::to_string(i) + " has " + std::to_string(n) + " corners; at least 3 are needed");
          poly.clear();
        }
        for (std::int64_t j = 0; j < n; ++j) {
          if (take) {
            const std::int64_t idx = src.integer(p.type, e, i, p, "index");
            if (idx < 0 || std::uint64_t(idx) >= nv)
              src.fail("face " + std::to_string(i) + " uses vertex " + std::to_string(idx) + " but the file declares " +
                       std::to_string(nv) + " vertices");
            poly.push_back(std::uint32_t(idx));
          } else {
            src.scalar(p.type, e, i, p);
          }
        }
        if (take) {
          if (vertices_read) {
            sink.add(mesh.positions, poly, mesh.triangles);
          } else {
            corners.insert(corners.end(), poly.begin(), poly.end());
            face_start.push_back(std::uint32_t(corners.size()));
          }
        }
      }
      if (is_vertex) {
        const std::size_t v = std::size_t(i);
        mesh.positions[v] = Vec3f(float(values[std::size_t(ix)]), float(values[std::size_t(iy)]), float(values[std::size_t(iz)]));
        if (!mesh.positions[v].allFinite()) src.fail("vertex " + std::to_string(i) + " has a position that is not finite");
        if (normals)
          mesh.normals[v] = Vec3f(float(values[std::size_t(inx)]), float(values[std::size_t(iny)]), float(values[std::size_t(inz)]));
        if (uvs) mesh.uvs[v] = Vec2f(float(values[std::size_t(iu)]), 1.0f - float(values[std::size_t(iv)]));
      }
    }
    if (is_vertex) vertices_read = true;
  }
  const std::size_t nf = face_start.size() - 1;
  for (std::size_t f = 0; f < nf; ++f) {
    poly.assign(corners.begin() + face_start[f], corners.begin() + face_start[f + 1]);
    sink.add(mesh.positions, poly, mesh.triangles);
  }
  sink.finish();
  return mesh;
}

// Rejects headers whose counts cannot fit in the bytes after the header, before anything
// is allocated.
void check_sizes(const Header& h, std::size_t body_bytes, const std::string& name) {
  long double need = 0;
  for (const Element& e : h.elements) {
    long double per = 0;
    for (const Property& p : e.props) {
      if (h.format == Format::Ascii) per += 2;  // a digit and a separator
      else per += static_cast<long double>(p.list ? type_size(p.count_type) : type_size(p.type));
    }
    need += per * static_cast<long double>(e.count);
    if (e.count > 0xfffffff0ull || need > static_cast<long double>(body_bytes) + 1)
      throw InputError(name, at_line(e.line), "header declares " + std::to_string(e.count) + " " + e.name +
                                     " elements, which cannot fit in the " + std::to_string(body_bytes) +
                                     " bytes after the header");
  }
}

}  // namespace

Mesh parse_ply(std::string_view bytes, const std::string& name, MeshFileStats* stats_out) {
  const Header h = parse_header(bytes, name);
  check_sizes(h, bytes.size() - h.body_offset, name);
  MeshFileStats stats;
  Mesh mesh;
  if (h.format == Format::Ascii) {
    AsciiSource src{TextCursor(bytes, name, h.body_offset, h.body_line)};
    mesh = read_body(src, h, name, stats);
    if (src.c.skip_to_token()) stats.warnings.push_back("text after the last element (" + at_line(src.c.line()) + ") ignored");
  } else {
    BinarySource src{ByteCursor(bytes, name, h.body_offset, h.format == Format::BinaryLittle)};
    mesh = read_body(src, h, name, stats);
    if (src.b.remaining()) stats.warnings.push_back(std::to_string(src.b.remaining()) + " bytes after the last element ignored");
  }
  if (stats.degenerate_faces)
    stats.warnings.push_back(std::to_string(stats.degenerate_faces) + " faces with a repeated vertex dropped");
  stats.set_identity_vertex_map(mesh.positions.size());
  validate_mesh(mesh, name);
  if (stats_out) *stats_out = std::move(stats);
  return mesh;
}

Mesh read_ply(const std::filesystem::path& path, MeshFileStats* stats) {
  const detail::FileBytes bytes(path);
  return parse_ply(bytes.view(), path.string(), stats);
}

void write_ply(const Mesh& mesh, const std::filesystem::path& path) {
  validate_mesh(mesh, path.string());
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by boneless\n";
  out += "element vertex " + std::to_string(mesh.positions.size()) + "\n";
  out += "property float x\nproperty float y\nproperty float z\n";
  if (mesh.has_normals()) out += "property float nx\nproperty float ny\nproperty float nz\n";
  if (mesh.has_uvs()) out += "property float u\nproperty float v\n";
  out += "element face " + std::to_string(mesh.triangles.size()) + "\n";
  out += "property list uchar uint vertex_indices\nend_header\n";
  auto put = [&](auto value) {
    char raw[sizeof value];
    std::memcpy(raw, &value, sizeof value);
    if constexpr (std::endian::native == std::endian::big)
      for (std::size_t i = 0; i < sizeof value / 2; ++i) std::swap(raw[i], raw[sizeof value - 1 - i]);
    out.append(raw, sizeof value);
  };
  out.reserve(out.size() + mesh.positions.size() * 32 + mesh.triangles.size() * 13);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int k = 0; k < 3; ++k) put(mesh.positions[v][k]);
    if (mesh.has_normals())
      for (int k = 0; k < 3; ++k) put(mesh.normals[v][k]);
    if (mesh.has_uvs()) {
      put(mesh.uvs[v].x());
      put(1.0f - mesh.uvs[v].y());
    }
  }
  for (const Tri& t : mesh.triangles) {
    put(std::uint8_t(3));
    for (std::uint32_t i : t) put(i);
  }
  write_file_atomically(path, out);
}

}  // namespace boneless
