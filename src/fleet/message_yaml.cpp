#include "aploop/fleet/message_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <type_traits>
#include <vector>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/fleet/message_types.hpp"
#include "message_fields.hpp"

namespace aploop::fleet {
namespace {

template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};
template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

template <class T>
const char* primitive_name() {
  if constexpr (std::is_same_v<T, double>) return "double";
  if constexpr (std::is_same_v<T, std::uint8_t>) return "uint8";
  if constexpr (std::is_same_v<T, std::uint32_t>) return "uint32";
  if constexpr (std::is_same_v<T, std::int32_t>) return "int32";
  if constexpr (std::is_same_v<T, bool>) return "boolean";
  if constexpr (std::is_same_v<T, std::string>) return "string";
  return "message";
}

// Python's float repr, as ros2 prints: shortest round trip, always a '.'.
std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string format_string(const std::string& s) {
  // Quoted when YAML would read it as something else (empty, a number, a
  // leading special character) or when it holds a quote or a colon.
  const bool plain = !s.empty() && s.find_first_of(":#'\"{}[],&*!|>%@`\n") == std::string::npos &&
                     s.front() != ' ' && s.back() != ' ' && s.front() != '-' &&
                     !std::isdigit(static_cast<unsigned char>(s.front()));
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

template <class T>
std::string format_scalar(const T& v) {
  if constexpr (std::is_same_v<T, double>)
    return format_double(v);
  else if constexpr (std::is_same_v<T, bool>)
    return v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>)
    return format_string(v);
  else
    return std::to_string(static_cast<long long>(v));
}

class Writer {
 public:
  explicit Writer(const YamlOptions& o) : options_(o) {}

  template <class M>
  void message(const M& m, int indent) {
    for_each_field(m, [&](const char* name, const auto& v) { field(name, v, indent); });
  }

  template <class V>
  void field(const char* name, const V& v, int indent) {
    const std::string pad(indent, ' ');
    if constexpr (HasFields<V>) {
      out_ << pad << name << ":\n";
      message(v, indent + 2);
    } else if constexpr (IsArray<V>::value || IsVector<V>::value) {
      using E = typename V::value_type;
      if (v.empty()) {
        out_ << pad << name << ": []\n";
      } else if (options_.max_array && v.size() > options_.max_array) {
        out_ << pad << name << ": '<" << (IsVector<V>::value ? "sequence" : "array")
             << " type: " << primitive_name<E>() << ", length: " << v.size() << ">'\n";
      } else {
        out_ << pad << name << ":\n";
        for (const E& e : v) {
          if constexpr (HasFields<E>) {
            // "- first: ..." then the other fields under it, as ros2 does.
            Writer inner(options_);
            inner.message(e, 0);
            std::istringstream lines(inner.text());
            std::string line;
            bool first = true;
            while (std::getline(lines, line)) {
              out_ << pad << (first ? "- " : "  ") << line << "\n";
              first = false;
            }
          } else {
            out_ << pad << "- " << format_scalar(e) << "\n";
          }
        }
      }
    } else {
      out_ << pad << name << ": " << format_scalar(v) << "\n";
    }
  }

  [[nodiscard]] std::string text() const { return out_.str(); }

 private:
  YamlOptions options_;
  std::ostringstream out_;
};

class YamlReader {
 public:
  explicit YamlReader(std::string what) : what_(std::move(what)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw Error(what_ + ": " + (path.empty() ? "" : path + ": ") + problem);
  }

