// MP4 (and MKV/MOV) through the ffmpeg program; see video_writer.h.
#include "runtime/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "core/error.h"

extern char** environ;

namespace boneless::runtime {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

std::filesystem::path find_ffmpeg() {
  if (const char* env = std::getenv("BONELESS_FFMPEG"); env && *env) {
    if (::access(env, X_OK) == 0) return env;
    return {};
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / "ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

VideoWriter::VideoWriter(std::filesystem::path path, std::uint32_t width, std::uint32_t height, double fps, int crf)
    : path_(std::move(path)), width_(width), height_(height) {
  const std::string ext = lower_extension(path_);
  std::string container;
  if (ext == ".mp4") container = "mp4";
  else if (ext == ".mkv") container = "matroska";
  else if (ext == ".mov") container = "mov";
  else throw InputError(path_.string(), "", "unsupported video extension '" + ext + "' (use .mp4, .mkv or .mov)");
  if (width == 0 || height == 0 || width % 2 || height % 2)
    throw InputError(path_.string(), "", "video size must be even in both dimensions (yuv420p), got " +
                                             std::to_string(width) + "x" + std::to_string(height));
  if (!(fps > 0 && fps <= 1000)) throw InputError(path_.string(), "", "video frame rate must be in (0, 1000]");
  const std::filesystem::path ffmpeg = find_ffmpeg();
  if (ffmpeg.empty())
    throw std::runtime_error("ffmpeg not found: install it (apt-get install ffmpeg) or write PNG frames instead");

  // A dead ffmpeg must turn into an error from write(), not a SIGPIPE killing the process.
  struct sigaction current{};
  if (sigaction(SIGPIPE, nullptr, &current) == 0 && current.sa_handler == SIG_DFL) signal(SIGPIPE, SIG_IGN);

  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  temp_ = path_;
  temp_ += suffix;
  log_ = path_;
  log_ += suffix + ".log";
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {ffmpeg.string(), "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-r", rate, "-i", "pipe:0",
                                   "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", std::to_string(crf),
                                   "-pix_fmt", "yuv420p", "-f", container, temp_.string()};
  if (container == "mp4") args.insert(args.end() - 3, {"-movflags", "+faststart"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw InputError(path_.string(), "", "cannot create a pipe to ffmpeg");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw std::runtime_error("cannot start ffmpeg (" + std::string(std::strerror(rc)) + "): apt-get install ffmpeg");
  }
  pipe_ = fds[1];
}

VideoWriter::~VideoWriter() {
  if (!closed_) abort();
}

void VideoWriter::abort() {
  if (pipe_ >= 0) ::close(pipe_), pipe_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  std::error_code ec;
  std::filesystem::remove(temp_, ec);
  std::filesystem::remove(log_, ec);
  closed_ = true;
}

std::string VideoWriter::ffmpeg_log_tail() const {
  std::ifstream in(log_);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last.empty() ? "no message" : last;
}

void VideoWriter::write_frame(const RgbaImage& frame) {
  if (closed_) throw std::logic_error("VideoWriter::write_frame after close");
  if (frame.width != width_ || frame.height != height_ || frame.pixels.size() != std::size_t(width_) * height_ * 4)
    throw std::invalid_argument("VideoWriter::write_frame: frame size differs from the video size");
  const std::uint8_t* p = frame.pixels.data();
  std::size_t left = frame.pixels.size();
  while (left > 0) {
    const ssize_t n = ::write(pipe_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = "ffmpeg stopped at frame " + std::to_string(frames_) + ": " + ffmpeg_log_tail();
      abort();
      throw InputError(path_.string(), "", why);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  ++frames_;
}

void VideoWriter::close() {
  if (closed_) return;
  ::close(pipe_);
  pipe_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = "ffmpeg failed: " + ffmpeg_log_tail();
    abort();
    throw InputError(path_.string(), "", why);
  }
  std::error_code ec;
  std::filesystem::remove(log_, ec);
  std::filesystem::rename(temp_, path_, ec);
  closed_ = true;
  if (ec) {
    std::filesystem::remove(temp_, ec);
    throw InputError(path_.string(), "", "cannot rename the finished video: " + ec.message());
  }
}

}  // namespace boneless::runtime
