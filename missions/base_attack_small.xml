<?xml version="1.0"?>
<!-- A small base attack for tests, examples and quick training: 10 neural fixed-wing attackers against 4
     quadcopter defenders, 600 m apart, 60 s. -->
<mission name="base_attack_small">
  <run dt="0.1" duration="60" seed="1" end_conditions="time_limit team_eliminated"/>

  <team name="blue" colour="40 110 255" base="-400 0 0" base_radius="25"/>
  <team name="red" colour="230 50 50" base="300 0 0" base_radius="25"/>

  <policy name="attack" layers="102 200 200 50 3" activation="tanh"/>

  <entity team="blue" count="10" heading_deg="0" speed="25" policy="attack">
    <spawn x="-350 -250" y="-200 200" z="80 120"/>
    <motion plugin="fixed_wing_6dof"/>
    <controller plugin="fixed_wing_pid"/>
    <autonomy plugin="neural"/>
    <safety plugin="avoidance"/>
    <weapon plugin="gun"/>
  </entity>

  <entity team="red" count="4" heading_deg="180" speed="0">
    <spawn x="250 350" y="-100 100" z="40 120"/>
    <motion plugin="quadrotor"/>
    <controller plugin="quadrotor_pid"/>
    <autonomy plugin="defender" station_radius="100"/>
    <weapon plugin="gun"/>
  </entity>

  <interaction plugin="ground_collision"/>
  <interaction plugin="midair_fcl"/>
  <interaction plugin="base_collision"/>

  <score kill="10" base_hit="50" distance="1e-5"/>
</mission>
