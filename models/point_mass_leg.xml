<!-- gaitopt: the point mass on a massless telescoping leg of Srinivasan & Ruina (2006), in the
     dimensionless units m = g = l_max = 1 (docs/mujoco.md).
     The leg is a spatial tendon from a foot site on a mocap body (moved to each new foot point)
     to a site on the mass; the actuator on it is the leg force F, positive pushing. A tendon has
     no mass, so the stance equations (1) hold exactly; a leg body of tiny mass would bias them. -->
<mujoco model="gaitopt_point_mass_leg">
  <compiler angle="radian"/>
  <!-- No contacts, constraints or passive forces exist in this model; disabling their stages
       halves the cost of a step. -->
  <option gravity="0 0 -1" timestep="0.001" integrator="RK4">
    <flag contact="disable" constraint="disable" passive="disable"/>
  </option>

  <!-- Rendering only; the physics does not read these. -->
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.72 0.74 0.77" width="256" height="256"
             mark="edge" markrgb="0.55 0.57 0.6"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.72 0.84" rgb2="0.97 0.97 0.98" width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="4 4" texuniform="true" reflectance="0"/>
  </asset>

  <worldbody>
    <light pos="0 -3 4" dir="0 0.6 -0.8" directional="true"/>
    <geom name="ground" type="plane" size="50 8 0.1" material="grid" contype="0" conaffinity="0"/>
    <body name="foot" mocap="true" pos="0 0 0">
      <site name="foot" size="0.03" rgba="0.2 0.2 0.2 1"/>
    </body>
    <body name="mass" pos="0 0 0">
      <joint name="x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <joint name="y" type="slide" axis="0 0 1" damping="0" armature="0"/>
      <geom name="mass" type="sphere" size="0.08" mass="1" rgba="0.85 0.3 0.2 1" contype="0" conaffinity="0"/>
      <site name="hip" size="0.01"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="leg" width="0.015" rgba="0.2 0.35 0.7 1">
      <site site="foot"/>
      <site site="hip"/>
    </spatial>
  </tendon>

  <actuator>
    <!-- act = F, ctrl = dF/dt: the piecewise-linear force is then exact inside every RK4 stage. -->
    <general name="leg" tendon="leg" dyntype="integrator" gaintype="fixed" gainprm="1" biastype="none"
             ctrllimited="false" actlimited="false"/>
    <!-- act = net leg work, the integral of F l' (by mjcb_act_dyn); gain 0, so it exerts no force.
         The replay splits it into positive and negative work at the sign changes of F l'. -->
    <general name="leg_work" tendon="leg" dyntype="user" gainprm="0" biastype="none" ctrllimited="false"/>
  </actuator>
</mujoco>
