#pragma once
// Image files named on a command line (detect, check-mirrors): folders expanded, and a config whose image
// source reads exactly those files (detect_command.cpp).
#include <humanpt/config.hpp>

#include <string>
#include <vector>

namespace humanpt::cli {

/// A folder stands for its images (sorted, not recursive); anything else is one file, taken literally (the
/// shell has expanded patterns already: "scan[1].png" is a file name). @throws InputError for a folder
/// without images.
std::vector<std::string> expand_images(const std::vector<std::string>& given);
/// `base` with its image source reading exactly `images` (paths relative to the working directory).
Config files_config(const Config& base, const std::vector<std::string>& images);

}  // namespace humanpt::cli
