#include "aploop/vo/point_cloud.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/text.hpp"

namespace aploop::vo {
namespace {

constexpr std::string_view kGreyComment = "comment aploop colour grey";

// Little-endian bytes of an integer or IEEE value, independent of the host.
template <typename T>
void put(std::string& out, T value) {
  using U = std::conditional_t<sizeof(T) == 8, std::uint64_t,
                               std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint8_t>>;
  static_assert(sizeof(T) == sizeof(U));
  const U bits = std::bit_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(U); ++i) out += static_cast<char>((bits >> (8 * i)) & 0xff);
}

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

std::optional<Type> type_of(std::string_view name) {
  if (name == "char" || name == "int8") return Type::i8;
  if (name == "uchar" || name == "uint8") return Type::u8;
  if (name == "short" || name == "int16") return Type::i16;
  if (name == "ushort" || name == "uint16") return Type::u16;
  if (name == "int" || name == "int32") return Type::i32;
  if (name == "uint" || name == "uint32") return Type::u32;
  if (name == "float" || name == "float32") return Type::f32;
  if (name == "double" || name == "float64") return Type::f64;
  return std::nullopt;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
  }
  return 0;
}

std::uint64_t le_bits(const char* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

double decode(Type t, const char* p) {
  const std::uint64_t b = le_bits(p, size_of(t));
  switch (t) {
    case Type::i8:
      return static_cast<std::int8_t>(b);
    case Type::u8:
      return static_cast<std::uint8_t>(b);
    case Type::i16:
      return static_cast<std::int16_t>(b);
    case Type::u16:
      return static_cast<std::uint16_t>(b);
    case Type::i32:
      return static_cast<std::int32_t>(b);
    case Type::u32:
      return static_cast<std::uint32_t>(b);
    case Type::f32:
      return std::bit_cast<float>(static_cast<std::uint32_t>(b));
    case Type::f64:
      return std::bit_cast<double>(b);
  }
  return 0;
}

// Range checks for values stored in narrower fields (a track id of 1e12 in a
// foreign file is bad input, not something to wrap silently).
template <typename T>
T integer_field(double v, const std::string& where, const char* name) {
  require(std::isfinite(v) && v == std::floor(v) &&
              v >= static_cast<double>(std::numeric_limits<T>::min()) &&
              v <= static_cast<double>(std::numeric_limits<T>::max()),
          where + ": " + name + " out of range (" + format_number(v) + ")");
  return static_cast<T>(v);
}

}  // namespace

std::string format_ply(const PointCloud& cloud, PlyFormat format) {
  const bool colour = cloud.colour != PointColour::none;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const CloudPoint& p = cloud.points[i];
    require(p.position.allFinite(), "point cloud: point " + std::to_string(i) + " (track " +
                                        std::to_string(p.track_id) + ") has a non-finite position");
    require(std::isfinite(p.depth_sigma) && p.depth_sigma >= 0,
            "point cloud: point " + std::to_string(i) + " (track " + std::to_string(p.track_id) +
                ") has a negative or non-finite depth_sigma");
  }
  std::string out = "ply\nformat ";
  out += format == PlyFormat::ascii ? "ascii" : "binary_little_endian";
  out += " 1.0\ncomment aploop EVO point cloud: world frame, metres\n";
  if (cloud.colour == PointColour::grey) out += std::string(kGreyComment) + "\n";
  out += "element vertex " + std::to_string(cloud.points.size()) + "\n";
  out += "property double x\nproperty double y\nproperty double z\n";
  if (colour) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "property float depth_sigma\nproperty int track_id\nproperty uint observations\n";
  out += "end_header\n";
  for (const CloudPoint& p : cloud.points) {
    std::array<std::uint8_t, 3> rgb = p.rgb;
    if (cloud.colour == PointColour::grey) rgb = {p.rgb[0], p.rgb[0], p.rgb[0]};
    if (format == PlyFormat::ascii) {
      out += format_number(p.position.x()) + " " + format_number(p.position.y()) + " " +
             format_number(p.position.z());
      if (colour) {
        for (auto c : rgb) out += " " + std::to_string(c);
      }
      out += " " + format_number(p.depth_sigma) + " " + std::to_string(p.track_id) + " " +
             std::to_string(p.observations) + "\n";
    } else {
      put(out, p.position.x());
      put(out, p.position.y());
      put(out, p.position.z());
      if (colour) {
        for (auto c : rgb) put(out, c);
      }
      put(out, p.depth_sigma);
      put(out, p.track_id);
      put(out, p.observations);
    }
  }
  return out;
}

