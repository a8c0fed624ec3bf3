<?xml version="1.0"?>
<!-- The paper's base attack (Fan, Theodorou, Reeder 2018, Sec. IV-A): 50 fixed-wing attackers flown by one
     shared neural policy (102-200-200-50-3 tanh) against 20 quadcopters that defend the red base. Both
     sides carry nose guns; the attackers' safety logic keeps them off the ground and off each other. -->
<mission name="base_attack">
  <run dt="0.1" duration="200" seed="1" end_conditions="time_limit team_eliminated"/>

  <team name="blue" colour="40 110 255" base="-1100 0 0" base_radius="25"/>
  <team name="red" colour="230 50 50" base="1000 0 0" base_radius="25"/>

  <policy name="attack" layers="102 200 200 50 3" activation="tanh"/>

  <entity team="blue" count="50" heading_deg="0" speed="25" min_spacing="5" policy="attack">
    <spawn x="-1050 -950" y="-1000 1000" z="180 220"/>
    <motion plugin="fixed_wing_6dof"/>
    <controller plugin="fixed_wing_pid"/>
    <autonomy plugin="neural" speed="25"/>
    <safety plugin="avoidance"/>
    <weapon plugin="gun"/>
  </entity>

  <entity team="red" count="20" heading_deg="180" speed="0" min_spacing="5">
    <spawn x="900 1100" y="-500 500" z="100 300"/>
    <motion plugin="quadrotor"/>
    <controller plugin="quadrotor_pid"/>
    <autonomy plugin="defender"/>
    <weapon plugin="gun"/>
  </entity>

  <interaction plugin="ground_collision"/>
  <interaction plugin="midair_fcl"/>
  <interaction plugin="base_collision"/>

  <score plugin="combat_score" kill="10" base_hit="50" distance="1e-5" collision="0"/>
</mission>
