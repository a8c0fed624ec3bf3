name: base_attack_small_roles
run:
  dt: 0.1
  duration: 60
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
  - -400
  - 0
  - 0
  base_radius: 25
- name: red
  colour:
  - 230
  - 50
  - 50
  base:
  - 300
  - 0
  - 0
  base_radius: 25
policies:
- name: attack
  layers:
  - 102
  - 200
  - 200
  - 50
  - 3
  activation: tanh
entities:
- team: blue
  count: 5
  heading_deg: 0
  speed: 25
  policy: attack
  spawn: &id001
    x:
    - -350
    - -250
    y:
    - -200
    - 200
    z:
    - 80
    - 120
  motion: &id002
    plugin: fixed_wing_6dof
  controller: &id003
    plugin: fixed_wing_pid
  autonomy: &id004
    plugin: neural
  safety: &id005
    plugin: avoidance
  weapon: &id006
    plugin: gun
- team: blue
  count: 5
  heading_deg: 0
  speed: 25
  policy: attack
  spawn: *id001
  motion: *id002
  controller: *id003
  autonomy: *id004
  safety: *id005
  weapon: *id006
- team: red
  count: 4
  heading_deg: 180
  speed: 0
  spawn:
    x:
    - 250
    - 350
    y:
    - -100
    - 100
    z:
    - 40
    - 120
  motion:
    plugin: quadrotor
  controller:
    plugin: quadrotor_pid
  autonomy:
    plugin: defender
    station_radius: 100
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
