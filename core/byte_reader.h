// Bounds-checked reading of little- or big-endian binary values for the mesh readers.
// Every read checks the remaining size first and throws InputError(file, "byte N", reason)
// instead of reading past the end.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/error.h"

namespace boneless::detail {

class ByteCursor {
 public:
  ByteCursor(std::string_view bytes, std::string file, std::size_t offset, bool little_endian)
      : bytes_(bytes), file_(std::move(file)), pos_(offset), little_(little_endian) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return pos_ < bytes_.size() ? bytes_.size() - pos_ : 0; }
  bool little_endian() const { return little_; }

  // Reads a T (arithmetic, 1/2/4/8 bytes) in the cursor's byte order. `what` describes the
  // value for the truncation error ("vertex 7 of 100").
  template <class T>
  T read(const char* what) {
    if (remaining() < sizeof(T)) fail_truncated(what);
    return read_unchecked<T>();
  }
  // Same without the check: the caller has verified remaining() >= sizeof(T).
  template <class T>
  T read_unchecked() {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    if (little_ != (std::endian::native == std::endian::little))
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
  }
  void skip(std::size_t n, const char* what) {
    if (remaining() < n) fail_truncated(what);
    pos_ += n;
  }

  [[noreturn]] void fail(const std::string& reason) const { throw InputError(file_, at_byte(pos_), reason); }
  [[noreturn]] void fail_at(std::size_t offset, const std::string& reason) const {
    throw InputError(file_, at_byte(offset), reason);
  }
  [[noreturn]] void fail_truncated(const char* what) const {
    throw InputError(file_, at_byte(pos_), std::string("file ends inside ") + what);
  }

 private:
  std::string_view bytes_;
  std::string file_;
  std::size_t pos_;
  bool little_;
};

}  // namespace boneless::detail
