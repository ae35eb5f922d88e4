<!-- RoboCup small-size field (Bowling 2003, section 7.1.1): 2.8 m x 2.3 m playing surface
     with short walls and a marked centre circle. SI units throughout (m, kg, s, rad).
     Collision bits: 1 = robots, walls and ball; 4 = floor and ball (robot hulls never touch
     the floor, so floor friction cannot cap their speed). -->
<mujoco model="field">
  <compiler angle="radian"/>
  <!-- The implicit integrator, not implicitfast: the robots' wheel and grip servos are stiff
       dampers along the robot's own axes, which couple the field-frame x and y joints when a
       robot faces off an axis. implicitfast adds the servos' damping to the mass matrix only
       where that matrix has entries, and a robot's mass matrix (slide x, slide y, hinge z)
       is diagonal, so it dropped the coupling: a diff robot facing 45 degrees accelerated at
       half its rate, as if damped sideways and forwards at once. implicit keeps it. -->
  <option timestep="0.0016666666666666668" integrator="implicit" cone="elliptic"/>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <default>
    <default class="wall">
      <geom type="box" contype="1" conaffinity="1" rgba="0.9 0.9 0.9 1" friction="0.3 0.005 0.0001"/>
    </default>
    <default class="marking">
      <geom contype="0" conaffinity="0" rgba="1 1 1 1"/>
    </default>
  </default>
  <worldbody>
    <light name="overhead" pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="1.6 1.35 0.01" contype="4" conaffinity="4"
          rgba="0.1 0.5 0.15 1" friction="0.5 0.005 0.0001"/>
    <!-- Walls 0.1 m tall, 0.02 m thick, their inner faces on the field boundary. -->
    <geom name="wall_north" class="wall" pos="0 1.16 0.05" size="1.42 0.01 0.05"/>
    <geom name="wall_south" class="wall" pos="0 -1.16 0.05" size="1.42 0.01 0.05"/>
    <geom name="wall_east" class="wall" pos="1.41 0 0.05" size="0.01 1.17 0.05"/>
    <geom name="wall_west" class="wall" pos="-1.41 0 0.05" size="0.01 1.17 0.05"/>
    <!-- Centre circle, radius 0.25 m, drawn as a thin disc (visual only). -->
    <geom name="centre_circle" class="marking" type="cylinder" pos="0 0 0.0005" size="0.25 0.0005"
          rgba="1 1 1 0.35"/>
    <geom name="centre_line" class="marking" type="box" pos="0 0 0.0006" size="0.005 1.15 0.0005"/>
    <camera name="overhead" pos="0 0 4" xyaxes="1 0 0 0 1 0" fovy="40"/>
  </worldbody>
</mujoco>
