// Errors shared by every module.
//
// InputError: bad input from a file or the user. The message names the file, where in it
// (line, byte offset, frame...), and why. The CLI prints what() as one line and exits 2.
// BONELESS_ASSERT: internal invariants; a failure is a bug in boneless, never bad input.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace boneless {

class InputError : public std::runtime_error {
 public:
  // `where` is free-form ("line 12", "byte 4096", "frame 17"); may be empty.
  InputError(std::string file, std::string where, std::string reason);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_, where_, reason_;
};

// Helpers for the common "where" forms.
std::string at_line(std::int64_t line);
std::string at_byte(std::uint64_t offset);

[[noreturn]] void assertion_failed(const char* expr, const char* file, int line, const char* msg);

}  // namespace boneless

#define BONELESS_ASSERT(cond, msg)                                                  \
  do {                                                                              \
    if (!(cond)) ::boneless::assertion_failed(#cond, __FILE__, __LINE__, (msg));    \
  } while (0)
