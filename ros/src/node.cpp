// intentguide_node: the ROS 1 driver of the session core. Converts messages to the ROS-free
// session::Session and back; no algorithm or loop logic lives here (prediction runs on the
// session's own thread, so the force timer never waits for it). `_sim:=true` runs the project's simulated UR5 and
// operator instead of subscribing, publishing the same topics a real setup would.
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float32MultiArray.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/Int32.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "intentguide/core/geometry.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/session/parameters.hpp"
#include "intentguide/session/session.hpp"
#include "intentguide/sim/paced.hpp"
#ifdef INTENTGUIDE_HAVE_PCL
#include "intentguide/perception/config.hpp"
#include "intentguide/perception/tabletop.hpp"
#endif

namespace ig = intentguide;
using ig::session::TickOutput;

namespace {

struct Params {
  bool sim{false};
  std::string config, perception_config, model, frame{"world"}, robot_output{"joint_velocity"}, ee_source{"topic"};
  std::string ee_frame{"tool0"};
  std::vector<std::string> joint_names{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                       "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  double marker_rate{10.0};
  std::string sim_scene{"training"}, sim_operator{"expert"};
  int sim_seed{1};
};

geometry_msgs::Pose toMsg(const ig::Pose& p) {
  geometry_msgs::Pose m;
  m.position.x = p.position.x();
  m.position.y = p.position.y();
  m.position.z = p.position.z();
  m.orientation.w = p.orientation.w();
  m.orientation.x = p.orientation.x();
  m.orientation.y = p.orientation.y();
  m.orientation.z = p.orientation.z();
  return m;
}

class Node {
 public:
  /// `model`: only for the methods that run one, lstm, lstm+filter and fusion-lstm (null otherwise);
  /// `trajectron`: only for trajectron.
  Node(ros::NodeHandle& pnh, const Params& p, const ig::session::SessionConfig& sc,
       std::unique_ptr<ig::intent::IntentModel> model, std::unique_ptr<ig::intent::TrajectronModel> trajectron)
      : p_(p), session_config_(sc), model_(std::move(model)), trajectron_(std::move(trajectron)) {
    // 1000 deep: a burst from the publisher thread (after it was descheduled) is queued, not dropped.
    force_pub_ = pnh.advertise<geometry_msgs::WrenchStamped>("handle/force", 1000);
    prob_pub_ = pnh.advertise<std_msgs::Float32MultiArray>("intent/probabilities", 10);
    goal_pub_ = pnh.advertise<std_msgs::Int32>("intent/goal", 10);
    marker_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    joint_vel_pub_ = pnh.advertise<std_msgs::Float64MultiArray>("robot/joint_velocity", 10);
    twist_pub_ = pnh.advertise<geometry_msgs::TwistStamped>("robot/twist", 10);
  }

  [[nodiscard]] std::unique_ptr<ig::intent::Predictor> predictor() const {
    return ig::runtime::makeIntentPredictor(session_config_.runtime.intent, model_.get(), ig::runtime::kMaxObjects,
                                            trajectron_.get());
  }

  // Publishes one guidance step's outputs (force every step, intent at the marker rate or faster).
  void publish(const TickOutput& out, const ros::Time& stamp) {
    geometry_msgs::WrenchStamped w;
    w.header.stamp = stamp;
    w.header.frame_id = "handle";
    w.wrench.force.x = out.control.force.x();
    w.wrench.force.y = out.control.force.y();
    w.wrench.force.z = out.control.force.z();
    force_pub_.publish(w);
    if (out.control.fault != last_fault_) {  // each fault logged once, at its onset
      if (out.control.fault != ig::runtime::Fault::None)
        ROS_WARN("intentguide: %s: the handle force ramps to zero", ig::runtime::toString(out.control.fault));
      last_fault_ = out.control.fault;
    }
    if (++steps_ % 10 != 0) return;  // probabilities and goal at a tenth of the guidance rate
    std_msgs::Float32MultiArray probs;
    probs.layout.dim.resize(1);
    probs.layout.dim[0].label = "object";
    probs.layout.dim[0].size = static_cast<unsigned>(out.count);
    probs.layout.dim[0].stride = static_cast<unsigned>(out.count);
    for (int i = 0; i < out.count; ++i) probs.data.push_back(static_cast<float>(out.probabilities[i]));
    prob_pub_.publish(probs);
    std_msgs::Int32 goal;
    goal.data = out.control.goal;
    goal_pub_.publish(goal);
  }

