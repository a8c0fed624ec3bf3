# A small team match for tests and quick training: 10 against 10, 60 s, one policy per side.
name: team_match_small
run:
  dt: 0.1
  duration: 60
  seed: 1
  end_conditions: [time_limit, team_eliminated]
teams:
- name: blue
  colour: [40, 110, 255]
  base: [-450, 0, 0]
  base_radius: 25
- name: red
  colour: [230, 50, 50]
  base: [450, 0, 0]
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
  count: 10
  heading_deg: 0
  speed: 25
  policy: blue_policy
  spawn:
    x: [-400, -300]
    y: [-200, 200]
    z: [80, 120]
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
  count: 10
  heading_deg: 180
  speed: 25
  policy: red_policy
  spawn:
    x: [300, 400]
    y: [-200, 200]
    z: [80, 120]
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
