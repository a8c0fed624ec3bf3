<?xml version="1.0"?>
<!-- The base attack with the models the paper's public code actually flew (docs/models.md): simple_aircraft and
     simple_quadrotor with their scripted controllers, the public code's noisy-cone gun and policy output
     mapping. For comparison with base_attack and with the paper's published curves. -->
<mission name="base_attack_simple">
  <run dt="0.1" duration="200" seed="1" end_conditions="time_limit team_eliminated"/>

  <team name="blue" colour="40 110 255" base="-1100 0 0" base_radius="25"/>
  <team name="red" colour="230 50 50" base="1000 0 0" base_radius="25"/>

  <policy name="attack" layers="102 200 200 50 3" activation="tanh"/>

  <entity team="blue" count="50" heading_deg="0" speed="25" min_spacing="5" policy="attack">
    <spawn x="-1050 -950" y="-1000 1000" z="180 220"/>
    <motion plugin="simple_aircraft"/>
    <controller plugin="simple_aircraft_pid"/>
    <autonomy plugin="neural" output_mapping="public_code"/>
    <safety plugin="avoidance"/>
    <weapon plugin="gun" hit_model="noisy_cone"/>
  </entity>

  <entity team="red" count="20" heading_deg="180" speed="0" min_spacing="5">
    <spawn x="900 1100" y="-500 500" z="100 300"/>
    <motion plugin="simple_quadrotor"/>
    <controller plugin="simple_quadrotor_lqr"/>
    <autonomy plugin="defender"/>
    <weapon plugin="gun" hit_model="noisy_cone"/>
  </entity>

  <interaction plugin="ground_collision"/>
  <interaction plugin="midair_sphere"/>
  <interaction plugin="base_collision"/>

  <score plugin="combat_score" kill="10" base_hit="50" distance="1e-5" collision="0"/>
</mission>
