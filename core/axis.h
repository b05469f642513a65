// Signed coordinate axes: a mesh's or a clip's up, written "+y", "-z", ...
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/types.h"

namespace boneless {

// A signed coordinate axis (axis 0 x, 1 y, 2 z; sign +1 or -1).
struct SignedAxis {
  int axis = 1;
  int sign = 1;
  Vec3d vector() const {
    Vec3d v = Vec3d::Zero();
    v[axis] = sign;
    return v;
  }
  bool operator==(const SignedAxis&) const = default;
};

// Parses "x", "+y", "-z" (case-insensitive); nullopt otherwise.
std::optional<SignedAxis> parse_axis(std::string_view s);
// "+X", "-Z", ...
std::string to_string(SignedAxis a);

}  // namespace boneless
