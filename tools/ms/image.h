// A blank FAT image like a Sony AIBO programming Memory Stick (32 MB,
// FAT12, 16 KB clusters, an empty OPEN-R folder), made with mtools.
#pragma once

#include <cstdint>
#include <string>

namespace hakobu::ms {

// Writes the image at `path`.  An existing file is replaced only if it is
// itself a FAT image (never some other file).  False with a reason.
bool makeBlankImage(const std::string& path, std::uint64_t bytes, std::string* error);

}  // namespace hakobu::ms
