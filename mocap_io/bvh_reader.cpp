// BVH reader: HIERARCHY parse and MOTION row index. Format: Biovision BVH as written by
// MotionBuilder / the CMU cgspeed conversions. Input stage of DESIGN.md's data flow.
#include "mocap_io/bvh_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>

#include "core/error.h"

namespace boneless::mocap {

const char* to_string(BvhChannel c) {
  switch (c) {
    case BvhChannel::kXposition: return "Xposition";
    case BvhChannel::kYposition: return "Yposition";
    case BvhChannel::kZposition: return "Zposition";
    case BvhChannel::kXrotation: return "Xrotation";
    case BvhChannel::kYrotation: return "Yrotation";
    case BvhChannel::kZrotation: return "Zrotation";
  }
  return "?";
}

std::vector<int> BvhInfo::joint_indices() const {
  std::vector<int> out;
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (!joints[i].end_site) out.push_back(static_cast<int>(i));
  return out;
}

namespace {

constexpr std::size_t kMaxHeaderLine = 1 << 20;
constexpr std::size_t kMaxJoints = 100000;
constexpr std::size_t kMaxChannelsPerJoint = 16;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// Parses one number (optional leading '+', decimal or scientific); false if `s` is not one.
bool parse_number(std::string_view s, double& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

// Reads a ByteSource line by line (LF; a CR before it is whitespace).
class LineReader {
 public:
  explicit LineReader(ByteSource& src) : src_(src) {}
  // Next line into `out`; false at end of input. Throws when a line exceeds kMaxHeaderLine.
  bool next(std::string& out) {
    out.clear();
    if (pos_ >= src_.size()) return false;
    ++line_;
    while (true) {
      if (at_ == buf_.size()) {
        buf_.resize(65536);
        const std::size_t got = src_.read(pos_ + 0, buf_.data(), buf_.size());
        buf_.resize(got);
        at_ = 0;
        if (got == 0) return true;
      }
      const char* b = buf_.data() + at_;
      const void* nl = std::memchr(b, '\n', buf_.size() - at_);
      const std::size_t n = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - b) : buf_.size() - at_;
      out.append(b, n);
      at_ += n;
      pos_ += n;
      if (out.size() > kMaxHeaderLine) throw InputError(src_.name(), at_line(line_), "line too long for a BVH header line");
      if (nl) {
        ++at_;
        ++pos_;
        return true;
      }
    }
  }
  std::int64_t line() const { return line_; }
  std::uint64_t offset() const { return pos_; }

 private:
  ByteSource& src_;
  std::string buf_;
  std::size_t at_ = 0;
  std::uint64_t pos_ = 0;
  std::int64_t line_ = 0;
};

// Whitespace tokens of the current line, with the rest of the line available for names.
class Tokens {
 public:
  explicit Tokens(LineReader& lr, const std::string& file) : lr_(lr), file_(file) {}
  // Next token, reading further lines as needed; empty at end of input.
  std::string_view next() {
    while (true) {
      while (at_ < line_.size() && is_space(line_[at_])) ++at_;
      if (at_ < line_.size()) {
        const std::size_t b = at_;
        while (at_ < line_.size() && !is_space(line_[at_])) ++at_;
        return std::string_view(line_).substr(b, at_ - b);
      }
      if (!lr_.next(line_)) return {};
      at_ = 0;
    }
  }
  // The rest of the current line, trimmed (a joint name may hold spaces).
  std::string rest() {
    std::string s = line_.substr(std::min(at_, line_.size()));
    at_ = line_.size();
    while (!s.empty() && is_space(s.back())) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && is_space(s[b])) ++b;
    return s.substr(b);
  }
  double number(const char* what) {
    const auto t = next();
    double v = 0;
    if (!parse_number(t, v))
      throw InputError(file_, at_line(lr_.line()), std::string("expected a number for ") + what + ", found '" +
                                                       std::string(t.substr(0, 40)) + "'");
    return v;
  }
  std::int64_t line() const { return lr_.line(); }
  [[noreturn]] void fail(const std::string& why) const { throw InputError(file_, at_line(lr_.line()), why); }

