#include "aploop/sim/tabletop_world.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/sim/tabletop_world_io.hpp"

namespace aploop::sim {
namespace {

std::string error_of(const std::string& text) {
  try {
    (void)parse_tabletop_world(text, "w.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string with_object(const std::string& object) {
  return R"({"format": "aploop.tabletop/1", "objects": [)" + object + "]}";
}

TEST(TabletopWorldIo, ReadsEveryShapeAndBothRotationForms) {
  const auto w = parse_tabletop_world(R"({
    "format": "aploop.tabletop/1", "name": "t", "comment": "c",
    "table": {"size": [1.0, 0.6, 0.02]},
    "objects": [
      {"name": "a", "kind": "fruit", "shape": {"type": "sphere", "radius": 0.04},
       "pose": {"position": [0, 0, 0.04]}},
      {"name": "b", "shape": {"type": "box", "size": [0.1, 0.2, 0.3]},
       "pose": {"position": [0.3, 0, 0.15], "rpy_deg": [0, 0, 90]}},
      {"name": "c", "shape": {"type": "capsule", "radius": 0.02, "length": 0.1},
       "pose": {"position": [-0.3, 0, 0.02], "quaternion": [0.7071067811865476, 0, 0.7071067811865476, 0]}},
      {"name": "d", "shape": {"type": "shell", "radius": 0.05, "height": 0.08, "wall": 0.004, "base": 0.006},
       "pose": {"position": [0, 0.2, 0.04]}},
      {"name": "e", "shape": {"type": "l_block", "size": [0.1, 0.05, 0.06], "thickness": 0.01},
       "pose": {"position": [0, -0.2, 0.03]}},
      {"name": "f", "shape": {"type": "compound", "parts": [
         {"type": "cylinder", "radius": 0.01, "height": 0.05, "pose": {"position": [0, 0, 0.0]}},
         {"type": "box", "size": [0.01, 0.01, 0.01]}]},
       "pose": {"position": [0.2, 0.2, 0.025]}}]})",
                                      "w.json");
  ASSERT_EQ(w.objects.size(), 6u);
  EXPECT_EQ(w.table.size.x(), 1.0);
  EXPECT_EQ(w.objects[0].kind, "fruit");
  EXPECT_LT(
      (w.objects[1].T_world_object.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY())
          .norm(),
      1e-12);
  EXPECT_LT(
      (w.objects[2].T_world_object.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX())
          .norm(),
      1e-12);
  EXPECT_EQ(w.objects[3].shape.expand().size(), 25u);  // base disc + 24 wall boxes
  EXPECT_EQ(w.objects[4].shape.expand().size(), 2u);
  EXPECT_EQ(w.objects[5].shape.expand().size(), 2u);
  EXPECT_EQ(w.bodies().size(), 7u);
  EXPECT_EQ(w.bodies()[0].name, "table");
  // Round trip: the same world (rotations through quaternions, to rounding).
  const auto again = parse_tabletop_world(tabletop_world_to_json(w), "again");
  ASSERT_EQ(again.objects.size(), w.objects.size());
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    EXPECT_EQ(again.objects[i].name, w.objects[i].name);
    EXPECT_EQ(again.objects[i].shape.expand().size(), w.objects[i].shape.expand().size());
    EXPECT_LT(
        (again.objects[i].T_world_object.matrix() - w.objects[i].T_world_object.matrix()).norm(),
        1e-12);
  }
}

TEST(TabletopWorldIo, ShellWallsMeetAtTheCornersAndStayInTheRadius) {
  Shape s;
  s.type = ShapeType::kShell;
  s.radius = 0.05;
  s.height = 0.08;
  s.wall = 0.004;
  s.base = 0.006;
  s.segments = 12;
  const auto parts = s.expand();
  ASSERT_EQ(parts.size(), 13u);
  // The outer face of every wall box lies at distance `radius` from the axis.
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const Eigen::Vector3d c = parts[k].T_parent_part.translation();
    const Eigen::Vector3d n = parts[k].T_parent_part.linear() * Eigen::Vector3d::UnitX();
    EXPECT_NEAR((c + 0.5 * s.wall * n).head<2>().norm(), s.radius, 1e-12);
    EXPECT_NEAR(c.z() - 0.5 * parts[k].size.z(), -0.5 * s.height + s.base, 1e-12);
  }
}

