<?xml version="1.0"?>
<!-- A small team match for tests and quick training: 10 against 10, 60 s, one policy per side. -->
<mission name="team_match_small">
  <run dt="0.1" duration="60" seed="1" end_conditions="time_limit team_eliminated"/>

  <team name="blue" colour="40 110 255" base="-450 0 0" base_radius="25"/>
  <team name="red" colour="230 50 50" base="450 0 0" base_radius="25"/>

  <policy name="blue_policy" layers="102 200 200 50 3" activation="tanh"/>
  <policy name="red_policy" layers="102 200 200 50 3" activation="tanh"/>

  <entity team="blue" count="10" heading_deg="0" speed="25" policy="blue_policy">
    <spawn x="-400 -300" y="-200 200" z="80 120"/>
    <motion plugin="fixed_wing_6dof"/>
    <controller plugin="fixed_wing_pid"/>
    <autonomy plugin="neural"/>
    <safety plugin="avoidance"/>
    <weapon plugin="gun"/>
  </entity>

  <entity team="red" count="10" heading_deg="180" speed="25" policy="red_policy">
    <spawn x="300 400" y="-200 200" z="80 120"/>
    <motion plugin="fixed_wing_6dof"/>
    <controller plugin="fixed_wing_pid"/>
    <autonomy plugin="neural"/>
    <safety plugin="avoidance"/>
    <weapon plugin="gun"/>
  </entity>

  <interaction plugin="ground_collision"/>
  <interaction plugin="midair_fcl"/>
  <interaction plugin="base_collision"/>

  <score kill="10" base_hit="50" distance="1e-5"/>
</mission>