 private:
  LineReader& lr_;
  const std::string& file_;
  std::string line_;
  std::size_t at_ = 0;
};

bool parse_channel(std::string_view t, BvhChannel& c) {
  static const std::pair<const char*, BvhChannel> names[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition}, {"Zposition", BvhChannel::kZposition},
      {"Xrotation", BvhChannel::kXrotation}, {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation}};
  for (const auto& [n, v] : names)
    if (iequals(t, n)) {
      c = v;
      return true;
    }
  return false;
}

}  // namespace

BvhReader::BvhReader(const std::filesystem::path& path) : src_(open_file_source(path)) { parse(); }
BvhReader::BvhReader(std::unique_ptr<ByteSource> source) : src_(std::move(source)) {
  BONELESS_ASSERT(src_ != nullptr, "BvhReader needs a source");
  parse();
}
BvhReader::~BvhReader() = default;
BvhReader::BvhReader(BvhReader&&) noexcept = default;
BvhReader& BvhReader::operator=(BvhReader&&) noexcept = default;
const std::string& BvhReader::name() const { return src_->name(); }

void BvhReader::parse() {
  const std::string& file = src_->name();
  LineReader lr(*src_);
  Tokens tk(lr, file);
  auto t = tk.next();
  if (t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF && static_cast<unsigned char>(t[1]) == 0xBB &&
      static_cast<unsigned char>(t[2]) == 0xBF)
    t.remove_prefix(3);  // UTF-8 byte order mark
  if (!iequals(t, "HIERARCHY")) tk.fail("not a BVH file: expected HIERARCHY, found '" + std::string(t.substr(0, 40)) + "'");
  auto& joints = info_.joints;
  std::vector<int> open;     // joints whose '{' is open
  int pending = -1;          // declared, waiting for its '{'
  bool any_root = false;
  auto declare = [&](BvhJoint j) {
    if (joints.size() >= kMaxJoints) tk.fail("too many joints");
    if (pending >= 0) tk.fail("expected '{' after the declaration of line " + std::to_string(joints[static_cast<std::size_t>(pending)].line));
    j.parent = open.empty() ? -1 : open.back();
    j.line = tk.line();
    joints.push_back(std::move(j));
    pending = static_cast<int>(joints.size()) - 1;
  };
  auto current = [&]() -> BvhJoint& {
    if (pending >= 0 || open.empty()) tk.fail("OFFSET or CHANNELS outside a joint's braces");
    return joints[static_cast<std::size_t>(open.back())];
  };
  while (true) {
    t = tk.next();
    if (t.empty()) tk.fail("unexpected end of file in HIERARCHY (no MOTION section)");
    if (iequals(t, "ROOT") || iequals(t, "JOINT")) {
      const bool root = iequals(t, "ROOT");
      if (root && !open.empty()) tk.fail("ROOT inside another joint");
      if (!root && open.empty()) tk.fail("JOINT outside a ROOT");
      BvhJoint j;
      j.name = tk.rest();
      bool opened = false;
      if (!j.name.empty() && j.name.back() == '{') {
        j.name.pop_back();
        while (!j.name.empty() && is_space(j.name.back())) j.name.pop_back();
        opened = true;
      }
      if (j.name.empty()) tk.fail(std::string(root ? "ROOT" : "JOINT") + " without a name");
      declare(std::move(j));
      any_root = true;
      if (opened) {
        open.push_back(pending);
        pending = -1;
      }
    } else if (iequals(t, "End")) {
      if (open.empty()) tk.fail("End Site outside a joint");
      const std::string rest = tk.rest();
      if (rest.size() < 4 || !iequals(std::string_view(rest).substr(0, 4), "Site")) tk.fail("expected 'End Site'");
      BvhJoint j;
      j.end_site = true;
      declare(std::move(j));
      if (rest.find('{') != std::string::npos) {
        open.push_back(pending);
        pending = -1;
      }
    } else if (t == "{") {
      if (pending < 0) tk.fail("'{' without a joint declaration");
      open.push_back(pending);
      pending = -1;
    } else if (t == "}") {
      if (pending >= 0) tk.fail("'}' where '{' was expected");
      if (open.empty()) tk.fail("unbalanced '}'");
      open.pop_back();
    } else if (iequals(t, "OFFSET")) {
      BvhJoint& j = current();
      for (int c = 0; c < 3; ++c) j.offset[c] = tk.number("OFFSET");
    } else if (iequals(t, "CHANNELS")) {
      BvhJoint& j = current();
      if (j.end_site) tk.fail("CHANNELS in an End Site");
      if (!j.channels.empty()) tk.fail("second CHANNELS line for joint '" + j.name + "'");
      const double n = tk.number("the channel count");
      if (n < 0 || n > kMaxChannelsPerJoint || n != std::floor(n)) tk.fail("bad channel count");
      j.first_channel = static_cast<int>(info_.channel_count);
      for (int c = 0; c < static_cast<int>(n); ++c) {
        const auto name = tk.next();
        BvhChannel ch;
        if (!parse_channel(name, ch)) tk.fail("unknown channel '" + std::string(name.substr(0, 40)) + "'");
        j.channels.push_back(ch);
      }
      info_.channel_count += j.channels.size();
    } else if (iequals(t, "MOTION")) {
      if (!open.empty() || pending >= 0) tk.fail("MOTION before every joint's braces are closed");
      if (!any_root) tk.fail("HIERARCHY without a ROOT");
      break;
    } else {
      tk.fail("unexpected '" + std::string(t.substr(0, 40)) + "' in HIERARCHY");
    }
  }
  // Motion header: "Frames: N" and "Frame Time: t".
  t = tk.next();
  if (iequals(t, "Frames")) t = tk.next();  // "Frames :"
  else if (iequals(t, "Frames:")) t = ":";
  if (t == ":") t = tk.next();
  else if (t.size() > 7 && iequals(t.substr(0, 7), "Frames:")) t.remove_prefix(7);
  else if (!t.empty() && t[0] != ':') tk.fail("expected 'Frames:' after MOTION");
  double nf = 0;
  if (!parse_number(t, nf) || nf < 0 || nf != std::floor(nf) || nf > 9.0e15) tk.fail("bad frame count '" + std::string(t.substr(0, 40)) + "'");
  info_.stated_frames = static_cast<std::int64_t>(nf);
  t = tk.next();
  if (!iequals(t, "Frame")) tk.fail("expected 'Frame Time:'");
  t = tk.next();
  if (iequals(t, "Time:")) t = tk.next();
  else if (iequals(t, "Time")) {
    t = tk.next();
    if (t == ":") t = tk.next();
  } else if (t.size() > 5 && iequals(t.substr(0, 5), "Time:")) t.remove_prefix(5);
  else tk.fail("expected 'Frame Time:'");
  if (!parse_number(t, info_.frame_time)) tk.fail("bad frame time '" + std::string(t.substr(0, 40)) + "'");
  if (!(info_.frame_time > 0)) info_.warnings.push_back("Frame Time is not positive; rate unknown");
  (void)tk.rest();  // the frame time line ends here

  // Index the rows: start offset and token count of every non-blank line.
  std::int64_t line = lr.line();
  std::uint64_t pos = lr.offset();
  const std::uint64_t size = src_->size();
  std::vector<char> buf(1 << 16);
  bool line_has = false, in_token = false;
  std::size_t tokens = 0;
  std::int64_t bad_row = -1, bad_line = 0;
  std::size_t bad_tokens = 0;
  std::uint64_t line_start = pos;
  auto end_line = [&](std::uint64_t at) {
    ++line;
    if (line_has) {
      if (tokens != info_.channel_count && bad_row < 0) {
        bad_row = static_cast<std::int64_t>(row_line_.size());
        bad_line = line;
        bad_tokens = tokens;
      }
      if (line > 0xffffffffll) throw InputError(file, at_line(line), "too many lines");
      row_offset_.push_back(line_start);
      row_line_.push_back(static_cast<std::uint32_t>(line));
    }
    line_has = false;
    in_token = false;
    tokens = 0;
    line_start = at;
  };
  while (pos < size) {
    const std::size_t got = src_->read(pos, buf.data(), buf.size());
    if (got == 0) break;
    for (std::size_t i = 0; i < got; ++i) {
      const char c = buf[i];
      if (c == '\n') {
        end_line(pos + i + 1);
      } else if (is_space(c)) {
        in_token = false;
      } else {
        if (!in_token) ++tokens;
        in_token = true;
        line_has = true;
      }
    }
    pos += got;
  }
  if (line_has) end_line(size);
  std::int64_t rows = static_cast<std::int64_t>(row_offset_.size());
  if (bad_row >= 0) {
    if (bad_row == rows - 1 && bad_tokens < info_.channel_count) {
      info_.warnings.push_back("last motion row (line " + std::to_string(bad_line) + ") holds " + std::to_string(bad_tokens) + " of " +
                               std::to_string(info_.channel_count) + " values (truncated file); dropped");
      row_offset_.pop_back();
      row_line_.pop_back();
      --rows;
    } else {
      throw InputError(file, at_line(bad_line), "motion row (frame " + std::to_string(bad_row) + ") holds " + std::to_string(bad_tokens) +
                                                    " values, expected " + std::to_string(info_.channel_count));
    }
  }
  if (info_.channel_count == 0) {
    // Rows without values are blank lines: the header count is all there is.
    rows = info_.stated_frames;
    row_offset_.clear();
    row_line_.clear();
  }
  if (rows != info_.stated_frames)
    info_.warnings.push_back("header states " + std::to_string(info_.stated_frames) + " frames, the file holds " + std::to_string(rows) +
                             " rows; using the rows");
  info_.frames = rows;
  row_offset_.push_back(size);
  row_offset_.shrink_to_fit();
  row_line_.shrink_to_fit();
}

