#pragma once
// ROS 2 messages as plain structs, field for field as the official .msg definitions
// (../shared/data/ros2/msg, common_interfaces; ROS 2's Header has no `seq`). Each has a
// `fields()` for the CDR archives (cdr.hpp) and a RosType<> giving its ROS 2 name (as in bags
// and `ros2 topic list`) and its DDS type name (as on the wire).
// Units follow REP 103: metres, radians, seconds, newtons.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace intentguide::ros2 {

/// Names of a message type: `ros` as rosbag2 records it ("geometry_msgs/msg/PoseStamped"),
/// `dds` as DDS carries it ("geometry_msgs::msg::dds_::PoseStamped_").
template <class M>
struct RosType;

#define INTENTGUIDE_ROS2_TYPE(T, pkg)                               \
  template <>                                                       \
  struct RosType<T> {                                               \
    static constexpr const char* ros = #pkg "/msg/" #T;             \
    static constexpr const char* dds = #pkg "::msg::dds_::" #T "_"; \
  }

// builtin_interfaces
struct Time {
  std::int32_t sec{0};
  std::uint32_t nanosec{0};
};
template <class A>
void fields(A& a, Time& m) {
  a(m.sec), a(m.nanosec);
}
INTENTGUIDE_ROS2_TYPE(Time, builtin_interfaces);

/// Seconds as a Time (nanosec in [0, 1e9)); toSeconds() back.
[[nodiscard]] Time toTime(double seconds);
[[nodiscard]] inline double toSeconds(const Time& t) { return t.sec + 1e-9 * t.nanosec; }

// std_msgs
struct Header {
  Time stamp;
  std::string frame_id;
};
template <class A>
void fields(A& a, Header& m) {
  a(m.stamp), a(m.frame_id);
}
INTENTGUIDE_ROS2_TYPE(Header, std_msgs);

struct String {
  std::string data;
};
template <class A>
void fields(A& a, String& m) {
  a(m.data);
}
INTENTGUIDE_ROS2_TYPE(String, std_msgs);

struct Bool {
  bool data{false};
};
template <class A>
void fields(A& a, Bool& m) {
  a(m.data);
}
INTENTGUIDE_ROS2_TYPE(Bool, std_msgs);

struct Int32 {
  std::int32_t data{0};
};
template <class A>
void fields(A& a, Int32& m) {
  a(m.data);
}
INTENTGUIDE_ROS2_TYPE(Int32, std_msgs);

struct MultiArrayDimension {
  std::string label;
  std::uint32_t size{0}, stride{0};
};
template <class A>
void fields(A& a, MultiArrayDimension& m) {
  a(m.label), a(m.size), a(m.stride);
}
INTENTGUIDE_ROS2_TYPE(MultiArrayDimension, std_msgs);

struct MultiArrayLayout {
  std::vector<MultiArrayDimension> dim;
  std::uint32_t data_offset{0};
};
template <class A>
void fields(A& a, MultiArrayLayout& m) {
  a(m.dim), a(m.data_offset);
}
INTENTGUIDE_ROS2_TYPE(MultiArrayLayout, std_msgs);

struct Float32MultiArray {
  MultiArrayLayout layout;
  std::vector<float> data;
};
template <class A>
void fields(A& a, Float32MultiArray& m) {
  a(m.layout), a(m.data);
}
INTENTGUIDE_ROS2_TYPE(Float32MultiArray, std_msgs);

struct Float64MultiArray {
  MultiArrayLayout layout;
  std::vector<double> data;
};
template <class A>
void fields(A& a, Float64MultiArray& m) {
  a(m.layout), a(m.data);
}
INTENTGUIDE_ROS2_TYPE(Float64MultiArray, std_msgs);

// geometry_msgs
struct Vector3 {
  double x{0}, y{0}, z{0};
};
template <class A>
void fields(A& a, Vector3& m) {
  a(m.x), a(m.y), a(m.z);
}
INTENTGUIDE_ROS2_TYPE(Vector3, geometry_msgs);

struct Point {
  double x{0}, y{0}, z{0};
};
template <class A>
void fields(A& a, Point& m) {
  a(m.x), a(m.y), a(m.z);
}
INTENTGUIDE_ROS2_TYPE(Point, geometry_msgs);

struct Quaternion {
  double x{0}, y{0}, z{0}, w{1};
};
template <class A>
void fields(A& a, Quaternion& m) {
  a(m.x), a(m.y), a(m.z), a(m.w);
}
INTENTGUIDE_ROS2_TYPE(Quaternion, geometry_msgs);

struct Pose {
  Point position;
  Quaternion orientation;
};
template <class A>
void fields(A& a, Pose& m) {
  a(m.position), a(m.orientation);
}
INTENTGUIDE_ROS2_TYPE(Pose, geometry_msgs);

