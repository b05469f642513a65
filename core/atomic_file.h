// Writing output without ever destroying what was there: everything goes to a temporary file
// in the target's folder, which replaces the target (rename) only when writing succeeded.
#pragma once

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace boneless {

// Calls write(stream) on a temporary file beside `path`, flushes, and renames it over `path`.
// If write throws, or the stream fails, the temporary is removed, `path` is untouched, and
// the exception propagates (stream failures become InputError naming `path`).
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                           bool binary = true);

// Same for bytes already in memory.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace boneless
