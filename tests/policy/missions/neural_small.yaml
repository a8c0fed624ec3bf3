# base_attack_small with both teams on neural policies: blue and red share one network.
name: neural_small
run:
  dt: 0.1
  duration: 20
  seed: 7
  end_conditions: [time_limit, team_eliminated]
teams:
- name: blue
  colour: [40, 110, 255]
  base: [-400, 0, 0]
  base_radius: 25
- name: red
  colour: [230, 50, 50]
  base: [300, 0, 0]
  base_radius: 25
policies:
- name: shared
  layers: [102, 200, 200, 50, 3]
  activation: tanh
entities:
- team: blue
  count: 10
  heading_deg: 0
  speed: 25
  spawn:
    x: [-350, -250]
    y: [-200, 200]
    z: [80, 120]
  motion:
    plugin: simple_aircraft
  controller:
    plugin: simple_aircraft_pid
  autonomy:
    plugin: neural
  policy: shared
- team: red
  count: 4
  heading_deg: 180
  speed: 0
  spawn:
    x: [250, 350]
    y: [-100, 100]
    z: [40, 120]
  motion:
    plugin: simple_quadrotor
  controller:
    plugin: simple_quadrotor_lqr
  autonomy:
    plugin: neural
  policy: shared
interactions:
- plugin: ground_collision
- plugin: midair_sphere
- plugin: base_collision
score:
  kill: 10
  base_hit: 50
  distance: 1.0e-05
