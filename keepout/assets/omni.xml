<!-- Omni-directional small-size robot: 0.18 m diameter, 0.15 m tall, 2.5 kg, three wheels
     at 120 degrees, 0.08 m from the centre, each driving along the tangent (site x axis).
     Each wheel is a velocity servo acting at its contact point: ctrl is the wheel's angular
     speed (rad/s), gear = 1/wheel radius (1/0.025 m), ctrlrange is the motor's speed limit
     (80 rad/s = 2.0 m/s at the rim), forcerange its torque limit (N m), so the robot
     accelerates as its motors allow. Omni wheels' rollers let each wheel slide freely
     across its drive direction, so there is no lateral constraint.
     The hull rides 1 mm above the floor on planar joints (slide x, slide y, hinge z). -->
<mujoco model="omni">
  <compiler angle="radian"/>
  <custom>
    <numeric name="rated_speed" data="2.0"/>
    <numeric name="rated_acceleration" data="3.0"/>
    <numeric name="rated_angular_speed" data="8.0"/>
    <numeric name="rated_angular_acceleration" data="30.0"/>
  </custom>
  <worldbody>
    <body name="chassis" pos="0 0 0.076">
      <joint name="x" type="slide" axis="1 0 0" damping="0.2"/>
      <joint name="y" type="slide" axis="0 1 0" damping="0.2"/>
      <joint name="yaw" type="hinge" axis="0 0 1" damping="0.002"/>
      <geom name="hull" type="cylinder" size="0.09 0.075" mass="2.5" contype="1" conaffinity="1"
            friction="0.3 0.005 0.0001" rgba="0.2 0.3 0.9 1"/>
      <geom name="heading" type="box" pos="0.07 0 0.076" size="0.02 0.01 0.001" contype="0"
            conaffinity="0" mass="0" rgba="1 1 1 1"/>
      <site name="wheel0" pos="0 0.08 -0.05" euler="0 0 3.141592653589793"/>
      <site name="wheel1" pos="-0.06928203230275509 -0.04 -0.05" euler="0 0 -1.0471975511965976"/>
      <site name="wheel2" pos="0.06928203230275509 -0.04 -0.05" euler="0 0 1.0471975511965976"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="wheel0" site="wheel0" gear="40 0 0 0 0 0" kv="0.2" ctrlrange="-80 80"
              forcelimited="true" forcerange="-0.14 0.14"/>
    <velocity name="wheel1" site="wheel1" gear="40 0 0 0 0 0" kv="0.2" ctrlrange="-80 80"
              forcelimited="true" forcerange="-0.14 0.14"/>
    <velocity name="wheel2" site="wheel2" gear="40 0 0 0 0 0" kv="0.2" ctrlrange="-80 80"
              forcelimited="true" forcerange="-0.14 0.14"/>
  </actuator>
</mujoco>
