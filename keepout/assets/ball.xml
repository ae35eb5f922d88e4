<!-- Golf ball: 0.043 m diameter, 0.046 kg. Rolls on the floor (condim 6 gives rolling
     friction) and bounces off walls and robots. The world attaches it
     on a free joint (MuJoCo allows free joints only on top-level bodies). -->
<mujoco model="ball">
  <compiler angle="radian"/>
  <worldbody>
    <geom name="ball" type="sphere" size="0.0215" mass="0.046" contype="5" conaffinity="5"
          condim="6" friction="0.5 0.005 0.0011" solref="0.005 0.3" rgba="1 0.5 0 1"/>
  </worldbody>
</mujoco>