  void publishMarkers(const TickOutput& out, const std::vector<Eigen::Vector3d>& objects, const ig::Pose& ee,
                      const ros::Time& stamp) {
    visualization_msgs::MarkerArray arr;
    for (std::size_t i = 0; i < objects.size() && static_cast<int>(i) < out.count; ++i) {
      const double pr = out.probabilities[i];
      visualization_msgs::Marker m;
      m.header.stamp = stamp;
      m.header.frame_id = p_.frame;
      m.ns = "objects";
      m.id = static_cast<int>(i);
      m.type = visualization_msgs::Marker::CUBE;
      m.pose.position.x = objects[i].x();
      m.pose.position.y = objects[i].y();
      m.pose.position.z = objects[i].z();
      m.pose.orientation.w = 1;
      m.scale.x = m.scale.y = 0.05;
      m.scale.z = 0.1;
      m.color.r = static_cast<float>(1.0 - pr);  // red = unlikely, green = the predicted goal
      m.color.g = static_cast<float>(pr);
      m.color.a = 0.9f;
      m.lifetime = ros::Duration(1.0);
      arr.markers.push_back(m);
      visualization_msgs::Marker t = m;
      t.ns = "probabilities";
      t.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      t.pose.position.z += 0.1;
      t.scale.z = 0.04;
      t.color.r = t.color.g = t.color.b = 1.0f;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%d: %.0f%%", static_cast<int>(i), 100.0 * pr);
      t.text = buf;
      arr.markers.push_back(t);
    }
    visualization_msgs::Marker f;
    f.header.stamp = stamp;
    f.header.frame_id = p_.frame;
    f.ns = "force";
    f.id = 0;
    f.type = visualization_msgs::Marker::ARROW;
    f.pose.orientation.w = 1;
    const Eigen::Vector3d world = session_config_.runtime.control.shaping.device_to_robot * out.control.force;
    geometry_msgs::Point a, b;
    a.x = ee.position.x();
    a.y = ee.position.y();
    a.z = ee.position.z();
    b.x = a.x + 0.02 * world.x();  // 2 cm per newton
    b.y = a.y + 0.02 * world.y();
    b.z = a.z + 0.02 * world.z();
    f.points = {a, b};
    f.scale.x = 0.01;
    f.scale.y = 0.02;
    f.color.r = f.color.g = 1.0f;
    f.color.a = 1.0f;
    f.lifetime = ros::Duration(1.0);
    arr.markers.push_back(f);
    marker_pub_.publish(arr);
  }

  void publishCommand(const ig::session::RobotCommand& c, const ros::Time& stamp) {
    if (p_.robot_output == "joint_velocity" || p_.robot_output == "both") {
      std_msgs::Float64MultiArray v;
      v.data.assign(c.joint_velocity.data(), c.joint_velocity.data() + 6);
      joint_vel_pub_.publish(v);
    }
    if (p_.robot_output == "twist" || p_.robot_output == "both") {
      geometry_msgs::TwistStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = p_.frame;
      t.twist.linear.x = c.linear.x();
      t.twist.linear.y = c.linear.y();
      t.twist.linear.z = c.linear.z();
      t.twist.angular.x = c.angular.x();
      t.twist.angular.y = c.angular.y();
      t.twist.angular.z = c.angular.z();
      twist_pub_.publish(t);
    }
  }

  const Params& params() const { return p_; }
  const ig::session::SessionConfig& sessionConfig() const { return session_config_; }