  template <class M>
  void message(const YAML::Node& node, M& m, const std::string& path) {
    if (node.IsNull()) return;
    if (!node.IsMap()) fail(path, "expected a mapping of fields, as {x: 1.0}");
    std::set<std::string> known;
    for_each_field(m, [&](const char* name, auto& v) {
      known.insert(name);
      if (const YAML::Node child = node[name]) value(child, v, join(path, name));
    });
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) {
        std::string fields;
        for (const auto& k : known) fields += (fields.empty() ? "" : ", ") + k;
        fail(join(path, key), "unknown field (known: " + fields + ")");
      }
    }
  }

  template <class V>
  void value(const YAML::Node& node, V& v, const std::string& path) {
    if constexpr (HasFields<V>) {
      message(node, v, path);
    } else if constexpr (IsArray<V>::value || IsVector<V>::value) {
      if (!node.IsSequence()) fail(path, "expected a list, as [1, 2]");
      if constexpr (IsArray<V>::value) {
        if (node.size() != v.size())
          fail(path, "expected " + std::to_string(v.size()) + " elements, not " +
                         std::to_string(node.size()));
      } else {
        v.resize(node.size());
      }
      for (std::size_t i = 0; i < node.size(); ++i)
        value(node[i], v[i], path + "[" + std::to_string(i) + "]");
    } else {
      scalar(node, v, path);
    }
  }

  template <class V>
  void scalar(const YAML::Node& node, V& v, const std::string& path) {
    if (!node.IsScalar()) fail(path, std::string("expected a ") + primitive_name<V>() + " value");
    const std::string text = node.Scalar();
    if constexpr (std::is_same_v<V, std::string>) {
      v = text;
    } else if constexpr (std::is_same_v<V, bool>) {
      bool b = false;
      if (!YAML::convert<bool>::decode(node, b))
        fail(path, "'" + printable(text) + "' is not true/false");
      v = b;
    } else if constexpr (std::is_same_v<V, double>) {
      double d = 0;
      if (!YAML::convert<double>::decode(node, d))
        fail(path, "'" + printable(text) + "' is not a number");
      v = d;
    } else {
      long long i = 0;
      const auto r = std::from_chars(text.data(), text.data() + text.size(), i);
      if (r.ec != std::errc() || r.ptr != text.data() + text.size())
        fail(path, "'" + printable(text) + "' is not an integer");
      if (i < static_cast<long long>(std::numeric_limits<V>::min()) ||
          i > static_cast<long long>(std::numeric_limits<V>::max()))
        fail(path, "'" + text + "' is out of range for " + primitive_name<V>());
      v = static_cast<V>(i);
    }
  }

 private:
  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }
  std::string what_;
};

}  // namespace

template <class T>
std::string to_yaml(const T& message, const YamlOptions& options) {
  Writer w(options);
  w.message(message, 0);
  return w.text();
}

template <class T>
T from_yaml(std::string_view text, std::string_view what) {
  const std::string label = std::string(what) + " (" + std::string(ros2_type_name<T>().ros) + ")";
  YAML::Node node;
  try {
    node = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw Error(label + ": not YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) +
                ", column " + std::to_string(e.mark.column + 1) + ")");
  }
  T m;
  YamlReader(label).message(node, m, "");
  return m;
}

// Every wire type, instantiated once here.
#define APLOOP_FLEET_YAML(T)                                               \
  template std::string to_yaml<msg::T>(const msg::T&, const YamlOptions&); \
  template msg::T from_yaml<msg::T>(std::string_view, std::string_view);
APLOOP_FLEET_YAML(Time)
APLOOP_FLEET_YAML(Header)
APLOOP_FLEET_YAML(Point)
APLOOP_FLEET_YAML(Quaternion)
APLOOP_FLEET_YAML(Vector3)
APLOOP_FLEET_YAML(Pose)
APLOOP_FLEET_YAML(PoseStamped)
APLOOP_FLEET_YAML(Twist)
APLOOP_FLEET_YAML(Transform)
APLOOP_FLEET_YAML(TransformStamped)
APLOOP_FLEET_YAML(PoseWithCovariance)
APLOOP_FLEET_YAML(TwistWithCovariance)
APLOOP_FLEET_YAML(Imu)
APLOOP_FLEET_YAML(Image)
APLOOP_FLEET_YAML(PointField)
APLOOP_FLEET_YAML(PointCloud2)
APLOOP_FLEET_YAML(Odometry)
APLOOP_FLEET_YAML(TFMessage)
#undef APLOOP_FLEET_YAML

}  // namespace aploop::fleet
