name: base_attack_small
run:
  dt: 0.1
  duration: 60.0
  seed: 1
  end_conditions:
  - time_limit
  - team_eliminated
teams:
- name: blue
  colour:
  - 40
  - 110
  - 255
  base:
  - -400.0
  - 0.0
  - 0.0
  base_radius: 25.0
- name: red
  colour:
  - 230
  - 50
  - 50
  base:
  - 300.0
  - 0.0
  - 0.0
  base_radius: 25.0
entities:
- name: blue.0
  team: blue
  count: 10
  spawn:
    x:
    - -350.0
    - -250.0
    y:
    - -200.0
    - 200.0
    z:
    - 80.0
    - 120.0
  heading_deg: 0.0
  speed: 25.0
  min_spacing: 5.0
  motion:
    plugin: fixed_wing_6dof
    mass: 13.5
    Jx: 0.8244
    Jy: 1.135
    Jz: 1.759
    Jxz: 0.1204
    S: 0.55
    b: 2.8956
    c: 0.18994
    rho: 1.225
    oswald: 0.9
    CL0: 0.28
    CL_alpha: 3.45
    CL_q: 0.0
    CL_de: 0.13
    CD_p: 0.0437
    CD_q: 0.0
    CD_de: 0.0
    CY0: 0.0
    CY_beta: -0.98
    CY_p: 0.0
    CY_r: 0.0
    CY_da: 0.0
    CY_dr: -0.17
    Cl0: 0.0
    Cl_beta: -0.12
    Cl_p: -0.26
    Cl_r: 0.14
    Cl_da: 0.08
    Cl_dr: 0.105
    Cm0: -0.02338
    Cm_alpha: -0.38
    Cm_q: -3.6
    Cm_de: -0.5
    Cm_stall_arm: 0.85
    Cn0: 0.0
    Cn_beta: 0.25
    Cn_p: 0.022
    Cn_r: -0.35
    Cn_da: 0.06
    Cn_dr: -0.032
    stall_alpha_deg: 27.0
    stall_sharpness: 50.0
    max_thrust: 50.0
    engine_power: 1000.0
    prop_efficiency: 0.75
    max_aileron_deg: 30.0
    max_elevator_deg: 30.0
    max_rudder_deg: 15.0
    substeps: 1
    max_h_lambda: 1.0
    radius: 1.4478
    spawn_trim: true
    wind_x: 0.0
    wind_y: 0.0
    wind_z: 0.0
    gust_std: 1.0
    gust_tau: 0.0
    actuator_noise: 0.02
  controller:
    plugin: fixed_wing_pid
    heading_kp: 1.2
    heading_ki: 0.02
    heading_kd: 0.0
    heading_band_deg: 10.0
    roll_kp: 0.4
    roll_ki: 0.1
    roll_kd: 0.03
    roll_band_deg: 10.0
    altitude_kp: 0.04
    altitude_ki: 0.004
    altitude_kd: 0.0
    altitude_band: 25.0
    pitch_kp: 0.8
    pitch_ki: 0.8
    pitch_kd: 0.3
    pitch_band_deg: 180.0
    speed_kp: 0.15
    speed_ki: 0.05
    speed_kd: 0.0
    speed_band: 5.0
    speed_pitch_kp: 0.08
    speed_pitch_ki: 0.01
    speed_pitch_kd: 0.0
    speed_pitch_band: 5.0
    side_accel_kp: 0.05
    side_accel_ki: 0.05
    side_accel_kd: 0.0
    side_accel_band: 1000.0
    max_roll_deg: 45.0
    max_pitch_deg: 25.0
    max_alpha_deg: 23.0
    altitude_zone: 25.0
    throttle_trim: 0.37
    elevator_trim_deg: -7.3
    min_throttle: 0.0
    max_throttle: 1.0
    min_speed: 16.0
    max_speed: 40.0
    max_aileron_deg: 30.0
    max_elevator_deg: 30.0
    max_rudder_deg: 15.0
  autonomy:
    plugin: neural
    speed: 25.0
    output_mapping: target_point
    hold_radius: 1.0
    sensor_range: 0.0
    auto_fire: true
  policy: attack
  safety:
    plugin: avoidance
    ground_altitude: 5.0
    ground_horizon: 3.0
    climb_altitude: 10.0
    avoid_distance: 10.0
    min_altitude: 10.0
  weapon:
    plugin: gun
    range: 100.0
    cone_half_angle_deg: 7.5
    rate: 2.0
    ammo: 500
    damage: 1.0
    hit_points: 1.0
    hit_model: presented_area
    dispersion_deg: 0.5
    aim_noise: 0.5
    cone_width: 3.141592653589793
    cone_decay: 50.0
- name: red.0
  team: red
  count: 4
  spawn:
    x:
    - 250.0
    - 350.0
    y:
    - -100.0
    - 100.0
    z:
    - 40.0
    - 120.0
  heading_deg: 180.0
  speed: 0.0
  min_spacing: 5.0
  motion:
    plugin: quadrotor
    mass: 1.5
    Ixx: 0.0122
    Iyy: 0.0122
    Izz: 0.0244
    arm: 0.175
    c_T: 5.45e-06
    c_Q: 2.284e-07
    c_D: 0.058
    min_rotor: 346.41
    max_rotor: 1200.0
    substeps: 2
    radius: 0.5
    wind_x: 0.0
    wind_y: 0.0
    wind_z: 0.0
    gust_std: 1.0
    gust_tau: 0.0
    actuator_noise: 0.002
  controller:
    plugin: quadrotor_pid
    pos_kp: 0.6
    alt_kp: 1.0
    max_speed: 15.0
    max_climb: 5.0
    max_accel: 6.0
    max_tilt_deg: 35.0
    max_yaw_accel: 10.0
    brake_accel: 3.0
    yaw_radius: 10.0
    vel_xy_kp: 1.5
    vel_xy_ki: 0.3
    vel_xy_kd: 0.0
    vel_xy_band: 5.0
    vel_z_kp: 3.0
    vel_z_ki: 1.0
    vel_z_kd: 0.0
    vel_z_band: 5.0
    att_kp: 12.0
    att_ki: 0.0
    att_kd: 5.0
    att_band_deg: 180.0
    yaw_kp: 4.0
    yaw_ki: 0.0
    yaw_kd: 3.0
    yaw_band_deg: 180.0
    mass: 1.5
    Ixx: 0.0122
    Iyy: 0.0122
    Izz: 0.0244
    arm: 0.175
    c_T: 5.45e-06
    c_Q: 2.284e-07
    c_D: 0.058
    min_rotor: 346.41
    max_rotor: 1200.0
  autonomy:
    plugin: defender
    station_radius: 100.0
    station_altitude: 10.0
    station_altitude_spread: 100.0
    engage_range: 300.0
    min_altitude: 10.0
    hold_radius: 10.0
    speed: 10.0
    pursue: true
  weapon:
    plugin: gun
    range: 100.0
    cone_half_angle_deg: 7.5
    rate: 2.0
    ammo: 500
    damage: 1.0
    hit_points: 1.0
    hit_model: presented_area
    dispersion_deg: 0.5
    aim_noise: 0.5
    cone_width: 3.141592653589793
    cone_decay: 50.0
interactions:
- plugin: ground_collision
- plugin: midair_fcl
  same_team: true
  resolution: 0.02
  max_samples: 2000
- plugin: base_collision
score:
  plugin: combat_score
  kill: 10.0
  base_hit: 50.0
  distance: 1.0e-05
  collision: 0.0
policies:
- name: attack
  layers:
  - 102
  - 200
  - 200
  - 50
  - 3
  activation: tanh
