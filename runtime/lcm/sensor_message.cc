#include "runtime/lcm/sensor_message.h"

#include <algorithm>

namespace hmpc {

void FillSensorMessage(const SensorReading& reading, bool held, int64_t sequence, int64_t utime, lcmt_sensors* msg) {
  msg->utime = utime;
  msg->sequence = sequence;
  msg->time = reading.time;
  msg->held = held;
  msg->quat_size = 4;
  msg->imu_orientation.assign(reading.imu_quat, reading.imu_quat + 4);
  msg->vector_size = 3;
  msg->imu_angular_velocity.assign(reading.imu_gyro, reading.imu_gyro + 3);
  msg->imu_linear_acceleration.assign(reading.imu_accel, reading.imu_accel + 3);
  msg->njoint_position = static_cast<int32_t>(reading.joint_qpos.size());
  msg->joint_position.assign(reading.joint_qpos.begin(), reading.joint_qpos.end());
  msg->njoint_velocity = static_cast<int32_t>(reading.joint_qvel.size());
  msg->joint_velocity.assign(reading.joint_qvel.begin(), reading.joint_qvel.end());
  msg->nfoot = static_cast<int32_t>(reading.foot_force.size());
  msg->foot_force.assign(reading.foot_force.begin(), reading.foot_force.end());
}

bool SensorReadingFromMessage(const lcmt_sensors& msg, int joint_positions, int joint_velocities, int feet,
                              SensorReading* reading, std::string* why) {
  if (msg.quat_size != 4 || msg.vector_size != 3 || msg.njoint_position != joint_positions ||
      msg.njoint_velocity != joint_velocities || msg.nfoot != feet) {
    *why = "sensor message for another robot: " + std::to_string(msg.njoint_position) + " joint positions, " +
           std::to_string(msg.njoint_velocity) + " velocities, " + std::to_string(msg.nfoot) + " feet (this robot: " +
           std::to_string(joint_positions) + ", " + std::to_string(joint_velocities) + ", " + std::to_string(feet) +
           "; an IMU of 4 and 3 values)";
    return false;
  }
  reading->time = msg.time;
  std::copy(msg.imu_orientation.begin(), msg.imu_orientation.end(), reading->imu_quat);
  std::copy(msg.imu_angular_velocity.begin(), msg.imu_angular_velocity.end(), reading->imu_gyro);
  std::copy(msg.imu_linear_acceleration.begin(), msg.imu_linear_acceleration.end(), reading->imu_accel);
  reading->accel_outlier = false;
  reading->held = msg.held;
  reading->joint_qpos.assign(msg.joint_position.begin(), msg.joint_position.end());
  reading->joint_qvel.assign(msg.joint_velocity.begin(), msg.joint_velocity.end());
  reading->foot_force.assign(msg.foot_force.begin(), msg.foot_force.end());
  return true;
}

}  // namespace hmpc
