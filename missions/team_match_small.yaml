# A small team match for tests and quick training: 10 against 10, 60 s.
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
entities:
- team: blue
  count: 10
  heading_deg: 0
  speed: 25
  spawn:
    x: [-400, -300]
    y: [-200, 200]
    z: [80, 120]
  motion:
    plugin: simple_aircraft
  controller:
    plugin: simple_aircraft_pid
  autonomy:
    plugin: waypoints
    mode: enemy_base
    speed: 25
- team: red
  count: 10
  heading_deg: 180
  speed: 25
  spawn:
    x: [300, 400]
    y: [-200, 200]
    z: [80, 120]
  motion:
    plugin: simple_aircraft
  controller:
    plugin: simple_aircraft_pid
  autonomy:
    plugin: waypoints
    mode: enemy_base
    speed: 25
interactions:
- plugin: ground_collision
- plugin: midair_sphere
- plugin: base_collision
score:
  kill: 10
  base_hit: 50
  distance: 1.0e-05
