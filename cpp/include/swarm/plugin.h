// Plugin kinds. A plugin holds only its typed configuration; everything that changes during an episode
// lives in Data (per-agent state columns, RNG streams), so reset and copy are plain array copies.
// Calls are virtual once per group and stage, never per agent.
#pragma once

#include "swarm/params.h"

namespace swarm {

struct Model;
struct Data;

class Plugin {
 public:
  virtual ~Plugin() = default;
  // True for plugins that query the spatial index (data.grids); the engine then builds it each step.
  virtual bool uses_neighbours() const { return false; }
};

// Integrates one vehicle type; owns the agent's pos/vel/att rows in Data and its motion_state column.
class MotionModel : public Plugin {
 public:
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
  virtual int state_size() const { return 0; }
  virtual void reset(const Model& model, Data& data, int row) const {}
  virtual void control(const Model& model, Data& data, int begin, int end, double dt) const = 0;
};

// Writes the command columns (desired heading, altitude, speed, target, fire).
class Autonomy : public Plugin {
 public:
  virtual int state_size() const { return 0; }
  virtual void reset(const Model& model, Data& data, int row) const {}
  virtual void decide(const Model& model, Data& data, int begin, int end) const = 0;
};

// Edits the command columns in place between autonomy and controller (e.g. collision avoidance).
class Safety : public Plugin {
 public:
  virtual void filter(const Model& model, Data& data, int begin, int end) const = 0;
};

// Fires the group's guns after motion: reads data.cmd.fire, writes shot/kill events and damage.
class Weapon : public Plugin {
 public:
  virtual int state_size() const { return 0; }
  virtual void reset(const Model& model, Data& data, int row) const {}
  virtual void fire(const Model& model, Data& data, int begin, int end) const = 0;
};

// Acts on all live agents after motion and weapons: collisions, bases.
class Interaction : public Plugin {
 public:
  virtual void apply(const Model& model, Data& data) const = 0;
};

// Turns the end state into one score per team.
class Metric : public Plugin {
 public:
  virtual void score(const Model& model, Data& data) const = 0;
};

class EndCondition : public Plugin {
 public:
  virtual bool done(const Model& model, const Data& data) const = 0;
};

}  // namespace swarm
