<?xml version="1.0"?>
<!-- The robot of systems/wmr.yaml (Lee & Lui 2017, Fig. 8) as a URDF, for `pcdgen import-urdf`
     (docs/urdf.md):
       pcdgen import-urdf systems/urdf/wmr.urdf --wheels left_wheel_joint,right_wheel_joint \
         --caster caster_joint -o wmr_imported.yaml
     gives wmr.yaml's m = 1 kg, Ic = 0.1 kg m^2, d = 0.1 m, c = 0.1 m, rw = 0.0325 m:
     the chassis (0.8 kg, its centre of mass 0.125 m ahead of the axle) and the two wheels
     (0.1 kg each, on the axle 0.1 m either side) put the centre of mass 0.1 m ahead of the axle
     centre; Ic = 0.09544 + 0.8 (0.025)^2 + 2 (3e-5 + 0.1 (0.1^2 + 0.1^2)) = 0.1 about it. The
     caster has no mass. Checked by `check_urdf` (liburdfdom-tools) in tests/urdf. -->
<robot name="wmr">
  <link name="base_link">
    <inertial>
      <origin xyz="0.125 0 0.05" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.09544"/>
    </inertial>
    <collision>
      <origin xyz="0.05 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.25 0.15 0.05"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="3e-5" ixy="0" ixz="0" iyy="5e-5" iyz="0" izz="3e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0325" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.1 0.0325" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="3e-5" ixy="0" ixz="0" iyy="5e-5" iyz="0" izz="3e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0325" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.1 0.0325" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="caster_link">
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_link"/>
    <origin xyz="-0.08 0 0.01" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
