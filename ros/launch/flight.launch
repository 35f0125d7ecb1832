<!-- thicket_flight_node on a vehicle: the stack only, its topics remapped to the vehicle's.
     After `source build/ros/setup.bash`:
       roslaunch thicket_ros flight.launch model:=/path/depth.yml \
         front:=/usb_cam down:=/px4flow/camera imu:=/mavros/imu/data range:=/mavros/distance_sensor/hrlv_ez4_pub \
         cmd_vel:=/mavros/setpoint_velocity/cmd_vel
     cmd_vel is in the yaw-aligned body frame (x forward, y left, z up), stamped: give MAVROS
     a body frame for it (its setpoint_velocity mav_frame parameter) and check the axes on the
     bench before flying. -->
<launch>
  <arg name="config" default=""/>
  <arg name="model" default=""/>
  <arg name="perception" default="monocular"/>
  <arg name="pose" default="flow"/>
  <arg name="multiple_predictions" default="true"/>
  <arg name="front" default="front"/>
  <arg name="down" default="down"/>
  <arg name="imu" default="imu"/>
  <arg name="range" default="range"/>
  <arg name="cmd_vel" default="cmd_vel"/>
  <node pkg="thicket_ros" type="thicket_flight_node" name="thicket_flight_node" output="screen"
        required="true">
    <param name="config" value="$(arg config)"/>
    <param name="model" value="$(arg model)"/>
    <param name="perception" value="$(arg perception)"/>
    <param name="pose" value="$(arg pose)"/>
    <param name="multiple_predictions" value="$(arg multiple_predictions)"/>
    <remap from="front/image_raw" to="$(arg front)/image_raw"/>
    <remap from="front/camera_info" to="$(arg front)/camera_info"/>
    <remap from="down/image_raw" to="$(arg down)/image_raw"/>
    <remap from="down/camera_info" to="$(arg down)/camera_info"/>
    <remap from="imu" to="$(arg imu)"/>
    <remap from="range" to="$(arg range)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel)"/>
  </node>
</launch>
