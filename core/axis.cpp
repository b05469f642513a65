#include "core/axis.h"

#include <cctype>

namespace boneless {

std::optional<SignedAxis> parse_axis(std::string_view s) {
  int sign = 1;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1 : 1;
    s.remove_prefix(1);
  }
  if (s.size() != 1) return std::nullopt;
  const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  if (c < 'x' || c > 'z') return std::nullopt;
  return SignedAxis{c - 'x', sign};
}

std::string to_string(SignedAxis a) { return std::string(a.sign < 0 ? "-" : "+") + static_cast<char>('X' + a.axis); }

}  // namespace boneless
