// `boneless inspect` for motion files (.c3d, .bvh); cli/cmd_inspect.cpp dispatches here.
#pragma once

#include <filesystem>
#include <string>

namespace boneless::cli {

// True for paths ending in .c3d or .bvh (case-insensitive).
bool is_mocap_path(const std::filesystem::path& path);

// Prints the readable summary (or, with json, the JSON object of mocap_io/inspect.h) of `file`
// to stdout; `frames` is "A:B" (0-based, B exclusive; "A:" / ":B" allowed) or "" for none.
// Returns the exit code (kExitOk); throws InputError for unreadable files or a bad range.
int inspect_mocap(const std::filesystem::path& file, bool json, const std::string& frames);

}  // namespace boneless::cli