std::int64_t BvhReader::line_of(std::int64_t frame) const {
  if (frame < 0 || static_cast<std::size_t>(frame) >= row_line_.size()) return 0;
  return row_line_[static_cast<std::size_t>(frame)];
}

void BvhReader::read_channels(std::int64_t frame, std::vector<double>& values) {
  const std::string& file = src_->name();
  if (frame < 0 || frame >= info_.frames)
    throw InputError(file, "frame " + std::to_string(frame), "frame out of range (file has " + std::to_string(info_.frames) + ")");
  values.assign(info_.channel_count, 0.0);
  if (info_.channel_count == 0) return;
  const auto k = static_cast<std::size_t>(frame);
  const std::uint64_t begin = row_offset_[k], end = row_offset_[k + 1];
  auto where = [&] { return at_line(row_line_[k]) + ", frame " + std::to_string(frame); };
  row_buf_.resize(static_cast<std::size_t>(end - begin));
  if (src_->read(begin, row_buf_.data(), row_buf_.size()) != row_buf_.size()) throw InputError(file, where(), "read error");
  std::string_view s(row_buf_);
  if (const auto nl = s.find('\n'); nl != std::string_view::npos) s = s.substr(0, nl);
  std::size_t at = 0, n = 0;
  while (true) {
    while (at < s.size() && is_space(s[at])) ++at;
    if (at >= s.size()) break;
    std::size_t b = at;
    while (at < s.size() && !is_space(s[at])) ++at;
    if (n >= values.size()) throw InputError(file, where(), "too many values in the motion row");
    if (!parse_number(s.substr(b, at - b), values[n]))
      throw InputError(file, where(), "value " + std::to_string(n + 1) + " is not a number: '" + std::string(s.substr(b, std::min<std::size_t>(at - b, 40))) + "'");
    ++n;
  }
  if (n != values.size())
    throw InputError(file, where(), "motion row holds " + std::to_string(n) + " values, expected " + std::to_string(values.size()));
}

}  // namespace boneless::mocap