 private:
  Params p_;
  ig::session::SessionConfig session_config_;
  std::unique_ptr<ig::intent::IntentModel> model_;
  std::unique_ptr<ig::intent::TrajectronModel> trajectron_;
  ros::Publisher force_pub_, prob_pub_, goal_pub_, marker_pub_, joint_vel_pub_, twist_pub_;
  long steps_{0};
  ig::runtime::Fault last_fault_{ig::runtime::Fault::None};
};

// Real setup: subscribe, tick the session on a steady timer.
void runLive(ros::NodeHandle& pnh, Node& node) {
  const Params& p = node.params();
  ig::session::Session session(node.predictor(), node.sessionConfig());
  const ros::Time t0 = ros::Time::now();
  auto rel = [t0](const ros::Time& stamp) { return (stamp.isZero() ? ros::Time::now() : stamp).toSec() - t0.toSec(); };
  std::vector<Eigen::Vector3d> objects;
  std::vector<ros::Subscriber> subs;
  subs.push_back(pnh.subscribe<geometry_msgs::PoseStamped>(
      "handle/pose", 10, [&](const geometry_msgs::PoseStamped::ConstPtr& m) { session.setHandle(ig::poseFromMsg(m->pose)); }));
  subs.push_back(
      pnh.subscribe<std_msgs::Bool>("handle/clutch", 10, [&](const std_msgs::Bool::ConstPtr& m) { session.setClutch(m->data); }));
  if (p.ee_source == "topic")
    subs.push_back(pnh.subscribe<geometry_msgs::PoseStamped>("ee/pose", 10, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
      session.setEePose(rel(m->header.stamp), ig::poseFromMsg(m->pose));
    }));
  subs.push_back(pnh.subscribe<sensor_msgs::JointState>("joint_states", 10, [&](const sensor_msgs::JointState::ConstPtr& m) {
    ig::robot::Joints q;
    for (int j = 0; j < 6; ++j) {
      const auto it = std::find(m->name.begin(), m->name.end(), p.joint_names[static_cast<std::size_t>(j)]);
      if (it == m->name.end() || static_cast<std::size_t>(it - m->name.begin()) >= m->position.size()) return;
      q[j] = m->position[static_cast<std::size_t>(it - m->name.begin())];
    }
    session.setJoints(rel(m->header.stamp), q, p.ee_source == "joints");
  }));
  subs.push_back(pnh.subscribe<geometry_msgs::PoseArray>("objects", 2, [&](const geometry_msgs::PoseArray::ConstPtr& m) {
    objects.clear();
    for (const auto& pose : m->poses) objects.emplace_back(pose.position.x, pose.position.y, pose.position.z);
    session.setObjects(rel(m->header.stamp), objects);
  }));
#ifdef INTENTGUIDE_HAVE_PCL
  ig::perception::PerceptionConfig pc = p.perception_config.empty() ? ig::perception::PerceptionConfig{}
                                                                    : ig::perception::loadPerceptionConfig(p.perception_config);
  auto pipeline = std::make_shared<ig::perception::TabletopPipeline>(pc.tabletop);
  auto tracker = std::make_shared<ig::perception::ObjectTracker>(pc.tracker);
  subs.push_back(
      pnh.subscribe<sensor_msgs::PointCloud2>("points", 1, [&, pipeline, tracker](const sensor_msgs::PointCloud2::ConstPtr& m) {
        ig::perception::PointCloud cloud;
        cloud.width = m->width;
        cloud.height = m->height;
        cloud.points.reserve(static_cast<std::size_t>(m->width) * m->height);
        for (sensor_msgs::PointCloud2ConstIterator<float> x(*m, "x"), y(*m, "y"), z(*m, "z"); x != x.end(); ++x, ++y, ++z)
          cloud.points.emplace_back(*x, *y, *z);
        const auto res = pipeline->process(cloud);
        for (const auto& w : res.warnings) ROS_WARN_THROTTLE(5.0, "perception: %s", w.c_str());
        const auto& scene = tracker->update(rel(m->header.stamp), res.objects);
        objects.clear();
        for (const auto& o : scene.objects) objects.push_back(o.center);
        session.setObjects(rel(m->header.stamp), objects);
      }));
#endif
  std::unique_ptr<tf2_ros::Buffer> tf_buffer;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;
  if (p.ee_source == "tf") {
    tf_buffer = std::make_unique<tf2_ros::Buffer>();
    tf_listener = std::make_unique<tf2_ros::TransformListener>(*tf_buffer);
  }
  const double rate = node.sessionConfig().runtime.guidance_rate;
  const TickOutput* last = nullptr;
  // One timer: the session's tick runs the force every period and the robot command on its
  // robot periods.
  ros::SteadyTimer guidance = pnh.createSteadyTimer(ros::WallDuration(1.0 / rate), [&](const ros::SteadyTimerEvent&) {
    if (tf_buffer) {
      try {
        const auto tr = tf_buffer->lookupTransform(p.frame, p.ee_frame, ros::Time(0));
        geometry_msgs::Pose pose;
        pose.position.x = tr.transform.translation.x;
        pose.position.y = tr.transform.translation.y;
        pose.position.z = tr.transform.translation.z;
        pose.orientation = tr.transform.rotation;
        session.setEePose(rel(tr.header.stamp), ig::poseFromMsg(pose));
      } catch (const tf2::TransformException&) {
      }
    }
    const ros::Time now = ros::Time::now();
    last = &session.tick(now.toSec() - t0.toSec());
    node.publish(*last, now);
    if (last->robot_period) node.publishCommand(session.command(), now);
  });
  ros::SteadyTimer markers = pnh.createSteadyTimer(ros::WallDuration(1.0 / p.marker_rate), [&](const ros::SteadyTimerEvent&) {
    if (last) node.publishMarkers(*last, objects, session.ee(), ros::Time::now());
  });
  ROS_INFO("intentguide: live, guidance %.0f Hz, robot %.0f Hz, EE from %s, prediction on its own thread", rate,
           node.sessionConfig().robot_rate, p.ee_source.c_str());
  ros::spin();
}

// Simulation: trials of the project's simulator, paced to the wall clock (sim::runPacedSimulation
// on its own thread); the node publishes what a real setup's drivers would (handle, clutch, EE,
// joints... as inputs) plus its outputs, from a publisher thread draining the loop's ring.
void runSim(ros::NodeHandle& pnh, Node& node) {
  const Params& p = node.params();
  auto handle_pub = pnh.advertise<geometry_msgs::PoseStamped>("handle/pose", 10);
  auto clutch_pub = pnh.advertise<std_msgs::Bool>("handle/clutch", 10, true);
  auto ee_pub = pnh.advertise<geometry_msgs::PoseStamped>("ee/pose", 10);
  auto objects_pub = pnh.advertise<geometry_msgs::PoseArray>("objects", 2);
  auto goal_pub = pnh.advertise<std_msgs::Int32>("sim/goal", 10, true);
  std::atomic<bool> stop{false};
  auto ring = std::make_unique<ig::sim::SimRing>();
  // The publisher: drains the ring at about 1 kHz and does every publish.
  std::thread publisher([&] {
    auto frame = std::make_unique<ig::sim::SimFrame>();
    ig::sim::SimFrame& o = *frame;
    std::vector<Eigen::Vector3d> centres;
    for (;;) {
      if (!ring->pop(o)) {
        if (stop) break;
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        continue;
      }
      if (o.announce_goal >= 0 || o.announce_release) {
        std_msgs::Bool clutch;
        clutch.data = o.announce_goal >= 0;
        if (o.announce_goal >= 0) {
          std_msgs::Int32 g;
          g.data = o.announce_goal;
          goal_pub.publish(g);
        } else {
          ROS_INFO("intentguide sim: trial %d, goal %d, %s after %.2f s", o.trial, o.trial_goal,
                   o.reached ? "reached" : "timeout", o.duration);
        }
        clutch_pub.publish(clutch);
        continue;
      }
      ros::Time stamp;
      stamp.fromNSec(static_cast<std::uint64_t>(o.wall_ns));
      node.publish(o.out, stamp);
      if (o.out.robot_period) {
        node.publishCommand(o.command, stamp);
        geometry_msgs::PoseStamped ee, handle;
        ee.header.stamp = handle.header.stamp = stamp;
        ee.header.frame_id = p.frame;
        handle.header.frame_id = "handle";
        ee.pose = toMsg(o.ee);
        handle.pose = toMsg(o.handle);
        ee_pub.publish(ee);
        handle_pub.publish(handle);
      }
      centres.assign(o.objects, o.objects + o.count);
      if (o.step % 10 == 0) {  // a 100 Hz object stream
        geometry_msgs::PoseArray arr;
        arr.header.stamp = stamp;
        arr.header.frame_id = p.frame;
        for (const auto& c : centres) {
          ig::Pose op;
          op.position = c;
          arr.poses.push_back(toMsg(op));
        }
        objects_pub.publish(arr);
      }
      if (o.step % 100 == 0) node.publishMarkers(o.out, centres, o.ee, stamp);
    }
  });
  std::thread worker([&] {
    ig::sim::PacedSimOptions so;
    so.scene = p.sim_scene;
    so.operator_profile = p.sim_operator;
    so.seed = p.sim_seed;
    so.session = node.sessionConfig();
    ig::sim::runPacedSimulation(so, node.predictor(), *ring, stop,
                                [](const std::string& line) { ROS_INFO("intentguide sim: %s", line.c_str()); });
  });
  ROS_INFO("intentguide: simulation (%s scene, %s operator)", p.sim_scene.c_str(), p.sim_operator.c_str());
  ros::spin();
  stop = true;
  worker.join();
  publisher.join();
  if (ring->dropped() > 0) ROS_WARN("intentguide sim: %ld periods not published (publisher behind)", ring->dropped());
}

// A ROS parameter's value as YAML text, for the session's parameter table to check.
std::string yamlText(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return static_cast<bool>(v) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", static_cast<double>(v));
      return buf;
    }
    case XmlRpc::XmlRpcValue::TypeString: return "\"" + static_cast<std::string>(v) + "\"";
    case XmlRpc::XmlRpcValue::TypeArray: {
      std::string s = "[";
      for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + yamlText(v[i]);
      return s + "]";
    }
    default: return "{unsupported ROS parameter type}";
  }
}

