#include "mocap_io/byte_source.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace boneless::mocap {
namespace {

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::filesystem::path& path) : ByteSource(path.string()) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(name(), "", "is a directory, not a file");
    in_.open(path, std::ios::binary);
    if (!in_) throw InputError(name(), "", "cannot open file for reading");
    in_.seekg(0, std::ios::end);
    const auto end = in_.tellg();
    if (end < 0) throw InputError(name(), "", "cannot determine the file size");
    size_ = static_cast<std::uint64_t>(end);
  }
  std::uint64_t size() const override { return size_; }
  std::size_t read(std::uint64_t offset, void* dst, std::size_t n) override {
    if (offset >= size_ || n == 0) return 0;
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(n, size_ - offset));
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(offset));
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(want));
    const auto got = in_.gcount();
    if (got != static_cast<std::streamsize>(want)) throw InputError(name(), at_byte(offset), "read error");
    return want;
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(std::vector<std::uint8_t> bytes, std::string name) : ByteSource(std::move(name)), bytes_(std::move(bytes)) {}
  std::uint64_t size() const override { return bytes_.size(); }
  std::size_t read(std::uint64_t offset, void* dst, std::size_t n) override {
    if (offset >= bytes_.size() || n == 0) return 0;
    const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(n, bytes_.size() - offset));
    std::memcpy(dst, bytes_.data() + offset, want);
    return want;
  }

 private:
  std::vector<std::uint8_t> bytes_;
};

}  // namespace

std::unique_ptr<ByteSource> open_file_source(const std::filesystem::path& path) {
  return std::make_unique<FileSource>(path);
}

std::unique_ptr<ByteSource> memory_source(std::vector<std::uint8_t> bytes, std::string name) {
  return std::make_unique<MemorySource>(std::move(bytes), std::move(name));
}

}  // namespace boneless::mocap
