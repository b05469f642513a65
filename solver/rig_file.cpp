// Rig file writer and validating reader (format in rig_file.h).
#include "solver/rig_file.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace boneless::solver {

static_assert(std::endian::native == std::endian::little, "the rig writer assumes a little-endian host");

namespace {

constexpr char kMagic[8] = {'B', 'N', 'L', 'S', 'R', 'I', 'G', '\0'};
constexpr std::size_t kHeaderSize = 32;

constexpr std::uint32_t tag(const char (&s)[5]) {
  return std::uint32_t(std::uint8_t(s[0])) | std::uint32_t(std::uint8_t(s[1])) << 8 |
         std::uint32_t(std::uint8_t(s[2])) << 16 | std::uint32_t(std::uint8_t(s[3])) << 24;
}
constexpr std::uint32_t kTagMesh = tag("MESH"), kTagWeld = tag("WELD"), kTagMark = tag("MARK"),
                        kTagHier = tag("HIER"), kTagImage = tag("IMAG"), kTagAlign = tag("ALGN");
constexpr std::uint32_t kSectionTags[6] = {kTagMesh, kTagWeld, kTagMark, kTagHier, kTagImage, kTagAlign};

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const char* p = reinterpret_cast<const char*>(&v);
    out_.append(p, sizeof(T));
  }
  template <class T>
  void put_array(const T* data, std::size_t n) {
    out_.append(reinterpret_cast<const char*>(data), n * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(std::string_view bytes, std::size_t base, const std::string& file) : b_(bytes), base_(base), file_(file) {}
  [[noreturn]] void fail(const std::string& reason) const { throw InputError(file_, at_byte(base_ + pos_), reason); }
  void need(std::size_t n, const char* what) const {
    if (n > b_.size() - pos_) fail(std::string("truncated ") + what);
  }
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  void get_array(std::vector<T>& out, std::size_t n, const char* what) {
    if (n > (b_.size() - pos_) / sizeof(T)) fail(std::string("truncated ") + what);
    out.resize(n);
    if (n) std::memcpy(out.data(), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  std::string get_string(const char* what) {
    const std::uint32_t n = get<std::uint32_t>(what);
    need(n, what);
    std::string s(b_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  bool done() const { return pos_ == b_.size(); }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view b_;
  std::size_t base_, pos_ = 0;
  const std::string& file_;
};

void write_set(Writer& w, const EncodedSet& s) {
  const std::uint32_t n = static_cast<std::uint32_t>(s.size());
  w.put(n);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(s.ring.size()));
  w.put_array(s.vertices.data(), n);
  for (EncodingKind k : s.kinds) w.put<std::uint8_t>(std::uint8_t(k));
  for (std::uint32_t k = 0; k < n; ++k) w.put<std::uint16_t>(static_cast<std::uint16_t>(s.valence(k)));
  w.put_array(s.ring.data(), s.ring.size());
  for (std::uint32_t k = 0; k < n; ++k)
    if (s.kinds[k] == EncodingKind::kInterior) w.put_array(s.weights.data() + s.offsets[k], s.valence(k));
  for (std::uint32_t k = 0; k < n; ++k) {
    if (s.kinds[k] == EncodingKind::kInterior) w.put<float>(s.coef[k].x());
    if (s.kinds[k] == EncodingKind::kBoundary) w.put_array(s.coef[k].data(), 3);
  }
}

void read_set(Reader& r, EncodedSet& s) {
  const std::uint32_t n = r.get<std::uint32_t>("encoding count");
  const std::uint32_t total = r.get<std::uint32_t>("ring size");
  r.get_array(s.vertices, n, "encoded vertices");
  std::vector<std::uint8_t> kinds;
  r.get_array(kinds, n, "encoding kinds");
  std::vector<std::uint16_t> valences;
  r.get_array(valences, n, "valences");
  s.kinds.resize(n);
  s.offsets.assign(n + 1, 0);
  std::uint64_t sum = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (kinds[k] > 2) r.fail("unknown encoding kind " + std::to_string(kinds[k]));
    s.kinds[k] = EncodingKind(kinds[k]);
    if (s.kinds[k] == EncodingKind::kNone ? valences[k] != 0 : valences[k] < 3)
      r.fail("encoding " + std::to_string(k) + " has an invalid valence");
    sum += valences[k];
    s.offsets[k + 1] = static_cast<std::uint32_t>(sum);
  }
  if (sum != total) r.fail("valences do not add up to the ring size");
  r.get_array(s.ring, total, "rings");
  s.weights.assign(total, 0.0f);
  s.coef.assign(n, Vec3f::Zero());
  std::vector<float> tmp;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (s.kinds[k] != EncodingKind::kInterior) continue;
    r.get_array(tmp, valences[k], "weights");
    std::copy(tmp.begin(), tmp.end(), s.weights.begin() + s.offsets[k]);
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    if (s.kinds[k] == EncodingKind::kInterior) s.coef[k].x() = r.get<float>("offsets");
    if (s.kinds[k] == EncodingKind::kBoundary) {
      r.get_array(tmp, 3, "offsets");
      s.coef[k] = Vec3f(tmp[0], tmp[1], tmp[2]);
    }
  }
  for (float w : s.weights)
    if (!std::isfinite(w)) r.fail("non-finite weight");
  for (const Vec3f& c : s.coef)
    if (!c.allFinite()) r.fail("non-finite offset");
}

std::string section_mesh(const Rig& rig) {
  Writer w;
  const Mesh& m = rig.mesh;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.vertex_count()));
  w.put<std::uint32_t>(static_cast<std::uint32_t>(m.triangle_count()));
  w.put<std::uint8_t>(m.has_normals());
  w.put<std::uint8_t>(m.has_uvs());
  w.put<std::uint16_t>(0);
  for (const Vec3f& p : m.positions) w.put_array(p.data(), 3);
  for (const Tri& t : m.triangles) w.put_array(t.data(), 3);
  for (const Vec3f& p : m.normals) w.put_array(p.data(), 3);
  for (const Vec2f& p : m.uvs) w.put_array(p.data(), 2);
  w.put_string(m.base_color_texture);
  return std::move(w.bytes());
}

