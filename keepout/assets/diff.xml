<!-- Differential-drive small-size robot: 0.18 m diameter, 0.15 m tall, 2.5 kg, two wheels
     on an axle through the centre, 0.075 m either side, both driving along the robot's x
     axis. Wheels are velocity servos at their contact points (ctrl in rad/s, gear = 1/0.025 m,
     speed limit 60 rad/s = 1.5 m/s at the rim, torque limit in N m). Ordinary wheels do not
     slide sideways: the "grip" actuator is a stiff damper on the axle's lateral velocity,
     capped at the tyres' friction force (0.8 x 2.5 kg x 9.81 m/s^2 = 19.6 N), so the robot
     cannot strafe. The hull rides 1 mm above the floor on planar joints. -->
<mujoco model="diff">
  <compiler angle="radian"/>
  <custom>
    <numeric name="rated_speed" data="1.5"/>
    <numeric name="rated_acceleration" data="2.0"/>
    <numeric name="rated_angular_speed" data="6.0"/>
    <numeric name="rated_angular_acceleration" data="20.0"/>
  </custom>
  <worldbody>
    <body name="chassis" pos="0 0 0.076">
      <joint name="x" type="slide" axis="1 0 0" damping="0.2"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.2"/>
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0.002"/>
      <geom name="hull" type="cylinder" size="0.09 0.075" mass="2.5" contype="1" conaffinity="1"
            friction="0.3 0.005 0.0001" rgba="0.9 0.7 0.1 1"/>
      <geom name="heading" type="box" pos="0.07 0 0.076" size="0.02 0.01 0.001" contype="0"
            conaffinity="0" mass="0" rgba="1 1 1 1"/>
      <site name="wheel0" pos="0 0.075 -0.05"/>
      <site name="wheel1" pos="0 -0.075 -0.05"/>
      <site name="axle" pos="0 0 -0.05"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="wheel0" site="wheel0" gear="40 0 0 0 0 0" kv="0.2" ctrlrange="-60 60"
              forcelimited="true" forcerange="-0.075 0.075"/>
    <velocity name="wheel1" site="wheel1" gear="40 0 0 0 0 0" kv="0.2" ctrlrange="-60 60"
              forcelimited="true" forcerange="-0.075 0.075"/>
    <velocity name="grip" site="axle" gear="0 1 0 0 0 0" kv="4000" forcelimited="true"
              forcerange="-19.6 19.6"/>
  </actuator>
</mujoco>
