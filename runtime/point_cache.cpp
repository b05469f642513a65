// PC2 point-cache writer (streaming, atomic rename) and reader; see point_cache.h.
#include "runtime/point_cache.h"

#include <unistd.h>

#include <bit>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include "core/error.h"

namespace boneless::runtime {
namespace {

constexpr char kMagic[12] = {'P', 'O', 'I', 'N', 'T', 'C', 'A', 'C', 'H', 'E', '2', '\0'};
constexpr std::size_t kHeaderBytes = 32;

template <typename T>
void put_le(char* dst, T value) {
  static_assert(sizeof(T) == 4);
  std::uint32_t u;
  std::memcpy(&u, &value, 4);
  for (int i = 0; i < 4; ++i) dst[i] = static_cast<char>((u >> (8 * i)) & 0xff);
}

template <typename T>
T get_le(const char* src) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= std::uint32_t(static_cast<unsigned char>(src[i])) << (8 * i);
  T value;
  std::memcpy(&value, &u, 4);
  return value;
}

void encode_header(char* h, std::uint32_t points, float start, float rate, std::uint32_t samples) {
  std::memcpy(h, kMagic, 12);
  put_le<std::int32_t>(h + 12, 1);
  put_le<std::int32_t>(h + 16, static_cast<std::int32_t>(points));
  put_le<float>(h + 20, start);
  put_le<float>(h + 24, rate);
  put_le<std::int32_t>(h + 28, static_cast<std::int32_t>(samples));
}

}  // namespace

Pc2Writer::Pc2Writer(std::filesystem::path path, std::uint32_t point_count, float start_frame, float sample_rate)
    : path_(std::move(path)), points_(point_count) {
  if (point_count == 0) throw InputError(path_.string(), "", "a point cache needs at least one point");
  temp_ = path_;
  temp_ += ".tmp-" + std::to_string(::getpid());
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw InputError(path_.string(), "", "cannot create the temporary file " + temp_.string());
  char h[kHeaderBytes];
  encode_header(h, point_count, start_frame, sample_rate, 0);
  out_.write(h, kHeaderBytes);
  if (!out_) throw InputError(path_.string(), "", "write failed");
  buffer_.resize(std::size_t(point_count) * 12);
}

Pc2Writer::~Pc2Writer() {
  if (!closed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void Pc2Writer::write_frame(std::span<const Vec3f> points) {
  if (closed_) throw std::logic_error("Pc2Writer::write_frame after close");
  if (points.size() != points_) throw std::invalid_argument("Pc2Writer::write_frame: wrong number of points");
  char* b = buffer_.data();
  for (const Vec3f& p : points) {
    put_le<float>(b, p.x());
    put_le<float>(b + 4, p.y());
    put_le<float>(b + 8, p.z());
    b += 12;
  }
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  if (!out_) throw InputError(path_.string(), "frame " + std::to_string(samples_), "write failed (disk full?)");
  ++samples_;
}

void Pc2Writer::close() {
  if (closed_) return;
  char count[4];
  put_le<std::int32_t>(count, static_cast<std::int32_t>(samples_));
  out_.seekp(28);
  out_.write(count, 4);
  out_.flush();
  if (!out_) throw InputError(path_.string(), "", "write failed while finishing the point cache");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec) throw InputError(path_.string(), "", "cannot rename the finished point cache: " + ec.message());
  closed_ = true;
}

Pc2Reader::Pc2Reader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw InputError(path.string(), "", "cannot open point cache");
  char h[kHeaderBytes];
  in_.read(h, kHeaderBytes);
  if (in_.gcount() != static_cast<std::streamsize>(kHeaderBytes))
    throw InputError(path.string(), at_byte(static_cast<std::uint64_t>(in_.gcount())), "truncated PC2 header");
  if (std::memcmp(h, kMagic, 12) != 0) throw InputError(path.string(), at_byte(0), "not a PC2 file (bad magic)");
  const std::int32_t version = get_le<std::int32_t>(h + 12);
  if (version != 1) throw InputError(path.string(), at_byte(12), "unsupported PC2 version " + std::to_string(version));
  const std::int32_t points = get_le<std::int32_t>(h + 16);
  const std::int32_t samples = get_le<std::int32_t>(h + 28);
  if (points <= 0) throw InputError(path.string(), at_byte(16), "PC2 point count must be positive");
  if (samples < 0) throw InputError(path.string(), at_byte(28), "negative PC2 sample count");
  header_.point_count = static_cast<std::uint32_t>(points);
  header_.start_frame = get_le<float>(h + 20);
  header_.sample_rate = get_le<float>(h + 24);
  header_.sample_count = static_cast<std::uint32_t>(samples);
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  const std::uint64_t per_sample = std::uint64_t(header_.point_count) * 12;
  if (ec || size < kHeaderBytes || (size - kHeaderBytes) / per_sample < header_.sample_count)
    throw InputError(path.string(), at_byte(ec ? 0 : size),
                     "truncated PC2 file: header promises " + std::to_string(header_.sample_count) + " samples of " +
                         std::to_string(header_.point_count) + " points");
}

std::vector<Vec3f> Pc2Reader::read_frame(std::uint32_t index) {
  if (index >= header_.sample_count) throw std::out_of_range("Pc2Reader::read_frame: sample index out of range");
  const std::uint64_t offset = kHeaderBytes + std::uint64_t(header_.point_count) * 12 * index;
  std::vector<char> bytes(std::size_t(header_.point_count) * 12);
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  in_.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (in_.gcount() != static_cast<std::streamsize>(bytes.size()))
    throw InputError(path_.string(), at_byte(offset), "truncated PC2 sample");
  std::vector<Vec3f> points(header_.point_count);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const char* p = bytes.data() + 12 * i;
    points[i] = Vec3f(get_le<float>(p), get_le<float>(p + 4), get_le<float>(p + 8));
  }
  return points;
}

PointCache read_pc2(const std::filesystem::path& path) {
  Pc2Reader reader(path);
  PointCache cache;
  cache.header = reader.header();
  cache.frames.reserve(cache.header.sample_count);
  for (std::uint32_t i = 0; i < cache.header.sample_count; ++i) cache.frames.push_back(reader.read_frame(i));
  return cache;
}

}  // namespace boneless::runtime
