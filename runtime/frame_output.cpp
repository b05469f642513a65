// Video or PNG-sequence output of rendered frames (see frame_output.h).
#include "runtime/frame_output.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "runtime/video_writer.h"

namespace boneless::runtime {
namespace {

class VideoOutput final : public FrameOutput {
 public:
  VideoOutput(const std::filesystem::path& path, std::uint32_t w, std::uint32_t h, double fps) : writer_(path, w, h, fps) {}
  void write(std::size_t, const RgbaImage& image) override { writer_.write_frame(image); }
  void close() override { writer_.close(); }

 private:
  VideoWriter writer_;
};

class PngSequence final : public FrameOutput {
 public:
  explicit PngSequence(std::string pattern) : pattern_(std::move(pattern)) {}
  void write(std::size_t frame, const RgbaImage& image) override { write_png(image, expand_frame_pattern(pattern_, frame)); }
  void close() override {}

 private:
  std::string pattern_;
};

}  // namespace

std::string expand_frame_pattern(const std::string& pattern, std::size_t frame) {
  std::string out;
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      out += '%';
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    int width = 0;
    bool zero = false;
    if (j < pattern.size() && pattern[j] == '0') zero = true, ++j;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) && width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || pattern[j] != 'd')
      throw InputError(pattern, "", "frame pattern may only contain %d or %0Nd (e.g. out_%05d.png)");
    std::string digits = std::to_string(frame);
    if (static_cast<int>(digits.size()) < width) digits.insert(0, width - digits.size(), zero ? '0' : ' ');
    out += digits;
    ++conversions;
    i = j;
  }
  if (conversions != 1)
    throw InputError(pattern, "", "an image sequence needs exactly one frame number (%d or %05d), e.g. out_%05d.png");
  return out;
}

std::unique_ptr<FrameOutput> open_frame_output(const std::filesystem::path& path, std::uint32_t width,
                                               std::uint32_t height, double fps) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".mp4" || ext == ".mkv" || ext == ".mov") return std::make_unique<VideoOutput>(path, width, height, fps);
  if (ext != ".png")
    throw InputError(path.string(), "", "unsupported output '" + ext + "': use .mp4, .mkv, .mov or out_%05d.png");
  expand_frame_pattern(path.string(), 0);  // validates the pattern now, before any rendering
  return std::make_unique<PngSequence>(path.string());
}

}  // namespace boneless::runtime