struct PoseStamped {
  Header header;
  Pose pose;
};
template <class A>
void fields(A& a, PoseStamped& m) {
  a(m.header), a(m.pose);
}
INTENTGUIDE_ROS2_TYPE(PoseStamped, geometry_msgs);

struct PoseArray {
  Header header;
  std::vector<Pose> poses;
};
template <class A>
void fields(A& a, PoseArray& m) {
  a(m.header), a(m.poses);
}
INTENTGUIDE_ROS2_TYPE(PoseArray, geometry_msgs);

struct Wrench {
  Vector3 force, torque;
};
template <class A>
void fields(A& a, Wrench& m) {
  a(m.force), a(m.torque);
}
INTENTGUIDE_ROS2_TYPE(Wrench, geometry_msgs);

struct WrenchStamped {
  Header header;
  Wrench wrench;
};
template <class A>
void fields(A& a, WrenchStamped& m) {
  a(m.header), a(m.wrench);
}
INTENTGUIDE_ROS2_TYPE(WrenchStamped, geometry_msgs);

struct Twist {
  Vector3 linear, angular;
};
template <class A>
void fields(A& a, Twist& m) {
  a(m.linear), a(m.angular);
}
INTENTGUIDE_ROS2_TYPE(Twist, geometry_msgs);

struct TwistStamped {
  Header header;
  Twist twist;
};
template <class A>
void fields(A& a, TwistStamped& m) {
  a(m.header), a(m.twist);
}
INTENTGUIDE_ROS2_TYPE(TwistStamped, geometry_msgs);

struct Transform {
  Vector3 translation;
  Quaternion rotation;
};
template <class A>
void fields(A& a, Transform& m) {
  a(m.translation), a(m.rotation);
}
INTENTGUIDE_ROS2_TYPE(Transform, geometry_msgs);

struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Transform transform;
};
template <class A>
void fields(A& a, TransformStamped& m) {
  a(m.header), a(m.child_frame_id), a(m.transform);
}
INTENTGUIDE_ROS2_TYPE(TransformStamped, geometry_msgs);

// tf2_msgs
struct TFMessage {
  std::vector<TransformStamped> transforms;
};
template <class A>
void fields(A& a, TFMessage& m) {
  a(m.transforms);
}
INTENTGUIDE_ROS2_TYPE(TFMessage, tf2_msgs);

// sensor_msgs
struct JointState {
  Header header;
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort;  ///< rad, rad/s, N m (may be empty)
};
template <class A>
void fields(A& a, JointState& m) {
  a(m.header), a(m.name), a(m.position), a(m.velocity), a(m.effort);
}
INTENTGUIDE_ROS2_TYPE(JointState, sensor_msgs);

struct PointField {
  static constexpr std::uint8_t kFloat32 = 7;
  std::string name;
  std::uint32_t offset{0};
  std::uint8_t datatype{0};
  std::uint32_t count{0};
};
template <class A>
void fields(A& a, PointField& m) {
  a(m.name), a(m.offset), a(m.datatype), a(m.count);
}
INTENTGUIDE_ROS2_TYPE(PointField, sensor_msgs);

struct PointCloud2 {
  Header header;
  std::uint32_t height{0}, width{0};
  std::vector<PointField> fields;
  bool is_bigendian{false};
  std::uint32_t point_step{0}, row_step{0};
  std::vector<std::uint8_t> data;
  bool is_dense{false};
};
template <class A>
void fields(A& a, PointCloud2& m) {
  a(m.header), a(m.height), a(m.width), a(m.fields), a(m.is_bigendian), a(m.point_step), a(m.row_step), a(m.data), a(m.is_dense);
}
INTENTGUIDE_ROS2_TYPE(PointCloud2, sensor_msgs);

struct Imu {
  Header header;
  Quaternion orientation;
  std::array<double, 9> orientation_covariance{};
  Vector3 angular_velocity;
  std::array<double, 9> angular_velocity_covariance{};
  Vector3 linear_acceleration;
  std::array<double, 9> linear_acceleration_covariance{};
};
template <class A>
void fields(A& a, Imu& m) {
  a(m.header), a(m.orientation), a(m.orientation_covariance), a(m.angular_velocity), a(m.angular_velocity_covariance),
      a(m.linear_acceleration), a(m.linear_acceleration_covariance);
}
INTENTGUIDE_ROS2_TYPE(Imu, sensor_msgs);

// rcl_interfaces
struct Log {
  Time stamp;
  std::uint8_t level{0};  ///< 10 debug, 20 info, 30 warn, 40 error, 50 fatal
  std::string name, msg, file, function;
  std::uint32_t line{0};
};
template <class A>
void fields(A& a, Log& m) {
  a(m.stamp), a(m.level), a(m.name), a(m.msg), a(m.file), a(m.function), a(m.line);
}
INTENTGUIDE_ROS2_TYPE(Log, rcl_interfaces);

#undef INTENTGUIDE_ROS2_TYPE

}  // namespace intentguide::ros2
