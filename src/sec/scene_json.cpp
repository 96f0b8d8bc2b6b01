#include "aploop/sec/scene_json.hpp"

#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/text.hpp"
#include "json_input.hpp"

namespace aploop::sec {
namespace {

using nlohmann::json;

using detail::check_keys;

std::string describe(const json& ref) {
  return ref.is_string() ? "'" + ref.get<std::string>() + "'" : ref.dump();
}

// An object reference is a name or an id.
std::size_t resolve(const Scene& scene, const json& ref, const std::string& where) {
  std::optional<std::size_t> i;
  if (ref.is_string()) {
    i = scene.find(ref.get<std::string>());
  } else if (ref.is_number_integer()) {
    i = scene.find_id(static_cast<int>(
        detail::json_integer(ref, 0, std::numeric_limits<int>::max(), where + ": object id")));
  } else {
    throw Error(where + ": an object reference must be a name or an id, got " + ref.dump());
  }
  require(i.has_value(), where + ": unknown object " + describe(ref));
  return *i;
}

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  for (const auto token : split_tokens(s, "\n\v\f")) out.emplace_back(token);
  return out;
}

void read_sem(Scene& scene, const json& sem, const std::string& where) {
  const std::size_t n = scene.size();
  require(sem.is_array() && sem.size() == n,
          where + ": 'sem' must hold one row per object (" + std::to_string(n) + " rows)");
  for (std::size_t i = 0; i < n; ++i) {
    const std::string rw = where + ": sem row " + std::to_string(i) + " ('" + scene.name(i) + "')";
    std::vector<std::string> cells;
    if (sem[i].is_string()) {
      cells = split_ws(sem[i].get<std::string>());
    } else if (sem[i].is_array()) {
      for (const auto& c : sem[i]) cells.push_back(c.is_string() ? c.get<std::string>() : c.dump());
    } else {
      throw Error(rw + ": must be a string like \"0 T N\" or an array");
    }
    require(cells.size() == n, rw + ": has " + std::to_string(cells.size()) +
                                   " entries, expected " + std::to_string(n));
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) {
        require(cells[j] == std::to_string(scene.object(i).id),
                rw + ": the diagonal must hold the object's id " +
                    std::to_string(scene.object(i).id) + ", found '" + cells[j] + "'");
        continue;
      }
      const auto parsed = cells[j].size() == 1 ? rel_from_char(cells[j][0]) : std::nullopt;
      require(parsed.has_value(), [&] {
        return rw + ", column " + std::to_string(j) + ": '" + printable(cells[j]) +
               "' is not T, N or A";
      });
      const Rel r = parsed.value_or(Rel::kN);
      if (j > i) {
        scene.set_rel(i, j, r);
      } else {
        require(scene.rel(i, j) == r, [&] {
          return where + ": relation matrix is not symmetric at '" + scene.name(i) + "'-'" +
                 scene.name(j) + "' (" + cells[j] + " vs " + to_char(scene.rel(j, i)) + ")";
        });
      }
    }
  }
}

}  // namespace

namespace {
Scene parse_scene_checked(std::string_view text, const std::string& source);
}  // namespace

Scene parse_scene(std::string_view text, const std::string& source) {
  try {
    return parse_scene_checked(text, source);
  } catch (const json::exception& e) {
    // A value of an unexpected JSON type that a check above missed: still one line.
    throw Error(source + ": " + std::string(e.what()));
  }
}

