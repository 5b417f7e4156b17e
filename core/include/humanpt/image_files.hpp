#pragma once
// Which files are images, and the images of a folder: one list shared by the image-source plugin (config
// `files:` entries) and the host (`humanpt detect FOLDER`).
#include <string>
#include <vector>

namespace humanpt {

/// True when the extension (any case) is one of png jpg jpeg bmp tif tiff pgm ppm pnm.
bool has_image_extension(const std::string& path);
/// "png jpg jpeg bmp tif tiff pgm ppm pnm", for messages.
std::string image_extensions_text();
/// The regular files with an image extension directly in `folder`, as file names (no folder), sorted.
/// An unreadable folder gives an empty list.
std::vector<std::string> image_files_in(const std::string& folder);

}  // namespace humanpt
