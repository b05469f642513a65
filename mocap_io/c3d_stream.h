// MarkerStream over a C3D file: the file's points, in POINT:UNITS, valid where the residual
// word is >= 0. Unlabelled points are named "point<N>" (1-based).
#pragma once

#include "mocap_io/c3d_reader.h"
#include "mocap_io/marker_stream.h"

namespace boneless::mocap {

class C3dMarkerStream final : public MarkerStream {
 public:
  // Throws InputError when the file is not a readable C3D.
  explicit C3dMarkerStream(const std::filesystem::path& path);
  explicit C3dMarkerStream(C3dReader reader);

  const std::vector<std::string>& labels() const override { return labels_; }
  double rate() const override { return reader_.info().rate; }
  const std::string& units() const override { return reader_.info().units; }
  std::int64_t frame_count() const override { return reader_.info().frames; }
  void read(std::int64_t frame, MarkerFrame& out) override;
  using MarkerStream::read;

  const C3dReader& reader() const { return reader_; }

 private:
  C3dReader reader_;
  std::vector<std::string> labels_;
  C3dFrame frame_;
};

}  // namespace boneless::mocap
