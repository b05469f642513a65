// The Princeton Segmentation Benchmark's .seg format (Chen et al. 2009): one line per face, in
// the mesh's face order (after triangulation), holding that face's segment number, 0..K-1.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace boneless::shuffler {

// Reads a .seg file. Blank lines at the end are allowed; anything else that is not one
// non-negative integer per line, or (when expected_faces is not kNoCount) a line count other
// than expected_faces, throws InputError(file, "line N", reason). Labels are returned as
// written (not renumbered).
constexpr std::size_t kNoCount = static_cast<std::size_t>(-1);
std::vector<std::uint32_t> read_seg(const std::filesystem::path& file, std::size_t expected_faces = kNoCount);

// Writes labels one per line, atomically (an existing file is replaced only on success).
void write_seg(const std::filesystem::path& file, const std::vector<std::uint32_t>& labels);

}  // namespace boneless::shuffler
