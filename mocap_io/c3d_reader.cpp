// C3D reader: header, parameter section, frames on demand. Format: "The C3D File Format User
// Guide" (Motion Lab Systems, c3d.org). Not part of the dissertation's method (chapter 6 takes
// marker positions as given); this is the input stage of DESIGN.md's per-frame data flow.
#include "mocap_io/c3d_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "core/error.h"
#include "mocap_io/c3d_decode.h"

namespace boneless::mocap {

using c3d::f32;
using c3d::i16;
using c3d::u16;

const char* to_string(C3dProcessor p) {
  switch (p) {
    case C3dProcessor::kIntel: return "Intel";
    case C3dProcessor::kDec: return "DEC";
    case C3dProcessor::kMips: return "MIPS";
  }
  return "?";
}
const char* to_string(C3dStorage s) { return s == C3dStorage::kFloat ? "float" : "integer"; }

namespace {

std::string upper_trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  s.erase(0, b);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string clean_string(const std::uint8_t* p, std::size_t n) {
  std::string s(reinterpret_cast<const char*>(p), n);
  const auto nul = s.find('\0');
  if (nul != std::string::npos) s.resize(nul);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r' || s.back() == '\n' || s.back() == '\t')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && s[b] == ' ') ++b;
  return s.substr(b);
}

bool plausible_rate(float r) { return std::isfinite(r) && r > 0.0f && r < 1e7f; }

}  // namespace

std::size_t C3dParameter::element_count() const { return type == -1 ? chars.size() : numbers.size(); }

double C3dParameter::number(std::size_t i, bool as_unsigned) const {
  if (type == -1 || i >= numbers.size()) return 0.0;
  double v = numbers[i];
  if (as_unsigned && v < 0) {
    if (type == 2) v += 65536.0;
    if (type == 1) v += 256.0;
  }
  return v;
}

std::vector<std::string> C3dParameter::strings() const {
  std::vector<std::string> out;
  if (type != -1) return out;
  if (dims.size() <= 1) {
    out.push_back(clean_string(chars.data(), chars.size()));
    return out;
  }
  const std::size_t len = static_cast<std::size_t>(dims[0]);
  if (len == 0) return out;
  for (std::size_t at = 0; at + len <= chars.size(); at += len) out.push_back(clean_string(chars.data() + at, len));
  return out;
}

C3dReader::C3dReader(const std::filesystem::path& path) : src_(open_file_source(path)) { open(); }
C3dReader::C3dReader(std::unique_ptr<ByteSource> source) : src_(std::move(source)) {
  BONELESS_ASSERT(src_ != nullptr, "C3dReader needs a source");
  open();
}
C3dReader::~C3dReader() = default;
C3dReader::C3dReader(C3dReader&&) noexcept = default;
C3dReader& C3dReader::operator=(C3dReader&&) noexcept = default;

const std::string& C3dReader::name() const { return src_->name(); }

const C3dParameter* C3dReader::find(std::string_view group, std::string_view pname) const {
  const std::string g = upper_trim(std::string(group)), n = upper_trim(std::string(pname));
  for (const auto& p : params_)
    if (p.group == g && p.name == n) return &p;
  return nullptr;
}

void C3dReader::open() {
  read_header();
  read_parameters();
  resolve();
}

void C3dReader::read_header() {
  header_.assign(512, 0);
  const std::size_t got = src_->read(0, header_.data(), 512);
  if (got < 512) throw InputError(name(), at_byte(got), "truncated C3D header (file has " + std::to_string(got) + " of 512 bytes)");
  if (header_[1] != 0x50)
    throw InputError(name(), at_byte(1), "not a C3D file: header byte 2 is " + std::to_string(header_[1]) + ", expected 80 (0x50)");
  param_block_ = header_[0];
  if (param_block_ < 2) {
    info_.warnings.push_back("header parameter pointer is " + std::to_string(param_block_) + "; assuming block 2");
    param_block_ = 2;
  }
  info_.parameter_start = static_cast<std::uint64_t>(param_block_ - 1) * 512;
  std::uint8_t ph[4] = {0, 0, 0, 0};
  const std::size_t pgot = src_->read(info_.parameter_start, ph, 4);
  if (pgot < 4)
    throw InputError(name(), at_byte(info_.parameter_start),
                     "parameter section (block " + std::to_string(param_block_) + ") lies past the end of the file");
  const int proc = ph[3];
  if (proc == 84) info_.processor = C3dProcessor::kIntel;
  else if (proc == 85) info_.processor = C3dProcessor::kDec;
  else if (proc == 86) info_.processor = C3dProcessor::kMips;
  else {
    // Guess from the header's frame rate, which only one byte order makes plausible.
    info_.processor = C3dProcessor::kIntel;
    for (C3dProcessor p : {C3dProcessor::kIntel, C3dProcessor::kMips, C3dProcessor::kDec})
      if (plausible_rate(f32(header_.data() + 20, p))) {
        info_.processor = p;
        break;
      }
    info_.warnings.push_back("unknown processor type " + std::to_string(proc) + " in the parameter section; assuming " +
                             to_string(info_.processor));
  }
  const auto P = info_.processor;
  const std::uint8_t* h = header_.data();
  h_points_ = u16(h + 2, P);
  h_analog_words_ = u16(h + 4, P);
  h_first_ = u16(h + 6, P);
  h_last_ = u16(h + 8, P);
  info_.max_interpolation_gap = u16(h + 10, P);
  h_scale_ = f32(h + 12, P);
  h_data_start_ = u16(h + 16, P);
  h_analog_per_frame_ = u16(h + 18, P);
  h_rate_ = f32(h + 20, P);
  // Header events (words 150-234): 4-character labels when word 150 holds 12345.
  const int nev = u16(h + 300, P);
  if (nev > 0 && nev <= 18) {
    for (int i = 0; i < nev; ++i) {
      C3dEvent e;
      e.time = f32(h + 304 + 4 * i, P);
      e.label = clean_string(h + 396 + 4 * i, 4);
      e.from_header = true;
      if (std::isfinite(e.time)) info_.events.push_back(e);
    }
  }
  (void)ph[2];
}

void C3dReader::read_parameters() {
  const auto P = info_.processor;
  std::uint8_t ph[4];
  src_->read(info_.parameter_start, ph, 4);
  const std::uint64_t size = src_->size();
  const std::uint64_t start = info_.parameter_start;
  // The section must not run into the data; the header's DATA_START (when sane) bounds it.
  std::uint64_t limit = size;
  if (h_data_start_ > static_cast<std::uint32_t>(param_block_)) limit = std::min<std::uint64_t>(limit, (h_data_start_ - 1ull) * 512);
  const std::uint64_t stated_end = start + static_cast<std::uint64_t>(ph[2]) * 512;
  if (ph[2] == 0) return;  // header-only file (the header describes the data)
  if (stated_end > limit && limit == size)
    info_.warnings.push_back("parameter section claims " + std::to_string(ph[2]) + " blocks, more than the file holds");
  limit = std::max<std::uint64_t>(std::min<std::uint64_t>(limit, size), std::min<std::uint64_t>(stated_end, size));
  const std::size_t len = static_cast<std::size_t>(limit - start);
  std::vector<std::uint8_t> buf(len);
  src_->read(start, buf.data(), len);

  std::vector<std::pair<int, int>> param_group;  // param index -> group id
  std::size_t pos = 4;
  auto warn = [&](std::size_t at, const std::string& what) {
    info_.warnings.push_back("damaged parameter section at byte " + std::to_string(start + at) + ": " + what +
                             "; kept the " + std::to_string(params_.size()) + " parameters read before it");
  };
  std::size_t records = 0;
  while (pos + 2 <= len) {
    if (++records > 100000) {
      warn(pos, "too many records");
      break;
    }
    const int name_len_raw = static_cast<std::int8_t>(buf[pos]);
    const int id = static_cast<std::int8_t>(buf[pos + 1]);
    if (id == 0) break;  // end of the section
    const std::size_t name_len = static_cast<std::size_t>(std::abs(name_len_raw));
    if (pos + 2 + name_len + 2 > len) {
      warn(pos, "record runs past the section");
      break;
    }
    const std::string rname = upper_trim(std::string(reinterpret_cast<const char*>(&buf[pos + 2]), name_len));
    const std::size_t off_at = pos + 2 + name_len;
    const int offset = i16(&buf[off_at], P);
    const std::size_t body = off_at + 2;
    std::size_t rec_end = len;
    bool last = false;
    if (offset == 0) {
      last = true;
    } else if (offset < 0 || off_at + static_cast<std::size_t>(offset) > len) {
      warn(pos, "record '" + rname + "' has next-record offset " + std::to_string(offset));
      break;
    } else {
      rec_end = off_at + static_cast<std::size_t>(offset);
      if (rec_end < body) {
        warn(pos, "record '" + rname + "' is shorter than its own header");
        break;
      }
    }
    std::size_t q = body;
    auto read_desc = [&](std::string& out) {
      if (q >= rec_end) return;
      std::size_t dl = buf[q++];
      if (q + dl > rec_end) dl = rec_end - q;  // description cut short (e.g. a missing length byte)
      out = clean_string(&buf[q], dl);
      q += dl;
    };
    if (id < 0) {
      C3dGroup g;
      g.id = -id;
      g.name = rname;
      g.locked = name_len_raw < 0;
      read_desc(g.description);
      groups_.push_back(std::move(g));
    } else {
      C3dParameter p;
      p.name = rname;
      p.locked = name_len_raw < 0;
      bool ok = q + 2 <= rec_end;
      if (ok) {
        p.type = static_cast<std::int8_t>(buf[q]);
        const std::size_t nd = buf[q + 1];
        q += 2;
        ok = (p.type == -1 || p.type == 1 || p.type == 2 || p.type == 4) && q + nd <= rec_end;
        std::size_t count = 1;
        if (ok) {
          for (std::size_t d = 0; d < nd; ++d) {
            p.dims.push_back(buf[q + d]);
            count *= buf[q + d];
          }
          q += nd;
          const std::size_t bytes = count * static_cast<std::size_t>(std::abs(p.type));
          ok = q + bytes <= rec_end;
          if (ok) {
            if (p.type == -1) p.chars.assign(buf.begin() + static_cast<std::ptrdiff_t>(q), buf.begin() + static_cast<std::ptrdiff_t>(q + bytes));
            else {
              p.numbers.resize(count);
              for (std::size_t e = 0; e < count; ++e) {
                const std::uint8_t* v = &buf[q + e * static_cast<std::size_t>(std::abs(p.type))];
                if (p.type == 1) p.numbers[e] = static_cast<std::int8_t>(*v);
                else if (p.type == 2) p.numbers[e] = i16(v, P);
                else p.numbers[e] = f32(v, P);
              }
            }
            q += bytes;
            read_desc(p.description);
          }
        }
      }
      if (!ok) {
        info_.warnings.push_back("parameter '" + rname + "' at byte " + std::to_string(start + pos) + " is malformed; skipped");
      } else {
        param_group.emplace_back(static_cast<int>(params_.size()), id);
        params_.push_back(std::move(p));
      }
    }
    if (last) break;
    pos = rec_end;
  }
  for (const auto& [index, gid] : param_group) {
    for (const auto& g : groups_)
      if (g.id == gid) {
        params_[static_cast<std::size_t>(index)].group = g.name;
        break;
      }
  }
}

namespace {

// Concatenates BASE, BASE2, BASE3... (the C3D convention for arrays above 255 entries).
std::vector<std::string> concat_strings(const C3dReader& r, const char* group, const std::string& base) {
  std::vector<std::string> out;
  for (int k = 1; k < 1000; ++k) {
    const C3dParameter* p = r.find(group, k == 1 ? base : base + std::to_string(k));
    if (!p) break;
    for (auto& s : p->strings()) out.push_back(std::move(s));
  }
  return out;
}

std::vector<double> concat_numbers(const C3dReader& r, const char* group, const std::string& base, bool as_unsigned) {
  std::vector<double> out;
  for (int k = 1; k < 1000; ++k) {
    const C3dParameter* p = r.find(group, k == 1 ? base : base + std::to_string(k));
    if (!p) break;
    for (std::size_t i = 0; i < p->numbers.size(); ++i) out.push_back(p->number(i, as_unsigned));
  }
  return out;
}

std::string first_string(const C3dParameter* p) {
  if (!p) return {};
  auto s = p->strings();
  return s.empty() ? std::string() : s.front();
}

// A count stored as float, as one unsigned int16, or as two int16 words (low, high).
std::optional<double> long_number(const C3dParameter* p) {
  if (!p || p->numbers.empty()) return std::nullopt;
  if (p->type == 2 && p->numbers.size() >= 2) return p->number(0, true) + 65536.0 * p->number(1, true);
  const double v = p->number(0, true);
  if (!std::isfinite(v) || v < 0) return std::nullopt;
  return v;
}

}  // namespace

void C3dReader::resolve() {
  C3dInfo& I = info_;
  const std::uint64_t size = src_->size();
  // Points and storage.
  I.points = h_points_;
  if (const auto* p = find("POINT", "USED"); p && !p->numbers.empty()) {
    const auto used = static_cast<std::uint32_t>(p->number(0, true));
    if (used != h_points_) I.warnings.push_back("POINT:USED = " + std::to_string(used) + " but the header says " +
                                                std::to_string(h_points_) + " points; using the header");
  }
  const C3dParameter* pscale = find("POINT", "SCALE");
  double scale = (pscale && !pscale->numbers.empty()) ? pscale->number(0) : 0.0;
  if (!std::isfinite(scale)) scale = 0.0;
  const double hs = std::isfinite(h_scale_) ? h_scale_ : 0.0;
  if (hs != 0.0) I.storage = hs < 0 ? C3dStorage::kFloat : C3dStorage::kInteger;
  else I.storage = scale < 0 ? C3dStorage::kFloat : C3dStorage::kInteger;
  // The header's scale wins: in early files (MACsample.c3d) POINT:SCALE is stale while the
  // header's value gives plausible coordinates.
  I.scale = std::fabs(hs != 0.0 ? hs : scale);
  if (hs != 0.0 && scale != 0.0 && std::fabs(std::fabs(scale) - std::fabs(hs)) > 1e-4 * std::fabs(hs))
    I.warnings.push_back("POINT:SCALE " + std::to_string(scale) + " differs from the header scale " + std::to_string(hs) +
                         "; using the header");
  if (I.scale == 0.0) {
    I.scale = 1.0;
    if (I.storage == C3dStorage::kInteger) I.warnings.push_back("no point scale in header or POINT:SCALE; using 1");
  }
  // Rate.
  const C3dParameter* prate = find("POINT", "RATE");
  const double prv = prate ? prate->number(0) : 0.0;
  if (prate && plausible_rate(static_cast<float>(prv))) I.rate = prv;
  else if (plausible_rate(h_rate_)) I.rate = h_rate_;
  else I.warnings.push_back("no valid frame rate in POINT:RATE or the header");
  // Labels, units, vendor.
  I.labels = concat_strings(*this, "POINT", "LABELS");
  I.descriptions = concat_strings(*this, "POINT", "DESCRIPTIONS");
  if (I.labels.size() < I.points && find("POINT", "LABELS"))
    I.warnings.push_back("POINT:LABELS holds " + std::to_string(I.labels.size()) + " labels for " + std::to_string(I.points) + " points");
  I.labels.resize(I.points);
  I.descriptions.resize(I.points);
  I.units = first_string(find("POINT", "UNITS"));
  I.manufacturer_company = first_string(find("MANUFACTURER", "COMPANY"));
  I.manufacturer_software = first_string(find("MANUFACTURER", "SOFTWARE"));

  // Analog layout: the header's word count per frame decides the data layout.
  const C3dParameter* aused = find("ANALOG", "USED");
  const std::uint32_t used = aused ? static_cast<std::uint32_t>(aused->number(0, true)) : 0;
  I.analog_words_per_frame = h_analog_words_;
  if (h_analog_words_ > 0) {
    if (used > 0 && h_analog_words_ % used == 0) I.analog_channels = used;
    else if (h_analog_per_frame_ > 0 && h_analog_words_ % h_analog_per_frame_ == 0) {
      I.analog_channels = h_analog_words_ / h_analog_per_frame_;
      I.warnings.push_back("ANALOG:USED missing or inconsistent with the header; assuming " + std::to_string(I.analog_channels) + " channels");
    } else {
      I.analog_channels = h_analog_words_;
      I.warnings.push_back("ANALOG:USED missing or inconsistent with the header; assuming one sample per channel per frame");
    }
    I.analog_samples_per_frame = h_analog_words_ / I.analog_channels;
  } else if (used > 0) {
    I.warnings.push_back("ANALOG:USED = " + std::to_string(used) + " but the header stores no analog data; ignoring analog");
  }
  // Frame size and data start.
  const std::uint64_t word = I.storage == C3dStorage::kFloat ? 4 : 2;
  I.frame_bytes = (static_cast<std::uint64_t>(I.points) * 4 + I.analog_words_per_frame) * word;

  // First frame and stated count.
  I.first_frame = h_first_;
  std::int64_t stated = h_last_ >= h_first_ ? static_cast<std::int64_t>(h_last_) - h_first_ + 1 : 0;
  const auto act_start = long_number(find("TRIAL", "ACTUAL_START_FIELD"));
  const auto act_end = long_number(find("TRIAL", "ACTUAL_END_FIELD"));
  if (act_start && *act_start >= 1) I.first_frame = static_cast<std::int64_t>(*act_start);
  if (h_last_ == 65535 || stated == 0) {
    std::optional<double> candidate;
    if (act_start && act_end && *act_end >= *act_start) candidate = *act_end - *act_start + 1;
    else if (auto lf = long_number(find("POINT", "LONG_FRAMES"))) candidate = *lf;
    else if (auto pf = long_number(find("POINT", "FRAMES"))) candidate = *pf;
    if (candidate && *candidate >= 0 && *candidate < 4.0e12) stated = static_cast<std::int64_t>(std::llround(*candidate));
    else if (h_last_ == 65535)
      I.warnings.push_back("header frame count is saturated (65535) and no parameter states the real count");
  }
  I.stated_frames = stated;

  auto block_ok = [&](double block) {
    return block > param_block_ && block < 65536.0 * 65536.0 && (block - 1) * 512 < static_cast<double>(size);
  };
  const C3dParameter* pds = find("POINT", "DATA_START");
  const double param_ds = pds ? pds->number(0, true) : 0.0;
  const bool header_ok = block_ok(h_data_start_), param_ok = block_ok(param_ds);
  double ds_block = 0;
  auto fits = [&](double block) {
    return static_cast<double>(size) - (block - 1) * 512 >= static_cast<double>(I.frame_bytes) * static_cast<double>(stated);
  };
  if (header_ok && param_ok && h_data_start_ != param_ds) {
    ds_block = (!fits(h_data_start_) && fits(param_ds)) ? param_ds : h_data_start_;
    I.warnings.push_back("header DATA_START " + std::to_string(h_data_start_) + " differs from POINT:DATA_START " +
                         std::to_string(static_cast<long long>(param_ds)) + "; using block " + std::to_string(static_cast<long long>(ds_block)));
  } else if (header_ok) {
    ds_block = h_data_start_;
  } else if (param_ok) {
    ds_block = param_ds;
  } else {
    throw InputError(name(), at_byte(16), "no usable DATA_START in the header (" + std::to_string(h_data_start_) +
                                              ") or POINT:DATA_START; cannot locate the frames");
  }
  I.data_start = static_cast<std::uint64_t>(ds_block - 1) * 512;


  // Analog words per frame: the header's word 3 against ANALOG:USED x ANALOG:RATE / POINT:RATE
  // (and ANALOG:USED x header word 10). Where they disagree, the layout whose frames fill the data
  // block (frames x (points x 4 + analog words) x word size from DATA_START, less than one frame
  // or one block left over) is the one used, with a warning: read with the wrong one, frame 0 is
  // right and every later frame reads analog words as points.
  {
    const std::uint64_t avail_bytes = size > I.data_start ? size - I.data_start : 0;
    auto fills = [&](std::uint64_t words) {
      const std::uint64_t fb = (static_cast<std::uint64_t>(I.points) * 4 + words) * word;
      if (fb == 0 || stated <= 0) return false;
      const double need = static_cast<double>(fb) * static_cast<double>(stated);
      return need <= static_cast<double>(avail_bytes) &&
             static_cast<double>(avail_bytes) - need < static_cast<double>(std::max<std::uint64_t>(fb, 512));
    };
    const C3dParameter* arate = find("ANALOG", "RATE");
    const double ar = arate ? arate->number(0) : 0.0;
    std::vector<std::pair<std::uint64_t, std::string>> candidates;
    if (used > 0 && used < 65536 && I.rate > 0 && plausible_rate(static_cast<float>(ar))) {
      const double per_frame = ar / I.rate;
      if (per_frame >= 1 && per_frame < 65536 && std::fabs(per_frame - std::round(per_frame)) < 1e-3)
        candidates.emplace_back(used * static_cast<std::uint64_t>(std::llround(per_frame)),
                                "ANALOG:USED x ANALOG:RATE / POINT:RATE");
    }
    if (used > 0 && used < 65536 && h_analog_per_frame_ > 0)
      candidates.emplace_back(static_cast<std::uint64_t>(used) * h_analog_per_frame_, "ANALOG:USED x header word 10");
    bool disagree = false;
    for (const auto& c : candidates) disagree |= c.first != h_analog_words_;
    if (disagree && !fills(h_analog_words_)) {
      for (const auto& [words, from] : candidates) {
        if (words == h_analog_words_ || !fills(words)) continue;
        I.warnings.push_back("header word 3 states " + std::to_string(h_analog_words_) +
                             " analog words per frame but the data block holds " + std::to_string(words) + " (" + from +
                             "); using " + std::to_string(words));
        I.analog_words_per_frame = static_cast<std::uint32_t>(words);
        I.analog_channels = used;
        I.analog_samples_per_frame = static_cast<std::uint32_t>(words / used);
        I.frame_bytes = (static_cast<std::uint64_t>(I.points) * 4 + words) * word;
        std::erase_if(I.warnings, [](const std::string& w) { return w.find("ignoring analog") != std::string::npos; });
        break;
      }
    } else if (disagree && h_analog_words_ > 0 && I.analog_channels > 0) {
      for (const auto& [words, from] : candidates)
        if (words != h_analog_words_) {
          I.warnings.push_back(from + " gives " + std::to_string(words) + " analog words per frame but header word 3 states " +
                               std::to_string(h_analog_words_) + ", which the data block's size supports; using the header");
          break;
        }
    }
  }
  auto fill_analog = [&] {
    if (I.analog_channels == 0) return;
    const C3dParameter* arate = find("ANALOG", "RATE");
    const double ar = arate ? arate->number(0) : 0.0;
    if (plausible_rate(static_cast<float>(ar))) I.analog_rate = ar;
    else I.analog_rate = I.rate * I.analog_samples_per_frame;
    const C3dParameter* gs = find("ANALOG", "GEN_SCALE");
    if (gs && !gs->numbers.empty() && std::isfinite(gs->number(0))) I.analog_gen_scale = gs->number(0);
    const std::string fmt = upper_trim(first_string(find("ANALOG", "FORMAT")));
    I.analog_unsigned = fmt == "UNSIGNED";
    const auto labels = concat_strings(*this, "ANALOG", "LABELS");
    const auto units = concat_strings(*this, "ANALOG", "UNITS");
    const auto scales = concat_numbers(*this, "ANALOG", "SCALE", false);
    auto offsets = concat_numbers(*this, "ANALOG", "OFFSET", I.analog_unsigned);
    if (offsets.empty()) offsets = concat_numbers(*this, "ANALOG", "OFFSETS", I.analog_unsigned);
    I.analog.resize(I.analog_channels);
    for (std::uint32_t c = 0; c < I.analog_channels; ++c) {
      auto& ch = I.analog[c];
      if (c < labels.size()) ch.label = labels[c];
      if (c < units.size()) ch.units = units[c];
      if (c < scales.size() && std::isfinite(scales[c])) ch.scale = scales[c];
      if (c < offsets.size() && std::isfinite(offsets[c])) ch.offset = offsets[c];
    }
  };
  fill_analog();

  // Frames that can actually be read.
  if (I.frame_bytes == 0) {
    I.frames = stated;
  } else {
    const std::uint64_t avail = size > I.data_start ? (size - I.data_start) / I.frame_bytes : 0;
    I.frames = static_cast<std::int64_t>(std::min<std::uint64_t>(avail, static_cast<std::uint64_t>(stated)));
    if (I.frames < stated)
      I.warnings.push_back("file holds " + std::to_string(I.frames) + " complete frames of the " + std::to_string(stated) +
                           " it states (truncated); reading those");
    if (I.frames == 0 && stated > 0)
      throw InputError(name(), at_byte(I.data_start), "truncated: no complete frame (" + std::to_string(I.frame_bytes) +
                                                          " bytes each) after DATA_START");
  }

  // EVENT group: TIMES holds (minutes, seconds) pairs.
  if (const C3dParameter* ev_used = find("EVENT", "USED")) {
    const auto n = static_cast<std::size_t>(ev_used->number(0, true));
    const C3dParameter* times = find("EVENT", "TIMES");
    const auto labels = concat_strings(*this, "EVENT", "LABELS");
    const auto contexts = concat_strings(*this, "EVENT", "CONTEXTS");
    for (std::size_t e = 0; times && e < n && 2 * e + 1 < times->numbers.size(); ++e) {
      C3dEvent ev;
      ev.time = 60.0 * times->number(2 * e) + times->number(2 * e + 1);
      if (e < labels.size()) ev.label = labels[e];
      if (e < contexts.size()) ev.context = contexts[e];
      if (std::isfinite(ev.time)) I.events.push_back(std::move(ev));
    }
  }
  frame_buf_.resize(static_cast<std::size_t>(I.frame_bytes));
}

void C3dReader::read_frame(std::int64_t index, C3dFrame& out) {
  const C3dInfo& I = info_;
  if (index < 0 || index >= I.frames)
    throw InputError(name(), "frame " + std::to_string(index), "frame out of range (file has " + std::to_string(I.frames) + ")");
  const std::uint64_t at = I.data_start + static_cast<std::uint64_t>(index) * I.frame_bytes;
  if (src_->read(at, frame_buf_.data(), frame_buf_.size()) != frame_buf_.size())
    throw InputError(name(), "frame " + std::to_string(index) + ", " + at_byte(at), "frame lies past the end of the file");
  const auto P = I.processor;
  const std::size_t n = I.points;
  out.xyz.resize(n);
  out.residual.resize(n);
  out.valid.resize(n);
  out.camera_mask.resize(n);
  const std::uint8_t* b = frame_buf_.data();
  const float scale = static_cast<float>(I.scale);
  if (I.storage == C3dStorage::kFloat) {
    for (std::size_t i = 0; i < n; ++i, b += 16) {
      const Vec3f p(f32(b, P), f32(b + 4, P), f32(b + 8, P));
      const float w = f32(b + 12, P);
      const bool ok = std::isfinite(w) && w >= 0.0f && p.allFinite();
      out.xyz[i] = p;
      out.valid[i] = ok;
      if (ok && w < 65536.0f) {
        const auto word = static_cast<std::uint32_t>(w);
        out.residual[i] = static_cast<float>(word & 0xffu) * scale;
        out.camera_mask[i] = static_cast<std::uint8_t>(word >> 8);
      } else {
        out.residual[i] = ok ? 0.0f : -1.0f;
        out.camera_mask[i] = 0;
      }
    }
    const std::size_t na = I.analog_words_per_frame;
    out.analog_raw.resize(na);
    for (std::size_t a = 0; a < na; ++a, b += 4) out.analog_raw[a] = f32(b, P);
  } else {
    for (std::size_t i = 0; i < n; ++i, b += 8) {
      out.xyz[i] = Vec3f(static_cast<float>(i16(b, P)) * scale, static_cast<float>(i16(b + 2, P)) * scale,
                         static_cast<float>(i16(b + 4, P)) * scale);
      const std::int16_t w = i16(b + 6, P);
      out.valid[i] = w >= 0;
      out.residual[i] = w >= 0 ? static_cast<float>(w & 0xff) * scale : -1.0f;
      out.camera_mask[i] = w >= 0 ? static_cast<std::uint8_t>(w >> 8) : 0;
    }
    const std::size_t na = I.analog_words_per_frame;
    out.analog_raw.resize(na);
    for (std::size_t a = 0; a < na; ++a, b += 2)
      out.analog_raw[a] = I.analog_unsigned ? static_cast<float>(u16(b, P)) : static_cast<float>(i16(b, P));
  }
}

double C3dReader::analog_value(std::uint32_t ch, float raw) const {
  if (ch >= info_.analog.size()) return raw;
  const auto& c = info_.analog[ch];
  return (raw - c.offset) * c.scale * info_.analog_gen_scale;
}

}  // namespace boneless::mocap
