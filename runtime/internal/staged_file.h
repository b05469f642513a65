// A file written in pieces beside its target and renamed over it only when complete: the
// streaming writers' counterpart of core/atomic_file.h (which wants the whole output at once).
// Internal to the animation writers.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "core/error.h"

namespace boneless::runtime::detail {

class StagedFile {
 public:
  // Creates `target` + ".tmp-<pid>-<tag>". Throws InputError naming target when it cannot.
  explicit StagedFile(std::filesystem::path target, const std::string& tag = "")
      : target_(std::move(target)) {
    temp_ = target_;
    temp_ += ".tmp-" + std::to_string(::getpid()) + (tag.empty() ? "" : "-" + tag);
    out_.open(temp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw InputError(target_.string(), "", "cannot create the temporary file " + temp_.string());
  }
  ~StagedFile() {
    if (!done_) {
      out_.close();
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    }
  }
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;

  std::ofstream& stream() { return out_; }
  void write(std::string_view bytes) {
    out_.write(bytes.data(), std::streamsize(bytes.size()));
    check("write failed (disk full?)");
  }
  void check(const char* what) {
    if (!out_) throw InputError(target_.string(), "", what);
  }
  // Appends the whole of another staged file (closing it for writing first).
  void append(StagedFile& other) {
    other.out_.close();
    std::ifstream in(other.temp_, std::ios::binary);
    if (!in) throw InputError(target_.string(), "", "cannot reopen " + other.temp_.string());
    out_ << in.rdbuf();
    check("write failed (disk full?)");
  }
  // Flushes, closes and renames over the target.
  void commit() {
    out_.flush();
    check("write failed (disk full?)");
    out_.close();
    if (!out_) throw InputError(target_.string(), "", "close failed");
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec) throw InputError(target_.string(), "", "cannot rename the temporary file: " + ec.message());
    done_ = true;
  }
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temp() const { return temp_; }

 private:
  std::filesystem::path target_, temp_;
  std::ofstream out_;
  bool done_ = false;
};

}  // namespace boneless::runtime::detail
