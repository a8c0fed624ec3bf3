# One quadcopter at the origin, 100 m up, at rest, holding its spawn heading,
# altitude and speed in still air with no actuator noise. Tests vary it with overrides (autonomy,
# disturbances, controller limits).
name: physics_quadrotor
run:
  dt: 0.1
  duration: 60
  seed: 1
  end_conditions: [time_limit]
teams:
- name: blue
  colour: [40, 110, 255]
  base: [-5000, 0, 0]
  base_radius: 25
entities:
- team: blue
  count: 1
  heading_deg: 0
  speed: 0
  spawn:
    x: [0, 0]
    y: [0, 0]
    z: [100, 100]
  motion:
    plugin: quadrotor
    gust_std: 0
    actuator_noise: 0
  controller:
    plugin: quadrotor_pid
  autonomy:
    plugin: straight
