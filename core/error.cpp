#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace boneless {

namespace {
std::string compose(const std::string& file, const std::string& where, const std::string& reason) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (!where.empty()) s += ":" + where;
  s += ": " + reason;
  return s;
}
}  // namespace

InputError::InputError(std::string file, std::string where, std::string reason)
    : std::runtime_error(compose(file, where, reason)),
      file_(std::move(file)),
      where_(std::move(where)),
      reason_(std::move(reason)) {}

std::string at_line(std::int64_t line) { return "line " + std::to_string(line); }
std::string at_byte(std::uint64_t offset) { return "byte " + std::to_string(offset); }

void assertion_failed(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "boneless: internal error: %s (%s) at %s:%d\n", msg, expr, file, line);
  std::abort();
}

}  // namespace boneless
