// Plugin kinds. A plugin holds only its typed configuration; everything that changes during an episode
// lives in Data (per-agent state columns, RNG streams), so reset and copy are plain array copies.
// Calls are virtual once per group and stage, never per agent.
#pragma once

#include "swarm/params.h"

namespace swarm {

struct Model;
struct Data;

enum class PluginKind { Motion, Controller, Autonomy, Safety, Weapon, Interaction, Metric, EndCondition };

class Plugin {
 public:
  virtual ~Plugin() = default;
  // The kind of interface below that the plugin implements: compile checks it against the kind it was
  // registered under before the (static) downcast.
  virtual PluginKind kind() const = 0;
  // True for plugins that query the spatial index (data.grids); the engine then builds it each step.
  virtual bool uses_neighbours() const { return false; }
};

// Integrates one vehicle type; owns the agent's pos/vel/att rows in Data and its motion_state column.
class MotionModel : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Motion; }
  virtual int state_size() const = 0;
  virtual int control_size() const = 0;
  // Radius of the vehicle's collision sphere, metres.
  virtual double radius() const = 0;
  // Sets the motion state of `row` from the spawn pose already written to data.pos/att/vel.
  virtual void reset(const Model& model, Data& data, int row) const = 0;
  virtual void step(const Model& model, Data& data, int begin, int end, double dt) const = 0;
};

// Turns the command columns into the motion model's actuator controls.
class Controller : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Controller; }
  virtual int state_size() const { return 0; }
  virtual void reset(const Model& model, Data& data, int row) const {}
  virtual void control(const Model& model, Data& data, int begin, int end, double dt) const = 0;
};

// Writes the command columns (desired heading, altitude, speed, target, fire).
class Autonomy : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Autonomy; }
  // An autonomy that runs a policy network gets one from compile (its group's `policy`); one that
  // observes has the sense stage write its agents' observations (Data::obs) before it decides.
  virtual bool runs_policy() const { return false; }
  virtual bool observes() const { return runs_policy(); }
  virtual double sensor_range() const { return 0.0; }  // m; 0 = unlimited
  virtual int state_size() const { return 0; }
  virtual void reset(const Model& model, Data& data, int row) const {}
  virtual void decide(const Model& model, Data& data, int begin, int end) const = 0;
};

// Edits the command columns in place between autonomy and controller (e.g. collision avoidance).
class Safety : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Safety; }
  virtual void filter(const Model& model, Data& data, int begin, int end) const = 0;
};

// Fires the group's guns after motion: reads data.cmd.fire, writes shot/kill events and damage.
class Weapon : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Weapon; }
  virtual int state_size() const { return 0; }
  virtual void reset(const Model& model, Data& data, int row) const {}
  virtual void fire(const Model& model, Data& data, int begin, int end) const = 0;
};

// Acts on all live agents after motion and weapons: collisions, bases.
class Interaction : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Interaction; }
  virtual void apply(const Model& model, Data& data) const = 0;
};

// Turns a state into one score per team: at the episode's end, and while recording at every recorded step
// (the running score of a replay; Recorder::capture puts the statistics back afterwards), so a score must
// depend on the state it is given only.
class Metric : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::Metric; }
  virtual void score(const Model& model, Data& data) const = 0;
};

class EndCondition : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::EndCondition; }
  virtual bool done(const Model& model, const Data& data) const = 0;
};

}  // namespace swarm
