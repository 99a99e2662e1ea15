<?xml version="1.0"?>
<!--
  Elite EC66 (6-DoF) with an F/T sensor and a rounded-tip probe below the flange.

  Joint origins, axes, limits, velocities, efforts and link masses are the
  numbers of DESIGN.md ("Robot model", from Elite's public description
  package). Inertias are solid cylinders of the collision shapes below
  (approximate: the links are light). Every link has a collider because
  Bullet never solves a motor on a link without one; the colliders of the arm
  links are simple cylinders meant for collision group/mask 0.

  Frames below the flange (all fixed, all with identical orientation):
    flange     Z out of the tool (the j6 axis), X/Y as in Elite's package
    ft_sensor  SS: the sensing plane, at the flange origin
    probe      probe + F/T mount, origin at the sensing plane
    tcp        RE: the probe tip; Z out of the tool, into the surface

  Machine-readable summary (hrcscan reads the `hrcscan:` lines; keep one key a
  line, values in SI units, vectors in the ft_sensor/SS frame):
    hrcscan: tip_radius_m: 0.015
    hrcscan: tip_center_m: [0, 0, 0.105]
    hrcscan: tcp_offset_m: [0, 0, 0.12]
    hrcscan: probe_mass_kg: 0.5
    hrcscan: probe_com_m: [0, 0, 0.05]
    hrcscan: frame_link_mass_kg: 0.0001
    hrcscan: home_q_rad: [0, -1.1850623, 0.9936606, 1.7621980, -1.5707963, 1.5707963]

  The tip sphere (first <collision> of `probe`, radius tip_radius_m) is centred
  tip_radius_m above the tcp origin along tool Z, so its lowest point along Z is
  the tcp origin: pressing straight down, a single contact point forms at the
  tcp. The shaft cylinder is thinner than the tip sphere and ends at its centre.

  Load below the sensing plane (what the F/T sensor carries): the probe link,
  probe_mass_kg at probe_com_m. The `ft_sensor` and `tcp` frame links carry a
  token frame_link_mass_kg each (0.1 g, 0.02 % of the probe) and a 1 mm sphere
  nested inside the probe shaft/tip, only because Bullet needs a mass and a
  collider on every link; give those colliders group/mask 0.

  Home (scanning) configuration home_q_rad: the tcp is at
  (0.45, 0.12152, 0.35) m in base_link with R_RB_RE = diag(1, -1, -1): tool Z
  straight down (-Z of RB), tool X along base X (the paper's teleoperation
  mapping), the tip 0.2 m above a phantom top at z = 0.15 m; elbow up.
-->
<robot name="elite_ec66">

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.048" rpy="0 0 0"/>
      <mass value="0.415"/>
      <inertia ixx="6.9222e-04" ixy="0" ixz="0" iyy="6.9222e-04" iyz="0" izz="7.4700e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.048" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.096"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.048" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.096"/></geometry>
    </collision>
  </link>

  <link name="link1">
    <inertial>
      <origin xyz="0 0.061 0" rpy="0 0 0"/>
      <mass value="1.783"/>
      <inertia ixx="3.8162e-03" ixy="0" ixz="0" iyy="3.2094e-03" iyz="0" izz="3.8162e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0.061 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.122"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.061 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.122"/></geometry>
    </collision>
  </link>

  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.209" rpy="0 0 0"/>
      <mass value="4.884"/>
      <inertia ixx="7.4165e-02" ixy="0" ixz="0" iyy="7.4165e-02" iyz="0" izz="6.1050e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.209" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.418"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.209" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.418"/></geometry>
    </collision>
  </link>

  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.199" rpy="0 0 0"/>
      <mass value="2.150"/>
      <inertia ixx="2.9241e-02" ixy="0" ixz="0" iyy="2.9241e-02" iyz="0" izz="1.7200e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.199" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.398"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.199" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.398"/></geometry>
    </collision>
  </link>

  <link name="link4">
    <inertial>
      <origin xyz="0 0.061 0" rpy="0 0 0"/>
      <mass value="0.534"/>
      <inertia ixx="8.7594e-04" ixy="0" ixz="0" iyy="4.2720e-04" iyz="0" izz="8.7594e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0.061 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.122"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0.061 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.122"/></geometry>
    </collision>
  </link>

  <link name="link5">
    <inertial>
      <origin xyz="0 0 0.049" rpy="0 0 0"/>
      <mass value="0.534"/>
      <inertia ixx="6.4098e-04" ixy="0" ixz="0" iyy="6.4098e-04" iyz="0" izz="4.2720e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.049" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.098"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.049" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.098"/></geometry>
    </collision>
  </link>

  <link name="link6">
    <inertial>
      <origin xyz="0 -0.0445 0" rpy="0 0 0"/>
      <mass value="0.165"/>
      <inertia ixx="1.7491e-04" ixy="0" ixz="0" iyy="1.3200e-04" iyz="0" izz="1.7491e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.0445 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.089"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 -0.0445 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.089"/></geometry>
    </collision>
  </link>

  <link name="flange">
    <inertial>
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <mass value="0.105"/>
      <inertia ixx="2.7440e-05" ixy="0" ixz="0" iyy="2.7440e-05" iyz="0" izz="5.3760e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.008"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.004" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.008"/></geometry>
    </collision>
  </link>

  <!-- SS: the F/T sensing plane. Token mass and a nested 1 mm collider (see the header). -->
  <link name="ft_sensor">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.002" rpy="0 0 0"/>
      <geometry><sphere radius="0.001"/></geometry>
    </collision>
  </link>

  <!-- Probe + F/T mount: 0.5 kg, centre of gravity 0.05 m out along tool Z.
       Inertia of a solid cylinder r = 0.03 m, h = 0.1 m about the CoG. -->
  <link name="probe">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="5.2917e-04" ixy="0" ixz="0" iyy="5.2917e-04" iyz="0" izz="2.2500e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.04 0.06"/></geometry>
    </visual>
    <visual>
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </visual>
    <!-- The tip: its lowest point along Z (0.105 + 0.015 = 0.12) is the tcp origin. -->
    <collision name="tip">
      <origin xyz="0 0 0.105" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
    <!-- The shaft: thinner than the tip, from the sensing plane to the tip centre. -->
    <collision name="shaft">
      <origin xyz="0 0 0.0525" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.105"/></geometry>
    </collision>
  </link>

  <!-- RE: the probe tip, orientation identical to SS. Token mass and a 1 mm
       collider nested inside the tip sphere (see the header). -->
  <link name="tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><sphere radius="0.001"/></geometry>
    </collision>
  </link>

  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.096" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.62" effort="150"/>
  </joint>

  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.122 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.62" effort="150"/>
  </joint>

  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.122 0.418" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.7925" upper="2.7925" velocity="3.32" effort="150"/>
  </joint>

  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.398" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="4.54" effort="28"/>
  </joint>

  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0.122 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="4.54" effort="28"/>
  </joint>

  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.098" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="4.54" effort="28"/>
  </joint>

  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 -0.089 -0.00047661" rpy="-1.5707963267948966 0 3.141592653589793"/>
  </joint>

  <joint name="ft_sensor_joint" type="fixed">
    <parent link="flange"/>
    <child link="ft_sensor"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <joint name="probe_joint" type="fixed">
    <parent link="ft_sensor"/>
    <child link="probe"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <joint name="tcp_joint" type="fixed">
    <parent link="probe"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
  </joint>

</robot>
