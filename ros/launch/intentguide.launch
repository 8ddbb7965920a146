<!-- intentguide between a handle driver, a UR driver and a camera. Remap the topics to yours:
       roslaunch intentguide intentguide.launch sim:=true          (no other node needed)
     with ROS_PACKAGE_PATH including build/ros (the build lays the package out there). -->
<launch>
  <arg name="sim" default="false"/>
  <arg name="config" default="$(find intentguide)/config/intentguide.yaml"/>
  <arg name="perception_config" default="$(find intentguide)/config/perception.yaml"/>
  <arg name="handle_pose" default="intentguide/handle/pose"/>
  <arg name="handle_force" default="intentguide/handle/force"/>
  <arg name="joint_states" default="/joint_states"/>
  <node name="intentguide" pkg="intentguide" type="intentguide_node" output="screen" required="true">
    <rosparam command="load" file="$(find intentguide)/config/intentguide_node.yaml"/>
    <param name="sim" value="$(arg sim)"/>
    <param name="config" value="$(arg config)"/>
    <param name="perception_config" value="$(arg perception_config)"/>
    <remap from="~handle/pose" to="$(arg handle_pose)"/>
    <remap from="~handle/force" to="$(arg handle_force)"/>
    <remap from="~joint_states" to="$(arg joint_states)"/>
  </node>
</launch>
