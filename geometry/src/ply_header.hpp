#pragma once
// The header of a PLY file (ascii or binary), read by irk's own cloud reader and checked before a
// PLY mesh goes to assimp: assimp sizes its arrays by the header's counts before it reads the data,
// so a 200-byte file promising 2.5e8 vertices took 3 to 12 GB.

#include <cstdint>
#include <string>
#include <vector>

namespace irk::geometry {

struct PlyHeader {
  struct Property {
    std::string name;
    int size = 0;  ///< Bytes of the scalar; of the count, for a list.
    char kind = 'F';
    bool list = false;
  };
  struct Element {
    std::string name;
    std::size_t count = 0;
    std::vector<Property> properties;
  };
  std::string format;  ///< ascii, binary_little_endian or binary_big_endian.
  std::vector<Element> elements;
  std::size_t data_start = 0;  ///< Offset of the first byte after end_header.
  int lines = 0;               ///< Lines of the header.
};

/// Reads the header at the start of `data` (the file, or at least its header).
/// @throws InputError naming `path` and the header line for anything malformed.
PlyHeader readPlyHeader(const std::string& path, const std::string& data);

/// Checks that the elements the header promises can fit in the `bytes` after the header.
/// @throws InputError naming `path`, the element, its count and the bytes there are.
void checkPlyCountsFit(const std::string& path, const PlyHeader& header, std::uintmax_t bytes);

}  // namespace irk::geometry
