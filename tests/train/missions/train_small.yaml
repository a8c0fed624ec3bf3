# A tiny trainable mission: 4 neural attackers (a small 102-16-3 network) against 2 hovering defenders,
# 10 s. Small enough that a few training iterations run in seconds.
name: train_small
run:
  dt: 0.1
  duration: 10
  seed: 5
  end_conditions: [time_limit, team_eliminated]
teams:
- name: blue
  base: [-300, 0, 0]
- name: red
  base: [200, 0, 0]
policies:
- name: attack
  layers: [102, 16, 3]
  activation: tanh
entities:
- team: blue
  count: 4
  speed: 25
  spawn:
    x: [-250, -150]
    y: [-100, 100]
    z: [80, 120]
  motion: {plugin: simple_aircraft}
  autonomy: {plugin: neural}
  policy: attack
- team: red
  count: 2
  heading_deg: 180
  spawn:
    x: [150, 250]
    y: [-50, 50]
    z: [40, 80]
  motion: {plugin: simple_quadrotor}
  autonomy: {plugin: straight}
interactions:
- plugin: ground_collision
- plugin: midair_sphere
- plugin: base_collision
