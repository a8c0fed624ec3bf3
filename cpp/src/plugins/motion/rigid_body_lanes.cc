#include "plugins/motion/rigid_body_lanes.h"

#include "engine/math.h"

namespace swarm {

void publish_pack(Data& d, const int* rows, int n, const LaneVec3& pos_ned, const LaneVec3& vel_ned,
                  const LaneVec3& euler) {
  for (int l = 0; l < n; ++l) {
    const int i = rows[l];
    // NED -> ENU swaps the horizontal axes and flips the vertical (rigid_body.h: ned_enu).
    d.pos.col(i) << pos_ned.y[l], pos_ned.x[l], -pos_ned.z[l];
    d.vel.col(i) << vel_ned.y[l], vel_ned.x[l], -vel_ned.z[l];
    // The published attitude convention of rigid_body.h.
    d.att.col(i) << -euler.x[l], euler.y[l], wrap_angle(0.5 * kPi - euler.z[l]);
  }
}

}  // namespace swarm
