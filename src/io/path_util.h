// File-name helpers shared by the readers and writers that choose a format by extension.
#pragma once
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace tinopt {

// ".PLY" -> ".ply"; "" when the name has no extension.
inline std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace tinopt
