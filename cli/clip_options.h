// The options every rig + clip command shares (play, render, export).
#pragma once

#include <CLI/CLI.hpp>

#include "pipeline/playback.h"

namespace boneless::cli {

// Adds RIG CLIP, --frames, --scale, --up, --align-frame, --threads, filling `request`.
void add_clip_options(CLI::App& sub, pipeline::PlaybackRequest& request);

}  // namespace boneless::cli
