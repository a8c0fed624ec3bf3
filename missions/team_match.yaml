# The paper's team match (Sec. IV-B): 50 fixed-wing aircraft per side, mirrored about x = 0, each side with
# its own base and its own policy network.
name: team_match
run:
  dt: 0.1
  duration: 200
  seed: 1
  end_conditions: [time_limit, team_eliminated]
teams:
- name: blue
  colour: [40, 110, 255]
  base: [-1100, 0, 0]
  base_radius: 25
- name: red
  colour: [230, 50, 50]
  base: [1100, 0, 0]
  base_radius: 25
policies:
- name: blue_policy
  layers: [102, 200, 200, 50, 3]
  activation: tanh
- name: red_policy
  layers: [102, 200, 200, 50, 3]
  activation: tanh
entities:
- team: blue
  count: 50
  heading_deg: 0
  speed: 25
  policy: blue_policy
  spawn:
    x: [-1050, -950]
    y: [-1000, 1000]
    z: [180, 220]
  motion:
    plugin: fixed_wing_6dof
  controller:
    plugin: fixed_wing_pid
  autonomy:
    plugin: neural
  safety:
    plugin: avoidance
  weapon:
    plugin: gun
- team: red
  count: 50
  heading_deg: 180
  speed: 25
  policy: red_policy
  spawn:
    x: [950, 1050]
    y: [-1000, 1000]
    z: [180, 220]
  motion:
    plugin: fixed_wing_6dof
  controller:
    plugin: fixed_wing_pid
  autonomy:
    plugin: neural
  safety:
    plugin: avoidance
  weapon:
    plugin: gun
interactions:
- plugin: ground_collision
- plugin: midair_fcl
- plugin: base_collision
score:
  kill: 10
  base_hit: 50
  distance: 1.0e-05