namespace {
Scene parse_scene_checked(std::string_view text, const std::string& source) {
  json doc = detail::parse_json_input(text, source);
  require(doc.is_object(), source + ": a scene must be a JSON object");
  check_keys(doc, {"format", "objects", "sem", "touching", "esec", "comment"}, source);
  require(doc.contains("format") && doc["format"].is_string(),
          source + ": missing 'format' (expected \"" + std::string(kSceneFormat) + "\")");
  require(doc["format"] == kSceneFormat, source + ": unsupported format '" +
                                             doc["format"].get<std::string>() + "' (expected \"" +
                                             std::string(kSceneFormat) + "\")");
  require(doc.contains("objects") && doc["objects"].is_array() && !doc["objects"].empty(),
          source + ": 'objects' must be a non-empty array");
  require(doc["objects"].size() <= kMaxSceneObjects, [&] {
    return source + ": " + std::to_string(doc["objects"].size()) +
           " objects; a scene holds at most " + std::to_string(kMaxSceneObjects) +
           " (docs/sec.md, \"Limits\")";
  });
  require(!(doc.contains("sem") && doc.contains("touching")),
          source + ": give either 'sem' or 'touching', not both");

  Scene scene;
  const auto& objects = doc["objects"];
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& o = objects[k];
    const std::string w = source + ": objects[" + std::to_string(k) + "]";
    require(o.is_object(), w + ": must be an object");
    check_keys(o, {"id", "name", "kinds", "properties", "on", "absent", "contains"}, w);
    require(o.contains("id") && o["id"].is_number_integer(), w + ": missing integer 'id'");
    require(o.contains("name") && o["name"].is_string(), w + ": missing string 'name'");
    ObjectInfo info;
    info.id = static_cast<int>(
        detail::json_integer(o["id"], 0, std::numeric_limits<int>::max(), w + ": 'id'"));
    info.name = o["name"].get<std::string>();
    require(!scene.find_id(info.id), w + ": id " + std::to_string(info.id) + " is used twice");
    require(!scene.find(info.name), w + ": name '" + info.name + "' is used twice");
    if (o.contains("kinds")) {
      require(o["kinds"].is_array(), w + ": 'kinds' must be an array of strings");
      for (const auto& kind : o["kinds"]) {
        require(kind.is_string(), w + ": 'kinds' must be an array of strings");
        info.kinds.push_back(kind.get<std::string>());
      }
    }
    if (o.contains("properties")) {
      require(o["properties"].is_object(), w + ": 'properties' must be an object");
      for (const auto& [key, value] : o["properties"].items()) {
        info.properties[key] = value.is_string() ? value.get<std::string>() : value.dump();
      }
    }
    bool absent = false;
    if (o.contains("absent")) {
      require(o["absent"].is_boolean(), w + ": 'absent' must be true or false");
      absent = o["absent"].get<bool>();
    }
    scene.add_object(std::move(info), !absent);
  }
  // Relations; then supports and contents, which refer to objects by name.
  if (doc.contains("sem")) {
    read_sem(scene, doc["sem"], source);
  } else if (doc.contains("touching")) {
    require(doc["touching"].is_array(), source + ": 'touching' must be an array of pairs");
    for (const auto& pair : doc["touching"]) {
      require(pair.is_array() && pair.size() == 2,
              source + ": 'touching' entries must be pairs, got " + pair.dump());
      const auto a = resolve(scene, pair[0], source + ": touching");
      const auto b = resolve(scene, pair[1], source + ": touching");
      require(a != b, source + ": touching: object '" + scene.name(a) + "' cannot touch itself");
      require(scene.present(a) && scene.present(b), source + ": touching: '" + scene.name(a) +
                                                        "'-'" + scene.name(b) +
                                                        "' involves an absent object");
      scene.set_rel(a, b, Rel::kT);
    }
  }
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const auto& o = objects[k];
    const std::string w = source + ": object '" + scene.name(k) + "'";
    if (o.contains("on"))
      scene.set_support(k, static_cast<int>(resolve(scene, o["on"], w + ": on")));
    if (o.contains("contains"))
      scene.set_content(k, static_cast<int>(resolve(scene, o["contains"], w + ": contains")));
  }
  if (doc.contains("esec")) {
    require(doc["esec"].is_array(), source + ": 'esec' must be an array");
    for (std::size_t k = 0; k < doc["esec"].size(); ++k) {
      const auto& e = doc["esec"][k];
      const std::string w = source + ": esec[" + std::to_string(k) + "]";
      require(e.is_object(), w + ": must be an object");
      check_keys(e, {"from", "to", "vectors"}, w);
      require(e.contains("from") && e.contains("to") && e.contains("vectors"),
              w + ": needs 'from', 'to' and 'vectors'");
      const auto a = resolve(scene, e["from"], w + ": from");
      const auto b = resolve(scene, e["to"], w + ": to");
      require(a != b, w + ": 'from' and 'to' are the same object");
      require(e["vectors"].is_array(), w + ": 'vectors' must be an array of [x, y, z]");
      std::vector<Eigen::Vector3d> vs;
      for (const auto& v : e["vectors"]) {
        require(v.is_array() && v.size() == 3 && v[0].is_number() && v[1].is_number() &&
                    v[2].is_number(),
                w + ": each vector must be [x, y, z], got " + v.dump());
        vs.emplace_back(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      }
      scene.set_vectors(a, b, std::move(vs));
    }
  }
  scene.validate(source);
  return scene;
}
}  // namespace

Scene load_scene(const std::filesystem::path& path) {
  return parse_scene(read_text_file(path), path.string());
}

std::string sem_row(const Scene& scene, std::size_t i) {
  std::string row;
  for (std::size_t j = 0; j < scene.size(); ++j) {
    if (j > 0) row += ' ';
    row += i == j ? std::to_string(scene.object(i).id) : std::string(1, to_char(scene.rel(i, j)));
  }
  return row;
}

std::string scene_to_json(const Scene& scene) {
  json doc;
  doc["format"] = kSceneFormat;
  doc["objects"] = json::array();
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const auto& info = scene.object(i);
    json o;
    o["id"] = info.id;
    o["name"] = info.name;
    if (!info.kinds.empty()) o["kinds"] = info.kinds;
    if (!info.properties.empty()) o["properties"] = info.properties;
    if (!scene.present(i)) o["absent"] = true;
    if (scene.support(i) != kNone) o["on"] = scene.name(scene.support(i));
    if (scene.content(i) != kNone) o["contains"] = scene.name(scene.content(i));
    doc["objects"].push_back(o);
  }
  doc["sem"] = json::array();
  for (std::size_t i = 0; i < scene.size(); ++i) doc["sem"].push_back(sem_row(scene, i));
  if (scene.has_vectors()) {
    doc["esec"] = json::array();
    for (std::size_t i = 0; i < scene.size(); ++i) {
      for (std::size_t j = 0; j < scene.size(); ++j) {
        const auto* vs = scene.vectors(i, j);
        if (vs == nullptr) continue;
        json e;
        e["from"] = scene.name(i);
        e["to"] = scene.name(j);
        e["vectors"] = json::array();
        for (const auto& v : *vs) e["vectors"].push_back({v.x(), v.y(), v.z()});
        doc["esec"].push_back(e);
      }
    }
  }
  return doc.dump(2) + "\n";
}

}  // namespace aploop::sec
