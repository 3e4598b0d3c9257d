#include "irk/geometry/point_cloud.hpp"

#include <liblzf/lzf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "irk/errors.hpp"
#include "irk/files.hpp"
#include "ply_header.hpp"

namespace irk::geometry {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

std::string readAll(const std::string& path) {
  requireRegularFile(path, FileLimits::kData, "a point-cloud");
  std::ifstream file(path, std::ios::binary);
  if (!file) fail(path, "cannot be read");
  std::ostringstream s;
  s << file.rdbuf();
  return s.str();
}

void addPoint(PointCloud& cloud, double x, double y, double z) {
  // Finite as stored: a double beyond the float range would become inf (found by fuzzing).
  constexpr double kMax = std::numeric_limits<float>::max();
  if (std::abs(x) <= kMax && std::abs(y) <= kMax && std::abs(z) <= kMax) {
    cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  } else {
    ++cloud.dropped;
  }
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream s(line);
  std::vector<std::string> out;
  std::string token;
  while (s >> token) out.push_back(token);
  return out;
}

bool parseNumber(const std::string& text, double& value) {
  if (text == "nan" || text == "NaN" || text == "-nan") {
    value = NAN;
    return true;
  }
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

unsigned long parseCount(const std::string& path, const std::string& key, const std::string& text) {
  char* end = nullptr;
  const unsigned long value = std::strtoul(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || text[0] == '-') {
    fail(path, "header " + key + ": expected a non-negative integer, got '" + text + "'");
  }
  return value;
}

// Reads a scalar of PCD/PLY type (size in bytes, kind 'F', 'I' or 'U') at p (little endian host).
double readScalar(const unsigned char* p, int size, char kind, bool swap = false) {
  unsigned char buffer[8];
  std::memcpy(buffer, p, static_cast<std::size_t>(size));
  if (swap) std::reverse(buffer, buffer + size);
  switch (kind) {
    case 'F':
      if (size == 4) {
        float f;
        std::memcpy(&f, buffer, 4);
        return f;
      }
      if (size == 8) {
        double d;
        std::memcpy(&d, buffer, 8);
        return d;
      }
      return std::numeric_limits<double>::quiet_NaN();  // no such float; the headers reject it
    case 'I':
      if (size == 1) return static_cast<std::int8_t>(buffer[0]);
      if (size == 2) {
        std::int16_t v;
        std::memcpy(&v, buffer, 2);
        return v;
      }
      if (size == 4) {
        std::int32_t v;
        std::memcpy(&v, buffer, 4);
        return v;
      } else {
        std::int64_t v;
        std::memcpy(&v, buffer, 8);
        return static_cast<double>(v);
      }
    default:
      if (size == 1) return buffer[0];
      if (size == 2) {
        std::uint16_t v;
        std::memcpy(&v, buffer, 2);
        return v;
      }
      if (size == 4) {
        std::uint32_t v;
        std::memcpy(&v, buffer, 4);
        return v;
      } else {
        std::uint64_t v;
        std::memcpy(&v, buffer, 8);
        return static_cast<double>(v);
      }
  }
}

}  // namespace

PointCloud readPcd(const std::string& path) {
  const std::string data = readAll(path);
  PointCloud cloud;
  cloud.source = path;
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  unsigned long points = 0;
  bool have_points = false;
  std::string mode;
  std::size_t pos = 0;
  int line_number = 0;
  while (pos < data.size() && mode.empty()) {
    const std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) fail(path, "header ends before its DATA line");
    std::string line = data.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> t = split(line);
    if (t.empty()) continue;
    const std::string& key = t[0];
    const std::string where = "header line " + std::to_string(line_number) + " (" + key + ")";
    if (key == "VERSION") continue;
    if (key == "FIELDS") {
      fields.assign(t.begin() + 1, t.end());
    } else if (key == "SIZE") {
      sizes.clear();
      for (std::size_t k = 1; k < t.size(); ++k) {
        const unsigned long s = parseCount(path, "SIZE", t[k]);
        if (s != 1 && s != 2 && s != 4 && s != 8) fail(path, where + ": expected sizes 1, 2, 4 or 8, got " + t[k]);
        sizes.push_back(static_cast<int>(s));
      }
    } else if (key == "TYPE") {
      types.clear();
      for (std::size_t k = 1; k < t.size(); ++k) {
        if (t[k] != "F" && t[k] != "I" && t[k] != "U") fail(path, where + ": expected F, I or U, got '" + t[k] + "'");
        types.push_back(t[k][0]);
      }
    } else if (key == "COUNT") {
      counts.clear();
      for (std::size_t k = 1; k < t.size(); ++k) counts.push_back(static_cast<int>(parseCount(path, "COUNT", t[k])));
    } else if (key == "WIDTH" && t.size() == 2) {
      cloud.width = parseCount(path, "WIDTH", t[1]);
    } else if (key == "HEIGHT" && t.size() == 2) {
      cloud.height = parseCount(path, "HEIGHT", t[1]);
    } else if (key == "POINTS" && t.size() == 2) {
      points = parseCount(path, "POINTS", t[1]);
      have_points = true;
    } else if (key == "VIEWPOINT") {
      if (t.size() != 8) fail(path, where + ": expected 7 numbers (tx ty tz qw qx qy qz)");
      double v[7];
      for (int k = 0; k < 7; ++k) {
        if (!parseNumber(t[k + 1], v[k])) fail(path, where + ": expected a number, got '" + t[k + 1] + "'");
      }
      cloud.sensor_origin = Eigen::Vector3d(v[0], v[1], v[2]);
      cloud.sensor_orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]);
      if (cloud.sensor_orientation.norm() < 1e-9) fail(path, where + ": the orientation quaternion is zero");
      cloud.sensor_orientation.normalize();
    } else if (key == "DATA" && t.size() == 2) {
      mode = t[1];
      if (mode != "ascii" && mode != "binary" && mode != "binary_compressed") {
        fail(path, where + ": expected ascii, binary or binary_compressed, got '" + mode + "'");
      }
    } else {
      fail(path, where + ": unknown or malformed header line '" + line + "'");
    }
  }
  if (mode.empty()) fail(path, "no DATA line: not a PCD file");
  if (fields.empty()) fail(path, "header: no FIELDS line");
  if (sizes.size() != fields.size() || types.size() != fields.size()) {
    fail(path, "header: FIELDS, SIZE and TYPE must have as many entries (" + std::to_string(fields.size()) +
                   ", " + std::to_string(sizes.size()) + ", " + std::to_string(types.size()) + ")");
  }
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) fail(path, "header: COUNT must have one entry per field");
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (types[k] == 'F' && sizes[k] != 4 && sizes[k] != 8) {  // found by fuzzing: SIZE 2 with TYPE F
      fail(path, "header: field '" + fields[k] + "' has TYPE F and SIZE " + std::to_string(sizes[k]) +
                     ": expected SIZE 4 or 8 for floating point");
    }
  }
  if (!have_points) points = cloud.width * cloud.height;
  if (cloud.width * cloud.height != points) {
    fail(path, "header: WIDTH x HEIGHT (" + std::to_string(cloud.width) + " x " +
                   std::to_string(cloud.height) + ") does not match POINTS " + std::to_string(points));
  }
  int fx = -1, fy = -1, fz = -1;
  std::vector<std::size_t> offset(fields.size());
  std::size_t record = 0;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (fields[k] == "x") fx = static_cast<int>(k);
    if (fields[k] == "y") fy = static_cast<int>(k);
    if (fields[k] == "z") fz = static_cast<int>(k);
    offset[k] = record;
    record += static_cast<std::size_t>(sizes[k]) * static_cast<std::size_t>(counts[k]);
  }
  if (fx < 0 || fy < 0 || fz < 0) fail(path, "header: FIELDS has no x, y and z");
  for (int f : {fx, fy, fz}) {
    if (types[f] != 'F' || counts[f] != 1) fail(path, "field " + fields[f] + ": expected TYPE F with COUNT 1");
  }
  // Reserve only what the data can hold (found by fuzzing: a header promising 10^17 points made
  // the reader ask for that much memory before it saw the data).
  const std::size_t left = data.size() - std::min(data.size(), pos);
  cloud.points.reserve(std::min<std::size_t>(points, left / std::max<std::size_t>(record, 2)));

  if (mode == "ascii") {
    std::istringstream s(data.substr(pos));
    std::string line;
    std::size_t read = 0;
    std::size_t columns = 0;
    for (int c : counts) columns += static_cast<std::size_t>(c);
    std::vector<std::size_t> column_of(fields.size());
    for (std::size_t k = 0, c = 0; k < fields.size(); c += static_cast<std::size_t>(counts[k]), ++k) column_of[k] = c;
    while (read < points && std::getline(s, line)) {
      ++line_number;
      const std::vector<std::string> t = split(line);
      if (t.empty()) continue;
      if (t.size() < columns) {
        fail(path, "line " + std::to_string(line_number) + ": expected " + std::to_string(columns) +
                       " values, got " + std::to_string(t.size()));
      }
      double v[3];
      const int f3[3] = {fx, fy, fz};
      for (int k = 0; k < 3; ++k) {
        if (!parseNumber(t[column_of[f3[k]]], v[k])) {
          fail(path, "line " + std::to_string(line_number) + ": expected a number, got '" + t[column_of[f3[k]]] + "'");
        }
      }
      addPoint(cloud, v[0], v[1], v[2]);
      ++read;
    }
    if (read < points) {
      fail(path, "truncated: " + std::to_string(read) + " of " + std::to_string(points) + " points");
    }
    return cloud;
  }

  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data()) + pos;
  const std::size_t available = data.size() - pos;
  if (mode == "binary") {
    // PCL pads binary files; only a short file is an error.
    if (available < points * record) {
      fail(path, "truncated: binary data has " + std::to_string(available) + " bytes, expected " +
                     std::to_string(points * record));
    }
    for (std::size_t i = 0; i < points; ++i) {
      const unsigned char* p = bytes + i * record;
      addPoint(cloud, readScalar(p + offset[fx], sizes[fx], 'F'), readScalar(p + offset[fy], sizes[fy], 'F'),
               readScalar(p + offset[fz], sizes[fz], 'F'));
    }
    return cloud;
  }
  // binary_compressed: two uint32 (compressed, uncompressed size), then LZF data holding each field
  // for all points in turn (structure of arrays).
  if (available < 8) fail(path, "truncated: binary_compressed data has no size words");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, bytes, 4);
  std::memcpy(&uncompressed, bytes + 4, 4);
  if (uncompressed != points * record) {
    fail(path, "binary_compressed: uncompressed size " + std::to_string(uncompressed) + " does not match " +
                   std::to_string(points) + " points of " + std::to_string(record) + " bytes");
  }
  if (available - 8 < compressed) {
    fail(path, "truncated: binary_compressed data has " + std::to_string(available - 8) +
                   " bytes, the header word says " + std::to_string(compressed));
  }
  // LZF expands at most about 88 times (a 3-byte back reference yields up to 264 bytes): a larger
  // claim is corrupt, and must not become a huge allocation.
  if (static_cast<std::uint64_t>(uncompressed) > 100ull * compressed + 1024) {
    fail(path, "binary_compressed: LZF data is corrupt (claims " + std::to_string(uncompressed) + " bytes from " +
                   std::to_string(compressed) + ")");
  }
  std::vector<unsigned char> raw(uncompressed);
  const unsigned int got =
      uncompressed == 0 ? 0 : lzf_decompress(bytes + 8, compressed, raw.data(), uncompressed);
  if (got != uncompressed) fail(path, "binary_compressed: LZF data is corrupt");
  std::vector<std::size_t> field_start(fields.size());
  for (std::size_t k = 0, start = 0; k < fields.size(); ++k) {
    field_start[k] = start;
    start += points * static_cast<std::size_t>(sizes[k]) * static_cast<std::size_t>(counts[k]);
  }
  for (std::size_t i = 0; i < points; ++i) {
    addPoint(cloud, readScalar(raw.data() + field_start[fx] + i * sizes[fx], sizes[fx], 'F'),
             readScalar(raw.data() + field_start[fy] + i * sizes[fy], sizes[fy], 'F'),
             readScalar(raw.data() + field_start[fz] + i * sizes[fz], sizes[fz], 'F'));
  }
  return cloud;
}

