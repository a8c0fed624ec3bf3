# The paper's base attack (Fan, Theodorou, Reeder 2018, Sec. IV-A): 50 fixed-wing attackers against
# 20 quadcopter defenders of the red base. Until the paper's flight models and the neural policy land,
# the attackers fly the public code's simple aircraft straight at the enemy base and the defenders hold
# their spawn points.
name: base_attack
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
  base: [1000, 0, 0]
  base_radius: 25
entities:
- team: blue
  count: 50
  heading_deg: 0
  speed: 25
  min_spacing: 5
  spawn:
    x: [-1050, -950]
    y: [-1000, 1000]
    z: [180, 220]
  motion:
    plugin: simple_aircraft
  controller:
    plugin: simple_aircraft_pid
  autonomy:
    plugin: waypoints
    mode: enemy_base
    speed: 25
- team: red
  count: 20
  heading_deg: 180
  speed: 0
  min_spacing: 5
  spawn:
    x: [900, 1100]
    y: [-500, 500]
    z: [100, 300]
  motion:
    plugin: simple_quadrotor
  controller:
    plugin: simple_quadrotor_lqr
  autonomy:
    plugin: straight
interactions:
- plugin: ground_collision
- plugin: midair_sphere
- plugin: base_collision
score:
  plugin: combat_score
  kill: 10
  base_hit: 50
  distance: 1.0e-05
  collision: 0