// Format /2 adds an open container's content (particles in the physics).
TEST(TabletopWorldIo, ContentNeedsFormat2AndAShellThatHoldsIt) {
  const std::string cup = R"({"name": "cup", "kind": "container",
      "shape": {"type": "shell", "radius": 0.04, "height": 0.1, "wall": 0.004, "base": 0.006},
      "pose": {"position": [0, 0, 0.05]},
      "content": {"name": "water", "kind": "liquid", "particles": 10, "radius": 0.006}})";
  const std::string v2 = R"({"format": "aploop.tabletop/2", "objects": [)" + cup + "]}";
  const TabletopWorld w = parse_tabletop_world(v2, "w.json");
  ASSERT_TRUE(w.objects.front().content.has_value());
  EXPECT_EQ(w.objects.front().content->name, "water");
  EXPECT_EQ(w.objects.front().content->particles, 10);
  // Written back as /2, read back the same.
  const std::string text = tabletop_world_to_json(w);
  EXPECT_NE(text.find("aploop.tabletop/2"), std::string::npos);
  EXPECT_EQ(parse_tabletop_world(text, "again").objects.front().content->radius, 0.006);
  // /1 does not know the field; a world without contents is still written as /1.
  EXPECT_NE(error_of(with_object(cup)).find("unknown key 'content'"), std::string::npos);
  TabletopWorld plain = w;
  plain.objects.front().content.reset();
  EXPECT_NE(tabletop_world_to_json(plain).find("aploop.tabletop/1"), std::string::npos);
  // Too many particles for the cup, a content on a solid shape, a taken name.
  std::string full = v2;
  full.replace(full.find("\"particles\": 10"), 15, "\"particles\": 400");
  EXPECT_NE(error_of(full).find("do not fit"), std::string::npos);
  const std::string solid = R"({"format": "aploop.tabletop/2", "objects": [{"name": "can",
      "shape": {"type": "cylinder", "radius": 0.04, "height": 0.1},
      "pose": {"position": [0, 0, 0.05]}, "content": {"name": "water"}}]})";
  EXPECT_NE(error_of(solid).find("open container"), std::string::npos) << error_of(solid);
  std::string taken = v2;
  taken.replace(taken.find("\"water\""), 7, "\"cup\"");
  EXPECT_NE(error_of(taken).find("is an object's"), std::string::npos);
}

TEST(TabletopWorldIo, BadInputNamesFileObjectAndField) {
  EXPECT_NE(error_of("{").find("w.json: malformed JSON"), std::string::npos);
  EXPECT_EQ(error_of(R"({"format": "aploop.scene/1", "objects": []})"),
            "w.json: format 'aploop.scene/1': must be 'aploop.tabletop/1' or 'aploop.tabletop/2'");
  EXPECT_EQ(error_of(R"({"format": "aploop.tabletop/1"})"), "w.json: missing key 'objects'");
  EXPECT_EQ(error_of(R"({"format": "aploop.tabletop/1", "objects": [], "tabel": {}})"),
            "w.json: unknown key 'tabel' (known: format, name, comment, table, objects)");
  EXPECT_EQ(error_of(with_object(R"({"name": "a", "shape": {"type": "sphere", "radius": -1},
                                     "pose": {"position": [0, 0, 0]}})")),
            "w.json: objects[0] 'a': shape.radius = -1: must be > 0");
  EXPECT_EQ(error_of(with_object(R"({"name": "a", "shape": {"type": "cone", "radius": 1},
                                     "pose": {"position": [0, 0, 0]}})")),
            "w.json: objects[0] 'a'.shape.type: 'cone': must be box, cylinder, sphere, capsule, "
            "l_block, shell or compound");
  EXPECT_EQ(error_of(with_object(
                R"({"name": "a", "shape": {"type": "sphere", "radius": 1, "size": [1, 1, 1]},
                                     "pose": {"position": [0, 0, 0]}})")),
            "w.json: objects[0] 'a'.shape: key 'size' does not apply to type 'sphere'");
  EXPECT_EQ(error_of(with_object(R"({"name": "a", "shape": {"type": "sphere", "radius": 1},
                                     "pose": {"position": [0, 0]}})")),
            "w.json: objects[0] 'a'.pose.position: must be an array of 3 numbers");
  EXPECT_EQ(error_of(with_object(R"({"name": "a", "shape": {"type": "sphere", "radius": 1},
                                     "pose": {"position": [0, 0, 0], "quaternion": [1, 1, 0, 0]}})")),
            "w.json: objects[0] 'a'.pose.quaternion: length 1.4142135623730951: must be 1 (within "
            "1e-6)");
  EXPECT_EQ(error_of(with_object(R"({"name": "a", "shape": {"type": "sphere", "radius": "1"},
                                     "pose": {"position": [0, 0, 0]}})")),
            "w.json: objects[0] 'a'.shape.radius: must be a number, got \"1\"");
  EXPECT_EQ(error_of(R"({"format": "aploop.tabletop/1", "objects": [
      {"name": "a", "shape": {"type": "sphere", "radius": 1}, "pose": {"position": [0, 0, 1]}},
      {"name": "a", "shape": {"type": "sphere", "radius": 1}, "pose": {"position": [3, 0, 1]}}]})"),
            "w.json: objects[1] 'a': name used twice");
  EXPECT_EQ(error_of(with_object(R"({"name": "table", "shape": {"type": "sphere", "radius": 1},
                                     "pose": {"position": [0, 0, 1]}})")),
            "w.json: objects[0] 'table': name used twice");
  EXPECT_EQ(error_of(with_object(
                R"({"name": "a", "shape": {"type": "shell", "radius": 0.05, "height": 0.08,
                                     "wall": 0.06, "base": 0.006}, "pose": {"position": [0, 0, 1]}})")),
            "w.json: objects[0] 'a': shape.wall = 0.06: must be < radius");
  EXPECT_EQ(error_of(with_object(R"({"name": "a", "shape": {"type": "compound", "parts": [
                                     {"type": "box", "size": [1, 1, 0]}]}, "pose": {"position": [0, 0, 1]}})")),
            "w.json: objects[0] 'a': shape.parts[0].size[2] = 0: must be > 0");
  EXPECT_NE(error_of(std::string(100, '[') + std::string(100, ']')).find("nested deeper"),
            std::string::npos);
}

}  // namespace
}  // namespace aploop::sim