void write_ply(const std::filesystem::path& path, const PointCloud& cloud, PlyFormat format) {
  std::string bytes;
  try {
    bytes = format_ply(cloud, format);
  } catch (const Error& e) {
    throw Error(path.string() + ": " + e.what());
  }
  write_text_atomically(path, bytes);
}

PointCloud parse_ply(std::string_view bytes, const std::string& source) {
  // Header: text lines up to "end_header".
  std::size_t pos = 0, line_no = 0;
  auto next_line = [&]() -> std::optional<std::string_view> {
    if (pos >= bytes.size()) return std::nullopt;
    std::size_t nl = bytes.find('\n', pos);
    if (nl == std::string_view::npos) nl = bytes.size();
    std::string_view line = bytes.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
  };
  const auto where = [&]() { return source + ":" + std::to_string(line_no); };
  const auto magic = next_line();
  require(magic && *magic == "ply", source + ": not a PLY file (no 'ply' magic line)");
  std::optional<PlyFormat> format;
  bool grey = false, in_vertex = false, vertex_seen = false, other_element = false;
  std::uint64_t count = 0;
  struct Property {
    std::string name;
    Type type;
  };
  std::vector<Property> props;
  while (true) {
    const auto line = next_line();
    require(line.has_value(), source + ": PLY header without end_header");
    require(line->find('\0') == std::string_view::npos, where() + ": binary data in PLY header");
    if (*line == "end_header") break;
    if (*line == kGreyComment) grey = true;
    const auto cells = split_tokens(*line);
    if (cells.empty() || cells[0] == "comment" || cells[0] == "obj_info") continue;
    if (cells[0] == "format") {
      require(cells.size() == 3 && cells[2] == "1.0", where() + ": expected 'format <type> 1.0'");
      require(!format, where() + ": duplicate format line");
      if (cells[1] == "ascii") {
        format = PlyFormat::ascii;
      } else if (cells[1] == "binary_little_endian") {
        format = PlyFormat::binary_little_endian;
      } else {
        throw Error(where() + ": unsupported PLY format '" + printable(cells[1]) +
                    "' (ascii or binary_little_endian)");
      }
    } else if (cells[0] == "element") {
      require(cells.size() == 3, where() + ": expected 'element <name> <count>'");
      if (cells[1] == "vertex") {
        require(!vertex_seen, where() + ": duplicate vertex element");
        require(!other_element, where() + ": the vertex element must come first");
        const auto [ptr, ec] =
            std::from_chars(cells[2].data(), cells[2].data() + cells[2].size(), count);
        require(ec == std::errc() && ptr == cells[2].data() + cells[2].size(),
                where() + ": bad vertex count '" + printable(cells[2]) + "'");
        vertex_seen = in_vertex = true;
      } else {
        other_element = true;
        in_vertex = false;
      }
    } else if (cells[0] == "property") {
      require(vertex_seen || other_element, where() + ": property before any element");
      if (!in_vertex) continue;  // elements after the vertices are not read
      require(cells.size() == 3 && cells[1] != "list",
              where() + ": vertex properties must be scalars ('property <type> <name>')");
      const auto type = type_of(cells[1]);
      require(type.has_value(), where() + ": unknown property type '" + printable(cells[1]) + "'");
      for (const auto& p : props) {
        require(p.name != cells[2], where() + ": duplicate property '" + printable(cells[2]) + "'");
      }
      props.push_back({std::string(cells[2]), *type});
    } else {
      throw Error(where() + ": unknown PLY header line '" + printable(*line) + "'");
    }
  }
  require(format.has_value(), source + ": PLY header has no format line");
  require(vertex_seen, source + ": PLY file has no vertex element");
  auto index = [&](std::string_view name) -> int {
    for (std::size_t i = 0; i < props.size(); ++i) {
      if (props[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  const int ix = index("x"), iy = index("y"), iz = index("z");
  require(ix >= 0 && iy >= 0 && iz >= 0, source + ": vertex element lacks x, y or z");
  const int ir = index("red"), ig = index("green"), ib = index("blue");
  const bool colour = ir >= 0 && ig >= 0 && ib >= 0;
  const int isigma = index("depth_sigma"), itrack = index("track_id"), iobs = index("observations");

  PointCloud cloud;
  cloud.colour = !colour ? PointColour::none : grey ? PointColour::grey : PointColour::rgb;
  std::size_t stride = 0;
  for (const auto& p : props) stride += size_of(p.type);
  // Bound the count by the bytes present before allocating (a header may lie).
  const std::size_t remaining = bytes.size() - std::min(pos, bytes.size());
  const std::uint64_t min_bytes_per_vertex =
      *format == PlyFormat::ascii ? 2 * props.size() : stride;
  require(count == 0 || count <= remaining / std::max<std::uint64_t>(min_bytes_per_vertex, 1),
          source + ": vertex count " + std::to_string(count) + " exceeds the file's data");
  cloud.points.reserve(count);
  std::vector<double> values(props.size());
  for (std::uint64_t v = 0; v < count; ++v) {
    std::string here;
    if (*format == PlyFormat::ascii) {
      const auto line = next_line();
      require(line.has_value(), source + ": file ends after " + std::to_string(v) + " of " +
                                    std::to_string(count) + " vertices");
      here = where();
      const auto cells = split_tokens(*line);
      require(cells.size() == props.size(), here + ": expected " + std::to_string(props.size()) +
                                                " values, found " + std::to_string(cells.size()));
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (props[i].type == Type::f32) {
          // Read floats as floats: shortest float text need not survive a detour through double.
          float f = 0;
          const auto [ptr, ec] =
              std::from_chars(cells[i].data(), cells[i].data() + cells[i].size(), f);
          require(ec == std::errc() && ptr == cells[i].data() + cells[i].size(),
                  here + ": not a number '" + printable(cells[i]) + "'");
          values[i] = f;
        } else {
          values[i] = parse_csv_number(cells[i], here);
        }
      }
    } else {
      here = source + ": vertex " + std::to_string(v);
      require(bytes.size() - pos >= stride,
              source + ": file ends inside vertex " + std::to_string(v));
      for (std::size_t i = 0; i < props.size(); ++i) {
        values[i] = decode(props[i].type, bytes.data() + pos);
        pos += size_of(props[i].type);
      }
    }
    CloudPoint p;
    p.position = {values[ix], values[iy], values[iz]};
    require(p.position.allFinite(), here + ": non-finite position");
    if (colour) {
      p.rgb = {integer_field<std::uint8_t>(values[ir], here, "red"),
               integer_field<std::uint8_t>(values[ig], here, "green"),
               integer_field<std::uint8_t>(values[ib], here, "blue")};
    }
    if (isigma >= 0) {
      const double sigma = values[isigma];  // may come from a double property
      require(std::isfinite(sigma) && sigma >= 0 && sigma <= std::numeric_limits<float>::max(),
              here + ": depth_sigma must be finite and >= 0");
      p.depth_sigma = static_cast<float>(sigma);
    }
    if (itrack >= 0) p.track_id = integer_field<std::int32_t>(values[itrack], here, "track_id");
    if (iobs >= 0)
      p.observations = integer_field<std::uint32_t>(values[iobs], here, "observations");
    cloud.points.push_back(p);
  }
  return cloud;
}

PointCloud read_ply(const std::filesystem::path& path) {
  return parse_ply(read_text_file(path), path.string());
}

}  // namespace aploop::vo