// Every session parameter is also a private ROS parameter, '/' for '.' (~shaping/max_force_n,
// ~robot/rate_hz), applied over the config file with the same checks.
void applyRosParameters(ros::NodeHandle& pnh, ig::session::SessionConfig& config) {
  const std::pair<const char*, const char*> renamed[] = {{"robot_rate_hz", "robot.rate_hz"},
                                                         {"objects_timeout_s", "robot.objects_timeout_s"},
                                                         {"joints_timeout_s", "robot.joints_timeout_s"},
                                                         {"position_scale", "mapping.position_scale"}};
  for (const auto& [old_name, key] : renamed) {
    XmlRpc::XmlRpcValue v;
    if (!pnh.getParam(old_name, v)) continue;
    std::string now = key;
    std::replace(now.begin(), now.end(), '.', '/');
    ROS_WARN("intentguide: ~%s is now ~%s (applied)", old_name, now.c_str());
    ig::session::setParameter(config, key, yamlText(v), std::string("ROS parameter ~") + old_name);
  }
  for (const auto& param : ig::session::sessionParameters()) {
    std::string name = param.key;
    std::replace(name.begin(), name.end(), '.', '/');
    XmlRpc::XmlRpcValue v;
    if (pnh.getParam(name, v)) ig::session::setParameter(config, param.key, yamlText(v), "ROS parameter ~" + name);
  }
  ig::session::checkSessionConfig(config);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "intentguide");
  ros::NodeHandle pnh("~");
  Params p;
  pnh.param("sim", p.sim, p.sim);
  pnh.param("config", p.config, p.config);
  pnh.param("perception_config", p.perception_config, p.perception_config);
  pnh.param("model", p.model, p.model);
  pnh.param("frame_id", p.frame, p.frame);
  pnh.param("ee_source", p.ee_source, p.ee_source);
  pnh.param("ee_frame", p.ee_frame, p.ee_frame);
  pnh.param("joint_names", p.joint_names, p.joint_names);
  pnh.param("robot_output", p.robot_output, p.robot_output);
  pnh.param("marker_rate_hz", p.marker_rate, p.marker_rate);
  pnh.param("sim_scene", p.sim_scene, p.sim_scene);
  pnh.param("sim_operator", p.sim_operator, p.sim_operator);
  pnh.param("sim_seed", p.sim_seed, p.sim_seed);
  try {
    if (p.ee_source != "topic" && p.ee_source != "joints" && p.ee_source != "tf")
      throw std::runtime_error("~ee_source must be topic, joints or tf, found '" + p.ee_source + "'");
    if (p.robot_output != "joint_velocity" && p.robot_output != "twist" && p.robot_output != "both")
      throw std::runtime_error("~robot_output must be joint_velocity, twist or both, found '" + p.robot_output + "'");
    if (p.joint_names.size() != 6) throw std::runtime_error("~joint_names must list the 6 UR5 joints");
    ig::session::SessionConfig bc = p.config.empty() ? ig::session::SessionConfig{} : ig::session::loadSessionConfig(p.config);
    bc.prediction_mode = ig::session::PredictionMode::Thread;  // the force timer never waits for a prediction
    applyRosParameters(pnh, bc);
    std::string model_file;
    std::unique_ptr<ig::intent::IntentModel> model =
        ig::runtime::loadIntentModel(bc.runtime.intent, p.model, "~model", &model_file);
    if (model) {
      ROS_INFO("intentguide: intent method %s, model %s", ig::runtime::toString(bc.runtime.intent.method), model_file.c_str());
      // The model's rate against the prediction period and the EE stream (at the robot rate):
      // refused when it cannot be fed as trained, said when it is sampled down.
      const std::string note = ig::session::checkPredictionRate(model->rate, bc.robot_rate, bc.runtime.control.prediction_period);
      if (!note.empty()) ROS_INFO("intentguide: %s", note.c_str());
    }
    std::unique_ptr<ig::intent::TrajectronModel> trajectron =
        ig::runtime::loadTrajectronModel(bc.runtime.intent, p.model, "~model", &model_file);
    if (trajectron)
      ROS_INFO("intentguide: intent method %s, model %s", ig::runtime::toString(bc.runtime.intent.method), model_file.c_str());
    else if (!model)
      ROS_INFO("intentguide: intent method %s", ig::runtime::toString(bc.runtime.intent.method));
    Node node(pnh, p, bc, std::move(model), std::move(trajectron));
    if (p.sim)
      runSim(pnh, node);
    else
      runLive(pnh, node);
  } catch (const std::exception& e) {
    ROS_FATAL("intentguide: %s", e.what());
    return 2;
  }
  return 0;
}