PlyHeader readPlyHeader(const std::string& path, const std::string& data) {
  PlyHeader header;
  std::size_t& pos = header.data_start;
  int& line_number = header.lines;
  auto nextLine = [&]() {
    const std::size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) fail(path, "header ends before end_header");
    std::string line = data.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return line;
  };
  if (nextLine() != "ply") fail(path, "line 1: expected 'ply', not a PLY file");
  std::string& format = header.format;
  std::vector<PlyHeader::Element>& elements = header.elements;
  auto typeOf = [&](const std::string& t, int& size, char& kind) {
    static const struct {
      const char* name;
      int size;
      char kind;
    } table[] = {{"char", 1, 'I'},   {"int8", 1, 'I'},    {"uchar", 1, 'U'},  {"uint8", 1, 'U'},
                 {"short", 2, 'I'},  {"int16", 2, 'I'},   {"ushort", 2, 'U'}, {"uint16", 2, 'U'},
                 {"int", 4, 'I'},    {"int32", 4, 'I'},   {"uint", 4, 'U'},   {"uint32", 4, 'U'},
                 {"float", 4, 'F'},  {"float32", 4, 'F'}, {"double", 8, 'F'}, {"float64", 8, 'F'}};
    for (const auto& e : table) {
      if (t == e.name) {
        size = e.size;
        kind = e.kind;
        return;
      }
    }
    fail(path, "header line " + std::to_string(line_number) + ": unknown property type '" + t + "'");
  };
  while (true) {
    const std::string line = nextLine();
    const std::vector<std::string> t = split(line);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") break;
    if (t[0] == "format" && t.size() >= 2) {
      format = t[1];
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        fail(path, "header line " + std::to_string(line_number) + ": unknown format '" + format + "'");
      }
    } else if (t[0] == "element" && t.size() == 3) {
      elements.push_back({t[1], parseCount(path, "element", t[2]), {}});
    } else if (t[0] == "property" && !elements.empty()) {
      PlyHeader::Property p{};
      if (t.size() == 5 && t[1] == "list") {
        p.list = true;
        typeOf(t[3], p.size, p.kind);  // the list's count type (its items' type is not kept)
        p.name = t[4];
      } else if (t.size() == 3) {
        typeOf(t[1], p.size, p.kind);
        p.name = t[2];
      } else {
        fail(path, "header line " + std::to_string(line_number) + ": malformed property '" + line + "'");
      }
      elements.back().properties.push_back(p);
    } else {
      fail(path, "header line " + std::to_string(line_number) + ": unknown line '" + line + "'");
    }
  }
  if (format.empty()) fail(path, "header: no format line");
  return header;
}

