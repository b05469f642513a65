// An in-memory MarkerStream for tests: frames produced by a function of the frame index.
#pragma once

#include <functional>

#include "mocap_io/marker_stream.h"

namespace boneless::mocap::test_util {

class FunctionStream final : public MarkerStream {
 public:
  using Fill = std::function<void(std::int64_t, MarkerFrame&)>;
  FunctionStream(std::vector<std::string> labels, std::int64_t frames, double rate, std::string units, Fill fill)
      : labels_(std::move(labels)), frames_(frames), rate_(rate), units_(std::move(units)), fill_(std::move(fill)) {}
  const std::vector<std::string>& labels() const override { return labels_; }
  double rate() const override { return rate_; }
  const std::string& units() const override { return units_; }
  std::int64_t frame_count() const override { return frames_; }
  void read(std::int64_t frame, MarkerFrame& out) override {
    ++reads;
    out.time = static_cast<double>(frame) / rate_;
    out.positions.assign(labels_.size(), Vec3f::Zero());
    out.valid.assign(labels_.size(), 1);
    fill_(frame, out);
  }
  using MarkerStream::read;
  std::int64_t reads = 0;

 private:
  std::vector<std::string> labels_;
  std::int64_t frames_;
  double rate_;
  std::string units_;
  Fill fill_;
};

}  // namespace boneless::mocap::test_util
