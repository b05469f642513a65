// Random-access bytes of one input (a file on disk or a buffer in memory), so the readers
// stream frames on demand and the fuzzers can feed them memory without touching the disk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace boneless::mocap {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Total size in bytes.
  virtual std::uint64_t size() const = 0;
  // Copies up to `n` bytes starting at `offset` into `dst`; returns how many were copied
  // (fewer only at the end of the input, 0 when offset >= size()). Never throws for ranges.
  virtual std::size_t read(std::uint64_t offset, void* dst, std::size_t n) = 0;
  // The name used in error messages (the path, or "<memory>").
  const std::string& name() const { return name_; }

 protected:
  explicit ByteSource(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
};

// Opens `path` for reading; throws InputError naming the file when it cannot be opened.
std::unique_ptr<ByteSource> open_file_source(const std::filesystem::path& path);

// Wraps a copy of `bytes`; `name` appears in error messages.
std::unique_ptr<ByteSource> memory_source(std::vector<std::uint8_t> bytes, std::string name = "<memory>");

}  // namespace boneless::mocap
