// Byte-level decoding of C3D numbers in the three processor formats (Intel, DEC, MIPS).
// Shared by the reader and the writer so that both agree on what a DEC float is.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "mocap_io/c3d_reader.h"

namespace boneless::mocap::c3d {

inline std::uint16_t u16(const std::uint8_t* p, C3dProcessor proc) {
  if (proc == C3dProcessor::kMips) return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

inline std::int16_t i16(const std::uint8_t* p, C3dProcessor proc) {
  return static_cast<std::int16_t>(u16(p, proc));
}

// VAX F-float: 16-bit words in little-endian order, the first word holding sign, exponent
// (bias 128, hidden bit 0.1b) and the high mantissa bits. Exponent 0 means zero.
inline float dec_to_float(const std::uint8_t* p) {
  const std::uint32_t bits = static_cast<std::uint32_t>(p[2]) | (static_cast<std::uint32_t>(p[3]) << 8) |
                             (static_cast<std::uint32_t>(p[0]) << 16) | (static_cast<std::uint32_t>(p[1]) << 24);
  const int exponent = static_cast<int>((bits >> 23) & 0xffu);
  if (exponent == 0) return 0.0f;
  const double mantissa = 1.0 + static_cast<double>(bits & 0x7fffffu) / 8388608.0;
  const double v = std::ldexp(mantissa, exponent - 129);
  return static_cast<float>((bits >> 31) ? -v : v);
}

inline void float_to_dec(float value, std::uint8_t* p) {
  std::uint32_t bits = 0;
  if (value != 0.0f && std::isfinite(value)) {
    int e = 0;
    const double m = std::frexp(static_cast<double>(std::fabs(value)), &e);  // m in [0.5, 1)
    int exponent = e + 128;
    std::uint32_t mant = static_cast<std::uint32_t>(std::llround((m * 2.0 - 1.0) * 8388608.0));
    if (mant >= 8388608u) {
      mant = 0;
      ++exponent;
    }
    if (exponent > 0 && exponent < 256) bits = (value < 0 ? 0x80000000u : 0u) | (static_cast<std::uint32_t>(exponent) << 23) | mant;
  }
  p[2] = static_cast<std::uint8_t>(bits);
  p[3] = static_cast<std::uint8_t>(bits >> 8);
  p[0] = static_cast<std::uint8_t>(bits >> 16);
  p[1] = static_cast<std::uint8_t>(bits >> 24);
}

inline float f32(const std::uint8_t* p, C3dProcessor proc) {
  if (proc == C3dProcessor::kDec) return dec_to_float(p);
  std::uint32_t bits;
  if (proc == C3dProcessor::kMips)
    bits = (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
           (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
  else
    bits = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
           (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
  float f;
  std::memcpy(&f, &bits, 4);
  return f;
}

inline void put_u16(std::uint16_t v, std::uint8_t* p, C3dProcessor proc) {
  if (proc == C3dProcessor::kMips) {
    p[0] = static_cast<std::uint8_t>(v >> 8);
    p[1] = static_cast<std::uint8_t>(v);
  } else {
    p[0] = static_cast<std::uint8_t>(v);
    p[1] = static_cast<std::uint8_t>(v >> 8);
  }
}

inline void put_f32(float v, std::uint8_t* p, C3dProcessor proc) {
  if (proc == C3dProcessor::kDec) return float_to_dec(v, p);
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  if (proc == C3dProcessor::kMips) {
    p[0] = static_cast<std::uint8_t>(bits >> 24);
    p[1] = static_cast<std::uint8_t>(bits >> 16);
    p[2] = static_cast<std::uint8_t>(bits >> 8);
    p[3] = static_cast<std::uint8_t>(bits);
  } else {
    p[0] = static_cast<std::uint8_t>(bits);
    p[1] = static_cast<std::uint8_t>(bits >> 8);
    p[2] = static_cast<std::uint8_t>(bits >> 16);
    p[3] = static_cast<std::uint8_t>(bits >> 24);
  }
}

}  // namespace boneless::mocap::c3d
