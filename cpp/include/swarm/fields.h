// Field tables: each config struct of config.h lists its fields once, beside its members, in the order a
// mission writes them. The bindings walk a table both ways: they fill the struct from the dict Python
// passes (cpp/bindings/mission.cc), and they export the table as the mission schema Python validates
// against and builds its typed spec from (_core.MISSION_SCHEMA, python/swarm_evolve/mission/schema.py). A field
// is joined to its member by a pointer the compiler checks, not by string keys repeated across languages.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "swarm/plugin.h"

namespace swarm {

struct PluginConfig;
struct PluginChain;
struct SpawnConfig;

using Vec3 = std::array<double, 3>;
using Rgb = std::array<int, 3>;
using Interval = std::array<double, 2>;  // lo, hi

// The member a field fills. Its C++ type is the field's kind, named by kFieldKinds in the same order:
// how the mission writes the value and how Python checks it (names: plugins by name, without
// parameters; section: a nested mapping with a table of its own; plugins: one plugin or a list of them,
// applied in order).
template <typename Config>
using FieldMember = std::variant<double Config::*, int Config::*, uint64_t Config::*, std::string Config::*,
                                 std::vector<std::string> Config::*, Vec3 Config::*, Rgb Config::*,
                                 Interval Config::*, std::vector<int> Config::*, PluginConfig Config::*,
                                 std::vector<PluginConfig> Config::*, SpawnConfig Config::*,
                                 PluginChain Config::*>;
constexpr const char* kFieldKinds[] = {"float",  "int",    "seed",  "str",   "strs",    "vec3",   "colour",
                                       "interval", "layers", "plugin", "names", "section", "plugins"};

// A bound as large as this is none (the plugin parameter tables' convention, params.h).
constexpr double kUnbounded = 1e300;

// One row. The default is the member's initializer in its struct, so it is written once, where C++ callers
// get it too; the setters below keep a row on one line: Field(...).range(0, 1e3).required().
template <typename Config>
struct Field {
  Field(std::string field_name, FieldMember<Config> field_member, std::string field_doc = "")
      : name(std::move(field_name)), member(field_member), doc(std::move(field_doc)) {}

  Field& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  Field& required() {
    is_required = true;
    return *this;
  }
  Field& one_of(std::vector<std::string> names) {
    choices = std::move(names);
    return *this;
  }
  Field& plugin(PluginKind kind) {
    plugin_kind = kind;
    return *this;
  }
  // Set by code that rewrites a mission (a layout, docs/training.md), never written in a mission file.
  Field& set_by_layout() {
    in_file = false;
    return *this;
  }

  std::string name;
  FieldMember<Config> member;
  std::string doc;  // with the unit, as the mission's author reads it; a missing required key quotes it
  double min = -kUnbounded;
  double max = kUnbounded;
  bool is_required = false;
  std::vector<std::string> choices;  // str fields: the values allowed
  PluginKind plugin_kind = PluginKind::Motion;  // plugin, plugins and names fields: the kind they name
  bool in_file = true;
};

template <typename Config>
using FieldTable = std::vector<Field<Config>>;

// Each config struct's table; config.h defines one per struct.
template <typename Config>
const FieldTable<Config>& fields();

}  // namespace swarm
