// The rig file: versioned, little-endian binary, one CRC-32 per section and one over the header,
// validated on load (indices in range, every vertex placed exactly once and only from vertices
// placed before it), so a truncated or corrupt file is a clear InputError and never a crash.
// Nothing is recomputed on load beyond the weld-derived arrays (Rig::derive).
//
// Layout: header (32 bytes) = magic "BNLSRIG\0", u32 version, u32 section count, u64 file size,
// u32 header CRC (of the first 24 bytes), u32 zero; then sections, each u32 tag, u32 CRC of the
// payload, u64 payload size, payload. Tags: MESH, WELD, MARK, HIER, IMAG, ALGN, in that order.
// IMAG (version 2) = u32 byte count + the mesh's embedded base-colour image exactly as the source
// file stored it (PNG/JPEG; count 0 when none), so a rig from a GLB plays textured without the
// GLB. ALGN (version 3) = u8 has-up, i8 axis, i8 sign, u8 has-frame, i64 frame: the mesh's up axis
// and the clip frame the marker map was fitted on (Rig::mesh_up, Rig::align_frame). Version 1
// (no IMAG) and 2 (no ALGN) files still load, without those.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "solver/rig.h"

namespace boneless::solver {

constexpr std::uint32_t kRigFileVersion = 3;  // the version written; 1 to 3 are read

// The file's bytes (deterministic: the same rig gives the same bytes).
std::string serialize_rig(const Rig& rig);

// Parses and validates; throws InputError(file, "byte N" or "", reason) on any defect.
Rig parse_rig(std::string_view bytes, const std::string& file);

// Writes atomically (an existing file is untouched on failure). Throws InputError on I/O error.
void save_rig(const Rig& rig, const std::filesystem::path& path);

// Reads and parses; throws InputError for a missing, unreadable, truncated or corrupt file.
Rig load_rig(const std::filesystem::path& path);

// CRC-32 (IEEE 802.3, as zlib) of the bytes.
std::uint32_t crc32(std::string_view bytes);

}  // namespace boneless::solver
