# A small armed base attack for the combat tests: 8 fixed-wing attackers (avoidance on) fly at the red
# base; 4 quadcopter defenders hold stations around it and shoot (gun, presented-area hits).
name: skirmish
run:
  dt: 0.1
  duration: 40
  seed: 7
  end_conditions: [time_limit, team_eliminated]
teams:
- name: blue
  base: [-800, 0, 0]
- name: red
  base: [200, 0, 0]
entities:
- team: blue
  count: 8
  heading_deg: 0
  speed: 25
  spawn:
    x: [-450, -350]
    y: [-60, 60]
    z: [40, 80]
  motion:
    plugin: simple_aircraft
  controller:
    plugin: simple_aircraft_pid
  autonomy:
    plugin: waypoints
    mode: enemy_base
    speed: 25
  safety:
    plugin: avoidance
  weapon:
    plugin: gun
- team: red
  count: 4
  heading_deg: 180
  speed: 0
  spawn:
    x: [150, 250]
    y: [-50, 50]
    z: [30, 60]
  motion:
    plugin: simple_quadrotor
  controller:
    plugin: simple_quadrotor_lqr
  autonomy:
    plugin: defender
    station_radius: 100
  safety:
    plugin: avoidance
  weapon:
    plugin: gun
    dispersion_deg: 1.5
interactions:
- plugin: ground_collision
- plugin: midair_fcl
- plugin: base_collision
