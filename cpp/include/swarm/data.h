// Everything that changes during one episode, as flat arrays indexed by agent row (column = agent).
// make_data sizes every buffer once; reset and step never allocate.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "swarm/dense.h"
#include "swarm/model.h"
#include "swarm/rng.h"

namespace swarm {

// The fixed command columns that autonomy and safety write and controllers read.
struct Commands {
  Eigen::ArrayXd heading;      // (n) desired heading, rad ENU
  Eigen::ArrayXd altitude;     // (n) desired altitude, m
  Eigen::ArrayXd speed;        // (n) desired speed, m/s
  Eigen::Matrix3Xd target;     // (3 x n) goal point, valid where has_target
  std::vector<uint8_t> has_target;  // (n)
  std::vector<uint8_t> fire;        // (n) request to fire this step
};

enum class EventType : int { Shot = 0, Kill = 1, GroundCollision = 2, MidairCollision = 3, BaseHit = 4 };

// One thing that happened during a step. `a` is the actor (shooter, killer, colliding or attacking
// agent); `b` the other agent or -1; `team` the base's team for base hits.
struct Event {
  EventType type;
  double time;
  int a;
  int b;
  int team;
  bool hit;
};

struct TeamStats {
  int kills = 0;
  int losses = 0;
  int base_hits = 0;
  int ground_collisions = 0;
  int midair_collisions = 0;
  int shots = 0;
  int hits = 0;
  int survivors = 0;
  int nonfinite = 0;
  double score = 0.0;
  // The mean position of the team's (or group's) agents that entered, at the end, m ENU, set by
  // score_episode: a survivor where it is, a lost agent where it was removed (its position is no longer
  // stepped). Where none has entered yet (a spawn wave not due), the mean of its drawn spawn points.
  double final_x = 0.0, final_y = 0.0, final_z = 0.0;
};

// A uniform xy grid (cell list) over one team's live agents, rebuilt by the sense stage every step
// into buffers sized by make_data (engine/sensing.h).
struct TeamGrid {
  double x0 = 0.0, y0 = 0.0, cell = 1.0;  // lower corner and cell edge, m
  int nx = 0, ny = 0;                      // cells per axis; nx*ny <= max_cells
  int max_cells = 0;
  int n_items = 0;                 // live agents in the grid
  std::vector<int> start;          // (max_cells + 1) first index into items of each cell
  std::vector<int> items;          // (team size) agent rows, grouped by cell, ascending within a cell
  Eigen::MatrixX3d item_pos;       // (team size x 3) position of each item, in items' order: x, y, z columns
  Eigen::MatrixX4d by_row;         // (team size x 4) the live members in ascending row order: x, y, z, row
  std::vector<int> cell_of;        // (team size) scratch: cell of each live member
};

// The mid-air sort-and-sweep's order (engine/sweep.h): the live agents sorted along one axis at the
// last step, which is nearly this step's order; and each agent's interval on that axis this step.
struct SweepOrder {
  std::vector<int> order;       // (n) agent rows; the first `count` are valid
  int count = 0;
  int axis = -1;                // the axis `order` was sorted along; -1 before the first sort
  std::vector<double> lo, hi;   // (n) interval of each agent's path this step, by row
};

// The policy stage's working memory for one network over up to `columns` agents: every hidden layer's
// outputs and the kernel's column pointers (a layer's inputs, its outputs, the network's results).
struct PolicyScratch {
  int columns = 0;
  std::vector<Eigen::MatrixXf> hidden;  // per hidden layer (panels * kPanel x a block of columns, mlp.cc)
  std::vector<const float*> in;         // (columns)
  std::vector<float*> out;              // (columns)
  std::vector<float*> result;           // (columns) where each column's network outputs go
  std::vector<std::vector<uint16_t>> bf16;  // bf16 kernels: per layer, its input rows (swarm/dense.h)
  // int8 kernels: per layer, its inputs' 7-bit rows (k_quad bytes a column) and scales (one a column);
  // one column tile's int32 sums and one column's outputs before they are quantised (swarm/dense.h).
  std::vector<std::vector<uint8_t>> int8_rows;
  std::vector<std::vector<float>> int8_scales;
  std::vector<int32_t> int8_sums;
  std::vector<float> int8_values;
};

// One policy network in one episode: its parameters packed for the dense kernel (swarm/dense.h), the
// live agents that run it this step, and scratch for running it on this episode alone.
struct PolicyBuffers {
  std::vector<PackedLayer> layers;  // (copies x layers) the episode's parameters, packed once per episode
  uint64_t weights_id = 0;          // batched rollouts: episodes with equal ids share these parameters
  std::vector<int> live;            // (rows) agent rows of its live agents; the first n_live are valid
  std::vector<int> live_copy;       // (rows) the copy each live agent runs (0 for a network without copies)
  int n_live = 0;
  PolicyScratch scratch;            // sized for the network's rows
};

// Stages timed by Data::profile, in step order (motion includes the non-finite check, interactions
// the weapons).
enum StageId { kStageSense, kStagePolicy, kStageAutonomy, kStageSafety, kStageControl, kStageMotion,
               kStageInteractions, kStageCount };

// The per-step plugins one episode runs for one entity group: the Model's, or, where a member sets the
// group's tunable parameters (swarm/tuning.h), plugins built with its values and owned by Data::tuned.
struct GroupPlugins {
  const Controller* controller = nullptr;
  const Autonomy* autonomy = nullptr;
  // The safety chain, in order. Sized when the Data is made (or a member's values set), never in a step.
  std::vector<const Safety*> safety;
  const Weapon* weapon = nullptr;  // may be null
};

struct Data {
  double time = 0.0;
  int steps = 0;
  bool done = false;
  Eigen::Matrix3Xd pos;  // (3 x n) m, ENU
  Eigen::Matrix3Xd vel;  // (3 x n) m/s, ENU
  Eigen::Matrix3Xd att;  // (3 x n) roll, pitch, yaw, rad
  Eigen::Matrix3Xd prev_pos;  // (3 x n) positions before this step's motion, for swept tests
  std::vector<uint8_t> alive;   // (n)
  std::vector<uint8_t> failed;  // (n) removed because its state became non-finite
  Eigen::MatrixXd motion_state;      // (motion_state_size x n)
  Eigen::MatrixXd controller_state;  // (controller_state_size x n)
  Eigen::MatrixXd autonomy_state;    // (autonomy_state_size x n)
  Eigen::MatrixXd weapon_state;      // (weapon_state_size x n) e.g. ammunition, cooldown
  Eigen::ArrayXd health;             // (n) hit points; an agent dies at 0
  Eigen::MatrixXd controls;          // (control_size x n) actuator controls
  Commands cmd;
  std::vector<Rng> agent_rng;  // (n) one stream per agent, keyed by (group, index in group)
  std::vector<Event> events;   // this step's events; capacity reserved by make_data
  std::vector<TeamStats> stats;  // (n_team) running totals
  std::vector<TeamStats> group_stats;  // (n_group) the same totals per entity group
  // (n_group) agents whose spawn kept a draw closer than the group's min_spacing to an earlier agent: the
  // box had room by volume (mission/checks.py) but no free place turned up in the draws reset makes.
  std::vector<int> spawn_crowded;
  int next_entry = 0;  // spawn waves: the first row of model.entry_order not yet entered
  SweepOrder sweep;                // the mid-air broadphase's order, kept from step to step
  bool profile = false;            // accumulate stage_seconds in step()
  double stage_seconds[kStageCount] = {};
  std::vector<TeamGrid> grids;          // (n_team) spatial index, used when model.needs_sensing
  int grids_steps = -1, grids_removals = -1;  // `steps` and agents removed or entered at the last build
  // The observations of every live observing agent (docs/observations.md), the heading frame they were
  // taken in, and what the policy stage or Python (the `external` autonomy) answered, by agent row.
  Eigen::MatrixXf obs;          // (model.obs_size x n)
  Eigen::Matrix2Xd obs_frame;   // (2 x n) cos and sin of the observer's yaw
  Eigen::MatrixXf policy_out;   // (model.policy_out_rows x n) the outputs of the network an agent runs
  Eigen::Matrix3Xd action;      // (3 x n) the `external` autonomy's command buffer, written from Python
  std::vector<PolicyBuffers> policy;    // (n_policy_net)
  std::vector<GroupPlugins> plugins;    // (n_group) what the stages call, set per episode
  std::vector<std::shared_ptr<const Plugin>> tuned;  // the entries of `plugins` that are not the Model's
};

Data make_data(const Model& model);

// Every group's plugins as the Model holds them: Data::plugins before, or without, a member's gains.
std::vector<GroupPlugins> model_plugins(const Model& model);

}  // namespace swarm