std::string section_weld(const Rig& rig) {
  Writer w;
  bool identity = true;
  for (std::uint32_t i = 0; i < rig.file_to_welded.size(); ++i) identity &= rig.file_to_welded[i] == i;
  w.put<std::uint8_t>(identity);
  if (!identity) w.put_array(rig.file_to_welded.data(), rig.file_to_welded.size());
  return std::move(w.bytes());
}

std::string section_markers(const Rig& rig) {
  Writer w;
  w.put<std::uint32_t>(static_cast<std::uint32_t>(rig.marker_count()));
  for (std::size_t k = 0; k < rig.marker_count(); ++k) {
    w.put_string(rig.markers[k].name);
    w.put<std::uint32_t>(rig.markers[k].file_vertex);
  }
  return std::move(w.bytes());
}

// ALGN: u8 has-up, i8 axis, i8 sign; u8 has-frame, i64 frame.
std::string section_align(const Rig& rig) {
  Writer w;
  w.put<std::uint8_t>(rig.mesh_up.has_value());
  w.put<std::int8_t>(std::int8_t(rig.mesh_up ? rig.mesh_up->axis : 0));
  w.put<std::int8_t>(std::int8_t(rig.mesh_up ? rig.mesh_up->sign : 0));
  w.put<std::uint8_t>(rig.align_frame.has_value());
  w.put<std::int64_t>(rig.align_frame.value_or(0));
  return std::move(w.bytes());
}

std::string section_image(const Rig& rig) {
  Writer w;
  const std::vector<std::uint8_t>& im = rig.mesh.base_color_image;
  BONELESS_ASSERT(im.size() <= 0xffffffffu, "embedded image over 4 GiB");
  w.put<std::uint32_t>(static_cast<std::uint32_t>(im.size()));
  w.put_array(im.data(), im.size());
  return std::move(w.bytes());
}

std::string section_hierarchy(const Rig& rig) {
  Writer w;
  const Hierarchy& h = rig.hierarchy;
  w.put<std::uint32_t>(h.vertex_count);
  w.put<double>(rig.opt_fraction);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(h.levels.size()));
  w.put<std::uint32_t>(h.opt_level);
  for (const EncodedSet& s : h.levels) write_set(w, s);
  write_set(w, h.opt);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(h.base.size()));
  w.put_array(h.base.data(), h.base.size());
  return std::move(w.bytes());
}

