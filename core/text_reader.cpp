#include "core/text_reader.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace boneless::detail {

std::string read_whole_file(const std::filesystem::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw InputError(path.string(), "", std::string("cannot open file: ") + std::strerror(errno));
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string(), "", "is a folder, not a file");
  std::string data;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) {
    // Read straight into the string (one copy); a file that changed size meanwhile is read
    // to its real end below.
    data.resize(static_cast<std::size_t>(size));
    const std::size_t got = data.empty() ? 0 : std::fread(data.data(), 1, data.size(), f.get());
    if (std::ferror(f.get())) throw InputError(path.string(), at_byte(got), "read error");
    data.resize(got);
    if (got < static_cast<std::size_t>(size)) return data;
  }
  char buffer[1 << 16];
  for (;;) {
    std::size_t n = std::fread(buffer, 1, sizeof buffer, f.get());
    data.append(buffer, n);
    if (n < sizeof buffer) {
      if (std::ferror(f.get())) throw InputError(path.string(), at_byte(data.size()), "read error");
      break;
    }
  }
  return data;
}

FileBytes::FileBytes(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      void* p = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
      if (p != MAP_FAILED) {
        ::madvise(p, std::size_t(st.st_size), MADV_SEQUENTIAL | MADV_WILLNEED);
        map_ = p;
        size_ = std::size_t(st.st_size);
      }
    }
    ::close(fd);
  }
  if (!map_) copy_ = read_whole_file(path);
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, size_);
}

namespace {
inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
inline bool is_space(char c) { return is_blank(c) || c == '\n'; }
}  // namespace

TextCursor::TextCursor(std::string_view text, std::string file, std::size_t offset, std::int64_t first_line)
    : text_(text), file_(std::move(file)), pos_(offset), line_(first_line) {}

void TextCursor::skip_blanks() {
  while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
}

bool TextCursor::line_done() {
  skip_blanks();
  return pos_ >= text_.size() || text_[pos_] == '\n' || text_[pos_] == '#';
}

void TextCursor::next_line() {
  const void* nl = pos_ < text_.size() ? std::memchr(text_.data() + pos_, '\n', text_.size() - pos_) : nullptr;
  if (!nl) {
    pos_ = text_.size();
    return;
  }
  pos_ = static_cast<std::size_t>(static_cast<const char*>(nl) - text_.data()) + 1;
  ++line_;
}

std::string_view TextCursor::rest_of_line() {
  skip_blanks();
  std::size_t start = pos_;
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  std::size_t end = pos_;
  while (end > start && is_blank(text_[end - 1])) --end;
  return text_.substr(start, end - start);
}

bool TextCursor::skip_to_token() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      ++pos_;
    } else if (is_blank(c)) {
      ++pos_;
    } else if (c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      return true;
    }
  }
  return false;
}

std::string_view TextCursor::token(bool skip_newlines) {
  if (skip_newlines) {
    if (!skip_to_token()) return {};
  } else if (line_done()) {
    return {};
  }
  std::size_t start = pos_;
  while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
  return text_.substr(start, pos_ - start);
}

void TextCursor::fail(const std::string& reason) const { throw InputError(file_, at_line(line_), reason); }

bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec == std::errc::result_out_of_range && p == s.data() + s.size()) {
    // from_chars leaves `out` alone on underflow; strtod rounds it to zero or a subnormal.
    std::string copy(s);
    out = std::strtod(copy.c_str(), nullptr);
    return std::isfinite(out);
  }
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
}

bool parse_float(std::string_view s, float& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  if (ec == std::errc::result_out_of_range && p == s.data() + s.size()) {
    // Underflow rounds to zero (or a subnormal); overflow is an error.
    double d;
    if (!parse_double(s, d) || !(std::abs(d) <= 3.4028234663852886e38)) return false;
    out = static_cast<float>(d);
    return true;
  }
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(out);
}

bool parse_int(std::string_view s, std::int64_t& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

namespace {
std::string describe(std::string_view tok) {
  if (tok.size() > 40) return "'" + std::string(tok.substr(0, 40)) + "...'";
  return "'" + std::string(tok) + "'";
}
}  // namespace

double TextCursor::read_double(bool skip_newlines, const char* what) {
  std::string_view tok = token(skip_newlines);
  if (tok.empty()) fail(std::string(at_end() ? "file ends where " : "line ends where ") + what + " was expected");
  double v;
  if (!parse_double(tok, v)) fail(std::string(what) + " is not a number: " + describe(tok));
  return v;
}

float TextCursor::read_float(bool skip_newlines, const char* what) {
  std::string_view tok = token(skip_newlines);
  if (tok.empty()) fail(std::string(at_end() ? "file ends where " : "line ends where ") + what + " was expected");
  float v;
  if (!parse_float(tok, v)) fail(std::string(what) + " is not a number: " + describe(tok));
  return v;
}

std::int64_t TextCursor::read_int(bool skip_newlines, const char* what) {
  std::string_view tok = token(skip_newlines);
  if (tok.empty()) fail(std::string(at_end() ? "file ends where " : "line ends where ") + what + " was expected");
  std::int64_t v;
  if (!parse_int(tok, v)) fail(std::string(what) + " is not an integer: " + describe(tok));
  return v;
}

void append_number(std::string& out, float v) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, p);
}

void append_number(std::string& out, std::uint64_t v) {
  char buf[24];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, p);
}

bool TextCursor::next_float(bool skip_newlines, float& out) {
  last_token_ = token(skip_newlines);
  return parse_float(last_token_, out);
}

bool TextCursor::next_int(bool skip_newlines, std::int64_t& out) {
  last_token_ = token(skip_newlines);
  return parse_int(last_token_, out);
}

void TextCursor::fail_expected(const std::string& what) const {
  if (last_token_.empty()) fail((at_end() ? "file ends where " : "line ends where ") + what + " was expected");
  fail(what + " is not a valid number: " + describe(last_token_));
}

std::string to_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

}  // namespace boneless::detail
