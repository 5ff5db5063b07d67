#pragma once
// Conversions between the quaternion state (13) and the Euler-angle state (12).
#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"

namespace hexmpc::model {

inline EulerModel::State to_euler_state(const QuaternionModel::State& xq) { return EulerModel::from_plant_state(xq); }

inline QuaternionModel::State to_quaternion_state(const EulerModel::State& xe) {
  QuaternionModel::State xq;
  xq.head<9>() = xe.head<9>();
  xq.segment<4>(QuaternionModel::kAttitude) = euler_to_quaternion(xe.segment<3>(EulerModel::kAttitude));
  return xq;
}

}  // namespace hexmpc::model
