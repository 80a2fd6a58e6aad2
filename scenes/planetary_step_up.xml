<mujoco model="Four-planet step-up stage 28/26/80, carrier in, ring held, sun out">
  <compiler angle="radian" autolimits="true" meshdir="planetary_step_up_assets" />
  <option timestep="1.8310546875000001e-06" integrator="RK4" gravity="0 0 0">
    <flag contact="disable" gravity="disable" />
  </option>
  <asset>
    <mesh name="stage_sun_teeth" file="stage_sun.stl" />
    <mesh name="stage_ring_teeth" file="stage_ring.stl" />
    <mesh name="stage_carrier_teeth" file="stage_carrier.stl" />
    <mesh name="stage_planet1_teeth" file="stage_planet1.stl" />
    <mesh name="stage_planet2_teeth" file="stage_planet2.stl" />
    <mesh name="stage_planet3_teeth" file="stage_planet3.stl" />
    <mesh name="stage_planet4_teeth" file="stage_planet4.stl" />
  </asset>
  <worldbody>
    <body name="stage_sun" pos="0.0 0.0 0.0">
      <joint name="stage_sun_x" type="slide" axis="1 0 0" stiffness="100000000.0" damping="304.31562562576374" />
      <joint name="stage_sun_y" type="slide" axis="0 1 0" stiffness="100000000.0" damping="304.31562562576374" />
      <joint name="input_rot" type="hinge" axis="0.0 0.0 -1.0" />
      <inertial pos="0 0 0" mass="0.5788" diaginertia="0.00011344 0.00011344 0.00022688" />
      <geom name="stage_sun_teeth" type="mesh" mesh="stage_sun_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.75 0.6 0.3 1" />
    </body>
    <body name="stage_ring" pos="0.0 0.0 0.0">
      <joint name="stage_ring_x" type="slide" axis="1 0 0" stiffness="100000000.0" damping="493.75297467458364" />
      <joint name="stage_ring_y" type="slide" axis="0 1 0" stiffness="100000000.0" damping="493.75297467458364" />
      <joint name="stage_ring_rot" type="hinge" axis="0.0 0.0 1.0" stiffness="18906250.0" damping="18.508133347261143" />
      <inertial pos="0 0 0" mass="1.5237" diaginertia="0.005662 0.005662 0.011324" />
      <geom name="stage_ring_teeth" type="mesh" mesh="stage_ring_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.55 0.55 0.6 1" />
    </body>
    <body name="stage_carrier" pos="0.0 0.0 0.0">
      <joint name="stage_carrier_x" type="slide" axis="1 0 0" stiffness="100000000.0" damping="709.9070361674126" />
      <joint name="stage_carrier_y" type="slide" axis="0 1 0" stiffness="100000000.0" damping="709.9070361674126" />
      <joint name="output_rot" type="hinge" axis="0.0 0.0 -1.0" />
      <inertial pos="0 0 0" mass="3.1498" diaginertia="0.0050395 0.0050395 0.010079" />
      <geom name="stage_carrier_teeth" type="mesh" mesh="stage_carrier_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.35 0.45 0.6 1" />
      <body name="stage_planet1" pos="3.3065463576978537e-18 0.054 0.0">
        <joint name="stage_planet1_radial" type="slide" axis="6.123233995736766e-17 1.0 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet1_tangential" type="slide" axis="-1.0 1.2246467991473532e-16 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet1_rot" type="hinge" axis="0.0 0.0 1.0" />
        <inertial pos="0 0 0" mass="0.4991" diaginertia="8.434e-05 8.434e-05 0.00016868" />
        <geom name="stage_planet1_teeth" type="mesh" mesh="stage_planet1_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.7 0.7 0.75 1" />
      </body>
      <body name="stage_planet2" pos="-0.054 6.613092715395707e-18 0.0">
        <joint name="stage_planet2_radial" type="slide" axis="-1.0 1.2246467991473532e-16 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet2_tangential" type="slide" axis="-1.8369701987210297e-16 -1.0 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet2_rot" type="hinge" axis="0.0 0.0 1.0" />
        <inertial pos="0 0 0" mass="0.4991" diaginertia="8.434e-05 8.434e-05 0.00016868" />
        <geom name="stage_planet2_teeth" type="mesh" mesh="stage_planet2_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.7 0.7 0.75 1" />
      </body>
      <body name="stage_planet3" pos="-9.91963907309356e-18 -0.054 0.0">
        <joint name="stage_planet3_radial" type="slide" axis="-1.8369701987210297e-16 -1.0 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet3_tangential" type="slide" axis="1.0 -2.4492935982947064e-16 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet3_rot" type="hinge" axis="0.0 0.0 1.0" />
        <inertial pos="0 0 0" mass="0.4991" diaginertia="8.434e-05 8.434e-05 0.00016868" />
        <geom name="stage_planet3_teeth" type="mesh" mesh="stage_planet3_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.7 0.7 0.75 1" />
      </body>
      <body name="stage_planet4" pos="0.054 -1.3226185430791415e-17 0.0">
        <joint name="stage_planet4_radial" type="slide" axis="1.0 -2.4492935982947064e-16 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet4_tangential" type="slide" axis="3.061616997868383e-16 1.0 0.0" stiffness="100000000.0" damping="282.58803937888104" springref="0.0" />
        <joint name="stage_planet4_rot" type="hinge" axis="0.0 0.0 1.0" />
        <inertial pos="0 0 0" mass="0.4991" diaginertia="8.434e-05 8.434e-05 0.00016868" />
        <geom name="stage_planet4_teeth" type="mesh" mesh="stage_planet4_teeth" contype="0" conaffinity="0" group="1" mass="0" rgba="0.7 0.7 0.75 1" />
      </body>
    </body>
    <body name="clock_body">
      <joint name="clock" type="slide" axis="0 0 1" />
      <inertial pos="0 0 0" mass="1" diaginertia="1 1 1" />
    </body>
  </worldbody>
  <actuator>
    <motor name="input_rot_torque" joint="input_rot" gear="1" />
    <motor name="output_rot_torque" joint="output_rot" gear="1" />
  </actuator>
  <keyframe>
    <key name="nominal" qvel="0.0 0.0 323.13524436923586 0.0 0.0 0.0 0.0 0.0 83.7758040957278 0.0 0.0 257.7717049099317 0.0 0.0 257.7717049099317 0.0 0.0 257.7717049099317 0.0 0.0 257.7717049099317 1.0" ctrl="-207.4074074074074 800.0" />
  </keyframe>
</mujoco>
