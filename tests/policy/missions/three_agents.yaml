# Two blue aircraft and one red at known positions and headings, for the hand-computed observation
# test. No interactions, so nothing changes before the first observation.
name: three_agents
run:
  dt: 0.1
  duration: 5
  seed: 11
  end_conditions: [time_limit]
teams:
- name: blue
  base: [-400, 0, 0]
- name: red
  base: [300, 0, 0]
policies:
- name: shared
  layers: [102, 200, 200, 50, 3]
  activation: tanh
entities:
- team: blue          # A: at the origin, 100 m up, heading north
  count: 1
  heading_deg: 90
  speed: 20
  spawn: {x: [0, 0], y: [0, 0], z: [100, 100]}
  motion: {plugin: simple_aircraft}
  autonomy: {plugin: neural}
  policy: shared
- team: blue          # B: 50.99 m from A, heading east
  count: 1
  heading_deg: 0
  speed: 25
  spawn: {x: [30, 30], y: [40, 40], z: [110, 110]}
  motion: {plugin: simple_aircraft}
  autonomy: {plugin: neural}
  policy: shared
- team: red           # C: 112.25 m from A, heading west
  count: 1
  heading_deg: 180
  speed: 30
  spawn: {x: [100, 100], y: [-50, -50], z: [90, 90]}
  motion: {plugin: simple_aircraft}
  autonomy: {plugin: neural}
  policy: shared
interactions: []