void read_mesh_section(Reader& r, Rig& rig) {
  Mesh& m = rig.mesh;
  const std::uint32_t nv = r.get<std::uint32_t>("vertex count");
  const std::uint32_t nt = r.get<std::uint32_t>("triangle count");
  const std::uint8_t has_n = r.get<std::uint8_t>("flags"), has_uv = r.get<std::uint8_t>("flags");
  r.get<std::uint16_t>("flags");
  if (nv == 0 || nt == 0) r.fail("empty mesh");
  if (has_n > 1 || has_uv > 1) r.fail("bad attribute flags");
  std::vector<float> f;
  r.get_array(f, std::size_t(nv) * 3, "positions");
  m.positions.resize(nv);
  for (std::uint32_t i = 0; i < nv; ++i) m.positions[i] = Vec3f(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  std::vector<std::uint32_t> t;
  r.get_array(t, std::size_t(nt) * 3, "triangles");
  m.triangles.resize(nt);
  for (std::uint32_t i = 0; i < nt; ++i) {
    m.triangles[i] = Tri{t[3 * i], t[3 * i + 1], t[3 * i + 2]};
    const Tri& tri = m.triangles[i];
    if (tri[0] >= nv || tri[1] >= nv || tri[2] >= nv) r.fail("triangle " + std::to_string(i) + " out of range");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
      r.fail("triangle " + std::to_string(i) + " repeats a vertex");
  }
  if (has_n) {
    r.get_array(f, std::size_t(nv) * 3, "normals");
    m.normals.resize(nv);
    for (std::uint32_t i = 0; i < nv; ++i) m.normals[i] = Vec3f(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
  }
  if (has_uv) {
    r.get_array(f, std::size_t(nv) * 2, "uvs");
    m.uvs.resize(nv);
    for (std::uint32_t i = 0; i < nv; ++i) m.uvs[i] = Vec2f(f[2 * i], f[2 * i + 1]);
  }
  m.base_color_texture = r.get_string("texture path");
  for (const Vec3f& p : m.positions)
    if (!p.allFinite()) r.fail("non-finite vertex position");
}

void read_weld_section(Reader& r, Rig& rig) {
  const std::size_t nv = rig.mesh.vertex_count();
  const std::uint8_t identity = r.get<std::uint8_t>("weld flag");
  if (identity > 1) r.fail("bad weld flag");
  if (identity) {
    rig.file_to_welded.resize(nv);
    for (std::uint32_t i = 0; i < nv; ++i) rig.file_to_welded[i] = i;
    return;
  }
  r.get_array(rig.file_to_welded, nv, "weld map");
  // The welded ids are any numbering 0..count-1 (the bake orders them spatially), every id used,
  // and only vertices at the same position share one.
  std::vector<std::uint32_t> first(nv, kInvalidIndex);
  std::uint32_t count = 0;
  for (std::uint32_t i = 0; i < nv; ++i) {
    const std::uint32_t w = rig.file_to_welded[i];
    if (w >= nv) r.fail("weld map entry " + std::to_string(i) + " out of range");
    count = std::max(count, w + 1);
    if (first[w] == kInvalidIndex)
      first[w] = i;
    else if (rig.mesh.positions[first[w]] != rig.mesh.positions[i])
      r.fail("weld map merges vertices at different positions");
  }
  for (std::uint32_t w = 0; w < count; ++w)
    if (first[w] == kInvalidIndex) r.fail("weld map skips welded vertex " + std::to_string(w));
}

void read_marker_section(Reader& r, Rig& rig) {
  const std::uint32_t n = r.get<std::uint32_t>("marker count");
  std::set<std::string> names;
  std::set<std::uint32_t> welded;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::string name = r.get_string("marker name");
    const std::uint32_t v = r.get<std::uint32_t>("marker vertex");
    if (name.empty() || !names.insert(name).second) r.fail("empty or repeated marker name");
    if (v >= rig.mesh.vertex_count()) r.fail("marker vertex out of range");
    if (!welded.insert(rig.file_to_welded[v]).second) r.fail("two markers on one vertex");
    rig.markers.push_back({std::move(name), v});
  }
}

void read_align_section(Reader& r, Rig& rig) {
  const auto has_up = r.get<std::uint8_t>("up flag");
  const auto axis = r.get<std::int8_t>("up axis");
  const auto sign = r.get<std::int8_t>("up sign");
  const auto has_frame = r.get<std::uint8_t>("alignment flag");
  const auto frame = r.get<std::int64_t>("alignment frame");
  if (has_up > 1 || has_frame > 1) r.fail("bad alignment flags");
  if (has_up) {
    if (axis < 0 || axis > 2 || (sign != 1 && sign != -1)) r.fail("bad up axis");
    rig.mesh_up = SignedAxis{axis, sign};
  } else if (axis != 0 || sign != 0) {
    r.fail("bad up axis");
  }
  if (has_frame) {
    if (frame < 0) r.fail("negative alignment frame");
    rig.align_frame = frame;
  } else if (frame != 0) {
    r.fail("bad alignment frame");
  }
}

void read_image_section(Reader& r, Rig& rig) {
  const std::uint32_t n = r.get<std::uint32_t>("embedded image size");
  r.get_array(rig.mesh.base_color_image, n, "embedded image");
  if (n > 0 && rig.mesh.base_color_texture.empty())
    r.fail("embedded image of " + std::to_string(n) + " bytes but the mesh names no base-colour texture");
}

void read_hierarchy_section(Reader& r, Rig& rig) {
  Hierarchy& h = rig.hierarchy;
  h.vertex_count = r.get<std::uint32_t>("vertex count");
  if (h.vertex_count != rig.welded_positions.size()) r.fail("hierarchy vertex count differs from the welded mesh");
  rig.opt_fraction = r.get<double>("optimisation fraction");
  if (!(rig.opt_fraction >= 0.0 && rig.opt_fraction <= 1.0)) r.fail("bad optimisation fraction");
  const std::uint32_t nl = r.get<std::uint32_t>("level count");
  h.opt_level = r.get<std::uint32_t>("optimisation level");
  if (nl > h.vertex_count || h.opt_level > nl) r.fail("bad level count");
  h.levels.resize(nl);
  for (EncodedSet& s : h.levels) read_set(r, s);
  read_set(r, h.opt);
  const std::uint32_t nb = r.get<std::uint32_t>("base count");
  r.get_array(h.base, nb, "base vertices");
  for (const MarkerBinding& m : rig.markers) h.markers.push_back(rig.file_to_welded[m.file_vertex]);

  // Every vertex is placed exactly once, from vertices placed before it (decode order).
  const std::uint32_t n = h.vertex_count;
  std::vector<std::uint8_t> placed(n, 0);
  for (std::uint32_t v : h.base) {
    if (v >= n || placed[v]) r.fail("bad base vertex");
    placed[v] = 1;
  }
  for (std::uint32_t m : h.markers)
    if (!placed[m]) r.fail("a marker is not a base vertex");
  auto check_set = [&](const EncodedSet& s, bool place) {
    for (std::size_t k = 0; k < s.size(); ++k) {
      const std::uint32_t v = s.vertices[k];
      if (v >= n) r.fail("encoded vertex out of range");
      if (place && (placed[v] || s.kinds[k] == EncodingKind::kNone)) r.fail("vertex placed twice or not encoded");
      for (std::uint32_t o = s.offsets[k]; o < s.offsets[k + 1]; ++o)
        if (s.ring[o] >= n || !placed[s.ring[o]] || s.ring[o] == v) r.fail("ring uses a vertex not yet placed");
    }
    if (place)
      for (std::uint32_t v : s.vertices) placed[v] = 1;
  };
  for (std::uint32_t l = nl; l-- > 0;) {
    if (l < h.opt_level) break;
    check_set(h.levels[l], true);
  }
  std::size_t placed_count = 0;
  for (std::uint8_t p : placed) placed_count += p;
  if (placed_count != h.opt.size()) r.fail("optimisation level does not match the hierarchy");
  std::vector<std::uint8_t> in_opt(n, 0);
  for (std::uint32_t v : h.opt.vertices) {
    if (v >= n || !placed[v] || in_opt[v]) r.fail("optimisation level does not match the hierarchy");
    in_opt[v] = 1;
  }
  check_set(h.opt, false);
  for (std::uint32_t l = h.opt_level; l-- > 0;) check_set(h.levels[l], true);
  for (std::uint8_t p : placed)
    if (!p) r.fail("a vertex is never placed");
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) c = table[(c ^ std::uint8_t(ch)) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string serialize_rig(const Rig& rig) {
  const std::array<std::pair<std::uint32_t, std::string>, 6> sections = {{{kTagMesh, section_mesh(rig)},
                                                                          {kTagWeld, section_weld(rig)},
                                                                          {kTagMark, section_markers(rig)},
                                                                          {kTagHier, section_hierarchy(rig)},
                                                                          {kTagImage, section_image(rig)},
                                                                          {kTagAlign, section_align(rig)}}};
  std::uint64_t total = kHeaderSize;
  for (const auto& s : sections) total += 16 + s.second.size();
  Writer w;
  w.put_array(kMagic, 8);
  w.put<std::uint32_t>(kRigFileVersion);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(sections.size()));
  w.put<std::uint64_t>(total);
  w.put<std::uint32_t>(crc32(std::string_view(w.bytes()).substr(0, 24)));
  w.put<std::uint32_t>(0);
  for (const auto& [t, payload] : sections) {
    w.put<std::uint32_t>(t);
    w.put<std::uint32_t>(crc32(payload));
    w.put<std::uint64_t>(payload.size());
    w.bytes().append(payload);
  }
  return std::move(w.bytes());
}

Rig parse_rig(std::string_view bytes, const std::string& file) {
  Reader head(bytes, 0, file);
  if (bytes.size() < kHeaderSize) head.fail("truncated header (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMagic, 8) != 0) head.fail("not a boneless rig file (bad magic)");
  std::uint32_t version, count, crc;
  std::uint64_t total;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&count, bytes.data() + 12, 4);
  std::memcpy(&total, bytes.data() + 16, 8);
  std::memcpy(&crc, bytes.data() + 24, 4);
  if (crc != crc32(bytes.substr(0, 24))) throw InputError(file, at_byte(24), "header checksum mismatch");
  std::uint32_t reserved;
  std::memcpy(&reserved, bytes.data() + 28, 4);
  if (reserved != 0) throw InputError(file, at_byte(28), "reserved header field is not zero");
  if (version < 1 || version > kRigFileVersion)
    throw InputError(file, at_byte(8), "unsupported rig version " + std::to_string(version) + " (this build reads 1 to " +
                                           std::to_string(kRigFileVersion) + "; re-bake the rig)");
  if (total != bytes.size())
    throw InputError(file, at_byte(16), "file is " + std::to_string(bytes.size()) + " bytes but its header says " +
                                            std::to_string(total) + " (truncated or padded)");
  // Version 1 has no IMAG section (no embedded texture), version 2 no ALGN (no stored up axis or
  // alignment frame: playback then uses its defaults, as before).
  const std::uint32_t sections = version == 1 ? 4 : version == 2 ? 5 : 6;
  if (count != sections)
    throw InputError(file, at_byte(12), "expected " + std::to_string(sections) + " sections, header says " +
                                            std::to_string(count));
  Rig rig;
  std::size_t pos = kHeaderSize;
  for (std::uint32_t s = 0; s < sections; ++s) {
    if (bytes.size() - pos < 16) throw InputError(file, at_byte(pos), "truncated section header");
    std::uint32_t t, scrc;
    std::uint64_t size;
    std::memcpy(&t, bytes.data() + pos, 4);
    std::memcpy(&scrc, bytes.data() + pos + 4, 4);
    std::memcpy(&size, bytes.data() + pos + 8, 8);
    if (t != kSectionTags[s]) throw InputError(file, at_byte(pos), "unexpected section tag");
    if (size > bytes.size() - pos - 16) throw InputError(file, at_byte(pos + 8), "section runs past the end of the file");
    const std::string_view payload = bytes.substr(pos + 16, size);
    if (crc32(payload) != scrc) throw InputError(file, at_byte(pos + 4), "section checksum mismatch (corrupt file)");
    Reader r(payload, pos + 16, file);
    switch (s) {
      case 0: read_mesh_section(r, rig); break;
      case 1:
        read_weld_section(r, rig);
        rig.derive();
        break;
      case 2: read_marker_section(r, rig); break;
      case 3: read_hierarchy_section(r, rig); break;
      case 4: read_image_section(r, rig); break;
      case 5: read_align_section(r, rig); break;
    }
    if (!r.done()) r.fail("section has trailing bytes");
    pos += 16 + size;
  }
  if (pos != bytes.size()) throw InputError(file, at_byte(pos), "trailing bytes after the last section");
  return rig;
}

void save_rig(const Rig& rig, const std::filesystem::path& path) { write_file_atomically(path, serialize_rig(rig)); }

Rig load_rig(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open rig file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path.string(), "", "read error");
  return parse_rig(ss.str(), path.string());
}

}  // namespace boneless::solver
