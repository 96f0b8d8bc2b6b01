// The ros2msg definitions of the message types of messages.hpp: the field
// lines of the public .msg files (ros2/common_interfaces, rcl_interfaces,
// geometry2), comments left out. MCAP's ros2 profile stores a type's text
// followed by each nested type's, as rosbag2 writes them.

#include <map>
#include <set>

#include "aploop/fleet/ros2_cdr.hpp"

namespace aploop::fleet {
namespace {

struct Definition {
  std::string_view text;
  std::vector<std::string_view> uses;  // nested types, full ROS names
};

const std::map<std::string_view, Definition>& definitions() {
  static const std::map<std::string_view, Definition> d = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header",
       {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion",
       {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/msg/Pose",
       {"Point position\nQuaternion orientation\n",
        {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseStamped",
       {"std_msgs/Header header\nPose pose\n", {"std_msgs/msg/Header", "geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/Twist",
       {"Vector3 linear\nVector3 angular\n", {"geometry_msgs/msg/Vector3"}}},
      {"geometry_msgs/msg/Transform",
       {"Vector3 translation\nQuaternion rotation\n",
        {"geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Transform"}}},
      {"geometry_msgs/msg/PoseWithCovariance",
       {"Pose pose\nfloat64[36] covariance\n", {"geometry_msgs/msg/Pose"}}},
      {"geometry_msgs/msg/TwistWithCovariance",
       {"Twist twist\nfloat64[36] covariance\n", {"geometry_msgs/msg/Twist"}}},
      {"sensor_msgs/msg/Imu",
       {"std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] "
        "orientation_covariance\n"
        "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
        "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Vector3"}}},
      {"sensor_msgs/msg/Image",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
        "uint32 step\nuint8[] data\n",
        {"std_msgs/msg/Header"}}},
      {"sensor_msgs/msg/PointField",
       {"uint8 INT8 = 1\nuint8 UINT8 = 2\nuint8 INT16 = 3\nuint8 UINT16 = 4\nuint8 INT32 = 5\n"
        "uint8 UINT32 = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
        "string name\nuint32 offset\nuint8 datatype\nuint32 count\n",
        {}}},
      {"sensor_msgs/msg/PointCloud2",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool "
        "is_bigendian\n"
        "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n",
        {"std_msgs/msg/Header", "sensor_msgs/msg/PointField"}}},
      {"nav_msgs/msg/Odometry",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
        "geometry_msgs/TwistWithCovariance twist\n",
        {"std_msgs/msg/Header", "geometry_msgs/msg/PoseWithCovariance",
         "geometry_msgs/msg/TwistWithCovariance"}}},
      {"tf2_msgs/msg/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/msg/TransformStamped"}}},
  };
  return d;
}

// Nested types depth first, each once, in the order rosbag2 lists them.
void collect(std::string_view type, std::vector<std::string_view>& order,
             std::set<std::string_view>& seen) {
  for (const std::string_view used : definitions().at(type).uses) {
    if (!seen.insert(used).second) continue;
    order.push_back(used);
    collect(used, order, seen);
  }
}

}  // namespace

std::string ros2msg_schema(std::string_view ros_type_name) {
  const auto it = definitions().find(ros_type_name);
  if (it == definitions().end()) return "";
  std::string text(it->second.text);
  std::vector<std::string_view> nested;
  std::set<std::string_view> seen;
  collect(ros_type_name, nested, seen);
  for (const std::string_view type : nested) {
    // "MSG: geometry_msgs/Point": the package and type, without "/msg/".
    std::string short_name(type);
    short_name.replace(short_name.find("/msg/"), 5, "/");
    text += std::string(80, '=') + "\nMSG: " + short_name + "\n" +
            std::string(definitions().at(type).text);
  }
  return text;
}

std::vector<std::string_view> known_ros2_types() {
  std::vector<std::string_view> names;
  for (const auto& [name, d] : definitions()) names.push_back(name);
  return names;
}

}  // namespace aploop::fleet
