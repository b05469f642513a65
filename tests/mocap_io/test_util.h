// Helpers shared by the mocap_io tests: deterministic generated clips and a temporary folder.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "mocap_io/c3d_writer.h"

namespace boneless::mocap::test_util {

// A fresh folder under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("boneless_mocap_" + std::to_string(::getpid()) + "_" + (info ? std::string(info->name()) : "x"));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& n) const { return path_ / n; }

 private:
  std::filesystem::path path_;
};

// Smooth, distinct trajectory of point p at frame k (mm scale).
inline Vec3f point_at(std::int64_t k, std::size_t p) {
  const double t = static_cast<double>(k) * 0.01, q = static_cast<double>(p);
  return Vec3f(static_cast<float>(100.0 * std::sin(t + q) + 3.0 * q), static_cast<float>(50.0 * std::cos(0.7 * t + q) - 2.0 * q),
               static_cast<float>(900.0 + q + 20.0 * std::sin(1.3 * t)));
}

// Point p is invalid at frame k in a deterministic pattern (about 1 in 11).
inline bool invalid_at(std::int64_t k, std::size_t p) { return (k * 7 + static_cast<std::int64_t>(p) * 3) % 11 == 0; }

inline std::vector<std::string> make_labels(std::size_t n) {
  std::vector<std::string> l;
  for (std::size_t i = 0; i < n; ++i) l.push_back("M" + std::to_string(i));
  return l;
}

// Frame source writing point_at / invalid_at and analog sample s of channel c = k + 10 s + c.
inline C3dFrameSource generated_source(const C3dWriteSpec& spec) {
  const std::size_t words = static_cast<std::size_t>(spec.analog_channels) * spec.analog_samples_per_frame;
  return [words](std::int64_t k, C3dFrame& f) {
    for (std::size_t p = 0; p < f.xyz.size(); ++p) {
      f.xyz[p] = point_at(k, p);
      f.valid[p] = invalid_at(k, p) ? 0 : 1;
    }
    f.analog_raw.resize(words);
    for (std::size_t a = 0; a < words; ++a) f.analog_raw[a] = static_cast<float>((k % 1000) + static_cast<std::int64_t>(a));
  };
}

}  // namespace boneless::mocap::test_util
