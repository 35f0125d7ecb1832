<!-- The whole closed loop over ROS: thicket_flight_node (lockstep) flown by the simulator
     (thicket fly with its ros flag), on simulated time. After `source build/ros/setup.bash`:
       roslaunch thicket_ros sim_flight.launch distance:=200 seed:=3 perception:=groundtruth-depth pose:=flow
     perception: known-obstacles | groundtruth-depth | stereo-depth | monocular (needs model)
     pose: groundtruth | flow. Results in $(arg out) as thicket fly writes them. -->
<launch>
  <arg name="perception" default="groundtruth-depth"/>
  <arg name="pose" default="flow"/>
  <arg name="distance" default="200"/>
  <arg name="seed" default="1"/>
  <arg name="model" default=""/>
  <arg name="config" default=""/>
  <arg name="out" default="$(env PWD)/ros_flight"/>
  <arg name="bag" default=""/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="thicket_ros" type="thicket_flight_node" name="thicket_flight_node" output="screen"
        required="true">
    <param name="lockstep" value="true"/>
    <param name="perception" value="$(eval {'known-obstacles': 'points', 'groundtruth-depth': 'depth', 'stereo-depth': 'depth', 'monocular': 'monocular'}[perception])"/>
    <param name="pose" value="$(eval {'groundtruth': 'external', 'flow': 'flow'}[pose])"/>
    <param name="model" value="$(arg model)"/>
    <param name="config" value="$(arg config)"/>
  </node>
  <node pkg="thicket_ros" type="thicket_sim" name="thicket_sim" output="screen" required="true"
        args="$(eval '--seed ' + str(seed) + ' fly --ros --perception ' + perception + ' --pose ' + pose + ' --distance ' + str(distance) + ' --out ' + out + (' --model ' + model if model else '') + (' --bag ' + bag if bag else ''))"/>
</launch>