void checkPlyCountsFit(const std::string& path, const PlyHeader& header, std::uintmax_t bytes) {
  // The fewest bytes an element can take: binary, its scalars and each list's count; ascii, one
  // digit and one separator a value (the file's last value needs no separator).
  const bool ascii = header.format == "ascii";
  if (ascii) ++bytes;
  for (const PlyHeader::Element& e : header.elements) {
    std::uintmax_t least = 0;
    for (const PlyHeader::Property& p : e.properties) least += ascii ? 2 : static_cast<std::uintmax_t>(p.size);
    if (least > 0 && e.count > bytes / least) {
      fail(path, "header: element '" + e.name + "' promises " + std::to_string(e.count) + " items, at least " +
                     std::to_string(least) + " bytes each, but the data hold " + std::to_string(bytes - (ascii ? 1 : 0)) +
                     " bytes: truncated or corrupt");
    }
    bytes -= e.count * least;
  }
}

PointCloud readPly(const std::string& path) {
  const std::string data = readAll(path);
  PointCloud cloud;
  cloud.source = path;
  const PlyHeader header = readPlyHeader(path, data);
  const std::string& format = header.format;
  const std::vector<PlyHeader::Element>& elements = header.elements;
  const std::size_t pos = header.data_start;
  int line_number = header.lines;
  if (elements.empty() || elements[0].name != "vertex") fail(path, "header: the first element must be 'vertex'");
  const PlyHeader::Element& vertex = elements[0];
  int ix = -1, iy = -1, iz = -1;
  std::size_t record = 0;
  std::vector<std::size_t> offset;
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    const PlyHeader::Property& p = vertex.properties[k];
    if (p.list) fail(path, "vertex property '" + p.name + "': lists are not supported in vertices");
    if (p.name == "x") ix = static_cast<int>(k);
    if (p.name == "y") iy = static_cast<int>(k);
    if (p.name == "z") iz = static_cast<int>(k);
    offset.push_back(record);
    record += static_cast<std::size_t>(p.size);
  }
  if (ix < 0 || iy < 0 || iz < 0) fail(path, "vertex element has no x, y and z properties");
  cloud.width = vertex.count;
  {  // only what the data can hold (found by fuzzing: a huge vertex count)
    const std::size_t left = data.size() - std::min(data.size(), pos);
    cloud.points.reserve(std::min<std::size_t>(vertex.count, left / std::max<std::size_t>(record, 2)));
  }
  if (format == "ascii") {
    std::istringstream s(data.substr(pos));
    std::string line;
    std::size_t read = 0;
    while (read < vertex.count && std::getline(s, line)) {
      ++line_number;
      const std::vector<std::string> t = split(line);
      if (t.empty()) continue;
      if (t.size() < vertex.properties.size()) {
        fail(path, "line " + std::to_string(line_number) + ": expected " +
                       std::to_string(vertex.properties.size()) + " values, got " + std::to_string(t.size()));
      }
      double v[3];
      const int f3[3] = {ix, iy, iz};
      for (int k = 0; k < 3; ++k) {
        if (!parseNumber(t[f3[k]], v[k])) {
          fail(path, "line " + std::to_string(line_number) + ": expected a number, got '" + t[f3[k]] + "'");
        }
      }
      addPoint(cloud, v[0], v[1], v[2]);
      ++read;
    }
    if (read < vertex.count) {
      fail(path, "truncated: " + std::to_string(read) + " of " + std::to_string(vertex.count) + " vertices");
    }
    return cloud;
  }
  const bool swap = format == "binary_big_endian";
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data()) + pos;
  const std::size_t available = data.size() - pos;
  if (available < vertex.count * record) {
    fail(path, "truncated: vertex data has " + std::to_string(available) + " bytes, expected " +
                   std::to_string(vertex.count * record));
  }
  for (std::size_t i = 0; i < vertex.count; ++i) {
    const unsigned char* p = bytes + i * record;
    const PlyHeader::Property& px = vertex.properties[ix];
    const PlyHeader::Property& py = vertex.properties[iy];
    const PlyHeader::Property& pz = vertex.properties[iz];
    addPoint(cloud, readScalar(p + offset[ix], px.size, px.kind, swap),
             readScalar(p + offset[iy], py.size, py.kind, swap), readScalar(p + offset[iz], pz.size, pz.kind, swap));
  }
  return cloud;
}

PointCloud readXyz(const std::string& path) {
  const std::string data = readAll(path);
  PointCloud cloud;
  cloud.source = path;
  std::istringstream s(data);
  std::string line;
  int line_number = 0;
  while (std::getline(s, line)) {
    ++line_number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    const std::vector<std::string> t = split(line);
    if (t.empty()) continue;
    double v[3];
    if (t.size() < 3) {
      fail(path, "line " + std::to_string(line_number) + ": expected x y z, got " + std::to_string(t.size()) + " values");
    }
    for (int k = 0; k < 3; ++k) {
      if (!parseNumber(t[k], v[k])) {
        fail(path, "line " + std::to_string(line_number) + ": expected a number, got '" + t[k] + "'");
      }
    }
    addPoint(cloud, v[0], v[1], v[2]);
  }
  cloud.width = cloud.points.size() + cloud.dropped;
  return cloud;
}

PointCloud readPointCloud(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd") return readPcd(path);
  if (ext == ".ply") return readPly(path);
  if (ext == ".xyz" || ext == ".txt") return readXyz(path);
  fail(path, "unknown point-cloud extension '" + ext + "' (expected .pcd, .ply, .xyz or .txt)");
}

}  // namespace irk::geometry
