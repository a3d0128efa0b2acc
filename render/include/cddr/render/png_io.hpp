// PNG read/write with libpng, for kept video frames and golden-image tests.
#pragma once

#include "cddr/render/backend.hpp"

#include <string>

namespace cddr::render {

/// Write `frame` as an 8-bit RGB PNG (alpha dropped). Throws naming the file.
void writePng(const std::string& path, const Frame& frame);
/// Read an 8-bit RGB or RGBA PNG into an RGBA frame. Throws naming the file.
Frame readPng(const std::string& path);

}  // namespace cddr::render
