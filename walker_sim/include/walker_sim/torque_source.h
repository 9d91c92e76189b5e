// The hip torque is an input: the simulator asks a TorqueSource at every evaluation of the
// equations of motion. Torques are hip-motor torques in the URDF `hip` sense (on the inner leg).
// The plant knows no controller: the loop with walker_control's law is closed in closed_loop.h.
#pragma once

#include "walker_sim/hybrid_state.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
struct TorqueQuery {
  double time_s;
  Phase phase;
  Leg stance;
  const Vector3& theta_rad;
  const Vector3& omega_radps;
};

class TorqueSource {
 public:
  virtual ~TorqueSource() = default;
  virtual double hipTorqueNm(const TorqueQuery& query) = 0;
};

// A commanded torque, held until changed (the ROS node's source).
class HeldTorque : public TorqueSource {
 public:
  void set(double hip_torque_nm) { torque_nm_ = hip_torque_nm; }
  double get() const { return torque_nm_; }
  double hipTorqueNm(const TorqueQuery&) override { return torque_nm_; }

 private:
  double torque_nm_ = 0.0;
};

}  // namespace walker_sim
